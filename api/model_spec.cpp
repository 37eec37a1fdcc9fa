#include "api/model_spec.hpp"

#include "api/model_body.hpp"
#include "api/node_ref.hpp"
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
constexpr Range kCoordinate{-1e4, 1e4, 0, false, "ft"};
// Section properties span the lab's (EI 557-1648 lb ft^2, EA ~4e6 lb, 0.005-0.014 slug/ft) by many
// decades either way; beyond, K and M entries overflow or vanish against each other.
constexpr Range kStiffness{1e-6, 1e12, 0, false, "lb ft^2"};
constexpr Range kAxialStiffness{1e-6, 1e12, 0, false, "lb"};
constexpr Range kMassPerLength{1e-9, 1e6, 0, false, "slug/ft"};
constexpr Range kIxxOverM{1e-9, 1e4, 0, false, "ft^2"};
constexpr Range kLumpedMass{1e-9, 1e9, 0, false, "slug"};
constexpr Range kGravityComponent{-1000, 1000, 0, false, "ft/s^2"};
constexpr double kMinMemberLength = 1e-3;  // ft; shorter members make the element stiffness ~ 1/L^3 overflow
constexpr std::size_t kMaxGroupLength = 64;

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
  L.antenna_elements_per_tube = get_int(o, "antenna_elements_per_tube", p, L.antenna_elements_per_tube, 1, 50);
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

Vector3d parse_vec3(const json& v, const std::string& path, const Range& r) {
  if (!v.is_array() || v.size() != 3) throw invalid_field(path, "must be an array of 3 numbers");
  return {checked_number(v[0], path + "[0]", r), checked_number(v[1], path + "[1]", r), checked_number(v[2], path + "[2]", r)};
}

json vec3_normalized(const Vector3d& v) { return {v.x(), v.y(), v.z()}; }

