// The "modes" job kind: validation (field named) and the result's shape; and that the
// engine's transcribed paper data agree with docs/reference/paper-values.json.
#include <gtest/gtest.h>

#include "api/errors.hpp"
#include "api/job_kind.hpp"
#include "api/reference.hpp"
#include "engine/model/lab_data.hpp"

using namespace scole;
using nlohmann::json;

namespace {
std::string error_field(const json& spec) {
  try {
    api::normalize_spec(spec);
  } catch (const api::ApiError& e) {
    EXPECT_EQ(e.http_status, 400);
    return e.field;
  }
  return "(accepted)";
}
}  // namespace

TEST(ModesKind, RejectsBadParamsNamingTheField) {
  EXPECT_EQ(error_field({{"kind", "modes"}, {"params", {{"count", 0}}}}), "params.count");
  EXPECT_EQ(error_field({{"kind", "modes"}, {"params", {{"count", "ten"}}}}), "params.count");
  EXPECT_EQ(error_field({{"kind", "modes"}, {"params", {{"case", "upside-down"}}}}), "params.case");
  EXPECT_EQ(error_field({{"kind", "modes"}, {"params", {{"roll_deg", 10}}}}), "params.roll_deg");
  EXPECT_EQ(error_field({{"kind", "modes"}, {"params", {{"colour", 1}}}}), "params.colour");
  EXPECT_EQ(error_field({{"kind", "modes"}, {"model", {{"preset", "lab"}, {"overrides", {{"mast_elements", 1000}}}}}}),
            "model.overrides.mast_elements");
  EXPECT_EQ(error_field({{"kind", "modes"}, {"model", {{"preset", "moon"}}}}), "model.preset");
}

TEST(ModesKind, RejectsBadCustomStructures) {
  json beam = {{"nodes", {{0, 0, 0}, {10, 0, 0}}},
               {"members", {{{"from", 0}, {"to", 1}, {"EI", 1648}, {"GJ", 1263}, {"EA", 3.97e6}, {"mass_per_length", 0.0139}}}},
               {"supports", {0}}};
  EXPECT_EQ(error_field({{"kind", "modes"}, {"model", beam}}), "(accepted)");
  json bad = beam;
  bad["members"][0]["EI"] = -1;
  EXPECT_EQ(error_field({{"kind", "modes"}, {"model", bad}}), "model.members[0].EI");
  bad = beam;
  bad["members"][0]["to"] = 7;
  EXPECT_EQ(error_field({{"kind", "modes"}, {"model", bad}}), "model.members[0].to");
  bad = beam;
  bad["members"][0]["elements"] = 100000;
  EXPECT_EQ(error_field({{"kind", "modes"}, {"model", bad}}), "model.members[0].elements");
  bad = beam;
  bad["supports"] = json::array();
  bad["gravity"] = {0, 0, -32.174};
  EXPECT_EQ(error_field({{"kind", "modes"}, {"model", bad}}), "model.supports");
  bad = beam;
  bad["nodes"][1] = {10, "x", 0};
  EXPECT_EQ(error_field({{"kind", "modes"}, {"model", bad}}), "model.nodes[1][1]");
  EXPECT_EQ(error_field({{"kind", "modes"}, {"model", beam}, {"params", {{"case", "cantilever"}}}}), "params.case");
}

TEST(ModesKind, NodesMayBeReferencedByName) {
  json beam = {{"nodes", {{0, 0, 0}, {10, 0, 0}}},
               {"node_names", {{"root", 0}, {"tip", 1}}},
               {"members", {{{"from", "root"}, {"to", "tip"}, {"EI", 1648}, {"GJ", 1263}, {"EA", 3.97e6}, {"mass_per_length", 0.0139}}}},
               {"lumped_masses", {{{"node", "tip"}, {"mass", 0.1}}}},
               {"supports", {"root"}}};
  const json n = api::normalize_spec({{"kind", "modes"}, {"model", beam}});
  EXPECT_EQ(n["model"]["members"][0]["from"], 0);
  EXPECT_EQ(n["model"]["members"][0]["to"], 1);
  EXPECT_EQ(n["model"]["lumped_masses"][0]["node"], 1);
  EXPECT_EQ(n["model"]["supports"][0], 0);
  EXPECT_EQ(n["model"]["node_names"]["tip"], 1);
  EXPECT_EQ(api::normalize_spec(n), n);  // the normalized form is accepted as it is
  json bad = beam;
  bad["supports"] = {"base"};
  EXPECT_EQ(error_field({{"kind", "modes"}, {"model", bad}}), "model.supports[0]");
  bad = beam;
  bad["node_names"]["tip"] = 9;
  EXPECT_EQ(error_field({{"kind", "modes"}, {"model", bad}}), "model.node_names.tip");
  bad = beam;
  bad["node_names"]["tip"] = "root";
  EXPECT_EQ(error_field({{"kind", "modes"}, {"model", bad}}), "model.node_names.tip");
}

