// Control laws of Sec. VII (Riccati, IMSC, pole allocation, uniform damping) and the gain
// schedule of Fig. 16.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <numbers>
#include <string>

#include "engine/common/errors.hpp"
#include "engine/control/gain_schedule.hpp"
#include "engine/control/modal_control.hpp"
#include "engine/control/riccati.hpp"

using namespace scole;
using Eigen::MatrixXd;

namespace {

constexpr double kA = -10, kB = 1;  // actuator of Eq. 19 (Sec. IX.D)
const double kW = 2 * std::numbers::pi * 1.0213, kW2 = kW * kW;  // an elastic mode, rad/s
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double relative_residual(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q, const MatrixXd& R, const MatrixXd& P) {
  const MatrixXd G = B * R.inverse() * B.transpose();
  const MatrixXd res = A.transpose() * P + P * A - P * G * P + Q;
  return res.norm() / (Q.norm() + 2 * A.norm() * P.norm() + G.norm() * P.squaredNorm());
}

double max_real(const Eigen::VectorXcd& ev) { return ev.real().maxCoeff(); }

Eigen::VectorXcd eig(const MatrixXd& M) { return Eigen::EigenSolver<MatrixXd>(M, false).eigenvalues(); }

// Checks the three properties of a stabilizing CARE solution.
void expect_stabilizing(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q, const MatrixXd& R, const MatrixXd& P) {
  EXPECT_LT(relative_residual(A, B, Q, R, P), 1e-9);
  EXPECT_EQ((P - P.transpose()).norm(), 0.0);
  EXPECT_LT(max_real(eig(A - B * R.inverse() * B.transpose() * P)), 0.0);
}

double decay(const std::array<std::complex<double>, 3>& s) {  // slowest decay rate
  return -std::max({s[0].real(), s[1].real(), s[2].real()});
}

template <class F>
void expect_input_error(F&& f, const std::string& field) {
  try {
    f();
    ADD_FAILURE() << "expected InputError for " << field;
  } catch (const InputError& e) {
    EXPECT_EQ(e.field, field) << e.what();
  }
}

MatrixXd mat(int r, int c, std::initializer_list<double> v) {
  MatrixXd M(r, c);
  auto it = v.begin();
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < c; ++j) M(i, j) = *it++;
  return M;
}

}  // namespace

TEST(Riccati, ScalarMatchesClosedForm) {
  // a p^2 b^2/r - 2 a p - q = 0  ->  p = r (a + sqrt(a^2 + b^2 q / r)) / b^2.
  for (double a : {-3.0, 0.0, 2.0}) {
    const double b = 0.5, q = 4, r = 0.1;
    const MatrixXd P = solve_care(mat(1, 1, {a}), mat(1, 1, {b}), mat(1, 1, {q}), mat(1, 1, {r}));
    EXPECT_NEAR(P(0, 0), r * (a + std::sqrt(a * a + b * b * q / r)) / (b * b), 1e-12) << "a = " << a;
  }
}

TEST(Riccati, DoubleIntegratorMatchesClosedForm) {
  // p12 = sqrt(q1), p22 = sqrt(2 p12 + q2), p11 = p12 p22. q = (1, 2) makes the closed loop
  // (s + 1)^2, a Jordan block: the Hamiltonian is defective, which the ordered Schur form handles.
  const MatrixXd A = mat(2, 2, {0, 1, 0, 0}), B = mat(2, 1, {0, 1}), R = mat(1, 1, {1});
  for (auto [q1, q2] : {std::pair{1.0, 1.0}, std::pair{1.0, 0.0}, std::pair{1.0, 2.0}}) {
    const MatrixXd Q = Eigen::Vector2d(q1, q2).asDiagonal();
    const MatrixXd P = solve_care(A, B, Q, R);
    const double p12 = std::sqrt(q1), p22 = std::sqrt(2 * p12 + q2);
    EXPECT_LT((P - mat(2, 2, {p12 * p22, p12, p12, p22})).norm(), 1e-12) << "q = " << q1 << ", " << q2;
    expect_stabilizing(A, B, Q, R, P);
  }
}

