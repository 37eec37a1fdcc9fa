#pragma once
// One maneuver run on a const plant (Pinocchio's Model/Data split): the plant is the
// QuasimodalModel (modes, gravity-stiffness table, rotating-frame pieces; built once, shared);
// the run holds what one spec adds (the planned rigid maneuver, the contributions: maneuver
// moment, gravity correction, shape control, the feedback law) and a workspace of preallocated
// buffers, so that the right-hand side never allocates (tests/engine/alloc/).
//
// The right-hand side, in the paper's terms (Eq. 14 with the actuators of Eq. 19):
//   u'' = f + X^T F_g + B_d F + [contributions' forces + X_beta^T M] - Lambda u
//         - Gbar(w) u' - Kbar(theta, w, w') u - K_follower(M) u
//   f'  = a f + b f_c,   F' = a F + b F_c     (commands from shape control and the law)
// with M the sum of the contributions' moments on the shuttle. The order of the sums is the one
// the recorded results were computed with (tests/api/golden): keep it.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "engine/sim/maneuver_contribution.hpp"
#include "engine/sim/maneuver_simulation.hpp"

namespace scole {

// Every buffer of the right-hand side, sized once.
struct ManeuverWorkspace {
  Eigen::VectorXd gravity_change, gravity_load;  // k
  Eigen::VectorXd force, load, acceleration, scratch;  // k
  Eigen::VectorXd modal_command, discrete_command, control_force;  // k, n_discrete, k
  Vector3d shuttle_moment = Vector3d::Zero();
  Eigen::MatrixXd gyroscopic, stiffness, follower;  // k x k
  // What gravity_change, gravity_load, gyroscopic and stiffness were built for (theta, w, w'),
  // and follower for (the shuttle moment): rebuilt only when these change.
  std::array<double, 7> attitude{};
  bool attitude_valid = false;
  Vector3d follower_moment = Vector3d::Zero();
  bool follower_valid = false;
  // The row sums of G v, K u and F u (gemv_sums) and the v and u they were computed for: kept
  // while the matrix and the vector keep their bits (CVODE's difference-quotient Jacobian moves
  // one state component per evaluation), so an evaluation recomputes only what changed.
  Eigen::VectorXd gv_sums, ku_sums, fu_sums, gv_v, ku_u, fu_u;
  bool gv_valid = false, ku_valid = false, fu_valid = false;
  // For powers(): one contribution's load at a time; and one commander's modal command.
  Eigen::VectorXd term_force, share_command;
  ManeuverWorkspace(int modes, int discrete);
};

class ManeuverRun {
 public:
  // Validates the spec (InputError naming the field) and builds the contributions.
  ManeuverRun(const QuasimodalModel& plant, const ManeuverSimulationSpec& spec);
  ManeuverRun(const ManeuverRun&) = delete;
  ManeuverRun& operator=(const ManeuverRun&) = delete;

  const QuasimodalModel& plant() const { return plant_; }
  const ManeuverSimulationSpec& spec() const { return spec_; }
  const MinTimeManeuver& plan() const { return plan_; }
  const ManeuverStateLayout& layout() const { return layout_; }
  const std::vector<std::unique_ptr<ManeuverContribution>>& contributions() const { return contributions_; }

  Eigen::VectorXd initial_state() const;  // the premaneuver static equilibrium, actuators at rest
  std::vector<double> break_times() const;  // sorted restart times in (0, duration)

  // y' = f(t, y); ydot already sized. Allocation-free.
  void rhs(double t, const Eigen::VectorXd& y, Eigen::VectorXd& ydot);

  // The output sample i at time t (history sized by the caller).
  void record_sample(int i, double t, const Eigen::VectorXd& y, ManeuverHistory& h);
  void finish(ManeuverHistory& h) const;

