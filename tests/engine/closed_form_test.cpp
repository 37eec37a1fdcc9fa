// Closed-form checks of the beam element, assembly, preload and eigensolver.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/analysis/modal_analysis.hpp"
#include "engine/common/errors.hpp"

using namespace scole;

namespace {

const BeamSection kSteel{1648.0, 1263.0, 3.9714e6, 0.01391, 8.302e-4};  // the SCOLE mast tube

Structure straight_beam(double L, int elements, bool clamped) {
  Structure s;
  s.nodes = {{0, 0, 0}, {L, 0, 0}};
  s.members.push_back({0, 1, kSteel, elements, "beam"});
  if (clamped) s.supports = {0};
  return s;
}

std::vector<double> frequencies(const Structure& s, int count, EigenMethod method = EigenMethod::Auto) {
  FloatingSystem fs(s, SystemOptions{});
  ModalOptions opt;
  opt.eigen.count = count;
  opt.eigen.method = method;
  const ModalResult r = modal_analysis(fs, opt);
  std::vector<double> f;
  for (const auto& m : r.modes) f.push_back(m.frequency_hz);
  return f;
}

double hz(double omega) { return omega / (2 * kPi); }

}  // namespace

TEST(ClosedForm, CantileverBendingFrequencies) {
  // Euler-Bernoulli cantilever: omega_n = (beta_n L)^2 sqrt(EI / (m L^4)).
  const double L = 10.0;
  const auto f = frequencies(straight_beam(L, 20, true), 6);
  const double base = std::sqrt(kSteel.EI / (kSteel.mass_per_length * std::pow(L, 4)));
  const double b1 = 1.8751040687, b2 = 4.6940911330;
  // Bending is the same in both planes (round tube): modes come in pairs.
  EXPECT_NEAR(f[0], hz(b1 * b1 * base), 1e-4 * f[0]);
  EXPECT_NEAR(f[1], hz(b1 * b1 * base), 1e-4 * f[0]);
  EXPECT_NEAR(f[2], hz(b2 * b2 * base), 1e-4 * f[2]);
  EXPECT_NEAR(f[3], hz(b2 * b2 * base), 1e-4 * f[2]);
}

TEST(ClosedForm, CantileverAxialAndTorsionFrequencies) {
  const double L = 10.0;
  const auto f = frequencies(straight_beam(L, 40, true), 40);
  // Fixed-free bar: omega = (pi / 2L) sqrt(EA/m); torsion: (pi / 2L) sqrt(GJ / (m Ixx/m)).
  const double axial = hz(kPi / (2 * L) * std::sqrt(kSteel.EA / kSteel.mass_per_length));
  const double torsion = hz(kPi / (2 * L) * std::sqrt(kSteel.GJ / (kSteel.mass_per_length * kSteel.Ixx_over_m)));
  auto nearest = [&](double target) {
    double best = 1e300;
    for (double x : f) best = std::min(best, std::abs(x - target));
    return best;
  };
  EXPECT_LT(nearest(axial), 1e-3 * axial);
  EXPECT_LT(nearest(torsion), 1e-3 * torsion);
}

TEST(ClosedForm, FreeFreeBeamHasSixRigidModesThenBending) {
  const double L = 10.0;
  const auto f = frequencies(straight_beam(L, 20, false), 8, EigenMethod::Dense);
  for (int k = 0; k < 6; ++k) EXPECT_LT(std::abs(f[k]), 1e-3) << "mode " << k + 1;
  const double b1 = 4.7300407449;
  const double expected = hz(b1 * b1 * std::sqrt(kSteel.EI / (kSteel.mass_per_length * std::pow(L, 4))));
  EXPECT_NEAR(f[6], expected, 1e-4 * expected);
  EXPECT_NEAR(f[7], expected, 1e-4 * expected);
}

TEST(ClosedForm, ShiftInvertAgreesWithDense) {
  const Structure s = straight_beam(10.0, 30, true);
  const auto a = frequencies(s, 10, EigenMethod::Dense);
  const auto b = frequencies(s, 10, EigenMethod::ShiftInvert);
  for (int k = 0; k < 10; ++k) EXPECT_NEAR(a[k], b[k], 1e-8 * a[k]);
}

TEST(ClosedForm, PendulumAndTautStringFromGravityPreload) {
  // A light cable hanging from a support with a heavy bob: the pendulum sqrt(g/L) and,
  // with the bob nearly fixed, the string modes n/(2L) sqrt(T/rho), all from the preload
  // the static solution puts into the geometric stiffness.
  const double L = 11.0, g = 32.174, bob = 50.0;
  const BeamSection cable{1e-3, 8.0, 3.312e6, 0.0116, 1.211e-4};
  Structure s;
  s.nodes = {{0, 0, L}, {0, 0, 0}};
  s.members.push_back({0, 1, cable, 40, "cable"});
  s.lumped_masses.push_back({1, bob, "bob"});
  s.supports = {0};
  s.gravity = {0, 0, -g};
  const auto f = frequencies(s, 8);
  const double m_c = cable.mass_per_length * L;
  // Pendulum with the cable's own mass: L_eff = L (bob + m_c/3) / (bob + m_c/2).
  const double Leff = L * (bob + m_c / 3) / (bob + m_c / 2);
  EXPECT_NEAR(f[0], hz(std::sqrt(g / Leff)), 2e-3 * f[0]);
  EXPECT_NEAR(f[1], f[0], 1e-6 * f[0]);
  const double T = (bob + m_c / 2) * g;  // mean tension
  const double string1 = std::sqrt(T / cable.mass_per_length) / (2 * L);
  // The string pair (two planes); the bounce on the cable's axial stiffness sits between.
  const double bounce = hz(std::sqrt(cable.EA / L / bob));
  EXPECT_NEAR(f[2], bounce, 0.01 * bounce);
  EXPECT_NEAR(f[3], string1, 0.01 * string1);
  EXPECT_NEAR(f[4], string1, 0.01 * string1);
}

TEST(ClosedForm, CompressionLowersAndTensionRaisesBending) {
  // Same cantilever, hanging (tension) or standing (compression) under gravity.
  Structure hang = straight_beam(10.0, 20, true), stand = straight_beam(10.0, 20, true);
  hang.nodes = stand.nodes = {{0, 0, 0}, {0, 0, -10}};
  hang.gravity = {0, 0, -32.174};
  stand.gravity = {0, 0, 32.174};
  const auto free = frequencies(straight_beam(10.0, 20, true), 1)[0];
  EXPECT_GT(frequencies(hang, 1)[0], free * 1.01);
  EXPECT_LT(frequencies(stand, 1)[0], free * 0.99);
}

TEST(InputErrors, ZeroLengthMemberIsRejectedWithItsField) {
  Structure s;
  s.nodes = {{0, 0, 0}, {0, 0, 0}};
  s.members.push_back({0, 1, kSteel, 2, "beam"});
  try {
    FloatingSystem fs(s, SystemOptions{});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field, "members[0]");
  }
}

TEST(InputErrors, GravityWithoutSupportIsRejected) {
  Structure s = straight_beam(10.0, 2, false);
  s.gravity = {0, 0, -32.174};
  FloatingSystem fs(s, SystemOptions{});
  EXPECT_THROW(modal_analysis(fs, ModalOptions{}), InputError);
}