TEST(Riccati, UnstableMultiInputSystemIsStabilized) {
  const MatrixXd A = mat(3, 3, {0.5, 1, 0, -2, 0.3, 1, 0, 0, 1.2});
  const MatrixXd B = mat(3, 2, {1, 0, 0, 0, 0.3, 2});
  const MatrixXd Q = mat(3, 3, {2, 0.5, 0, 0.5, 1, 0, 0, 0, 3});
  const MatrixXd R = mat(2, 2, {1, 0.2, 0.2, 0.5});
  ASSERT_GT(max_real(eig(A)), 0.0);
  const MatrixXd P = solve_care(A, B, Q, R);
  expect_stabilizing(A, B, Q, R, P);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<MatrixXd>(P).eigenvalues().minCoeff(), 0.0);
}

TEST(Riccati, RepeatedEigenvaluesAndZeroWeight) {
  const MatrixXd I = MatrixXd::Identity(2, 2);
  // A = -I, B = Q = R = I: p^2 + 2p - 1 = 0, a double Hamiltonian eigenvalue pair +-sqrt(2).
  EXPECT_LT((solve_care(-I, I, I, I) - (std::sqrt(2.0) - 1) * I).norm(), 1e-12);
  // Q = 0 and A stable (a Jordan block): P = 0 exactly.
  EXPECT_LT(solve_care(mat(2, 2, {-1, 1, 0, -1}), mat(2, 1, {0, 1}), MatrixXd::Zero(2, 2), I.topLeftCorner(1, 1)).norm(),
            1e-13);
}

TEST(Riccati, NoStabilizingSolutionIsANumericalError) {
  const MatrixXd one = mat(1, 1, {1}), zero = mat(1, 1, {0});
  EXPECT_THROW(solve_care(one, zero, one, one), NumericalError);   // unstable and uncontrollable
  EXPECT_THROW(solve_care(zero, one, zero, one), NumericalError);  // s = 0 unobserved by Q
  // Rigid double integrator with only the velocity weighted: the position mode is on the axis.
  EXPECT_THROW(solve_care(mat(2, 2, {0, 1, 0, 0}), mat(2, 1, {0, 1}), mat(2, 2, {0, 0, 0, 1}), one), NumericalError);
}

TEST(Riccati, BadInputsNameTheField) {
  const MatrixXd I2 = MatrixXd::Identity(2, 2), one = mat(1, 1, {1});
  const MatrixXd B = mat(2, 1, {0, 1});
  expect_input_error([&] { solve_care(mat(2, 3, {0, 0, 0, 0, 0, 0}), B, I2, one); }, "A");
  expect_input_error([&] { solve_care(I2, mat(3, 1, {0, 0, 1}), I2, one); }, "B");
  expect_input_error([&] { solve_care(I2, B, mat(2, 2, {1, 1, 0, 1}), one); }, "Q");
  expect_input_error([&] { solve_care(I2, B, -I2, one); }, "Q");
  expect_input_error([&] { solve_care(I2, B, I2, mat(1, 1, {0})); }, "R");
  expect_input_error([&] { solve_care(I2, B, I2, mat(1, 1, {kNaN})); }, "R");
  expect_input_error([&] { solve_care(mat(2, 2, {kNaN, 0, 0, 0}), B, I2, one); }, "A");
}

TEST(ControlModal, StateMatrixMatchesEq26) {
  // The characteristic polynomial of A_r - b g^T (Eqs. 20-22, 25) is the cubic of Eq. 26:
  // s^3 - tr s^2 + (sum of principal 2x2 minors) s - det.
  const double w2 = kW2, a = kA, b = 2.0;
  const ModalGains g{3, 2, 0.5};
  const Eigen::Matrix3d M = modal_state_matrix(w2, a) - modal_input_vector(b) * Eigen::RowVector3d(g.g1, g.g2, g.g3);
  const double minors = M(0, 0) * M(1, 1) - M(0, 1) * M(1, 0) + M(0, 0) * M(2, 2) - M(0, 2) * M(2, 0) +
                        M(1, 1) * M(2, 2) - M(1, 2) * M(2, 1);
  EXPECT_NEAR(-M.trace(), b * g.g3 - a, 1e-12);
  EXPECT_NEAR(minors, b * g.g2 + w2, 1e-12);
  EXPECT_NEAR(-M.determinant(), b * g.g1 - a * w2, 1e-10);
  // Zero gains: open-loop poles a and +-i w (Eq. 22 factors as (s - a)(s^2 + w^2)).
  const auto open = closed_loop_poles(kW2, kA, kB, ModalGains{});
  EXPECT_NEAR(open[0].real(), kA, 1e-12);
  EXPECT_NEAR(open[1].imag(), kW, 1e-12);
  EXPECT_NEAR(open[2].imag(), -kW, 1e-12);
  EXPECT_NEAR(open[1].real(), 0.0, 1e-12);
}

