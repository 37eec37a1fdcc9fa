#pragma once
// Assembly of beam elements into sparse matrices over a subset of mesh nodes.
// DOF ordering: 6 per node (ux uy uz rx ry rz) in the order of NodeSet::nodes.
#include <Eigen/Sparse>
#include <vector>

#include "engine/fem/mesh.hpp"

namespace scole {

using SparseMatrix = Eigen::SparseMatrix<double>;

struct NodeSet {
  std::vector<int> nodes;     // mesh node indices
  std::vector<int> local_of;  // mesh node -> local index, -1 if absent
  std::vector<int> elements;  // mesh elements with both ends in the set
  int dofs() const { return 6 * static_cast<int>(nodes.size()); }
};

NodeSet make_node_set(const Mesh& mesh, const std::vector<int>& nodes);

// A(rows, cols) as a new sparse matrix.
SparseMatrix submatrix(const SparseMatrix& A, const std::vector<int>& rows, const std::vector<int>& cols);

SparseMatrix assemble_stiffness(const Mesh& mesh, const NodeSet& set);
// Consistent element mass plus lumped nodal masses. `with_element_mass(e)` lets a
// case drop a member group's mass (the massless cable).
SparseMatrix assemble_mass(const Mesh& mesh, const NodeSet& set, bool include_element_mass = true);
// Geometric stiffness for the element axial forces `axial` (indexed like set.elements).
SparseMatrix assemble_geometric(const Mesh& mesh, const NodeSet& set, const std::vector<double>& axial);

// Rigid-body field of the set about `point`: columns are 3 translations and 3 rotations,
// so that d = R * [u; theta] is the rigid displacement with rotation theta about `point`.
Eigen::MatrixXd rigid_field(const Mesh& mesh, const NodeSet& set, const Vector3d& point);

// Axial force (tension positive) at each element's midpoint for displacements d of the set
// under the uniform acceleration field g acting on the element masses.
std::vector<double> element_axial_forces(const Mesh& mesh, const NodeSet& set, const Eigen::VectorXd& d,
                                         const Vector3d& g);

}  // namespace scole
