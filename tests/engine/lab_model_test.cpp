// The laboratory SCOLE against the paper: masses (Tables 2-3, I_B), the static deflection
// (Table 3's true mass centre) and the natural frequencies (Tables 4 and 5).
#include <gtest/gtest.h>

#include <cmath>

#include "engine/analysis/lab_cases.hpp"
#include "engine/common/errors.hpp"
#include "engine/model/lab_data.hpp"

using namespace scole;

namespace {

const double kActual[20] = {0.0, 0.02661800, 0.03335345, 0.27527161, 0.27528201, 1.02135153, 1.09274338,
                            2.86993771, 4.14099978, 7.21202381, 11.8888566, 11.9975825, 11.9979985, 14.5271386,
                            17.8807340, 23.9951935, 23.9951971, 29.4618566, 31.9790379, 35.6083428};
// Zero gravity: paper modes 6-11, 14, 18-20 are the elastic ones (rows of Table 4).
const double kZeroG[10] = {0.95626111, 1.02205468, 2.85798288, 4.12238565, 7.13573328,
                           11.8067296, 14.4703039, 29.3765971, 31.8650183, 35.5681068};
const double kRigidAntenna[7] = {0.95781737, 1.02304393, 2.91078995, 4.77249201, 7.53400307, 14.3285908, 18.0655372};
const double kCant0[9] = {0.90329379, 0.92231250, 2.85838001, 4.11631152, 7.18829155, 11.8569533, 14.5078152, 29.4282394, 31.9410827};
const double kCant180[9] = {0.74059481, 0.74130235, 2.84157907, 4.06401370, 7.03295933, 11.6900310, 14.3982264, 29.2763643, 31.7363829};

ModalResult run_case(LabCase c, int count, double roll = 0, JointPlacement jp = JointPlacement::Table3) {
  const LabCaseModel m = build_lab_case(c, lab_defaults(), SystemOptions{}, roll, jp);
  FloatingSystem fs(m.structure, m.options);
  ModalOptions opt = m.modal;
  opt.eigen.count = count;
  return modal_analysis(fs, opt);
}

double rel(double ours, double paper) { return std::abs(ours / paper - 1.0); }

}  // namespace

TEST(LabModel, TotalMassMatchesThePaper) {
  FloatingSystem fs(build_lab_structure(lab_defaults()), SystemOptions{});
  EXPECT_NEAR(fs.floating_mass(), lab::kTotalMass, 1e-3);
}

TEST(LabModel, InertiaAboutTheJointEqualsIB) {
  // The plate inertia is recovered from I_B: the assembled rigid-body inertia about the
  // Table 3 joint must return I_B (a check of the recovery and of the mass matrix).
  LabParams p = lab_defaults();
  p.include_cable = false;
  p.gravity = 0;
  FloatingSystem fs(build_lab_structure(p), SystemOptions{});
  const LinearSystem lin = fs.linearize(fs.solve_held(Matrix3d::Identity()));
  const Eigen::MatrixXd M(lin.M);
  const Matrix3d I = M.block<3, 3>(lin.offset_rotation(), lin.offset_rotation());
  EXPECT_LT((I - lab::inertia_about_joint()).cwiseAbs().maxCoeff(), 1e-9);
  // And the plate's own inertia is physical (positive definite).
  const Matrix3d plate = fs.structure().body->inertia_about_center;
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Matrix3d>(plate).eigenvalues().minCoeff(), 0.0);
}

TEST(LabModel, RigidMassCenterNearTable3) {
  // The mast length is derived from Table 3's z (docs/model.md); x and y follow from the hub
  // direction. Tolerance 2e-5 ft.
  FloatingSystem fs(build_lab_structure(lab_defaults()), SystemOptions{});
  StaticState st;
  LabParams p = lab_defaults();
  p.gravity = 0;
  FloatingSystem fs0(build_lab_structure(p), SystemOptions{});
  st = fs0.solve_held(Matrix3d::Identity());
  const Vector3d mc = fs0.joint() + st.first_moment / fs0.floating_mass();
  EXPECT_LT((mc - lab::kRigidMassCenter).cwiseAbs().maxCoeff(), 2e-5);
  EXPECT_NEAR(lab_defaults().mast_length, 9.955, 0.001);
}

