// Natural control / IMSC (Eq. 24): an order-3 LQR per mode with Q_r = diag(q_r, 1, 0), q_r = q w_r^2
// for elastic modes and q for the rigid-body ones (and any unstable one), weight R (scheduled, Fig. 16).
#include "engine/sim/control_laws/modal_feedback.hpp"

namespace scole {

std::unique_ptr<ManeuverContribution> make_natural_control(const QuasimodalModel& plant, const ManeuverSimulationSpec& s) {
  const FeedbackSpec& f = s.feedback;
  const double a = s.plan.a, b = s.plan.b;
  return make_modal_feedback("natural control (IMSC, Eq. 24)", plant, s, [&](int r, double w2, double R) {
    const double q_r = (r < f.rigid_body_modes || w2 <= 0.0) ? f.q : f.q * w2;
    return imsc_gains(w2, a, b, q_r, R);
  }, /*records_weight=*/true);
}

}  // namespace scole
