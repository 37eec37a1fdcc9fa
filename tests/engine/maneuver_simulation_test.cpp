// The quasimodal model (Eqs. 14-18) and the paper's maneuver results (Sec. IX.D, Figs. 12-16).
// Each physics claim of the paper becomes an assertion with its tolerance stated beside it.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <memory>

#include "engine/analysis/lab_cases.hpp"
#include "engine/common/errors.hpp"
#include "engine/sim/maneuver_simulation.hpp"

namespace scole {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// The lab model (massless cable, as the paper simulates it) and its quasimodal form, built once.
struct Lab {
  LabCaseModel lc = build_lab_case(LabCase::MasslessCable, lab_defaults(), SystemOptions{});
  FloatingSystem fs{lc.structure, lc.options};
  std::unique_ptr<QuasimodalModel> model;
  Lab() {
    QuasimodalSetup qs;
    qs.modal = lc.modal;
    qs.modal.eigen.count = 12;
    qs.theta_to = 20 * kDeg;
    model = std::make_unique<QuasimodalModel>(fs, qs);
  }
  int rotation_offset() const { return fs.linearize(model->equilibrium()).offset_rotation(); }
  Vector3d rotation_error(const ManeuverHistory& h, int i) const {
    return model->modes().middleRows(rotation_offset(), 3) * h.u.col(i);
  }
};
const Lab& lab() {
  static const Lab l;
  return l;
}

ManeuverSimulationSpec roll20() {
  ManeuverSimulationSpec s;
  s.plan.angle_rad = 20 * kDeg;
  s.duration = 8.0;
  return s;
}

double peak(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }

// Mean of a history over [from, to] s (steady values, free of the residual vibration).
template <typename Series>
double mean_over(const ManeuverHistory& h, const Series& x, double from, double to) {
  double s = 0;
  int n = 0;
  for (size_t i = 0; i < h.t.size(); ++i)
    if (h.t[i] >= from - 1e-9 && h.t[i] <= to + 1e-9) s += x(i), ++n;
  return s / n;
}
double mean_hub_x(const ManeuverHistory& h, double from, double to) {
  return mean_over(h, [&](size_t i) { return h.hub_rotation(0, i); }, from, to);
}
double mean_kinetic(const ManeuverHistory& h, double from, double to) {
  return mean_over(h, [&](size_t i) { return h.kinetic_energy[i]; }, from, to);
}

int at_time(const ManeuverHistory& h, double t) { return static_cast<int>(std::lround(t / (h.t[1] - h.t[0]))); }

TEST(QuasimodalModel, KeepsTheMasslessCableModesAndTheInertiaAboutTheJoint) {
  const QuasimodalModel& m = *lab().model;
  ASSERT_EQ(m.size(), 12);
  EXPECT_NEAR(m.frequencies_hz()(5), 1.02136222, 0.01 * 1.02136222);  // Table 4, massless cable, mode 6
  EXPECT_NEAR(m.frequencies_hz()(6), 1.09275532, 0.01 * 1.09275532);  // mode 7
  EXPECT_NEAR(m.inertia_about_joint()(0, 0), 65.9409, 1e-3);          // I_B (Sec. IX.A)
  EXPECT_NEAR(m.inertia_about_joint()(0, 2), 7.4305, 1e-3);
}

TEST(QuasimodalModel, GyroscopicMatrixIsSkewAndCentrifugalStiffnessSoftens) {
  const QuasimodalModel& m = *lab().model;
  const Vector3d w(0.2, -0.1, 0.05);
  const Eigen::MatrixXd G = m.gyroscopic(w);
  EXPECT_GT(G.norm(), 0.0);
  EXPECT_LT((G + G.transpose()).norm(), 1e-12 * G.norm());  // Eq. 9d: G = -G^T
  const Eigen::MatrixXd Kc = m.stiffness_change(0.0, w, Vector3d::Zero(), false);  // the field's gradient only
  EXPECT_LT((Kc - Kc.transpose()).norm(), 1e-12 * Kc.norm());
  // omega0^2 terms (Eq. 9e): -Omega^T M Omega, negative semidefinite (centrifugal softening).
  EXPECT_LT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(0.5 * (Kc + Kc.transpose())).eigenvalues().maxCoeff(), 1e-12);
}