TEST(LabModel, StaticDeflectionMovesTheMassCenterLikeTable3) {
  // Table 3: true minus rigid mass centre = (-0.000706, -0.001223, -0.000442) ft. Each
  // component within 5% (ours: 3%, 1.4%, 0.1%).
  LabParams p = lab_defaults();
  const Vector3d deformed = true_mass_center(p, SystemOptions{});
  p.gravity = 0;
  FloatingSystem fs0(build_lab_structure(p), SystemOptions{});
  const Vector3d rigid = fs0.joint() + fs0.solve_held(Matrix3d::Identity()).first_moment / fs0.floating_mass();
  const Vector3d shift = deformed - rigid, paper = lab::kTrueMassCenter - lab::kRigidMassCenter;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(shift(i), paper(i), 0.05 * std::abs(paper(i))) << "component " << i;
}

TEST(LabModel, NewtonFindsTheEquilibriumWithTheTable3Joint) {
  const ModalResult r = run_case(LabCase::Actual, 3, 0, JointPlacement::Table3);
  EXPECT_TRUE(r.static_state.converged);
  EXPECT_LT(r.static_state.holding_moment.norm(), 1e-6);
  EXPECT_LT(r.static_state.iterations, 10);
}

TEST(LabModel, NewtonReportsFailureClearly) {
  // The state says whether Newton's test passed; a caller that needs an equilibrium checks it.
  const LabCaseModel m = build_lab_case(LabCase::Actual, lab_defaults(), SystemOptions{}, 0, JointPlacement::Table3);
  FloatingSystem fs(m.structure, m.options);
  const StaticState st = fs.solve_free(Matrix3d::Identity(), 0);
  EXPECT_FALSE(st.converged);
  EXPECT_EQ(st.iterations, 0);
  EXPECT_GT(st.holding_moment.norm(), 1e-6);  // the tilted start is not balanced
  EXPECT_TRUE(fs.solve_free(Matrix3d::Identity()).converged);
  EXPECT_TRUE(fs.solve_held(Matrix3d::Identity()).converged);  // a direct solve: the state it is asked for
  try {
    require_converged(st, "the test");
    FAIL() << "no error";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("did not converge in 0 Newton iterations"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("the test needs a converged equilibrium"), std::string::npos) << e.what();
  }
  // The modal analysis checks it.
  ModalOptions opt = m.modal;
  opt.eigen.count = 3;
  opt.newton_iterations = 0;
  EXPECT_THROW(modal_analysis(fs, opt), NumericalError);
  opt.newton_iterations = 50;
  EXPECT_TRUE(modal_analysis(fs, opt).static_state.converged);
}

// Table 4's pairing by shape (docs/validation.md): the paper's rows' families (0 Hz rigid; 12, 13,
// 16, 17, the rows the massless-cable column leaves empty, cable string; the rest structure).
std::vector<ModeFamily> paper_families_actual() {
  std::vector<ModeFamily> f(20, ModeFamily::Structure);
  f[0] = ModeFamily::Rigid;
  for (int k : {11, 12, 15, 16}) f[k] = ModeFamily::CableString;
  return f;
}

