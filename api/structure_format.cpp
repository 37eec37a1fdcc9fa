#include "api/structure_format.hpp"

#include <algorithm>
#include <cmath>

#include "api/node_ref.hpp"
#include "api/validate.hpp"
#include "engine/fem/mesh.hpp"
#include "engine/fem/structure_check.hpp"

namespace scole::api {

namespace {

// The number fields of the format, each declared once: the parser checks these and
// structure_schema() publishes them (docs/structure-format.md lists them).
constexpr Range kCoordinate{-1e4, 1e4, 0, false, "ft"};
// Section properties span the lab's (EI 557-1648 lb ft^2, EA ~4e6 lb, 0.005-0.014 slug/ft) by many
// decades either way; beyond, K and M entries overflow or vanish against each other.
constexpr Range kStiffness{1e-6, 1e12, 0, false, "lb ft^2"};
constexpr Range kAxialStiffness{1e-6, 1e12, 0, false, "lb"};
constexpr Range kMassPerLength{1e-9, 1e6, 0, false, "slug/ft"};
constexpr Range kIxxOverM{1e-9, 1e4, 0, false, "ft^2"};
constexpr Range kRotaryInertia{0, 1e6, 0, false, "slug ft^2/ft"};
constexpr Range kLumpedMass{1e-9, 1e9, 0, false, "slug"};
constexpr Range kLumpedInertiaDiagonal{0, 1e9, 0, false, "slug ft^2"};
constexpr Range kLumpedInertiaProduct{-1e9, 1e9, 0, false, "slug ft^2"};
constexpr Range kOrientation{-1e4, 1e4, 0, false, "a direction, any length"};
constexpr Range kSpringStiffness{0, 1e12, 0, false, "lb/ft (ux uy uz) or ft lb/rad (rx ry rz)"};
constexpr Range kGravityComponent{-1000, 1000, 0, false, "ft/s^2 (in gravity_units when given)"};
// |g| accepted without "gravity_units": Earth's surface gravity is 32.09-32.26 ft/s^2; 9.81
// (m/s^2) or 1 (g) are refused as the wrong units.
constexpr Range kGravityMagnitude{30.0, 34.5, 0, true, "ft/s^2"};
constexpr double kFtPerMeter = 1.0 / 0.3048;
constexpr double kStandardGravity = 9.80665 / 0.3048;  // ft/s^2
constexpr double kMinMemberLength = 1e-3;  // ft; shorter members make the element stiffness ~ 1/L^3 overflow
constexpr double kCoincidentNodes = 1e-3;  // ft
constexpr std::size_t kMaxGroupLength = 64;
constexpr int kMaxNodes = 5000;
constexpr double kDefaultIxxOverM = 1e-4;  // ft^2: a tube of radius ~0.01 ft (the format's historical default)
constexpr double kPoisson = 0.3;           // GJ default: thin round tube, GJ = (EI_y + EI_z) / (2 (1 + nu))

const char* const kDofNames[6] = {"ux", "uy", "uz", "rx", "ry", "rz"};

void reject_unknown(const json& obj, const std::string& path, const std::vector<std::string>& allowed) {
  for (auto it = obj.begin(); it != obj.end(); ++it)
    if (std::find(allowed.begin(), allowed.end(), it.key()) == allowed.end()) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw invalid_field(path + "." + it.key(), "unknown field (allowed: " + list + ")");
    }
}

Vector3d parse_vec3(const json& v, const std::string& path, const Range& r) {
  if (!v.is_array() || v.size() != 3) throw invalid_field(path, "must be an array of 3 numbers");
  return {checked_number(v[0], path + "[0]", r), checked_number(v[1], path + "[1]", r), checked_number(v[2], path + "[2]", r)};
}
json vec3_json(const Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// A list of DOF names -> mask; `rotations_only` for releases.
DofMask parse_dofs(const json& v, const std::string& path, bool rotations_only) {
  if (!v.is_array() || v.empty()) throw invalid_field(path, "must be a non-empty array of DOF names (ux uy uz rx ry rz)");
  DofMask mask = 0;
  for (size_t i = 0; i < v.size(); ++i) {
    const std::string p = path + "[" + std::to_string(i) + "]";
    int d = -1;
    if (v[i].is_string())
      for (int k = 0; k < 6; ++k)
        if (v[i].get<std::string>() == kDofNames[k]) d = k;
    if (d < 0) throw invalid_field(p, rotations_only ? "must be rx, ry or rz" : "must be one of ux, uy, uz, rx, ry, rz");
    if (rotations_only && d < 3) throw invalid_field(p, "a release frees a moment: rx (torsion), ry or rz (bending) in member axes");
    if (mask & (1u << d)) throw invalid_field(p, "repeated");
    mask |= 1u << d;
  }
  return mask;
}

json dofs_json(DofMask mask) {
  json out = json::array();
  for (int d = 0; d < 6; ++d)
    if (mask & (1u << d)) out.push_back(kDofNames[d]);
  return out;
}

std::string name_of(const json& v, const std::string& path) {
  if (!v.is_string() || v.get_ref<const std::string&>().empty() || v.get_ref<const std::string&>().size() > kMaxGroupLength)
    throw invalid_field(path, "must be a name (a string of 1 to " + std::to_string(kMaxGroupLength) + " characters)");
  return v.get<std::string>();
}

const json& require_array(const json& m, const char* key, const std::string& path) {
  const json& a = m.at(key);
  if (!a.is_array()) throw invalid_field(path + "." + key, "must be an array");
  return a;
}

std::string node_text(int n) { return "node " + std::to_string(n); }

}  // namespace

void check_whole_structure(const Structure& s, const std::string& path) {
  if (s.gravity.norm() > 0 && !s.is_held())
    throw invalid_field(path + ".supports", "a structure under gravity needs at least one support or grounded spring");

  const auto pieces = structure_pieces(s);
  if (pieces.size() > 1)
    throw invalid_field(path + ".nodes[" + std::to_string(pieces[1].front()) + "]",
                        node_text(pieces[1].front()) + " is on a piece not connected to " + node_text(pieces[0].front()) +
                            " by members, springs or links (" + std::to_string(pieces.size()) + " pieces): connect them or analyse them separately");
  if (const auto c = coincident_nodes(s, kCoincidentNodes))
    throw invalid_field(path + ".nodes[" + std::to_string(c->second) + "]",
                        "coincides with " + node_text(c->first) + " (closer than " + number_text(kCoincidentNodes) +
                            " ft): merge them, or join them with a spring or a rigid link");
  const std::vector<FreeDof> free = mechanism_dofs(s);
  if (!free.empty()) {
    std::string list;
    for (size_t k = 0; k < free.size() && k < 12; ++k)
      list += (list.empty() ? "" : ", ") + node_text(free[k].node) + " " + dof_name(free[k].dof);
    if (free.size() > 12) list += ", ...";
    throw invalid_field(path, "is a mechanism: " + std::to_string(free.size()) + " free DOF(s) (" + list +
                                  ") that no member, spring, link or support holds" +
                                  (s.is_held() ? "" : " beyond the 6 rigid-body modes of a free-floating structure") +
                                  "; add supports or springs, or remove releases");
  }

}

ParsedStructure parse_structure(const json& m, const std::string& path, const std::vector<std::string>& extra_keys) {
  std::vector<std::string> keys = {"nodes", "node_names", "node_sets", "members", "lumped_masses", "supports", "springs",
                                   "links", "gravity", "gravity_units", "options"};
  keys.insert(keys.end(), extra_keys.begin(), extra_keys.end());
  reject_unknown(m, path, keys);
  ParsedStructure out;
  Structure& s = out.structure;
  if (!m.contains("nodes")) throw invalid_field(path + ".nodes", "missing");
  if (!m.contains("members")) throw invalid_field(path + ".members", "missing");
  const json& nodes = m.at("nodes");
  if (!nodes.is_array() || nodes.size() < 2) throw invalid_field(path + ".nodes", "must be an array of at least 2 [x,y,z] points");
  if (nodes.size() > static_cast<size_t>(kMaxNodes)) throw invalid_field(path + ".nodes", "at most " + std::to_string(kMaxNodes) + " nodes");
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

  // Members.
  const json& members = m.at("members");
  if (!members.is_array() || members.empty()) throw invalid_field(path + ".members", "must be a non-empty array");
  long total = 0;
  for (size_t i = 0; i < members.size(); ++i) {
    const std::string p = path + ".members[" + std::to_string(i) + "]";
    const json& mj = require_object(members[i], p);
    reject_unknown(mj, p, {"from", "to", "EI", "EI_y", "EI_z", "GJ", "EA", "mass_per_length", "Ixx_over_m", "rotary_inertia_y",
                           "rotary_inertia_z", "orientation", "releases", "elements", "group"});
    for (const char* k : {"from", "to", "mass_per_length"})
      if (!mj.contains(k)) throw invalid_field(p + "." + k, "missing");
    Member mem;
    mem.from = node_index(mj.at("from"), p + ".from");
    mem.to = node_index(mj.at("to"), p + ".to");
    if (mem.from == mem.to) throw invalid_field(p + ".to", "must differ from 'from'");
    const Vector3d axis = s.nodes[mem.to] - s.nodes[mem.from];
    if (axis.norm() < kMinMemberLength) throw invalid_field(p, "member shorter than " + number_text(kMinMemberLength) + " ft");
    BeamSection& sec = mem.section;
    const double EI = get_number(mj, "EI", p, 0, kStiffness);
    const double EIy = get_number(mj, "EI_y", p, EI, kStiffness), EIz = get_number(mj, "EI_z", p, EI, kStiffness);
    if (EIy == 0) throw invalid_field(p + (mj.contains("EI_z") ? ".EI_y" : ".EI"), "missing: give EI (both planes) or EI_y and EI_z");
    if (EIz == 0) throw invalid_field(p + ".EI_z", "missing: give EI (both planes) or EI_y and EI_z");
    // One spelling: equal stiffnesses are EI, unequal ones EI_y and EI_z.
    sec.EI = EIy == EIz ? EIy : 0.0;
    if (EIy != EIz) sec.EI_y = EIy, sec.EI_z = EIz;
    sec.mass_per_length = get_number(mj, "mass_per_length", p, 0, kMassPerLength);
    sec.Ixx_over_m = get_number(mj, "Ixx_over_m", p, kDefaultIxxOverM, kIxxOverM);
    // Defaults of a thin-walled round tube (the lab's tubes follow them within 0.2-4 %).
    const double GJ_default = (EIy + EIz) / (2 * (1 + kPoisson)), EA_default = (EIy + EIz) / sec.Ixx_over_m;
    for (auto [key, def, range] : {std::tuple{"GJ", GJ_default, kStiffness}, std::tuple{"EA", EA_default, kAxialStiffness}})
      if (!mj.contains(key) && !(def >= range.min && def <= range.max))
        throw invalid_field(p + "." + key, "missing, and its thin-tube default " + number_text(def) + " is outside " + range_text(range) + ": give it");
    sec.GJ = get_number(mj, "GJ", p, GJ_default, kStiffness);
    sec.EA = get_number(mj, "EA", p, EA_default, kAxialStiffness);
    sec.rotary_y = get_number(mj, "rotary_inertia_y", p, 0, kRotaryInertia);
    sec.rotary_z = get_number(mj, "rotary_inertia_z", p, 0, kRotaryInertia);
    if (mj.contains("orientation")) {
      const json& o = mj.at("orientation");
      const std::string po = p + ".orientation";
      Vector3d y = o.is_array() ? parse_vec3(o, po, kOrientation) : Vector3d(s.nodes[node_index(o, po)] - s.nodes[mem.from]);
      const Vector3d normal = y - y.dot(axis.normalized()) * axis.normalized();
      if (y.norm() == 0 || normal.norm() < 1e-6 * y.norm())
        throw invalid_field(po, "must be a direction (or a node off the member's line) not along the member");
      mem.orientation = normal.normalized();
    }
    if (mj.contains("releases")) {
      const std::string pr = p + ".releases";
      const json& r = require_object(mj.at("releases"), pr);
      reject_unknown(r, pr, {"from", "to"});
      if (r.contains("from")) mem.releases_from = parse_dofs(r.at("from"), pr + ".from", true);
      if (r.contains("to")) mem.releases_to = parse_dofs(r.at("to"), pr + ".to", true);
      if ((mem.releases_from & mem.releases_to) & release_bit(3))
        throw invalid_field(pr + ".to", "rx released at both ends leaves the member free to spin about its axis");
    }
    // Absent or "auto": chosen for the modes wanted (engine/analysis/element_count.hpp).
    const bool auto_elements = !mj.contains("elements") || mj.at("elements") == "auto";
    mem.elements = auto_elements ? kAutoElements : get_int(mj, "elements", p, kAutoElements, 1, kMaxElementsPerMember);
    mem.group = mj.contains("group") ? name_of(mj.at("group"), p + ".group") : "member";
    total += mem.elements == kAutoElements ? kStartElements : mem.elements;
    s.members.push_back(mem);
  }
  if (total > kMaxElements) throw invalid_field(path + ".members", "more than " + std::to_string(kMaxElements) + " elements in all");
  std::vector<char> on_member(s.nodes.size(), 0);
  for (const Member& mem : s.members) on_member[mem.from] = on_member[mem.to] = 1;
  auto member_node = [&](const json& v, const std::string& p, const char* what) {
    const int n = node_index(v, p);
    if (!on_member[n]) throw invalid_field(p, node_text(n) + " is on no member: " + what + " there would act on nothing");
    return n;
  };

  // Lumped masses.
  if (m.contains("lumped_masses")) {
    const json& lm = require_array(m, "lumped_masses", path);
    for (size_t i = 0; i < lm.size(); ++i) {
      const std::string p = path + ".lumped_masses[" + std::to_string(i) + "]";
      require_object(lm[i], p);
      reject_unknown(lm[i], p, {"node", "mass", "inertia", "offset", "name"});
      if (!lm[i].contains("node")) throw invalid_field(p + ".node", "missing");
      if (!lm[i].contains("mass")) throw invalid_field(p + ".mass", "missing");
      LumpedMass mass;
      mass.node = member_node(lm[i].at("node"), p + ".node", "a mass");
      mass.mass = get_number(lm[i], "mass", p, 0, kLumpedMass);
      if (lm[i].contains("name")) mass.name = name_of(lm[i].at("name"), p + ".name");
      if (lm[i].contains("offset")) mass.offset = parse_vec3(lm[i].at("offset"), p + ".offset", kCoordinate);
      if (lm[i].contains("inertia")) {
        const json& J = lm[i].at("inertia");
        const std::string pj = p + ".inertia";
        if (J.is_array() && J.size() == 3 && J[0].is_number()) {
          for (int k = 0; k < 3; ++k) mass.inertia(k, k) = checked_number(J[k], pj + "[" + std::to_string(k) + "]", kLumpedInertiaDiagonal);
        } else if (J.is_array() && J.size() == 3) {
          for (int r = 0; r < 3; ++r) {
            const std::string pr = pj + "[" + std::to_string(r) + "]";
            if (!J[r].is_array() || J[r].size() != 3) throw invalid_field(pr, "must be a row of 3 numbers");
            for (int c = 0; c < 3; ++c)
              mass.inertia(r, c) = checked_number(J[r][c], pr + "[" + std::to_string(c) + "]", r == c ? kLumpedInertiaDiagonal : kLumpedInertiaProduct);
          }
          if ((mass.inertia - mass.inertia.transpose()).cwiseAbs().maxCoeff() > 1e-12 * mass.inertia.cwiseAbs().maxCoeff())
            throw invalid_field(pj, "must be symmetric");
        } else {
          throw invalid_field(pj, "must be [Ixx, Iyy, Izz] or a 3x3 array (slug ft^2 about the mass centre, global axes)");
        }
        const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Matrix3d>(mass.inertia).eigenvalues();
        const double tr = mass.inertia.trace();
        // Principal moments of a body: non-negative, and each at most the sum of the other two.
        if (ev.minCoeff() < -1e-12 * tr || 2 * ev.maxCoeff() > tr * (1 + 1e-12))
          throw invalid_field(pj, "is no rigid body's inertia: its principal moments must be >= 0 and each at most the sum of the other two");
      }
      s.lumped_masses.push_back(mass);
    }
  }

  // Supports: a node (all 6 DOFs fixed) or {"node", "dofs"}.
  std::vector<char> slave(s.nodes.size(), 0), supported(s.nodes.size(), 0);
  std::vector<std::pair<int, DofMask>> support_list;  // input order, for the normalized form
  if (m.contains("supports")) {
    const json& sp = m.at("supports");
    if (!sp.is_array()) throw invalid_field(path + ".supports", "must be an array of nodes or {node, dofs}");
    for (size_t i = 0; i < sp.size(); ++i) {
      const std::string p = path + ".supports[" + std::to_string(i) + "]";
      int node;
      DofMask dofs = kAllDofs;
      if (sp[i].is_object()) {
        reject_unknown(sp[i], p, {"node", "dofs"});
        if (!sp[i].contains("node")) throw invalid_field(p + ".node", "missing");
        node = member_node(sp[i].at("node"), p + ".node", "a support");
        if (sp[i].contains("dofs")) dofs = parse_dofs(sp[i].at("dofs"), p + ".dofs", false);
      } else {
        node = member_node(sp[i], p, "a support");
      }
      if (supported[node]) throw invalid_field(p, node_text(node) + " is supported twice (list its DOFs once)");
      supported[node] = 1;
      support_list.emplace_back(node, dofs);
      if (dofs == kAllDofs) s.supports.push_back(node);
      else s.dof_supports.push_back({node, dofs});
    }
  }

  // Springs: grounded (no "to") or between two nodes; per-DOF stiffness, global axes.
  if (m.contains("springs")) {
    const json& sj = require_array(m, "springs", path);
    for (size_t i = 0; i < sj.size(); ++i) {
      const std::string p = path + ".springs[" + std::to_string(i) + "]";
      require_object(sj[i], p);
      reject_unknown(sj[i], p, {"node", "to", "stiffness"});
      if (!sj[i].contains("node")) throw invalid_field(p + ".node", "missing");
      if (!sj[i].contains("stiffness")) throw invalid_field(p + ".stiffness", "missing");
      Spring sp;
      sp.a = member_node(sj[i].at("node"), p + ".node", "a spring");
      if (sj[i].contains("to")) {
        sp.b = member_node(sj[i].at("to"), p + ".to", "a spring");
        if (sp.b == sp.a) throw invalid_field(p + ".to", "must differ from 'node' (leave 'to' out for a grounded spring)");
      }
      const std::string pk = p + ".stiffness";
      const json& k = require_object(sj[i].at("stiffness"), pk);
      reject_unknown(k, pk, {"ux", "uy", "uz", "rx", "ry", "rz"});
      double sum = 0;
      for (int d = 0; d < 6; ++d) sum += sp.stiffness[d] = get_number(k, kDofNames[d], pk, 0, kSpringStiffness);
      if (!(sum > 0)) throw invalid_field(pk, "needs a positive stiffness on at least one DOF");
      s.springs.push_back(sp);
    }
  }

  // Rigid links: the slave follows the master rigidly.
  if (m.contains("links")) {
    const json& lj = require_array(m, "links", path);
    std::vector<char> master(s.nodes.size(), 0);
    for (size_t i = 0; i < lj.size(); ++i) {
      const std::string p = path + ".links[" + std::to_string(i) + "]";
      require_object(lj[i], p);
      reject_unknown(lj[i], p, {"master", "slave", "dofs"});
      for (const char* key : {"master", "slave"})
        if (!lj[i].contains(key)) throw invalid_field(p + "." + key, "missing");
      RigidLink l;
      l.master = member_node(lj[i].at("master"), p + ".master", "a link");
      l.slave = member_node(lj[i].at("slave"), p + ".slave", "a link");
      if (l.master == l.slave) throw invalid_field(p + ".slave", "must differ from 'master'");
      if (lj[i].contains("dofs")) l.dofs = parse_dofs(lj[i].at("dofs"), p + ".dofs", false);
      if (slave[l.slave]) throw invalid_field(p + ".slave", node_text(l.slave) + " is already a slave of another link");
      if (master[l.slave]) throw invalid_field(p + ".slave", node_text(l.slave) + " is a master of another link (links do not chain: slave both to one master)");
      if (slave[l.master]) throw invalid_field(p + ".master", node_text(l.master) + " is a slave of another link (links do not chain)");
      if (supported[l.slave]) throw invalid_field(p + ".slave", node_text(l.slave) + " is supported: support the master instead");
      slave[l.slave] = 1;
      master[l.master] = 1;
      s.links.push_back(l);
    }
  }

  // Node sets.
  if (m.contains("node_sets")) {
    const json& ns = require_object(m.at("node_sets"), path + ".node_sets");
    for (auto it = ns.begin(); it != ns.end(); ++it) {
      const std::string p = path + ".node_sets." + it.key();
      name_of(json(it.key()), p);
      if (!it.value().is_array() || it.value().empty()) throw invalid_field(p, "must be a non-empty array of nodes");
      std::vector<int>& set = s.node_sets[it.key()];
      for (size_t i = 0; i < it.value().size(); ++i) {
        const int n = node_index(it.value()[i], p + "[" + std::to_string(i) + "]");
        if (std::find(set.begin(), set.end(), n) != set.end()) throw invalid_field(p + "[" + std::to_string(i) + "]", node_text(n) + " repeated");
        set.push_back(n);
      }
    }
  }

  // Options: physics switches, explicit only.
  std::string preload_group;
  if (m.contains("options")) {
    const std::string p = path + ".options";
    const json& o = require_object(m.at("options"), p);
    reject_unknown(o, p, {"uniform_preload_group"});
    if (o.contains("uniform_preload_group") && !o.at("uniform_preload_group").is_null()) {
      preload_group = name_of(o.at("uniform_preload_group"), p + ".uniform_preload_group");
      bool found = false;
      for (const Member& mem : s.members) found = found || mem.group == preload_group;
      if (!found) throw invalid_field(p + ".uniform_preload_group", "no member has the group '" + preload_group + "'");
    }
  }
  // No group name switches physics on: the lab's uniform mast preload applies to a custom
  // structure only when options.uniform_preload_group names the group.
  out.system.mast_preload = preload_group.empty() ? MastPreload::Distributed : MastPreload::UniformWeight;
  out.system.preload_group = preload_group;

  // Gravity and its units.
  const std::string units = get_choice(m, "gravity_units", path, "", {"ft/s^2", "m/s^2", "g"});
  if (m.contains("gravity")) {
    s.gravity = parse_vec3(m.at("gravity"), path + ".gravity", kGravityComponent);
    const double g = s.gravity.norm();
    if (units.empty() && g != 0 && !(g >= kGravityMagnitude.min && g <= kGravityMagnitude.max)) {
      std::string hint = std::abs(g - 9.81) < 0.2 ? " (9.81 looks like m/s^2: give 32.174 ft/s^2 or \"gravity_units\": \"m/s^2\")"
                         : std::abs(g - 1.0) < 0.01 ? " (1 looks like g: give 32.174 ft/s^2 or \"gravity_units\": \"g\")" : "";
      throw invalid_field(path + ".gravity", "|g| = " + number_text(g) + " ft/s^2 is not Earth's (" + range_text(kGravityMagnitude) +
                                                 " ft/s^2, or 0)" + hint + "; for another value set \"gravity_units\": \"ft/s^2\"");
    }
    if (units == "m/s^2") s.gravity *= kFtPerMeter;
    if (units == "g") s.gravity *= kStandardGravity;
    for (int k = 0; k < 3; ++k)
      if (std::abs(s.gravity(k)) > kGravityComponent.max)
        throw invalid_field(path + ".gravity[" + std::to_string(k) + "]", "is " + number_text(s.gravity(k)) + " ft/s^2 in ft/s^2, beyond " +
                                                                          number_text(kGravityComponent.max));
  }
  // With keys another parser owns (a rigid body, a suspension), the whole-structure checks wait
  // until that parser has added its part (check_whole_structure).
  const bool deferred = std::any_of(extra_keys.begin(), extra_keys.end(), [&](const std::string& k) { return m.contains(k); });
  if (!deferred) check_whole_structure(s, path);

  // Normalized: written from the parsed values (every default out), never a copy of the input.
  json norm_nodes = json::array(), norm_members = json::array(), norm_masses = json::array(), norm_supports = json::array(),
       norm_springs = json::array(), norm_links = json::array();
  for (const Vector3d& x : s.nodes) norm_nodes.push_back(vec3_json(x));
  for (const Member& mem : s.members) {
    const BeamSection& sec = mem.section;
    json mj = {{"from", mem.from}, {"to", mem.to}};
    if (sec.ei_y() == sec.ei_z()) mj["EI"] = sec.ei_y();
    else mj["EI_y"] = sec.ei_y(), mj["EI_z"] = sec.ei_z();
    mj.update({{"GJ", sec.GJ}, {"EA", sec.EA}, {"mass_per_length", sec.mass_per_length}, {"Ixx_over_m", sec.Ixx_over_m},
               {"rotary_inertia_y", sec.rotary_y}, {"rotary_inertia_z", sec.rotary_z}, {"elements", mem.elements == kAutoElements ? json("auto") : json(mem.elements)}, {"group", mem.group}});
    if (!mem.orientation.isZero()) mj["orientation"] = vec3_json(mem.orientation);
    if (mem.releases_from || mem.releases_to) {
      mj["releases"] = json::object();
      if (mem.releases_from) mj["releases"]["from"] = dofs_json(mem.releases_from);
      if (mem.releases_to) mj["releases"]["to"] = dofs_json(mem.releases_to);
    }
    norm_members.push_back(mj);
  }
  for (const LumpedMass& lm : s.lumped_masses) {
    json mj = {{"node", lm.node}, {"mass", lm.mass}};
    if (!lm.inertia.isZero()) {
      json J = json::array();
      for (int r = 0; r < 3; ++r) J.push_back({lm.inertia(r, 0), lm.inertia(r, 1), lm.inertia(r, 2)});
      mj["inertia"] = J;
    }
    if (!lm.offset.isZero()) mj["offset"] = vec3_json(lm.offset);
    if (!lm.name.empty()) mj["name"] = lm.name;
    norm_masses.push_back(mj);
  }
  // Supports in input order: a plain index for all 6 DOFs, {node, dofs} otherwise.
  for (const auto& [node, dofs] : support_list)
    norm_supports.push_back(dofs == kAllDofs ? json(node) : json{{"node", node}, {"dofs", dofs_json(dofs)}});
  for (const Spring& sp : s.springs) {
    json k = json::object();
    for (int d = 0; d < 6; ++d)
      if (sp.stiffness[d] != 0) k[kDofNames[d]] = sp.stiffness[d];
    json sj = {{"node", sp.a}, {"stiffness", k}};
    if (sp.b >= 0) sj["to"] = sp.b;
    norm_springs.push_back(sj);
  }
  for (const RigidLink& l : s.links) norm_links.push_back({{"master", l.master}, {"slave", l.slave}, {"dofs", dofs_json(l.dofs)}});
  json norm_names = json::object(), norm_sets = json::object();
  for (const auto& [name, index] : s.node_tags) norm_names[name] = index;
  for (const auto& [name, list] : s.node_sets) norm_sets[name] = list;
  out.normalized = {{"nodes", norm_nodes},       {"node_names", norm_names},   {"node_sets", norm_sets},
                    {"members", norm_members},   {"lumped_masses", norm_masses}, {"supports", norm_supports},
                    {"springs", norm_springs},   {"links", norm_links},        {"gravity", vec3_json(s.gravity)},
                    {"gravity_units", "ft/s^2"}, {"options", {{"uniform_preload_group", preload_group.empty() ? json() : json(preload_group)}}}};
  return out;
}

json structure_schema() {
  const auto vec3 = [](const Range& r, const std::string& d = "") {
    json v = {{"type", "array"}, {"items", number_schema(r)}, {"minItems", 3}, {"maxItems", 3}};
    if (!d.empty()) v["description"] = d;
    return v;
  };
  const auto dof_list = [](bool rotations) {
    json names = rotations ? json{"rx", "ry", "rz"} : json{"ux", "uy", "uz", "rx", "ry", "rz"};
    return json{{"type", "array"}, {"items", {{"type", "string"}, {"enum", names}}}, {"minItems", 1}, {"uniqueItems", true}};
  };
  const auto name = [](const std::string& d) { return json{{"type", "string"}, {"minLength", 1}, {"maxLength", kMaxGroupLength}, {"description", d}}; };
  const json member = {
      {"type", "object"},
      {"required", {"from", "to", "mass_per_length"}},
      {"description", "a straight beam (3D Euler-Bernoulli elements) from node 'from' to node 'to'. Local x runs from 'from' to 'to'; "
                      "local y is 'orientation' (made normal to x), by default (global z) x (local x), or (global x) x (local x) for a "
                      "member within 26 deg of vertical; local z = x cross y. Give EI (both planes) or EI_y and EI_z."},
      {"properties",
       {{"from", node_ref_schema()},
        {"to", node_ref_schema()},
        {"EI", number_schema(kStiffness, nullptr, "bending stiffness in both planes (shorthand for EI_y = EI_z)")},
        {"EI_y", number_schema(kStiffness, nullptr, "bending stiffness about local y (bending in the local x-z plane); default EI")},
        {"EI_z", number_schema(kStiffness, nullptr, "bending stiffness about local z (bending in the local x-y plane); default EI")},
        {"GJ", number_schema(kStiffness, nullptr, "torsional stiffness; default (EI_y + EI_z) / (2 (1 + 0.3)), a thin round tube of Poisson's ratio 0.3")},
        {"EA", number_schema(kAxialStiffness, nullptr, "axial stiffness; default (EI_y + EI_z) / Ixx_over_m, a thin round tube")},
        {"mass_per_length", number_schema(kMassPerLength)},
        {"Ixx_over_m", number_schema(kIxxOverM, kDefaultIxxOverM, "polar mass radius squared: torsional mass moment of inertia per mass (r^2 of a thin tube)")},
        {"rotary_inertia_y", number_schema(kRotaryInertia, 0.0, "section rotary inertia per length about local y (mass_per_length * I_y/A); 0: Euler-Bernoulli, no rotary inertia")},
        {"rotary_inertia_z", number_schema(kRotaryInertia, 0.0, "section rotary inertia per length about local z; 0: Euler-Bernoulli")},
        {"orientation", {{"description", "the local y axis: a direction [x, y, z] (global axes) or a node (local y points from 'from' toward it); made normal to the member"},
                         {"oneOf", json::array({vec3(kOrientation), node_ref_schema()})}}},
        {"releases", {{"type", "object"},
                      {"description", "moment releases (hinges) at the member's ends, member axes: rx torsion, ry and rz bending; the element is statically condensed"},
                      {"properties", {{"from", dof_list(true)}, {"to", dof_list(true)}}}}},
        {"elements",
         {{"description",
           "finite elements along the member; \"auto\" (the default): as many as the requested modes need "
           "(element length h with k h <= 1 for bending waves, <= 0.15 for axial and torsion waves at the "
           "highest requested frequency; the result's \"mesh\" reports the counts)"},
          {"default", "auto"},
          {"anyOf", {json{{"type", "integer"}, {"minimum", 1}, {"maximum", kMaxElementsPerMember}}, {{"type", "string"}, {"enum", {"auto"}}}}}}},
        {"group", {{"type", "string"}, {"maxLength", kMaxGroupLength}, {"minLength", 1}, {"default", "member"},
                   {"description", "a member group name (for descriptions, plots, placement); changes no physics"}}}}}};
  const json inertia = {{"description", "rotary inertia about the mass centre, global axes: [Ixx, Iyy, Izz] or a symmetric 3x3; default 0"},
                        {"oneOf", json::array({vec3(kLumpedInertiaDiagonal),
                                               {{"type", "array"}, {"items", vec3(kLumpedInertiaProduct)}, {"minItems", 3}, {"maxItems", 3}}})}};
  const json mass = {{"type", "object"},
                     {"required", {"node", "mass"}},
                     {"properties",
                      {{"node", node_ref_schema()},
                       {"mass", number_schema(kLumpedMass)},
                       {"inertia", inertia},
                       {"offset", vec3(kCoordinate, "mass centre relative to the node (a rigid offset), ft; default [0,0,0]")},
                       {"name", name("a label")}}}};
  const json support = {{"description", "a node (all 6 DOFs fixed) or {node, dofs} fixing the listed DOFs (global axes)"},
                        {"oneOf", json::array({node_ref_schema(),
                                               {{"type", "object"}, {"required", {"node"}},
                                                {"properties", {{"node", node_ref_schema()}, {"dofs", dof_list(false)}}}}})}};
  json stiffness = {{"type", "object"}, {"minProperties", 1}, {"properties", json::object()}};
  for (const char* d : kDofNames) stiffness["properties"][d] = number_schema(kSpringStiffness, 0.0);
  const json spring = {{"type", "object"},
                       {"required", {"node", "stiffness"}},
                       {"description", "a linear spring per DOF (global axes) from 'node' to the ground, or to node 'to'"},
                       {"properties", {{"node", node_ref_schema()}, {"to", node_ref_schema()}, {"stiffness", stiffness}}}};
  const json link = {{"type", "object"},
                     {"required", {"master", "slave"}},
                     {"description", "a rigid link: the slave's DOFs follow the master's rigidly (u_s = u_m + theta_m x r, theta_s = theta_m); links do not chain"},
                     {"properties", {{"master", node_ref_schema()}, {"slave", node_ref_schema()}, {"dofs", dof_list(false)}}}};
  json gravity_desc = std::string("acceleration of gravity, default [0,0,0]; without gravity_units |g| must be 0 or ") + range_text(kGravityMagnitude) + " ft/s^2 (Earth)";
  json gravity = vec3(kGravityComponent, gravity_desc.get<std::string>());
  return {{"type", "object"},
          {"title", "custom"},
          {"required", {"nodes", "members"}},
          {"description", "a custom structure (docs/structure-format.md). Units: ft, slug, lb, s."},
          {"properties",
           {{"nodes", {{"type", "array"}, {"items", vec3(kCoordinate)}, {"minItems", 2}, {"maxItems", kMaxNodes}}},
            {"node_names", {{"type", "object"}, {"description", "names for nodes (name -> node index); any node reference may use the name"},
                            {"additionalProperties", {{"type", "integer"}, {"minimum", 0}}}}},
            {"node_sets", {{"type", "object"}, {"description", "named node sets (name -> nodes), for actuator/sensor placement, descriptions and plots"},
                           {"additionalProperties", {{"type", "array"}, {"items", node_ref_schema()}, {"minItems", 1}}}}},
            {"members", {{"type", "array"}, {"items", member}, {"minItems", 1}}},
            {"lumped_masses", {{"type", "array"}, {"items", mass}}},
            {"supports", {{"type", "array"}, {"items", support}}},
            {"springs", {{"type", "array"}, {"items", spring}}},
            {"links", {{"type", "array"}, {"items", link}}},
            {"gravity", gravity},
            {"gravity_units", {{"type", "string"}, {"enum", {"ft/s^2", "m/s^2", "g"}},
                               {"description", "units of gravity: stated, any |g| is taken (m/s^2 and g converted to ft/s^2)"}}},
            {"options", {{"type", "object"},
                         {"properties", {{"uniform_preload_group", {{"type", "string"}, {"nullable", true}, {"default", nullptr},
                                                                    {"description", "the lab's uniform-weight preload (the SCOLE mast's Table 5 option) on this member group; null: off (preload from the static solution)"}}}}}}}}}};
}

}  // namespace scole::api
