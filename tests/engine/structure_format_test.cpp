// The structure format's engine features against closed forms: unequal bending stiffnesses with
// an orientation, lumped rotary inertia and offsets, per-DOF supports, springs, end releases,
// rigid links, and the mechanism check.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/analysis/modal_analysis.hpp"
#include "engine/fem/mesh.hpp"
#include "engine/fem/structure_check.hpp"

using namespace scole;

namespace {

double hz(double omega) { return omega / (2 * kPi); }

BeamSection section(double EI, double GJ, double EA, double m, double Ixx_over_m = 1e-4) {
  BeamSection s;
  s.EI = EI;
  s.GJ = GJ;
  s.EA = EA;
  s.mass_per_length = m;
  s.Ixx_over_m = Ixx_over_m;
  return s;
}

ModalResult modes(const Structure& s, int count, EigenMethod method = EigenMethod::Dense) {
  FloatingSystem fs(s, SystemOptions{});
  ModalOptions opt;
  opt.eigen.count = count;
  opt.eigen.method = method;
  return modal_analysis(fs, opt);
}

std::vector<double> frequencies(const Structure& s, int count, EigenMethod method = EigenMethod::Dense) {
  std::vector<double> f;
  for (const auto& m : modes(s, count, method).modes) f.push_back(m.frequency_hz);
  return f;
}

double nearest(const std::vector<double>& f, double target) {
  double best = 1e300;
  for (double x : f) best = std::min(best, std::abs(x - target));
  return best;
}

// Direction (0 x, 1 y, 2 z) of the largest tip translation of a mode.
int tip_direction(const Mode& m, int tip) {
  int d;
  m.shape[tip].head<3>().cwiseAbs().maxCoeff(&d);
  return d;
}

constexpr double kB1 = 1.8751040687;  // first clamped-free root (beta L)

}  // namespace

TEST(StructureFormat, UnequalBendingStiffnessesGiveTwoFamiliesInTheOrientedPlanes) {
  // Cantilever along x, EI_y = 1000 (bending in the local x-z plane), EI_z = 4000 (x-y plane).
  const double L = 10, m = 0.01, EIy = 1000, EIz = 4000;
  for (bool oriented : {false, true}) {
    SCOPED_TRACE(oriented ? "local y = global z" : "default axes (local y = global y)");
    Structure s;
    s.nodes = {{0, 0, 0}, {L, 0, 0}};
    BeamSection sec = section(0, 1e4, 1e7, m);
    sec.EI_y = EIy;
    sec.EI_z = EIz;
    Member mem{0, 1, sec, 20, "beam"};
    if (oriented) mem.orientation = {0, 0, 1};
    s.members.push_back(mem);
    s.supports = {0};
    const ModalResult r = modes(s, 2);
    const double soft = hz(kB1 * kB1 * std::sqrt(EIy / (m * std::pow(L, 4))));
    const double stiff = hz(kB1 * kB1 * std::sqrt(EIz / (m * std::pow(L, 4))));
    EXPECT_NEAR(r.modes[0].frequency_hz, soft, 1e-4 * soft);
    EXPECT_NEAR(r.modes[1].frequency_hz, stiff, 1e-4 * stiff);
    // The soft family bends in the local x-z plane: global z by default, global y when local y = z
    // (then local z = x cross z = -y).
    EXPECT_EQ(tip_direction(r.modes[0], 1), oriented ? 1 : 2);
    EXPECT_EQ(tip_direction(r.modes[1], 1), oriented ? 2 : 1);
  }
}

TEST(StructureFormat, OrientationOfAnInclinedMemberIsMadeNormalToIt) {
  const Matrix3d R = beam_local_axes({0, 0, 0}, {1, 1, 0}, {0, 1, 0});
  EXPECT_NEAR(R.row(0).dot(R.row(1)), 0, 1e-15);
  EXPECT_NEAR(R(1, 1), std::sqrt(0.5), 1e-15);  // y hint made normal to x = (1,1,0)/sqrt2
  EXPECT_NEAR(R.row(2).dot(Vector3d(0, 0, 1)), 1, 1e-15);
  // No hint: the default rule (unchanged).
  EXPECT_TRUE(beam_local_axes({0, 0, 0}, {1, 0, 0}).isApprox(beam_local_axes({0, 0, 0}, {1, 0, 0}, Vector3d::Zero())));
}