TEST(Table4, ActualCase) {
  const ModalResult r = run_case(LabCase::Actual, 20);
  ASSERT_EQ(r.modes.size(), 20u);
  std::vector<ModeFamily> fams;
  for (const Mode& m : r.modes) fams.push_back(mode_family(m));
  const std::vector<int> pair = pair_rows_by_family(paper_families_actual(), fams);
  for (int k = 0; k < 20; ++k) ASSERT_GE(pair[k], 0) << "paper mode " << k + 1 << " unpaired";
  EXPECT_LT(std::abs(r.modes[pair[0]].frequency_hz), 1e-4);  // yaw: exactly free
  // Modes 2-3 are the net of large opposite gravity terms: 3% (ours +0.3%, -0.05%).
  EXPECT_LT(rel(r.modes[pair[1]].frequency_hz, kActual[1]), 0.03);
  EXPECT_LT(rel(r.modes[pair[2]].frequency_hz, kActual[2]), 0.03);
  for (int k = 3; k < 20; ++k) {
    // 1.5% for the cable-string modes 12, 13, 16, 17 (ours 1.25% low: docs/model.md), 1% else.
    const bool cable = (k == 11 || k == 12 || k == 15 || k == 16);
    const double tol = cable ? 0.015 : 0.01;
    EXPECT_LT(rel(r.modes[pair[k]].frequency_hz, kActual[k]), tol) << "paper mode " << k + 1 << " with our " << pair[k] + 1 << ": "
                                                                    << r.modes[pair[k]].frequency_hz;
  }
  // By shape, the paper's appendage mode 11 (11.889 Hz, also in the massless-cable column) is our
  // mode 13 (within 0.1 %), and the paper's cable modes 12-13 are our 11-12.
  EXPECT_EQ(pair[10], 12);
  EXPECT_EQ(pair[11], 10);
  EXPECT_EQ(pair[12], 11);
  EXPECT_LT(rel(r.modes[pair[10]].frequency_hz, kActual[10]), 0.001);
}

TEST(Table4, KineticEnergySplitNamesTheFamilies) {
  const ModalResult r = run_case(LabCase::Actual, 20);
  for (const Mode& m : r.modes) {
    const EnergyShare& e = m.energy_share;
    EXPECT_NEAR(e.ground + e.body + e.appendage, 1.0, 1e-12);
    EXPECT_GE(e.ground, 0.0);
    EXPECT_GE(e.appendage, 0.0);
  }
  // Exactly four cable-string modes in the lowest 20 (ours 11, 12, 16, 17), each nearly all cable;
  // the pendulum modes 4-5 move the shuttle and appendage, the cable carries almost nothing.
  int cable = 0;
  for (const Mode& m : r.modes) cable += mode_family(m) == ModeFamily::CableString;
  EXPECT_EQ(cable, 4);
  for (int k : {10, 11, 15, 16}) EXPECT_GT(r.modes[k].energy_share.ground, 0.9) << "mode " << k + 1;
  for (int k : {3, 4}) EXPECT_LT(r.modes[k].energy_share.ground, 0.05) << "mode " << k + 1;
  // Appendage bending: mostly appendage.
  for (int k : {5, 6, 12}) EXPECT_GT(r.modes[k].energy_share.appendage, 0.5) << "mode " << k + 1;
  // The massless cable has no cable energy at all.
  for (const Mode& m : run_case(LabCase::MasslessCable, 12).modes) EXPECT_EQ(m.energy_share.ground, 0.0);
}

TEST(Table4, ShareOfARigidPendulumIsAllBody) {
  // A lone rigid body on a joint (no cable, no appendage): every mode's energy is the body's.
  Structure s;
  s.nodes = {{0, 0, 0}};
  RigidBody b;
  b.mass = 10;
  b.mass_center = {0, 0, -0.5};
  b.inertia_about_center = Vector3d(3, 4, 5).asDiagonal();
  s.body = b;
  s.gravity = {0, 0, -32.174};
  FloatingSystem fs(s, SystemOptions{});
  ModalOptions o;
  o.eigen.count = 3;
  o.eigen.method = EigenMethod::Dense;
  for (const Mode& m : modal_analysis(fs, o).modes) EXPECT_NEAR(m.energy_share.body, 1.0, 1e-12);
}