TEST(QuasimodalModel, RigidRotationBlockIsTheLinearisedEulerEquationOfTheRotatingBody) {
  // For a rigid body our pieces (the inertial field's gradient, its geometric stiffness through
  // the rotation's second-order kinematics, the follower maneuver moment) must add up to the
  // paper's beta-beta blocks of Eqs. 9d-9f. The paper's tilde is minus our skew().
  Matrix3d I;
  I << 65.9409, -0.006082, 7.4305, -0.006082, 89.0227, 2.1118, 7.4305, 2.1118, 87.515;  // I_B
  const Matrix3d Pi = 0.5 * I.trace() * Matrix3d::Identity() - I;
  for (const auto& [w, wd] : {std::pair{Vector3d(0.15, 0.02, -0.03), Vector3d(0.07, -0.01, 0.02)},
                              std::pair{Vector3d(0.3, 0, 0), Vector3d(-0.08, 0, 0)}}) {
    const Matrix3d W = skew(w), Wd = skew(wd), A = Wd + W * W;
    const Vector3d M0 = I * wd + w.cross(I * w);  // Eq. 7
    const Matrix3d ours = rigid_body_rotation_matrix(Pi, A) + rigid_rotation_geometric_stiffness(Pi, A) + 0.5 * skew(M0);
    const Matrix3d Wp = -W, Wdp = -Wd, IWp = -skew(I * w);
    const Matrix3d paper_K = Wp * I * Wp + I * Wdp.transpose() + IWp * Wp.transpose();  // Eqs. 9e + 9f
    EXPECT_LT((ours - paper_K).norm(), 1e-12 * paper_K.norm());
    const Matrix3d paper_G = I * Wp.transpose() + Wp.transpose() * I + IWp;  // Eq. 9d
    EXPECT_LT((rigid_body_rotation_matrix(Pi, 2 * W) - paper_G).norm(), 1e-12 * paper_G.norm());
    // Without the geometric and follower terms it would not match.
    EXPECT_GT((rigid_body_rotation_matrix(Pi, A) - paper_K).norm(), 0.1 * paper_K.norm());
  }
}

TEST(QuasimodalModel, GravityTermsVanishAtTheStartAndGrowWithTheAngle) {
  const QuasimodalModel& m = *lab().model;
  EXPECT_LT(m.gravity_force_change(0.0).norm(), 1e-12);
  EXPECT_LT(m.stiffness_change(0.0, Vector3d::Zero(), Vector3d::Zero()).norm(), 1e-9);
  const double f10 = m.gravity_force_change(10 * kDeg).norm(), f20 = m.gravity_force_change(20 * kDeg).norm();
  EXPECT_GT(f20, 1.8 * f10);  // ~ 2 sin(10 deg) vs 2 sin(5 deg) for small angles
  // The modal gravity force on the rotation coordinates is S_B x (C0 g) (Eq. 11b): project back
  // through the rotations' modal participation and compare with the rigid first moment.
  const Vector3d dg = m.gravity_body(20 * kDeg) - m.gravity_body(0);
  const Vector3d rigid_moment = m.first_moment().cross(dg);
  EXPECT_GT(rigid_moment.norm(), 1.0);  // ft lb: a few ft lb at 20 deg (m g e sin 20)
}

