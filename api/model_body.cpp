#include "api/model_body.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "api/node_ref.hpp"
#include "api/validate.hpp"
#include "engine/analysis/lab_cases.hpp"
#include "engine/model/lab_data.hpp"

namespace scole::api {

namespace {

// The number fields, each declared once: the parser checks these, body_schema() shows them.
constexpr Range kBodyMass{1e-6, 1e9, 0, false, "slug"};
constexpr Range kInertiaEntry{-1e12, 1e12, 0, false, "slug ft^2, about the body's mass centre"};
constexpr Range kPoint{-1e4, 1e4, 0, false, "ft"};
constexpr Range kCableLength{0.01, 1e4, 0, false, "ft"};
constexpr Range kCableEI{1e-6, 1e12, 0, false, "lb ft^2"};
constexpr Range kCableEA{1e-6, 1e12, 0, false, "lb"};
constexpr Range kCableMass{0, 1e6, 0, false, "slug/ft; 0 = massless"};
constexpr int kMaxCableElements = 200;
constexpr std::size_t kMaxOutline = 200;

Vector3d vec3(const json& v, const std::string& path, const Range& r) {
  if (!v.is_array() || v.size() != 3) throw invalid_field(path, "must be an array of 3 numbers");
  return {checked_number(v[0], path + "[0]", r), checked_number(v[1], path + "[1]", r), checked_number(v[2], path + "[2]", r)};
}
json vjson(const Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// Inertia about the mass centre: [Ixx, Iyy, Izz] or a symmetric 3x3, positive semi-definite
// and physically realisable (each principal moment at most the sum of the other two).
Matrix3d parse_inertia(const json& v, const std::string& path) {
  Matrix3d I = Matrix3d::Zero();
  if (v.is_array() && v.size() == 3 && v[0].is_number()) {
    for (int i = 0; i < 3; ++i) I(i, i) = checked_number(v[i], path + "[" + std::to_string(i) + "]", kInertiaEntry);
  } else if (v.is_array() && v.size() == 3) {
    for (int i = 0; i < 3; ++i) {
      const std::string pi = path + "[" + std::to_string(i) + "]";
      if (!v[i].is_array() || v[i].size() != 3) throw invalid_field(pi, "must be a row of 3 numbers");
      for (int j = 0; j < 3; ++j) I(i, j) = checked_number(v[i][j], pi + "[" + std::to_string(j) + "]", kInertiaEntry);
    }
  } else {
    throw invalid_field(path, "must be [Ixx, Iyy, Izz] or a 3x3 array (slug ft^2 about the mass centre)");
  }
  const double scale = std::max(1e-300, I.cwiseAbs().maxCoeff());
  if ((I - I.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) throw invalid_field(path, "must be symmetric");
  const Vector3d p = Eigen::SelfAdjointEigenSolver<Matrix3d>(I).eigenvalues();
  if (p.minCoeff() < -1e-9 * scale) throw invalid_field(path, "must be positive semi-definite (principal moments >= 0)");
  for (int i = 0; i < 3; ++i)
    if (p(i) > p((i + 1) % 3) + p((i + 2) % 3) + 1e-9 * scale)
      throw invalid_field(path, "not a physical inertia: a principal moment exceeds the sum of the other two");
  return I;
}

// Mass and first moment (about the origin) of the members and lumped masses.
void structure_mass(const Structure& s, double& mass, Vector3d& first) {
  mass = 0;
  first = Vector3d::Zero();
  for (const Member& m : s.members) {
    const double mm = m.section.mass_per_length * (s.nodes[m.to] - s.nodes[m.from]).norm();
    mass += mm;
    first += mm * 0.5 * (s.nodes[m.to] + s.nodes[m.from]);
  }
  for (const LumpedMass& lm : s.lumped_masses) {
    mass += lm.mass;
    first += lm.mass * s.nodes[lm.node];
  }
}

// Nodes reachable from `seeds` along the members.
std::vector<char> reachable(const Structure& s, const std::vector<int>& seeds) {
  std::vector<char> seen(s.nodes.size(), 0);
  std::vector<int> stack = seeds;
  for (int n : seeds) seen[n] = 1;
  while (!stack.empty()) {
    const int n = stack.back();
    stack.pop_back();
    for (const Member& m : s.members) {
      const int other = m.from == n ? m.to : m.to == n ? m.from : -1;
      if (other >= 0 && !seen[other]) seen[other] = 1, stack.push_back(other);
    }
  }
  return seen;
}

}  // namespace

bool declares_suspension(const json& m) { return m.is_object() && m.contains("suspension"); }

void parse_body_and_suspension(const json& m, const std::string& path, ModelSpec& spec) {
  Structure& s = spec.custom;
  const bool has_body = m.contains("rigid_body"), has_susp = m.contains("suspension");
  if (has_susp && !has_body) throw invalid_field(path + ".suspension", "a suspension carries a rigid_body: give model.rigid_body");
  if (!has_body) return;
  const std::string bp = path + ".rigid_body";
  const json& b = require_object(m.at("rigid_body"), bp);
  reject_unknown_keys(b, bp, {"mass", "mass_center", "inertia", "reference_point", "attached_nodes", "outline"});
  for (const char* k : {"mass", "mass_center", "inertia", "attached_nodes"})
    if (!b.contains(k)) throw invalid_field(bp + "." + k, "missing");
  if (!s.supports.empty())
    throw invalid_field(path + ".supports", "a structure with a rigid_body floats (free, or on its suspension): no supports");
  RigidBody body;
  body.mass = get_number(b, "mass", bp, 0, kBodyMass);
  body.mass_center = vec3(b.at("mass_center"), bp + ".mass_center", kPoint);
  body.inertia_about_center = parse_inertia(b.at("inertia"), bp + ".inertia");
  const json& att = b.at("attached_nodes");
  if (!att.is_array() || att.empty()) throw invalid_field(bp + ".attached_nodes", "must be a non-empty array of node references");
  for (size_t i = 0; i < att.size(); ++i) {
    const int n = resolve_node_ref(att[i], bp + ".attached_nodes[" + std::to_string(i) + "]", s);
    for (int a : body.attached_nodes)
      if (a == n) throw invalid_field(bp + ".attached_nodes[" + std::to_string(i) + "]", "node listed twice");
    body.attached_nodes.push_back(n);
  }
  if (b.contains("outline")) {
    const json& o = b.at("outline");
    if (!o.is_array() || o.size() > kMaxOutline) throw invalid_field(bp + ".outline", "must be an array of at most 200 [x,y,z] points (display only)");
    for (size_t i = 0; i < o.size(); ++i) body.outline.push_back(vec3(o[i], bp + ".outline[" + std::to_string(i) + "]", kPoint));
  }
  // Every member hangs on the body (a piece that is not floats on its own: a mechanism).
  const std::vector<char> on_body = reachable(s, body.attached_nodes);
  for (size_t i = 0; i < s.members.size(); ++i)
    if (!on_body[s.members[i].from])
      throw invalid_field(path + ".members[" + std::to_string(i) + "]", "not connected to the rigid body's attached nodes (a free piece)");

  json norm_susp;
  if (has_susp) {
    const std::string sp = path + ".suspension";
    const json& c = require_object(m.at("suspension"), sp);
    reject_unknown_keys(c, sp, {"joint_node", "length", "EI", "GJ", "EA", "mass_per_length", "elements"});
    if (!c.contains("joint_node")) throw invalid_field(sp + ".joint_node", "missing");
    if (!c.contains("length")) throw invalid_field(sp + ".length", "missing");
    const int jn = resolve_node_ref(c.at("joint_node"), sp + ".joint_node", s);
    for (const Member& mem : s.members)
      if (mem.from == jn || mem.to == jn)
        throw invalid_field(sp + ".joint_node", "must be a node of its own (the cable's end at the universal joint), on no member");
    for (const LumpedMass& lm : s.lumped_masses)
      if (lm.node == jn) throw invalid_field(sp + ".joint_node", "carries a lumped mass: put it on the body or a member node");
    if (s.gravity.norm() == 0) throw invalid_field(path + ".gravity", "a suspension hangs the structure under gravity: give gravity");
    BeamSection cable = lab::kCable;  // defaults: the lab's cable (Table 1)
    cable.EI = get_number(c, "EI", sp, cable.EI, kCableEI);
    cable.GJ = get_number(c, "GJ", sp, cable.GJ, kCableEI);
    cable.EA = get_number(c, "EA", sp, cable.EA, kCableEA);
    cable.mass_per_length = get_number(c, "mass_per_length", sp, cable.mass_per_length, kCableMass);
    const double length = get_number(c, "length", sp, 0, kCableLength);
    const int elements = get_int(c, "elements", sp, 12, 2, kMaxCableElements);
    const Vector3d B = s.nodes[jn];
    if (b.contains("reference_point")) {
      const Vector3d r = vec3(b.at("reference_point"), bp + ".reference_point", kPoint);
      if ((r - B).norm() > 1e-9 * std::max(1.0, B.norm()))
        throw invalid_field(bp + ".reference_point", "with a suspension the reference point is the joint node (omit it)");
    }
    body.reference_point = B;
    const int anchor = static_cast<int>(s.nodes.size());
    s.nodes.push_back(B - length * s.gravity.normalized());
    s.members.push_back({anchor, jn, cable, elements, "cable"});
    s.supports.push_back(anchor);
    s.joint = UniversalJoint{jn};
    if (!s.node_tags.count("anchor")) s.node_tags["anchor"] = anchor;
    norm_susp = {{"joint_node", jn}, {"length", length}, {"EI", cable.EI}, {"GJ", cable.GJ}, {"EA", cable.EA},
                 {"mass_per_length", cable.mass_per_length}, {"elements", elements}};
  } else {
    if (s.gravity.norm() > 0) throw invalid_field(path + ".gravity", "a free-floating rigid body under gravity has no equilibrium: give a suspension or zero gravity");
    // Free-floating: rotations about the whole structure's mass centre unless given.
    double mass;
    Vector3d first;
    structure_mass(s, mass, first);
    body.reference_point = b.contains("reference_point") ? vec3(b.at("reference_point"), bp + ".reference_point", kPoint)
                                                         : Vector3d((first + body.mass * body.mass_center) / (mass + body.mass));
  }
  s.body = body;
  json outline = json::array(), inertia = json::array();
  for (const Vector3d& p : body.outline) outline.push_back(vjson(p));
  for (int i = 0; i < 3; ++i) inertia.push_back(vjson(body.inertia_about_center.row(i).transpose()));
  spec.normalized["rigid_body"] = {{"mass", body.mass}, {"mass_center", vjson(body.mass_center)}, {"inertia", inertia},
                                   {"reference_point", vjson(body.reference_point)}, {"attached_nodes", body.attached_nodes},
                                   {"outline", outline}};
  if (has_susp) spec.normalized["suspension"] = norm_susp;
}

json body_schema_properties() {
  const auto vec3s = [](const Range& r) { return json{{"type", "array"}, {"items", number_schema(r)}, {"minItems", 3}, {"maxItems", 3}}; };
  const json rigid = {
      {"type", "object"},
      {"description", "a rigid body (the shuttle) carrying the members at attached_nodes (clamped to it); with it the structure floats "
                      "(zero gravity) or hangs on its suspension. Units: slug, ft, slug ft^2"},
      {"required", {"mass", "mass_center", "inertia", "attached_nodes"}},
      {"properties",
       {{"mass", number_schema(kBodyMass)},
        {"mass_center", vec3s(kPoint)},
        {"inertia", {{"description", "about the body's mass centre: [Ixx, Iyy, Izz] or a symmetric 3x3 (slug ft^2)"}, {"type", "array"}}},
        {"reference_point", {{"description", "the point the body's rotations are taken about (ft): the joint node when suspended (default); "
                                             "free-floating default: the whole structure's mass centre"},
                             {"type", "array"}, {"items", number_schema(kPoint)}, {"minItems", 3}, {"maxItems", 3}}},
        {"attached_nodes", {{"type", "array"}, {"items", node_ref_schema()}, {"minItems", 1}}},
        {"outline", {{"type", "array"}, {"items", vec3s(kPoint)}, {"maxItems", kMaxOutline}, {"description", "display only"}}}}}};
  const json susp = {
      {"type", "object"},
      {"description", "a cable from an anchor length ft above joint_node (against gravity) down to joint_node, where a universal joint "
                      "joins it to the rigid body (translations shared, no moment): the lab's arrangement. Defaults: the lab's cable"},
      {"required", {"joint_node", "length"}},
      {"properties",
       {{"joint_node", node_ref_schema()},
        {"length", number_schema(kCableLength)},
        {"EI", number_schema(kCableEI, lab::kCable.EI)},
        {"GJ", number_schema(kCableEI, lab::kCable.GJ)},
        {"EA", number_schema(kCableEA, lab::kCable.EA)},
        {"mass_per_length", number_schema(kCableMass, lab::kCable.mass_per_length)},
        {"elements", {{"type", "integer"}, {"minimum", 2}, {"maximum", kMaxCableElements}, {"default", 12}}}}}};
  return {{"rigid_body", rigid}, {"suspension", susp}};
}

Support support_of(const Structure& s) {
  if (s.body) return s.joint ? Support::Suspended : Support::FreeFloating;
  return s.supports.empty() ? Support::FreeFree : Support::Clamped;
}

std::string support_name(Support s) {
  switch (s) {
    case Support::Clamped: return "clamped";
    case Support::FreeFloating: return "free-floating";
    case Support::Suspended: return "suspended";
    case Support::FreeFree: return "free-free";
  }
  return "clamped";
}

Structure with_joint_at(const Structure& s, const Vector3d& joint) {
  Structure out = s;
  if (!out.body || !out.joint) return out;
  const Vector3d d = joint - out.body->reference_point;
  const int jn = out.joint->ground_node;
  for (const Member& m : out.members)
    if (m.group == "cable" && m.to == jn) out.nodes[m.from] += d;  // the anchor
  out.nodes[jn] += d;
  out.body->reference_point = joint;
  return out;
}

Structure massless_cable(const Structure& s) {
  Structure out = s;
  if (!out.joint) return out;
  for (Member& m : out.members)
    if (m.group == "cable" && m.to == out.joint->ground_node) m.section.mass_per_length = 0;
  return out;
}

// ---- presets ----

namespace {

// A free-floating spacecraft bus (a 4-ft cube, 40 slug) with two 20-ft flexible solar-array
// beams along +-y (0.05 slug/ft, EI 2000 lb ft^2, 0.2-slug tip masses), zero gravity.
json bus_arrays_json() {
  const json array = {{"EI", 2000.0}, {"GJ", 1500.0}, {"EA", 1.0e6}, {"mass_per_length", 0.05}, {"elements", 6}, {"group", "array"}};
  auto member = [&](int a, int b) {
    json m = array;
    m["from"] = a;
    m["to"] = b;
    return m;
  };
  return {{"nodes", {{0, 2, 0}, {0, 12, 0}, {0, 22, 0}, {0, -2, 0}, {0, -12, 0}, {0, -22, 0}}},
          {"node_names", {{"root_right", 0}, {"mid_right", 1}, {"tip_right", 2}, {"root_left", 3}, {"mid_left", 4}, {"tip_left", 5}}},
          {"members", {member(0, 1), member(1, 2), member(3, 4), member(4, 5)}},
          {"lumped_masses", {{{"node", 2}, {"mass", 0.2}}, {{"node", 5}, {"mass", 0.2}}}},
          {"gravity", {0, 0, 0}},
          {"rigid_body",
           {{"mass", 40.0},
            {"mass_center", {0, 0, 0}},
            {"inertia", {106.7, 106.7, 106.7}},
            {"attached_nodes", {"root_right", "root_left"}},
            {"outline", {{-2, -2, 0}, {2, -2, 0}, {2, 2, 0}, {-2, 2, 0}}}}}};
}

}  // namespace

std::vector<std::string> model_preset_names() { return {"orbit", "bus-arrays"}; }

std::optional<ModelSpec> named_preset(const std::string& name) {
  if (name == "orbit") {
    // The laboratory SCOLE in orbit: no cable, no gravity; rotations about its mass centre.
    ModelSpec spec;
    spec.is_lab = false;
    LabParams p = lab_defaults();
    p.include_cable = false;
    p.gravity = 0.0;
    const Vector3d mc = true_mass_center(p, spec.system);  // undeformed at zero gravity
    p.joint_x = mc.x();
    p.joint_y = mc.y();
    p.joint_z = mc.z();
    spec.custom = build_lab_structure(p);
    spec.normalized = {{"preset", "orbit"}};
    return spec;
  }
  if (name == "bus-arrays") {
    ModelSpec spec = parse_model(bus_arrays_json());
    spec.normalized = {{"preset", "bus-arrays"}};
    return spec;
  }
  return std::nullopt;
}

json model_presets_json() {
  return json::array(
      {{{"name", "orbit"},
        {"summary", "The laboratory SCOLE in orbit: no cable, zero gravity, free-floating; rotations about its mass centre"},
        {"default", false}},
       {{"name", "bus-arrays"},
        {"summary", "A free-floating spacecraft bus (40 slug, 4-ft cube) with two 20-ft flexible solar-array beams along +-y "
                    "(nodes root_/mid_/tip_right and _left), zero gravity"},
        {"structure", bus_arrays_json()},
        {"default", false}}});
}

}  // namespace scole::api