TEST(Table4, PairingByFamilyKeepsOrderWithinEachFamily) {
  using F = ModeFamily;
  const std::vector<int> p = pair_rows_by_family({F::Rigid, F::Structure, F::CableString, F::Structure, F::CableString},
                                                 {F::Rigid, F::CableString, F::CableString, F::Structure, F::Structure});
  EXPECT_EQ(p, (std::vector<int>{0, 3, 1, 4, 2}));
  EXPECT_EQ(pair_rows_by_family({F::Structure, F::Structure}, {F::Structure}), (std::vector<int>{0, -1}));
}

TEST(Table4, MasslessCableDropsTheCableModes) {
  const ModalResult r = run_case(LabCase::MasslessCable, 12);
  // Paper's column: modes 1-11, 14, 15 ... with no cable-bending modes.
  const double paper[12] = {0.0, 0.02661800, 0.03335345, 0.27550803, 0.27551848, 1.02136222,
                            1.09275532, 2.86993909, 4.14100682, 7.21203514, 11.8892693, 14.5271319};
  EXPECT_LT(std::abs(r.modes[0].frequency_hz), 1e-4);
  EXPECT_LT(rel(r.modes[1].frequency_hz, paper[1]), 0.03);
  EXPECT_LT(rel(r.modes[2].frequency_hz, paper[2]), 0.03);
  for (int k = 3; k < 12; ++k) {
    EXPECT_LT(rel(r.modes[k].frequency_hz, paper[k]), 0.01) << "mode " << k + 1;
  }
}

TEST(Table4, ZeroGravityHasSixRigidModesAndElasticWithinHalfAPercent) {
  const ModalResult r = run_case(LabCase::ZeroGravity, 16);
  for (int k = 0; k < 6; ++k) EXPECT_LT(std::abs(r.modes[k].frequency_hz), 1e-4) << "mode " << k + 1;
  for (int k = 0; k < 10; ++k) EXPECT_LT(rel(r.modes[6 + k].frequency_hz, kZeroG[k]), 0.005) << "elastic mode " << k + 1;
}

TEST(Table4, RigidAntennaWithinOnePercent) {
  const ModalResult r = run_case(LabCase::RigidAntenna, 13);
  for (int k = 0; k < 6; ++k) EXPECT_LT(std::abs(r.modes[k].frequency_hz), 1e-4);
  for (int k = 0; k < 7; ++k) EXPECT_LT(rel(r.modes[6 + k].frequency_hz, kRigidAntenna[k]), 0.01) << "elastic mode " << k + 1;
}

TEST(Table5, CantileverAtZeroAndOneEightyDegrees) {
  // 1%: every entry (ours within 0.4% but mode 3 at 180 deg, 0.8% low).
  const ModalResult r0 = run_case(LabCase::Cantilever, 9, 0);
  const ModalResult r180 = run_case(LabCase::Cantilever, 9, 180);
  for (int k = 0; k < 9; ++k) {
    EXPECT_LT(rel(r0.modes[k].frequency_hz, kCant0[k]), 0.01) << "0 deg mode " << k + 1;
    EXPECT_LT(rel(r180.modes[k].frequency_hz, kCant180[k]), 0.01) << "180 deg mode " << k + 1;
  }
  // Gravity splits the first bending pair: hanging is stiffer than standing.
  EXPECT_GT(r0.modes[0].frequency_hz, 1.15 * r180.modes[0].frequency_hz);
}

TEST(LabModel, ModeDescriptionsFollowTheShapes) {
  const ModalResult r = run_case(LabCase::Actual, 8);
  EXPECT_NE(r.modes[0].description.find("yaw"), std::string::npos);
  EXPECT_NE(r.modes[3].description.find("pendulum"), std::string::npos);
  EXPECT_NE(r.modes[5].description.find("bending"), std::string::npos);
  EXPECT_NE(r.modes[5].description.find("x_O z_O"), std::string::npos);
  EXPECT_NE(r.modes[6].description.find("y_O z_O"), std::string::npos);
}
