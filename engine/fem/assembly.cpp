#include "engine/fem/assembly.hpp"

namespace scole {

NodeSet make_node_set(const Mesh& mesh, const std::vector<int>& nodes) {
  NodeSet set;
  set.nodes = nodes;
  set.local_of.assign(mesh.nodes.size(), -1);
  for (size_t i = 0; i < nodes.size(); ++i) set.local_of[nodes[i]] = static_cast<int>(i);
  for (size_t e = 0; e < mesh.elements.size(); ++e)
    if (set.local_of[mesh.elements[e].a] >= 0 && set.local_of[mesh.elements[e].b] >= 0)
      set.elements.push_back(static_cast<int>(e));
  return set;
}

SparseMatrix submatrix(const SparseMatrix& A, const std::vector<int>& rows, const std::vector<int>& cols) {
  std::vector<int> pr(A.rows(), -1), pc(A.cols(), -1);
  for (size_t i = 0; i < rows.size(); ++i) pr[rows[i]] = static_cast<int>(i);
  for (size_t i = 0; i < cols.size(); ++i) pc[cols[i]] = static_cast<int>(i);
  std::vector<Eigen::Triplet<double>> t;
  for (int k = 0; k < A.outerSize(); ++k)
    for (SparseMatrix::InnerIterator it(A, k); it; ++it)
      if (pr[it.row()] >= 0 && pc[it.col()] >= 0) t.emplace_back(pr[it.row()], pc[it.col()], it.value());
  SparseMatrix B(rows.size(), cols.size());
  B.setFromTriplets(t.begin(), t.end());
  return B;
}

ElementMatrices element_frame(const Mesh& mesh, const Element& e) {
  ElementMatrices f;
  f.axes = beam_local_axes(mesh.nodes[e.a], mesh.nodes[e.b], e.orientation);
  f.T = beam_transformation(f.axes);
  f.release = (e.releases_a || e.releases_b)
                  ? release_map(beam_local_stiffness(e.section, mesh.length(e)), e.releases_a, e.releases_b)
                  : Matrix12d::Identity();
  return f;
}

namespace {
bool released(const Element& e) { return e.releases_a != 0 || e.releases_b != 0; }
Matrix12d condensed(const Element& e, const ElementMatrices& f, const Matrix12d& A) {
  return released(e) ? Matrix12d(f.release.transpose() * A * f.release) : A;
}
}  // namespace

Matrix12d element_local_stiffness(const Mesh& mesh, const Element& e, const ElementMatrices& f) {
  return condensed(e, f, beam_local_stiffness(e.section, mesh.length(e)));
}
Matrix12d element_local_mass(const Mesh& mesh, const Element& e, const ElementMatrices& f) {
  return condensed(e, f, beam_local_mass(e.section, mesh.length(e)));
}
Matrix12d element_local_geometric(const Mesh& mesh, const Element& e, const ElementMatrices& f, double N) {
  return condensed(e, f, beam_local_geometric(e.section, mesh.length(e), N));
}
Matrix12d element_stiffness(const Mesh& mesh, const Element& e) {
  const ElementMatrices f = element_frame(mesh, e);
  return f.T.transpose() * element_local_stiffness(mesh, e, f) * f.T;
}
Matrix12d element_mass(const Mesh& mesh, const Element& e) {
  const ElementMatrices f = element_frame(mesh, e);
  return f.T.transpose() * element_local_mass(mesh, e, f) * f.T;
}
Matrix12d element_geometric(const Mesh& mesh, const Element& e, double N) {
  const ElementMatrices f = element_frame(mesh, e);
  return f.T.transpose() * element_local_geometric(mesh, e, f, N) * f.T;
}

namespace {

template <class ElementMatrixFn>
SparseMatrix assemble(const Mesh& mesh, const NodeSet& set, ElementMatrixFn element_matrix) {
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(set.elements.size() * 144);
  for (size_t k = 0; k < set.elements.size(); ++k) {
    const Element& e = mesh.elements[set.elements[k]];
    const ElementMatrices f = element_frame(mesh, e);
    const Matrix12d& T = f.T;
    const Matrix12d Kg = T.transpose() * element_matrix(k, e, f) * T;
    const int base[2] = {6 * set.local_of[e.a], 6 * set.local_of[e.b]};
    for (int i = 0; i < 12; ++i)
      for (int j = 0; j < 12; ++j)
        if (Kg(i, j) != 0.0) t.emplace_back(base[i / 6] + i % 6, base[j / 6] + j % 6, Kg(i, j));
  }
  SparseMatrix K(set.dofs(), set.dofs());
  K.setFromTriplets(t.begin(), t.end());
  return K;
}

}  // namespace

SparseMatrix assemble_stiffness(const Mesh& mesh, const NodeSet& set) {
  SparseMatrix K = assemble(mesh, set, [&](size_t, const Element& e, const ElementMatrices& f) {
    return element_local_stiffness(mesh, e, f);
  });
  if (mesh.springs.empty()) return K;
  std::vector<Eigen::Triplet<double>> t;
  for (const Spring& sp : mesh.springs) {
    const int a = set.local_of[sp.a], b = sp.b >= 0 ? set.local_of[sp.b] : -1;
    if (a < 0 || (sp.b >= 0 && b < 0)) continue;
    for (int d = 0; d < 6; ++d) {
      const double k = sp.stiffness[d];
      if (k == 0.0) continue;
      t.emplace_back(6 * a + d, 6 * a + d, k);
      if (b < 0) continue;
      t.emplace_back(6 * b + d, 6 * b + d, k);
      t.emplace_back(6 * a + d, 6 * b + d, -k);
      t.emplace_back(6 * b + d, 6 * a + d, -k);
    }
  }
  SparseMatrix S(set.dofs(), set.dofs());
  S.setFromTriplets(t.begin(), t.end());
  return K + S;
}

SparseMatrix assemble_mass(const Mesh& mesh, const NodeSet& set, bool include_element_mass) {
  SparseMatrix M = include_element_mass
                       ? assemble(mesh, set, [&](size_t, const Element& e, const ElementMatrices& f) {
                           return element_local_mass(mesh, e, f);
                         })
                       : SparseMatrix(set.dofs(), set.dofs());
  SparseMatrix lumped(set.dofs(), set.dofs());
  std::vector<Eigen::Triplet<double>> t;
  for (size_t i = 0; i < set.nodes.size(); ++i) {
    const Matrix6d& m = mesh.lumped_mass[set.nodes[i]];
    for (int c = 0; c < 6; ++c)
      for (int r = 0; r < 6; ++r)
        if (m(r, c) != 0.0) t.emplace_back(6 * i + r, 6 * i + c, m(r, c));
  }
  lumped.setFromTriplets(t.begin(), t.end());
  return M + lumped;
}

SparseMatrix assemble_geometric(const Mesh& mesh, const NodeSet& set, const std::vector<double>& axial) {
  return assemble(mesh, set, [&](size_t k, const Element& e, const ElementMatrices& f) {
    return element_local_geometric(mesh, e, f, axial[k]);
  });
}

SparseMatrix constraint_map(const Mesh& mesh, const NodeSet& set, const std::vector<char>& fixed, std::vector<int>& independent) {
  const int n = set.dofs();
  std::vector<int> master_of(n, -1);  // slave DOF -> its link
  for (size_t l = 0; l < mesh.links.size(); ++l) {
    const RigidLink& link = mesh.links[l];
    const int s = set.local_of[link.slave];
    if (s < 0 || set.local_of[link.master] < 0) continue;
    for (int d = 0; d < 6; ++d)
      if (link.dofs & (1u << d)) master_of[6 * s + d] = static_cast<int>(l);
  }
  std::vector<int> col(n, -1);
  independent.clear();
  for (int i = 0; i < n; ++i)
    if (!fixed[i] && master_of[i] < 0) {
      col[i] = static_cast<int>(independent.size());
      independent.push_back(i);
    }
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < n; ++i) {
    if (col[i] >= 0) {
      t.emplace_back(i, col[i], 1.0);
      continue;
    }
    if (master_of[i] < 0) continue;  // fixed
    const RigidLink& link = mesh.links[master_of[i]];
    const int m = 6 * set.local_of[link.master], d = i % 6;
    auto add = [&](int master_dof, double c) {
      if (c != 0.0 && col[m + master_dof] >= 0) t.emplace_back(i, col[m + master_dof], c);
    };
    add(d, 1.0);
    if (d < 3) {
      const Matrix3d rx = -skew(mesh.nodes[link.slave] - mesh.nodes[link.master]);  // theta x r = -r~ theta
      for (int c = 0; c < 3; ++c) add(3 + c, rx(d, c));
    }
  }
  SparseMatrix T(n, static_cast<int>(independent.size()));
  T.setFromTriplets(t.begin(), t.end());
  return T;
}

