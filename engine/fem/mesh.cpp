#include "engine/fem/mesh.hpp"

#include <algorithm>
#include <cmath>
#include <deque>

#include "engine/common/errors.hpp"

namespace scole {

Mesh build_mesh(const Structure& s) {
  Mesh mesh;
  mesh.nodes = s.nodes;
  mesh.node_tags = s.node_tags;
  long total = 0;
  for (size_t i = 0; i < s.members.size(); ++i) {
    const Member& m = s.members[i];
    const std::string f = "members[" + std::to_string(i) + "]";
    const int n = static_cast<int>(s.nodes.size());
    if (m.from < 0 || m.from >= n) throw InputError(f + ".from", "node index out of range");
    if (m.to < 0 || m.to >= n) throw InputError(f + ".to", "node index out of range");
    if (m.from == m.to) throw InputError(f + ".to", "a member must join two different nodes");
    if ((s.nodes[m.to] - s.nodes[m.from]).norm() < 1e-9) throw InputError(f, "zero-length member");
    if (m.elements != kAutoElements && (m.elements < 1 || m.elements > kMaxElementsPerMember))
      throw InputError(f + ".elements", "must be between 1 and " + std::to_string(kMaxElementsPerMember));
    total += m.elements == kAutoElements ? kStartElements : m.elements;
  }
  if (total > kMaxElements) throw InputError("members", "more than " + std::to_string(kMaxElements) + " elements in all");

  for (size_t i = 0; i < s.members.size(); ++i) {
    const Member& m = s.members[i];
    const Vector3d a = s.nodes[m.from], b = s.nodes[m.to];
    const int count = m.elements == kAutoElements ? kStartElements : m.elements;
    int prev = m.from;
    for (int k = 1; k <= count; ++k) {
      int next = m.to;
      if (k < count) {
        mesh.nodes.push_back(a + (b - a) * (double(k) / count));
        next = static_cast<int>(mesh.nodes.size()) - 1;
      }
      Element el{prev, next, m.section, m.group, static_cast<int>(i), m.orientation, 0, 0};
      if (k == 1) el.releases_a = m.releases_from;
      if (k == m.elements) el.releases_b = m.releases_to;
      mesh.elements.push_back(el);
      prev = next;
    }
  }
  mesh.lumped_mass.assign(mesh.nodes.size(), Matrix6d::Zero());
  for (const auto& lm : s.lumped_masses) mesh.lumped_mass.at(lm.node) += offset_mass_matrix(lm.mass, lm.inertia, lm.offset);
  mesh.springs = s.springs;
  mesh.links = s.links;
  return mesh;
}

Matrix6d offset_mass_matrix(double m, const Matrix3d& J, const Vector3d& r) {
  Matrix6d M = Matrix6d::Zero();
  M.topLeftCorner<3, 3>() = m * Matrix3d::Identity();
  if (r.isZero() && J.isZero()) return M;  // a point mass on the node: translations only
  M.topRightCorner<3, 3>() = -m * skew(r);
  M.bottomLeftCorner<3, 3>() = m * skew(r);
  M.bottomRightCorner<3, 3>() = J + m * (r.squaredNorm() * Matrix3d::Identity() - r * r.transpose());
  return M;
}

std::vector<int> connected_nodes(const Mesh& mesh, const std::vector<int>& seeds, const std::vector<int>& barriers) {
  std::vector<std::vector<int>> adj(mesh.nodes.size());
  for (const auto& e : mesh.elements) {
    adj[e.a].push_back(e.b);
    adj[e.b].push_back(e.a);
  }
  for (const auto& sp : mesh.springs)
    if (sp.b >= 0) {
      adj[sp.a].push_back(sp.b);
      adj[sp.b].push_back(sp.a);
    }
  for (const auto& l : mesh.links) {
    adj[l.master].push_back(l.slave);
    adj[l.slave].push_back(l.master);
  }
  std::vector<char> seen(mesh.nodes.size(), 0);
  for (int b : barriers) seen[b] = 2;
  std::deque<int> todo;
  std::vector<int> out;
  for (int s : seeds) {
    if (seen[s] == 1) continue;
    seen[s] = 1;
    todo.push_back(s);
  }
  while (!todo.empty()) {
    int n = todo.front();
    todo.pop_front();
    out.push_back(n);
    for (int m : adj[n])
      if (!seen[m]) {
        seen[m] = 1;
        todo.push_back(m);
      }
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace scole
