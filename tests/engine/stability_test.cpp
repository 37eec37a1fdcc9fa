// Stability of the suspended structure: a rigid pendulum in closed form, symmetry, the
// paper's Fig. 10 ranges, and joint placement.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "engine/analysis/eigen_solver.hpp"
#include "engine/analysis/lab_cases.hpp"
#include "engine/analysis/stability.hpp"
#include "engine/model/lab_data.hpp"
#include "engine/sim/quasimodal_model.hpp"

#include <Eigen/Eigenvalues>
#include <cstdio>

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

// Fig. 14a ("without vibration control the system is actually unstable"): does the elastic-only
// reading, used in the maneuver's gravity stiffness K_bar(theta), make the plant unstable? A
// frozen-time check of the quasimodal stiffness Lambda + K_bar(theta) (12 modes of the
// massless-cable model, as the maneuver uses; engine/sim untouched) at the maneuver's end, 20 deg
// roll, w = 0, where the structure stays: a negative eigenvalue there is a true instability.
// Readings: the engine's (preloaded, K_bar = X^T (K(theta) - K(0)) X), the elastic-only change
// (X^T (K_el(theta) - K_el(0)) X), and the elastic-only total (X^T K_el(theta) X - Lambda).
TEST(LabStability, Fig14aElasticOnlyGravityStiffnessInTheManeuver) {
  const LabCaseModel lc = build_lab_case(LabCase::MasslessCable, lab_defaults(), SystemOptions{}, 0, JointPlacement::Table3);
  const FloatingSystem fs(lc.structure, lc.options);
  QuasimodalSetup qs;
  qs.modal = lc.modal;
  qs.modal.eigen.count = 12;
  qs.theta_to = deg2rad(20.0);
  const QuasimodalModel qm(fs, qs);
  const Eigen::MatrixXd& X = qm.modes();
  const Eigen::MatrixXd Lambda = qm.eigenvalues().asDiagonal();
  auto modal_K = [&](double theta, StabilityStiffness reading) {
    const StaticState st = fs.with_stiffness(fs.solve_held(qm.orientation(theta)), reading);
    return Eigen::MatrixXd(X.transpose() * (fs.linearize(st).K * X));
  };
  // The second-lowest real part: the lowest is the free yaw about the cable (zero to ~1e-6).
  auto min_eig = [](const Eigen::MatrixXd& K) {
    const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(K).eigenvalues();
    std::vector<double> re;
    for (int i = 0; i < ev.size(); ++i) re.push_back(ev(i).real());
    std::sort(re.begin(), re.end());
    return re[1];
  };
  const double th = deg2rad(20.0);
  const Eigen::MatrixXd K_engine = Lambda + qm.stiffness_change(th, Vector3d::Zero(), Vector3d::Zero());
  const Eigen::MatrixXd K_change = Lambda + modal_K(th, StabilityStiffness::ElasticOnly) - modal_K(0, StabilityStiffness::ElasticOnly);
  const Eigen::MatrixXd K_total = modal_K(th, StabilityStiffness::ElasticOnly);
  const double e_engine = min_eig(K_engine), e_change = min_eig(K_change), e_total = min_eig(K_total);
  const double e_total0 = min_eig(modal_K(0, StabilityStiffness::ElasticOnly));
  std::printf("Fig. 14a frozen-time min eigenvalue at 20 deg (rad^2/s^2): engine %.6g, elastic-only change %.6g, elastic-only total %.6g "
              "(at 0 deg %.6g); lowest Lambda %.6g %.6g %.6g\n",
              e_engine, e_change, e_total, e_total0, qm.eigenvalues()(0), qm.eigenvalues()(1), qm.eigenvalues()(2));
  // Mid-maneuver, frozen: 10 deg at the peak rate of a 20-deg, 4.77-s bang-bang (w = 2 * 20 deg /
  // 4.77 s about x_O), the rotating-frame stiffness (centrifugal) added to each reading.
  const double mid = deg2rad(10.0);
  const Vector3d w(2 * deg2rad(20.0) / 4.77, 0, 0);
  const Eigen::MatrixXd K_rot = qm.stiffness_change(mid, w, Vector3d::Zero()) - qm.stiffness_change(mid, Vector3d::Zero(), Vector3d::Zero());
  const double m_engine = min_eig(Lambda + qm.stiffness_change(mid, w, Vector3d::Zero()));
  const double m_total = min_eig(modal_K(mid, StabilityStiffness::ElasticOnly) + K_rot);
  std::printf("Fig. 14a frozen-time at 10 deg, w = %.4f rad/s: engine %.6g, elastic-only total %.6g\n", w.x(), m_engine, m_total);
  // The engine's plant is stable at 20 deg (the yaw mode is neutral).
  // Measured: 0.0170 (engine), 0.0178 (elastic-only change), 0.00256 (elastic-only total; 0.0133
  // at 0 deg); mid-maneuver 0.0179 and 0.00314. No reading is unstable: the elastic-only total
  // brings the lowest plane mode near the edge (z_B2's elastic-only range ends at 22.8 deg), but
  // Fig. 14a's "actually unstable" is not reproduced by the stiffness reading alone.
  EXPECT_GT(e_engine, 0.0);
  EXPECT_GT(e_change, 0.0);
  EXPECT_GT(e_total, 0.0);
  EXPECT_LT(e_total, 0.2 * e_engine);
  EXPECT_GT(m_engine, 0.0);
  EXPECT_GT(m_total, 0.0);
}

