#pragma once
// Gain schedule of Fig. 16 (Sec. IX.D): from t_start the IMSC weight R is lowered by the
// fraction `decrease` at each sampling time, from R_from down to R_to, so every gain grows and
// the gravity-induced steady-state error shrinks.
//
// Levels are discrete, so a caller can precompute one set of gains per level:
//   level 0                 for t < t_start                          R = R_from
//   level k (k >= 1)        for t_start + (k-1) dt <= t < t_start + k dt
//                           R = max(R_from (1 - decrease)^k, R_to)
//   last level K = levels() - 1 holds R = R_to exactly from t_start + (K-1) dt on.
// The first decrease happens AT t_start (the paper raises the gains "at t = 5.00 s").
// A time within 1e-9 of a sample counts as that sample (t = t_start + k dt in floating point).
// levels() = ceil(log(R_to / R_from) / log(1 - decrease)) + 1, the ceil taken with a 1e-9
// tolerance so an exact power gives no duplicate level; paper values: 30 levels, R = R_to from
// t = 5.28 s. Every member function validates the fields (InputError naming the field).
namespace scole {

struct GainSchedule {
  double t_start = 5.0, R_from = 0.01, R_to = 0.0005, decrease = 0.1, sample_dt = 0.01;

  void validate() const;
  int levels() const;
  double R_of_level(int k) const;  // k in [0, levels())
  int level_at(double t) const;
  double R_at(double t) const { return R_of_level(level_at(t)); }
};

}  // namespace scole
