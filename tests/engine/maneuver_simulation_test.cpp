// The quasimodal model (Eqs. 14-18) and the paper's maneuver results (Sec. IX.D, Figs. 12-16).
// Each physics claim of the paper becomes an assertion with its tolerance stated beside it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <iostream>
#include <memory>
#include <set>
#include <thread>

#include "engine/analysis/lab_cases.hpp"
#include "engine/common/errors.hpp"
#include "engine/sim/control_laws/registry.hpp"
#include "engine/sim/maneuver_run.hpp"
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

// Steady values over [from, to] s, free of the residual vibration (the engine's window_mean).
double mean_hub_x(const ManeuverHistory& h, double from, double to) {
  return window_mean(h.t, [&](size_t i) { return h.hub_rotation(0, i); }, from, to);
}
double mean_kinetic(const ManeuverHistory& h, double from, double to) {
  return window_mean(h.t, [&](size_t i) { return h.kinetic_energy[i]; }, from, to);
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

// The gravity-stiffness table is built on several threads: each angle must come out exactly as
// the serial formula gives it (X^T K(theta) X - X^T K(0) X from the held static state), and the
// table must be the same bits for any number of threads.
TEST(QuasimodalModel, GravityStiffnessTableIsTheSameBitsOnOneThreadAsOnSeveral) {
  const Lab& l = lab();
  QuasimodalSetup qs;
  qs.modal = l.lc.modal;
  qs.modal.eigen.count = 12;
  qs.theta_from = -3 * kDeg;
  qs.theta_to = 20 * kDeg;
  qs.threads = 1;
  const QuasimodalModel one(l.fs, qs);
  qs.threads = 3;
  const QuasimodalModel three(l.fs, qs);
  auto bits_equal = [](const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
  };
  const Eigen::MatrixXd& X = one.modes();
  auto modal_stiffness = [&](double theta) {
    const LinearSystem L = l.fs.linearize(l.fs.solve_held(one.orientation(theta)));
    return Eigen::MatrixXd(X.transpose() * (L.K * X));
  };
  const Eigen::MatrixXd K0 = modal_stiffness(0.0);
  const Vector3d zero = Vector3d::Zero();
  for (int i = 0; i <= 46; ++i) {  // every node of the table (0.5-deg steps from -3 deg)
    const double theta = qs.theta_from + i * qs.table_step;
    const Eigen::MatrixXd a = one.stiffness_change(theta, zero, zero), b = three.stiffness_change(theta, zero, zero);
    ASSERT_TRUE(bits_equal(a, b)) << "node " << i;
    if (i % 9 == 0) {
      EXPECT_TRUE(bits_equal(a, modal_stiffness(theta) - K0)) << "node " << i;
    }
  }
  EXPECT_TRUE(bits_equal(one.stiffness_change(7.3 * kDeg, zero, zero), three.stiffness_change(7.3 * kDeg, zero, zero)));
  EXPECT_GT(one.stiffness_change(20 * kDeg, zero, zero).norm(), 1e-3);
}

// The table's progress is reported on the calling thread only (a job's callback need not be
// thread-safe), and a cancellation during the table stops the other threads and is rethrown.
TEST(QuasimodalModel, TableProgressStaysOnTheCallingThreadAndCancellationStopsTheThreads) {
  const Lab& l = lab();
  QuasimodalSetup qs;
  qs.modal = l.lc.modal;
  qs.modal.eigen.count = 12;
  qs.theta_to = 20 * kDeg;
  qs.threads = 3;
  const std::thread::id caller = std::this_thread::get_id();
  int table_calls = 0;
  bool other_thread = false;
  const QuasimodalModel ok(l.fs, qs, [&](double, std::string_view stage) {
    other_thread |= std::this_thread::get_id() != caller;
    table_calls += stage == "gravity stiffness vs angle";
    return true;
  });
  EXPECT_FALSE(other_thread);
  EXPECT_GE(table_calls, 1);
  // Cancelled at the table's first report: the calling thread reports before it takes each
  // angle, but how many angles it gets while the other threads run depends on the scheduler
  // (asking for the third report failed 1 run in ~40 under load once the table got faster), so
  // the first report is the one every run makes.
  int seen = 0;
  EXPECT_THROW(QuasimodalModel(l.fs, qs,
                               [&](double, std::string_view stage) {
                                 other_thread |= std::this_thread::get_id() != caller;
                                 return !(stage == "gravity stiffness vs angle" && ++seen == 1);
                               }),
               Cancelled);
  EXPECT_FALSE(other_thread);
  EXPECT_EQ(seen, 1);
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
  const ManeuverHistory h = simulate_maneuver(yaw, s).history;
  const ManeuverHistory roll = simulate_maneuver(*lab().model, roll20()).history;
  // The energy (from the undeformed structure) starts at the static deflection's and stays near
  // it. Not exactly: Eq. 12's forces act on the nominal shape, so the centrifugal load on the
  // static deflection is left, and the equilibrium's 0.1-deg tilt turns gravity a little.
  double drift = 0;
  for (double e : h.energy_from_undeformed) drift = std::max(drift, std::abs(e - h.energy_from_undeformed[0]));
  EXPECT_LT(drift, 0.02 * (peak(roll.energy_from_undeformed) - roll.energy_from_undeformed[0]));
  EXPECT_LT(peak(h.kinetic_energy), 1e-3 * peak(roll.kinetic_energy));
}

TEST(ManeuverSimulation, UncorrectedRollMainlyExcitesModeSevenWithLittleRigidError) {
  // Fig. 13a: "The mode mainly excited is the second flexible mode, mode 7"; Fig. 12b: little
  // rigid-body error during the maneuver.
  const ManeuverResult r = simulate_maneuver(*lab().model, roll20());
  EXPECT_TRUE(r.summary.completed()) << r.summary.brief_report();
  EXPECT_EQ(r.summary.dominant_mode, 7);
  EXPECT_LT(std::abs(r.summary.rotation_error_at_maneuver_end.x()), 2 * kDeg);
  EXPECT_EQ(r.summary.peak_energy, peak(r.history.energy));
  std::cout << "[ figures ] uncorrected 20-deg roll: maneuver ends " << r.history.maneuver_end << " s (paper 4.77), peak energy "
            << r.summary.peak_energy << " ft lb, dominant mode " << r.summary.dominant_mode << "\n";
}

// Issue 9 item 3: the vibration energy about the moving quasi-static equilibrium.
TEST(ManeuverVibrationEnergy, IsZeroAtRestBeforeTheManeuverAndKeepsTheUndeformedMeasureApart) {
  for (bool shape : {false, true}) {
    ManeuverSimulationSpec s = roll20();
    s.shape_control = shape;
    const ManeuverResult r = simulate_maneuver(*lab().model, s);
    const ManeuverHistory& h = r.history;
    // At t = 0 the structure rests in the premaneuver static equilibrium: the reference itself.
    EXPECT_LE(h.energy[0], kEnergyRoundOff * r.summary.energy_scale) << shape;
    EXPECT_EQ(round_off_to_zero(h.energy[0], r.summary.energy_scale, kEnergyRoundOff), 0.0) << shape;
    EXPECT_NEAR(h.energy_from_undeformed[0], 0.5 * lab().model->eigenvalues().dot(lab().model->static_deflection().cwiseAbs2()), 1e-12);
    EXPECT_NEAR(h.modal_energy.col(100).sum(), h.energy[100], 1e-12 * r.summary.energy_scale);
    EXPECT_GT(r.summary.peak_energy, 0.0);
    EXPECT_GT(r.summary.peak_energy_time, 0.0);  // not the static deflection's energy at 0 s
    EXPECT_EQ(r.summary.final_energy_from_undeformed, h.energy_from_undeformed.back());
  }
}

TEST(ManeuverVibrationEnergy, ConvergesWithTheNumberOfModes) {
  // Measured from the undeformed structure, the energy at 8 s changed by +73 % from 12 to 20
  // modes and the dominant mode from 7 to 13 (the static deflection's high-mode content). About
  // the quasi-static equilibrium the quasi-static part drops out. Stated tolerance: 2 %, the
  // dominant mode exactly; the uncorrected roll (Fig. 13a) and shape + natural control (Fig. 15).
  QuasimodalSetup qs;
  qs.modal = lab().lc.modal;
  qs.modal.eigen.count = 20;
  qs.theta_to = 20 * kDeg;
  const QuasimodalModel m20(lab().fs, qs);
  const ManeuverResult a = simulate_maneuver(*lab().model, roll20()), b = simulate_maneuver(m20, roll20());
  EXPECT_NEAR(b.history.energy.back(), a.history.energy.back(), 0.02 * a.history.energy.back());
  EXPECT_EQ(a.summary.dominant_mode, b.summary.dominant_mode);
  EXPECT_NEAR(b.summary.peak_energy, a.summary.peak_energy, 0.02 * a.summary.peak_energy);
  std::cout << "[ figures ] vibration energy at 8 s, 12 / 20 modes: " << a.history.energy.back() << " / " << b.history.energy.back()
            << " ft lb, dominant mode " << a.summary.dominant_mode << " / " << b.summary.dominant_mode << "; from the undeformed "
            << a.history.energy_from_undeformed.back() << " / " << b.history.energy_from_undeformed.back() << "\n";
}

// Issue 9 item 4: Fig. 16 with discrete actuators and collocated sensors.
TEST(ManeuverDiscreteActuators, TwelveModesAreAllocatedExactlyMoreModesGetSpillover) {
  ManeuverSimulationSpec s = roll20();
  s.shape_control = true;
  s.feedback.law = FeedbackLaw::Natural;
  ManeuverSimulationSpec d = s;
  d.realization = ManeuverSimulationSpec::ActuatorRealization::Discrete;
  // 19 pairs and 12 modes: B (12 x 19) has full rank, the least-squares allocation and the modal
  // estimates are exact, the run is the distributed one to the integration tolerance.
  const ManeuverHistory a = simulate_maneuver(*lab().model, s).history, b = simulate_maneuver(*lab().model, d).history;
  EXPECT_EQ(b.actuator_rank, 12);
  double worst = 0;
  for (std::size_t i = 0; i < a.t.size(); ++i) worst = std::max(worst, std::abs(a.hub_rotation(0, i) - b.hub_rotation(0, i)));
  EXPECT_LT(worst, 1e-6 * a.hub_rotation.row(0).cwiseAbs().maxCoeff());
  EXPECT_TRUE(a.uncontrolled_energy.empty());
  ASSERT_EQ(b.uncontrolled_energy.size(), b.t.size());
  // 24 modes: rank 19 < 24, the actuators cannot realize every modal force, so the modes
  // without feedback (10-24) get spillover and the shape is held only approximately.
  QuasimodalSetup qs;
  qs.modal = lab().lc.modal;
  qs.modal.eigen.count = 24;
  qs.theta_to = 20 * kDeg;
  const QuasimodalModel m24(lab().fs, qs);
  const ManeuverHistory a24 = simulate_maneuver(m24, s).history, d24 = simulate_maneuver(m24, d).history;
  EXPECT_LE(d24.actuator_rank, 19);
  const double spill = window_mean(d24.t, [&](size_t i) { return d24.uncontrolled_energy[i]; }, 6, 8);
  double spill_distributed = 0;
  for (int i = at_time(a24, 6.0); i < static_cast<int>(a24.t.size()); ++i)
    spill_distributed += a24.modal_energy.col(i).tail(24 - 9).sum() / (a24.t.size() - at_time(a24, 6.0));
  // Measured (24 modes): rank 18; uncontrolled-mode vibration energy 6-8 s 0.00762 ft lb
  // (distributed: 0.00765, mostly shape control's load step at t = 0 in mode 11); the steady
  // hub error is the discrete actuators' mark: 0.115 rad at 4.5-5 s (distributed 0.0011).
  EXPECT_GT(spill, 0.0);
  EXPECT_GT(std::abs(mean_hub_x(d24, 4.5, 5.0)), 10 * std::abs(mean_hub_x(a24, 4.5, 5.0)));
  ManeuverSimulationSpec ds = d;
  ds.feedback.schedule = GainSchedule{};
  const ManeuverHistory s24 = simulate_maneuver(m24, ds).history;
  const double e5 = std::abs(mean_hub_x(s24, 4.5, 5.0)), e7 = std::abs(mean_hub_x(s24, 6.5, 7.0));
  const double f5 = std::abs(mean_hub_x(d24, 4.5, 5.0)), f7 = std::abs(mean_hub_x(d24, 6.5, 7.0));
  std::cout << "[ figures ] discrete actuators, 24 modes: rank " << d24.actuator_rank << ", uncontrolled-mode energy 6-8 s " << spill
            << " ft lb (distributed " << spill_distributed << "); steady hub x 4.5-5 s " << f5 << " rad; 6.5-7 s / 4.5-5 s with the schedule "
            << e7 / e5 << ", without " << f7 / f5 << "; distributed hub x 6.5-7 s " << std::abs(mean_hub_x(a24, 6.5, 7.0)) << "\n";
  // Fig. 16c: "the steady-state error is reduced by more than one-half within 2 s". Measured:
  // 6.5-7 s vs 4.5-5 s 0.58 with the schedule (the unscheduled error grows, x 1.20), and against
  // the unscheduled run at 6.5-7 s 0.49 (30 modes: 0.58 / 0.48, 40: 0.59 / 0.48).
  EXPECT_LT(e7, 0.7 * e5);
  EXPECT_LT(e7, 0.5 * f7);
}

TEST(ManeuverSummary, RoundOffIsReportedAsZero) {
  EXPECT_EQ(round_off_to_zero(6.8e-28, 26.0, kMomentRoundOff), 0.0);
  EXPECT_EQ(round_off_to_zero(-1e-3, 26.0, kMomentRoundOff), -1e-3);
  EXPECT_EQ(round_off_to_zero(0.0, 0.0, kEnergyRoundOff), 0.0);
}

TEST(ManeuverSimulation, RigidGravityCorrectionOvercompensatesByTheOrderOfTheAngle) {
  // Fig. 12a: the rigid assumption over-compensates gravity: errors of the order of the angle.
  ManeuverSimulationSpec s = roll20();
  s.gravity_correction = true;
  const ManeuverResult r = simulate_maneuver(*lab().model, s);
  const double err = r.summary.rotation_error_at_end.x();
  EXPECT_GT(std::abs(err), 10 * kDeg);
  // Beyond the first-order range: the summary says so.
  ASSERT_EQ(r.summary.warnings.size(), 1u);
  EXPECT_NE(r.summary.warnings[0].find("first-order"), std::string::npos);
  std::cout << "[ figures ] rigid gravity correction: roll error at 8 s " << err / kDeg << " deg\n";
}

TEST(ManeuverSimulation, NaturalControlLowersThePeakAndTheSteadyEnergy) {
  // Fig. 13b vs 13a.
  const ManeuverHistory none = simulate_maneuver(*lab().model, roll20()).history;
  ManeuverSimulationSpec s = roll20();
  s.feedback.law = FeedbackLaw::Natural;
  const ManeuverHistory nat = simulate_maneuver(*lab().model, s).history;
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
  const ManeuverResult r = simulate_maneuver(*lab().model, s);
  const double m_end = r.summary.steady_shuttle_moment_x;
  EXPECT_NEAR(m_end, -26.0, 0.1 * 26.0);
  EXPECT_TRUE(r.summary.warnings.empty());
  // Holding only the premaneuver deflection needs less: the shuttle's own gravity torque change.
  s.shape_reference = ManeuverSimulationSpec::ShapeReference::Premaneuver;
  const ManeuverSummary pre = simulate_maneuver(*lab().model, s).summary;
  EXPECT_LT(std::abs(pre.steady_shuttle_moment_x), std::abs(m_end));
  // "the magnitude of the shape control moment dwarfs the maneuver moment" (5 ft lb).
  EXPECT_GT(std::abs(m_end), 3 * 5.0);
  std::cout << "[ figures ] shape control: steady shuttle moment " << m_end << " ft lb (paper about -26)\n";
}

TEST(ManeuverSimulation, ShapeAndNaturalControlNullifyTheVibration) {
  // Fig. 15: "The antenna rotations are virtually nullified soon after the end of the maneuver."
  ManeuverSimulationSpec s = roll20();
  s.shape_control = true;
  s.feedback.law = FeedbackLaw::Natural;
  const ManeuverHistory both = simulate_maneuver(*lab().model, s).history;
  const ManeuverHistory none = simulate_maneuver(*lab().model, roll20()).history;
  // The vibration energy (about the quasi-static equilibrium): shape control's load step at
  // t = 0 sets the premaneuver deflection vibrating (its peak, 0.091 ft lb at 0.24 s); by 8 s it
  // is 1/390 of that peak and 1.45 % of the uncontrolled run's (the rest is mostly the
  // uncontrolled mode 11). Stated: 2 % and 5 %.
  EXPECT_LT(both.energy.back(), 0.02 * peak(both.energy));
  EXPECT_LT(both.energy.back(), 0.05 * none.energy.back());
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
  const ManeuverHistory fixed = simulate_maneuver(*lab().model, s).history;
  const ManeuverHistory h = simulate_maneuver(*lab().model, sched).history;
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
  const ManeuverHistory none = simulate_maneuver(*lab().model, roll20()).history;
  for (FeedbackLaw law : {FeedbackLaw::Natural, FeedbackLaw::PolePlacement, FeedbackLaw::UniformDamping, FeedbackLaw::Decentralized}) {
    ManeuverSimulationSpec s = roll20();
    s.feedback.law = law;
    s.feedback.rho = -1.0;
    const ManeuverHistory h = simulate_maneuver(*lab().model, s).history;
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
  const ManeuverHistory none = simulate_maneuver(*lab().model, roll20()).history;
  ManeuverSimulationSpec s = roll20();
  s.feedback.law = FeedbackLaw::Decentralized;
  const ManeuverHistory h = simulate_maneuver(*lab().model, s).history;
  EXPECT_LT(mean_kinetic(h, 6, 8), 0.01 * mean_kinetic(none, 6, 8));
  EXPECT_LT(peak(h.kinetic_energy), peak(none.kinetic_energy));
  s.feedback.actuators = {{Actuator::Kind::Force, "nowhere", 0}};
  EXPECT_THROW(simulate_maneuver(*lab().model, s), InputError);
}

TEST(ManeuverSimulation, TimeVaryingTermsChangeTheResponseAndRunsAreDeterministic) {
  ManeuverSimulationSpec s = roll20();
  const ManeuverHistory a = simulate_maneuver(*lab().model, s).history;
  const ManeuverHistory b = simulate_maneuver(*lab().model, s).history;
  EXPECT_EQ(a.energy, b.energy);
  s.time_varying_terms = false;
  const ManeuverHistory c = simulate_maneuver(*lab().model, s).history;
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
  const ManeuverHistory h = simulate_maneuver(*lab().model, s).history;
  const int i5 = at_time(h, 5.0);
  EXPECT_NE(h.energy[i5], h.energy[i5 - 1]);
  s.output_dt = 0.01;
  const ManeuverHistory fine = simulate_maneuver(*lab().model, s).history;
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
    EXPECT_EQ(e.field, "duration_s");
  }
  s = roll20();
  s.feedback.controlled_modes = 13;
  EXPECT_THROW(simulate_maneuver(*lab().model, s), InputError);
}

// --- The plant, the run and its contributions (issue 14) ---

// Energy balance, term by term (Basilisk's energy contributions): E = sum (u'^2 + lambda u^2)/2
// changes at the rate of the sum of the terms' powers. Integrated by Simpson's rule on a 1 ms
// output grid and compared with the energy history; every term is reported, the gyroscopic one
// vanishes identically (Gbar is skew). Returns the recorded run.
ManeuverResult check_energy_balance(const QuasimodalModel& model, ManeuverSimulationSpec s, const std::set<std::string>& expected_terms) {
  s.record_power = true;
  s.output_dt = 0.001;
  const ManeuverResult r = simulate_maneuver(model, s);
  const ManeuverHistory& h = r.history;
  EXPECT_TRUE(r.summary.completed()) << r.summary.brief_report();
  EXPECT_EQ(std::set<std::string>(h.power_terms.begin(), h.power_terms.end()), expected_terms);
  const int n = static_cast<int>(h.t.size()), terms = static_cast<int>(h.power.rows());
  EXPECT_EQ(h.power.cols(), n);
  const Eigen::RowVectorXd total = h.power.colwise().sum();
  // Gross work: the scale of the balance (terms cancel each other, e.g. shape control and gravity).
  double gross = 0, work = 0, worst = 0;
  for (int j = 0; j < terms; ++j)
    for (int i = 1; i < n; ++i) gross += 0.5 * (std::abs(h.power(j, i - 1)) + std::abs(h.power(j, i))) * s.output_dt;
  for (int i = 2; i < n; i += 2) {
    work += s.output_dt / 3 * (total(i - 2) + 4 * total(i - 1) + total(i));
    worst = std::max(worst, std::abs(h.energy_from_undeformed[i] - h.energy_from_undeformed[0] - work));
  }
  // Stated tolerance: 1e-7 of the gross work (measured: ~1e-8; CVODE rtol 1e-8, and Simpson's
  // rule is only O(dt^2) at the kinks of the bang-bang switches).
  EXPECT_LT(worst, 1e-7 * gross) << "gross work " << gross;
  for (int j = 0; j < terms; ++j) {
    if (h.power_terms[j] == "Gbar (gyroscopic)") {
      EXPECT_LT(h.power.row(j).cwiseAbs().maxCoeff(), 1e-12 * h.power.cwiseAbs().maxCoeff());
    }
  }
  std::cout << "[ figures ] energy balance: worst |E - E0 - integral of the powers| = " << worst << " ft lb, gross work " << gross << " ft lb\n";
  return r;
}

int term(const ManeuverHistory& h, const std::string& name) {
  for (size_t j = 0; j < h.power_terms.size(); ++j)
    if (h.power_terms[j] == name) return static_cast<int>(j);
  ADD_FAILURE() << "no power term " << name;
  return 0;
}

double work_of(const ManeuverHistory& h, int j) {
  double w = 0;
  for (int i = 1; i < h.power.cols(); ++i) w += 0.5 * (h.power(j, i - 1) + h.power(j, i)) * (h.t[i] - h.t[i - 1]);
  return w;
}

const std::set<std::string> kTimeVarying = {"Gbar (gyroscopic)", "Kbar (stiffness change)", "follower stiffness of the shuttle moment"};

TEST(ManeuverEnergy, BalanceTermByTermWithEveryModalContribution) {
  ManeuverSimulationSpec s = roll20();
  s.gravity_correction = true;
  s.shape_control = true;
  s.feedback.law = FeedbackLaw::Natural;
  s.feedback.schedule = GainSchedule{};
  const std::string shape = "modal actuators: shape control (Figs. 14, 15)";
  const std::string law = "modal actuators: " + control_law(FeedbackLaw::Natural).make(*lab().model, s)->name();
  std::set<std::string> terms = {shape, law, "gravity load", "maneuver moment (Eq. 7, shuttle)", "gravity correction (Fig. 12a)"};
  terms.insert(kTimeVarying.begin(), kTimeVarying.end());
  const ManeuverResult r = check_energy_balance(*lab().model, s, terms);
  const ManeuverHistory& h = r.history;
  // Shape control's actuators work against the gravity load they cancel; natural control takes
  // energy out of the vibration.
  const double shape_work = work_of(h, term(h, shape)), gravity_work = work_of(h, term(h, "gravity load")),
               law_work = work_of(h, term(h, law));
  EXPECT_LT(shape_work * gravity_work, 0.0);
  EXPECT_LT(law_work, 0.0);
  std::cout << "[ figures ] work over the run: shape control " << shape_work << ", natural control " << law_work
            << ", gravity load " << gravity_work << " ft lb\n";
  // Recording the split integrates the shares as extra states (Eq. 19 is linear): the motion is
  // the plain run's to within the integration tolerance.
  ManeuverSimulationSpec plain = s;
  plain.output_dt = 0.001;
  const ManeuverHistory hp = simulate_maneuver(*lab().model, plain).history;
  ASSERT_EQ(hp.energy.size(), h.energy.size());
  double worst = 0, peak = 0;
  for (std::size_t i = 0; i < h.energy.size(); ++i) {
    worst = std::max(worst, std::abs(h.energy[i] - hp.energy[i]));
    peak = std::max(peak, std::abs(hp.energy[i]));
  }
  EXPECT_LT(worst, 1e-6 * peak);
}

TEST(ManeuverEnergy, AModalLawAloneIsReportedUnderItsName) {
  ManeuverSimulationSpec s = roll20();
  s.feedback.law = FeedbackLaw::PolePlacement;
  const std::string law = "modal actuators: " + control_law(FeedbackLaw::PolePlacement).make(*lab().model, s)->name();
  std::set<std::string> terms = {law, "gravity load", "maneuver moment (Eq. 7, shuttle)"};
  terms.insert(kTimeVarying.begin(), kTimeVarying.end());
  const ManeuverResult r = check_energy_balance(*lab().model, s, terms);
  // One commander: no share states, the plain run's layout.
  EXPECT_EQ(ManeuverRun(*lab().model, s).layout().modal_actuator_shares.size, 0);
}

TEST(ManeuverEnergy, BalanceWithDiscreteActuatorsAndDistributedForces) {
  ManeuverSimulationSpec d = roll20();
  d.feedback.law = FeedbackLaw::Decentralized;
  std::set<std::string> terms = {"gravity load", "discrete actuators", "maneuver moment (Eq. 7, shuttle)"};
  terms.insert(kTimeVarying.begin(), kTimeVarying.end());
  const ManeuverResult r = check_energy_balance(*lab().model, d, terms);
  // The collocated feedback only takes energy out of the vibration.
  EXPECT_LT(work_of(r.history, term(r.history, "discrete actuators")), 0.0);

  ManeuverSimulationSpec e = roll20();
  e.actuation = ManeuverActuation::Distributed;
  e.time_varying_terms = false;
  const ManeuverResult q = check_energy_balance(*lab().model, e, {"gravity load", "maneuver forces (Eq. 12, distributed)"});
  EXPECT_EQ(q.history.power.row(term(q.history, "maneuver forces (Eq. 12, distributed)")).cwiseAbs().maxCoeff(), 0.0);
}

TEST(ManeuverPlant, OneConstPlantServesConcurrentRuns) {
  // The quasimodal model is immutable: runs on it in parallel equal the same runs in turn.
  ManeuverSimulationSpec a = roll20(), b = roll20();
  b.shape_control = true;
  b.feedback.law = FeedbackLaw::Natural;
  const ManeuverHistory ha = simulate_maneuver(*lab().model, a).history, hb = simulate_maneuver(*lab().model, b).history;
  ManeuverHistory pa, pb;
  std::thread t1([&] { pa = simulate_maneuver(*lab().model, a).history; });
  std::thread t2([&] { pb = simulate_maneuver(*lab().model, b).history; });
  t1.join();
  t2.join();
  EXPECT_EQ(pa.energy, ha.energy);
  EXPECT_EQ(pb.energy, hb.energy);
}

TEST(ManeuverRun, TheStateLayoutNamesItsBlocks) {
  ManeuverSimulationSpec s = roll20();
  s.feedback.law = FeedbackLaw::Decentralized;
  const ManeuverRun run(*lab().model, s);
  const ManeuverStateLayout& L = run.layout();
  const int k = lab().model->size();
  EXPECT_EQ(L.u.start, 0);
  EXPECT_EQ(L.v.start, k);
  EXPECT_EQ(L.modal_actuators.start, 2 * k);
  EXPECT_EQ(L.discrete_actuators.start, 3 * k);
  EXPECT_EQ(L.discrete_actuators.size, 19);
  EXPECT_EQ(L.effort, 3 * k + 19);
  EXPECT_EQ(L.size, 3 * k + 19 + 1);
  const Eigen::VectorXd y0 = run.initial_state();
  EXPECT_EQ(L.u.of(y0), lab().model->static_deflection());
  EXPECT_EQ(y0.tail(y0.size() - k).cwiseAbs().maxCoeff(), 0.0);
  // Without discrete actuators the block is empty.
  EXPECT_EQ(ManeuverRun(*lab().model, roll20()).layout().size, 3 * k + 1);
}

// The quasi-static reference reuses its last factorisation while the KKT matrix keeps its bits
// (after the maneuver): the same numbers as factorising every sample afresh, and fewer
// factorisations than samples.
TEST(ManeuverRun, ReusedReferenceFactorisationGivesTheSameBits) {
  ManeuverSimulationSpec s = roll20();
  s.shape_control = true;
  s.feedback.law = FeedbackLaw::Natural;
  ManeuverRun reuse(*lab().model, s), fresh(*lab().model, s);
  fresh.reuse_reference_factorisation(false);
  const int k = lab().model->size();
  const Eigen::VectorXd y0 = reuse.initial_state();
  const Eigen::VectorXd u = reuse.layout().u.of(y0), v = Eigen::VectorXd::LinSpaced(k, -1e-3, 1e-3);
  Eigen::VectorXd ur1(k), vr1(k), ur2(k), vr2(k);
  int samples = 0;
  for (int i = 0; i <= 400; ++i, ++samples) {
    const double t = 0.02 * i;
    reuse.reference(t, u, v, ur1, vr1);
    fresh.reference(t, u, v, ur2, vr2);
    ASSERT_EQ(std::memcmp(ur1.data(), ur2.data(), sizeof(double) * k), 0) << "t = " << t;
    ASSERT_EQ(std::memcmp(vr1.data(), vr2.data(), sizeof(double) * k), 0) << "t = " << t;
  }
  EXPECT_EQ(fresh.reference_factorisations(), samples);
  EXPECT_LT(reuse.reference_factorisations(), samples * 3 / 4);
}

TEST(ControlLaws, EveryLawIsRegisteredOnceWithAName) {
  std::set<int> laws;
  std::set<std::string> names;
  for (const ControlLawEntry& e : control_laws()) {
    laws.insert(static_cast<int>(e.law));
    names.insert(e.name);
    EXPECT_EQ(e.make == nullptr, e.law == FeedbackLaw::None) << e.name;
    if (!e.make) continue;
    ManeuverSimulationSpec s = roll20();
    s.feedback.law = e.law;
    const auto c = e.make(*lab().model, s);
    ASSERT_TRUE(c);
    EXPECT_FALSE(c->name().empty());
  }
  EXPECT_EQ(laws.size(), control_laws().size());
  EXPECT_EQ(names.size(), control_laws().size());
  for (FeedbackLaw law : {FeedbackLaw::None, FeedbackLaw::Natural, FeedbackLaw::PolePlacement, FeedbackLaw::UniformDamping, FeedbackLaw::Decentralized})
    EXPECT_EQ(control_law(law).law, law);
  // Only natural control takes the gain schedule (Fig. 16).
  ManeuverSimulationSpec s = roll20();
  s.feedback.law = FeedbackLaw::UniformDamping;
  s.feedback.schedule = GainSchedule{};
  EXPECT_THROW(simulate_maneuver(*lab().model, s), InputError);
}

TEST(ManeuverSummary, AFailedIntegrationIsReportedWithTheHistoryReached) {
  ManeuverSimulationSpec s = roll20();
  s.ode.max_steps_per_output = 3;  // CVODE gives up early (too much work)
  const ManeuverResult r = simulate_maneuver(*lab().model, s);
  EXPECT_FALSE(r.summary.completed());
  EXPECT_EQ(r.summary.termination, ManeuverTermination::Failed);
  EXPECT_NE(r.summary.message.find("CVODE"), std::string::npos) << r.summary.message;
  EXPECT_EQ(r.summary.brief_report().rfind("failed: ", 0), 0u);
  const ManeuverHistory& h = r.history;
  ASSERT_GE(h.t.size(), 1u);
  EXPECT_LT(h.t.size(), 401u);
  EXPECT_EQ(h.modal_energy.cols(), static_cast<Eigen::Index>(h.t.size()));
  EXPECT_EQ(h.shuttle_moment.cols(), static_cast<Eigen::Index>(h.t.size()));
  EXPECT_EQ(r.summary.final_energy, round_off_to_zero(h.energy.back(), r.summary.energy_scale, kEnergyRoundOff));
  // A complete run says so.
  const ManeuverResult ok = simulate_maneuver(*lab().model, roll20());
  EXPECT_TRUE(ok.summary.completed());
  EXPECT_EQ(ok.summary.brief_report().rfind("completed: integrated to 8", 0), 0u) << ok.summary.brief_report();
}

TEST(ManeuverSummary, WindowMeanOfNoSampleIsNaN) {
  const std::vector<double> t = {0, 1, 2};
  EXPECT_EQ(window_mean(t, [](size_t i) { return double(i); }, 0.5, 2.0), 1.5);
  EXPECT_TRUE(std::isnan(window_mean(t, [](size_t) { return 1.0; }, 5, 6)));
}

}  // namespace
}  // namespace scole
