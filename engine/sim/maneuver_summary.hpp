#pragma once
// What a maneuver run amounts to, computed once in the engine (the api only serialises it):
// a Ceres-style summary (how the run ended, why, warnings) with the figures the paper discusses
// (Sec. IX.D, Figs. 12-16): the energy peak and the mode holding it, the rigid-body errors, the
// steady shuttle moment of shape control.
#include <Eigen/Dense>
#include <functional>
#include <string>
#include <vector>

#include "engine/common/geometry.hpp"

namespace scole {

enum class ManeuverTermination {
  Completed,  // integrated to the end
  Failed      // the integrator gave up (message says where); the history stops at the last sample reached
};

// The quasimodal equations are first order in the rigid-body perturbation (Eqs. 8-18): beyond
// this rotation the summary warns.
inline constexpr double kFirstOrderRotationLimitDeg = 10.0;

struct ManeuverSummary {
  ManeuverTermination termination = ManeuverTermination::Failed;
  std::string message;                // why it ended
  std::vector<std::string> warnings;  // the result is usable but to be read with care

  double peak_energy = 0, peak_energy_time = 0;  // ft lb, s
  int dominant_mode = 0;                         // 1-based: the mode holding most energy at the peak
  double final_energy = 0;                       // ft lb
  // Rigid-body rotation of the shuttle frame (beta) from the undeformed structure, body axes, rad.
  Vector3d rotation_error_at_end = Vector3d::Zero(), rotation_error_at_maneuver_end = Vector3d::Zero();
  double max_rigid_rotation = 0;        // rad, |beta| over the run
  double hub_rotation_x_at_end = 0;     // rad
  double steady_shuttle_moment_x = 0;   // ft lb: mean over the last second (Fig. 14b)

  bool completed() const { return termination == ManeuverTermination::Completed; }
  std::string brief_report() const;  // one line: termination, message, warning count
};

// Mean of x(i) over the samples with from <= t[i] <= to (1e-9 s slack): a steady value free of
// the residual vibration. NaN when no sample lies in the window.
double window_mean(const std::vector<double>& t, const std::function<double(std::size_t)>& x, double from, double to);

}  // namespace scole
