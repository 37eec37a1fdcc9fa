#include "engine/fem/beam_element.hpp"

#include <cmath>

namespace scole {

namespace {
// Local DOF order: node a (0..5), node b (6..11); each ux uy uz rx ry rz.
// Bending in the x-y plane uses (uy, rz); in the x-z plane (uz, -ry).
constexpr int UX = 0, UY = 1, UZ = 2, RX = 3, RY = 4, RZ = 5;

// Adds a 4x4 bending block c * B to K for the plane with (transverse, rotation) DOFs,
// with `sign` = +1 for (uy, rz) and -1 for (uz, ry) (the rotation that tilts +x toward -z).
void add_bending(Matrix12d& K, const Eigen::Matrix4d& B, int trans, int rot, double sign) {
  const int idx[4] = {trans, rot, 6 + trans, 6 + rot};
  const double sgn[4] = {1.0, sign, 1.0, sign};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) K(idx[i], idx[j]) += sgn[i] * sgn[j] * B(i, j);
}

void add_bar(Matrix12d& K, int dof, double c) {
  K(dof, dof) += c;
  K(6 + dof, 6 + dof) += c;
  K(dof, 6 + dof) -= c;
  K(6 + dof, dof) -= c;
}
}  // namespace

Matrix12d beam_local_stiffness(const BeamSection& s, double L) {
  Matrix12d K = Matrix12d::Zero();
  add_bar(K, UX, s.EA / L);
  add_bar(K, RX, s.GJ / L);
  Eigen::Matrix4d B;
  const double L2 = L * L;
  B << 12, 6 * L, -12, 6 * L,  //
      6 * L, 4 * L2, -6 * L, 2 * L2,  //
      -12, -6 * L, 12, -6 * L,  //
      6 * L, 2 * L2, -6 * L, 4 * L2;
  // Bending in the x-y plane (uy, rz) is about local z; in the x-z plane (uz, ry) about local y.
  add_bending(K, B * (s.ei_z() / (L2 * L)), UY, RZ, +1.0);
  add_bending(K, B * (s.ei_y() / (L2 * L)), UZ, RY, -1.0);
  return K;
}

Matrix12d beam_local_mass(const BeamSection& s, double L) {
  Matrix12d M = Matrix12d::Zero();
  const double m = s.mass_per_length * L;
  // Linear shape functions: consistent bar mass [2 1; 1 2] m/6.
  M(UX, UX) = M(6 + UX, 6 + UX) = m / 3.0;
  M(UX, 6 + UX) = M(6 + UX, UX) = m / 6.0;
  const double J = m * s.Ixx_over_m;  // torsional inertia of the element
  M(RX, RX) = M(6 + RX, 6 + RX) = J / 3.0;
  M(RX, 6 + RX) = M(6 + RX, RX) = J / 6.0;
  Eigen::Matrix4d B;
  const double L2 = L * L;
  B << 156, 22 * L, 54, -13 * L,  //
      22 * L, 4 * L2, 13 * L, -3 * L2,  //
      54, 13 * L, 156, -22 * L,  //
      -13 * L, -3 * L2, -22 * L, 4 * L2;
  B *= m / 420.0;
  add_bending(M, B, UY, RZ, +1.0);
  add_bending(M, B, UZ, RY, -1.0);
  if (s.rotary_y > 0 || s.rotary_z > 0) {
    // Rotary inertia of the Hermite beam: rho I / (30 L) [36 3L -36 3L; ...] per plane.
    Eigen::Matrix4d R;
    R << 36, 3 * L, -36, 3 * L,  //
        3 * L, 4 * L2, -3 * L, -L2,  //
        -36, -3 * L, 36, -3 * L,  //
        3 * L, -L2, -3 * L, 4 * L2;
    R /= 30.0 * L;
    if (s.rotary_z > 0) add_bending(M, s.rotary_z * R, UY, RZ, +1.0);
    if (s.rotary_y > 0) add_bending(M, s.rotary_y * R, UZ, RY, -1.0);
  }
  return M;
}

Matrix12d beam_local_geometric(const BeamSection& s, double L, double N) {
  Matrix12d K = Matrix12d::Zero();
  Eigen::Matrix4d B;
  const double L2 = L * L;
  B << 36, 3 * L, -36, 3 * L,  //
      3 * L, 4 * L2, -3 * L, -L2,  //
      -36, -3 * L, 36, -3 * L,  //
      3 * L, -L2, -3 * L, 4 * L2;
  B *= N / (30.0 * L);
  add_bending(K, B, UY, RZ, +1.0);
  add_bending(K, B, UZ, RY, -1.0);
  add_bar(K, RX, N * s.Ixx_over_m / L);
  return K;
}

Matrix3d beam_local_axes(const Vector3d& a, const Vector3d& b, const Vector3d& y_hint) {
  const Vector3d ex = (b - a).normalized();
  if (!y_hint.isZero()) {
    const Vector3d y = y_hint - y_hint.dot(ex) * ex;
    if (y.norm() > 1e-6 * y_hint.norm()) {
      const Vector3d ey = y.normalized();
      Matrix3d R;
      R.row(0) = ex;
      R.row(1) = ey;
      R.row(2) = ex.cross(ey);
      return R;
    }
  }
  // Reference vector: global z unless the element is (nearly) vertical, then global x.
  const Vector3d ref = std::abs(ex.z()) > 0.9 ? Vector3d::UnitX() : Vector3d::UnitZ();
  const Vector3d ey = ref.cross(ex).normalized();
  const Vector3d ez = ex.cross(ey);
  Matrix3d R;
  R.row(0) = ex;
  R.row(1) = ey;
  R.row(2) = ez;
  return R;
}

Matrix12d release_map(const Matrix12d& K, ReleaseMask ra, ReleaseMask rb) {
  Matrix12d T = Matrix12d::Identity();
  if (ra == 0 && rb == 0) return T;
  int r[12], c[12], nr = 0, nc = 0;
  for (int i = 0; i < 12; ++i) {
    const bool released = (i < 6 ? ra : rb) & release_bit(i % 6);
    (released ? r[nr++] : c[nc++]) = i;
  }
  Eigen::MatrixXd Krr(nr, nr), Krc(nr, nc);
  for (int i = 0; i < nr; ++i) {
    for (int j = 0; j < nr; ++j) Krr(i, j) = K(r[i], r[j]);
    for (int j = 0; j < nc; ++j) Krc(i, j) = K(r[i], c[j]);
  }
  const Eigen::MatrixXd X = -Krr.ldlt().solve(Krc);
  T.setZero();
  for (int j = 0; j < nc; ++j) T(c[j], c[j]) = 1.0;
  for (int i = 0; i < nr; ++i)
    for (int j = 0; j < nc; ++j) T(r[i], c[j]) = X(i, j);
  return T;
}

Matrix12d beam_transformation(const Matrix3d& R) {
  Matrix12d T = Matrix12d::Zero();
  for (int k = 0; k < 4; ++k) T.block<3, 3>(3 * k, 3 * k) = R;
  return T;
}

}  // namespace scole
