// Modes of any structure: rigid-body modes reported as exact zeros, descriptions of rigid and
// elastic modes, the automatic element count and the mode count limit (issue 10, modes side).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "engine/analysis/element_count.hpp"
#include "engine/analysis/lab_cases.hpp"
#include "engine/analysis/modal_analysis.hpp"
#include "engine/common/errors.hpp"

using namespace scole;

namespace {

const BeamSection kSteel{1648.0, 1263.0, 3.9714e6, 0.01391, 8.302e-4};  // the SCOLE mast tube

double hz(double omega) { return omega / (2 * kPi); }
bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

Structure beam(const Vector3d& a, const Vector3d& b, int elements, bool clamped, BeamSection s = kSteel) {
  Structure st;
  st.nodes = {a, b};
  st.members.push_back({0, 1, s, elements, "beam"});
  if (clamped) st.supports = {0};
  return st;
}

Structure tetrahedron(double L, int elements) {
  Structure s;
  s.nodes = {{0, 0, 0}, {L, 0, 0}, {L / 2, L * std::sqrt(3.0) / 2, 0}, {L / 2, L * std::sqrt(3.0) / 6, L * std::sqrt(2.0 / 3.0)}};
  for (int a = 0; a < 4; ++a)
    for (int b = a + 1; b < 4; ++b) s.members.push_back({a, b, kSteel, elements, "strut"});
  return s;
}

ModalResult modes(const Structure& s, int count, EigenMethod method = EigenMethod::Auto) {
  const FloatingSystem fs(s, SystemOptions{});
  ModalOptions opt;
  opt.eigen.count = count;
  opt.eigen.method = method;
  return modal_analysis(fs, opt);
}

}  // namespace

// Rigid-body modes: today's threshold was relative to the largest mode returned, so with count <= 6
// (all rigid) the round-off came out as negative frequencies and "stable": false.
TEST(RigidModes, FreeStructuresReportExactZerosWhateverTheCount) {
  const double L = 10.0;
  const double f7 = hz(4.7300407449 * 4.7300407449 * std::sqrt(kSteel.EI / (kSteel.mass_per_length * std::pow(L, 4))));
  for (EigenMethod method : {EigenMethod::Dense, EigenMethod::ShiftInvert, EigenMethod::Auto})
    for (int count : {3, 6, 8}) {
      SCOPED_TRACE("count " + std::to_string(count) + " method " + std::to_string(static_cast<int>(method)));
      for (const Structure& s : {beam({0, 0, 0}, {L, 0, 0}, 20, false), tetrahedron(L, 6)}) {
        const ModalResult r = modes(s, count, method);
        ASSERT_EQ(static_cast<int>(r.modes.size()), count);
        for (int k = 0; k < std::min(count, 6); ++k) {
          EXPECT_EQ(r.modes[k].frequency_hz, 0.0) << "mode " << k + 1;
          EXPECT_EQ(r.modes[k].eigenvalue, 0.0);
          EXPECT_TRUE(r.modes[k].stable);
          EXPECT_TRUE(r.modes[k].rigid);
          EXPECT_TRUE(has(r.modes[k].description, "rigid-body")) << r.modes[k].description;
        }
        if (count > 6) {
          EXPECT_GT(r.modes[6].frequency_hz, 1.0);
          EXPECT_FALSE(r.modes[6].rigid);
        }
        EXPECT_GT(r.rigid_threshold, 0.0);
      }
      if (count > 6) {
        const ModalResult r = modes(beam({0, 0, 0}, {L, 0, 0}, 20, false), count, method);
        EXPECT_NEAR(r.modes[6].frequency_hz, f7, 1e-4 * f7);  // free-free beam 4.730^2 sqrt(EI/mL^4)/2pi
      }
    }
}