TEST(ModesKind, NormalizesDefaultsSoEqualSpecsHashEqual) {
  const json a = api::normalize_spec({{"kind", "modes"}});
  const json b = api::normalize_spec({{"kind", "modes"}, {"model", {{"preset", "lab"}}}, {"params", {{"case", "actual"}, {"count", 20}}}});
  EXPECT_EQ(a.dump(), b.dump());
  EXPECT_EQ(a["model"]["overrides"]["mast_preload"], "uniform");
}

TEST(ModesKind, ResultHasTheDocumentedShape) {
  const json r = api::run_spec(api::normalize_spec({{"kind", "modes"}, {"params", {{"count", 8}}}}));
  ASSERT_EQ(r["frequencies_hz"].size(), 8u);
  ASSERT_EQ(r["modes"].size(), 8u);
  EXPECT_EQ(r["modes"][0]["shape"].size(), r["nodes"].size());
  EXPECT_EQ(r["modes"][0]["shape"][0].size(), 6u);
  EXPECT_TRUE(r["static"]["converged"].get<bool>());
  EXPECT_EQ(r["static"]["deflection"].size(), r["nodes"].size());
  EXPECT_EQ(r["elements"].size(), r["element_groups"].size());
  for (const char* t : {"assembly", "static", "eigen", "total"}) EXPECT_TRUE(r["timing_ms"].contains(t));
  EXPECT_NEAR(r["frequencies_hz"][5].get<double>(), 1.02135153, 0.02);
  EXPECT_TRUE(r["node_tags"].contains("joint"));
}

TEST(ModesKind, CustomCantileverMatchesClosedForm) {
  json beam = {{"nodes", {{0, 0, 0}, {10, 0, 0}}},
               {"members", {{{"from", 0}, {"to", 1}, {"EI", 1648}, {"GJ", 1263}, {"EA", 3.9714e6}, {"mass_per_length", 0.01391}, {"elements", 20}}}},
               {"supports", {0}}};
  const json r = api::run_spec(api::normalize_spec({{"kind", "modes"}, {"model", beam}, {"params", {{"count", 2}}}}));
  const double f1 = 1.8751040687 * 1.8751040687 * std::sqrt(1648 / (0.01391 * 1e4)) / (2 * 3.14159265358979);
  EXPECT_NEAR(r["frequencies_hz"][0].get<double>(), f1, 1e-4 * f1);
}

TEST(LabData, EngineConstantsMatchPaperValuesJson) {
  const json& p = api::paper_values();
  EXPECT_DOUBLE_EQ(p["materials_table1"]["mast"]["EI"].get<double>(), lab::kMast.EI);
  EXPECT_DOUBLE_EQ(p["materials_table1"]["antenna"]["GJ"].get<double>(), lab::kAntenna.GJ);
  EXPECT_DOUBLE_EQ(p["materials_table1"]["cable"]["EA"].get<double>(), lab::kCable.EA);
  EXPECT_DOUBLE_EQ(p["materials_table1"]["cable"]["mass_per_length"].get<double>(), lab::kCable.mass_per_length);
  EXPECT_DOUBLE_EQ(p["materials_table1"]["mast"]["Ixx_over_m"].get<double>(), lab::kMast.Ixx_over_m);
  EXPECT_DOUBLE_EQ(p["shuttle_plate_mass"].get<double>(), lab::kPlateMass);
  EXPECT_DOUBLE_EQ(p["lumped_masses"]["antenna_mast_attachment"].get<double>(), lab::kTipMass);
  EXPECT_DOUBLE_EQ(p["lumped_masses"]["antenna_hub"].get<double>(), lab::kHubMass);
  for (int i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(p["shuttle_lumped_masses_table2"][i]["mass"].get<double>(), lab::kShuttleMasses[i].mass);
    EXPECT_DOUBLE_EQ(p["shuttle_lumped_masses_table2"][i]["position"][2].get<double>(), lab::kShuttleMasses[i].z);
    EXPECT_DOUBLE_EQ(p["locations_table3"]["universal_joint"][i].get<double>(), lab::kUniversalJoint(i));
    EXPECT_DOUBLE_EQ(p["locations_table3"]["mast_attachment"][i].get<double>(), lab::kMastAttachment(i));
    for (int j = 0; j < 3; ++j) EXPECT_DOUBLE_EQ(p["inertia_about_joint_IB"][i][j].get<double>(), lab::inertia_about_joint()(i, j));
  }
}
