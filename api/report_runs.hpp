#pragma once
// The runs the generated reports share (docs/validation.md, api/validation_*.cpp; docs/figures.md,
// api/figures_report.cpp): each spec goes through normalize_spec and its kind once per process, so
// a figure quoting a validation number reads the same run, and the second report costs nothing.
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/sim/maneuver_simulation.hpp"

namespace scole::api {

using json = nlohmann::json;

// normalize_spec + run_spec, memoized by the spec (thread-safe; the reference stays valid).
const json& report_run(const json& spec);
// The maneuver kind's engine half for these params (the full history), memoized; throws
// NumericalError when the run did not complete.
const ManeuverResult& report_maneuver(const json& params);

// Table 4 paired by shape (the rule docs/validation.md states): for each row of the paper's column
// `column_key` of table4_natural_frequencies_hz, the index of our mode in `modes_result` of the same
// family, or -1 (no such mode, or an empty paper row).
std::vector<int> table4_pairing(const std::string& column_key, const json& modes_result);

// The tolerance the tests assert on Table 4's paper mode `mode` (1-based; the rigid-antenna column
// uses mode 8's).
double table4_tolerance(int mode);

// Fig. 10: the stability kind at joint height z (step 1 deg over the kind's roll range, no bending)
// with the appendage stiffness `stiffness` (preloaded / elastic-only), with the deformed S_B on request.
struct StableRanges {
  std::vector<std::pair<double, double>> ranges_deg;
  int unstable_at_0 = 0;  // plane modes with a negative eigenvalue at 0 deg roll
};
StableRanges fig10_stable_ranges(double z, const std::string& stiffness, bool deformed = false);
std::string stable_ranges_text(const StableRanges& r);  // "[-46, 34]", "unstable everywhere; 2 unstable at 0 deg"

// Means over a time window of a maneuver history (ft lb; rad).
double mean_energy(const ManeuverHistory& h, double from, double to);
double mean_hub_x(const ManeuverHistory& h, double from, double to);
// Fig. 16c: |mean hub x_O rotation| over 6.5-7 s / over 4.5-5 s (the gain schedule starts at 5 s).
double steady_hub_ratio(const ManeuverHistory& h);
// Fig. 14a: the mean vibration energy over the second half of the time after the maneuver (from
// midway between its end and 8 s) / over the first half.
double post_maneuver_energy_rise(const ManeuverHistory& h);

}  // namespace scole::api
