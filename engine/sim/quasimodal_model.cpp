#include "engine/sim/quasimodal_model.hpp"

#include <algorithm>
#include <cmath>

#include "engine/common/errors.hpp"
#include "engine/common/geometry.hpp"
#include "engine/common/parallel_for.hpp"
#include "engine/sim/wide_loops.hpp"

namespace scole {

namespace {

// Omega-hat of a 3x3 A on appendage-set vectors: A applied to each node's translation and
// rotation block (exact for the translations; the beams' rotary inertia is negligible).
Eigen::MatrixXd per_node(const Matrix3d& A, const Eigen::MatrixXd& Y) {
  Eigen::MatrixXd out(Y.rows(), Y.cols());
  for (int i = 0; i + 3 <= Y.rows(); i += 3) out.middleRows(i, 3) = A * Y.middleRows(i, 3);
  return out;
}

// The shuttle as a rigid body about B: int p~ A p dm from its second moment Pi = int p p^T dm
// (p relative to B), so no mass points are needed.
Vector3d rigid_tilde_A_p(const Matrix3d& Pi, const Matrix3d& A) {
  Vector3d s = Vector3d::Zero();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) s += Pi(i, j) * skew(Vector3d::Unit(i)) * A.col(j);
  return s;
}

Vector3d translation_sum(const Eigen::VectorXd& v) {
  Vector3d s = Vector3d::Zero();
  for (int i = 0; i + 6 <= v.size(); i += 6) s += v.segment<3>(i);
  return s;
}

}  // namespace

Matrix3d rigid_body_rotation_matrix(const Matrix3d& Pi, const Matrix3d& A) {
  Matrix3d s = Matrix3d::Zero();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) s -= Pi(i, j) * skew(Vector3d::Unit(i)) * A * skew(Vector3d::Unit(j));
  return s;
}

Matrix3d rigid_rotation_geometric_stiffness(const Matrix3d& Pi, const Matrix3d& A) {
  return 0.5 * (A * Pi + Pi * A.transpose()) - (A * Pi).trace() * Matrix3d::Identity();
}

