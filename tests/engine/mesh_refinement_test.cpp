// Refining the lab mesh (issue 11, item 3): every level from 1x to 16x (16x = 160 mast elements,
// 64 per antenna tube, 192 on the cable; about 6,000 degrees of freedom) reaches Newton's
// static equilibrium, and the lowest frequencies converge as the mesh is refined.
#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <string>
#include <vector>

#include "engine/analysis/lab_cases.hpp"

using namespace scole;

namespace {

struct Level {
  int factor;
  ModalResult result;
};

LabParams refined(int factor) {
  LabParams p = lab_defaults();
  p.mast_elements *= factor;              // 10 at 1x
  p.antenna_elements_per_tube *= factor;  // 4 at 1x
  p.cable_elements *= factor;             // 12 at 1x
  return p;
}

ModalResult run_level(int factor, int count) {
  const LabCaseModel m = build_lab_case(LabCase::Actual, refined(factor), SystemOptions{}, 0, JointPlacement::Table3);
  FloatingSystem fs(m.structure, m.options);
  ModalOptions opt = m.modal;
  opt.eigen.count = count;
  return modal_analysis(fs, opt);  // throws NumericalError without a converged equilibrium
}

const std::vector<Level>& levels() {
  static const std::vector<Level> all = [] {
    std::vector<Level> v;
    for (int f : {1, 2, 4, 8, 10, 12, 16}) v.push_back({f, run_level(f, 12)});
    return v;
  }();
  return all;
}

TEST(MeshRefinement, EveryLevelReachesTheStaticEquilibrium) {
  for (const Level& l : levels()) {
    SCOPED_TRACE("refinement " + std::to_string(l.factor) + "x");
    EXPECT_TRUE(l.result.static_state.converged);
    EXPECT_LT(l.result.static_state.iterations, 20);
    EXPECT_EQ(l.result.modes.size(), 12u);
  }
  EXPECT_GT(levels().back().result.dofs, 6000);
}

TEST(MeshRefinement, FrequenciesConvergeAsTheMeshIsRefined) {
  // The elastic frequencies (above 0.1 Hz; consistent masses bound them from above) fall
  // monotonically with refinement (to 5e-6 relative: near convergence a finer mesh may move a
  // frequency up by ~1.4e-6, mode 7 from 12x to 16x, the static state at its round-off floor) and settle: 8x to 16x moves
  // each by less than 1e-4 relative.
  // The pendulum frequencies (the swing about the joint, below 0.1 Hz) hardly depend on the mesh:
  // every level within 1e-5 relative of the 16x value.
  const std::vector<Level>& all = levels();
  const ModalResult& finest = all.back().result;
  for (size_t k = 0; k < finest.modes.size(); ++k) {
    const double f16 = finest.modes[k].frequency_hz;
    SCOPED_TRACE("mode " + std::to_string(k + 1) + ", " + std::to_string(f16) + " Hz at 16x");
    if (f16 == 0.0) continue;  // the rigid yaw about the cable
    for (size_t i = 0; i + 1 < all.size(); ++i) {
      const double coarse = all[i].result.modes[k].frequency_hz, fine = all[i + 1].result.modes[k].frequency_hz;
      if (f16 > 0.1) {
        EXPECT_LE(fine, coarse * (1 + 5e-6)) << std::setprecision(12) << coarse << " -> " << fine << ", " << all[i].factor << "x -> " << all[i + 1].factor << "x";
      } else {
        EXPECT_NEAR(coarse, f16, 1e-5 * f16) << all[i].factor << "x";
      }
    }
    const double f8 = all[3].result.modes[k].frequency_hz;
    EXPECT_NEAR(f8, f16, 1e-4 * f16);
  }
}

}  // namespace
