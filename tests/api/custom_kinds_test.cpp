// Every job kind on a custom structure (issue 10, section 2): a rigid body and a suspension in
// the structure format, equilibrium (clamped, free-floating, suspended), stability and joint
// placement of suspended structures, maneuvers of free-floating ones about any axis with the
// control laws on named nodes, and the named model presets. Checked against closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "api/errors.hpp"
#include "api/job_kind.hpp"
#include "api/model_spec.hpp"
#include "api/presets.hpp"

using nlohmann::json;
using namespace scole::api;

namespace {

constexpr double kG = 32.174;
constexpr double kPi = 3.14159265358979323846;

json run(const json& spec) { return run_spec(normalize_spec(spec)); }

std::string field_of(const json& spec) {
  try {
    normalize_spec(spec);
  } catch (const ApiError& e) {
    EXPECT_EQ(e.http_status, 400) << e.what();
    return e.field;
  }
  return "(accepted)";
}

// A rigid body (10 slug, mass centre (dx, 0, -1) from the joint) hanging on a cable at node 0,
// carrying a stiff 2-ft beam (1 slug) with a 0.5-slug tip mass straight below it.
json hanging(double dx, double EI = 1e9) {
  return {{"nodes", {{0, 0, 0}, {0, 0, -1}, {0, 0, -3}}},
          {"node_names", {{"joint", 0}, {"root", 1}, {"tip", 2}}},
          {"members", json::array({{{"from", 1}, {"to", 2}, {"EI", EI}, {"GJ", EI}, {"EA", 1e12}, {"mass_per_length", 0.5}, {"elements", 4}}})},
          {"lumped_masses", json::array({{{"node", 2}, {"mass", 0.5}}})},
          {"gravity", {0, 0, -kG}},
          {"rigid_body", {{"mass", 10.0}, {"mass_center", {dx, 0, -1}}, {"inertia", {2, 2, 2}}, {"attached_nodes", json::array({"root"})}}},
          {"suspension", {{"joint_node", "joint"}, {"length", 5.0}}}};
}

// A pendulum: a rigid body of mass m = 10 with its mass centre h below the joint (above for
// h < 0), inertia [4, 6, 3] about its centre, and a tiny, stiff stub beam.
json pendulum(double h) {
  return {{"nodes", {{0, 0, 0}, {0, 0, -h}, {0.1, 0, -h}}},
          {"members", json::array({{{"from", 1}, {"to", 2}, {"EI", 1e9}, {"GJ", 1e9}, {"EA", 1e12}, {"mass_per_length", 1e-6}, {"elements", 1}}})},
          {"gravity", {0, 0, -kG}},
          {"rigid_body", {{"mass", 10.0}, {"mass_center", {0, 0, -h}}, {"inertia", {4, 6, 3}}, {"attached_nodes", json::array({1})}}},
          {"suspension", {{"joint_node", 0}, {"length", 4.0}}}};
}

// A free-floating rigid body (40 slug, inertia 100 slug ft^2 about z) with two flexible 20-ft
// beams along +-y, zero gravity; node names for actuators.
json bus() {
  const json beam = {{"EI", 2000.0}, {"GJ", 1500.0}, {"EA", 1e6}, {"mass_per_length", 0.05}, {"elements", 6}};
  auto m = [&](int a, int b) {
    json x = beam;
    x["from"] = a;
    x["to"] = b;
    return x;
  };
  return {{"nodes", {{0, 2, 0}, {0, 12, 0}, {0, 22, 0}, {0, -2, 0}, {0, -12, 0}, {0, -22, 0}}},
          {"node_names", {{"root_r", 0}, {"mid_r", 1}, {"tip_r", 2}, {"root_l", 3}, {"mid_l", 4}, {"tip_l", 5}}},
          {"members", {m(0, 1), m(1, 2), m(3, 4), m(4, 5)}},
          {"rigid_body", {{"mass", 40.0}, {"mass_center", {0, 0, 0}}, {"inertia", {120, 110, 100}}, {"attached_nodes", {"root_r", "root_l"}}}}};
}

}  // namespace

// ---- equilibrium ----

