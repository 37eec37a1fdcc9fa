// Stability of the suspended structure: a rigid pendulum in closed form, symmetry, the
// paper's Fig. 10 ranges, and joint placement.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "engine/analysis/lab_cases.hpp"
#include "engine/analysis/stability.hpp"
#include "engine/model/lab_data.hpp"

using namespace scole;

namespace {

// A rigid body hanging from a joint B at the origin, its mass centre at `c`.
Structure rigid_pendulum(const Vector3d& c, double mass, const Matrix3d& inertia_cm) {
  Structure s;
  s.nodes = {{0, 0, 0}};
  RigidBody b;
  b.mass = mass;
  b.mass_center = c;
  b.inertia_about_center = inertia_cm;
  b.reference_point = Vector3d::Zero();
  s.body = b;
  s.gravity = {0, 0, -32.174};
  return s;
}

Matrix3d inertia_about(const Matrix3d& Icm, double m, const Vector3d& r) {
  return Icm + m * (r.squaredNorm() * Matrix3d::Identity() - r * r.transpose());
}

}  // namespace

TEST(RigidPendulum, EigenvaluesAreMgdOverIAndSignFollowsTheJoint) {
  const Matrix3d Icm = Vector3d(60, 80, 90).asDiagonal();
  for (double d : {0.01, -0.01}) {  // mass centre below (stable) or above (unstable) the joint
    const Vector3d c(0, 0, -d);
    FloatingSystem fs(rigid_pendulum(c, 23.884, Icm), SystemOptions{});
    const auto lam = rotational_eigenvalues(fs, fs.solve_held(Matrix3d::Identity()));
    const Matrix3d IB = inertia_about(Icm, 23.884, c);
    const double k = 23.884 * 32.174 * d;
    std::vector<double> expected = {0.0, k / IB(0, 0), k / IB(1, 1)};
    std::sort(expected.begin(), expected.end());
    ASSERT_EQ(lam.size(), 3u);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(lam[i], expected[i], 1e-9);
  }
}

TEST(RigidPendulum, HeldAtAnAngleTheStiffnessFollowsCosine) {
  // Held by a shuttle-fixed moment at roll theta: eigenvalues {0, mgd cos(theta)/I ...}, so the
  // stability boundary of a rigid pendulum is |theta| = 90 deg.
  const Matrix3d Icm = Vector3d(70, 70, 90).asDiagonal();
  const Vector3d c(0, 0, -0.02);
  FloatingSystem fs(rigid_pendulum(c, 20.0, Icm), SystemOptions{});
  StabilityOptions o;
  o.roll_from_deg = -120;
  o.roll_to_deg = 120;
  o.step_deg = 5;
  o.bending = false;
  const StabilityResult r = stability_sweep(fs, o);
  ASSERT_EQ(r.stable_ranges_deg.size(), 1u);
  EXPECT_NEAR(r.stable_ranges_deg[0].first, -90, 1e-9);
  EXPECT_NEAR(r.stable_ranges_deg[0].second, 90, 1e-9);
  // Held rigid-body stiffness mgd cos(theta) about the swing axis.
  const StaticState st = fs.solve_held(Eigen::AngleAxisd(deg2rad(30.0), Vector3d::UnitX()).toRotationMatrix());
  EXPECT_NEAR(fs.rotational_stiffness(st)(0, 0), 20.0 * 32.174 * 0.02 * std::cos(deg2rad(30.0)), 1e-9);
  EXPECT_NEAR(st.holding_moment.x(), 20.0 * 32.174 * 0.02 * std::sin(deg2rad(30.0)), 1e-9);
}