  // The moving quasi-static equilibrium at t, the reference of the vibration energy: the static
  // solution of the quasimodal equations at the current attitude, at rest (w = w' = 0),
  //   [Lambda + Kbar_g(theta) + K_follower(M_s)] u_qs = X^T F_g(theta) + f_ol(t) + X_beta^T M_s
  // with the shuttle held at its actual attitude (X_beta u_qs = X_beta u: theta(t) plus the
  // rigid-body perturbation beta of the state (u, v); the hold's moment a Lagrange multiplier),
  // so that the rigid-body error is not counted as vibration; M_s the contributions' moments at
  // rest (the gravity correction) and f_ol the modal actuators' output of the open-loop commands
  // (shape control) as Eq. 19 realizes it (from rest at t = 0). At t = 0 (premaneuver static
  // equilibrium) u_qs = u, so the energy is zero before the maneuver. `v_ref`: du_qs/dt through
  // the attitude (theta' and beta' = X_beta v; f_ol's build-up is a load step, not quasi-static
  // motion). Outside the right-hand side: called in increasing t (record_sample), it integrates
  // f_ol between calls.
  void reference(double t, const Eigen::VectorXd& u, const Eigen::VectorXd& v, Eigen::VectorXd& u_ref, Eigen::VectorXd& v_ref);
  // How many KKT matrices reference() has factorised, and (tests) factorising every sample's
  // afresh, as before the reuse.
  int reference_factorisations() const { return ref_factorisations_; }
  void reuse_reference_factorisation(bool reuse) { ref_cod_reuse_ = reuse; }

  // The terms whose powers add up to dE/dt, E = sum (u'^2 + lambda u^2) / 2 (the energy from the
  // undeformed structure), and their values at (t, y).
  std::vector<std::string> power_terms() const;
  void powers(double t, const Eigen::VectorXd& y, Eigen::Ref<Eigen::VectorXd> out);

 private:
  ManeuverPoint point(double t, const Eigen::VectorXd& y) const;
  // Fills the workspace from (t, y) up to u'' (no commands).
  void evaluate_loads(const ManeuverPoint& p);

  const QuasimodalModel& plant_;
  ManeuverSimulationSpec spec_;
  MinTimeManeuver plan_;
  std::vector<std::unique_ptr<ManeuverContribution>> contributions_;
  const DiscreteActuators* discrete_ = nullptr;  // owned by a contribution
  std::vector<int> modal_commanders_;            // contributions commanding the modal actuators
  int shares_ = 0;                               // of them, those with a share block (all but the last)
  Eigen::MatrixXd moment_input_;                 // X_beta^T, k x 3
  ManeuverStateLayout layout_;
  ManeuverWorkspace ws_;

  // Discrete realization (ManeuverSimulationSpec::realization): the projection P = B B^+ (k x k)
  // applied to the modal commands and, as the sensors' modal estimate, to what the laws see.
  bool discrete_realization_ = false;
  int actuator_rank_ = 0;
  Eigen::MatrixXd projection_;
  Eigen::VectorXd estimated_y_, estimated_acceleration_;
  // The quasi-static reference (reference()): its open-loop actuator output and buffers.
  void open_loop_command(double t, Eigen::VectorXd& c);
  void static_problem(double t, const Eigen::VectorXd& f_ol, Eigen::VectorXd& rhs, Eigen::MatrixXd& A);
  double ol_t_ = 0;                    // f_ol_ holds the output at this time
  Eigen::VectorXd f_ol_, ol_c0_, ol_c1_, ref_gravity_change_, ref_gravity_load_, ref_rhs_, ref_rhs2_, ref_u_, ref_v_, ref_y_;
  Eigen::MatrixXd ref_A_, ref_A2_, ref_kkt_;
  // The last factorised KKT matrix and its decomposition: a sample whose matrix has the same
  // bits (after the maneuver the attitude and the moments stay) reuses it, the same numbers.
  Eigen::MatrixXd ref_kkt_factored_;
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> ref_cod_;
  bool ref_cod_valid_ = false, ref_cod_reuse_ = true;
  int ref_factorisations_ = 0;

};

}  // namespace scole
