#pragma once
// Small vector/rotation helpers used across the engine.
#include <Eigen/Dense>

namespace scole {

using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;

// Matrix of the cross product: skew(a) * b == a.cross(b)  (the paper's tilde).
inline Matrix3d skew(const Vector3d& a) {
  Matrix3d s;
  s << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return s;
}

// Rotation matrix of a rotation vector (axis * angle), by Rodrigues' formula.
inline Matrix3d rotation_from_vector(const Vector3d& v) {
  const double angle = v.norm();
  if (angle < 1e-300) return Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, v / angle).toRotationMatrix();
}

inline constexpr double kPi = 3.14159265358979323846;
inline double deg2rad(double d) { return d * kPi / 180.0; }
inline double rad2deg(double r) { return r * 180.0 / kPi; }

// Body orientation after a roll about x_O then a pitch about the rolled y_O (degrees).
inline Matrix3d roll_pitch_orientation(double roll_deg, double pitch_deg) {
  return (Eigen::AngleAxisd(deg2rad(roll_deg), Vector3d::UnitX()) * Eigen::AngleAxisd(deg2rad(pitch_deg), Vector3d::UnitY()))
      .toRotationMatrix();
}

}  // namespace scole
