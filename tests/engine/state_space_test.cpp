// The modal state-space model (engine/analysis/state_space.*) against closed forms: the block
// structure of A, B, C, D; eig(A) = -zeta w +- i w sqrt(1 - zeta^2); the DC gain -C A^-1 B of a
// cantilever's tip force -> tip displacement = L^3 / (3 EI) (the static solve of K), exactly with
// every mode and within the modal truncation error with a few; the actuator dynamics of Eq. 19.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>

#include "engine/analysis/state_space.hpp"
#include "engine/common/errors.hpp"

using namespace scole;

namespace {

const BeamSection kTube{1648.0, 1263.0, 3.9714e6, 0.01391, 8.302e-4};  // the SCOLE mast tube
constexpr double kL = 10.0;

Structure cantilever(int elements, bool clamped = true) {
  Structure s;
  s.nodes = {{0, 0, 0}, {kL, 0, 0}};
  s.members.push_back({0, 1, kTube, elements, "beam"});
  if (clamped) s.supports = {0};
  return s;
}

ModalOptions dense_options(int count) {
  ModalOptions opt;
  opt.eigen.count = count;
  opt.eigen.method = EigenMethod::Dense;
  return opt;
}

struct Solved {
  Solved(const Structure& s, int count) : fs(s, SystemOptions{}), modal(modal_analysis(fs, dense_options(count))) {}
  FloatingSystem fs;
  ModalResult modal;
};

Solved solve(const Structure& s, int count) { return Solved(s, count); }

StateSpaceInput force(int node, Vector3d d) { return {StateSpaceInput::Kind::Force, node, d, ""}; }
StateSpaceInput moment(int node, Vector3d d) { return {StateSpaceInput::Kind::Moment, node, d, ""}; }
StateSpaceOutput sensor(StateSpaceOutput::Kind k, int node, Vector3d d) { return {k, node, d, ""}; }

Eigen::MatrixXd dc_gain(const StateSpaceModel& m) { return -m.C * m.A.fullPivLu().solve(m.B) + m.D; }

// The static response b^T K^-1 b of a unit load along `d` at `node` (translation or rotation),
// from the stiffness of the linear system itself (no modes involved).
double static_compliance(const Solved& s, int node, bool rotation, const Vector3d& d) {
  const LinearSystem lin = s.fs.linearize(s.modal.static_state);
  const int n = lin.size();
  Eigen::VectorXd b(n);
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(n);
    e(i) = 1;
    const auto shape = s.fs.nodal_shape(s.modal.static_state, e);
    b(i) = d.dot(rotation ? Vector3d(shape[node].tail<3>()) : Vector3d(shape[node].head<3>()));
  }
  const Eigen::MatrixXd K = Eigen::MatrixXd(lin.K);
  return b.dot(K.ldlt().solve(b));
}

std::vector<std::complex<double>> sorted_eigenvalues(const Eigen::MatrixXd& A) {
  const Eigen::VectorXcd ev = A.eigenvalues();
  std::vector<std::complex<double>> v(ev.data(), ev.data() + ev.size());
  std::sort(v.begin(), v.end(), [](auto a, auto b) { return a.imag() != b.imag() ? a.imag() < b.imag() : a.real() < b.real(); });
  return v;
}

}  // namespace

