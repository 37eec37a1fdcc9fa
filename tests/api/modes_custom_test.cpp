// The modes kind on custom structures: rigid-body modes, the automatic element count, the
// mode count limit (issue 10, modes side).
#include <gtest/gtest.h>

#include <cmath>

#include "api/errors.hpp"
#include "api/job_kind.hpp"

using nlohmann::json;

namespace {

const double kPi = 3.14159265358979323846;

json tube(int from, int to) {
  return {{"from", from}, {"to", to}, {"EI", 1648}, {"GJ", 1263}, {"EA", 3.9714e6}, {"mass_per_length", 0.01391}};
}

json spec_of(const json& model, const json& params) { return {{"kind", "modes"}, {"model", model}, {"params", params}}; }

}  // namespace

TEST(ModesCustom, FreeBeamRigidModesAreZeroAndStable) {
  const json model = {{"nodes", {{0, 0, 0}, {10, 0, 0}}}, {"members", {tube(0, 1)}}};
  for (int count : {3, 6, 8}) {
    const json r = scole::api::run_spec(scole::api::normalize_spec(spec_of(model, {{"count", count}})));
    for (int k = 0; k < std::min(count, 6); ++k) {
      EXPECT_EQ(r["modes"][k]["frequency_hz"].get<double>(), 0.0);
      EXPECT_TRUE(r["modes"][k]["stable"].get<bool>());
      EXPECT_TRUE(r["modes"][k]["rigid_body"].get<bool>());
    }
    if (count == 8) {
      const double f7 = 4.7300407449 * 4.7300407449 * std::sqrt(1648 / (0.01391 * 1e4)) / (2 * kPi);
      EXPECT_NEAR(r["modes"][6]["frequency_hz"].get<double>(), f7, 1e-3 * f7);
      EXPECT_EQ(r["modes"][0]["description"], "rigid-body translation along x");
    }
    EXPECT_GT(r["solver"]["rigid_mode_threshold"].get<double>(), 0.0);
  }
}

TEST(ModesCustom, DefaultElementCountConvergesModeNine) {
  // 9-ft cantilever: mode 9 (5th bending) within 0.5 % of closed form with the default;
  // "elements": 4 is honoured (and 14 % high).
  const double b5 = 14.1371654913, f9 = b5 * b5 * std::sqrt(1648 / (0.01391 * std::pow(9.0, 4))) / (2 * kPi);
  json model = {{"nodes", {{0, 0, 0}, {9, 0, 0}}}, {"members", {tube(0, 1)}}, {"supports", {0}}};
  const json norm = scole::api::normalize_spec(spec_of(model, {{"count", 10}}));
  EXPECT_EQ(norm["model"]["members"][0]["elements"], "auto");
  EXPECT_EQ(scole::api::normalize_spec(norm), norm);  // the normalized form is accepted unchanged
  const json r = scole::api::run_spec(norm);
  EXPECT_NEAR(r["frequencies_hz"][8].get<double>(), f9, 0.005 * f9);
  EXPECT_TRUE(r["mesh"]["automatic"].get<bool>());
  EXPECT_TRUE(r["mesh"]["converged"].get<bool>());
  EXPECT_GT(r["mesh"]["elements_per_member"][0].get<int>(), 4);
  model["members"][0]["elements"] = 4;
  const json r4 = scole::api::run_spec(scole::api::normalize_spec(spec_of(model, {{"count", 10}})));
  EXPECT_GT(r4["frequencies_hz"][8].get<double>(), 1.10 * f9);
  EXPECT_EQ(r4["mesh"]["elements_per_member"][0], 4);
  EXPECT_FALSE(r4["mesh"]["automatic"].get<bool>());
}

TEST(ModesCustom, CountAboveTheDegreesOfFreedom) {
  json model = {{"nodes", {{0, 0, 0}, {9, 0, 0}}}, {"members", {tube(0, 1)}}, {"supports", {0}}};
  model["members"][0]["elements"] = 2;  // 12 degrees of freedom
  try {
    scole::api::normalize_spec(spec_of(model, {{"count", 13}}));
    FAIL() << "expected a 400";
  } catch (const scole::api::ApiError& e) {
    EXPECT_EQ(e.http_status, 400);
    EXPECT_EQ(e.field, "params.count");
    EXPECT_NE(std::string(e.what()).find("12 degrees of freedom"), std::string::npos) << e.what();
  }
  EXPECT_EQ(scole::api::normalize_spec(spec_of(model, {{"count", 12}}))["params"]["count"], 12);
  // The default count (20) is lowered to what the structure has.
  const json norm = scole::api::normalize_spec(spec_of(model, json::object()));
  EXPECT_EQ(norm["params"]["count"], 12);
  EXPECT_EQ(scole::api::run_spec(norm)["modes"].size(), 12u);
  // With the automatic count the mesh is refined until it has the modes asked for.
  model["members"][0].erase("elements");
  const json r = scole::api::run_spec(scole::api::normalize_spec(spec_of(model, {{"count", 60}})));
  EXPECT_EQ(r["modes"].size(), 60u);
}

TEST(ModesCustom, ElementsAutoIsAcceptedAndOtherStringsRefused) {
  json model = {{"nodes", {{0, 0, 0}, {9, 0, 0}}}, {"members", {tube(0, 1)}}, {"supports", {0}}};
  model["members"][0]["elements"] = "auto";
  EXPECT_NO_THROW(scole::api::normalize_spec(spec_of(model, {{"count", 2}})));
  model["members"][0]["elements"] = "many";
  try {
    scole::api::normalize_spec(spec_of(model, {{"count", 2}}));
    FAIL();
  } catch (const scole::api::ApiError& e) {
    EXPECT_EQ(e.field, "model.members[0].elements");
  }
}