TEST(ManeuverSimulation, AYawAboutTheCableWithDistributedForcesExcitesNothing) {
  // Sec. X: "a maneuver about the axis of the cable obviates the problem of combating gravity";
  // with Eq. 12's distributed forces the inertial loads cancel too, so the structure stays still.
  QuasimodalSetup qs;
  qs.modal = lab().lc.modal;
  qs.modal.eigen.count = 12;
  qs.axis = Vector3d::UnitZ();
  qs.theta_to = 20 * kDeg;
  const QuasimodalModel yaw(lab().fs, qs);
  ManeuverSimulationSpec s = roll20();
  s.actuation = ManeuverActuation::Distributed;
  const ManeuverHistory h = simulate_maneuver(yaw, s);
  const ManeuverHistory roll = simulate_maneuver(*lab().model, roll20());
  // The energy (from the undeformed structure) starts at the static deflection's and stays near
  // it. Not exactly: Eq. 12's forces act on the nominal shape, so the centrifugal load on the
  // static deflection is left, and the equilibrium's 0.1-deg tilt turns gravity a little.
  double drift = 0;
  for (double e : h.energy) drift = std::max(drift, std::abs(e - h.energy[0]));
  EXPECT_LT(drift, 0.02 * (peak(roll.energy) - roll.energy[0]));
  EXPECT_LT(peak(h.kinetic_energy), 1e-3 * peak(roll.kinetic_energy));
}

TEST(ManeuverSimulation, UncorrectedRollMainlyExcitesModeSevenWithLittleRigidError) {
  // Fig. 13a: "The mode mainly excited is the second flexible mode, mode 7"; Fig. 12b: little
  // rigid-body error during the maneuver.
  const ManeuverHistory h = simulate_maneuver(*lab().model, roll20());
  Eigen::Index mode;
  h.modal_energy.rowwise().maxCoeff().maxCoeff(&mode);
  EXPECT_EQ(mode + 1, 7);
  EXPECT_LT(std::abs(lab().rotation_error(h, at_time(h, h.maneuver_end)).x()), 2 * kDeg);
  std::cout << "[ figures ] uncorrected 20-deg roll: maneuver ends " << h.maneuver_end << " s (paper 4.77), peak energy "
            << peak(h.energy) << " ft lb, dominant mode " << mode + 1 << "\n";
}

TEST(ManeuverSimulation, RigidGravityCorrectionOvercompensatesByTheOrderOfTheAngle) {
  // Fig. 12a: the rigid assumption over-compensates gravity: errors of the order of the angle.
  ManeuverSimulationSpec s = roll20();
  s.gravity_correction = true;
  const ManeuverHistory h = simulate_maneuver(*lab().model, s);
  const double err = lab().rotation_error(h, static_cast<int>(h.t.size()) - 1).x();
  EXPECT_GT(std::abs(err), 10 * kDeg);
  std::cout << "[ figures ] rigid gravity correction: roll error at 8 s " << err / kDeg << " deg\n";
}

TEST(ManeuverSimulation, NaturalControlLowersThePeakAndTheSteadyEnergy) {
  // Fig. 13b vs 13a.
  const ManeuverHistory none = simulate_maneuver(*lab().model, roll20());
  ManeuverSimulationSpec s = roll20();
  s.feedback.law = FeedbackLaw::Natural;
  const ManeuverHistory nat = simulate_maneuver(*lab().model, s);
  EXPECT_LT(peak(nat.energy), peak(none.energy));
  EXPECT_LT(nat.energy.back(), 0.7 * none.energy.back());
  EXPECT_GT(nat.modal_effort.back(), 0.0);
  ASSERT_EQ(nat.gains.size(), 9u);
}