TEST(StateSpace, BlockStructureAndCollocation) {
  const Solved s = solve(cantilever(8), 10);
  StateSpaceSpec spec;
  spec.modes = 6;
  spec.damping = 0.02;
  spec.inputs = {force(1, Vector3d::UnitZ()), moment(1, Vector3d::UnitY())};
  spec.outputs = {sensor(StateSpaceOutput::Kind::Displacement, 1, Vector3d::UnitZ()),
                  sensor(StateSpaceOutput::Kind::Velocity, 1, Vector3d::UnitZ()),
                  sensor(StateSpaceOutput::Kind::Rotation, 1, Vector3d::UnitY()),
                  sensor(StateSpaceOutput::Kind::Rate, 1, Vector3d::UnitY())};
  const StateSpaceModel m = build_state_space(s.modal, spec);
  const int k = 6;
  ASSERT_EQ(m.A.rows(), 2 * k);
  ASSERT_EQ(m.B.cols(), 2);
  ASSERT_EQ(m.C.rows(), 4);
  EXPECT_EQ(m.D.norm(), 0.0);
  EXPECT_EQ(m.A.topLeftCorner(k, k).norm(), 0.0);
  EXPECT_TRUE(m.A.topRightCorner(k, k).isIdentity(0.0));
  for (int i = 0; i < k; ++i) {
    const double w2 = s.modal.modes[i].eigenvalue;
    EXPECT_DOUBLE_EQ(m.A(k + i, i), -w2);
    EXPECT_NEAR(m.A(k + i, k + i), -2 * 0.02 * std::sqrt(w2), 1e-15 * std::sqrt(w2));
    for (int j = 0; j < k; ++j) {
      if (j != i) {
        EXPECT_EQ(m.A(k + i, j), 0.0);
      }
    }
  }
  EXPECT_EQ(m.B.topRows(k).norm(), 0.0);
  // Collocated: the displacement sensor reads what the force drives, the velocity sensor the same from q_dot.
  EXPECT_LT((m.C.row(0).head(k) - m.B.col(0).tail(k).transpose()).norm(), 1e-15);
  EXPECT_EQ(m.C.row(0).tail(k).norm(), 0.0);
  EXPECT_LT((m.C.row(1).tail(k) - m.B.col(0).tail(k).transpose()).norm(), 1e-15);
  EXPECT_EQ(m.C.row(1).head(k).norm(), 0.0);
  EXPECT_LT((m.C.row(2).head(k) - m.B.col(1).tail(k).transpose()).norm(), 1e-15);
  EXPECT_LT((m.C.row(3).tail(k) - m.B.col(1).tail(k).transpose()).norm(), 1e-15);
  // Names.
  EXPECT_EQ(m.state_names.front(), "q1");
  EXPECT_EQ(m.state_names[k], "q1_dot");
  EXPECT_EQ(m.input_names[0], "force_z@1");
  EXPECT_EQ(m.input_names[1], "moment_y@1");
  EXPECT_EQ(m.output_names[3], "rate_y@1");
}

TEST(StateSpace, EigenvaluesAreTheDampedModalPoles) {
  const Solved s = solve(cantilever(8), 10);
  for (double zeta : {0.0, 0.01, 0.3}) {
    SCOPED_TRACE(zeta);
    StateSpaceSpec spec;
    spec.modes = 8;
    spec.damping = zeta;
    spec.inputs = {force(1, Vector3d::UnitZ())};
    spec.outputs = {sensor(StateSpaceOutput::Kind::Displacement, 1, Vector3d::UnitZ())};
    const StateSpaceModel m = build_state_space(s.modal, spec);
    std::vector<std::complex<double>> expected;
    for (int i = 0; i < 8; ++i) {
      const double w = std::sqrt(s.modal.modes[i].eigenvalue);
      EXPECT_NEAR(m.frequencies_hz(i), w / (2 * kPi), 1e-12 * w);
      for (double sign : {1.0, -1.0}) expected.emplace_back(-zeta * w, sign * w * std::sqrt(1 - zeta * zeta));
    }
    std::sort(expected.begin(), expected.end(), [](auto a, auto b) { return a.imag() != b.imag() ? a.imag() < b.imag() : a.real() < b.real(); });
    const auto got = sorted_eigenvalues(m.A);
    ASSERT_EQ(got.size(), expected.size());
    for (size_t i = 0; i < got.size(); ++i) EXPECT_LT(std::abs(got[i] - expected[i]), 1e-9 * std::abs(expected[i])) << i;
  }
}

