#include "engine/maneuver/min_time.hpp"

#include <glpk.h>

#include <Eigen/Dense>
#include <algorithm>
#include <memory>
#include <optional>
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
                                                   {"b", s.b}, {"sample_dt_s", s.sample_dt}};
  for (const auto& [name, v] : fields)
    if (!std::isfinite(v)) throw InputError(name, "must be a finite number");
  if (std::abs(s.angle_rad) > 2 * kPi) throw InputError("angle_rad", "must be within +-2 pi");
  if (s.inertia <= 0) throw InputError("inertia", "must be positive");
  if (s.moment_max <= 0) throw InputError("moment_max", "must be positive");
  if (s.a >= 0) throw InputError("a", "the actuator pole (Eq. 19) must be negative (stable)");
  if (s.b == 0) throw InputError("b", "the actuator input gain (Eq. 19) must be nonzero");
  if (s.sample_dt < 0) throw InputError("sample_dt_s", "must be >= 0 (0 = continuous switching)");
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

// The terminal state (theta, omega, F) of N held samples as a linear map of the commands:
// column k is the response at N T to a unit command over sample k from rest, i.e. the one-sample
// response carried on by N - 1 - k zero-input samples (the system is linear and time-invariant).
Eigen::MatrixXd sampled_response(const Plant& p, int N, double T) {
  Eigen::MatrixXd G(3, N);
  State x = propagate(p, {0, 0, 0}, 1.0, T);
  if (p.instant) x.F = 0;  // the output falls with the command after the last sample
  for (int k = N - 1; k >= 0; --k) {
    G.col(k) = Eigen::Vector3d(x.theta, x.omega, x.F);
    x = propagate(p, x, 0.0, T);
    if (p.instant) x.F = 0;
  }
  return G;
}

// Some c with |c_k| <= 1 and G c = d (rows already scaled to O(1)), or nothing. GLPK's simplex
// returns a vertex: at most `rows` commands strictly inside the bound (its basic columns); those
// are re-solved from the terminal conditions with the others held exactly at +-1, so G c = d
// holds to round-off rather than to the simplex's feasibility tolerance.
std::optional<Eigen::VectorXd> sampled_commands(const Eigen::MatrixXd& G, const Eigen::VectorXd& d) {
  const int rows = static_cast<int>(G.rows()), N = static_cast<int>(G.cols());
  std::unique_ptr<glp_prob, void (*)(glp_prob*)> lp(glp_create_prob(), glp_delete_prob);
  glp_add_rows(lp.get(), rows);
  for (int r = 0; r < rows; ++r) glp_set_row_bnds(lp.get(), r + 1, GLP_FX, d(r), d(r));
  glp_add_cols(lp.get(), N);
  std::vector<int> ia(1), ja(1);
  std::vector<double> ar(1);
  ia.reserve(rows * N + 1), ja.reserve(rows * N + 1), ar.reserve(rows * N + 1);
  for (int k = 0; k < N; ++k) {
    glp_set_col_bnds(lp.get(), k + 1, GLP_DB, -1.0, 1.0);
    for (int r = 0; r < rows; ++r) ia.push_back(r + 1), ja.push_back(k + 1), ar.push_back(G(r, k));
  }
  glp_load_matrix(lp.get(), static_cast<int>(ar.size()) - 1, ia.data(), ja.data(), ar.data());
  glp_smcp parm;
  glp_init_smcp(&parm);
  parm.msg_lev = GLP_MSG_OFF;
  parm.presolve = GLP_OFF;
  if (glp_simplex(lp.get(), &parm) != 0) return std::nullopt;
  if (glp_get_prim_stat(lp.get()) != GLP_FEAS) return std::nullopt;
  Eigen::VectorXd c(N);
  std::vector<int> inside;
  for (int k = 0; k < N; ++k) {
    c(k) = glp_get_col_prim(lp.get(), k + 1);
    if (glp_get_col_stat(lp.get(), k + 1) == GLP_BS) inside.push_back(k);
    else c(k) = glp_get_col_stat(lp.get(), k + 1) == GLP_NU ? 1.0 : -1.0;
  }
  Eigen::MatrixXd GB(rows, inside.size());
  for (std::size_t j = 0; j < inside.size(); ++j) GB.col(j) = G.col(inside[j]);
  Eigen::VectorXd held = c;
  for (int k : inside) held(k) = 0;
  const Eigen::VectorXd cb = GB.completeOrthogonalDecomposition().solve(d - G * held);
  for (std::size_t j = 0; j < inside.size(); ++j) c(inside[j]) = cb(j);
  // Near-infeasible N: the simplex accepts a bound violated within its tolerance (1e-7); the
  // exact solve then says so.
  if (c.cwiseAbs().maxCoeff() > 1 + 1e-9 || (G * c - d).norm() > 1e-11) return std::nullopt;
  return c;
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
  if (spec.sample_dt > 0 && spec.angle_rad != 0) {
    solve_sampled(t[3]);
    return;
  }
  const double us[4] = {u1, -u1, u1, 0};
  State x{0, 0, 0};
  for (int k = 0; k < 4; ++k) {
    // Propagate by the solved durations, not differences of times (exact end state).
    if (k > 0) x = propagate(plant, x, us[k - 1], tau[k - 1]);
    if (plant.instant) x.F = -spec.b * us[k] / spec.a;  // the output jumps with the command
    seg_.push_back({t[k], x.theta, x.omega, x.F / spec.inertia, x.F, us[k]});
  }
  switches_ = {seg_[1].t, seg_[2].t};
}