TEST(CustomEquilibrium, SuspendedBodyTiltsUntilItsMassCentreIsBelowTheJoint) {
  // First moment about the joint (body axes): 10 (0.3, 0, -1) + 1 (0, 0, -2) + 0.5 (0, 0, -3)
  // = (3, 0, -13.5); at equilibrium it points along gravity: a tilt of atan(3 / 13.5) about y.
  const json r = run({{"kind", "equilibrium"}, {"model", hanging(0.3)}, {"params", {{"free", true}}}});
  EXPECT_TRUE(r["converged"].get<bool>());
  EXPECT_EQ(r["support"], "suspended");
  EXPECT_NEAR(r["orientation_angle_deg"].get<double>(), std::atan(3.0 / 13.5) * 180 / kPi, 1e-4);
  EXPECT_NEAR(std::abs(r["orientation_axis"][1].get<double>()), 1.0, 1e-9);
  EXPECT_LT(r["holding_moment_magnitude"].get<double>(), 1e-8);
  EXPECT_NEAR(r["true_mass_center"][0].get<double>(), 3.0 / 11.5, 1e-5);
  EXPECT_NEAR(r["true_mass_center"][2].get<double>(), -13.5 / 11.5, 1e-5);
  // Held level instead: the holding moment is S x g, |.| = 3 * 32.174 ft lb about y.
  const json held = run({{"kind", "equilibrium"}, {"model", hanging(0.3)}, {"params", json::object()}});
  EXPECT_NEAR(held["holding_moment_magnitude"].get<double>(), 3.0 * kG, 1e-6 * 3.0 * kG);
}

TEST(CustomEquilibrium, ClampedCantileverSagsAsTheClosedForm) {
  // Uniform load w = m' g on a clamped 10-ft cantilever: tip deflection w L^4 / (8 EI).
  const double EI = 1000, mpl = 0.1, L = 10;
  const json model = {{"nodes", {{0, 0, 0}, {L, 0, 0}}},
                      {"members", json::array({{{"from", 0}, {"to", 1}, {"EI", EI}, {"GJ", EI}, {"EA", 1e9}, {"mass_per_length", mpl}, {"elements", 8}}})},
                      {"supports", json::array({0})},
                      {"gravity", {0, 0, -kG}}};
  const json r = run({{"kind", "equilibrium"}, {"model", model}, {"params", json::object()}});
  EXPECT_EQ(r["support"], "clamped");
  EXPECT_TRUE(r["true_mass_center"].is_null());
  EXPECT_NEAR(r["deflection"][1][2].get<double>(), -mpl * kG * std::pow(L, 4) / (8 * EI), 1e-9);
  EXPECT_EQ(field_of({{"kind", "equilibrium"}, {"model", model}, {"params", {{"roll_deg", 10}}}}), "params.roll_deg");
  EXPECT_EQ(field_of({{"kind", "equilibrium"}, {"model", model}, {"params", {{"free", true}}}}), "params.free");
}

TEST(CustomEquilibrium, FreeFloatingInZeroGravityIsTheUndeformedStructure) {
  const json r = run({{"kind", "equilibrium"}, {"model", bus()}, {"params", {{"free", true}, {"roll_deg", 30}}}});
  EXPECT_EQ(r["support"], "free-floating");
  EXPECT_TRUE(r["note"].get<std::string>().find("trivial") != std::string::npos);
  EXPECT_NEAR(r["orientation_angle_deg"].get<double>(), 30.0, 1e-9);  // any orientation is one
  EXPECT_EQ(r["holding_moment_magnitude"].get<double>(), 0.0);
  for (const auto& d : r["deflection"])
    for (const auto& x : d) EXPECT_EQ(x.get<double>(), 0.0);
}

// ---- stability and joint placement ----

