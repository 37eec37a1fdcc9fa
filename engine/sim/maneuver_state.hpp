#pragma once
// The state vector of a maneuver run and its named blocks (instead of `3 * k` arithmetic):
//   y = [ u | u' | f | F | effort ]
//   u, u'   modal coordinates from the undeformed structure and their rates (k each)
//   f       outputs of the modal (distributed) actuators, Eq. 19 (k)
//   F       outputs of the discrete actuators of a law that has them (Eq. 34; 0 otherwise)
//   effort  integral of |f + X^T b F|^2 dt, the modal control effort (1)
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
  int size = 0;

  ManeuverStateLayout() = default;
  ManeuverStateLayout(int modes, int discrete)
      : u{0, modes}, v{modes, modes}, modal_actuators{2 * modes, modes}, discrete_actuators{3 * modes, discrete},
        effort(3 * modes + discrete), size(3 * modes + discrete + 1) {}
};

}  // namespace scole
