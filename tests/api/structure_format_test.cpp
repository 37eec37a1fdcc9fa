// The custom structure format through the api: every new key parsed, normalized and validated
// with a 400 naming the field (docs/structure-format.md), and no group name switching physics.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>

#include "api/errors.hpp"
#include "api/job_kind.hpp"
#include "api/model_spec.hpp"

using namespace scole;
using nlohmann::json;

namespace {

std::string error_field(const json& model, std::string* message = nullptr) {
  try {
    api::normalize_spec({{"kind", "modes"}, {"model", model}});
  } catch (const api::ApiError& e) {
    EXPECT_EQ(e.http_status, 400) << e.what();
    if (message) *message = e.what();
    return e.field;
  }
  return "(accepted)";
}

json member(json from, json to) {
  return {{"from", from}, {"to", to}, {"EI", 1648}, {"GJ", 1263}, {"EA", 3.9714e6}, {"mass_per_length", 0.01391}};
}

json cantilever() {
  return {{"nodes", {{0, 0, 0}, {10, 0, 0}}}, {"members", {member(0, 1)}}, {"supports", {0}}};
}

std::vector<double> frequencies(const json& model, int count) {
  const json r = api::run_spec(api::normalize_spec({{"kind", "modes"}, {"model", model}, {"params", {{"count", count}, {"include_shapes", false}}}}));
  return r["frequencies_hz"].get<std::vector<double>>();
}

}  // namespace

TEST(StructureFormatApi, ExistingSpecsNormalizeToTheSameMembers) {
  const json n = api::normalize_spec({{"kind", "modes"}, {"model", cantilever()}});
  const json& m = n["model"]["members"][0];
  EXPECT_EQ(m["EI"], 1648);
  EXPECT_FALSE(m.contains("EI_y"));
  EXPECT_EQ(m["Ixx_over_m"], 1e-4);
  EXPECT_EQ(m["rotary_inertia_y"], 0);
  EXPECT_EQ(n["model"]["supports"], json::array({0}));
  EXPECT_TRUE(n["model"]["options"]["uniform_preload_group"].is_null());
  // Normalizing the normalized spec changes nothing.
  EXPECT_EQ(api::normalize_spec(n), n);
}

TEST(StructureFormatApi, MembersTakeTwoBendingStiffnessesAndAnOrientation) {
  json s = cantilever();
  s["members"][0].erase("EI");
  s["members"][0]["EI_y"] = 1000;
  s["members"][0]["EI_z"] = 4000;
  s["members"][0]["elements"] = 20;
  const double L4 = 1e4, b = 1.8751040687 * 1.8751040687, m = 0.01391;
  auto f = frequencies(s, 2);
  EXPECT_NEAR(f[0], b * std::sqrt(1000 / (m * L4)) / (2 * kPi), 1e-4 * f[0]);
  EXPECT_NEAR(f[1], b * std::sqrt(4000 / (m * L4)) / (2 * kPi), 1e-4 * f[1]);
  // The orientation as a node: local y toward node 2 (up): the soft plane turns to x-y.
  s["nodes"].push_back({0, 0, 5});
  s["members"].push_back(member(0, 2));
  s["members"][0]["orientation"] = 2;
  const json n = api::normalize_spec({{"kind", "modes"}, {"model", s}});
  EXPECT_EQ(n["model"]["members"][0]["orientation"], json({0.0, 0.0, 1.0}));
  EXPECT_EQ(n["model"]["members"][0]["EI_y"], 1000);
  EXPECT_EQ(api::normalize_spec(n), n);

  json bad = cantilever();
  bad["members"][0].erase("EI");
  EXPECT_EQ(error_field(bad), "model.members[0].EI");
  bad["members"][0]["EI_y"] = 10;
  EXPECT_EQ(error_field(bad), "model.members[0].EI_z");
  bad = cantilever();
  bad["members"][0]["orientation"] = {3, 0, 0};  // along the member
  EXPECT_EQ(error_field(bad), "model.members[0].orientation");
  bad["members"][0]["orientation"] = "nowhere";
  EXPECT_EQ(error_field(bad), "model.members[0].orientation");
  bad = cantilever();
  bad["members"][0]["releases"] = {{"to", {"uy"}}};
  EXPECT_EQ(error_field(bad), "model.members[0].releases.to[0]");
  bad["members"][0]["releases"] = {{"from", {"rx"}}, {"to", {"rx"}}};
  EXPECT_EQ(error_field(bad), "model.members[0].releases.to");
  bad = cantilever();
  bad["members"][0]["rotary_inertia_y"] = -1;
  EXPECT_EQ(error_field(bad), "model.members[0].rotary_inertia_y");
}