QuasimodalModel::QuasimodalModel(const FloatingSystem& fs, const QuasimodalSetup& setup, const ProgressFn& progress)
    : fs_(fs), axis_(setup.axis.normalized()) {
  if (!fs.has_body()) throw InputError("", "the maneuver needs the shuttle (a rigid body)");
  if (!(setup.axis.norm() > 0)) throw InputError("axis", "the maneuver axis must be a nonzero vector");
  report_progress(progress, 0.0, "premaneuver modes");
  const ModalResult mr = modal_analysis(fs, setup.modal);
  eq_ = mr.static_state;
  X_ = mr.vectors;
  lambda_ = mr.eigenvalues;
  const LinearSystem lin0 = fs.linearize(eq_);
  const int k = size(), off_rot = lin0.offset_rotation();
  rotation_offset_ = off_rot;
  Xbeta_ = X_.middleRows(off_rot, 3);
  I_B_ = Matrix3d(lin0.M.toDense().block(off_rot, off_rot, 3, 3));
  u_static_ = X_.transpose() * (lin0.M * fs.static_coordinates(eq_));

  // The shuttle about B, and the appendage's consistent mass and nodal positions.
  const RigidBody& body = *fs.structure().body;
  const Vector3d c = body.mass_center - fs.joint();
  const Matrix3d Jc = body.inertia_about_center;
  const Matrix3d Pi_shuttle = body.mass * c * c.transpose() + 0.5 * Jc.trace() * Matrix3d::Identity() - Jc;
  const SparseMatrix& MA = fs.appendage_mass();
  const Eigen::VectorXd rho = fs.appendage_positions();
  const Eigen::MatrixXd YA = fs.appendage_motion(eq_, X_, false);  // d_A relative to the moving frame
  const Eigen::MatrixXd MAYA = MA * YA;
  S_ = body.mass * c + translation_sum(MA * rho);

  // Rigid-body integrals int T^T A T dm with T = -p~ (beta -> displacement) and the loads -int T^T A p dm.
  auto body_matrix = [&](const Matrix3d& A) -> Eigen::MatrixXd { return Xbeta_.transpose() * rigid_body_rotation_matrix(Pi_shuttle, A) * Xbeta_; };
  auto body_load = [&](const Matrix3d& A) -> Eigen::VectorXd { return -Xbeta_.transpose() * rigid_tilde_A_p(Pi_shuttle, A); };
  // Geometric stiffness of the inertial load -A p through the rotation's second-order kinematics
  // (d^2 r / d beta^2 and d^2 r / d beta dq): beta-beta from the whole floating part's second
  // moment, beta-q from the appendage's elastic displacement fields.
  const Matrix3d Pi_all = 0.5 * I_B_.trace() * Matrix3d::Identity() - I_B_;
  Eigen::MatrixXd Xq = X_;
  Xq.middleRows(off_rot, 3).setZero();
  const Eigen::MatrixXd YQ = fs.appendage_motion(eq_, Xq, false);  // elastic part only
  auto geometric = [&](const Matrix3d& A) -> Eigen::MatrixXd {
    Eigen::MatrixXd C(3, k);  // row i: int (e_i~ Phi)^T A p dm for each mode
    for (int i = 0; i < 3; ++i) C.row(i) = -(YQ.transpose() * (MA * per_node(skew(Vector3d::Unit(i)) * A, rho))).transpose();
    const Eigen::MatrixXd cross = Xbeta_.transpose() * C;
    return Xbeta_.transpose() * rigid_rotation_geometric_stiffness(Pi_all, A) * Xbeta_ + cross + cross.transpose();
  };
  for (int i = 0; i < 3; ++i) {
    const Matrix3d Ei = skew(Vector3d::Unit(i));
    Kgeo_euler_[i] = geometric(Ei);
    follower_[i] = Xbeta_.transpose() * (0.5 * Ei) * Xbeta_;
    for (int j = 0; j < 3; ++j) Kgeo_centrifugal_[3 * i + j] = geometric(Ei * skew(Vector3d::Unit(j)));
    const Eigen::MatrixXd OYA = per_node(Ei, YA);
    // Coriolis, Eq. 9d: M Omega + Omega M (skew-symmetric).
    G_[i] = YA.transpose() * (MA * OYA) - OYA.transpose() * MAYA + body_matrix(2 * Ei);
    K_euler_[i] = YA.transpose() * (MA * OYA) + body_matrix(Ei);                       // Eq. 9f, w0-dot terms
    Q_euler_[i] = -YA.transpose() * (MA * per_node(Ei, rho)) + body_load(Ei);          // Eq. 11, tangential
    for (int j = 0; j < 3; ++j) {
      const Matrix3d Ej = skew(Vector3d::Unit(j));
      const Eigen::MatrixXd OjYA = per_node(Ej, YA);
      K_centrifugal_[3 * i + j] = -OYA.transpose() * (MA * OjYA) + body_matrix(Ei * Ej);  // Eq. 9e, w0^2 terms
      Q_centrifugal_[3 * i + j] = -YA.transpose() * per_node(Ei, MA * per_node(Ej, rho)) + body_load(Ei * Ej);
    }
  }
  for (int i = 0; i < 3; ++i) K_euler_total_[i] = K_euler_[i] + Kgeo_euler_[i];
  for (int i = 0; i < 9; ++i) K_centrifugal_total_[i] = K_centrifugal_[i] + Kgeo_centrifugal_[i];
  gravity_body0_ = gravity_body(0.0);

  // Gravity: modal force per unit body-axes gravity, f = X^T F_g = gravity_force_ * (C0 g).
  gravity_force_.resize(k, 3);
  for (int d = 0; d < 3; ++d) {
    Eigen::VectorXd unit = Eigen::VectorXd::Zero(rho.size());
    for (int i = d; i < unit.size(); i += 6) unit(i) = 1.0;
    gravity_force_.col(d) = YA.transpose() * (MA * unit) + Xbeta_.transpose() * (skew(body.mass * c) * Vector3d::Unit(d));
  }

  // Outputs: the shuttle's share of the distributed force M X f (its rigid mass about B applied
  // to the field X f), and the hub's rotation.
  const Matrix3d JB = Jc + body.mass * (c.squaredNorm() * Matrix3d::Identity() - c * c.transpose());
  shuttle_moment_ = body.mass * skew(c) * fs.joint_translation(eq_, X_) + JB * Xbeta_;
  int out_node = setup.output_node;
  if (out_node < 0)
    if (const auto hub = fs.structure().node_tags.find("hub"); hub != fs.structure().node_tags.end()) out_node = hub->second;
  if (out_node >= static_cast<int>(fs.appendage_set().local_of.size())) throw InputError("output_node", "node index out of range");
  hub_rotation_ = Eigen::MatrixXd::Zero(3, k);
  if (out_node >= 0 && fs.appendage_set().local_of[out_node] >= 0)
    hub_rotation_ = fs.appendage_motion(eq_, X_).middleRows(6 * fs.appendage_set().local_of[out_node] + 3, 3);
  else if (setup.output_node >= 0)
    throw InputError("output_node", "not a node of the structure carried by the rigid body");

  // Gravity stiffness vs angle (Eqs. 9e-9f: the C0 g terms and the geometric stiffness).
  const double from = std::min(setup.theta_from, 0.0), to = std::max(setup.theta_to, 0.0);
  if (!(setup.table_step > 0) || !std::isfinite(from) || !std::isfinite(to)) throw InputError("angle_deg", "the gravity-stiffness table needs a finite angle range and a positive step");
  table_step_ = setup.table_step;
  table_from_ = from;
  const int n = std::max(2, static_cast<int>(std::ceil((to - from) / table_step_ - 1e-9)) + 1);
  // One held static solve and linearisation per angle, each independent of the others (const
  // FloatingSystem, read-only modes), so they run on several threads; every angle is computed
  // exactly as on one thread and stored at its index: the table does not depend on the threads.
  // Angle 0 (the reference K0) is solved once, also where the table passes through it.
  std::vector<double> angles{0.0};
  std::vector<int> table_angle(n);
  for (int i = 0; i < n; ++i) {
    const double theta = table_from_ + i * table_step_;
    const bool is_zero = theta == 0.0 && !std::signbit(theta);
    table_angle[i] = is_zero ? 0 : static_cast<int>(angles.size());
    if (!is_zero) angles.push_back(theta);
  }
  std::vector<Eigen::MatrixXd> stiffness(angles.size());
  parallel_for(static_cast<int>(angles.size()), setup.threads, [&](int j) {
    // X^T (K X), K X as linearize's K times X (FloatingSystem::stiffness_times: the same bits).
    stiffness[j] = Eigen::MatrixXd(X_.transpose() * fs.stiffness_times(fs.solve_held(orientation(angles[j])), X_));
  }, [&](int done) { report_progress(progress, 0.1 + 0.9 * done / static_cast<double>(angles.size()), "gravity stiffness vs angle"); });
  const Eigen::MatrixXd& K0 = stiffness[0];
  gravity_stiffness_.reserve(n);
  for (int i = 0; i < n; ++i) gravity_stiffness_.push_back(stiffness[table_angle[i]] - K0);
}