TEST(LabStability, QuasiStaticEigenvaluesMatchTheFullModesAtEquilibrium) {
  const LabCaseModel m = build_lab_case(LabCase::Actual, lab_defaults(), SystemOptions{}, 0, JointPlacement::Table3);
  FloatingSystem fs(m.structure, m.options);
  const StaticState st = fs.solve_free();
  const auto lam = rotational_eigenvalues(fs, st);
  ModalOptions mo;
  mo.eigen.count = 3;
  const ModalResult r = modal_analysis(fs, mo);
  EXPECT_NEAR(lam[0], 0.0, 1e-9);
  for (int i = 1; i < 3; ++i) EXPECT_NEAR(lam[i], r.modes[i].eigenvalue, 0.01 * r.modes[i].eigenvalue);
}

TEST(LabStability, SymmetricStructureGivesSymmetricSweep) {
  // Hub straight ahead of the mast (+x): the structure is symmetric about x_O z_O, so a
  // roll sweep (about x_O) is symmetric.
  LabParams p = lab_defaults();
  p.hub_angle_deg = 0.0;
  p.joint_y = lab::kUniversalJoint.y();
  const LabCaseModel m = build_lab_case(LabCase::Actual, p, SystemOptions{}, 0, JointPlacement::AboveTrueMassCenter);
  // Symmetric about y = y_mast only if the mast sits at the joint's y; place both on y = 0.
  Structure s = m.structure;
  const double dy = s.nodes[s.node_tags.at("mast_base")].y();
  for (auto& n : s.nodes) n.y() -= dy;
  s.body->reference_point.y() = 0;
  s.body->mass_center.y() = 0;
  s.body->inertia_about_center(0, 1) = s.body->inertia_about_center(1, 0) = 0;
  s.body->inertia_about_center(1, 2) = s.body->inertia_about_center(2, 1) = 0;
  FloatingSystem fs(s, m.options);
  StabilityOptions o;
  o.roll_from_deg = -60;
  o.roll_to_deg = 60;
  o.step_deg = 30;
  const StabilityResult r = stability_sweep(fs, o);
  const size_t n = r.points.size();
  for (size_t i = 0; i < n / 2; ++i) {
    for (size_t k = 0; k < 3; ++k)
      EXPECT_NEAR(r.points[i].eigenvalues[k], r.points[n - 1 - i].eigenvalues[k], 1e-7 + 1e-6 * std::abs(r.points[i].eigenvalues[k]));
    EXPECT_NEAR(r.points[i].bending_hz[0], r.points[n - 1 - i].bending_hz[0], 1e-6);
  }
}

TEST(LabStability, PaperFig10Ranges) {
  // Paper: z_B2 stable for -35 < roll < 20 deg; z_B1 unstable at 0 deg; z_B3 > z_B2 wider.
  // Tolerances: 15 deg on each end of the z_B2 range (ours: -46, 34); the critical height at
  // 0 deg within 1 mm of the paper's bracket [z_B1, z_B2] (ours: 0.490648, 1.4e-5 ft below z_B1).
  auto system = [](double zB) {
    LabParams p = lab_defaults();
    p.joint_z = zB;
    const LabCaseModel m = build_lab_case(LabCase::Actual, p, SystemOptions{}, 0, JointPlacement::Table3);
    return FloatingSystem(m.structure, m.options);
  };
  auto sweep = [&](double zB) {
    StabilityOptions o;
    o.roll_from_deg = -90;
    o.roll_to_deg = 90;
    o.step_deg = 1;
    o.bending = false;
    return stability_sweep(system(zB), o);
  };
  const StabilityResult b2 = sweep(0.493662);
  ASSERT_EQ(b2.stable_ranges_deg.size(), 1u);
  EXPECT_NEAR(b2.stable_ranges_deg[0].first, -35, 15);
  EXPECT_NEAR(b2.stable_ranges_deg[0].second, 20, 15);
  EXPECT_GT(-b2.stable_ranges_deg[0].first, b2.stable_ranges_deg[0].second);  // asymmetric like the paper's
  const FloatingSystem fs1 = system(0.490662);
  const JointProposal jp = place_joint(fs1, Matrix3d::Identity(), 0.0);
  const double critical = jp.mass_center.z() + jp.critical_margin;
  EXPECT_GT(critical, 0.490662 - 0.0033);
  EXPECT_LT(critical, 0.493662);
  const StabilityResult b1 = sweep(0.490662);
  double width = 0;
  for (const auto& [a, b] : b1.stable_ranges_deg) width += b - a;
  EXPECT_LT(width, 30.0);  // z_B1 is (nearly) unstable: a narrow range at most
  const StabilityResult b3 = sweep(0.497);
  EXPECT_LT(b3.stable_ranges_deg[0].first, b2.stable_ranges_deg[0].first);
  EXPECT_GT(b3.stable_ranges_deg[0].second, b2.stable_ranges_deg[0].second);
}