TEST(ControlModal, ImscElasticModeIsStableAndMatchesTheStateSpaceEigenvalues) {
  const double R = 0.01;
  const ModalGains g = imsc_gains(kW2, kA, kB, kW2, R);
  const auto s = closed_loop_poles(kW2, kA, kB, g);
  std::printf("[ figures ] IMSC gains (w = 2 pi 1.0213 Hz, q = w^2, R = 0.01): g1 = %.6f g2 = %.6f g3 = %.6f, "
              "poles %.4f%+.4fi, %.4f%+.4fi, %.4f%+.4fi\n",
              g.g1, g.g2, g.g3, s[0].real(), s[0].imag(), s[1].real(), s[1].imag(), s[2].real(), s[2].imag());
  std::cout << std::flush;
  for (const auto& p : s) EXPECT_LT(p.real(), 0.0);
  // Eigenvalues of A_r - b g^T, sorted like closed_loop_poles, agree.
  const Eigen::Matrix3d Acl = modal_state_matrix(kW2, kA) - modal_input_vector(kB) * Eigen::RowVector3d(g.g1, g.g2, g.g3);
  Eigen::VectorXcd ev = eig(Acl);
  std::sort(ev.begin(), ev.end(), [](const auto& x, const auto& y) {
    return x.real() != y.real() ? x.real() < y.real() : x.imag() > y.imag();
  });
  for (int i = 0; i < 3; ++i) EXPECT_LT(std::abs(ev(i) - s[i]), 1e-9 * std::abs(s[i])) << i;
  // The gains are R^-1 b^T P of a stabilizing, positive definite P.
  const MatrixXd Q = Eigen::Vector3d(kW2, 1, 0).asDiagonal();
  const MatrixXd P = solve_care(modal_state_matrix(kW2, kA), modal_input_vector(kB), Q, mat(1, 1, {R}));
  expect_stabilizing(modal_state_matrix(kW2, kA), modal_input_vector(kB), Q, mat(1, 1, {R}), P);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<MatrixXd>(P).eigenvalues().minCoeff(), 0.0);
  EXPECT_NEAR(g.g1, P(2, 0) / R, 1e-12 * std::abs(g.g1));
}

TEST(ControlModal, ImscRigidBodyModeNeedsPositiveQ) {
  const ModalGains g = imsc_gains(0.0, kA, kB, 1.0, 0.01);
  EXPECT_GT(decay(closed_loop_poles(0.0, kA, kB, g)), 0.0);
  expect_input_error([] { imsc_gains(0.0, kA, kB, 0.0, 0.01); }, "q_r");
  // q_r = 0 on an elastic mode is detectable through u' (a w^2 != 0).
  EXPECT_GT(decay(closed_loop_poles(kW2, kA, kB, imsc_gains(kW2, kA, kB, 0.0, 0.01))), 0.0);
}

TEST(ControlModal, SmallerRGivesLargerGainsAndFasterDecay) {
  ModalGains prev = imsc_gains(kW2, kA, kB, kW2, 0.01);
  double prev_decay = decay(closed_loop_poles(kW2, kA, kB, prev));
  for (double R : {0.005, 0.002, 0.001, 0.0005}) {
    const ModalGains g = imsc_gains(kW2, kA, kB, kW2, R);
    const double d = decay(closed_loop_poles(kW2, kA, kB, g));
    EXPECT_GT(g.g1, prev.g1) << "R = " << R;
    EXPECT_GT(g.g2, prev.g2) << "R = " << R;
    EXPECT_GT(g.g3, prev.g3) << "R = " << R;
    EXPECT_GT(d, prev_decay) << "R = " << R;
    prev = g;
    prev_decay = d;
  }
}

