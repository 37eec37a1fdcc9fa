#pragma once
// Minimum-time single-axis rest-to-rest maneuver of the rigid body (paper Sec. IX.D, Fig. 11):
// I theta'' = F, with the first-order actuator of Eq. 19, dF/dt = a F + b F_c, |F_c| <= U.
// The eigenvalues (0, 0, a) are real, so the optimal command is bang-bang with at most two
// switches: +U on [0,t1), -U on [t1,t2), +U on [t2,tf] (mirrored for a negative angle).
#include <vector>

#include "engine/common/geometry.hpp"

namespace scole {

// How the paper's M_max bounds the command (the paper does not say; static gain is -b/a).
enum class MomentBound {
  SteadyOutput,  // U = M_max |a/b|: the actuator's steady output is M_max (default)
  Command,       // U = M_max: the command itself is bounded (steady output M_max |b/a|)
};

struct MinTimeManeuverSpec {
  double angle_rad = deg2rad(20);  // theta_f, |theta_f| <= 2 pi (the paper's 20-deg roll)
  double inertia = 0;     // slug ft^2 about the rotation axis
  double moment_max = 5;  // ft lb (paper M_max)
  double a = -10, b = 1;  // Eq. 19 (paper values)
  bool instantaneous_actuator = false;  // a -> -inf limit: F = (-b/a) F_c, alpha jumps at switches
  MomentBound bound = MomentBound::SteadyOutput;
  double sample_dt = 0;   // s; > 0: zero-order-held command switching on multiples of sample_dt
};

struct ManeuverSample {
  double t, theta, omega, alpha, moment, command;  // s, rad, rad/s, rad/s^2, ft lb, ft lb
};

class MinTimeManeuver {
 public:
  // Validates (InputError naming the field), then solves (NumericalError if Newton fails).
  explicit MinTimeManeuver(const MinTimeManeuverSpec& spec);

  // End of the command (the rounded one for sample_dt > 0); the command is 0 afterwards.
  double final_time() const { return seg_[3].t; }
  // t1, t2: where the command changes sign (instantaneous actuator: t1 = tf/2, t2 = tf).
  const std::vector<double>& switch_times() const { return switches_; }
  double command_level() const { return u_; }                  // U
  double output_bound() const;  // |F| <= U |b/a|, the steady output of a held command
  // 2 sqrt(|theta_f| I / output_bound()): the ideal rigid bang-bang time (= the instantaneous
  // actuator's time). Under MomentBound::SteadyOutput this is 2 sqrt(|theta_f| I / M_max).
  double rigid_bang_bang_time() const;

  // Exact (closed-form) state at t >= 0; for t > tf the response to a zero command, i.e. the
  // held end state when continuous, the actual drift of the ZOH schedule when discrete.
  ManeuverSample at(double t) const;
  std::vector<ManeuverSample> sample(int n) const;  // n >= 2 evenly spaced over [0, tf]

  // State at final_time() minus the target: ~1e-12 continuous, the rounding error if discrete.
  struct TerminalError { double angle, rate, moment; };
  TerminalError terminal_error() const;

 private:
  MinTimeManeuverSpec spec_;
  double u_ = 0;              // U
  ManeuverSample seg_[4] = {};  // state and command from the segment starts 0, t1, t2, tf on
  std::vector<double> switches_;
};

}  // namespace scole