TEST(RigidModes, ThresholdIsTheStructuresOwnScaleNotTheLargestModeReturned) {
  // The first elastic mode of a long, soft free beam is far below its highest modes, yet far
  // above the round-off scale: it stays elastic for every count.
  Structure s = beam({0, 0, 0}, {100, 0, 0}, 40, false, {1.0, 1.0, 4e4, 0.01, 1e-4});
  const ModalResult r = modes(s, 7, EigenMethod::Dense);
  const double f7 = hz(4.7300407449 * 4.7300407449 * std::sqrt(1.0 / (0.01 * 1e8)));
  EXPECT_NEAR(r.modes[6].frequency_hz, f7, 1e-3 * f7);
  EXPECT_FALSE(r.modes[6].rigid);
  EXPECT_LT(r.rigid_threshold, 1e-2 * r.modes[6].eigenvalue);  // measured 2.4e-3
}

TEST(ModeDescriptions, FreeFreeRigidModesNameTheirAxis) {
  const ModalResult r = modes(beam({0, 0, 0}, {10, 0, 0}, 10, false), 8, EigenMethod::Dense);
  EXPECT_EQ(r.modes[0].description, "rigid-body translation along x");
  EXPECT_EQ(r.modes[1].description, "rigid-body translation along y");
  EXPECT_EQ(r.modes[2].description, "rigid-body translation along z");
  EXPECT_EQ(r.modes[3].description, "rigid-body rotation about x through (5, 0, 0)");
  EXPECT_EQ(r.modes[4].description, "rigid-body rotation about y through (5, 0, 0)");
  EXPECT_EQ(r.modes[5].description, "rigid-body rotation about z through (5, 0, 0)");
  // The rigid vectors stay mass-normalised eigenvectors.
  const FloatingSystem fs(beam({0, 0, 0}, {10, 0, 0}, 10, false), SystemOptions{});
  const LinearSystem lin = fs.linearize(r.static_state);
  const Eigen::MatrixXd X = r.vectors;
  EXPECT_LT((X.transpose() * (lin.M * X) - Eigen::MatrixXd::Identity(8, 8)).norm(), 1e-9);
  for (int k = 0; k < 6; ++k) EXPECT_LT((lin.K * X.col(k)).norm(), 1e-6 * (lin.M * X.col(k)).norm() * r.modes[7].eigenvalue);
  // A free tetrahedron: translations first, then rotations, each with its axis.
  const ModalResult t = modes(tetrahedron(10, 4), 6);
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(has(t.modes[k].description, "translation along")) << t.modes[k].description;
  for (int k = 3; k < 6; ++k) EXPECT_TRUE(has(t.modes[k].description, "rotation about")) << t.modes[k].description;
}

TEST(ModeDescriptions, CantileverBendingNamesThePlane) {
  // An inclined cantilever: the two bending planes of a round tube are one degenerate pair; each
  // mode is put in one plane and says which (local y is horizontal here, local z vertical).
  const Structure s = beam({0, 0, 0}, {6, 6, 0}, 12, true);
  const ModalResult r = modes(s, 4);
  EXPECT_TRUE(has(r.modes[0].description, "local x-y plane")) << r.modes[0].description;
  EXPECT_TRUE(has(r.modes[1].description, "local x-z plane")) << r.modes[1].description;
  EXPECT_TRUE(has(r.modes[2].description, "local x-y plane")) << r.modes[2].description;
  EXPECT_TRUE(has(r.modes[3].description, "local x-z plane")) << r.modes[3].description;
  // The x-z mode moves vertically only.
  double lateral = 0, vertical = 0;
  for (const NodalVector& d : r.modes[1].shape) {
    lateral += d.head<2>().squaredNorm();
    vertical += d(2) * d(2);
  }
  EXPECT_LT(lateral, 1e-12 * vertical);
}