TEST(LabStability, ConsistentDeformedMomentIsMoreStableOffEquilibrium) {
  // The alternative reading (gravity_moment = deformed) keeps the lateral swing of the deflected
  // appendage in S_B, which restores stiffness when the structure is held at a roll.
  LabParams p = lab_defaults();
  p.joint_z = 0.493662;
  SystemOptions deformed;
  deformed.rigid_first_moment_in_stiffness = false;
  const LabCaseModel m = build_lab_case(LabCase::Actual, p, deformed, 0, JointPlacement::Table3);
  FloatingSystem fs(m.structure, m.options);
  const Matrix3d R = Eigen::AngleAxisd(deg2rad(40.0), Vector3d::UnitX()).toRotationMatrix();
  EXPECT_GT(rotational_eigenvalues(fs, fs.solve_held(R))[1], 0.0);
}

TEST(JointPlacement, ProposedJointMakesTheOrientationAStableEquilibrium) {
  const LabCaseModel m = build_lab_case(LabCase::Actual, lab_defaults(), SystemOptions{}, 0, JointPlacement::Table3);
  FloatingSystem fs(m.structure, m.options);
  const Matrix3d R = Eigen::AngleAxisd(deg2rad(10.0), Vector3d::UnitX()).toRotationMatrix();
  const JointProposal jp = place_joint(fs, R, 0.012);
  LabParams p = lab_defaults();
  p.joint_x = jp.joint.x();
  p.joint_y = jp.joint.y();
  p.joint_z = jp.joint.z();
  const LabCaseModel m2 = build_lab_case(LabCase::Actual, p, SystemOptions{}, 0, JointPlacement::Table3);
  FloatingSystem fs2(m2.structure, m2.options);
  const StaticState st = fs2.solve_held(R);
  EXPECT_LT(st.holding_moment.norm(), 1e-8);                 // an equilibrium ...
  EXPECT_GT(rotational_eigenvalues(fs2, st)[1], 0.0);        // ... and a stable one
  EXPECT_GT(jp.critical_margin, 0.0);
  EXPECT_LT(jp.critical_margin, 0.012);
}

TEST(LabStability, SweepReportsProgressAndStopsWhenAsked) {
  const LabCaseModel m = build_lab_case(LabCase::Actual, lab_defaults(), SystemOptions{}, 0, JointPlacement::Table3);
  FloatingSystem fs(m.structure, m.options);
  StabilityOptions o;
  o.roll_from_deg = -30;
  o.roll_to_deg = 30;
  o.step_deg = 1;
  o.bending = false;
  std::vector<double> seen;
  stability_sweep(fs, o, [&](double f, std::string_view) {
    seen.push_back(f);
    return true;
  });
  ASSERT_GE(seen.size(), 3u);
  EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
  EXPECT_DOUBLE_EQ(seen.back(), 1.0);
  int calls = 0;
  EXPECT_THROW(stability_sweep(fs, o, [&](double, std::string_view) { return ++calls < 2; }), Cancelled);
  EXPECT_EQ(calls, 2);
}

