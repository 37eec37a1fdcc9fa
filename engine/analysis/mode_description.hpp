#pragma once
// Words for a mode, from where its energy and motion are (not from its number).
#include <string>

#include "engine/analysis/floating_system.hpp"
#include "engine/analysis/modal_analysis.hpp"

namespace scole {

// Any structure. A rigid-body mode (eigenvalue 0): "rigid-body translation along x" / "... along
// (0.6, 0.8, 0)" or "rigid-body rotation about z through (x, y, z)" (axes of the structure's
// frame, ft). An elastic mode: the member group holding most of the elastic strain energy and
// its dominant deformation, e.g. "group 'boom' (92 % of strain energy): bending in the members'
// local x-y plane (motion along local y)", "... torsion", "... axial"; a mode whose stiffness is
// mostly the gravity preload (a pendulum or string) says so.
std::string describe_mode(const FloatingSystem& system, const LinearSystem& lin, const Eigen::VectorXd& x,
                          double eigenvalue, const std::vector<NodalVector>& shape);

// Per element of a mesh, what the strain-energy split of describe_lab_mode needs (local axes
// transformation, local elastic stiffness, torsional stiffness, member group), built once so the
// modes of one analysis share it; the same numbers as building them per mode.
class ElementEnergyTable {
 public:
  explicit ElementEnergyTable(const Mesh& mesh);
  struct Entry {
    int a = 0, b = 0, group = 0;
    Matrix12d T, K;
    double torsion_stiffness = 0;  // GJ / L
  };
  std::vector<Entry> elements;
  std::vector<std::string> groups;  // by first appearance
};

// The laboratory SCOLE's wording (Table 4: "yaw rigid-body", "pendulum", "appendage bending,
// x_O z_O plane", "cable axial", ...). `table`: the mesh's ElementEnergyTable when the caller
// describes several modes (built here otherwise).
std::string describe_lab_mode(const FloatingSystem& system, const LinearSystem& lin, const Eigen::VectorXd& x,
                              double eigenvalue, const std::vector<NodalVector>& shape,
                              const ElementEnergyTable* table = nullptr);

// Rigid mass properties of the mesh (element consistent masses and lumped masses), structure axes.
struct MassProperties {
  double mass = 0;
  Vector3d center = Vector3d::Zero();
  Matrix3d inertia = Matrix3d::Zero();  // about the centre, slug ft^2
};
MassProperties mesh_mass_properties(const Mesh& mesh);

// Rigid motion (translation t of the point `about`, rotation theta) that best fits a nodal shape
// (least squares over every node on a member; exact for a rigid shape).
struct RigidFit {
  Vector3d translation = Vector3d::Zero(), rotation = Vector3d::Zero();
};
RigidFit fit_rigid_motion(const Mesh& mesh, const std::vector<NodalVector>& shape, const Vector3d& about);

// Structures without a rigid body: puts each cluster of equal eigenvalues into a canonical,
// reproducible basis (columns of `vectors`, still M-orthonormal). The rigid-body cluster
// (eigenvalue 0) becomes translations along x, y, z, then rotations about the principal axes of
// inertia, as far as the cluster spans them; a degenerate elastic cluster (e.g. the two bending
// planes of a round member) is rotated so its modes move along distinct structure axes.
// Eigenvalues within `rigid_threshold` of 0 must already be exactly 0.
void canonical_cluster_basis(const FloatingSystem& system, const StaticState& st, const Eigen::VectorXd& eigenvalues,
                             double rigid_threshold, Eigen::MatrixXd& vectors);

}  // namespace scole