TEST(StructureFormat, RotaryInertiaLowersBendingTowardTimoshenkoRayleigh) {
  // Rayleigh beam: rotary inertia lowers the bending frequencies, little for a slender beam's
  // first mode (r/L = 0.01) and more for higher modes.
  const double L = 10, m = 0.01;
  Structure eb;
  eb.nodes = {{0, 0, 0}, {L, 0, 0}};
  eb.members.push_back({0, 1, section(1000, 800, 1e7, m), 20, "beam"});
  eb.supports = {0};
  Structure rayleigh = eb;
  rayleigh.members[0].section.rotary_y = rayleigh.members[0].section.rotary_z = m * 0.01;  // r = 0.1 ft
  const auto f0 = frequencies(eb, 4), f1 = frequencies(rayleigh, 4);
  for (int k = 0; k < 4; ++k) EXPECT_LT(f1[k], f0[k]);
  EXPECT_LT((f0[0] - f1[0]) / f0[0], 1e-3);
  EXPECT_GT((f0[2] - f1[2]) / f0[2], (f0[0] - f1[0]) / f0[0]);
}

TEST(StructureFormat, TipMassRotaryInertiaGivesTheTorsionPendulum) {
  // A light cantilever with a tip inertia J about its axis: sqrt(GJ / (L J_eff)), J_eff = J plus a
  // third of the member's own torsional inertia (Rayleigh, linear twist).
  const double L = 10, GJ = 500, J = 2, M = 1, EI = 1e5, m = 1e-3, Ixx_over_m = 1e-2;
  for (bool full_tensor : {false, true}) {
    Structure s;
    s.nodes = {{0, 0, 0}, {L, 0, 0}};
    s.members.push_back({0, 1, section(EI, GJ, 1e8, m, Ixx_over_m), 8, "beam"});
    s.supports = {0};
    LumpedMass tip{1, M, "tip"};
    tip.inertia = Vector3d(J, 1.5, 1.5).asDiagonal();
    if (full_tensor) {  // the same body, its principal axes turned about x: same torsion
      const Matrix3d Q = Eigen::AngleAxisd(0.3, Vector3d::UnitX()).toRotationMatrix();
      tip.inertia = Q * tip.inertia * Q.transpose();
    }
    s.lumped_masses.push_back(tip);
    const auto f = frequencies(s, 6);
    const double torsion = hz(std::sqrt(GJ / (L * (J + m * L * Ixx_over_m / 3))));
    EXPECT_LT(nearest(f, torsion), 1e-6 * torsion);
  }
}

TEST(StructureFormat, OffsetMassMatrixIsTheRigidTransformOfAPointMass) {
  const Vector3d r(0.3, -0.2, 0.5);
  const Matrix3d J = Vector3d(1, 2, 2.5).asDiagonal();
  Eigen::Matrix<double, 6, 6> T = Eigen::Matrix<double, 6, 6>::Identity(), D = Eigen::Matrix<double, 6, 6>::Zero();
  T.block<3, 3>(0, 3) = -skew(r);  // u_c = u + theta x r
  D.block<3, 3>(0, 0) = 3.0 * Matrix3d::Identity();
  D.block<3, 3>(3, 3) = J;
  EXPECT_TRUE(offset_mass_matrix(3.0, J, r).isApprox(T.transpose() * D * T, 1e-14));
}

