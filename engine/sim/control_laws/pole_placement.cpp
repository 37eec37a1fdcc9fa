// Pole placement (Eq. 29): closed-loop poles rho +- i w_r and gamma on each controlled mode.
#include <algorithm>
#include <cmath>

#include "engine/sim/control_laws/modal_feedback.hpp"

namespace scole {

std::unique_ptr<ManeuverContribution> make_pole_placement(const QuasimodalModel& plant, const ManeuverSimulationSpec& s) {
  const FeedbackSpec& f = s.feedback;
  const double a = s.plan.a, b = s.plan.b;
  return make_modal_feedback("pole placement (Eq. 29)", plant, s, [&](int, double w2, double) {
    return pole_placement_gains(w2, a, b, f.rho, std::sqrt(std::max(w2, 0.0)), f.gamma);
  });
}

}  // namespace scole