TEST(CustomStability, PendulumEigenvaluesAreMghOverTheInertiaAboutTheJoint) {
  // lambda = m g h / (I_c + m h^2) about x (roll) and y (pitch); yaw about gravity is free (0).
  const double m = 10, h = 0.5;
  const json r = run({{"kind", "stability"}, {"model", pendulum(h)},
                      {"params", {{"roll_from_deg", 0}, {"roll_to_deg", 0}, {"bending", false}}}});
  const json& lam = r["eigenvalues"][0];
  ASSERT_EQ(lam.size(), 3u);
  EXPECT_NEAR(lam[0].get<double>(), 0.0, 1e-6);
  EXPECT_NEAR(lam[1].get<double>(), m * kG * h / (6 + m * h * h), 1e-4);
  EXPECT_NEAR(lam[2].get<double>(), m * kG * h / (4 + m * h * h), 1e-4);
  EXPECT_TRUE(r["stable"][0].get<bool>());
  EXPECT_NEAR(r["joint_above_mass_center_ft"].get<double>(), h, 1e-6);
  // The joint below the mass centre: the rotational stiffness m g h changes sign.
  const json u = run({{"kind", "stability"}, {"model", pendulum(-h)},
                      {"params", {{"roll_from_deg", 0}, {"roll_to_deg", 0}, {"bending", false}}}});
  EXPECT_FALSE(u["stable"][0].get<bool>());
  EXPECT_NEAR(u["eigenvalues"][0][0].get<double>(), -m * kG * h / (4 + m * h * h), 1e-4);
  // Critical joint: the mass centre itself (a rigid pendulum), for either.
  EXPECT_NEAR(r["critical_margin_ft_at_0_deg"].get<double>(), 0.0, 1e-6);
  EXPECT_NEAR(u["critical_margin_ft_at_0_deg"].get<double>(), 0.0, 1e-6);
}

TEST(CustomStability, SweepsAboutAnyAxis) {
  // Held at angle a about an axis, the pendulum's restoring stiffness about it is m g h cos a:
  // stable over the whole -80..80 sweep about pitch, named or as a vector.
  const json base = {{"roll_from_deg", -80}, {"roll_to_deg", 80}, {"step_deg", 20}, {"bending", false}};
  json named = base, vec = base;
  named["axis"] = "pitch";
  vec["axis"] = {0, 2, 0};
  const json a = run({{"kind", "stability"}, {"model", pendulum(0.5)}, {"params", named}});
  const json b = run({{"kind", "stability"}, {"model", pendulum(0.5)}, {"params", vec}});
  EXPECT_EQ(b["axis"], json({0.0, 1.0, 0.0}));
  ASSERT_EQ(a["eigenvalues"].size(), b["eigenvalues"].size());
  for (size_t i = 0; i < a["eigenvalues"].size(); ++i)
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(a["eigenvalues"][i][k].get<double>(), b["eigenvalues"][i][k].get<double>(), 1e-9);
  ASSERT_EQ(a["stable_ranges_deg"].size(), 1u);
  EXPECT_EQ(a["stable_ranges_deg"][0], json({-80.0, 80.0}));
  const json u = run({{"kind", "stability"}, {"model", pendulum(-0.5)}, {"params", named}});
  EXPECT_TRUE(u["stable_ranges_deg"].empty());
}

TEST(CustomJointPlacement, RigidPendulumNeedsTheJointJustAboveItsMassCentre) {
  const json r = run({{"kind", "joint-placement"}, {"model", pendulum(0.5)},
                      {"params", {{"margin_ft", 0.05}, {"stable_from_deg", -20}, {"stable_to_deg", 20}}}});
  EXPECT_NEAR(r["mass_center"][2].get<double>(), -0.5, 1e-6);
  EXPECT_NEAR(r["critical_margin_ft"].get<double>(), 0.0, 1e-6);
  EXPECT_NEAR(r["joint"][2].get<double>(), -0.45, 1e-6);
  EXPECT_GE(r["joint_height_for_range_ft"].get<double>(), 0.0);
  EXPECT_LT(r["joint_height_for_range_ft"].get<double>(), 1e-4);
}

// ---- maneuvers ----

