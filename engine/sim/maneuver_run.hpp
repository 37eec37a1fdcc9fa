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

  // The terms whose powers add up to dE/dt, E = sum (u'^2 + lambda u^2) / 2, and their values at (t, y).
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
};

}  // namespace scole
