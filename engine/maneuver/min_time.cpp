#include "engine/maneuver/min_time.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "engine/common/errors.hpp"
#include "engine/common/geometry.hpp"

namespace scole {
namespace {

struct Plant { double a, b, I; bool instant; };
struct State { double theta, omega, F; };

void validate(const MinTimeManeuverSpec& s) {
  const std::pair<const char*, double> fields[] = {{"angle_rad", s.angle_rad}, {"inertia", s.inertia},
                                                   {"moment_max", s.moment_max}, {"a", s.a},
                                                   {"b", s.b}, {"sample_dt", s.sample_dt}};
  for (const auto& [name, v] : fields)
    if (!std::isfinite(v)) throw InputError(name, "must be a finite number");
  if (std::abs(s.angle_rad) > 2 * kPi) throw InputError("angle_rad", "must be within +-2 pi");
  if (s.inertia <= 0) throw InputError("inertia", "must be positive");
  if (s.moment_max <= 0) throw InputError("moment_max", "must be positive");
  if (s.a >= 0) throw InputError("a", "the actuator pole (Eq. 19) must be negative (stable)");
  if (s.b == 0) throw InputError("b", "the actuator input gain (Eq. 19) must be nonzero");
  if (s.sample_dt < 0) throw InputError("sample_dt", "must be >= 0 (0 = continuous switching)");
}

// phi_k(z) = sum_n z^n / (n + k)!, k = 1..3 (phi_1 = expm1(z) / z): the repeated integrals of
// e^{a s}. Series near 0 and the recurrence phi_{k+1} = (phi_k - 1/k!) / z elsewhere, so neither
// cancels badly (a slow actuator) nor overflows (a huge |a| tau).
void phis(double z, double& p1, double& p2, double& p3) {
  if (std::abs(z) < 0.5) {
    double s = 1;
    for (int m = 17; m >= 4; --m) s = 1 + z * s / m;  // Horner: truncation < 1e-18
    p3 = s / 6, p2 = 0.5 + z * p3, p1 = 1 + z * p2;
  } else {
    p1 = std::expm1(z) / z, p2 = (p1 - 1) / z, p3 = (p2 - 0.5) / z;
  }
}

// Exact response to a constant command u over tau. Eq. 19: F = F_inf + (F0 - F_inf) e^{a tau},
// F_inf = -b u / a, integrated twice through I theta'' = F, written about F0 (c = F0 - F_inf)
// so a slow actuator does not cancel. Instantaneous: F = F_inf throughout.
State propagate(const Plant& p, const State& x, double u, double tau) {
  const double f_inf = -p.b * u / p.a, F0 = p.instant ? f_inf : x.F, c = F0 - f_inf, z = p.a * tau;
  double p1, p2, p3;
  phis(z, p1, p2, p3);
  return {x.theta + x.omega * tau + tau * tau * (F0 / 2 + c * z * p3) / p.I,
          x.omega + tau * (F0 + c * z * p2) / p.I, F0 + c * z * p1};
}

// Newton on the durations tau (in: guess) for theta = theta_f, omega = 0, F = 0 at tf. The
// Jacobian is exact: d x(tf) / d tau_i is the state rate at the end of segment i carried to tf
// by the zero-input transition (the u = 0 propagation, the system being linear).
void newton(const Plant& p, double theta_f, double u1, double T, double f_max, double tau[3]) {
  const double us[3] = {u1, -u1, u1};
  const Eigen::Vector3d scale(1 / std::abs(theta_f), T / std::abs(theta_f), 1 / f_max);  // O(1)
  State xs[4];
  auto residual = [&](const double* d) {
    xs[0] = {0, 0, 0};
    for (int i = 0; i < 3; ++i) xs[i + 1] = propagate(p, xs[i], us[i], d[i]);
    return Eigen::Vector3d(Eigen::Vector3d(xs[3].theta - theta_f, xs[3].omega, xs[3].F).cwiseProduct(scale));
  };
  Eigen::Vector3d r = residual(tau);
  int iter = 0;
  for (; iter < 100 && r.norm() > 1e-14; ++iter) {
    Eigen::Matrix3d J;
    for (int i = 0; i < 3; ++i) {
      const State& x = xs[i + 1];
      const State v = propagate(p, {x.omega, x.F / p.I, p.a * x.F + p.b * us[i]}, 0,
                                i == 0 ? tau[1] + tau[2] : i == 1 ? tau[2] : 0);
      J.col(i) = Eigen::Vector3d(v.theta, v.omega, v.F).cwiseProduct(scale);
    }
    const Eigen::FullPivLU<Eigen::Matrix3d> lu(J);
    if (!lu.isInvertible()) throw NumericalError("min-time maneuver: singular Newton Jacobian");
    const Eigen::Vector3d step = lu.solve(-r);
    bool improved = false;  // damped: halve until the residual drops with durations >= 0
    for (double lambda = 1; lambda > 1e-10 && !improved; lambda /= 2) {
      double trial[3];
      for (int i = 0; i < 3; ++i) trial[i] = tau[i] + lambda * step[i];
      if (*std::min_element(trial, trial + 3) < 0) continue;
      const Eigen::Vector3d rt = residual(trial);
      if (rt.norm() < r.norm()) std::copy(trial, trial + 3, tau), r = rt, improved = true;
    }
    if (!improved) break;  // at the round-off floor, or stuck (checked below)
  }
  if (!(r.norm() <= 1e-10))
    throw NumericalError("min-time maneuver: Newton did not converge on the switch times (scaled residual " +
                         std::to_string(r.norm()) + " after " + std::to_string(iter) + " iterations)");
}

// The sample at or nearest t on the grid of period dt > 0 (the ZOH command changes only there). A
// grid finer than t's own resolution (t / dt above 2^52, or overflowing to inf for a subnormal dt,
// which made every switch time inf - inf = NaN) leaves t as it is: no representable time moves.
double on_sample_grid(double t, double dt) {
  const double samples = t / dt;
  return samples < 0x1p52 ? std::round(samples) * dt : t;
}

}  // namespace

double MinTimeManeuver::output_bound() const { return u_ * std::abs(spec_.b / spec_.a); }

double MinTimeManeuver::rigid_bang_bang_time() const {
  return 2 * std::sqrt(std::abs(spec_.angle_rad) * spec_.inertia / output_bound());
}

MinTimeManeuver::MinTimeManeuver(const MinTimeManeuverSpec& spec) : spec_(spec) {
  validate(spec);
  u_ = spec.bound == MomentBound::SteadyOutput ? spec.moment_max * std::abs(spec.a / spec.b) : spec.moment_max;
  // The first command pushes the output moment toward theta_f (-b/a may be negative).
  const double u1 = ((spec.angle_rad < 0) != (spec.b / -spec.a < 0) ? -1 : 1) * u_;
  const double T = rigid_bang_bang_time() / 2;
  const Plant plant{spec.a, spec.b, spec.inertia, spec.instantaneous_actuator};
  double tau[3] = {0, 0, 0};
  if (spec.angle_rad != 0 && spec.instantaneous_actuator) {
    tau[0] = tau[1] = T;  // exact: F jumps to +-U|b/a|
  } else if (spec.angle_rad != 0) {
    // The rigid bang-bang is a good guess for a fast actuator, |a| T >> 1. For a slower one,
    // continue from |a| T = 10 down to it, keeping the static gain -b/a (so U and T) fixed.
    constexpr double kFast = 10;
    double a = std::min(spec.a, -kFast / T);
    tau[0] = tau[1] = T, tau[2] = std::log(2.0) / -a;  // last +U brings F from ~-U|b/a| to 0
    for (;;) {
      newton({a, spec.b * a / spec.a, spec.inertia, false}, spec.angle_rad, u1, T, output_bound(), tau);
      if (a == spec.a) break;
      a = std::min(a / 2, spec.a);  // a < 0: halve the bandwidth, never past the target
    }
  }
  const double t[4] = {0, tau[0], tau[0] + tau[1], tau[0] + tau[1] + tau[2]};
  const double us[4] = {u1, -u1, u1, 0};
  State x{0, 0, 0};
  for (int k = 0; k < 4; ++k) {
    // ZOH: the command can only change on a sample.
    const double tk = spec.sample_dt > 0 ? on_sample_grid(t[k], spec.sample_dt) : t[k];
    // Continuous: propagate by the solved durations, not differences of times (exact end state).
    if (k > 0) x = propagate(plant, x, us[k - 1], spec.sample_dt > 0 ? tk - seg_[k - 1].t : tau[k - 1]);
    if (plant.instant) x.F = -spec.b * us[k] / spec.a;  // the output jumps with the command
    seg_[k] = {tk, x.theta, x.omega, x.F / spec.inertia, x.F, us[k]};
  }
  switches_ = {seg_[1].t, seg_[2].t};
}

ManeuverSample MinTimeManeuver::at(double t) const {
  if (!(t >= 0)) throw InputError("t", "must be >= 0");
  const ManeuverSample& s = seg_[t >= seg_[3].t ? 3 : t >= seg_[2].t ? 2 : t >= seg_[1].t ? 1 : 0];
  const Plant plant{spec_.a, spec_.b, spec_.inertia, spec_.instantaneous_actuator};
  const State x = propagate(plant, {s.theta, s.omega, s.moment}, s.command, t - s.t);
  return {t, x.theta, x.omega, x.F / spec_.inertia, x.F, s.command};
}

std::vector<ManeuverSample> MinTimeManeuver::sample(int n) const {
  if (n < 2) throw InputError("n", "need at least 2 samples");
  std::vector<ManeuverSample> out;
  out.reserve(n);
  for (int i = 0; i < n; ++i) out.push_back(at(final_time() * i / (n - 1)));
  return out;
}

MinTimeManeuver::TerminalError MinTimeManeuver::terminal_error() const {
  const ManeuverSample& s = seg_[3];
  return {s.theta - spec_.angle_rad, s.omega, s.moment};
}

}  // namespace scole