TEST(CustomManeuver, PlanUsesTheModelsInertiaAboutTheAxis) {
  // Bus inertia about z: 100 + two beams of 1 slug from 2 to 22 ft: 0.05 (22^3 - 2^3) / 3 each.
  const double Iz = 100 + 2 * 0.05 * (22.0 * 22 * 22 - 8) / 3;
  const json r = run({{"kind", "maneuver-plan"}, {"model", bus()}, {"params", {{"axis", "yaw"}}}});
  EXPECT_NEAR(r["inertia_slug_ft2"].get<double>(), Iz, 1e-4 * Iz);
  const json v = run({{"kind", "maneuver-plan"}, {"model", bus()}, {"params", {{"axis", {0, 0, -3}}}}});
  EXPECT_NEAR(v["inertia_slug_ft2"].get<double>(), Iz, 1e-4 * Iz);
  EXPECT_NEAR(r["samples"]["theta_deg"].back().get<double>(), 20.0, 1e-6);
}

TEST(CustomManeuver, FreeFloatingSlewEndsAtTheCommandedAngle) {
  // Rest-to-rest minimum-time yaw of the free-floating bus: the rigid angle is the double
  // integral of M / I_z (trapezoids at 5 ms), and the body ends at the commanded 20 deg.
  const json r = run({{"kind", "maneuver"}, {"model", bus()},
                      {"params", {{"axis", "yaw"}, {"duration_s", 14.0}, {"output_dt_s", 0.005}, {"modes", 10}, {"snapshot_times_s", json::array()}}}});
  EXPECT_EQ(r["support"], "free-floating");
  const double I = r["maneuver"]["inertia_slug_ft2"].get<double>();
  const auto& t = r["time_s"];
  const auto& M = r["maneuver_moment_ft_lb"]["z"];
  double w = 0, th = 0;
  for (size_t i = 1; i < t.size(); ++i) {
    const double dt = t[i].get<double>() - t[i - 1].get<double>();
    const double w1 = w + 0.5 * dt * (M[i - 1].get<double>() + M[i].get<double>()) / I;
    th += 0.5 * dt * (w + w1);
    w = w1;
  }
  std::printf("free-floating yaw slew: I_z %.4f slug ft^2, t_f %.4f s, integral of M/I %.6f deg, final rotation error %.3g deg\n", I,
              r["maneuver"]["final_time_s"].get<double>(), th * 180 / kPi, r["summary"]["rotation_error_deg_at_end"][2].get<double>());
  EXPECT_LT(r["maneuver"]["final_time_s"].get<double>(), 14.0);
  EXPECT_NEAR(th * 180 / kPi, 20.0, 0.02);
  EXPECT_NEAR(w, 0.0, 1e-4);
  EXPECT_NEAR(r["theta_deg"].back().get<double>(), 20.0, 1e-9);
  // The body's rotation from the commanded attitude (the flexible arrays' reaction) stays small.
  EXPECT_LT(std::abs(r["summary"]["rotation_error_deg_at_end"][2].get<double>()), 0.2);
  EXPECT_TRUE(r["output_node"].is_null());  // no node named "hub", none given
}

TEST(CustomManeuver, DecentralizedControlOnNamedNodesDampsTheVibration) {
  const json actuators = json::array({{{"type", "force"}, {"at", "tip_r"}, {"direction", "x"}},
                                      {{"type", "force"}, {"at", "tip_l"}, {"direction", "x"}},
                                      {{"type", "force"}, {"at", "mid_r"}, {"direction", "x"}},
                                      {{"type", "force"}, {"at", "mid_l"}, {"direction", "x"}},
                                      {{"type", "torque"}, {"at", "joint"}, {"direction", "z"}}});
  json p = {{"axis", "yaw"}, {"duration_s", 16.0}, {"modes", 10}, {"output_node", "tip_r"}};
  const json open = run({{"kind", "maneuver"}, {"model", bus()}, {"params", p}});
  p["control"] = "decentralized";
  p["actuators"] = actuators;
  const json closed = run({{"kind", "maneuver"}, {"model", bus()}, {"params", p}});
  EXPECT_EQ(closed["output_node"], 2);
  const double e_open = open["energy"].back().get<double>(), e_closed = closed["energy"].back().get<double>();
  EXPECT_GT(e_open, 0.0);
  std::printf("bus yaw slew, final vibration energy: open loop %.4g, decentralized %.4g ft lb\n", e_open, e_closed);
  EXPECT_LT(e_closed, 0.2 * e_open) << "open " << e_open << ", closed " << e_closed;
  // The tip's rotation about z (the output node) shows the arrays' bending too.
  double peak = 0;
  for (const auto& x : open["hub_rotation_rad"]["z"]) peak = std::max(peak, std::abs(x.get<double>()));
  EXPECT_GT(peak, 0.0);
}