void MinTimeManeuver::solve_sampled(double continuous_time) {
  const MinTimeManeuverSpec& spec = spec_;
  const Plant plant{spec.a, spec.b, spec.inertia, spec.instantaneous_actuator};
  const double T = spec.sample_dt;
  // The continuous optimum is the infimum over every command, held ones included: N T >= it.
  const double fewest = continuous_time / T;
  if (fewest < kMinManeuverSamples)
    throw InputError("sample_dt_s", "too coarse for this maneuver: the continuous minimum time is " + std::to_string(continuous_time) +
                                        " s, so at most " + std::to_string(continuous_time / kMinManeuverSamples) + " s (" +
                                        std::to_string(kMinManeuverSamples) + " samples)");
  if (fewest > kMaxManeuverSamples)
    throw InputError("sample_dt_s", "finer than " + std::to_string(kMaxManeuverSamples) +
                                        " samples over the maneuver: give 0 for continuous switching");
  // Terminal conditions theta = theta_f, omega = 0 and (with a lag) F = 0, scaled to O(1); the
  // commands in units of U.
  const int rows = plant.instant ? 2 : 3;
  const Eigen::Vector3d scale(1 / std::abs(spec.angle_rad), continuous_time / 2 / std::abs(spec.angle_rad), 1 / output_bound());
  const Eigen::Vector3d target(spec.angle_rad, 0, 0);
  const int first = std::max(1, static_cast<int>(std::ceil(fewest - 1e-9)));
  for (int N = first; N <= std::min(kMaxManeuverSamples, first + 64); ++N) {
    const Eigen::MatrixXd G = (scale.asDiagonal() * sampled_response(plant, N, T) * u_).topRows(rows);
    const std::optional<Eigen::VectorXd> c = sampled_commands(G, target.cwiseProduct(scale).head(rows));
    if (!c) continue;
    levels_.resize(N);
    for (int k = 0; k < N; ++k) levels_[k] = u_ * (*c)(k);
    // Segments where the held level changes; the state propagated sample by sample.
    State x{0, 0, 0};
    for (int k = 0; k <= N; ++k) {
      const double u = k < N ? levels_[k] : 0.0;
      if (k > 0) x = propagate(plant, x, levels_[k - 1], T);
      if (plant.instant) x.F = -spec.b * u / spec.a;
      if (k == 0 || k == N || u != levels_[k - 1]) seg_.push_back({k * T, x.theta, x.omega, x.F / spec.inertia, x.F, u});
    }
    for (std::size_t i = 1; i + 1 < seg_.size(); ++i) switches_.push_back(seg_[i].t);
    return;
  }
  throw NumericalError("sampled min-time maneuver: no command sequence reaches the target within 64 samples of the continuous optimum");
}

ManeuverSample MinTimeManeuver::at(double t) const {
  if (!(t >= 0)) throw InputError("t", "must be >= 0");
  // The last segment starting at or before t.
  const auto after = std::upper_bound(seg_.begin(), seg_.end(), t, [](double x, const ManeuverSample& s) { return x < s.t; });
  const ManeuverSample& s = *std::prev(after);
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
  const ManeuverSample& s = seg_.back();
  return {s.theta - spec_.angle_rad, s.omega, s.moment};
}

}  // namespace scole