TEST(StructureFormat, OffsetMassUnderGravityAddsItsMomentToTheTipDeflection) {
  // Cantilever along x, tip mass M at offset d beyond the tip: tip deflection
  // P L^3 / (3 EI) + (P d) L^2 / (2 EI), P = M g.
  const double L = 8, EI = 2000, M = 2, d = 1.5, g = 32.174;
  Structure s;
  s.nodes = {{0, 0, 0}, {L, 0, 0}};
  s.members.push_back({0, 1, section(EI, 1500, 1e9, 1e-9), 4, "beam"});
  s.supports = {0};
  LumpedMass tip{1, M, "tip"};
  tip.offset = {d, 0, 0};
  s.lumped_masses.push_back(tip);
  s.gravity = {0, 0, -g};
  const ModalResult r = modes(s, 2);
  const double P = M * g, expected = P * std::pow(L, 3) / (3 * EI) + P * d * L * L / (2 * EI);
  EXPECT_NEAR(-r.deflection[1](2), expected, 1e-6 * expected);
}

TEST(StructureFormat, SpringsToGroundAndBetweenNodesAddToTheClosedForms) {
  // Light cantilevers with tip masses M: beam stiffness kb = 3 EI / L^3, and (Rayleigh, the static
  // tip-load shape) 33/140 of the member's mass added to the tip; torsion: a third of its inertia.
  const double L = 6, EI = 900, M = 0.5, k = 40, kr = 30, J = 0.2, GJ = 100, m = 1e-3, r2 = 1e-2;
  const double kb = 3 * EI / std::pow(L, 3), Me = M + 33.0 / 140 * m * L, Je = J + m * L * r2 / 3;
  {
    Structure s;
    s.nodes = {{0, 0, 0}, {L, 0, 0}};
    s.members.push_back({0, 1, section(EI, GJ, 1e8, m, r2), 8, "beam"});
    s.supports = {0};
    LumpedMass tip{1, M, "tip"};
    tip.inertia = Vector3d(J, 0, 0).asDiagonal();
    s.lumped_masses.push_back(tip);
    Spring sp;
    sp.a = 1;
    sp.stiffness = {0, k, 0, kr, 0, 0};  // ky and a torsion spring krx to the ground
    s.springs.push_back(sp);
    const auto f = frequencies(s, 4);
    const double fz = hz(std::sqrt(kb / Me)), fy = hz(std::sqrt((kb + k) / Me)), ft = hz(std::sqrt((GJ / L + kr) / Je));
    // Rayleigh's estimate is an upper bound within (m L / M)^2 ~ 1e-4 here.
    EXPECT_LT(nearest(f, fz), 1e-5 * fz);
    EXPECT_LT(nearest(f, fy), 1e-5 * fy);
    EXPECT_LT(nearest(f, ft), 1e-5 * ft);
  }
  {
    // Two parallel cantilevers, tips joined by a spring in z: in phase sqrt(kb/M), out of phase
    // sqrt((kb + 2k)/M).
    Structure s;
    s.nodes = {{0, 0, 0}, {L, 0, 0}, {0, 1, 0}, {L, 1, 0}};
    s.members.push_back({0, 1, section(EI, GJ, 1e8, m, r2), 8, "a"});
    s.members.push_back({2, 3, section(EI, GJ, 1e8, m, r2), 8, "b"});
    s.supports = {0, 2};
    s.lumped_masses.push_back({1, M, "a"});
    s.lumped_masses.push_back({3, M, "b"});
    Spring sp;
    sp.a = 1;
    sp.b = 3;
    sp.stiffness = {0, 0, k, 0, 0, 0};
    s.springs.push_back(sp);
    const auto f = frequencies(s, 4);
    const double in = hz(std::sqrt(kb / Me)), out = hz(std::sqrt((kb + 2 * k) / Me));
    EXPECT_LT(nearest(f, in), 1e-5 * in);
    EXPECT_LT(nearest(f, out), 1e-5 * out);
  }
}