TEST(CustomManeuver, ModalLawsRunOnAFreeFloatingStructure) {
  for (const char* law : {"natural", "uniform-damping", "pole-placement"}) {
    const json r = run({{"kind", "maneuver"}, {"model", bus()},
                        {"params", {{"axis", "yaw"}, {"duration_s", 16.0}, {"modes", 10}, {"control", law}, {"controlled_modes", 10}}}});
    EXPECT_LT(r["energy"].back().get<double>(), 0.5 * r["summary"]["peak_energy"].get<double>()) << law;
  }
}

TEST(CustomManeuver, SuspendedStructureRollsAboutItsJoint) {
  // hanging(0): inertia about the joint (x): body 2 + 10 * 1^2, beam 0.5 (3^3 - 1^3) / 3, tip 0.5 * 3^2.
  const double Ix = 12 + 0.5 * 26 / 3 + 4.5;
  const json plan = run({{"kind", "maneuver-plan"}, {"model", hanging(0.0)}, {"params", {{"angle_deg", 10}}}});
  EXPECT_NEAR(plan["inertia_slug_ft2"].get<double>(), Ix, 1e-3 * Ix);
  const json r = run({{"kind", "maneuver"}, {"model", hanging(0.0, 200.0)},
                      {"params", {{"angle_deg", 10}, {"gravity_correction", true}, {"control", "natural"}, {"duration_s", 8.0}, {"modes", 8},
                                  {"controlled_modes", 8}, {"output_node", "tip"}}}});
  EXPECT_EQ(r["support"], "suspended");
  EXPECT_NEAR(r["theta_deg"].back().get<double>(), 10.0, 1e-9);
  EXPECT_NEAR(r["maneuver"]["inertia_slug_ft2"].get<double>(), Ix, 1e-3 * Ix);
  EXPECT_EQ(r["output_node"], 2);
  EXPECT_LT(std::abs(r["summary"]["rotation_error_deg_at_end"][0].get<double>()), 0.5);
}

// ---- refusals where a kind is meaningless ----

TEST(CustomKinds, RefuseWhereMeaninglessNamingTheField) {
  json clamped = {{"nodes", {{0, 0, 0}, {1, 0, 0}}},
                  {"members", json::array({{{"from", 0}, {"to", 1}, {"EI", 1}, {"GJ", 1}, {"EA", 1}, {"mass_per_length", 1}}})},
                  {"supports", json::array({0})}};
  EXPECT_EQ(field_of({{"kind", "stability"}, {"model", bus()}}), "model.suspension");
  EXPECT_EQ(field_of({{"kind", "joint-placement"}, {"model", clamped}}), "model.suspension");
  EXPECT_EQ(field_of({{"kind", "maneuver"}, {"model", clamped}}), "model.rigid_body");
  EXPECT_EQ(field_of({{"kind", "maneuver-plan"}, {"model", clamped}}), "model.rigid_body");
  EXPECT_EQ(field_of({{"kind", "modes"}, {"model", bus()}, {"params", {{"case", "massless-cable"}}}}), "params.case");
  EXPECT_EQ(field_of({{"kind", "maneuver"}, {"model", bus()}, {"params", {{"control", "decentralized"}}}}), "params.actuators");
  EXPECT_EQ(field_of({{"kind", "stability"}, {"model", pendulum(0.5)}, {"params", {{"joint_z", 1.0}}}}), "params.joint_z");
  json bad_at = {{"control", "decentralized"}, {"actuators", json::array({{{"type", "force"}, {"at", "nowhere"}, {"direction", "x"}}})}};
  EXPECT_EQ(field_of({{"kind", "maneuver"}, {"model", bus()}, {"params", bad_at}}), "params.actuators[0].at");
}

