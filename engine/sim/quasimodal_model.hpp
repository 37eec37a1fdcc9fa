#pragma once
// The quasimodal equations of motion (Eqs. 14-18) of the suspended laboratory structure
// during a single-axis maneuver, in the premaneuver modes X (Eq. 16: X^T M X = I):
//   u'' + Gbar(w) u' + [Lambda + Kbar(theta, w, w')] u = f*(t)
// x = X u is the perturbation from the premaneuver static equilibrium (Eq. 9a coordinates).
// Time-varying terms (Eqs. 9d-9f, 11): with the body frame turned by theta about `axis`,
//  - gravity: the stiffness K(theta) of the linearisation about the held static state at theta
//    (geometric stiffness, S~_B [C0 g~], [C0 g~] Phi-bar), tabulated and interpolated, and the
//    change of the gravity load X^T (F_g(theta) - F_g(0));
//  - rotating frame: Coriolis (gyroscopic), centrifugal and Euler stiffness, and the tangential
//    and centrifugal loads Q0, from the shuttle as a rigid body about B and the appendage's
//    consistent mass; plus the geometric stiffness of the inertial load through the rotation's
//    second-order kinematics, and of the body-fixed maneuver moment (follower): with these the
//    beta block equals Eqs. 9e-9f exactly (test). The joint translation stays in inertial axes
//    (the cable is massless); its coupling with the frame's rotation is small here because
//    |S_B| = 0.29 slug ft about B, and left out (docs/maneuver.md).
//  - `rigid_rotation_geometric_stiffness` is exposed for that test.
// The model is the maneuver's const plant: built once (modes, gravity-stiffness table,
// rotating-frame pieces), immutable afterwards, and shareable between runs and threads. Each
// time-varying term has an allocation-free form writing into a caller's buffer (the run's
// workspace, engine/sim/maneuver_run.hpp) and a returning form for tests and reports.
#include <Eigen/Dense>
#include <array>
#include <vector>

#include "engine/analysis/floating_system.hpp"
#include "engine/analysis/modal_analysis.hpp"
#include "engine/common/progress.hpp"

namespace scole {

struct QuasimodalSetup {
  ModalOptions modal;                        // how the premaneuver modes are found (count: the paper keeps 12)
  Vector3d axis = Vector3d::UnitX();         // maneuver axis, body frame (roll)
  double theta_from = 0, theta_to = 0;       // rad: range of the gravity-stiffness table
  double table_step = 0.5 * 3.14159265358979323846 / 180.0;  // rad
  // The structure node whose rotation is the "hub rotation" output; -1: the node tagged "hub"
  // (the lab's antenna hub), none when there is no such node (the output is then zero).
  int output_node = -1;
  // Threads for the gravity-stiffness table (0: one per core). The table is the same for any count.
  int threads = 0;
};

// For a rigid body of second moment Pi about B rotating by beta (displacement -p~ beta):
// int T^T A T dm = -int p~ A p~ dm. With A = 2 w0~ it is the gyroscopic block, with
// A = w0-dot~ + w0~^2 the stiffness of the inertial field's gradient.
Matrix3d rigid_body_rotation_matrix(const Matrix3d& Pi, const Matrix3d& A);
// Geometric stiffness of the body-force field -A p (per unit mass; A = w0-dot~ + w0~^2) acting
// through a rigid rotation's second-order kinematics, for a body of second moment Pi about B:
// 1/2 (A Pi + Pi A^T) - tr(A Pi) I.
Matrix3d rigid_rotation_geometric_stiffness(const Matrix3d& Pi, const Matrix3d& A);

class QuasimodalModel {
 public:
  // `fs` must outlive the model. Solves the premaneuver equilibrium and modes itself.
  QuasimodalModel(const FloatingSystem& fs, const QuasimodalSetup& setup, const ProgressFn& progress = {});

  int size() const { return static_cast<int>(lambda_.size()); }
  const Eigen::VectorXd& eigenvalues() const { return lambda_; }   // Lambda, (rad/s)^2
  Eigen::VectorXd frequencies_hz() const;
  const Eigen::MatrixXd& modes() const { return X_; }               // x coordinates
  const StaticState& equilibrium() const { return eq_; }
  const FloatingSystem& system() const { return fs_; }
  Matrix3d orientation(double theta) const;  // body -> inertial at the maneuver angle
  Vector3d gravity_body(double theta) const;  // C0 g in body axes
  const Vector3d& axis() const { return axis_; }

