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

// Round-off: a summary value below this fraction of its scale is reported as exactly 0 (the
// integrator's tolerances, rtol 1e-8 and atol 1e-10, bound what is resolved; a steady moment of
// 1e-28 ft lb or an energy of 1e-30 ft lb is noise). Energies: relative to the run's energy scale
// (the largest energy measured from the undeformed structure, i.e. the static deflection's plus
// what the maneuver adds; an amplitude ratio of 1e-7); moments: to the largest |shuttle moment|.
inline constexpr double kEnergyRoundOff = 1e-14;
inline constexpr double kMomentRoundOff = 1e-12;
// x, or 0 when |x| <= relative * scale.
double round_off_to_zero(double x, double scale, double relative);

struct ManeuverSummary {
  ManeuverTermination termination = ManeuverTermination::Failed;
  std::string message;                // why it ended
  std::vector<std::string> warnings;  // the result is usable but to be read with care

  // The vibration energy (about the moving quasi-static equilibrium, ManeuverHistory::energy):
  double peak_energy = 0, peak_energy_time = 0;  // ft lb, s
  int dominant_mode = 0;                         // 1-based: the mode holding most energy at the peak
  double final_energy = 0;                       // ft lb (0 below round-off)
  double energy_scale = 0;                       // ft lb: the round-off scale (kEnergyRoundOff)
  double moment_scale = 0;                       // ft lb: max |shuttle moment x| (kMomentRoundOff)
  double final_energy_from_undeformed = 0;       // ft lb
  // Rigid-body rotation of the shuttle frame (beta) from the undeformed structure, body axes, rad.
  Vector3d rotation_error_at_end = Vector3d::Zero(), rotation_error_at_maneuver_end = Vector3d::Zero();
  double max_rigid_rotation = 0;        // rad, |beta| over the run
  double hub_rotation_x_at_end = 0;     // rad
  double steady_shuttle_moment_x = 0;   // ft lb: mean over the last second (Fig. 14b; 0 below round-off)

  bool completed() const { return termination == ManeuverTermination::Completed; }
  std::string brief_report() const;  // one line: termination, message, warning count
};

// Mean of x(i) over the samples with from <= t[i] <= to (1e-9 s slack): a steady value free of
// the residual vibration. NaN when no sample lies in the window.
double window_mean(const std::vector<double>& t, const std::function<double(std::size_t)>& x, double from, double to);

}  // namespace scole
