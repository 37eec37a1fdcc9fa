#include "api/model_spec.hpp"

#include "api/model_body.hpp"
#include "api/node_ref.hpp"
#include "api/structure_format.hpp"
#include "api/validate.hpp"
#include "engine/fem/mesh.hpp"

namespace scole::api {

namespace {

std::string preload_name(MastPreload p) { return p == MastPreload::UniformWeight ? "uniform" : "distributed"; }
std::string placement_name(JointPlacement p) { return p == JointPlacement::Table3 ? "table3" : "above-true-mass-center"; }
std::string method_name(EigenMethod m) {
  return m == EigenMethod::Dense ? "dense" : m == EigenMethod::ShiftInvert ? "shift-invert" : "auto";
}

// The number fields, each declared once: parse_* check these, model_schema() shows them.
constexpr Range kHubAngle{-360, 360, 0, false, "deg"};
constexpr Range kGravity{0, 1000, 1e-3, true, "ft/s^2: 0 (weightless) or at least 1e-3"};
constexpr Range kCableLength{0.5, 1000, 0, false, "ft"};
constexpr Range kMastLength{0.5, 100, 0, false, "ft"};
constexpr Range kJointXY{-10, 10, 0, false, "ft, body axes"};
constexpr Range kJointZ{-0.3, 10, 0, false, "ft, body axes"};

ModelSpec parse_lab(const json& m, const std::string& path) {
  reject_unknown_keys(m, path, {"preset", "overrides"});
  ModelSpec spec;
  const json empty = json::object();
  const json& o = m.contains("overrides") ? require_object(m.at("overrides"), path + ".overrides") : empty;
  const std::string p = path + ".overrides";
  reject_unknown_keys(o, p, {"mast_elements", "antenna_elements_per_tube", "cable_elements", "hub_angle_deg", "gravity",
                             "joint_x", "joint_y", "joint_z", "joint_placement", "cable_length", "mast_preload",
                             "eigen_solver", "geometric_stiffness", "gravity_moment", "mast_length"});
  LabParams& L = spec.lab;
  L = lab_defaults();
  L.mast_elements = get_int(o, "mast_elements", p, L.mast_elements, 1, 200);
  L.antenna_elements_per_tube = get_int(o, "antenna_elements_per_tube", p, L.antenna_elements_per_tube, 1, 64);
  L.cable_elements = get_int(o, "cable_elements", p, L.cable_elements, 2, 200);
  L.hub_angle_deg = get_number(o, "hub_angle_deg", p, L.hub_angle_deg, kHubAngle);
  L.gravity = get_number(o, "gravity", p, L.gravity, kGravity);
  L.cable_length = get_number(o, "cable_length", p, L.cable_length, kCableLength);
  L.mast_length = get_number(o, "mast_length", p, L.mast_length, kMastLength);
  L.joint_x = get_number(o, "joint_x", p, L.joint_x, kJointXY);
  L.joint_y = get_number(o, "joint_y", p, L.joint_y, kJointXY);
  L.joint_z = get_number(o, "joint_z", p, L.joint_z, kJointZ);
  const std::string placement = get_choice(o, "joint_placement", p, "table3",
                                           {"table3", "above-true-mass-center"});
  spec.joint_placement = placement == "table3" ? JointPlacement::Table3 : JointPlacement::AboveTrueMassCenter;
  const std::string preload = get_choice(o, "mast_preload", p, "uniform", {"uniform", "distributed"});
  spec.system.mast_preload = preload == "uniform" ? MastPreload::UniformWeight : MastPreload::Distributed;
  spec.system.geometric_stiffness = get_bool(o, "geometric_stiffness", p, true);
  const std::string gm = get_choice(o, "gravity_moment", p, "rigid", {"rigid", "deformed"});
  spec.system.rigid_first_moment_in_stiffness = gm == "rigid";
  const std::string method = get_choice(o, "eigen_solver", p, "auto", {"auto", "shift-invert", "dense"});
  spec.eigen_method = method == "dense" ? EigenMethod::Dense : method == "shift-invert" ? EigenMethod::ShiftInvert : EigenMethod::Auto;
  spec.normalized = {{"preset", "lab"},
                     {"overrides",
                      {{"mast_elements", L.mast_elements},
                       {"antenna_elements_per_tube", L.antenna_elements_per_tube},
                       {"cable_elements", L.cable_elements},
                       {"hub_angle_deg", L.hub_angle_deg},
                       {"gravity", L.gravity},
                       {"cable_length", L.cable_length},
                       {"mast_length", L.mast_length},
                       {"joint_x", L.joint_x},
                       {"joint_y", L.joint_y},
                       {"joint_z", L.joint_z},
                       {"joint_placement", placement_name(spec.joint_placement)},
                       {"mast_preload", preload_name(spec.system.mast_preload)},
                       {"geometric_stiffness", spec.system.geometric_stiffness},
                       {"gravity_moment", gm},
                       {"eigen_solver", method_name(spec.eigen_method)}}}};
  return spec;
}

ModelSpec parse_custom(const json& m, const std::string& path) {
  ModelSpec spec;
  spec.is_lab = false;
  ParsedStructure p = parse_structure(m, path, {"rigid_body", "suspension"});
  spec.custom = std::move(p.structure);
  spec.system = p.system;
  spec.normalized = std::move(p.normalized);
  if (m.contains("rigid_body") || m.contains("suspension")) {
    parse_body_and_suspension(m, path, spec);  // api/model_body.cpp: rigid_body, suspension
    check_whole_structure(spec.custom, path);
  }
  return spec;
}

}  // namespace

ModelSpec parse_model(const json& model) {
  if (model.is_null()) return parse_lab(json::object(), "model");
  require_object(model, "model");
  if (model.contains("preset")) {
    if (!model.at("preset").is_string()) throw invalid_field("model.preset", "must be a preset name (a string)");
    const std::string name = model.at("preset").get<std::string>();
    if (name == "lab") return parse_lab(model, "model");
    if (auto preset = named_preset(name)) {  // api/model_body.cpp
      reject_unknown_keys(model, "model", {"preset"});
      return *preset;
    }
    std::string known = "lab";
    for (const auto& n : model_preset_names()) known += ", " + n;
    throw invalid_field("model.preset", "unknown preset (available: " + known + ")");
  }
  if (model.empty()) return parse_lab(json::object(), "model");
  return parse_custom(model, "model");
}

json model_schema() {
  auto ints = [](int lo, int hi, int def) { return json{{"type", "integer"}, {"minimum", lo}, {"maximum", hi}, {"default", def}}; };
  const LabParams L = lab_defaults();
  const json overrides = {
      {"mast_elements", ints(1, 200, L.mast_elements)},
      {"antenna_elements_per_tube", ints(1, 64, L.antenna_elements_per_tube)},
      {"cable_elements", ints(2, 200, L.cable_elements)},
      {"hub_angle_deg", number_schema(kHubAngle, L.hub_angle_deg)},
      {"gravity", number_schema(kGravity, L.gravity)},
      {"cable_length", number_schema(kCableLength, L.cable_length)},
      {"mast_length", number_schema(kMastLength, L.mast_length)},
      {"joint_x", number_schema(kJointXY, L.joint_x)},
      {"joint_y", number_schema(kJointXY, L.joint_y)},
      {"joint_z", number_schema(kJointZ, L.joint_z)},
      {"joint_placement", {{"type", "string"}, {"enum", {"table3", "above-true-mass-center"}}, {"default", "table3"}}},
      {"mast_preload", {{"type", "string"}, {"enum", {"uniform", "distributed"}}, {"default", "uniform"}}},
      {"geometric_stiffness", {{"type", "boolean"}, {"default", true}}},
      {"gravity_moment", {{"type", "string"}, {"enum", {"rigid", "deformed"}}, {"default", "rigid"}}},
      {"eigen_solver", {{"type", "string"}, {"enum", {"auto", "shift-invert", "dense"}}, {"default", "auto"}}}};
  const json lab = {{"type", "object"},
                    {"title", "lab"},
                    {"properties", {{"preset", {{"type", "string"}, {"enum", {"lab"}}}},
                                    {"overrides", {{"type", "object"}, {"properties", overrides}}}}}};
  json custom = structure_schema();
  const json body = body_schema_properties();  // api/model_body.cpp (kept alive: items() refers to it)
  for (const auto& el : body.items()) custom["properties"][el.key()] = el.value();
  json named = {{"type", "object"}, {"title", "named preset"}, {"required", {"preset"}},
                {"properties", {{"preset", {{"type", "string"}, {"enum", model_preset_names()}}}}}};
  return {{"description",
           "Omit for the laboratory SCOLE; {\"preset\":\"lab\",\"overrides\":{...}}; a named preset {\"preset\":\"orbit\"} or "
           "{\"preset\":\"bus-arrays\"}; or a custom structure {nodes, members, lumped_masses, supports, springs, links, gravity, "
           "rigid_body, suspension, ...} (docs/structure-format.md). Units: ft, slug, lb, s."},
          {"type", "object"},
          {"anyOf", {lab, named, custom}}};
}

}  // namespace scole::api