TEST(LabStability, ElasticOnlyReadingReproducesFig10) {
  // Eq. 13b read literally (K_A without the preload's geometric stiffness) in the static
  // stability matrix only (docs/stability.md). Paper: z_B2 stable for -35 < roll < 20 deg, z_B1
  // "the first two modes unstable" at 0 deg, z_B3 wider. Tolerances: 5 deg on each end of the
  // z_B2 range; the critical joint height at 0 deg within 3e-5 ft of an independent NumPy model's
  // 0.492252 ft (the Fig. 10 analysis, candidate C2: same mesh and preload, massless cable; it
  // reproduces the default's 0.490648 ft to 1e-6 ft). Ours: 0.492271 ft, 1.9e-5 ft (0.006 mm)
  // above it; the z_B2 range [-36.3, 22.8] deg at a 0.1-deg step (independent: [-36.4, 23.0]).
  auto system = [](double zB) {
    LabParams p = lab_defaults();
    p.joint_z = zB;
    const LabCaseModel m = build_lab_case(LabCase::Actual, p, SystemOptions{}, 0, JointPlacement::Table3);
    return FloatingSystem(m.structure, m.options);
  };
  auto sweep = [&](double zB, StabilityStiffness reading) {
    StabilityOptions o;
    o.roll_from_deg = -90;
    o.roll_to_deg = 90;
    o.step_deg = 0.5;
    o.bending = false;
    o.stiffness = reading;
    return stability_sweep(system(zB), o);
  };
  const StabilityResult b2 = sweep(0.493662, StabilityStiffness::ElasticOnly);
  ASSERT_EQ(b2.stable_ranges_deg.size(), 1u);
  EXPECT_NEAR(b2.stable_ranges_deg[0].first, -35, 5);
  EXPECT_NEAR(b2.stable_ranges_deg[0].second, 20, 5);
  EXPECT_GT(-b2.stable_ranges_deg[0].first, b2.stable_ranges_deg[0].second);
  // z_B1: both plane modes unstable at 0 deg (the third eigenvalue is the free yaw, 0).
  const FloatingSystem fs1 = system(0.490662);
  const auto lam1 = rotational_eigenvalues(fs1, fs1.solve_held(Matrix3d::Identity()), StabilityStiffness::ElasticOnly);
  EXPECT_LT(lam1[0], 0.0);
  EXPECT_LT(lam1[1], 0.0);
  // ... where the default reading is stable (neutral) there: the readings differ.
  EXPECT_GE(rotational_eigenvalues(fs1, fs1.solve_held(Matrix3d::Identity()))[1], 0.0);
  const JointProposal jp = place_joint(fs1, Matrix3d::Identity(), 0.0, 1e-4, StabilityStiffness::ElasticOnly);
  EXPECT_NEAR(jp.mass_center.z() + jp.critical_margin, 0.492252, 3e-5);
  const JointProposal jp0 = place_joint(fs1, Matrix3d::Identity(), 0.0);
  EXPECT_NEAR(jp0.mass_center.z() + jp0.critical_margin, 0.490648, 2e-5);  // the default, unchanged
  // z_B3 (0.496662) wider on both sides.
  const StabilityResult b3 = sweep(0.496662, StabilityStiffness::ElasticOnly);
  ASSERT_GE(b3.stable_ranges_deg.size(), 1u);
  EXPECT_LT(b3.stable_ranges_deg[0].first, b2.stable_ranges_deg[0].first);
  EXPECT_GT(b3.stable_ranges_deg[0].second, b2.stable_ranges_deg[0].second);
  // The default reading is unchanged by the option's existence.
  const StabilityResult d2 = sweep(0.493662, StabilityStiffness::Preloaded);
  ASSERT_EQ(d2.stable_ranges_deg.size(), 1u);
  EXPECT_NEAR(d2.stable_ranges_deg[0].first, -46.5, 0.6);
  EXPECT_NEAR(d2.stable_ranges_deg[0].second, 34.5, 0.6);
}
