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
};

// Element matrices in local axes (x along the element from node a to node b).
Matrix12d beam_local_stiffness(const BeamSection& s, double length);
Matrix12d beam_local_mass(const BeamSection& s, double length);
// Geometric stiffness for an axial force N (tension positive), including the
// torsional (Wagner) term N * r_p^2 / L with r_p^2 = Ixx/m.
Matrix12d beam_local_geometric(const BeamSection& s, double length, double axial_force);

// Direction cosines: rows are the local x, y, z axes in global coordinates.
Matrix3d beam_local_axes(const Vector3d& a, const Vector3d& b);
// 12x12 transformation T with u_local = T u_global.
Matrix12d beam_transformation(const Matrix3d& local_axes);

}  // namespace scole