ModelSpec parse_custom(const json& m, const std::string& path) {
  reject_unknown_keys(m, path, {"nodes", "node_names", "members", "lumped_masses", "supports", "gravity", "rigid_body", "suspension"});
  ModelSpec spec;
  spec.is_lab = false;
  Structure& s = spec.custom;
  if (!m.contains("nodes")) throw invalid_field(path + ".nodes", "missing");
  if (!m.contains("members")) throw invalid_field(path + ".members", "missing");
  const json& nodes = m.at("nodes");
  if (!nodes.is_array() || nodes.size() < 2) throw invalid_field(path + ".nodes", "must be an array of at least 2 [x,y,z] points");
  if (nodes.size() > 5000) throw invalid_field(path + ".nodes", "at most 5000 nodes");
  for (size_t i = 0; i < nodes.size(); ++i) s.nodes.push_back(parse_vec3(nodes[i], path + ".nodes[" + std::to_string(i) + "]", kCoordinate));
  if (m.contains("node_names")) {
    const json& names = require_object(m.at("node_names"), path + ".node_names");
    for (auto it = names.begin(); it != names.end(); ++it) {
      const std::string p = path + ".node_names." + it.key();
      if (it.key().empty() || it.key().size() > kMaxGroupLength)
        throw invalid_field(p, "a name has 1 to " + std::to_string(kMaxGroupLength) + " characters");
      if (!it.value().is_number_integer()) throw invalid_field(p, "must be a node index (integer)");
      s.node_tags[it.key()] = resolve_node_ref(it.value(), p, s);
    }
  }
  auto node_index = [&](const json& v, const std::string& p) { return resolve_node_ref(v, p, s); };
  const json& members = m.at("members");
  if (!members.is_array() || members.empty()) throw invalid_field(path + ".members", "must be a non-empty array");
  long total = 0;
  for (size_t i = 0; i < members.size(); ++i) {
    const std::string p = path + ".members[" + std::to_string(i) + "]";
    const json& mj = require_object(members[i], p);
    reject_unknown_keys(mj, p, {"from", "to", "EI", "GJ", "EA", "mass_per_length", "Ixx_over_m", "elements", "group"});
    for (const char* k : {"from", "to", "EI", "GJ", "EA", "mass_per_length"})
      if (!mj.contains(k)) throw invalid_field(p + "." + k, "missing");
    Member mem;
    mem.from = node_index(mj.at("from"), p + ".from");
    mem.to = node_index(mj.at("to"), p + ".to");
    if (mem.from == mem.to) throw invalid_field(p + ".to", "must differ from 'from'");
    if ((s.nodes[mem.from] - s.nodes[mem.to]).norm() < kMinMemberLength)
      throw invalid_field(p, "member shorter than " + number_text(kMinMemberLength) + " ft");
    mem.section.EI = get_number(mj, "EI", p, 0, kStiffness);
    mem.section.GJ = get_number(mj, "GJ", p, 0, kStiffness);
    mem.section.EA = get_number(mj, "EA", p, 0, kAxialStiffness);
    mem.section.mass_per_length = get_number(mj, "mass_per_length", p, 0, kMassPerLength);
    mem.section.Ixx_over_m = get_number(mj, "Ixx_over_m", p, 1e-4, kIxxOverM);
    // Absent or "auto": chosen for the modes wanted (engine/analysis/element_count.hpp).
    const bool auto_elements = !mj.contains("elements") || mj.at("elements") == "auto";
    mem.elements = auto_elements ? kAutoElements : get_int(mj, "elements", p, kAutoElements, 1, kMaxElementsPerMember);
    mem.group = "member";
    if (mj.contains("group")) {
      const json& g = mj.at("group");
      if (!g.is_string() || g.get_ref<const std::string&>().size() > kMaxGroupLength)
        throw invalid_field(p + ".group", "must be a name (a string of at most " + std::to_string(kMaxGroupLength) + " characters)");
      mem.group = g.get<std::string>();
    }
    total += std::max(1, mem.elements);
    s.members.push_back(mem);
  }
  if (total > kMaxElements) throw invalid_field(path + ".members", "more than " + std::to_string(kMaxElements) + " elements in all");
  if (m.contains("lumped_masses")) {
    const json& lm = m.at("lumped_masses");
    if (!lm.is_array()) throw invalid_field(path + ".lumped_masses", "must be an array");
    for (size_t i = 0; i < lm.size(); ++i) {
      const std::string p = path + ".lumped_masses[" + std::to_string(i) + "]";
      require_object(lm[i], p);
      reject_unknown_keys(lm[i], p, {"node", "mass"});
      if (!lm[i].contains("node")) throw invalid_field(p + ".node", "missing");
      if (!lm[i].contains("mass")) throw invalid_field(p + ".mass", "missing");
      s.lumped_masses.push_back({node_index(lm[i].at("node"), p + ".node"), get_number(lm[i], "mass", p, 0, kLumpedMass), ""});
    }
  }
  if (m.contains("supports")) {
    const json& sp = m.at("supports");
    if (!sp.is_array()) throw invalid_field(path + ".supports", "must be an array of node indices");
    for (size_t i = 0; i < sp.size(); ++i) s.supports.push_back(node_index(sp[i], path + ".supports[" + std::to_string(i) + "]"));
  }
  s.gravity = m.contains("gravity") ? parse_vec3(m.at("gravity"), path + ".gravity", kGravityComponent) : Vector3d::Zero();
  if (s.gravity.norm() > 0 && s.supports.empty() && !m.contains("rigid_body") && !m.contains("suspension"))
    throw invalid_field(path + ".supports", "a structure under gravity needs at least one support");
  // Normalized: written from the parsed values (every default out), never a copy of the input.
  json norm_nodes = json::array(), norm_members = json::array(), norm_masses = json::array();
  for (const Vector3d& x : s.nodes) norm_nodes.push_back(vec3_normalized(x));
  for (const Member& mem : s.members)
    norm_members.push_back({{"from", mem.from}, {"to", mem.to}, {"EI", mem.section.EI}, {"GJ", mem.section.GJ},
                            {"EA", mem.section.EA}, {"mass_per_length", mem.section.mass_per_length},
                            {"Ixx_over_m", mem.section.Ixx_over_m},
                            {"elements", mem.elements == kAutoElements ? json("auto") : json(mem.elements)}, {"group", mem.group}});
  for (const LumpedMass& lm : s.lumped_masses) norm_masses.push_back({{"node", lm.node}, {"mass", lm.mass}});
  json norm_names = json::object();
  for (const auto& [name, index] : s.node_tags) norm_names[name] = index;
  spec.normalized = {{"nodes", norm_nodes}, {"node_names", norm_names}, {"members", norm_members},
                     {"lumped_masses", norm_masses}, {"supports", s.supports}, {"gravity", vec3_normalized(s.gravity)}};
  parse_body_and_suspension(m, path, spec);  // api/model_body.cpp: rigid_body, suspension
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
      {"antenna_elements_per_tube", ints(1, 50, L.antenna_elements_per_tube)},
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
  const auto vec3 = [](const Range& r) {
    return json{{"type", "array"}, {"items", number_schema(r)}, {"minItems", 3}, {"maxItems", 3}};
  };
  const json member = {{"type", "object"},
                       {"required", {"from", "to", "EI", "GJ", "EA", "mass_per_length"}},
                       {"properties",
                        {{"from", node_ref_schema()},
                         {"to", node_ref_schema()},
                         {"EI", number_schema(kStiffness)},
                         {"GJ", number_schema(kStiffness)},
                         {"EA", number_schema(kAxialStiffness)},
                         {"mass_per_length", number_schema(kMassPerLength)},
                         {"Ixx_over_m", number_schema(kIxxOverM, 1e-4)},
                         {"elements",
                          {{"description",
                            "finite elements along the member; \"auto\" (the default): as many as the requested modes need "
                            "(element length h with k h <= 1 for bending waves, <= 0.15 for axial and torsion waves at the "
                            "highest requested frequency; the result's \"mesh\" reports the counts)"},
                           {"default", "auto"},
                           {"anyOf", {json{{"type", "integer"}, {"minimum", 1}, {"maximum", kMaxElementsPerMember}}, {{"type", "string"}, {"enum", {"auto"}}}}}}},
                         {"group", {{"type", "string"}, {"maxLength", kMaxGroupLength}, {"default", "member"}}}}}};
  const json lab = {{"type", "object"},
                    {"title", "lab"},
                    {"properties", {{"preset", {{"type", "string"}, {"enum", {"lab"}}}},
                                    {"overrides", {{"type", "object"}, {"properties", overrides}}}}}};
  json custom = {
      {"type", "object"},
      {"title", "custom"},
      {"required", {"nodes", "members"}},
      {"properties",
       {{"nodes", {{"type", "array"}, {"items", vec3(kCoordinate)}, {"minItems", 2}, {"maxItems", 5000}}},
        {"node_names", {{"type", "object"}, {"description", "names for nodes (name -> node index); any node reference may use the name"},
                        {"additionalProperties", {{"type", "integer"}, {"minimum", 0}}}}},
        {"members", {{"type", "array"}, {"items", member}, {"minItems", 1}}},
        {"lumped_masses", {{"type", "array"}, {"items", {{"type", "object"}, {"properties", {{"node", node_ref_schema()}, {"mass", number_schema(kLumpedMass)}}}}}}},
        {"supports", {{"type", "array"}, {"items", node_ref_schema()}}},
        {"gravity", vec3(kGravityComponent)}}}};
  for (const auto& el : body_schema_properties().items()) custom["properties"][el.key()] = el.value();  // api/model_body.cpp
  json named = {{"type", "object"}, {"title", "named preset"}, {"required", {"preset"}},
                {"properties", {{"preset", {{"type", "string"}, {"enum", model_preset_names()}}}}}};
  return {{"description",
           "Omit for the laboratory SCOLE; {\"preset\":\"lab\",\"overrides\":{...}}; a named preset {\"preset\":\"orbit\"} or "
           "{\"preset\":\"bus-arrays\"}; or a custom structure {nodes, members, lumped_masses, supports, gravity, rigid_body, suspension}. "
           "Units: ft, slug, lb, s."},
          {"type", "object"},
          {"anyOf", {lab, named, custom}}};
}

}  // namespace scole::api
