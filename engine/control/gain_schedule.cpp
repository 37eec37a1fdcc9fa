#include "engine/control/gain_schedule.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/common/errors.hpp"

namespace scole {

namespace {

constexpr double kTol = 1e-9;        // in levels (ceil) and in samples (level_at)
constexpr int kMaxLevels = 1000000;  // a caller precomputes gains per level

}  // namespace

void GainSchedule::validate() const {
  if (!std::isfinite(t_start)) throw InputError("t_start", "must be a finite number");
  if (!std::isfinite(R_from) || !(R_from > 0)) throw InputError("R_from", "must be a finite number > 0");
  if (!std::isfinite(R_to) || !(R_to > 0)) throw InputError("R_to", "must be a finite number > 0");
  if (R_to > R_from) throw InputError("R_to", "must be <= R_from (the schedule only decreases R)");
  if (!(decrease > 0 && decrease < 1)) throw InputError("decrease", "must be in (0, 1)");
  if (!std::isfinite(sample_dt) || !(sample_dt > 0)) throw InputError("sample_dt", "must be a finite number > 0");
  if (std::log(R_to / R_from) / std::log1p(-decrease) > kMaxLevels)
    throw InputError("decrease", "too small for R_from -> R_to: more than " + std::to_string(kMaxLevels) + " levels");
}

int GainSchedule::levels() const {
  validate();
  const double steps = std::log(R_to / R_from) / std::log1p(-decrease);
  return static_cast<int>(std::max(0.0, std::ceil(steps - kTol))) + 1;
}

double GainSchedule::R_of_level(int k) const {
  const int n = levels();
  if (k < 0 || k >= n) throw InputError("k", "level must be in [0, " + std::to_string(n) + ")");
  if (k == n - 1) return R_to;
  return std::max(R_to, R_from * std::pow(1 - decrease, k));
}

int GainSchedule::level_at(double t) const {
  if (!std::isfinite(t)) throw InputError("t", "must be a finite number");
  const int last = levels() - 1;
  const double s = (t - t_start) / sample_dt + kTol;  // samples since t_start
  if (s < 0) return 0;
  if (s >= last - 1) return last;
  return static_cast<int>(std::floor(s)) + 1;
}

}  // namespace scole
