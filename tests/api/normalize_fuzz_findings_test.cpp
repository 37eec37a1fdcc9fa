// Findings of the spec fuzzer (tests/fuzz/spec_fuzz.cpp) in api::normalize_spec, one test each,
// plus the property the fuzzer checks on every accepted input, run here on every preset.
#include <gtest/gtest.h>

#include "api/errors.hpp"
#include "api/job_kind.hpp"
#include "api/presets.hpp"

using namespace scole::api;

namespace {

// A normalized spec is stored and shown by GET /api/jobs/{id}; submitted again it must be
// accepted and hash the same, or resubmitting a job misses the cache (or gets a 400).
void expect_idempotent(const json& spec) {
  const json once = normalize_spec(spec);
  json twice;
  try {
    twice = normalize_spec(once);
  } catch (const ApiError& e) {
    ADD_FAILURE() << "the normalized form of " << spec.dump() << " is rejected: " << e.what();
    return;
  }
  EXPECT_EQ(twice.dump(), once.dump()) << "from " << spec.dump();
}

}  // namespace

TEST(NormalizeSpec, IsIdempotentForEveryPresetExampleAndScenario) {
  const json doc = presets_document();
  for (const auto& k : doc.at("kinds")) expect_idempotent(k.at("example"));
  for (const auto& s : doc.at("scenarios")) expect_idempotent(s.at("spec"));
}

// Found by the fuzzer: the default stability and joint-placement specs normalize to
// "joint_z": null and "stable_from_deg"/"stable_to_deg": null, which normalize then rejected
// ("params.joint_z: must be a number").
// Found by fuzz_spec_smoke (2026-12-21): an equilibrium axis that is already a unit vector was
// divided by its norm again, which moved its last bit ([0.7071067811865475, 0, ...] -> ...476).
TEST(NormalizeSpec, AUnitAxisIsKeptAsItIs) {
  expect_idempotent({{"kind", "equilibrium"}, {"params", {{"axis", {0.7071067811865475, 0.0, 0.7071067811865475}}, {"angle_deg", 20.0}}}});
  expect_idempotent({{"kind", "equilibrium"}, {"params", {{"axis", {1.0, 0.0, 1.0}}, {"angle_deg", 20.0}}}});
}

TEST(NormalizeSpec, OptionalFieldsWrittenAsNullAreAcceptedAgain) {
  expect_idempotent({{"kind", "stability"}});
  expect_idempotent({{"kind", "joint-placement"}});
  const json n = normalize_spec({{"kind", "stability"}, {"params", {{"joint_z", nullptr}}}});
  EXPECT_TRUE(n.at("params").at("joint_z").is_null());
  const json j = normalize_spec({{"kind", "joint-placement"}, {"params", {{"stable_from_deg", nullptr}, {"stable_to_deg", nullptr}}}});
  EXPECT_TRUE(j.at("params").at("stable_from_deg").is_null());
}

// Found by the fuzzer (UBSan: "inf is outside the range of representable values of type
// 'long'" at api/kinds/maneuver.cpp): R_to / R underflows to 0, so the number of gain levels is
// +inf; with 1 - decrease rounding to 1 it is -inf and the schedule was accepted with
// unboundedly many levels. Both must be a 400 naming the field.
TEST(NormalizeSpec, GainScheduleWithUnboundedLevelsIsRejected) {
  // (A subnormal R_to is now refused by its own declared range, before the level count.)
  for (const auto& [schedule, field] : {std::pair{json{{"R_to", 5e-324}}, "params.gain_schedule.R_to"},
                                        std::pair{json{{"decrease", 1e-17}}, "params.gain_schedule.decrease"}}) {
    const json spec = {{"kind", "maneuver"}, {"params", {{"control", "natural"}, {"R", 10.0}, {"gain_schedule", schedule}}}};
    try {
      normalize_spec(spec);
      ADD_FAILURE() << "accepted " << spec.dump();
    } catch (const ApiError& e) {
      EXPECT_EQ(e.http_status, 400);
      EXPECT_EQ(e.field, field) << e.what();
    }
  }
}
