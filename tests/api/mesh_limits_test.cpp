// The lab's element-count overrides reach the 16x refinement of issue 11 (160 mast elements,
// 64 per antenna tube, 192 on the cable; about 6,700 DOF) and a 20-mode modes job on it is
// accepted (within the cost budget); one more element per tube is refused naming the field.
#include <gtest/gtest.h>

#include "api/errors.hpp"
#include "api/job_kind.hpp"

using nlohmann::json;

namespace {

json modes_on(int mast, int antenna, int cable) {
  return {{"kind", "modes"},
          {"model", {{"preset", "lab"}, {"overrides", {{"mast_elements", mast}, {"antenna_elements_per_tube", antenna}, {"cable_elements", cable}}}}},
          {"params", {{"case", "actual"}, {"count", 20}}}};
}

TEST(MeshLimits, TheSixteenfoldLabMeshIsAccepted) {
  const json n = scole::api::normalize_spec(modes_on(160, 64, 192));
  EXPECT_EQ(n["model"]["overrides"]["antenna_elements_per_tube"], 64);
  EXPECT_EQ(n["params"]["count"], 20);
  try {
    scole::api::normalize_spec(modes_on(160, 65, 192));
    FAIL() << "65 elements per tube accepted";
  } catch (const scole::api::ApiError& e) {
    EXPECT_EQ(e.field, "model.overrides.antenna_elements_per_tube");
  }
}

}  // namespace