TEST(StructureFormatApi, TorsionAndAxialStiffnessDefaultToAThinRoundTube) {
  json s = cantilever();
  s["members"][0].erase("GJ");
  s["members"][0].erase("EA");
  s["members"][0]["Ixx_over_m"] = 8.302e-4;
  const json n = api::normalize_spec({{"kind", "modes"}, {"model", s}});
  // The lab's mast tube: GJ 1263, EA 3.9714e6 (Table 1) against 1267.7 and 3.970e6.
  EXPECT_NEAR(n["model"]["members"][0]["GJ"].get<double>(), 1263, 0.004 * 1263);
  EXPECT_NEAR(n["model"]["members"][0]["EA"].get<double>(), 3.9714e6, 0.001 * 3.9714e6);
  s["members"][0]["EI"] = 1e12;
  s["members"][0]["Ixx_over_m"] = 1e-9;
  EXPECT_EQ(error_field(s), "model.members[0].EA");
}

TEST(StructureFormatApi, LumpedMassesTakeInertiaAndOffset) {
  json s = cantilever();
  s["lumped_masses"] = {{{"node", 1}, {"mass", 1.0}, {"inertia", {0.8, 0.5, 0.5}}, {"offset", {0, 0, 0.2}}, {"name", "payload"}}};
  const json n = api::normalize_spec({{"kind", "modes"}, {"model", s}});
  EXPECT_EQ(n["model"]["lumped_masses"][0]["inertia"][0], json({0.8, 0.0, 0.0}));
  EXPECT_EQ(n["model"]["lumped_masses"][0]["offset"], json({0.0, 0.0, 0.2}));
  EXPECT_EQ(api::normalize_spec(n), n);
  json bad = s;
  bad["lumped_masses"][0]["inertia"] = {{1, 0.5, 0}, {0, 1, 0}, {0, 0, 1}};
  EXPECT_EQ(error_field(bad), "model.lumped_masses[0].inertia");  // not symmetric
  bad["lumped_masses"][0]["inertia"] = {10, 1, 1};
  EXPECT_EQ(error_field(bad), "model.lumped_masses[0].inertia");  // triangle inequality
  bad["lumped_masses"][0]["inertia"] = {-1, 1, 1};
  EXPECT_EQ(error_field(bad), "model.lumped_masses[0].inertia[0]");
  bad["lumped_masses"][0]["inertia"] = {1, 1};
  EXPECT_EQ(error_field(bad), "model.lumped_masses[0].inertia");
  bad = s;
  bad["lumped_masses"][0]["mass"] = 0;
  EXPECT_EQ(error_field(bad), "model.lumped_masses[0].mass");
}

TEST(StructureFormatApi, SupportsPerDofSpringsAndLinks) {
  // Pinned-pinned by supports per DOF: pi^2 sqrt(EI / m L^4) / 2 pi.
  json s = cantilever();
  s["members"][0]["elements"] = 20;
  s["supports"] = {{{"node", 0}, {"dofs", {"ux", "uy", "uz", "rx"}}}, {{"node", 1}, {"dofs", {"uy", "uz"}}}};
  const double pp = kPi * kPi * std::sqrt(1648 / (0.01391 * 1e4)) / (2 * kPi);
  EXPECT_NEAR(frequencies(s, 1)[0], pp, 1e-4 * pp);
  // The same through end releases with both ends clamped.
  json r = cantilever();
  r["members"][0]["elements"] = 20;
  r["members"][0]["releases"] = {{"from", {"ry", "rz"}}, {"to", {"ry", "rz"}}};
  r["supports"] = {0, 1};
  EXPECT_NEAR(frequencies(r, 1)[0], pp, 1e-4 * pp);
  const json n = api::normalize_spec({{"kind", "modes"}, {"model", s}});
  EXPECT_EQ(n["model"]["supports"][1], json({{"node", 1}, {"dofs", {"uy", "uz"}}}));
  EXPECT_EQ(api::normalize_spec(n), n);

  json k = cantilever();
  k["springs"] = {{{"node", 1}, {"stiffness", {{"uy", 50}, {"rx", 20}}}}};
  k["links"] = json::array();
  EXPECT_EQ(error_field(k), "(accepted)");
  json bad = k;
  bad["springs"][0]["stiffness"] = {{"uy", 0}};
  EXPECT_EQ(error_field(bad), "model.springs[0].stiffness");
  bad["springs"][0]["stiffness"] = {{"uy", -5}};
  EXPECT_EQ(error_field(bad), "model.springs[0].stiffness.uy");
  bad["springs"][0]["stiffness"] = {{"wz", 5}};
  EXPECT_EQ(error_field(bad), "model.springs[0].stiffness.wz");
  bad = k;
  bad["springs"][0]["to"] = 1;
  EXPECT_EQ(error_field(bad), "model.springs[0].to");
  bad = cantilever();
  bad["supports"] = {{{"node", 0}, {"dofs", {"ux", "ux"}}}};
  EXPECT_EQ(error_field(bad), "model.supports[0].dofs[1]");
  bad["supports"] = {0, {{"node", 0}, {"dofs", {"ux"}}}};
  EXPECT_EQ(error_field(bad), "model.supports[1]");

  json l = cantilever();
  l["nodes"].push_back({10, 1, 0});
  l["nodes"].push_back({10, 1, 3});
  l["members"].push_back(member(2, 3));
  l["links"] = {{{"master", 1}, {"slave", 2}}};
  EXPECT_EQ(error_field(l), "(accepted)");
  bad = l;
  bad["links"][0]["slave"] = 1;
  EXPECT_EQ(error_field(bad), "model.links[0].slave");
  bad = l;
  bad["links"].push_back({{"master", 2}, {"slave", 3}});
  EXPECT_EQ(error_field(bad), "model.links[1].master");  // chained
  bad = l;
  bad["supports"] = {0, 2};
  EXPECT_EQ(error_field(bad), "model.links[0].slave");  // a supported slave
}