TEST(ManeuverSimulation, ShapeControlNeedsASteadyShuttleMomentNearThePapers) {
  // Fig. 14b: "A steady-state moment of about -26 ft lb at the shuttle". Total structural shape
  // control (the default reference: undeformed); we accept 10 % (ours: the shuttle's share of
  // the distributed force M X f over 12 modes; the paper's actuator distribution is not given).
  ManeuverSimulationSpec s = roll20();
  s.shape_control = true;
  const ManeuverHistory h = simulate_maneuver(*lab().model, s);
  const double m_end = h.shuttle_moment(0, h.t.size() - 1);
  EXPECT_NEAR(m_end, -26.0, 0.1 * 26.0);
  // Holding only the premaneuver deflection needs less: the shuttle's own gravity torque change.
  s.shape_reference = ManeuverSimulationSpec::ShapeReference::Premaneuver;
  const ManeuverHistory pre = simulate_maneuver(*lab().model, s);
  EXPECT_LT(std::abs(pre.shuttle_moment(0, pre.t.size() - 1)), std::abs(m_end));
  // "the magnitude of the shape control moment dwarfs the maneuver moment" (5 ft lb).
  EXPECT_GT(std::abs(m_end), 3 * 5.0);
  std::cout << "[ figures ] shape control: steady shuttle moment " << m_end << " ft lb (paper about -26)\n";
}

TEST(ManeuverSimulation, ShapeAndNaturalControlNullifyTheVibration) {
  // Fig. 15: "The antenna rotations are virtually nullified soon after the end of the maneuver."
  ManeuverSimulationSpec s = roll20();
  s.shape_control = true;
  s.feedback.law = FeedbackLaw::Natural;
  const ManeuverHistory both = simulate_maneuver(*lab().model, s);
  const ManeuverHistory none = simulate_maneuver(*lab().model, roll20());
  EXPECT_LT(both.energy.back(), 1e-3 * none.energy.back());
  EXPECT_LT(std::abs(both.hub_rotation(0, both.t.size() - 1)), 0.01 * std::abs(none.hub_rotation(0, none.t.size() - 1)));
}

TEST(ManeuverSimulation, GainScheduleHalvesTheErrorWithinTwoSeconds) {
  // Fig. 16: R lowered 10 % per sample from 0.01 to 0.0005 from t = 5 s; "the steady-state error
  // is reduced by more than one-half within 2 s". Error: the hub's x_O rotation.
  ManeuverSimulationSpec s = roll20();
  s.shape_control = true;
  s.feedback.law = FeedbackLaw::Natural;
  ManeuverSimulationSpec sched = s;
  sched.feedback.schedule = GainSchedule{};
  const ManeuverHistory fixed = simulate_maneuver(*lab().model, s);
  const ManeuverHistory h = simulate_maneuver(*lab().model, sched);
  // Steady error: the mean over half a second, before the schedule starts and 2 s later.
  const double e5 = std::abs(mean_hub_x(h, 4.5, 5.0)), e7 = std::abs(mean_hub_x(h, 6.5, 7.0));
  EXPECT_LT(e7, 0.5 * e5);
  EXPECT_LT(e7, 0.5 * std::abs(mean_hub_x(fixed, 6.5, 7.0)));
  EXPECT_NEAR(h.R.back(), 0.0005, 1e-12);
  EXPECT_GT(h.modal_effort.back(), fixed.modal_effort.back());  // Fig. 16b: more effort
  std::cout << "[ figures ] gain schedule: mean hub x rotation 4.5-5 s " << e5 << " rad, 6.5-7 s " << e7 << " rad (ratio " << e7 / e5
            << "; without the schedule " << std::abs(mean_hub_x(fixed, 6.5, 7.0)) / std::abs(mean_hub_x(fixed, 4.5, 5.0)) << ")\n";
}

TEST(ManeuverSimulation, EveryFeedbackLawSuppressesTheVibration) {
  // Vibration = the kinetic energy after the maneuver (the static deflection at 20 deg stays
  // without shape control, so the total energy does not show it).
  const ManeuverHistory none = simulate_maneuver(*lab().model, roll20());
  for (FeedbackLaw law : {FeedbackLaw::Natural, FeedbackLaw::PolePlacement, FeedbackLaw::UniformDamping, FeedbackLaw::Decentralized}) {
    ManeuverSimulationSpec s = roll20();
    s.feedback.law = law;
    s.feedback.rho = -1.0;
    const ManeuverHistory h = simulate_maneuver(*lab().model, s);
    EXPECT_LT(mean_kinetic(h, 6, 8), 0.01 * mean_kinetic(none, 6, 8)) << static_cast<int>(law);
  }
}