Eigen::VectorXd QuasimodalModel::frequencies_hz() const {
  Eigen::VectorXd f(size());
  for (int i = 0; i < size(); ++i) f(i) = std::copysign(std::sqrt(std::abs(lambda_(i))), lambda_(i)) / (2 * kPi);
  return f;
}

Matrix3d QuasimodalModel::orientation(double theta) const {
  return eq_.orientation * Eigen::AngleAxisd(theta, axis_).toRotationMatrix();
}

Vector3d QuasimodalModel::gravity_body(double theta) const { return orientation(theta).transpose() * fs_.gravity(); }

Eigen::MatrixXd QuasimodalModel::gyroscopic(const Vector3d& w) const {
  Eigen::MatrixXd G(size(), size());
  gyroscopic(w, G);
  return G;
}

Eigen::MatrixXd QuasimodalModel::follower_moment_stiffness(const Vector3d& M) const {
  Eigen::MatrixXd K(size(), size());
  follower_moment_stiffness(M, K);
  return K;
}

Eigen::MatrixXd QuasimodalModel::stiffness_change(double theta, const Vector3d& w, const Vector3d& wdot, bool inertial_geometric) const {
  Eigen::MatrixXd K(size(), size());
  stiffness_change(theta, w, wdot, inertial_geometric, K);
  return K;
}

