// The "equilibrium" and "joint-placement" kinds through the same path as the CLI and server.
#include <gtest/gtest.h>

#include <cmath>

#include "api/errors.hpp"
#include "api/job_kind.hpp"

using nlohmann::json;
using namespace scole::api;

TEST(EquilibriumKind, HoldingMomentGrowsLikeSineOfTheRoll) {
  const json r0 = run_spec(normalize_spec({{"kind", "equilibrium"}, {"params", {{"roll_deg", 0}}}}));
  const json r20 = run_spec(normalize_spec({{"kind", "equilibrium"}, {"params", {{"roll_deg", 20}}}}));
  EXPECT_LT(r0["holding_moment_magnitude"].get<double>(), 0.05);
  // Rigid bound m g d sin(20 deg) = 23.884 * 32.174 * 0.011934 * 0.342 = 3.14 ft lb; the flexible
  // appendage leans back toward the vertical, moving the mass centre under the joint, so less
  // is needed (ours 1.26 ft lb: the flexible softening C ~ 5.4 ft lb/rad takes 1.9 of it).
  const double rigid = 23.884 * 32.174 * 0.011934 * std::sin(20 * 3.14159265358979 / 180);
  const double m = r20["holding_moment"][0].get<double>();
  EXPECT_LT(std::abs(m), rigid);
  EXPECT_GT(std::abs(m), 0.2 * rigid);
  EXPECT_EQ(r20["deflection"].size(), r20["nodes"].size());
}

TEST(EquilibriumKind, FreeSolveReturnsToTheHorizontal) {
  const json r = run_spec(normalize_spec({{"kind", "equilibrium"}, {"params", {{"roll_deg", 10}, {"free", true}}}}));
  EXPECT_TRUE(r["converged"].get<bool>());
  EXPECT_LT(r["orientation_angle_deg"].get<double>(), 0.5);
  EXPECT_LT(r["holding_moment_magnitude"].get<double>(), 1e-6);
}

TEST(EquilibriumKind, RejectsMixedOrientationParams) {
  try {
    normalize_spec({{"kind", "equilibrium"}, {"params", {{"roll_deg", 10}, {"axis", {1, 0, 0}}, {"angle_deg", 5}}}});
    FAIL();
  } catch (const ApiError& e) {
    EXPECT_EQ(e.field, "params.axis");
  }
}

TEST(JointPlacementKind, ProposesAJointAboveTheMassCenterAtTheMargin) {
  const json r = run_spec(normalize_spec({{"kind", "joint-placement"}, {"params", {{"roll_deg", 0}, {"margin_ft", 0.02}}}}));
  EXPECT_NEAR(r["joint"][2].get<double>() - r["mass_center"][2].get<double>(), 0.02, 1e-9);
  EXPECT_GT(r["critical_margin_ft"].get<double>(), 0.0);
  EXPECT_LT(r["critical_margin_ft"].get<double>(), 0.02);
}