TEST(ControlModal, PolePlacementReproducesTheRequestedPoles) {
  struct Case { double w2, a, b, rho, xi, gamma; };
  for (const Case& c : {Case{kW2, kA, kB, -1.5, 6.0, -12.0}, Case{0.0, kA, 2.0, -2.0, 1.0, -4.0},
                        Case{kW2, -3.0, -0.5, -0.2, 9.0, -0.7}, Case{4.0, kA, kB, -3.0, 0.5, -8.0}}) {
    const auto s = closed_loop_poles(c.w2, c.a, c.b, pole_placement_gains(c.w2, c.a, c.b, c.rho, c.xi, c.gamma));
    std::array<std::complex<double>, 3> want = {{{c.rho, c.xi}, {c.rho, -c.xi}, {c.gamma, 0}}};
    for (const auto& p : want) {
      double best = 1e300;
      for (const auto& q : s) best = std::min(best, std::abs(p - q));
      EXPECT_LT(best, 1e-10) << "pole " << p;  // distinct poles: a repeated root would split by eps^(1/k)
    }
  }
}

TEST(ControlModal, UniformDampingGainsAreModeIndependent) {
  const double rho = -1.2;
  const ModalGains g = uniform_damping_gains(rho, kA, kB);
  EXPECT_DOUBLE_EQ(g.g1, -kA * rho * rho / kB);  // Eq. 32
  EXPECT_DOUBLE_EQ(g.g2, rho * (2 * kA + rho) / kB);
  EXPECT_DOUBLE_EQ(g.g3, -2 * rho / kB);
  for (double w : {0.5, kW, 7.3, 25.0}) {
    const ModalGains p = pole_placement_gains(w * w, kA, kB, rho, w, kA);  // xi = w, gamma = a
    EXPECT_NEAR(p.g1, g.g1, 1e-12 * std::abs(g.g1));
    EXPECT_NEAR(p.g2, g.g2, 1e-12 * std::abs(g.g2) * w * w);
    EXPECT_NEAR(p.g3, g.g3, 1e-12);
    const auto s = closed_loop_poles(w * w, kA, kB, g);
    EXPECT_NEAR(s[0].real(), kA, 1e-10);
    EXPECT_NEAR(s[0].imag(), 0.0, 1e-10);
    EXPECT_LT(std::abs(s[1] - std::complex<double>(rho, w)), 1e-10 * w) << "w = " << w;
    EXPECT_LT(std::abs(s[2] - std::complex<double>(rho, -w)), 1e-10 * w) << "w = " << w;
  }
}

TEST(ControlModal, BadInputsNameTheField) {
  expect_input_error([] { imsc_gains(kW2, kA, kB, kW2, 0.0); }, "R");
  expect_input_error([] { imsc_gains(kW2, kA, kB, kW2, -1.0); }, "R");
  expect_input_error([] { imsc_gains(kW2, kA, kB, kW2, kNaN); }, "R");
  expect_input_error([] { imsc_gains(kNaN, kA, kB, kW2, 0.01); }, "omega_sq");
  expect_input_error([] { imsc_gains(kW2, kA, 0.0, kW2, 0.01); }, "b");
  expect_input_error([] { imsc_gains(kW2, kA, kB, -1.0, 0.01); }, "q_r");
  expect_input_error([] { pole_placement_gains(kW2, kA, 0.0, -1, 1, -1); }, "b");
  expect_input_error([] { pole_placement_gains(kW2, kA, kB, 0.0, 1, -1); }, "rho");
  expect_input_error([] { pole_placement_gains(kW2, kA, kB, -1, 1, 0.5); }, "gamma");
  expect_input_error([] { pole_placement_gains(kW2, kA, kB, -1, kNaN, -1); }, "xi");
  expect_input_error([] { uniform_damping_gains(-1.0, 0.0, kB); }, "a");
  expect_input_error([] { uniform_damping_gains(-1.0, 2.0, kB); }, "a");
  expect_input_error([] { uniform_damping_gains(0.5, kA, kB); }, "rho");
  expect_input_error([] { uniform_damping_gains(-1.0, kA, 0.0); }, "b");
  expect_input_error([] { closed_loop_poles(kW2, kA, kB, ModalGains{kNaN, 0, 0}); }, "g1");
}