TEST(StructureFormatApi, NodeSetsAndGroupsAreCarriedThrough) {
  json s = cantilever();
  s["node_names"] = {{"tip", 1}};
  s["node_sets"] = {{"sensors", {"tip", 0}}};
  s["members"][0]["group"] = "boom";
  const api::ModelSpec m = api::parse_model(s);
  EXPECT_EQ(m.custom.node_sets.at("sensors"), (std::vector<int>{1, 0}));
  EXPECT_EQ(m.custom.members[0].group, "boom");
  const json n = api::normalize_spec({{"kind", "modes"}, {"model", s}});
  EXPECT_EQ(n["model"]["node_sets"]["sensors"], json({1, 0}));
  json bad = s;
  bad["node_sets"]["sensors"] = {"tip", "tip"};
  EXPECT_EQ(error_field(bad), "model.node_sets.sensors[1]");
  bad["node_sets"]["sensors"] = {7};
  EXPECT_EQ(error_field(bad), "model.node_sets.sensors[0]");
  bad["node_sets"]["sensors"] = json::array();
  EXPECT_EQ(error_field(bad), "model.node_sets.sensors");
}

TEST(StructureFormatApi, GroupNameMastNoLongerSwitchesThePreloadOn) {
  // A member hanging under gravity: its group name alone changes nothing; the lab's uniform
  // preload is an explicit, documented option.
  json hang = {{"nodes", {{0, 0, 0}, {0, 0, -10}}},
               {"members", {member(0, 1)}},
               {"supports", {0}},
               {"gravity", {0, 0, -32.174}}};
  hang["members"][0]["elements"] = 10;
  const auto plain = frequencies(hang, 1);
  hang["members"][0]["group"] = "mast";
  const auto mast = frequencies(hang, 1);
  EXPECT_EQ(plain[0], mast[0]);
  hang["options"] = {{"uniform_preload_group", "mast"}};
  const auto preloaded = frequencies(hang, 1);
  EXPECT_GT(preloaded[0], plain[0] * 1.03);  // the issue's +6.5 %: the whole weight at every section
  hang["options"] = {{"uniform_preload_group", "boom"}};
  EXPECT_EQ(error_field(hang), "model.options.uniform_preload_group");
  hang["options"] = {{"preload", true}};
  EXPECT_EQ(error_field(hang), "model.options.preload");
}