Eigen::MatrixXd rigid_field(const Mesh& mesh, const NodeSet& set, const Vector3d& point) {
  Eigen::MatrixXd R = Eigen::MatrixXd::Zero(set.dofs(), 6);
  for (size_t i = 0; i < set.nodes.size(); ++i) {
    const Vector3d rho = mesh.nodes[set.nodes[i]] - point;
    R.block<3, 3>(6 * i, 0).setIdentity();
    R.block<3, 3>(6 * i, 3) = -skew(rho);  // theta x rho = -rho~ theta
    R.block<3, 3>(6 * i + 3, 3).setIdentity();
  }
  return R;
}

std::vector<double> element_axial_forces(const Mesh& mesh, const NodeSet& set, const Eigen::VectorXd& d,
                                         const Vector3d& g) {
  std::vector<double> N(set.elements.size(), 0.0);
  for (size_t k = 0; k < set.elements.size(); ++k) {
    const Element& e = mesh.elements[set.elements[k]];
    const ElementMatrices fr = element_frame(mesh, e);
    const Matrix3d& R = fr.axes;
    const Matrix12d& T = fr.T;
    Vector12d dg;
    dg << d.segment<6>(6 * set.local_of[e.a]), d.segment<6>(6 * set.local_of[e.b]);
    // Equivalent nodal load of the element's own weight, in local axes.
    Vector12d rigid_acc = Vector12d::Zero();
    rigid_acc.segment<3>(0) = R * g;
    rigid_acc.segment<3>(6) = R * g;
    const Vector12d f_self = element_local_mass(mesh, e, fr) * rigid_acc;
    const Vector12d end_forces = element_local_stiffness(mesh, e, fr) * (T * dg) - f_self;
    N[k] = 0.5 * (end_forces(6) - end_forces(0));
  }
  return N;
}

}  // namespace scole
