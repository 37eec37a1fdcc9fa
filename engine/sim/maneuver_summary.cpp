#include "engine/sim/maneuver_summary.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/common/geometry.hpp"
#include "engine/sim/maneuver_simulation.hpp"

namespace scole {

std::string ManeuverSummary::brief_report() const {
  std::string s = completed() ? "completed: " : "failed: ";
  s += message;
  if (!warnings.empty()) s += " (" + std::to_string(warnings.size()) + (warnings.size() == 1 ? " warning)" : " warnings)");
  return s;
}

double window_mean(const std::vector<double>& t, const std::function<double(std::size_t)>& x, double from, double to) {
  double s = 0;
  int n = 0;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= from - 1e-9 && t[i] <= to + 1e-9) s += x(i), ++n;
  return n > 0 ? s / n : std::numeric_limits<double>::quiet_NaN();
}

double round_off_to_zero(double x, double scale, double relative) { return std::abs(x) <= relative * scale ? 0.0 : x; }

ManeuverSummary summarize_maneuver(const QuasimodalModel& model, const ManeuverHistory& h, double output_dt) {
  ManeuverSummary out;
  const int n = static_cast<int>(h.t.size());
  if (n == 0) return out;
  // Where the energy went: its peak and the mode holding most of it then.
  int peak_i = 0, dominant = 0;
  for (int i = 0; i < n; ++i)
    if (h.energy[i] > h.energy[peak_i]) peak_i = i;
  h.modal_energy.col(peak_i).maxCoeff(&dominant);
  out.peak_energy = h.energy[peak_i];
  out.peak_energy_time = h.t[peak_i];
  out.dominant_mode = dominant + 1;
  for (double e : h.energy_from_undeformed) out.energy_scale = std::max(out.energy_scale, e);
  out.final_energy = round_off_to_zero(h.energy.back(), out.energy_scale, kEnergyRoundOff);
  out.final_energy_from_undeformed = h.energy_from_undeformed.back();
  // What is left at the end (and at the end of the maneuver): the rigid-body rotation beta.
  const auto beta_of = model.modes().middleRows(model.rotation_offset(), 3);
  out.rotation_error_at_end = beta_of * h.u.col(n - 1);
  // Clamped as a double: a non-finite end (never from a valid plan) must not become (int)inf.
  const int i_man = static_cast<int>(std::min(double(n - 1), std::max(0.0, std::round(h.maneuver_end / output_dt))));
  out.rotation_error_at_maneuver_end = beta_of * h.u.col(i_man);
  out.hub_rotation_x_at_end = h.hub_rotation(0, n - 1);
  // The steady shuttle moment (Fig. 14b): the mean over the last second.
  const int last_second = std::max(0, n - 1 - static_cast<int>(std::round(1.0 / output_dt)));
  double steady = 0;
  for (int i = last_second; i < n; ++i) steady += h.shuttle_moment(0, i) / (n - last_second);
  for (int i = 0; i < n; ++i) out.moment_scale = std::max(out.moment_scale, std::abs(h.shuttle_moment(0, i)));
  out.steady_shuttle_moment_x = round_off_to_zero(steady, out.moment_scale, kMomentRoundOff);
  // The perturbation equations are linear: say so when the result leaves their range.
  for (int i = 0; i < n; ++i) out.max_rigid_rotation = std::max(out.max_rigid_rotation, (beta_of * h.u.col(i)).norm());
  if (out.max_rigid_rotation > deg2rad(kFirstOrderRotationLimitDeg))
    out.warnings.push_back("the rigid-body perturbation reaches " + std::to_string(static_cast<int>(std::round(rad2deg(out.max_rigid_rotation)))) +
                           " deg: beyond the first-order (small-perturbation) range of Eqs. 8-18");
  return out;
}

}  // namespace scole
