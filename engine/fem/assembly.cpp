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

namespace {

template <class ElementMatrixFn>
SparseMatrix assemble(const Mesh& mesh, const NodeSet& set, ElementMatrixFn element_matrix) {
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(set.elements.size() * 144);
  for (size_t k = 0; k < set.elements.size(); ++k) {
    const Element& e = mesh.elements[set.elements[k]];
    const Matrix12d T = beam_transformation(beam_local_axes(mesh.nodes[e.a], mesh.nodes[e.b]));
    const Matrix12d Kg = T.transpose() * element_matrix(k, e, mesh.length(e)) * T;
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
  return assemble(mesh, set, [](size_t, const Element& e, double L) { return beam_local_stiffness(e.section, L); });
}

SparseMatrix assemble_mass(const Mesh& mesh, const NodeSet& set, bool include_element_mass) {
  SparseMatrix M = include_element_mass
                       ? assemble(mesh, set, [](size_t, const Element& e, double L) { return beam_local_mass(e.section, L); })
                       : SparseMatrix(set.dofs(), set.dofs());
  SparseMatrix lumped(set.dofs(), set.dofs());
  std::vector<Eigen::Triplet<double>> t;
  for (size_t i = 0; i < set.nodes.size(); ++i) {
    const double m = mesh.lumped_mass[set.nodes[i]];
    if (m != 0.0)
      for (int d = 0; d < 3; ++d) t.emplace_back(6 * i + d, 6 * i + d, m);
  }
  lumped.setFromTriplets(t.begin(), t.end());
  return M + lumped;
}

SparseMatrix assemble_geometric(const Mesh& mesh, const NodeSet& set, const std::vector<double>& axial) {
  return assemble(mesh, set,
                  [&](size_t k, const Element& e, double L) { return beam_local_geometric(e.section, L, axial[k]); });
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
    const double L = mesh.length(e);
    const Matrix3d R = beam_local_axes(mesh.nodes[e.a], mesh.nodes[e.b]);
    const Matrix12d T = beam_transformation(R);
    Vector12d dg;
    dg << d.segment<6>(6 * set.local_of[e.a]), d.segment<6>(6 * set.local_of[e.b]);
    // Equivalent nodal load of the element's own weight, in local axes.
    Vector12d rigid_acc = Vector12d::Zero();
    rigid_acc.segment<3>(0) = R * g;
    rigid_acc.segment<3>(6) = R * g;
    const Vector12d f_self = beam_local_mass(e.section, L) * rigid_acc;
    const Vector12d end_forces = beam_local_stiffness(e.section, L) * (T * dg) - f_self;
    N[k] = 0.5 * (end_forces(6) - end_forces(0));
  }
  return N;
}

}  // namespace scole
