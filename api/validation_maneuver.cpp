// The maneuver and control part of docs/validation.md (Sec. IX.D, Figs. 11-16, Eqs. 19-32),
// computed through the same job specs users submit.
#include <cmath>
#include <complex>
#include <cstdio>
#include <sstream>

#include "api/job_kind.hpp"
#include "api/report_format.hpp"
#include "api/validation_report.hpp"
#include "engine/control/modal_control.hpp"
#include "engine/control/riccati.hpp"

namespace scole::api {

namespace {

json run(const json& params, const char* kind = "maneuver") { return run_spec(normalize_spec({{"kind", kind}, {"params", params}})); }

// Mean of a series over [from, to] s.
double mean(const json& series, const json& time, double from, double to) {
  double s = 0;
  int n = 0;
  for (size_t i = 0; i < time.size(); ++i)
    if (time[i].get<double>() >= from - 1e-9 && time[i].get<double>() <= to + 1e-9) s += series[i].get<double>(), ++n;
  return s / n;
}

}  // namespace

std::string maneuver_validation_markdown() {
  std::ostringstream md;
  md << "## Maneuver and control (Sec. IX.D, Figs. 11-16)\n\n"
     << "20-deg roll, M_max = 5 ft lb, actuators dF/dt = a F + b F_c with a = -10, b = 1 (Eq. 19); 12 premaneuver modes of the\n"
     << "massless-cable model; natural control R = 0.01, q = 1 on the nine lowest modes. See docs/maneuver.md for the choices.\n\n"
     << "| quantity | paper | ours | difference |\n|---|---|---|---|\n";
  const json plan = run(json::object(), "maneuver-plan");
  const json plan_cmd = run({{"moment_bound", "command"}}, "maneuver-plan");
  const json plan_ideal = run({{"instantaneous_actuator", true}}, "maneuver-plan");
  const double tf = plan["final_time_s"], tb = plan["rigid_bang_bang_time_s"], ti = plan_ideal["final_time_s"];
  md << "| minimum-time maneuver ends (M_max = the actuator's steady output, default) | 4.77 s | " << fmt("%.3f s", tf) << " | "
     << fmt("%+.1f %%", (tf / 4.77 - 1) * 100) << " |\n";
  md << "| minimum-time maneuver ends (M_max bounds the command) | 4.77 s | " << fmt("%.3f s", plan_cmd["final_time_s"].get<double>())
     << " | " << fmt("%+.1f %%", (plan_cmd["final_time_s"].get<double>() / 4.77 - 1) * 100) << " |\n";
  md << "| ideal actuator: rigid bang-bang 2 sqrt(theta I_xx / M_max) (closed form " << fmt("%.4f s", tb) << ") | - | "
     << fmt("%.4f s", ti) << " | " << fmt("%+.1e s", ti - tb) << " |\n";

  const json none = run(json::object());
  const json corrected = run({{"gravity_correction", true}});
  const json natural = run({{"control", "natural"}});
  const json shape = run({{"shape_control", true}});
  const json both = run({{"shape_control", true}, {"control", "natural"}});
  const json sched = run({{"shape_control", true}, {"control", "natural"}, {"gain_schedule", json::object()}});
  md << "| mode mainly excited, no gravity correction (Fig. 13a) | 7 | " << none["summary"]["dominant_mode"].get<int>() << " | - |\n";
  md << "| roll error at 8 s with the rigid-body gravity correction (Fig. 12a) | of the order of the maneuver angle | "
     << fmt("%.1f deg", corrected["summary"]["rotation_error_deg_at_end"][0].get<double>()) << " | - |\n";
  md << "| roll error at the end of the maneuver, no correction (Fig. 12b) | little | "
     << fmt("%.2f deg", none["summary"]["rotation_error_deg_at_maneuver_end"][0].get<double>()) << " (8 s: "
     << fmt("%.1f deg", none["summary"]["rotation_error_deg_at_end"][0].get<double>()) << ", swinging back, period ~30 s) | - |\n";
  // Vibration: the kinetic energy after the maneuver; the total energy (from the undeformed
  // structure) also holds the static deflection, which only shape control removes.
  auto vib = [&](const json& r) { return mean(r["kinetic_energy"], r["time_s"], 6.0, 8.0); };
  const double k_none = vib(none);
  md << "| vibration (mean kinetic energy 6-8 s), natural control / none (Fig. 13b vs 13a) | reduced | " << fmt("%.1e", vib(natural) / k_none) << " | - |\n";
  md << "| total energy at 8 s, natural control / none (Fig. 13: steady level reduced) | reduced | "
     << fmt("%.3f", natural["energy"].back().get<double>() / none["energy"].back().get<double>()) << " | - |\n";
  const json dec = run({{"control", "decentralized"}});
  md << "| vibration, decentralized collocated control (Eq. 34, the paper's 19 listed actuators) / none | (robust, Ref. 13) | "
     << fmt("%.1e", vib(dec) / k_none) << " | - |\n";
  const double m_shape = shape["summary"]["steady_shuttle_moment_x_ft_lb"];
  md << "| steady moment on the shuttle with shape control (Fig. 14b) | about -26 ft lb | " << fmt("%.1f ft lb", m_shape) << " | "
     << fmt("%+.0f %%", (m_shape / -26.0 - 1) * 100) << " |\n";
  const json shape_pre = run({{"shape_control", true}, {"shape_reference", "premaneuver"}});
  md << "| the same, holding only the premaneuver deflection (`shape_reference: premaneuver`) | - | "
     << fmt("%.1f ft lb", shape_pre["summary"]["steady_shuttle_moment_x_ft_lb"].get<double>()) << " | - |\n";
  md << "| total energy at 8 s, shape + natural control / none (Fig. 15a) | virtually nullified | "
     << fmt("%.1e", both["energy"].back().get<double>() / none["energy"].back().get<double>()) << " | - |\n";
  const json& t_s = sched["time_s"];
  const double h5 = std::abs(mean(sched["hub_rotation_rad"]["x"], t_s, 4.5, 5.0)), h7 = std::abs(mean(sched["hub_rotation_rad"]["x"], t_s, 6.5, 7.0));
  const double f5 = std::abs(mean(both["hub_rotation_rad"]["x"], both["time_s"], 4.5, 5.0)), f7 = std::abs(mean(both["hub_rotation_rad"]["x"], both["time_s"], 6.5, 7.0));
  md << "| gain schedule: steady hub x_O rotation (mean 6.5-7 s / 4.5-5 s) (Fig. 16c) | below 0.5 | " << fmt("%.3f", h7 / h5)
     << " (without the schedule: " << fmt("%.3f", f7 / f5) << ") | - |\n";

  // Closed-form control checks (Eqs. 22-32).
  md << "\n| control check | closed form | ours | difference |\n|---|---|---|---|\n";
  const double w2 = std::pow(2 * 3.14159265358979323846 * 1.0213515, 2), a = -10, b = 1;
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
  const ModalGains ud = uniform_damping_gains(-1.0, a, b);
  md << "| uniform damping (Eq. 32): g1 = -a rho^2 / b, g2 = rho (2a + rho) / b, g3 = -2 rho / b, rho = -1 | 10, 21, 2 | "
     << fmt("%.6g", ud.g1) << ", " << fmt("%.6g", ud.g2) << ", " << fmt("%.6g", ud.g3) << " | - |\n";
  md << "\nThe paper's 4.77 s lies between our two readings of M_max; the actuator's sampling and Ref. 2's discrete implementation are not\n"
     << "given. The shape-control moment is the shuttle's share of the distributed modal force M X f over 12 modes (total structural\n"
     << "shape control); the paper's actuator distribution is not given. Energies are measured from the undeformed structure (the\n"
     << "paper's x includes the static deflection), so they start at the premaneuver static deflection's energy.\n\n";
  return md.str();
}

}  // namespace scole::api
