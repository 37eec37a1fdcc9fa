#pragma once
// One force contribution of a maneuver run, behind one small interface: the maneuver moment,
// the gravity correction, shape control and each feedback law (engine/sim/control_laws/) are
// contributions; the plant's own terms (actuator outputs, gravity load, Lambda, Gbar, Kbar and
// the follower stiffness) are evaluated by the run itself (engine/sim/maneuver_run.hpp).
//
// Per evaluation of the right-hand side the run calls, over its contributions in order:
//   1. add_shuttle_moment  moments on the shuttle (body axes); the run applies their sum through
//                          X_beta^T and its follower stiffness (a body-fixed moment)
//   2. add_modal_force     distributed modal forces on the structure
//   3. add_commands        once u'' is known: commands to the modal actuators (k) and to the
//                          discrete actuators the contribution owns (discrete_actuators())
// A contribution's power is that of its load: v . (force + X_beta^T moment), computed by the
// run from 1-2 (ManeuverRun::powers), so a new contribution needs no energy code of its own.
// Commands act through the actuators, whose outputs are states: their power is the actuators'.
// With several contributions commanding the modal actuators (shape control and a modal law), a
// run recording powers integrates each one's share of the actuator outputs (Eq. 19 is linear),
// so each is reported under its own name.
//
// Contributions are built per run (they may keep preallocated scratch) and must not allocate in
// 1-3: the right-hand side is evaluated thousands of times (tests/engine/alloc/).
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "engine/maneuver/min_time.hpp"
#include "engine/sim/actuators.hpp"
#include "engine/sim/maneuver_state.hpp"

namespace scole {

struct ManeuverHistory;

// Where the right-hand side is evaluated, as every contribution sees it.
struct ManeuverPoint {
  double t = 0;
  ManeuverSample rigid{};                              // the planned rigid motion at t
  Vector3d w = Vector3d::Zero(), wdot = Vector3d::Zero();  // body rate and acceleration of the frame
  const Eigen::VectorXd& y;                            // the state, blocks per `layout`
  const ManeuverStateLayout& layout;
  const Eigen::VectorXd& gravity_change;  // X^T (F_g(theta) - F_g(0))
  const Eigen::VectorXd& gravity_load;    // the whole load: gravity_change + Lambda u_static
  const Eigen::VectorXd& acceleration;    // u''; valid in add_commands only

  auto u() const { return layout.u.of(y); }
  auto v() const { return layout.v.of(y); }
};

// Discrete actuators a contribution commands (Eq. 34): their influence and the moment each
// applies to the shuttle at the joint (torquers there), for the reported shuttle moment.
struct DiscreteActuators {
  ActuatorInfluence influence;
  Eigen::MatrixXd joint_moments;  // 3 x n
};

class ManeuverContribution {
 public:
  virtual ~ManeuverContribution() = default;
  virtual std::string name() const = 0;
  // True when it loads the structure itself (1 or 2), so its power is reported.
  virtual bool applies_load() const { return false; }
  // True when add_commands commands the modal actuators (its power is then their share).
  virtual bool commands_modal_actuators() const { return false; }

  // Times in (0, duration) where its load or command jumps: the integrator restarts there.
  virtual void add_break_times(double /*duration*/, std::vector<double>& /*times*/) const {}
  virtual void add_shuttle_moment(const ManeuverPoint& /*p*/, Vector3d& /*moment*/) {}
  virtual void add_modal_force(const ManeuverPoint& /*p*/, Eigen::VectorXd& /*force*/) {}
  virtual void add_commands(const ManeuverPoint& /*p*/, Eigen::VectorXd& /*modal*/, Eigen::VectorXd& /*discrete*/) {}
  // The open-loop part of its commands (a function of the rigid motion only, not of the state:
  // shape control): the vibration energy's quasi-static reference includes the actuators'
  // realization of it (ManeuverRun::reference). Called outside the right-hand side.
  virtual void add_open_loop_commands(const ManeuverPoint& /*p*/, Eigen::VectorXd& /*modal*/) {}
  // The discrete actuators it commands (their outputs become states), or null.
  virtual const DiscreteActuators* discrete_actuators() const { return nullptr; }

  // Outputs of its own: at each output sample (e.g. natural control's R), and at the end.
  virtual void record(double /*t*/, ManeuverHistory& /*h*/) const {}
  virtual void finish(ManeuverHistory& /*h*/) const {}
};

}  // namespace scole