TEST(ManeuverSimulation, DecentralizedCollocatedControlWithThePapersActuators) {
  // Eq. 34 with Eq. 32's gains at the actuator/sensor pairs of Sec. IX.D. The paper says 23 but
  // its list names 6 + 2 + 9 + 2 = 19; we take the list.
  const ActuatorInfluence act = actuator_influence(*lab().model, paper_actuators());
  ASSERT_EQ(act.mass.size(), 19);
  EXPECT_NEAR(act.mass(0), lab().fs.floating_mass(), 1e-9);  // joint thruster: the whole floating mass
  EXPECT_NEAR(act.mass(3), 65.9409, 1e-3);                    // joint torquer x: I_B,xx
  EXPECT_GT(act.mass(8), 0.0);                                // mast tip thruster: its tributary mass
  const ManeuverHistory none = simulate_maneuver(*lab().model, roll20());
  ManeuverSimulationSpec s = roll20();
  s.feedback.law = FeedbackLaw::Decentralized;
  const ManeuverHistory h = simulate_maneuver(*lab().model, s);
  EXPECT_LT(mean_kinetic(h, 6, 8), 0.01 * mean_kinetic(none, 6, 8));
  EXPECT_LT(peak(h.kinetic_energy), peak(none.kinetic_energy));
  s.feedback.actuators = {{Actuator::Kind::Force, "nowhere", 0}};
  EXPECT_THROW(simulate_maneuver(*lab().model, s), InputError);
}

TEST(ManeuverSimulation, TimeVaryingTermsChangeTheResponseAndRunsAreDeterministic) {
  ManeuverSimulationSpec s = roll20();
  const ManeuverHistory a = simulate_maneuver(*lab().model, s);
  const ManeuverHistory b = simulate_maneuver(*lab().model, s);
  EXPECT_EQ(a.energy, b.energy);
  s.time_varying_terms = false;
  const ManeuverHistory c = simulate_maneuver(*lab().model, s);
  EXPECT_GT(std::abs(c.energy.back() - a.energy.back()), 1e-4 * a.energy.back());
}

TEST(ManeuverSimulation, AnOutputAtARestartTimeIsTheStateThere) {
  // The schedule starts at 5.00 s, an output time: that sample must be the state at 5.00 s,
  // not a copy of the previous one; and a finer output grid must agree with it there.
  ManeuverSimulationSpec s = roll20();
  s.shape_control = true;
  s.feedback.law = FeedbackLaw::Natural;
  s.feedback.schedule = GainSchedule{};
  s.duration = 5.1;
  const ManeuverHistory h = simulate_maneuver(*lab().model, s);
  const int i5 = at_time(h, 5.0);
  EXPECT_NE(h.energy[i5], h.energy[i5 - 1]);
  s.output_dt = 0.01;
  const ManeuverHistory fine = simulate_maneuver(*lab().model, s);
  EXPECT_NEAR(fine.hub_rotation(0, at_time(fine, 5.0)), h.hub_rotation(0, i5), 1e-7);
  EXPECT_GT(h.stats.steps, 100);  // counted over every restart
}

TEST(ManeuverSimulation, BadSpecsNameTheField) {
  ManeuverSimulationSpec s = roll20();
  s.duration = -1;
  try {
    simulate_maneuver(*lab().model, s);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field, "params.duration_s");
  }
  s = roll20();
  s.feedback.controlled_modes = 13;
  EXPECT_THROW(simulate_maneuver(*lab().model, s), InputError);
}

}  // namespace
}  // namespace scole
