// The "maneuver-plan" and "maneuver" kinds through the same path as the CLI and server.
#include <gtest/gtest.h>

#include <cmath>

#include "api/errors.hpp"
#include "api/job_failure.hpp"
#include "api/job_kind.hpp"

using nlohmann::json;
using namespace scole::api;

namespace {

std::string rejected_field(const json& spec) {
  try {
    normalize_spec(spec);
  } catch (const ApiError& e) {
    EXPECT_EQ(e.http_status, 400);
    return e.field;
  }
  return "(accepted)";
}

}  // namespace

TEST(ManeuverPlanKind, PaperCaseReachesTheTargetAndReportsBothSwitchings) {
  const json r = run_spec(normalize_spec({{"kind", "maneuver-plan"}, {"params", {{"sample_dt_s", 0.05}, {"samples", 11}}}}));
  EXPECT_NEAR(r["inertia_slug_ft2"].get<double>(), 65.9409, 1e-9);  // the paper's I_B about x_O
  // Ideal rigid bang-bang 2 sqrt(theta I / M) = 4.291 s; the actuator lag makes it longer.
  EXPECT_NEAR(r["rigid_bang_bang_time_s"].get<double>(), 2 * std::sqrt(20 * M_PI / 180 * 65.9409 / 5), 1e-9);
  EXPECT_GT(r["continuous"]["final_time_s"].get<double>(), r["rigid_bang_bang_time_s"].get<double>());
  EXPECT_NEAR(r["continuous"]["samples"]["theta_deg"].back().get<double>(), 20.0, 1e-6);
  EXPECT_EQ(r["samples"]["t_s"].size(), 11u);
  EXPECT_EQ(r["paper"]["final_time_s"], 4.77);
  // The sampled plan (issue 9 item 2): whole samples, at rest on the target, not faster than continuous.
  const int n = r["sampled"]["sample_count"];
  EXPECT_EQ(r["sampled"]["command_levels_ft_lb"].size(), static_cast<std::size_t>(n));
  EXPECT_NEAR(r["final_time_s"].get<double>(), n * 0.05, 1e-9);
  EXPECT_GE(r["final_time_s"].get<double>(), r["continuous"]["final_time_s"].get<double>());
  EXPECT_LT(std::abs(r["terminal_error"]["angle_rad"].get<double>()), 1e-8);
  EXPECT_LT(std::abs(r["terminal_error"]["moment_ft_lb"].get<double>()), 1e-8);
}

// A hold too coarse for the maneuver (fewer than 4 samples within the continuous optimum) is
// found when the plan is solved; the job fails as a 400 naming the parameter.
TEST(ManeuverPlanKind, ASampleTimeTooCoarseForTheManeuverIsA400NamingIt) {
  const json spec = normalize_spec({{"kind", "maneuver-plan"}, {"params", {{"angle_deg", 1}, {"sample_dt_s", 0.5}}}});
  try {
    run_spec(spec);
    FAIL() << "accepted";
  } catch (...) {
    const JobFailure f = job_failure_of(std::current_exception(), spec);
    EXPECT_EQ(f.http_status, 400);
    EXPECT_EQ(f.field, "params.sample_dt_s");
    EXPECT_NE(f.message.find("too coarse"), std::string::npos) << f.message;
  }
}

TEST(ManeuverPlanKind, BadParamsNameTheField) {
  EXPECT_EQ(rejected_field({{"kind", "maneuver-plan"}, {"params", {{"angle_deg", 0}}}}), "params.angle_deg");
  EXPECT_EQ(rejected_field({{"kind", "maneuver-plan"}, {"params", {{"actuator_a", 3}}}}), "params.actuator_a");
  EXPECT_EQ(rejected_field({{"kind", "maneuver-plan"}, {"params", {{"moment_bound", "both"}}}}), "params.moment_bound");
  EXPECT_EQ(rejected_field({{"kind", "maneuver-plan"}, {"params", {{"samples", 1}}}}), "params.samples");
}

TEST(ManeuverKind, ShapeAndNaturalControlRunEndToEnd) {
  const json spec = normalize_spec({{"kind", "maneuver"}, {"params", {{"shape_control", true}, {"control", "natural"}, {"duration_s", 6}}}});
  EXPECT_EQ(spec["params"]["controlled_modes"], 9);
  EXPECT_EQ(spec["params"]["modes"], 12);
  const json r = run_spec(spec);
  const size_t n = r["time_s"].size();
  EXPECT_EQ(n, 301u);
  EXPECT_EQ(r["energy"].size(), n);
  EXPECT_EQ(r["modal_energy"].size(), n);
  EXPECT_EQ(r["modal_energy"][0].size(), 12u);
  EXPECT_EQ(r["hub_rotation_rad"]["x"].size(), n);
  EXPECT_EQ(r["R"].size(), n);
  EXPECT_EQ(r["gains"].size(), 9u);
  EXPECT_NEAR(r["theta_deg"].back().get<double>(), 20.0, 1e-6);
  EXPECT_EQ(r["snapshots"].size(), 7u);  // the default times up to 6 s
  EXPECT_EQ(r["snapshots"][0]["shape"].size(), r["nodes"].size());
  EXPECT_LT(r["summary"]["steady_shuttle_moment_x_ft_lb"].get<double>(), -10.0);  // paper: about -26
}

TEST(ManeuverKind, BadParamsNameTheField) {
  auto m = [](json p) { return json{{"kind", "maneuver"}, {"params", p}}; };
  EXPECT_EQ(rejected_field(m({{"control", "lqg"}})), "params.control");
  EXPECT_EQ(rejected_field(m({{"duration_s", 1000}})), "params.duration_s");
  EXPECT_EQ(rejected_field(m({{"output_dt_s", 0.001}, {"duration_s", 60}})), "params.output_dt_s");
  EXPECT_EQ(rejected_field(m({{"gain_schedule", {{"start_s", 5}}}})), "params.gain_schedule");  // needs natural control
  EXPECT_EQ(rejected_field(m({{"control", "natural"}, {"R", 0.01}, {"gain_schedule", {{"R_to", 1}}}})), "params.gain_schedule.R_to");
  // Issue 12 item 2: the subnormal sampling period that segfaulted the worker, and DBL_MIN.
  EXPECT_EQ(rejected_field(m({{"sample_dt_s", 5e-324}})), "params.sample_dt_s");
  EXPECT_EQ(rejected_field(m({{"sample_dt_s", 2.2250738585072014e-308}})), "params.sample_dt_s");
  EXPECT_EQ(rejected_field(m({{"controlled_modes", 13}})), "params.controlled_modes");
  EXPECT_EQ(rejected_field(m({{"control", "natural"}, {"gain_schedule", {{"decrease", 1e-5}}}})), "params.gain_schedule.decrease");  // 3e5 levels
  EXPECT_EQ(rejected_field(m({{"snapshot_times_s", {1, -2}}})), "params.snapshot_times_s[1]");
  EXPECT_EQ(rejected_field(m({{"decay_rate", 1}})), "params.decay_rate");
  // A custom structure (here an incomplete one) is refused: the maneuver needs the suspended lab model.
  EXPECT_EQ(rejected_field({{"kind", "maneuver"}, {"model", {{"nodes", {{0, 0, 0}}}}}, {"params", json::object()}}).rfind("model", 0), 0u);
}