TEST(ModeDescriptions, TorsionAndAxialModesAreNamed) {
  // A torsionally soft member: its first mode is torsion at (pi/2L) sqrt(GJ / (m r^2)).
  BeamSection soft_torsion = kSteel;
  soft_torsion.GJ = 5.0;
  soft_torsion.Ixx_over_m = 0.1;
  const double L = 10.0;
  const ModalResult t = modes(beam({0, 0, 0}, {L, 0, 0}, 20, true, soft_torsion), 3);
  const double ft = hz(kPi / (2 * L) * std::sqrt(5.0 / (kSteel.mass_per_length * 0.1)));
  EXPECT_NEAR(t.modes[0].frequency_hz, ft, 2e-3 * ft);
  EXPECT_TRUE(has(t.modes[0].description, "torsion")) << t.modes[0].description;
  EXPECT_TRUE(has(t.modes[1].description, "bending")) << t.modes[1].description;
  // An axially soft member: the bending pair, then the axial mode (pi/2L) sqrt(EA/m).
  BeamSection soft_axial = kSteel;
  soft_axial.EA = 1000.0;
  const ModalResult a = modes(beam({0, 0, 0}, {L, 0, 0}, 20, true, soft_axial), 3);
  const double fa = hz(kPi / (2 * L) * std::sqrt(1000.0 / kSteel.mass_per_length));
  EXPECT_NEAR(a.modes[2].frequency_hz, fa, 2e-3 * fa);
  EXPECT_EQ(a.modes[2].description, "member group 'beam': axial");
}

TEST(ModeDescriptions, TheGroupHoldingTheStrainEnergyIsNamed) {
  // A stiff post with a soft boom on top: the first modes bend the boom.
  Structure s;
  s.nodes = {{0, 0, 0}, {0, 0, 5}, {8, 0, 5}};
  BeamSection post = kSteel;
  post.EI *= 100;
  BeamSection boom = kSteel;
  boom.EI *= 0.1;
  s.members.push_back({0, 1, post, 8, "post"});
  s.members.push_back({1, 2, boom, 8, "boom"});
  s.supports = {0};
  const ModalResult r = modes(s, 2);
  for (int k = 0; k < 2; ++k) {
    EXPECT_TRUE(has(r.modes[k].description, "member group 'boom' (")) << r.modes[k].description;
    EXPECT_TRUE(has(r.modes[k].description, "bending")) << r.modes[k].description;
  }
}

TEST(ModeDescriptions, PreloadedPendulumSaysSo) {
  const BeamSection cable{1e-3, 8.0, 3.312e6, 0.0116, 1.211e-4};
  Structure s;
  s.nodes = {{0, 0, 11}, {0, 0, 0}};
  s.members.push_back({0, 1, cable, 20, "cable"});
  s.lumped_masses.push_back({1, 50.0, "bob"});
  s.supports = {0};
  s.gravity = {0, 0, -32.174};
  const ModalResult r = modes(s, 1);
  EXPECT_TRUE(has(r.modes[0].description, "gravity preload")) << r.modes[0].description;
}

TEST(ElementCount, AutomaticCountConvergesTheRequestedModes) {
  // A 9-ft cantilever (the mast tube), 10 modes: mode 9 is the 5th bending mode. Four elements
  // per member (the former fixed default) put it 14 % high.
  const double L = 9.0, b5 = 14.1371654913;
  const double f9 = hz(b5 * b5 * std::sqrt(kSteel.EI / (kSteel.mass_per_length * std::pow(L, 4))));
  ModalOptions opt;
  opt.eigen.count = 10;
  const ConvergedModes a = modes_with_converged_mesh(beam({0, 0, 0}, {L, 0, 0}, kAutoElements, true), SystemOptions{}, opt);
  EXPECT_TRUE(a.choice.automatic);
  EXPECT_TRUE(a.choice.converged);
  EXPECT_NEAR(a.result.modes[8].frequency_hz, f9, 0.005 * f9);
  EXPECT_NEAR(a.result.modes[8].frequency_hz, f9, 0.001 * f9);  // the criterion's own aim
  EXPECT_LE(a.choice.per_member[0], 40);                        // and not wastefully fine
  // An explicit count is honoured as given.
  const ConvergedModes e = modes_with_converged_mesh(beam({0, 0, 0}, {L, 0, 0}, 4, true), SystemOptions{}, opt);
  EXPECT_FALSE(e.choice.automatic);
  EXPECT_EQ(e.choice.per_member, std::vector<int>{4});
  EXPECT_EQ(e.choice.solves, 1);
  EXPECT_GT(e.result.modes[8].frequency_hz, 1.10 * f9);
  // Every bending pair below it converged too.
  const double betas[] = {1.8751040687, 4.6940911330, 7.8547574382, 10.9955407349, b5};
  for (int k = 0; k < 5; ++k) {
    const double f = hz(betas[k] * betas[k] * std::sqrt(kSteel.EI / (kSteel.mass_per_length * std::pow(L, 4))));
    EXPECT_NEAR(a.result.modes[2 * k].frequency_hz, f, 1e-3 * f) << "bending " << k + 1;
  }
}

