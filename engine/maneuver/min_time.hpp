#pragma once
// Minimum-time single-axis rest-to-rest maneuver of the rigid body (paper Sec. IX.D, Fig. 11):
// I theta'' = F, with the first-order actuator of Eq. 19, dF/dt = a F + b F_c, |F_c| <= U.
// The eigenvalues (0, 0, a) are real, so the optimal command is bang-bang with at most two
// switches: +U on [0,t1), -U on [t1,t2), +U on [t2,tf] (mirrored for a negative angle).
// Sampled (sample_dt > 0, the paper's digital implementation): the command is held over each
// sample (zero-order hold) through the lag, and the plan is the true sampled-data minimum-time
// solution: the fewest samples N for which commands c_0..c_{N-1}, |c_k| <= U, bring the exact
// discretised state to (theta_f, 0, 0). That is a linear program in c (3 equality rows, N box-
// bounded columns; GLPK), whose vertex holds at most three commands off the bound; those are
// then solved exactly from the three terminal conditions, so the terminal error is round-off.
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
  double sample_dt = 0;   // s; > 0: zero-order-held command, changing only on multiples of sample_dt
};

// Sampled plans: at most this many samples (a finer grid is continuous switching in all but
// name: give sample_dt = 0), and at least this many within the continuous optimum (a coarser
// hold cannot shape a rest-to-rest maneuver through the lag: the three terminal conditions alone
// take three samples).
inline constexpr int kMaxManeuverSamples = 100000;
inline constexpr int kMinManeuverSamples = 4;

struct ManeuverSample {
  double t, theta, omega, alpha, moment, command;  // s, rad, rad/s, rad/s^2, ft lb, ft lb
};

class MinTimeManeuver {
 public:
  // Validates (InputError naming the field), then solves (NumericalError if Newton fails).
  explicit MinTimeManeuver(const MinTimeManeuverSpec& spec);

  // End of the command; the command is 0 afterwards.
  double final_time() const { return seg_.back().t; }
  // Where the command changes: continuous t1, t2 (instantaneous actuator: t1 = tf/2, t2 = tf);
  // sampled, every sample where the held level changes (in (0, tf)).
  const std::vector<double>& switch_times() const { return switches_; }
  // Sampled plans: the number of samples N (final_time = N sample_dt) and the held command of
  // each (ft lb); empty when continuous. The continuous optimum's time is a lower bound.
  int sample_count() const { return static_cast<int>(levels_.size()); }
  const std::vector<double>& command_levels() const { return levels_; }
  double command_level() const { return u_; }                  // U
  double output_bound() const;  // |F| <= U |b/a|, the steady output of a held command
  // 2 sqrt(|theta_f| I / output_bound()): the ideal rigid bang-bang time (= the instantaneous
  // actuator's time). Under MomentBound::SteadyOutput this is 2 sqrt(|theta_f| I / M_max).
  double rigid_bang_bang_time() const;

  // Exact (closed-form) state at t >= 0; for t > tf the response to a zero command, i.e. the
  // held end state when continuous, the actual drift of the ZOH schedule when discrete.
  ManeuverSample at(double t) const;
  std::vector<ManeuverSample> sample(int n) const;  // n >= 2 evenly spaced over [0, tf]

  // State at final_time() minus the target: round-off (~1e-12), continuous or sampled.
  struct TerminalError { double angle, rate, moment; };
  TerminalError terminal_error() const;

 private:
  MinTimeManeuverSpec spec_;
  double u_ = 0;                      // U
  std::vector<ManeuverSample> seg_;   // state and command from each segment's start on; the last: tf, command 0
  std::vector<double> switches_;
  std::vector<double> levels_;        // sampled: the command held over each sample

  // The sampled-data optimum (spec_.sample_dt > 0), given the continuous one's time.
  void solve_sampled(double continuous_time);
};

}  // namespace scole
