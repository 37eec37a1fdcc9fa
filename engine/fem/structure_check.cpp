#include "engine/fem/structure_check.hpp"

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>

#include "engine/fem/assembly.hpp"

namespace scole {

const char* dof_name(int d) {
  static const char* names[6] = {"ux", "uy", "uz", "rx", "ry", "rz"};
  return d >= 0 && d < 6 ? names[d] : "?";
}

std::vector<char> structural_nodes(const Structure& s) {
  std::vector<char> used(s.nodes.size(), 0);
  for (const Member& m : s.members) used[m.from] = used[m.to] = 1;
  for (const Spring& sp : s.springs)
    if (sp.b >= 0) used[sp.a] = used[sp.b] = 1;
  for (const RigidLink& l : s.links) used[l.master] = used[l.slave] = 1;
  return used;
}

std::vector<std::vector<int>> structure_pieces(const Structure& s) {
  const int n = static_cast<int>(s.nodes.size());
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  auto join = [&](int a, int b) { parent[find(a)] = find(b); };
  for (const Member& m : s.members) join(m.from, m.to);
  for (const Spring& sp : s.springs)
    if (sp.b >= 0) join(sp.a, sp.b);
  for (const RigidLink& l : s.links) join(l.master, l.slave);
  // A rigid body joins the nodes clamped to it.
  // A rigid body joins the nodes clamped to it, and its universal joint the cable's end.
  if (s.body && !s.body->attached_nodes.empty()) {
    for (int k : s.body->attached_nodes) join(k, s.body->attached_nodes.front());
    if (s.joint) join(s.joint->ground_node, s.body->attached_nodes.front());
  }
  const std::vector<char> used = structural_nodes(s);
  std::vector<std::vector<int>> pieces;
  std::vector<int> piece_of(n, -1);
  for (int i = 0; i < n; ++i) {
    if (!used[i]) continue;
    const int r = find(i);
    if (piece_of[r] < 0) {
      piece_of[r] = static_cast<int>(pieces.size());
      pieces.emplace_back();
    }
    pieces[piece_of[r]].push_back(i);
  }
  return pieces;
}

std::optional<std::pair<int, int>> coincident_nodes(const Structure& s, double tol) {
  std::set<std::pair<int, int>> joined;
  auto key = [](int a, int b) { return std::make_pair(std::min(a, b), std::max(a, b)); };
  for (const Spring& sp : s.springs)
    if (sp.b >= 0) joined.insert(key(sp.a, sp.b));
  for (const RigidLink& l : s.links) joined.insert(key(l.master, l.slave));
  // Sweep along x: only nodes within tol in x can coincide.
  const int n = static_cast<int>(s.nodes.size());
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return s.nodes[a].x() < s.nodes[b].x(); });
  std::optional<std::pair<int, int>> best;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n && s.nodes[order[j]].x() - s.nodes[order[i]].x() < tol; ++j) {
      const auto k = key(order[i], order[j]);
      if ((s.nodes[k.first] - s.nodes[k.second]).norm() < tol && !joined.count(k) && (!best || k < *best)) best = k;
    }
  return best;
}