TEST(StructureFormat, PinnedPinnedBeamFromReleasesAndFromPerDofSupports) {
  // pi^2 sqrt(EI / (m L^4)) / 2 pi, in both planes.
  const double L = 12, EI = 1648, m = 0.01391;
  const double expected = hz(kPi * kPi * std::sqrt(EI / (m * std::pow(L, 4))));
  Structure released;
  released.nodes = {{0, 0, 0}, {L, 0, 0}};
  Member mem{0, 1, section(EI, 1263, 3.97e6, m), 20, "beam"};
  mem.releases_from = mem.releases_to = release_bit(4) | release_bit(5);
  released.members.push_back(mem);
  released.supports = {0, 1};
  const auto f = frequencies(released, 2);
  EXPECT_NEAR(f[0], expected, 1e-4 * expected);
  EXPECT_NEAR(f[1], expected, 1e-4 * expected);

  Structure pinned;
  pinned.nodes = released.nodes;
  pinned.members.push_back({0, 1, section(EI, 1263, 3.97e6, m), 20, "beam"});
  pinned.dof_supports = {{0, 0x0f}, {1, 0x06}};  // ux uy uz rx | uy uz
  const auto g = frequencies(pinned, 2);
  EXPECT_NEAR(g[0], expected, 1e-4 * expected);
  EXPECT_NEAR(g[1], expected, 1e-4 * expected);
  EXPECT_TRUE(mechanism_dofs(released).empty());
  EXPECT_TRUE(mechanism_dofs(pinned).empty());
}

TEST(StructureFormat, ReleaseMapCondensesTheMomentOut) {
  const BeamSection s = section(100, 80, 1e5, 0.01);
  const Matrix12d K = beam_local_stiffness(s, 2.0);
  const Matrix12d T = release_map(K, 0, release_bit(5));
  const Matrix12d Kc = T.transpose() * K * T;
  // Propped cantilever in the x-y plane: tip lateral stiffness 3 EI / L^3 with rz_b released.
  Vector12d d = Vector12d::Zero();
  d(6 + 1) = 1.0;
  EXPECT_NEAR(d.dot(Kc * d), 3 * 100 / 8.0, 1e-12);
  EXPECT_NEAR(Kc.row(11).norm(), 0.0, 1e-12);
  EXPECT_NEAR((Kc - Kc.transpose()).norm(), 0.0, 1e-9);
}

TEST(StructureFormat, RigidLinkMatchesAVeryStiffMember) {
  // A cantilever whose tip carries, through a 2 ft arm sideways and up, a mass with inertia.
  const double L = 8;
  auto base = [&] {
    Structure s;
    s.nodes = {{0, 0, 0}, {L, 0, 0}, {L, 1.2, 1.6}};
    s.members.push_back({0, 1, section(1200, 900, 3e6, 0.012), 16, "beam"});
    s.supports = {0};
    LumpedMass m{2, 0.8, "payload"};
    m.inertia = Vector3d(0.1, 0.2, 0.3).asDiagonal();
    s.lumped_masses.push_back(m);
    return s;
  };
  Structure linked = base();
  linked.links.push_back({1, 2, kAllDofs});
  Structure stiff = base();
  stiff.members.push_back({1, 2, section(1200 * 1e5, 900 * 1e5, 3e6 * 1e5, 1e-9), 1, "arm"});
  const auto a = frequencies(linked, 6), b = frequencies(stiff, 6);
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(a[k], b[k], 1e-4 * b[k]) << "mode " << k + 1;
  // The same mass as an offset mass on the tip: identical to the link.
  Structure offset = base();
  offset.nodes.pop_back();
  offset.lumped_masses[0].node = 1;
  offset.lumped_masses[0].offset = {0, 1.2, 1.6};
  const auto c = frequencies(offset, 6);
  // The same matrices up to rounding; the dense solver resolves the lowest eigenvalues to ~eps
  // times the largest (axial, ~1e10 rad^2/s^2), 1e-7 relative here.
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(a[k], c[k], 1e-6 * c[k]) << "mode " << k + 1;
}