TEST(StateSpace, DcGainOfTheCantileverTipIsTheStaticCompliance) {
  // Tip force -> tip displacement: L^3 / (3 EI) (exact for Hermite cubic elements under a point
  // load); tip moment -> tip rotation: L / EI. With every mode the modal sum is K^-1 exactly.
  const int elements = 6;
  const Solved s = solve(cantilever(elements), 6 * elements);
  const double tip_force = std::pow(kL, 3) / (3 * kTube.EI), tip_moment = kL / kTube.EI;
  EXPECT_NEAR(static_compliance(s, 1, false, Vector3d::UnitZ()), tip_force, 1e-12 * tip_force);
  EXPECT_NEAR(static_compliance(s, 1, true, Vector3d::UnitY()), tip_moment, 1e-12 * tip_moment);

  StateSpaceSpec spec;
  spec.modes = 6 * elements;
  spec.inputs = {force(1, Vector3d::UnitZ()), moment(1, Vector3d::UnitY())};
  spec.outputs = {sensor(StateSpaceOutput::Kind::Displacement, 1, Vector3d::UnitZ()),
                  sensor(StateSpaceOutput::Kind::Rotation, 1, Vector3d::UnitY()),
                  sensor(StateSpaceOutput::Kind::Velocity, 1, Vector3d::UnitZ())};
  const Eigen::MatrixXd G = dc_gain(build_state_space(s.modal, spec));
  EXPECT_NEAR(G(0, 0), tip_force, 1e-9 * tip_force);
  EXPECT_NEAR(G(1, 1), tip_moment, 1e-9 * tip_moment);
  // Cross terms: the tip rotation under a tip force, L^2 / (2 EI) (sign: +z force, rotation about -y... as computed by K).
  const double cross = std::pow(kL, 2) / (2 * kTube.EI);
  EXPECT_NEAR(std::abs(G(0, 1)), cross, 1e-9 * cross);
  EXPECT_NEAR(G(0, 1), G(1, 0), 1e-9 * cross);  // reciprocity
  EXPECT_LT(std::abs(G(2, 0)), 1e-9 * tip_force);  // a velocity has no static response

  // Truncated: the first z-bending mode alone holds 97 % of the tip compliance (modal
  // participation 8 / (beta1 L)^4 ... summed: 0.9707); 10 modes (3 z-bending ones) within 0.2 %.
  spec.modes = 10;
  spec.inputs.resize(1);
  spec.outputs.resize(1);
  const double truncated = dc_gain(build_state_space(s.modal, spec))(0, 0);
  EXPECT_LT(truncated, tip_force);  // every mode adds a positive term
  EXPECT_GT(truncated, 0.998 * tip_force);
}

TEST(StateSpace, ActuatorDynamicsOfEq19) {
  const Solved s = solve(cantilever(6), 36);
  StateSpaceSpec spec;
  spec.modes = 36;
  spec.damping = 0.01;
  spec.actuator_dynamics = true;
  spec.actuator_a = -10;
  spec.actuator_b = 1;
  spec.inputs = {force(1, Vector3d::UnitZ()), force(1, Vector3d::UnitY())};
  spec.outputs = {sensor(StateSpaceOutput::Kind::Displacement, 1, Vector3d::UnitZ())};
  const StateSpaceModel m = build_state_space(s.modal, spec);
  const int k = 36;
  ASSERT_EQ(m.A.rows(), 2 * k + 2);
  EXPECT_EQ(m.state_names[2 * k], "F:force_z@1");
  EXPECT_DOUBLE_EQ(m.A(2 * k, 2 * k), -10);
  EXPECT_DOUBLE_EQ(m.B(2 * k, 0), 1);
  EXPECT_EQ(m.B.topRows(2 * k).norm(), 0.0);
  // Poles: the modes' and a (twice).
  int at_a = 0;
  for (const auto& ev : sorted_eigenvalues(m.A)) at_a += std::abs(ev - std::complex<double>(-10, 0)) < 1e-8;
  EXPECT_EQ(at_a, 2);
  // The static gain of the actuator, -b/a, times the structure's.
  const double tip_force = std::pow(kL, 3) / (3 * kTube.EI);
  const Eigen::MatrixXd G = dc_gain(m);
  EXPECT_NEAR(G(0, 0), 0.1 * tip_force, 1e-9 * tip_force);
  EXPECT_LT(std::abs(G(0, 1)), 1e-9 * tip_force);
}