std::vector<FreeDof> mechanism_dofs(const Structure& s) {
  // One element per member: a member's interior nodes are never free.
  Structure one = s;
  for (Member& m : one.members) m.elements = 1;
  const Mesh mesh = build_mesh(one);
  const std::vector<char> used = structural_nodes(s);
  std::vector<int> nodes;
  for (int i = 0; i < static_cast<int>(s.nodes.size()); ++i)
    if (used[i]) nodes.push_back(i);
  const NodeSet set = make_node_set(mesh, nodes);
  const SparseMatrix K = assemble_stiffness(mesh, set);
  std::vector<char> fixed(set.dofs(), 0);
  for (int sp : s.supports)
    if (set.local_of[sp] >= 0)
      for (int d = 0; d < 6; ++d) fixed[6 * set.local_of[sp] + d] = 1;
  for (const DofSupport& sp : s.dof_supports)
    if (set.local_of[sp.node] >= 0)
      for (int d = 0; d < 6; ++d)
        if (sp.dofs & (1u << d)) fixed[6 * set.local_of[sp.node] + d] = 1;
  if (s.body) {
    // The nodes clamped to a rigid body move with it: the body's own freedom (free-floating, or
    // swinging on its joint) is rigid-body motion, not a mechanism.
    for (int k : s.body->attached_nodes)
      if (set.local_of[k] >= 0)
        for (int d = 0; d < 6; ++d) fixed[6 * set.local_of[k] + d] = 1;
    // The joint carries the cable's end with the body's translations (no moment).
    if (s.joint && set.local_of[s.joint->ground_node] >= 0)
      for (int d = 0; d < 3; ++d) fixed[6 * set.local_of[s.joint->ground_node] + d] = 1;
  } else if (!s.is_held() && !nodes.empty()) {
    // The rigid-body modes are no mechanism: hold the node with the most unreleased member ends.
    std::vector<int> ends(s.nodes.size(), 0);
    for (const Member& m : s.members) {
      if (!m.releases_from) ++ends[m.from];
      if (!m.releases_to) ++ends[m.to];
    }
    const int ref = *std::max_element(nodes.begin(), nodes.end(), [&](int a, int b) { return ends[a] < ends[b]; });
    for (int d = 0; d < 6; ++d) fixed[6 * set.local_of[ref] + d] = 1;
  }
  std::vector<int> independent;
  const SparseMatrix T = constraint_map(mesh, set, fixed, independent);
  const SparseMatrix Kr = SparseMatrix(T.transpose() * K * T);
  const int n = static_cast<int>(Kr.rows());
  std::vector<FreeDof> free;
  auto dof_of = [&](int col) {
    const int local = independent[col];
    return FreeDof{set.nodes[local / 6], local % 6};
  };
  // Jacobi scaling; DOFs without any stiffness are free outright.
  Eigen::VectorXd scale(n);
  std::vector<int> keep;
  for (int i = 0; i < n; ++i) {
    const double d = Kr.coeff(i, i);
    if (d > 0) {
      scale(i) = 1.0 / std::sqrt(d);
      keep.push_back(i);
    } else {
      free.push_back(dof_of(i));
    }
  }
  if (keep.empty()) return free;
  SparseMatrix S = submatrix(Kr, keep, keep);
  for (int k = 0; k < S.outerSize(); ++k)
    for (SparseMatrix::InnerIterator it(S, k); it; ++it) it.valueRef() *= scale(keep[it.row()]) * scale(keep[it.col()]);
  S.makeCompressed();
  // Rank-revealing LDL^T of the semidefinite S (unit diagonal): in elimination order, the first
  // pivot below the tolerance is a DOF that depends on the ones before it (a free direction);
  // it is grounded (its diagonal raised by 1) and the factorisation repeated, until none is left.
  Eigen::SimplicialLDLT<SparseMatrix> ldlt;
  ldlt.analyzePattern(S);
  std::vector<int> dependent;
  for (int round = 0; round < kMaxMechanismDofs; ++round) {
    ldlt.factorize(S);  // stops at an exactly zero pivot (stored): the positions before it are valid
    const Eigen::VectorXd& D = ldlt.vectorD();
    const auto& position = ldlt.permutationP().indices();  // original index -> elimination position
    int first = -1, first_pos = static_cast<int>(D.size());
    for (int i = 0; i < static_cast<int>(keep.size()); ++i) {
      const int pos = position(i);
      if (pos < first_pos && !(D(pos) >= kMechanismTolerance)) first = i, first_pos = pos;
    }
    if (first < 0) break;
    dependent.push_back(keep[first]);
    S.coeffRef(first, first) += 1.0;
  }
  std::sort(dependent.begin(), dependent.end());
  for (int c : dependent) free.push_back(dof_of(c));
  return free;
}

}  // namespace scole