TEST(StructureFormat, MechanismCheckReportsTheFreeDofsOnly) {
  const BeamSection sec = section(1000, 800, 1e6, 0.01);
  Structure cantilever;
  cantilever.nodes = {{0, 0, 0}, {5, 0, 0}, {10, 0, 0}};
  cantilever.members = {{0, 1, sec, 1, "a"}, {1, 2, sec, 1, "b"}};
  cantilever.supports = {0};
  EXPECT_TRUE(mechanism_dofs(cantilever).empty());
  // Free-floating: its 6 rigid-body modes are no mechanism.
  Structure floating = cantilever;
  floating.supports.clear();
  EXPECT_TRUE(mechanism_dofs(floating).empty());
  // Both members release every moment at node 1: the node's rotations are held by nothing,
  // and the outer member hinges there (a mechanism about y and z).
  Structure hinged = cantilever;
  hinged.members[0].releases_to = release_bit(3) | release_bit(4) | release_bit(5);
  hinged.members[1].releases_from = release_bit(3) | release_bit(4) | release_bit(5);
  const auto free = mechanism_dofs(hinged);
  ASSERT_GE(free.size(), 3u);
  std::vector<int> node1;
  for (const auto& f : free)
    if (f.node == 1) node1.push_back(f.dof);
  EXPECT_EQ(node1, (std::vector<int>{3, 4, 5}));
  // Translations pinned at both ends only: the beam spins about its axis (one free DOF, an rx).
  Structure spinning;
  spinning.nodes = {{0, 0, 0}, {10, 0, 0}};
  spinning.members = {{0, 1, sec, 1, "a"}};
  spinning.dof_supports = {{0, 0x07}, {1, 0x06}};
  const auto spin = mechanism_dofs(spinning);
  ASSERT_EQ(spin.size(), 1u);
  EXPECT_EQ(spin[0].dof, 3);
}

TEST(StructureFormat, PiecesAndCoincidentNodes) {
  const BeamSection sec = section(1000, 800, 1e6, 0.01);
  Structure s;
  s.nodes = {{0, 0, 0}, {5, 0, 0}, {5, 0, 0}, {10, 0, 0}};
  s.members = {{0, 1, sec, 1, "a"}, {2, 3, sec, 1, "b"}};
  EXPECT_EQ(structure_pieces(s).size(), 2u);
  ASSERT_TRUE(coincident_nodes(s, 1e-3).has_value());
  EXPECT_EQ(*coincident_nodes(s, 1e-3), std::make_pair(1, 2));
  s.links.push_back({1, 2, kAllDofs});
  EXPECT_EQ(structure_pieces(s).size(), 1u);
  EXPECT_FALSE(coincident_nodes(s, 1e-3).has_value());
}

TEST(StructureFormat, MechanismCheckRaisesNoFalseAlarmOnALargeFrame) {
  // A 200-member helix of the lab's mast tube (members 0.54 ft, 1200 DOFs): clamped, and
  // free-floating; neither is a mechanism. (A stiffness singular to working precision is reported
  // like one: e.g. 1000 slack elements of the lab cable, EI/(EA L^2) ~ 1e-8, docs/structure-format.md.)
  const BeamSection tube = section(1648.0, 1263.0, 3.9714e6, 0.01391, 8.302e-4);
  Structure helix;
  for (int i = 0; i <= 200; ++i) helix.nodes.push_back({10 * std::cos(0.05 * i), 10 * std::sin(0.05 * i), 0.2 * i});
  for (int i = 0; i < 200; ++i) helix.members.push_back({i, i + 1, tube, 1, "tube"});
  helix.supports = {0};
  EXPECT_TRUE(mechanism_dofs(helix).empty());
  helix.supports.clear();
  EXPECT_TRUE(mechanism_dofs(helix).empty());
  // A ball joint in its middle (every moment released on both sides of node 100): the node's
  // rotations (held by nothing) and the outer half's swing about it.
  helix.supports = {0};
  const ReleaseMask ball = release_bit(3) | release_bit(4) | release_bit(5);
  helix.members[99].releases_to = ball;
  helix.members[100].releases_from = ball;
  const auto free = mechanism_dofs(helix);
  ASSERT_EQ(free.size(), 6u);
  EXPECT_EQ(free[0].node, 100);
  EXPECT_EQ(free[0].dof, 3);
}
