#include "api/model_spec.hpp"

#include "api/validate.hpp"
#include "engine/fem/mesh.hpp"

namespace scole::api {

namespace {

std::string preload_name(MastPreload p) { return p == MastPreload::UniformWeight ? "uniform" : "distributed"; }
std::string placement_name(JointPlacement p) { return p == JointPlacement::Table3 ? "table3" : "above-true-mass-center"; }
std::string method_name(EigenMethod m) {
  return m == EigenMethod::Dense ? "dense" : m == EigenMethod::ShiftInvert ? "shift-invert" : "auto";
}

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
  L.hub_angle_deg = get_number(o, "hub_angle_deg", p, L.hub_angle_deg, {-360, 360});
  L.gravity = get_number(o, "gravity", p, L.gravity, {0, 1000});
  L.cable_length = get_number(o, "cable_length", p, L.cable_length, {0.5, 1000});
  L.mast_length = get_number(o, "mast_length", p, L.mast_length, {0.5, 100});
  L.joint_x = get_number(o, "joint_x", p, L.joint_x, {-10, 10});
  L.joint_y = get_number(o, "joint_y", p, L.joint_y, {-10, 10});
  L.joint_z = get_number(o, "joint_z", p, L.joint_z, {-0.3, 10});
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

Vector3d parse_vec3(const json& v, const std::string& path) {
  if (!v.is_array() || v.size() != 3) throw invalid_field(path, "must be an array of 3 numbers");
  return {number_value(v[0], path + "[0]"), number_value(v[1], path + "[1]"), number_value(v[2], path + "[2]")};
}

ModelSpec parse_custom(const json& m, const std::string& path) {
  reject_unknown_keys(m, path, {"nodes", "members", "lumped_masses", "supports", "gravity"});
  ModelSpec spec;
  spec.is_lab = false;
  Structure& s = spec.custom;
  if (!m.contains("nodes")) throw invalid_field(path + ".nodes", "missing");
  if (!m.contains("members")) throw invalid_field(path + ".members", "missing");
  const json& nodes = m.at("nodes");
  if (!nodes.is_array() || nodes.size() < 2) throw invalid_field(path + ".nodes", "must be an array of at least 2 [x,y,z] points");
  if (nodes.size() > 5000) throw invalid_field(path + ".nodes", "at most 5000 nodes");
  for (size_t i = 0; i < nodes.size(); ++i) s.nodes.push_back(parse_vec3(nodes[i], path + ".nodes[" + std::to_string(i) + "]"));
  const int n = static_cast<int>(s.nodes.size());
  auto node_index = [&](const json& v, const std::string& p) {
    if (!v.is_number_integer()) throw invalid_field(p, "must be a node index (integer)");
    const long k = v.get<long>();
    if (k < 0 || k >= n) throw invalid_field(p, "node index out of range 0.." + std::to_string(n - 1));
    return static_cast<int>(k);
  };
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
    if ((s.nodes[mem.from] - s.nodes[mem.to]).norm() < 1e-9) throw invalid_field(p, "zero-length member");
    const Range positive{0, INFINITY, true};
    mem.section.EI = get_number(mj, "EI", p, 0, positive);
    mem.section.GJ = get_number(mj, "GJ", p, 0, positive);
    mem.section.EA = get_number(mj, "EA", p, 0, positive);
    mem.section.mass_per_length = get_number(mj, "mass_per_length", p, 0, positive);
    mem.section.Ixx_over_m = get_number(mj, "Ixx_over_m", p, 1e-4, positive);
    mem.elements = get_int(mj, "elements", p, 4, 1, kMaxElementsPerMember);
    mem.group = mj.contains("group") && mj.at("group").is_string() ? mj.at("group").get<std::string>() : "member";
    total += mem.elements;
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
      s.lumped_masses.push_back({node_index(lm[i].at("node"), p + ".node"), get_number(lm[i], "mass", p, 0, {0, INFINITY, true}), ""});
    }
  }
  if (m.contains("supports")) {
    const json& sp = m.at("supports");
    if (!sp.is_array()) throw invalid_field(path + ".supports", "must be an array of node indices");
    for (size_t i = 0; i < sp.size(); ++i) s.supports.push_back(node_index(sp[i], path + ".supports[" + std::to_string(i) + "]"));
  }
  s.gravity = m.contains("gravity") ? parse_vec3(m.at("gravity"), path + ".gravity") : Vector3d::Zero();
  if (s.gravity.norm() > 0 && s.supports.empty())
    throw invalid_field(path + ".supports", "a structure under gravity needs at least one support");
  // Normalized: the input with defaults written out.
  json norm = m;
  for (size_t i = 0; i < s.members.size(); ++i) {
    norm["members"][i]["elements"] = s.members[i].elements;
    norm["members"][i]["Ixx_over_m"] = s.members[i].section.Ixx_over_m;
    norm["members"][i]["group"] = s.members[i].group;
  }
  if (!norm.contains("lumped_masses")) norm["lumped_masses"] = json::array();
  if (!norm.contains("supports")) norm["supports"] = json::array();
  norm["gravity"] = {s.gravity.x(), s.gravity.y(), s.gravity.z()};
  spec.normalized = norm;
  return spec;
}

}  // namespace

ModelSpec parse_model(const json& model) {
  if (model.is_null()) return parse_lab(json::object(), "model");
  require_object(model, "model");
  if (model.contains("preset")) {
    if (!model.at("preset").is_string() || model.at("preset").get<std::string>() != "lab")
      throw invalid_field("model.preset", "unknown preset (available: lab)");
    return parse_lab(model, "model");
  }
  if (model.empty()) return parse_lab(json::object(), "model");
  return parse_custom(model, "model");
}

json model_schema() {
  return {{"description",
           "Omit for the laboratory SCOLE; {\"preset\":\"lab\",\"overrides\":{...}}; or a custom structure "
           "{nodes, members, lumped_masses, supports, gravity}. Units: ft, slug, lb, s."},
          {"type", "object"}};
}

}  // namespace scole::api