TEST(ElementCount, CriterionFollowsTheWavelength) {
  const Member m{0, 1, kSteel, kAutoElements, "beam"};
  // k = (w^2 m / EI)^(1/4); n = L k / 1 for bending (axial and torsion waves are longer here).
  const double w = 500.0, k = std::pow(w * w * kSteel.mass_per_length / kSteel.EI, 0.25);
  EXPECT_EQ(elements_for_frequency(m, 9.0, w), static_cast<int>(std::ceil(9.0 * k)));
  EXPECT_EQ(elements_for_frequency(m, 9.0, 0.0), 1);
  EXPECT_EQ(elements_for_frequency(m, 9.0, 1e12), kMaxElementsPerMember);
}

TEST(ModeCount, MoreModesThanDegreesOfFreedomIsAnInputErrorNamingCount) {
  // One element, free: 12 degrees of freedom.
  const Structure s = beam({0, 0, 0}, {10, 0, 0}, 1, false);
  EXPECT_EQ(modes(s, 12).modes.size(), 12u);
  try {
    modes(s, 13);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field, "count");
    EXPECT_TRUE(has(e.what(), "12 degrees of freedom")) << e.what();
  }
  // An automatic mesh grows until it has enough.
  ModalOptions opt;
  opt.eigen.count = 40;
  const ConvergedModes a = modes_with_converged_mesh(beam({0, 0, 0}, {10, 0, 0}, kAutoElements, false), SystemOptions{}, opt);
  EXPECT_EQ(a.result.modes.size(), 40u);
}

TEST(RigidModes, LabCasesKeepTheirModesFarAboveTheThreshold) {
  // The laboratory SCOLE (suspended, weightless, clamped): the threshold zeroes the same modes as
  // the former one (the golden results are unchanged), the elastic ones 1e3 times above it.
  for (LabCase c : {LabCase::Actual, LabCase::ZeroGravity, LabCase::MasslessCable, LabCase::Cantilever}) {
    const LabCaseModel m = build_lab_case(c, lab_defaults(), SystemOptions{}, 0.0, JointPlacement::Table3);
    const FloatingSystem fs(m.structure, m.options);
    ModalOptions opt = m.modal;
    opt.eigen.count = 12;
    const ModalResult r = modal_analysis(fs, opt);
    double lowest_elastic = 1e300;
    for (const Mode& md : r.modes)
      if (!md.rigid) lowest_elastic = std::min(lowest_elastic, std::abs(md.eigenvalue));
    EXPECT_LT(r.rigid_threshold, 1e-3 * lowest_elastic) << lab_case_name(c);
    const int rigid = static_cast<int>(std::count_if(r.modes.begin(), r.modes.end(), [](const Mode& md) { return md.rigid; }));
    // Suspended: yaw about the cable is free; weightless: all six; the cantilever: none.
    EXPECT_EQ(rigid, c == LabCase::ZeroGravity ? 6 : c == LabCase::Cantilever ? 0 : 1) << lab_case_name(c);
  }
}