namespace {

// One angle of a sweep solved on its own, cold, as the sweep did before it carried modes from
// one angle to the next: the static state, the 3x3 reduction, and the bending frequencies from
// the 10 lowest modes by Spectra (shift -1).
StabilityPoint cold_angle(const FloatingSystem& fs, double deg, const Vector3d& axis) {
  StabilityPoint p;
  p.roll_deg = deg;
  const StaticState st = fs.solve_held(Eigen::AngleAxisd(deg2rad(deg), axis).toRotationMatrix());
  p.holding_moment = st.holding_moment;
  const LinearSystem lin = fs.linearize(st);
  p.eigenvalues = rotational_eigenvalues(lin);
  const SparseMatrix Ks = SparseMatrix(0.5 * (lin.K + SparseMatrix(lin.K.transpose())));
  EigenOptions eo;
  eo.count = 10;
  eo.shift = -1.0;
  const EigenResult er = lowest_modes(Ks, lin.M, eo);
  int found = 0;
  for (int k = 0; k < er.eigenvalues.size() && found < 2; ++k) {
    const Eigen::VectorXd x = er.vectors.col(k);
    if (x.dot(lin.M_elastic * x) > 0.5 * x.dot(lin.M * x)) {
      const double l = er.eigenvalues(k);
      p.bending_hz[found++] = (l < 0 ? -1 : 1) * std::sqrt(std::abs(l)) / (2 * kPi);
    }
  }
  return p;
}

}  // namespace

TEST(LabStability, SweepEqualsColdSolvesOfEachAngle) {
  // The sweep reuses the static solve's factorisation of the appendage stiffness in the 3x3
  // reduction (and may carry more from angle to angle in future): every number must equal an
  // independent cold solve of that angle to 1e-6 relative (about the roll and the pitch axis, z_B2).
  LabParams lp = lab_defaults();
  lp.joint_z = 0.493662;
  const LabCaseModel m = build_lab_case(LabCase::Actual, lp, SystemOptions{}, 0, JointPlacement::Table3);
  FloatingSystem fs(m.structure, m.options);
  for (const Vector3d axis : {Vector3d(Vector3d::UnitX()), Vector3d(Vector3d::UnitY())}) {
    StabilityOptions o;
    o.axis = axis;
    const StabilityResult r = stability_sweep(fs, o);
    ASSERT_EQ(r.points.size(), 181u);
    double worst = 0;
    for (const StabilityPoint& pt : r.points) {
      const StabilityPoint c = cold_angle(fs, pt.roll_deg, axis);
      const double scale = std::max(std::abs(c.eigenvalues.front()), std::abs(c.eigenvalues.back()));
      for (int k = 0; k < 3; ++k) {
        if (std::abs(c.eigenvalues[k]) < 1e-9 * scale) continue;  // the free yaw, zeroed by the sweep
        EXPECT_NEAR(pt.eigenvalues[k], c.eigenvalues[k], 1e-6 * std::abs(c.eigenvalues[k])) << pt.roll_deg << " deg";
      }
      for (int k = 0; k < 2; ++k) {
        ASSERT_GT(c.bending_hz[k], 0.5) << pt.roll_deg << " deg";
        EXPECT_NEAR(pt.bending_hz[k], c.bending_hz[k], 1e-6 * c.bending_hz[k]) << pt.roll_deg << " deg";
        worst = std::max(worst, std::abs(pt.bending_hz[k] / c.bending_hz[k] - 1));
      }
      EXPECT_NEAR((pt.holding_moment - c.holding_moment).norm(), 0.0, 1e-6 * c.holding_moment.norm() + 1e-12);
    }
    std::printf("axis (%g %g %g): bending frequencies within %.2g of the cold solves\n", axis.x(), axis.y(), axis.z(), worst);
  }
}
