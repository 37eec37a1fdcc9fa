#pragma once
// 3D Euler-Bernoulli beam element, 2 nodes x 6 DOF (ux uy uz rx ry rz).
// Hermite cubic bending, linear axial and torsion, consistent mass with torsional
// inertia, and the geometric (stress) stiffness of an axial preload.
#include <Eigen/Dense>

#include "engine/common/geometry.hpp"

namespace scole {

using Matrix12d = Eigen::Matrix<double, 12, 12>;
using Vector12d = Eigen::Matrix<double, 12, 1>;

struct BeamSection {
  double EI = 0;               // bending stiffness, both planes (round tubes), lb ft^2
  double GJ = 0;               // torsional stiffness, lb ft^2
  double EA = 0;               // axial stiffness, lb
  double mass_per_length = 0;  // slug/ft
  double Ixx_over_m = 0;       // polar mass radius squared (torsional inertia per mass), ft^2
  // Unequal bending stiffnesses: about the local y axis (bending in the local x-z plane) and
  // about the local z axis (bending in the x-y plane), lb ft^2; 0 means EI.
  double EI_y = 0, EI_z = 0;
  // Rotary (Rayleigh) inertia of the section per length about local y and z, slug ft
  // (= mass_per_length * I_y/A); 0 is the Euler-Bernoulli beam (the lab model).
  double rotary_y = 0, rotary_z = 0;
  double ei_y() const { return EI_y > 0 ? EI_y : EI; }
  double ei_z() const { return EI_z > 0 ? EI_z : EI; }
};

// Moment releases (hinges) of an element end: bit d set = local DOF d (3 rx, 4 ry, 5 rz)
// carries no moment to the node (statically condensed out of the element).
using ReleaseMask = unsigned;
inline constexpr ReleaseMask release_bit(int local_dof) { return 1u << local_dof; }

// Element matrices in local axes (x along the element from node a to node b).
Matrix12d beam_local_stiffness(const BeamSection& s, double length);
Matrix12d beam_local_mass(const BeamSection& s, double length);
// Geometric stiffness for an axial force N (tension positive), including the
// torsional (Wagner) term N * r_p^2 / L with r_p^2 = Ixx/m.
Matrix12d beam_local_geometric(const BeamSection& s, double length, double axial_force);

// Direction cosines: rows are the local x, y, z axes in global coordinates. Local x runs from a
// to b; local y is `y_hint` made normal to x when y_hint is given (non-zero, not along x), else
// z_ref x (local x) with z_ref the global z axis, or global x for a (nearly) vertical element
// (|x . z| > 0.9).
Matrix3d beam_local_axes(const Vector3d& a, const Vector3d& b, const Vector3d& y_hint = Vector3d::Zero());

// Static condensation of released end DOFs (releases_a on node a's local DOFs 0..5, releases_b
// on node b's): the 12x12 map T with d_element = T d_nodes, whose released rows follow from
// K_rr d_r = -K_rc d_c and whose released columns are zero. K_c = T^T K T, and the same T
// condenses the mass and the geometric stiffness (the element's own static shape functions).
// Identity without releases.
Matrix12d release_map(const Matrix12d& K_local, ReleaseMask releases_a, ReleaseMask releases_b);
// 12x12 transformation T with u_local = T u_global.
Matrix12d beam_transformation(const Matrix3d& local_axes);

}  // namespace scole
