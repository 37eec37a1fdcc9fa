// Uniform damping (Eq. 32): poles rho +- i w_r and a for every controlled mode, the same gains.
#include "engine/sim/control_laws/modal_feedback.hpp"

namespace scole {

std::unique_ptr<ManeuverContribution> make_uniform_damping(const QuasimodalModel& plant, const ManeuverSimulationSpec& s) {
  const double rho = s.feedback.rho, a = s.plan.a, b = s.plan.b;
  return make_modal_feedback("uniform damping (Eq. 32)", plant, s, [&](int, double, double) { return uniform_damping_gains(rho, a, b); });
}

}  // namespace scole
