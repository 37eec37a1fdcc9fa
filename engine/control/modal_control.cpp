#include "engine/control/modal_control.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <string>

#include "engine/common/errors.hpp"
#include "engine/control/riccati.hpp"

namespace scole {

namespace {

void require_finite(double v, const char* field) {
  if (!std::isfinite(v)) throw InputError(field, "must be a finite number");
}

void require_negative(double v, const char* field, const char* why) {
  require_finite(v, field);
  if (!(v < 0)) throw InputError(field, std::string("must be < 0 (") + why + ")");
}

void require_actuator(double a, double b) {
  require_finite(a, "a");
  require_finite(b, "b");
  if (b == 0) throw InputError("b", "must be nonzero: the command must reach the actuator (Eq. 19)");
}

}  // namespace

Eigen::Matrix3d modal_state_matrix(double omega_sq, double a) {
  Eigen::Matrix3d A;
  A << 0, 1, 0,  //
      0, 0, 1,   //
      a * omega_sq, -omega_sq, a;
  return A;
}

Eigen::Vector3d modal_input_vector(double b) { return {0, 0, b}; }

ModalGains imsc_gains(double omega_sq, double a, double b, double q_r, double R) {
  require_finite(omega_sq, "omega_sq");
  require_actuator(a, b);
  require_finite(q_r, "q_r");
  if (q_r < 0) throw InputError("q_r", "must be >= 0");
  require_finite(R, "R");
  if (!(R > 0)) throw InputError("R", "must be > 0");
  // With q_r = 0 only u' is weighted; u is then observable iff a w^2 != 0, otherwise the
  // s = 0 mode is unobserved and the LQR has no stabilizing solution.
  if (q_r == 0 && a * omega_sq == 0)
    throw InputError("q_r", "must be > 0 for a rigid-body mode (omega_sq = 0) or a = 0: u is otherwise unweighted");
  const Eigen::Matrix3d Q = Eigen::Vector3d(q_r, 1, 0).asDiagonal();  // Eq. 24b
  const Eigen::MatrixXd P = solve_care(modal_state_matrix(omega_sq, a), modal_input_vector(b), Q,
                                       Eigen::MatrixXd::Constant(1, 1, R));
  const Eigen::RowVectorXd g = (b / R) * P.row(2);  // R^-1 b^T P
  return {g(0), g(1), g(2)};
}

ModalGains pole_placement_gains(double omega_sq, double a, double b, double rho, double xi, double gamma) {
  require_finite(omega_sq, "omega_sq");
  require_actuator(a, b);
  require_negative(rho, "rho", "the oscillatory pair must decay");
  require_negative(gamma, "gamma", "the real pole must decay");
  require_finite(xi, "xi");
  if (xi < 0) throw InputError("xi", "must be >= 0 (closed-loop frequency)");
  const double mag_sq = rho * rho + xi * xi;
  // Eq. 29 (the "1/h" of 29a is 1/b: match Eq. 26 to Eq. 28 coefficient by coefficient).
  return {(a * omega_sq - gamma * mag_sq) / b, (2 * gamma * rho + mag_sq - omega_sq) / b, (a - 2 * rho - gamma) / b};
}

ModalGains uniform_damping_gains(double rho, double a, double b) {
  require_actuator(a, b);
  require_negative(a, "a", "uniform damping keeps the actuator pole s = a");
  require_negative(rho, "rho", "the modes must decay");
  return {-a * rho * rho / b, rho * (2 * a + rho) / b, -2 * rho / b};  // Eq. 32
}

std::array<std::complex<double>, 3> closed_loop_poles(double omega_sq, double a, double b, const ModalGains& g) {
  require_finite(omega_sq, "omega_sq");
  require_finite(a, "a");
  require_finite(b, "b");  // b = 0 is allowed here: the open-loop poles a, +-i w
  require_finite(g.g1, "g1");
  require_finite(g.g2, "g2");
  require_finite(g.g3, "g3");
  // Companion matrix of Eq. 26: s^3 + c2 s^2 + c1 s + c0.
  const double c2 = b * g.g3 - a, c1 = b * g.g2 + omega_sq, c0 = b * g.g1 - a * omega_sq;
  Eigen::Matrix3d C;
  C << -c2, -c1, -c0,  //
      1, 0, 0,         //
      0, 1, 0;
  const Eigen::Vector3cd ev = Eigen::EigenSolver<Eigen::Matrix3d>(C, false).eigenvalues();
  std::array<std::complex<double>, 3> s = {ev(0), ev(1), ev(2)};
  // Eigen returns exact conjugate pairs (equal real parts), so the pair stays adjacent.
  std::sort(s.begin(), s.end(), [](const auto& x, const auto& y) {
    return x.real() != y.real() ? x.real() < y.real() : x.imag() > y.imag();
  });
  return s;
}

}  // namespace scole