  // Rigid-body data for the maneuver (Eq. 7) and the gravity correction.
  const Matrix3d& inertia_about_joint() const { return I_B_; }   // I_B of the floating part
  // The premaneuver static deflection in modal coordinates, X^T M x_ST (x_ST from the undeformed
  // structure): the initial state, since the paper's x includes the static deflection (Eq. 9a).
  const Eigen::VectorXd& static_deflection() const { return u_static_; }
  const Vector3d& first_moment() const { return S_; }           // S_B (Eq. 10f), body axes

  Eigen::MatrixXd gyroscopic(const Vector3d& w) const;                                      // Gbar, Eq. 17
  // Kbar of Eq. 17. `inertial_geometric`: include the geometric stiffness of the inertial load
  // (off when Eq. 12's body-fixed distributed forces cancel that load, and with it this term).
  Eigen::MatrixXd stiffness_change(double theta, const Vector3d& w, const Vector3d& wdot, bool inertial_geometric = true) const;
  // Geometric stiffness of a body-fixed (follower) moment M on the shuttle: X_beta^T (M~ / 2) X_beta.
  Eigen::MatrixXd follower_moment_stiffness(const Vector3d& M) const;
  Eigen::VectorXd gravity_force_change(double theta) const;  // X^T (F_g(theta) - F_g(0)), part of Eq. 18
  Eigen::VectorXd inertial_force(const Vector3d& w, const Vector3d& wdot) const;            // X^T Q0 (Eq. 11)
  // The same, into buffers already sized k x k (matrices) or k (vectors): no allocation.
  void gyroscopic(const Vector3d& w, Eigen::MatrixXd& G) const;
  void stiffness_change(double theta, const Vector3d& w, const Vector3d& wdot, bool inertial_geometric, Eigen::MatrixXd& K) const;
  void follower_moment_stiffness(const Vector3d& M, Eigen::MatrixXd& K) const;
  void gravity_force_change(double theta, Eigen::VectorXd& f) const;
  void inertial_force(const Vector3d& w, const Vector3d& wdot, Eigen::VectorXd& f) const;

  // Modal force of a moment (body axes) applied to the shuttle: X_beta^T M.
  Eigen::MatrixXd moment_input() const { return Xbeta_.transpose(); }  // k x 3
  // Moment on the shuttle of the distributed force M X f that produces modal forces f.
  const Eigen::MatrixXd& shuttle_moment_of_modal_force() const { return shuttle_moment_; }  // 3 x k
  // Rotation of the output node (the antenna hub; QuasimodalSetup::output_node) per modal coordinate, body axes, rad.
  const Eigen::MatrixXd& hub_rotation() const { return hub_rotation_; }  // 3 x k
  // Where the shuttle rotations beta start in x (modes().middleRows(rotation_offset(), 3)
  // maps modal coordinates to the rigid-body rotation from the undeformed structure).
  int rotation_offset() const { return rotation_offset_; }

 private:
  const FloatingSystem& fs_;
  Vector3d axis_;
  int rotation_offset_ = 0;
  Vector3d gravity_body0_ = Vector3d::Zero();  // gravity_body(0)
  StaticState eq_;
  Eigen::MatrixXd X_, Xbeta_;
  Eigen::VectorXd lambda_, u_static_;
  Matrix3d I_B_ = Matrix3d::Zero();
  Vector3d S_ = Vector3d::Zero();
  Eigen::MatrixXd gravity_force_;  // k x 3: modal force per unit body-axes gravity
  Eigen::MatrixXd shuttle_moment_, hub_rotation_;
  // Rotating-frame pieces, per basis vector e_i of w (and pair i, j): Eq. 9d-9f in modal form.
  std::array<Eigen::MatrixXd, 3> G_, K_euler_;
  std::array<Eigen::MatrixXd, 9> K_centrifugal_;
  std::array<Eigen::MatrixXd, 3> Kgeo_euler_, follower_;
  std::array<Eigen::MatrixXd, 9> Kgeo_centrifugal_;
  // K_euler_ + Kgeo_euler_ and K_centrifugal_ + Kgeo_centrifugal_: the inertial stiffness with
  // its geometric part, summed once (Kbar of a shuttle-actuated maneuver).
  std::array<Eigen::MatrixXd, 3> K_euler_total_;
  std::array<Eigen::MatrixXd, 9> K_centrifugal_total_;
  std::array<Eigen::VectorXd, 3> Q_euler_;
  std::array<Eigen::VectorXd, 9> Q_centrifugal_;
  // Gravity stiffness table: Kbar_g at theta_from + i * step.
  double table_from_ = 0, table_step_ = 1;
  std::vector<Eigen::MatrixXd> gravity_stiffness_;
};

}  // namespace scole
