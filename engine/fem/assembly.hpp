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

// An element's matrices in global axes (its orientation and end releases applied). The
// release map is computed from the elastic stiffness and condenses all three alike.
struct ElementMatrices {
  Matrix3d axes;        // beam_local_axes with the element's orientation
  Matrix12d T;          // beam_transformation(axes): u_local = T u_global
  Matrix12d release;    // release_map (identity without releases), local axes
};
ElementMatrices element_frame(const Mesh& mesh, const Element& e);
Matrix12d element_local_stiffness(const Mesh& mesh, const Element& e, const ElementMatrices& f);  // released, local
Matrix12d element_local_mass(const Mesh& mesh, const Element& e, const ElementMatrices& f);
Matrix12d element_local_geometric(const Mesh& mesh, const Element& e, const ElementMatrices& f, double axial_force);
Matrix12d element_stiffness(const Mesh& mesh, const Element& e);  // global axes
Matrix12d element_mass(const Mesh& mesh, const Element& e);
Matrix12d element_geometric(const Mesh& mesh, const Element& e, double axial_force);

// Elastic stiffness of the set's elements plus the springs with all their nodes in the set
// (a grounded spring: its node in the set).
SparseMatrix assemble_stiffness(const Mesh& mesh, const NodeSet& set);
// Consistent element mass plus lumped nodal masses (6x6: offset and rotary inertia). `with_element_mass(e)` lets a
// case drop a member group's mass (the massless cable).
SparseMatrix assemble_mass(const Mesh& mesh, const NodeSet& set, bool include_element_mass = true);
// Geometric stiffness for the element axial forces `axial` (indexed like set.elements).
SparseMatrix assemble_geometric(const Mesh& mesh, const NodeSet& set, const std::vector<double>& axial);

// The map d = T x from the independent DOFs x of the set to all its DOFs: the DOFs with
// fixed[i] != 0 removed, and each rigid link's slave DOFs written through its master's
// (u_s = u_m + theta_m x (x_s - x_m), theta_s = theta_m). `independent` receives the set DOF
// of each column. Links must not chain (a slave is no master) and a slave is not supported
// (checked by the api).
SparseMatrix constraint_map(const Mesh& mesh, const NodeSet& set, const std::vector<char>& fixed, std::vector<int>& independent);

// Rigid-body field of the set about `point`: columns are 3 translations and 3 rotations,
// so that d = R * [u; theta] is the rigid displacement with rotation theta about `point`.
Eigen::MatrixXd rigid_field(const Mesh& mesh, const NodeSet& set, const Vector3d& point);

// Axial force (tension positive) at each element's midpoint for displacements d of the set
// under the uniform acceleration field g acting on the element masses.
std::vector<double> element_axial_forces(const Mesh& mesh, const NodeSet& set, const Eigen::VectorXd& d,
                                         const Vector3d& g);

}  // namespace scole