TEST(GainSchedule, PaperScheduleLevelsAndTimes) {
  const GainSchedule gs;  // paper: 0.01 -> 0.0005 by 10 % per 0.01 s sample from t = 5.0 s
  const int n = gs.levels();
  EXPECT_EQ(n, static_cast<int>(std::ceil(std::log(0.0005 / 0.01) / std::log(0.9))) + 1);
  EXPECT_EQ(n, 30);
  EXPECT_EQ(gs.R_at(0.0), 0.01);
  EXPECT_EQ(gs.R_at(4.999), 0.01);
  EXPECT_EQ(gs.level_at(4.999), 0);
  EXPECT_EQ(gs.level_at(5.0), 1);  // the first decrease is at t_start
  EXPECT_NEAR(gs.R_at(5.0), 0.009, 1e-15);
  EXPECT_EQ(gs.level_at(5.0 + 0.01 * 3), 4);  // sample instants in floating point
  EXPECT_NEAR(gs.R_at(5.035), 0.01 * std::pow(0.9, 4), 1e-15);
  EXPECT_EQ(gs.level_at(5.27), n - 2);
  EXPECT_GT(gs.R_at(5.27), 0.0005);
  EXPECT_EQ(gs.R_at(5.28), 0.0005);
  double prev = gs.R_at(-1.0);
  for (int i = 0; i <= 10000; ++i) {
    const double t = 4.0 + 1e-3 * i, R = gs.R_at(t);
    EXPECT_LE(R, prev) << "t = " << t;
    EXPECT_GE(R, gs.R_to);
    prev = R;
  }
  EXPECT_EQ(prev, 0.0005);
  EXPECT_EQ(gs.R_at(1e9), 0.0005);
  for (int k = 1; k < n; ++k) EXPECT_LT(gs.R_of_level(k), gs.R_of_level(k - 1)) << k;
}

TEST(GainSchedule, ExactPowerAndNoDecreaseGiveNoDuplicateLevels) {
  GainSchedule gs{.t_start = 0, .R_from = 1, .R_to = 0.25, .decrease = 0.5, .sample_dt = 0.1};
  ASSERT_EQ(gs.levels(), 3);  // 1, 0.5, 0.25
  EXPECT_EQ(gs.R_of_level(1), 0.5);
  EXPECT_EQ(gs.R_at(0.1), 0.25);
  gs.R_to = 1;
  EXPECT_EQ(gs.levels(), 1);
  EXPECT_EQ(gs.R_at(10), 1);
}

TEST(GainSchedule, BadInputsNameTheField) {
  auto with = [](auto set) {
    GainSchedule gs;
    set(gs);
    return gs;
  };
  expect_input_error([&] { with([](GainSchedule& g) { g.R_from = 0; }).levels(); }, "R_from");
  expect_input_error([&] { with([](GainSchedule& g) { g.R_to = -1; }).levels(); }, "R_to");
  expect_input_error([&] { with([](GainSchedule& g) { g.R_to = 0.02; }).levels(); }, "R_to");
  expect_input_error([&] { with([](GainSchedule& g) { g.decrease = 0; }).levels(); }, "decrease");
  expect_input_error([&] { with([](GainSchedule& g) { g.decrease = 1; }).levels(); }, "decrease");
  expect_input_error([&] { with([](GainSchedule& g) { g.decrease = 1e-12; }).levels(); }, "decrease");
  expect_input_error([&] { with([](GainSchedule& g) { g.sample_dt = 0; }).R_at(6); }, "sample_dt");
  expect_input_error([&] { with([](GainSchedule& g) { g.t_start = kNaN; }).R_at(6); }, "t_start");
  expect_input_error([] { GainSchedule{}.R_at(kNaN); }, "t");
  expect_input_error([] { GainSchedule{}.R_of_level(30); }, "k");
}
