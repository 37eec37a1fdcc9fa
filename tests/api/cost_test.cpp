// Issue 12 item 15: what one accepted spec may cost. normalize estimates CPU time, memory and
// result size and refuses specs over api::kCostBudget with 400 over_budget naming the driving
// field; every preset (example and scenario) stays accepted.
#include <gtest/gtest.h>

#include <string>

#include "api/cost.hpp"
#include "api/errors.hpp"
#include "api/job_kind.hpp"
#include "api/presets.hpp"

using nlohmann::json;
using namespace scole::api;

namespace {

const json kMaxMesh = {{"preset", "lab"}, {"overrides", {{"mast_elements", 200}, {"antenna_elements_per_tube", 50}, {"cable_elements", 200}}}};

// A straight cantilever chain of `members` x 500 elements, `count` modes with shapes.
json chain_spec(int members, int count) {
  json nodes = json::array(), list = json::array();
  for (int i = 0; i <= members; ++i) nodes.push_back({10.0 * i, 0, 0});
  for (int i = 0; i < members; ++i)
    list.push_back({{"from", i}, {"to", i + 1}, {"EI", 1648}, {"GJ", 1263}, {"EA", 3.97e6}, {"mass_per_length", 0.0139}, {"elements", 500}});
  return {{"kind", "modes"}, {"model", {{"nodes", nodes}, {"members", list}, {"supports", {0}}}}, {"params", {{"count", count}}}};
}

ApiError rejection(const json& spec) {
  try {
    normalize_spec(spec);
  } catch (const ApiError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted: " << spec.dump().substr(0, 300);
  return ApiError(0, "", "");
}

void expect_over_budget(const json& spec, const std::string& field) {
  const ApiError e = rejection(spec);
  EXPECT_EQ(e.http_status, 400);
  EXPECT_EQ(e.code, "over_budget") << e.what();
  EXPECT_EQ(e.field, field) << e.what();
  const std::string m = e.what();
  EXPECT_NE(m.find("estimated"), std::string::npos) << m;
  EXPECT_NE(m.find("limit"), std::string::npos) << m;
  EXPECT_NE(m.find("use "), std::string::npos) << m;  // what to change
}

TEST(CostBudget, EveryPresetExampleAndScenarioIsAccepted) {
  const json p = presets_document();
  for (const auto& k : p["kinds"]) EXPECT_NO_THROW(normalize_spec(k["example"])) << k["example"].dump();
  ASSERT_GT(p["scenarios"].size(), 10u);
  for (const auto& s : p["scenarios"]) EXPECT_NO_THROW(normalize_spec(s["spec"])) << s["spec"].dump();
}

TEST(CostBudget, TheMaximumMeshStabilitySweepOf3601AnglesIsRefused) {
  // Measured before the budget: about 6.5 min and 667 MB.
  const json spec = {{"kind", "stability"}, {"model", kMaxMesh}, {"params", {{"roll_from_deg", -180}, {"roll_to_deg", 180}, {"step_deg", 0.1}}}};
  EXPECT_LT(spec.dump().size(), 260u);  // a few hundred bytes
  expect_over_budget(spec, "params.step_deg");
  // The same mesh at the default 181 angles, and the default mesh at the finest step, are fine.
  EXPECT_NO_THROW(normalize_spec({{"kind", "stability"}, {"model", kMaxMesh}}));
  EXPECT_NO_THROW(normalize_spec({{"kind", "stability"}, {"params", {{"step_deg", 0.1}}}}));
}

TEST(CostBudget, TheCustom4000ElementChainWhoseResultWasThrownAwayIsRefused) {
  // Measured before the budget: 480 MB, then a 104 MB result over the 64 MiB result limit.
  expect_over_budget(chain_spec(8, 200), "params.count");
  // The same chain with few modes, or without shapes, is fine.
  EXPECT_NO_THROW(normalize_spec(chain_spec(8, 20)));
  json no_shapes = chain_spec(8, 200);
  no_shapes["params"]["include_shapes"] = false;
  EXPECT_NO_THROW(normalize_spec(no_shapes));
}

TEST(CostBudget, DenseEigensolutionOfTheMaximumMeshIsRefusedAutoIsNot) {
  json dense = {{"kind", "modes"}, {"model", kMaxMesh}};
  dense["model"]["overrides"]["eigen_solver"] = "dense";
  expect_over_budget(dense, "model");
  EXPECT_NO_THROW(normalize_spec({{"kind", "modes"}, {"model", kMaxMesh}}));
}

TEST(CostBudget, JointPlacementOverAWideRangeOnTheMaximumMeshIsRefused) {
  expect_over_budget({{"kind", "joint-placement"}, {"model", kMaxMesh}, {"params", {{"stable_from_deg", -90}, {"stable_to_deg", 90}}}},
                     "params.stable_to_deg");
  EXPECT_NO_THROW(normalize_spec({{"kind", "joint-placement"}, {"params", {{"stable_from_deg", -90}, {"stable_to_deg", 90}}}}));
}

TEST(CostBudget, TheMessageStatesTheEstimateAndTheLimit) {
  CostEstimate e;
  e.cpu_s = 2 * kCostBudget.cpu_s;
  e.field = "params.step_deg";
  e.advice = "a larger params.step_deg";
  try {
    enforce_budget(e);
    FAIL() << "not refused";
  } catch (const ApiError& err) {
    EXPECT_EQ(err.field, "params.step_deg");
    EXPECT_NE(std::string(err.what()).find("240 s"), std::string::npos) << err.what();
    EXPECT_NE(std::string(err.what()).find("120 s"), std::string::npos) << err.what();
  }
  e.cpu_s = kCostBudget.cpu_s;  // at the budget: accepted
  EXPECT_NO_THROW(enforce_budget(e));
}

}  // namespace
