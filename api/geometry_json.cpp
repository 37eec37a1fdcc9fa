#include "api/geometry_json.hpp"

namespace scole::api {

using nlohmann::json;

json vec3_json(const Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

static json v3(const Vector3d& v) { return vec3_json(v); }

void write_geometry(json& out, const FloatingSystem& system) {
  const Mesh& mesh = system.mesh();
  json nodes = json::array(), elements = json::array(), groups = json::array();
  for (const auto& n : mesh.nodes) nodes.push_back(v3(n));
  for (const auto& e : mesh.elements) {
    elements.push_back({e.a, e.b});
    groups.push_back(e.group);
  }
  out["nodes"] = nodes;
  out["elements"] = elements;
  out["element_groups"] = groups;
  json tags = json::object();
  for (const auto& [k, v] : mesh.node_tags) tags[k] = v;
  if (tags.contains("cable_end")) tags["joint"] = tags["cable_end"];
  out["node_tags"] = tags;
  // The custom format's node sets, springs and links, for plots (absent when there are none).
  const Structure& st = system.structure();
  if (!st.node_sets.empty()) {
    json sets = json::object();
    for (const auto& [name, list] : st.node_sets) sets[name] = list;
    out["node_sets"] = sets;
  }
  if (!st.springs.empty() || !st.links.empty()) {
    json springs = json::array(), links = json::array();
    for (const auto& sp : st.springs) springs.push_back({sp.a, sp.b >= 0 ? json(sp.b) : json()});
    for (const auto& l : st.links) links.push_back({l.master, l.slave});
    out["springs"] = springs;
    out["links"] = links;
  }
  const auto& body = system.structure().body;
  if (body) {
    json masses = json::array();
    for (const auto& pm : body->point_masses) masses.push_back({{"name", pm.name}, {"mass", pm.mass}, {"position", v3(pm.position)}});
    json outline = json::array();
    for (const auto& p : body->outline) outline.push_back(v3(p));
    out["shuttle"] = {{"outline", outline},
                      {"lumped_masses", masses},
                      {"joint", v3(body->reference_point)},
                      {"mass", body->mass},
                      {"mass_center", v3(body->mass_center)}};
  }
}

json nodal_json(const std::vector<NodalVector>& v) {
  json a = json::array();
  for (const auto& d : v) a.push_back({d(0), d(1), d(2), d(3), d(4), d(5)});
  return a;
}

json shuttle_motion_json(const FloatingSystem& system, const std::vector<NodalVector>& shape) {
  const auto& s = system.structure();
  if (!s.body || s.body->attached_nodes.empty()) return nullptr;
  // The attached node is clamped to the shuttle: its motion is the shuttle's rigid motion.
  const int a = s.body->attached_nodes.front();
  const Vector3d rot = shape[a].tail<3>();
  const Vector3d trans = shape[a].head<3>() - rot.cross(system.mesh().nodes[a] - s.body->reference_point);
  return {{"translation", v3(trans)}, {"rotation", v3(rot)}};
}

}  // namespace scole::api