Eigen::VectorXd QuasimodalModel::gravity_force_change(double theta) const {
  Eigen::VectorXd f(size());
  gravity_force_change(theta, f);
  return f;
}

Eigen::VectorXd QuasimodalModel::inertial_force(const Vector3d& w, const Vector3d& wdot) const {
  Eigen::VectorXd f(size());
  inertial_force(w, wdot, f);
  return f;
}

// These sums were written as Eigen expressions (G = w(0) * G_[0] + w(1) * G_[1] + w(2) * G_[2],
// K = (1 - f) * T_i + f * T_i+1, then K += c * M per term); combine() computes each element the
// same way in one pass.
void QuasimodalModel::gyroscopic(const Vector3d& w, Eigen::MatrixXd& G) const {
  G.resize(size(), size());
  const double* m[3] = {G_[0].data(), G_[1].data(), G_[2].data()};
  combine(G.data(), G.size(), 3, w.data(), m);
}

void QuasimodalModel::follower_moment_stiffness(const Vector3d& M, Eigen::MatrixXd& K) const {
  K.resize(size(), size());
  const double* m[3] = {follower_[0].data(), follower_[1].data(), follower_[2].data()};
  combine(K.data(), K.size(), 3, M.data(), m);
}

void QuasimodalModel::stiffness_change(double theta, const Vector3d& w, const Vector3d& wdot, bool inertial_geometric,
                                       Eigen::MatrixXd& K) const {
  const double s = std::clamp((theta - table_from_) / table_step_, 0.0, double(gravity_stiffness_.size() - 1));
  const int i = std::min(static_cast<int>(s), static_cast<int>(gravity_stiffness_.size()) - 2);
  const double f = s - i;
  double c[14];
  const double* m[14];
  int n = 0;
  c[n] = 1 - f;
  m[n++] = gravity_stiffness_[i].data();
  c[n] = f;
  m[n++] = gravity_stiffness_[i + 1].data();
  for (int a = 0; a < 3; ++a) {
    if (wdot(a) != 0) {
      c[n] = wdot(a);
      m[n++] = (inertial_geometric ? K_euler_total_[a] : K_euler_[a]).data();
    }
    for (int b = 0; b < 3; ++b)
      if (w(a) * w(b) != 0) {
        c[n] = w(a) * w(b);
        m[n++] = (inertial_geometric ? K_centrifugal_total_[3 * a + b] : K_centrifugal_[3 * a + b]).data();
      }
  }
  K.resize(size(), size());
  combine(K.data(), K.size(), n, c, m);
}

void QuasimodalModel::gravity_force_change(double theta, Eigen::VectorXd& f) const {
  f.noalias() = gravity_force_ * (gravity_body(theta) - gravity_body0_);
}

void QuasimodalModel::inertial_force(const Vector3d& w, const Vector3d& wdot, Eigen::VectorXd& f) const {
  f.setZero();
  for (int a = 0; a < 3; ++a) {
    if (wdot(a) != 0) f += wdot(a) * Q_euler_[a];
    for (int b = 0; b < 3; ++b)
      if (w(a) * w(b) != 0) f += w(a) * w(b) * Q_centrifugal_[3 * a + b];
  }
}

}  // namespace scole
