#pragma once
// Modal vibration control with first-order actuator dynamics (paper Sec. VII, Eqs. 19-32).
// Mode r: u'' + w^2 u = f, actuator f' = a f + b f_c (Eq. 19), state z = [u, u', u''] (Eqs. 20-22).
// All functions are pure; bad inputs throw InputError naming the parameter.
#include <Eigen/Dense>
#include <array>
#include <complex>

namespace scole {

// Feedback f_c = -g1 u - g2 u' - g3 u'' (Eq. 25).
struct ModalGains {
  double g1 = 0, g2 = 0, g3 = 0;
};

// A_r of Eq. 22 and b of Eq. 21.
Eigen::Matrix3d modal_state_matrix(double omega_sq, double a);
Eigen::Vector3d modal_input_vector(double b);

// Natural control / IMSC (Eqs. 23-24): LQR of order 3 with Q_r = diag(q_r, 1, 0) and weight R;
// gains = R^-1 b^T P. Q_r is only PSD: q_r = 0 is accepted only when a * omega_sq != 0 (then u
// is still observed through u'); a rigid-body mode (omega_sq = 0) needs q_r > 0.
ModalGains imsc_gains(double omega_sq, double a, double b, double q_r, double R);

// Pole allocation (Eqs. 27-29): closed-loop poles rho +- i xi and gamma; rho, gamma < 0, xi >= 0.
ModalGains pole_placement_gains(double omega_sq, double a, double b, double rho, double xi, double gamma);

// Uniform damping (Eq. 32): poles rho +- i w_r and gamma = a for every mode, so the gains do not
// depend on w_r. Needs rho < 0 and a < 0 (the actuator pole stays in the closed loop).
ModalGains uniform_damping_gains(double rho, double a, double b);

// Roots of Eq. 26 (= eigenvalues of A_r - b g^T), sorted by real part ascending, then imaginary
// part descending, so a pair reads rho + i xi, rho - i xi as in Eq. 27.
std::array<std::complex<double>, 3> closed_loop_poles(double omega_sq, double a, double b, const ModalGains& g);

}  // namespace scole
