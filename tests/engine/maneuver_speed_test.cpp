// Issue 11 item 4's speed-ups of the maneuver model build that must not change a number: the
// preloaded appendage stiffness from a precomputed plan (not the triplet assembly) and the
// gravity-stiffness table's K X without assembling K. Each is compared bit for bit with the
// computation it replaces, on the lab cases the maneuver uses and on a rigid-antenna system
// (P not a selection: the plan does not apply and the assembly runs).
#include <gtest/gtest.h>

#include <cstring>

#include "engine/analysis/floating_system.hpp"
#include "engine/analysis/lab_cases.hpp"
#include "engine/analysis/modal_analysis.hpp"

namespace scole {
namespace {

bool bitwise_equal(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() && std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

// The same compressed storage: pattern and values, bit for bit.
bool same_sparse(SparseMatrix b, SparseMatrix c) {
  b.makeCompressed();
  c.makeCompressed();
  if (b.rows() != c.rows() || b.cols() != c.cols() || b.nonZeros() != c.nonZeros()) return false;
  return std::memcmp(b.outerIndexPtr(), c.outerIndexPtr(), sizeof(int) * (b.outerSize() + 1)) == 0 &&
         std::memcmp(b.innerIndexPtr(), c.innerIndexPtr(), sizeof(int) * b.nonZeros()) == 0 &&
         std::memcmp(b.valuePtr(), c.valuePtr(), sizeof(double) * b.nonZeros()) == 0;
}

Matrix3d roll(double rad) { return Eigen::AngleAxisd(rad, Vector3d::UnitX()).toRotationMatrix(); }

std::vector<FloatingSystem> systems() {
  std::vector<FloatingSystem> out;
  for (LabCase c : {LabCase::MasslessCable, LabCase::Actual}) {
    const LabCaseModel m = build_lab_case(c, lab_defaults(), SystemOptions{});
    out.emplace_back(m.structure, m.options);
  }
  SystemOptions rigid;
  rigid.rigid_group = true;  // P is not a selection: the assembly path
  const LabCaseModel m = build_lab_case(LabCase::MasslessCable, lab_defaults(), rigid);
  out.emplace_back(m.structure, m.options);
  return out;
}

TEST(ManeuverSpeed, PlannedPreloadedStiffnessIsTheAssembledOneBitForBit) {
  for (const FloatingSystem& fs : systems())
    for (double a : {0.0, 0.1, -0.35, 1.2}) {
      const StaticState st = fs.solve_held(roll(a));
      const SparseMatrix planned = fs.preloaded_appendage_stiffness(st.appendage_axial);
      const SparseMatrix assembled = fs.preloaded_appendage_stiffness(st.appendage_axial, /*by_plan=*/false);
      EXPECT_TRUE(same_sparse(planned, assembled)) << "angle " << a;
      EXPECT_TRUE(same_sparse(*st.appendage_stiffness, assembled)) << "angle " << a;
    }
}

// An element with no preload: the assembly drops its terms (another pattern), so the plan is
// not used; the result is still the assembly's.
TEST(ManeuverSpeed, AZeroPreloadFallsBackToTheAssembly) {
  const LabCaseModel m = build_lab_case(LabCase::MasslessCable, lab_defaults(), SystemOptions{});
  const FloatingSystem fs(m.structure, m.options);
  std::vector<double> axial = fs.solve_held(roll(0.2)).appendage_axial;
  ASSERT_GT(axial.size(), 3u);
  axial[2] = 0.0;
  const SparseMatrix assembled = fs.preloaded_appendage_stiffness(axial, false);
  EXPECT_TRUE(same_sparse(fs.preloaded_appendage_stiffness(axial), assembled));
}

TEST(ManeuverSpeed, StiffnessTimesIsTheLinearisedStiffnessTimesXBitForBit) {
  for (const FloatingSystem& fs : systems()) {
    ModalOptions mo;
    mo.eigen.count = 12;
    const ModalResult mr = modal_analysis(fs, mo);
    for (double a : {0.0, 0.1, -0.35}) {
      const StaticState st = fs.solve_held(mr.static_state.orientation * roll(a));
      const LinearSystem L = fs.linearize(st, FloatingSystem::LinearParts::StiffnessOnly);
      const Eigen::MatrixXd KX = L.K * mr.vectors;
      const Eigen::MatrixXd fast = fs.stiffness_times(st, mr.vectors);
      EXPECT_TRUE(bitwise_equal(KX, fast)) << "angle " << a;
      // And the table entry built from it, as the model build computes it.
      EXPECT_TRUE(bitwise_equal(Eigen::MatrixXd(mr.vectors.transpose() * (L.K * mr.vectors)),
                                Eigen::MatrixXd(mr.vectors.transpose() * fast)));
    }
    // A state whose cable preload is not the cached one (the cable block rebuilt).
    StaticState st = fs.solve_held(roll(0.05));
    for (double& n : st.ground_axial) n *= 1.5;
    const Eigen::MatrixXd X = Eigen::MatrixXd::Random(fs.dofs(), 5);
    EXPECT_TRUE(bitwise_equal(Eigen::MatrixXd(fs.linearize(st, FloatingSystem::LinearParts::StiffnessOnly).K * X),
                              fs.stiffness_times(st, X)));
  }
}

}  // namespace
}  // namespace scole