TEST(CustomKinds, RigidBodyAndSuspensionAreValidatedNamingTheField) {
  json m = hanging(0.3);
  m["suspension"]["joint_node"] = "root";
  EXPECT_EQ(field_of({{"kind", "modes"}, {"model", m}}), "model.suspension.joint_node");
  m = hanging(0.3);
  m["gravity"] = {0, 0, 0};
  EXPECT_EQ(field_of({{"kind", "modes"}, {"model", m}}), "model.gravity");
  m = hanging(0.3);
  m["rigid_body"]["inertia"] = {1, 1, 5};  // 5 > 1 + 1
  EXPECT_EQ(field_of({{"kind", "modes"}, {"model", m}}), "model.rigid_body.inertia");
  m = hanging(0.3);
  m["rigid_body"]["inertia"] = {{1, 0.5, 0}, {0, 1, 0}, {0, 0, 1}};
  EXPECT_EQ(field_of({{"kind", "modes"}, {"model", m}}), "model.rigid_body.inertia");
  m = hanging(0.3);
  m["rigid_body"]["attached_nodes"] = json::array({7});
  EXPECT_EQ(field_of({{"kind", "modes"}, {"model", m}}), "model.rigid_body.attached_nodes[0]");
  m = hanging(0.3);
  m["rigid_body"].erase("mass");
  EXPECT_EQ(field_of({{"kind", "modes"}, {"model", m}}), "model.rigid_body.mass");
  m = hanging(0.3);
  m["suspension"]["length"] = -1;
  EXPECT_EQ(field_of({{"kind", "modes"}, {"model", m}}), "model.suspension.length");
  m = hanging(0.3);
  m.erase("rigid_body");
  EXPECT_EQ(field_of({{"kind", "modes"}, {"model", m}}), "model.suspension");
  m = bus();
  m["gravity"] = {0, 0, -kG};
  EXPECT_EQ(field_of({{"kind", "modes"}, {"model", m}}), "model.gravity");
  m = bus();
  m["supports"] = json::array({0});
  EXPECT_EQ(field_of({{"kind", "modes"}, {"model", m}}), "model.supports");
}

TEST(CustomKinds, NormalizedModelIsAFixedPoint) {
  for (const json& model : {hanging(0.3), bus(), pendulum(-0.5)}) {
    const json once = normalize_spec({{"kind", "equilibrium"}, {"model", model}, {"params", json::object()}});
    const json twice = normalize_spec(once);
    EXPECT_EQ(once, twice);
  }
}

// ---- presets ----

TEST(ModelPresets, OrbitAndBusArraysAreListedAndRun) {
  const json doc = presets_document();
  std::vector<std::string> names;
  for (const auto& m : doc["models"]) names.push_back(m["name"]);
  EXPECT_EQ(names, (std::vector<std::string>{"lab", "orbit", "bus-arrays"}));
  int orbit = 0, bus_arrays = 0;
  for (const auto& s : doc["scenarios"])
    if (s["spec"].contains("model")) (s["spec"]["model"]["preset"] == "orbit" ? orbit : bus_arrays)++;
  EXPECT_GE(orbit, 1);
  EXPECT_GE(bus_arrays, 1);
  // The orbit preset: the lab structure free-floating, six rigid-body modes at zero.
  const json r = run({{"kind", "modes"}, {"model", {{"preset", "orbit"}}}, {"params", {{"count", 8}, {"include_shapes", false}}}});
  for (int k = 0; k < 6; ++k) EXPECT_LT(std::abs(r["frequencies_hz"][k].get<double>()), 1e-3);
  EXPECT_GT(r["frequencies_hz"][6].get<double>(), 0.1);
  const json n = normalize_spec({{"kind", "modes"}, {"model", {{"preset", "bus-arrays"}}}});
  EXPECT_EQ(n["model"], json({{"preset", "bus-arrays"}}));
  EXPECT_EQ(field_of({{"kind", "modes"}, {"model", {{"preset", "moon"}}}}), "model.preset");
  EXPECT_EQ(field_of({{"kind", "modes"}, {"model", {{"preset", "orbit"}, {"overrides", json::object()}}}}), "model.overrides");
}
