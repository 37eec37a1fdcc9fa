#pragma once
// The state vector of a maneuver run and its named blocks (instead of `3 * k` arithmetic):
//   y = [ u | u' | f | F | effort ]
//   u, u'   modal coordinates from the undeformed structure and their rates (k each)
//   f       outputs of the modal (distributed) actuators, Eq. 19 (k)
//   F       outputs of the discrete actuators of a law that has them (Eq. 34; 0 otherwise)
//   effort  integral of |f + X^T b F|^2 dt, the modal control effort (1)
//   shares  with record_power and more than one contribution commanding the modal actuators:
//           the outputs due to each commander but the last (k each; the last one's is f minus
//           these, by the linearity of Eq. 19), so that each one's power is reported (0 otherwise)
// The order is part of the recorded results (CVODE's error norm runs over it): append, do not
// reorder.
#include <Eigen/Dense>

namespace scole {

struct StateBlock {
  int start = 0, size = 0;
  template <typename Vector>
  auto of(Vector& y) const {
    return y.segment(start, size);
  }
};

struct ManeuverStateLayout {
  StateBlock u, v, modal_actuators, discrete_actuators;
  int effort = 0;  // index of the effort integral
  StateBlock modal_actuator_shares;  // `shares` blocks of k, one after the other
  int size = 0;

  ManeuverStateLayout() = default;
  ManeuverStateLayout(int modes, int discrete, int shares = 0)
      : u{0, modes}, v{modes, modes}, modal_actuators{2 * modes, modes}, discrete_actuators{3 * modes, discrete},
        effort(3 * modes + discrete), modal_actuator_shares{3 * modes + discrete + 1, shares * modes},
        size(3 * modes + discrete + 1 + shares * modes) {}
};

}  // namespace scole
