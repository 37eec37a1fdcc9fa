// The maneuver and control part of docs/validation.md (Sec. IX.D, Figs. 11-16, Eqs. 19-32),
// computed through the same job specs users submit (normalize_spec, then the maneuver kind's
// engine half), read from the engine's results and summary; the paper's values from
// docs/reference/paper-values.json.
#include <cmath>
#include <complex>
#include <cstdio>
#include <sstream>

#include "api/job_kind.hpp"
#include "api/kinds/maneuver_run.hpp"
#include "api/reference.hpp"
#include "api/report_format.hpp"
#include "api/report_runs.hpp"
#include "api/validation_report.hpp"
#include "engine/common/errors.hpp"
#include "engine/control/modal_control.hpp"
#include "engine/control/riccati.hpp"

namespace scole::api {

namespace {

const json& run_plan(const json& params) { return report_run({{"kind", "maneuver-plan"}, {"params", params}}); }
const ManeuverResult& simulate(const json& params) { return report_maneuver(params); }

double mean_kinetic(const ManeuverHistory& h, double from, double to) {
  return window_mean(h.t, [&](std::size_t i) { return h.kinetic_energy[i]; }, from, to);
}

}  // namespace

std::string maneuver_validation_markdown() {
  std::ostringstream md;
  const json& paper = paper_values().at("maneuver");
  const json& nat = paper.at("natural_control");
  md << "## Maneuver and control (Sec. IX.D, Figs. 11-16)\n\n"
     << fmt("%g", paper.at("angle_deg").get<double>()) << "-deg roll, M_max = " << fmt("%g", paper.at("M_max_ft_lb").get<double>())
     << " ft lb, actuators dF/dt = a F + b F_c with a = " << fmt("%g", paper.at("actuator_first_order").at("a").get<double>())
     << ", b = " << fmt("%g", paper.at("actuator_first_order").at("b").get<double>()) << " (Eq. 19); "
     << paper.at("modes_simulated").get<int>() << " premaneuver modes of the\n"
     << "massless-cable model; natural control R = " << fmt("%g", nat.at("R").get<double>()) << ", q = " << fmt("%g", nat.at("q").get<double>())
     << " on the nine lowest modes. See docs/maneuver.md for the choices.\n\n"
     << "| quantity | paper | ours | difference |\n|---|---|---|---|\n";
  const double paper_tf = paper.at("maneuver_ends_s");
  const std::string paper_tf_s = fmt("%.2f s", paper_tf);
  const json& plan = run_plan(json::object());
  const json& plan_cmd = run_plan({{"moment_bound", "command"}});
  const json& plan_ideal = run_plan({{"instantaneous_actuator", true}});
  const double tf = plan["final_time_s"], tb = plan["rigid_bang_bang_time_s"], ti = plan_ideal["final_time_s"];
  md << "| minimum-time maneuver ends (M_max = the actuator's steady output, default) | " << paper_tf_s << " | " << fmt("%.3f s", tf) << " | "
     << fmt("%+.1f %%", (tf / paper_tf - 1) * 100) << " |\n";
  md << "| minimum-time maneuver ends (M_max bounds the command) | " << paper_tf_s << " | " << fmt("%.3f s", plan_cmd["final_time_s"].get<double>())
     << " | " << fmt("%+.1f %%", (plan_cmd["final_time_s"].get<double>() / paper_tf - 1) * 100) << " |\n";
  md << "| ideal actuator: rigid bang-bang 2 sqrt(theta I_xx / M_max) (closed form " << fmt("%.4f s", tb) << ") | - | "
     << fmt("%.4f s", ti) << " | " << fmt("%+.1e s", ti - tb) << " |\n";

  const ManeuverResult& none = simulate(json::object());
  const ManeuverResult& corrected = simulate({{"gravity_correction", true}});
  const ManeuverResult& natural = simulate({{"control", "natural"}});
  const ManeuverResult& shape = simulate({{"shape_control", true}});
  const ManeuverResult& both = simulate({{"shape_control", true}, {"control", "natural"}});
  const ManeuverResult& sched = simulate({{"shape_control", true}, {"control", "natural"}, {"gain_schedule", json::object()}});
  md << "| mode mainly excited, no gravity correction (Fig. 13a) | " << paper.at("mainly_excited_mode_fig13a").get<int>() << " | "
     << none.summary.dominant_mode << " | - |\n";
  md << "| roll error at 8 s with the rigid-body gravity correction (Fig. 12a) | of the order of the maneuver angle | "
     << fmt("%.1f deg", rad2deg(corrected.summary.rotation_error_at_end.x())) << " | - |\n";
  md << "| roll error at the end of the maneuver, no correction (Fig. 12b) | little | "
     << fmt("%.2f deg", rad2deg(none.summary.rotation_error_at_maneuver_end.x())) << " (8 s: "
     << fmt("%.1f deg", rad2deg(none.summary.rotation_error_at_end.x())) << ", swinging back, period ~30 s) | - |\n";
  // Vibration: the kinetic energy after the maneuver; the total energy (from the undeformed
  // structure) also holds the static deflection, which only shape control removes.
  auto vib = [&](const ManeuverResult& r) { return mean_kinetic(r.history, 6.0, 8.0); };
  const double k_none = vib(none);
  md << "| vibration (mean kinetic energy 6-8 s), natural control / none (Fig. 13b vs 13a) | reduced | " << fmt("%.1e", vib(natural) / k_none) << " | - |\n";
  md << "| vibration energy at 8 s, natural control / none (Fig. 13b vs 13a: steady level reduced) | reduced | "
     << fmt("%.2e", natural.summary.final_energy / none.summary.final_energy) << " | - |\n";
  md << "| peak vibration energy, natural control / none (Fig. 13b vs 13a: fluctuations reduced) | reduced | "
     << fmt("%.3f", natural.summary.peak_energy / none.summary.peak_energy) << " | - |\n";
  const ManeuverResult& none20 = simulate({{"modes", 20}});
  md << "| vibration energy at 8 s, 20 / 12 modes, no control (convergence) | - | "
     << fmt("%.4f", none20.summary.final_energy / none.summary.final_energy) << " (dominant mode " << none20.summary.dominant_mode
     << " / " << none.summary.dominant_mode << "; from the undeformed: "
     << fmt("%.3f", none20.summary.final_energy_from_undeformed / none.summary.final_energy_from_undeformed) << ") | - |\n";
  const ManeuverResult& dec = simulate({{"control", "decentralized"}});
  md << "| vibration, decentralized collocated control (Eq. 34, the paper's 19 listed actuators) / none | (robust, Ref. 13) | "
     << fmt("%.1e", vib(dec) / k_none) << " | - |\n";
  const double m_shape = shape.summary.steady_shuttle_moment_x, paper_m_shape = paper.at("shape_control_steady_moment_ft_lb");
  md << "| steady moment on the shuttle with shape control (Fig. 14b) | about " << fmt("%.0f ft lb", paper_m_shape) << " | "
     << fmt("%.1f ft lb", m_shape) << " | " << fmt("%+.0f %%", (m_shape / paper_m_shape - 1) * 100) << " |\n";
  const double tf_sim = none.history.maneuver_end, mid = 0.5 * (tf_sim + 8.0);
  md << "| shape control alone: mean vibration energy " << fmt("%.1f", mid) << "-8 s / " << fmt("%.2f", tf_sim) << "-" << fmt("%.1f", mid)
     << " s (Fig. 14a: \"the mean energy level rises only slightly\") | rises slightly (> 1) | "
     << fmt("%.3f", post_maneuver_energy_rise(shape.history)) << " | - |\n";
  const ManeuverResult& shape_pre = simulate({{"shape_control", true}, {"shape_reference", "premaneuver"}});
  md << "| the same, holding only the premaneuver deflection (`shape_reference: premaneuver`) | - | "
     << fmt("%.1f ft lb", shape_pre.summary.steady_shuttle_moment_x) << " | - |\n";
  md << "| vibration energy at 8 s, shape + natural control / none (Fig. 15a) | virtually nullified | "
     << fmt("%.1e", both.summary.final_energy / none.summary.final_energy) << " (" << fmt("%.2e ft lb", both.summary.final_energy)
     << ", peak " << fmt("%.3f ft lb", both.summary.peak_energy) << " at " << fmt("%.2f s", both.summary.peak_energy_time) << ") | - |\n";
  md << "| gain schedule: steady hub x_O rotation (mean 6.5-7 s / 4.5-5 s) (Fig. 16c) | below "
     << fmt("%g", paper.at("gain_schedule").at("steady_error_ratio_after_2s_below").get<double>()) << " | " << fmt("%.3f", steady_hub_ratio(sched.history))
     << " (without the schedule: " << fmt("%.3f", steady_hub_ratio(both.history)) << ") | - |\n";
  // Fig. 16 with the paper's discrete collocated actuators and sensors (actuator_realization).
  const json disc = {{"shape_control", true}, {"control", "natural"}, {"actuator_realization", "discrete"}};
  const ManeuverResult& disc12 = simulate(disc);
  json disc24p = disc;
  disc24p["modes"] = 24;
  const ManeuverResult& disc24 = simulate(disc24p);
  disc24p["gain_schedule"] = json::object();
  const ManeuverResult& disc24s = simulate(disc24p);
  const ManeuverResult& dist24 = simulate({{"shape_control", true}, {"control", "natural"}, {"modes", 24}});
  auto mean_unc = [](const ManeuverHistory& h) { return window_mean(h.t, [&](std::size_t i) { return h.uncontrolled_energy[i]; }, 6.0, 8.0); };
  md << "| discrete actuators (19 pairs), 12 modes: rank of the influence matrix; steady hub x_O 6.5-7 s, discrete / distributed | - | "
     << disc12.history.actuator_rank << " (exact allocation); " << fmt("%.4f", mean_hub_x(disc12.history, 6.5, 7.0) / mean_hub_x(both.history, 6.5, 7.0)) << " | - |\n";
  md << "| discrete actuators, 24 modes: rank; uncontrolled-mode (10-24) vibration energy 6-8 s, discrete / distributed (spillover) | - | "
     << disc24.history.actuator_rank << "; " << fmt("%.2e", mean_unc(disc24.history)) << " / "
     << fmt("%.2e ft lb", window_mean(dist24.history.t, [&](std::size_t i) { return dist24.history.modal_energy.col(i).tail(24 - 9).sum(); }, 6.0, 8.0)) << " | - |\n";
  const double d5 = std::abs(mean_hub_x(disc24.history, 4.5, 5.0)), d7 = std::abs(mean_hub_x(disc24.history, 6.5, 7.0));
  const double s7 = std::abs(mean_hub_x(disc24s.history, 6.5, 7.0));
  md << "| discrete actuators, 24 modes: steady hub x_O error 4.5-5 s (distributed: " << fmt("%.4f rad", std::abs(mean_hub_x(dist24.history, 4.5, 5.0)))
     << ") | a steady error | " << fmt("%.4f rad", d5) << " | - |\n";
  md << "| discrete actuators, 24 modes, gain schedule (Fig. 16c): hub x_O 6.5-7 s / 4.5-5 s; / the unscheduled run at 6.5-7 s | below "
     << fmt("%g", paper.at("gain_schedule").at("steady_error_ratio_after_2s_below").get<double>()) << " | " << fmt("%.3f", steady_hub_ratio(disc24s.history)) << " (unscheduled: "
     << fmt("%.3f", steady_hub_ratio(disc24.history)) << "); " << fmt("%.3f", s7 / d7) << " | - |\n";

  // Closed-form control checks (Eqs. 22-32).
  md << "\n| control check | closed form | ours | difference |\n|---|---|---|---|\n";
  // Mode 6 of Table 4 (actual case) and the paper's actuator (Eq. 19).
  const double f6 = paper_values().at("table4_natural_frequencies_hz").at("actual").at(5);
  const double w2 = std::pow(2 * 3.14159265358979323846 * f6, 2);
  const double a = paper.at("actuator_first_order").at("a"), b = paper.at("actuator_first_order").at("b");
  const ModalGains g = imsc_gains(w2, a, b, w2, 0.01);
  const Eigen::Matrix3d A = modal_state_matrix(w2, a);
  const Eigen::Vector3d bv = modal_input_vector(b);
  Eigen::Matrix3d Q = Eigen::Matrix3d::Zero();
  Q(0, 0) = w2;
  Q(1, 1) = 1;
  const Eigen::MatrixXd P = solve_care(A, bv, Q, Eigen::MatrixXd::Constant(1, 1, 0.01));
  const Eigen::MatrixXd res = A.transpose() * P + P * A - P * bv * bv.transpose() * P / 0.01 + Q;
  md << "| Riccati residual, mode 6, q = w^2, R = 0.01 (Eq. 24) | 0 | " << fmt("%.1e", res.norm() / P.norm()) << " (relative) | - |\n";
  const Eigen::Vector3d gk = bv.transpose() * P / 0.01;
  md << "| IMSC gains = R^-1 b^T P | " << fmt("%.6f", gk(0)) << ", " << fmt("%.6f", gk(1)) << ", " << fmt("%.6f", gk(2)) << " | "
     << fmt("%.6f", g.g1) << ", " << fmt("%.6f", g.g2) << ", " << fmt("%.6f", g.g3) << " | " << fmt("%.1e", (Eigen::Vector3d(g.g1, g.g2, g.g3) - gk).norm()) << " |\n";
  const ModalGains pp = pole_placement_gains(w2, a, b, -1.0, 6.0, -12.0);
  const auto poles = closed_loop_poles(w2, a, b, pp);
  double perr = 0;
  for (const auto& s : poles) perr = std::max(perr, std::min({std::abs(s - std::complex<double>(-1, 6)), std::abs(s - std::complex<double>(-1, -6)), std::abs(s + 12.0)}));
  md << "| pole placement (Eq. 29): poles -1 +- 6i, -12 | exact | roots of Eq. 26 | " << fmt("%.1e", perr) << " |\n";
  const double rho = -1.0;
  const ModalGains ud = uniform_damping_gains(rho, a, b);
  md << "| uniform damping (Eq. 32): g1 = -a rho^2 / b, g2 = rho (2a + rho) / b, g3 = -2 rho / b, rho = -1 | "
     << fmt("%.6g", -a * rho * rho / b) << ", " << fmt("%.6g", rho * (2 * a + rho) / b) << ", " << fmt("%.6g", -2 * rho / b) << " | "
     << fmt("%.6g", ud.g1) << ", " << fmt("%.6g", ud.g2) << ", " << fmt("%.6g", ud.g3) << " | - |\n";
  md << "\nThe paper's " << paper_tf_s << " lies between our two readings of M_max; the actuator's sampling and Ref. 2's discrete implementation are not\n"
     << "given. The shape-control moment is the shuttle's share of the distributed modal force M X f over 12 modes (total structural\n"
     << "shape control); the paper's actuator distribution is not given. The vibration energy is the kinetic plus strain energy of\n"
     << "the perturbation from the moving quasi-static equilibrium (the static shape at the current attitude, the shuttle held there,\n"
     << "under gravity and shape control's force as its actuators realize it; docs/maneuver.md): zero before the maneuver and\n"
     << "converged in the number of modes. The energy measured from the undeformed structure (`energy_from_undeformed`) starts at\n"
     << "the static deflection's and grows with the modes kept (its high-mode content).\n\n";
  return md.str();
}

}  // namespace scole::api