TEST(StateSpace, RigidBodyModesKeptOrDropped) {
  // A free-free beam: six zero-frequency modes first.
  const Solved s = solve(cantilever(6, false), 20);
  int rigid = 0;
  for (const Mode& m : s.modal.modes) rigid += m.eigenvalue == 0.0;
  ASSERT_EQ(rigid, 6);
  StateSpaceSpec spec;
  spec.modes = 8;
  spec.inputs = {force(1, Vector3d::UnitZ())};
  spec.outputs = {sensor(StateSpaceOutput::Kind::Displacement, 1, Vector3d::UnitZ())};
  const StateSpaceModel keep = build_state_space(s.modal, spec);
  EXPECT_EQ(keep.mode_count(), 8);
  EXPECT_EQ(keep.frequencies_hz(0), 0.0);
  EXPECT_TRUE(keep.dropped_rigid.empty());
  int zero_poles = 0;
  for (const auto& ev : sorted_eigenvalues(keep.A)) zero_poles += std::abs(ev) < 1e-6;
  EXPECT_EQ(zero_poles, 12);  // a double integrator per rigid mode

  spec.rigid_modes = RigidModes::Drop;
  const StateSpaceModel drop = build_state_space(s.modal, spec);
  EXPECT_EQ(drop.mode_count(), 8);
  EXPECT_EQ(drop.dropped_rigid.size(), 6u);
  EXPECT_EQ(drop.modes.front(), 6);
  EXPECT_GT(drop.frequencies_hz.minCoeff(), 0.0);
  EXPECT_EQ(drop.state_names.front(), "q7");
  EXPECT_EQ(state_space_modes_to_compute(spec), 14);

  // Explicit indices: exactly those, minus rigid ones under Drop.
  spec.mode_indices = {0, 7, 9};
  spec.damping_per_mode = {0.5, 0.02, 0.03};
  const StateSpaceModel picked = build_state_space(s.modal, spec);
  ASSERT_EQ(picked.mode_count(), 2);
  EXPECT_EQ(picked.modes, (std::vector<int>{7, 9}));
  EXPECT_DOUBLE_EQ(picked.damping(0), 0.02);
  EXPECT_DOUBLE_EQ(picked.damping(1), 0.03);
}

TEST(StateSpace, RefusesWhatItCannotBuild) {
  const Solved s = solve(cantilever(4), 10);
  StateSpaceSpec spec;
  spec.modes = 4;
  spec.inputs = {force(1, Vector3d::Zero())};
  spec.outputs = {sensor(StateSpaceOutput::Kind::Displacement, 1, Vector3d::UnitZ())};
  auto field_of = [&](const StateSpaceSpec& sp) {
    try {
      build_state_space(s.modal, sp);
    } catch (const InputError& e) {
      return e.field;
    }
    return std::string("(accepted)");
  };
  EXPECT_EQ(field_of(spec), "inputs[0].direction");
  spec.inputs = {force(99, Vector3d::UnitZ())};
  EXPECT_EQ(field_of(spec), "inputs[0].node");
  spec.inputs = {force(1, Vector3d::UnitZ())};
  spec.modes = 11;
  EXPECT_EQ(field_of(spec), "modes");
  spec.modes = 4;
  spec.mode_indices = {2, 10};
  EXPECT_EQ(field_of(spec), "mode_indices");
  spec.mode_indices = {2, 2};
  EXPECT_EQ(field_of(spec), "mode_indices");
  spec.mode_indices.clear();
  spec.damping_per_mode = {0.1};
  EXPECT_EQ(field_of(spec), "damping_per_mode");
  spec.damping_per_mode.clear();
  spec.outputs.clear();
  EXPECT_EQ(field_of(spec), "outputs");
}