TEST(StructureFormatApi, ValidationNamesTheField) {
  std::string msg;
  json s = cantilever();
  s["nodes"].push_back({20, 0, 0});
  s["lumped_masses"] = {{{"node", 2}, {"mass", 1}}};
  EXPECT_EQ(error_field(s, &msg), "model.lumped_masses[0].node");
  EXPECT_NE(msg.find("on no member"), std::string::npos) << msg;
  s.erase("lumped_masses");
  s["supports"] = {0, 2};
  EXPECT_EQ(error_field(s), "model.supports[1]");
  s["supports"] = {0};
  s["springs"] = {{{"node", 2}, {"stiffness", {{"ux", 1}}}}};
  EXPECT_EQ(error_field(s), "model.springs[0].node");

  // Disconnected pieces: a node of the second piece is named.
  json d = cantilever();
  d["nodes"].push_back({0, 5, 0});
  d["nodes"].push_back({10, 5, 0});
  d["members"].push_back(member(2, 3));
  d["supports"] = {0, 2};
  EXPECT_EQ(error_field(d, &msg), "model.nodes[2]");
  EXPECT_NE(msg.find("not connected"), std::string::npos) << msg;

  // Coincident nodes (unless a spring or a link joins them).
  json c = cantilever();
  c["nodes"].push_back({10, 0, 0});
  c["nodes"].push_back({15, 0, 0});
  c["members"].push_back(member(2, 3));
  c["springs"] = {{{"node", 1}, {"to", 2}, {"stiffness", {{"ux", 1e6}, {"uy", 1e6}, {"uz", 1e6}, {"rx", 1e6}, {"ry", 1e6}, {"rz", 1e6}}}}};
  EXPECT_EQ(error_field(c), "(accepted)");
  c.erase("springs");
  c["members"].push_back(member(0, 3));  // connected, but nodes 1 and 2 coincide
  EXPECT_EQ(error_field(c, &msg), "model.nodes[2]");
  EXPECT_NE(msg.find("coincides with node 1"), std::string::npos) << msg;

  // Zero-length and non-positive.
  json z = cantilever();
  z["nodes"][1] = {0, 0, 0.0001};
  EXPECT_EQ(error_field(z), "model.members[0]");
  z = cantilever();
  z["members"][0]["mass_per_length"] = 0;
  EXPECT_EQ(error_field(z), "model.members[0].mass_per_length");

  // A mechanism: its free DOFs are listed; free-floating alone is none.
  json mech = cantilever();
  mech["supports"] = {{{"node", 0}, {"dofs", {"ux", "uy", "uz"}}}, {{"node", 1}, {"dofs", {"uy", "uz"}}}};
  EXPECT_EQ(error_field(mech, &msg), "model");
  EXPECT_NE(msg.find("mechanism"), std::string::npos) << msg;
  EXPECT_NE(msg.find(" rx"), std::string::npos) << msg;
  // A beam clamped at both ends with a hinge at node 1: released on one member, the node keeps
  // the other's ry; released on both, nothing holds the node's ry.
  json hinge = {{"nodes", {{0, 0, 0}, {5, 0, 0}, {10, 0, 0}}}, {"members", {member(0, 1), member(1, 2)}}, {"supports", {0, 2}}};
  hinge["members"][0]["releases"] = {{"to", {"ry"}}};
  EXPECT_EQ(error_field(hinge), "(accepted)");
  hinge["supports"] = {0};
  EXPECT_EQ(error_field(hinge, &msg), "model");  // a hinge in a cantilever: the outer part swings
  hinge["supports"] = {0, 2};
  hinge["members"][1]["releases"] = {{"from", {"ry"}}};
  EXPECT_EQ(error_field(hinge, &msg), "model");
  EXPECT_NE(msg.find("node 1 ry"), std::string::npos) << msg;
  json floating = cantilever();
  floating["supports"] = json::array();
  EXPECT_EQ(error_field(floating), "(accepted)");
}

TEST(StructureFormatApi, GravityInTheWrongUnitsIsRefusedUnlessStated) {
  std::string msg;
  json s = cantilever();
  s["gravity"] = {0, 0, -9.81};
  EXPECT_EQ(error_field(s, &msg), "model.gravity");
  EXPECT_NE(msg.find("m/s^2"), std::string::npos) << msg;
  s["gravity_units"] = "m/s^2";
  const json n = api::normalize_spec({{"kind", "modes"}, {"model", s}});
  EXPECT_NEAR(n["model"]["gravity"][2].get<double>(), -9.81 / 0.3048, 1e-9);
  EXPECT_EQ(n["model"]["gravity_units"], "ft/s^2");
  EXPECT_EQ(api::normalize_spec(n), n);
  s["gravity"] = {0, 0, -1};
  s["gravity_units"] = "g";
  EXPECT_NEAR(api::normalize_spec({{"kind", "modes"}, {"model", s}})["model"]["gravity"][2].get<double>(), -32.17404856, 1e-6);
  s.erase("gravity_units");
  EXPECT_EQ(error_field(s), "model.gravity");
  s["gravity"] = {0, 0, -5.31};  // the Moon in ft/s^2, stated
  s["gravity_units"] = "ft/s^2";
  EXPECT_EQ(error_field(s), "(accepted)");
  s["gravity_units"] = "furlongs";
  EXPECT_EQ(error_field(s), "model.gravity_units");
  s = cantilever();
  s["gravity"] = {0, 0, -32.174};
  EXPECT_EQ(error_field(s), "(accepted)");
}

TEST(StructureFormatApi, TheDocumentedExampleIsAcceptedAndRuns) {
  // The example of docs/structure-format.md (its first ```json block), so the document cannot drift.
  std::ifstream in(std::string(SCOLE_SOURCE_DIR) + "/docs/structure-format.md");
  ASSERT_TRUE(in.good());
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t a = text.find("```json\n"), b = text.find("```", a + 8);
  ASSERT_NE(a, std::string::npos);
  const json model = json::parse(text.substr(a + 8, b - a - 8));
  EXPECT_EQ(error_field(model), "(accepted)");
  const auto f = frequencies(model, 6);
  ASSERT_EQ(f.size(), 6u);
  for (double x : f) EXPECT_GT(x, 0);
}
