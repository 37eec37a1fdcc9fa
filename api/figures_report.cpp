// docs/figures.md: the paper's figures (Figs. 5-16) as the engine produces them. Every number is
// computed here from the named scenario the section names (GET /api/presets), through the runs
// docs/validation.md shares (api/report_runs.hpp); the paper's numbers come from
// docs/reference/paper-values.json. The pictures are the dashboard's, rendered by
// tests/browser/figures.mjs (scripts/update-figures.sh) from the same scenarios.
#include "api/figures_report.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

#include "api/presets.hpp"
#include "api/reference.hpp"
#include "api/report_format.hpp"
#include "api/report_runs.hpp"
#include "engine/common/errors.hpp"

namespace scole::api {

namespace {

struct Figure {
  std::string id;                   // "Fig. 10b"
  std::string title;                // the paper's caption
  std::string claim;                // what the paper says it shows
  std::string ours;                 // our numbers
  std::string verdict;              // "reproduced" / "differs" / ..., then why
  std::string scenario;             // GET /api/presets name
  std::string view;                 // where the dashboard shows it
  std::vector<std::string> images;  // img/figures/NAME.png
};

// The spec of a named scenario, as GET /api/presets lists it.
const json& scenario_spec(const std::string& name) {
  static const json doc = presets_document();
  for (const auto& s : doc.at("scenarios"))
    if (s.at("name") == name) return s.at("spec");
  throw InputError("scenario", "no scenario called " + name + " in GET /api/presets");
}
const json& scenario_run(const std::string& name) { return report_run(scenario_spec(name)); }
const ManeuverResult& scenario_maneuver(const std::string& name) { return report_maneuver(scenario_spec(name).value("params", json::object())); }

double deg(double rad) { return rad * 180.0 / 3.14159265358979323846; }
std::string pct(double ours, double paper) { return fmt("%+.2f %%", (ours / paper - 1) * 100); }

// The stable range holding 0 deg (or the first), and its width.
std::pair<double, double> range_at_0(const StableRanges& r) {
  for (const auto& g : r.ranges_deg)
    if (g.first <= 0 && g.second >= 0) return g;
  return r.ranges_deg.empty() ? std::pair<double, double>{0, 0} : r.ranges_deg.front();
}

// Sample index nearest to time t.
std::size_t at_time(const ManeuverHistory& h, double t) {
  const auto it = std::lower_bound(h.t.begin(), h.t.end(), t);
  return it == h.t.end() ? h.t.size() - 1 : static_cast<std::size_t>(it - h.t.begin());
}

std::vector<Figure> mode_figures() {
  const json& pv = paper_values();
  const json& r = scenario_run("modes/actual");
  const std::vector<int> pairs = table4_pairing("actual", r);
  std::vector<Figure> out;
  const int paper_modes[4] = {6, 7, 8, 12};
  for (int i = 0; i < 4; ++i) {
    const int m = paper_modes[i];
    const double paper = pv.at("figure_modes").at("mode" + std::to_string(m) + "_hz");
    const int k = pairs[m - 1];
    Figure f;
    f.id = "Fig. " + std::to_string(5 + i);
    f.title = "Mode " + std::to_string(m) + ", FACT = 0.75, " + fmt("%.6f Hz", paper);
    f.claim = "the shape of the laboratory model's mode " + std::to_string(m) + " at " + fmt("%.6f Hz", paper) + " (Table 4, actual case)";
    f.scenario = "modes/actual";
    f.view = "Model, mode " + std::to_string(k + 1) + ", FACT 0.75";
    f.images = {"img/figures/fig" + std::to_string(5 + i) + ".png"};
    if (k < 0) {
      f.ours = "no mode of the same family among the " + std::to_string(r.at("frequencies_hz").size()) + " computed";
      f.verdict = "differs: not computed";
      out.push_back(f);
      continue;
    }
    const double ours = r.at("frequencies_hz")[k];
    const double tol = table4_tolerance(m);
    f.ours = "our mode " + std::to_string(k + 1) + ", " + fmt("%.6f Hz", ours) + " (" + pct(ours, paper) + "), " +
             r.at("modes")[k].at("description").get<std::string>();
    const bool ok = std::abs(ours / paper - 1) <= tol;
    f.verdict = std::string(ok ? "reproduced" : "differs") + ": paired by shape as in Table 4, within " + fmt("%.1f %%", tol * 100) +
                (k + 1 != m ? "; the paper numbers it " + std::to_string(m) + ", ours " + std::to_string(k + 1) +
                                  " (our cable-string pair, 1.2 % low, falls below the 11.88-Hz appendage mode the paper numbers 11; docs/validation.md)"
                            : "");
    out.push_back(f);
  }
  return out;
}

Figure fig9() {
  const json& pv = paper_values();
  const json& r = scenario_run("stability/fig9-bending-frequencies");
  const json& roll = r.at("roll_deg");
  const json& b = r.at("bending_hz");
  double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300}, at_lo[2] = {0, 0}, at_hi[2] = {0, 0}, at0[2] = {NAN, NAN};
  for (size_t i = 0; i < roll.size(); ++i)
    for (int j = 0; j < 2; ++j) {
      if (b[i][j].is_null()) continue;
      const double f = b[i][j];
      if (f < lo[j]) lo[j] = f, at_lo[j] = roll[i];
      if (f > hi[j]) hi[j] = f, at_hi[j] = roll[i];
      if (roll[i].get<double>() == 0.0) at0[j] = f;
    }
  const json& t4 = pv.at("table4_natural_frequencies_hz").at("actual");
  const double p6 = t4[5], p7 = t4[6];
  Figure f;
  f.id = "Fig. 9";
  f.title = "First two bending frequencies vs roll angle";
  f.claim = "zero degrees is the static equilibrium; \"gravity strongly influences the stiffness of the appendage\" (no values printed; at 0 deg "
            "they are Table 4's modes 6 and 7, " + fmt("%.4f", p6) + fmt(" and %.4f Hz)", p7);
  f.ours = fmt("z_B2, roll %.0f", roll.front().get<double>()) + fmt(" to %.0f deg: first ", roll.back().get<double>()) + fmt("%.3f", lo[0]) +
           fmt(" Hz (%.0f deg) to ", at_lo[0]) + fmt("%.3f", hi[0]) + fmt(" Hz (%.0f deg), second ", at_hi[0]) + fmt("%.3f", lo[1]) +
           fmt(" Hz (%.0f deg) to ", at_lo[1]) + fmt("%.3f", hi[1]) + fmt(" Hz (%.0f deg); at 0 deg ", at_hi[1]) + fmt("%.4f", at0[0]) +
           fmt(" and %.4f Hz", at0[1]) + " (" + pct(at0[0], p6) + ", " + pct(at0[1], p7) + ")";
  const bool at0_ok = std::abs(at0[0] / p6 - 1) <= 0.01 && std::abs(at0[1] / p7 - 1) <= 0.01;
  const bool varies = (hi[0] - lo[0]) / at0[0] > 0.05;
  f.verdict = std::string(at0_ok && varies ? "reproduced" : "differs") + ": the first bending frequency moves by " +
              fmt("%.0f %%", (hi[0] - lo[0]) / at0[0] * 100) + " of its 0-deg value over the roll range" +
              (at0_ok ? " and the 0-deg values match Table 4 within 1 %" : "") + "; the paper's curve is not tabulated, so only its ends and trend compare";
  f.scenario = "stability/fig9-bending-frequencies";
  f.view = "Stability, Fig. 9 panel";
  f.images = {"img/figures/fig9.png"};
  return f;
}

std::vector<Figure> fig10() {
  const json& f10 = paper_values().at("stability_fig10");
  const double from = f10.at("zB2_stable_roll_range_deg")[0], to = f10.at("zB2_stable_roll_range_deg")[1];
  std::vector<Figure> out;
  StableRanges el[3], def[3];
  for (int i = 0; i < 3; ++i) {
    el[i] = fig10_stable_ranges(fig10_joint_z(i), "elastic-only");
    def[i] = fig10_stable_ranges(fig10_joint_z(i), "preloaded");
  }
  const char* claims[3] = {"the first two modes are unstable at 0 deg; one mode (the free yaw) is always marginally stable",
                           "stable for -35 < roll < 20 deg", "an even wider stable range than z_B2 (z_B3 not given)"};
  for (int i = 0; i < 3; ++i) {
    Figure f;
    const char letter = char('a' + i);
    f.id = std::string("Fig. 10") + letter;
    f.title = std::string("First three eigenvalues vs roll angle, ") + (i < 2 ? fmt("z_B%.0f", i + 1.0) + fmt(" = %.6f ft", fig10_joint_z(i)) : fmt("our z_B3 = %.3f ft", fig10_joint_z(i)));
    f.claim = claims[i];
    if (i == 1) f.claim = fmt("stable for %.0f", from) + fmt(" < roll < %.0f deg", to);
    f.ours = "stiffness = elastic-only (Eq. 13b read literally, the scenario): " + stable_ranges_text(el[i]) + "; default (preloaded K_A): " +
             stable_ranges_text(def[i]);
    bool el_ok = false, def_ok = false;
    std::string why;
    if (i == 0) {
      el_ok = el[0].unstable_at_0 == 2;
      def_ok = def[0].unstable_at_0 == 2;
      why = "two unstable plane modes at 0 deg with the elastic-only stiffness; the default preloaded matrix is at most neutral at 0 deg (it stiffens the appendage), so its z_B1 is stable on one side";
    } else if (i == 1) {
      const auto e = range_at_0(el[1]), d = range_at_0(def[1]);
      el_ok = std::abs(e.first - from) <= 5 && std::abs(e.second - to) <= 5;
      def_ok = std::abs(d.first - from) <= 5 && std::abs(d.second - to) <= 5;
      why = "the elastic-only range ends within 5 deg of the paper's (" + fmt("%+.0f", e.first - from) + fmt(", %+.0f deg", e.second - to) +
            "); the default's is wider (" + fmt("%+.0f", d.first - from) + fmt(", %+.0f deg", d.second - to) + ")";
    } else {
      auto width = [](const StableRanges& r) { const auto g = range_at_0(r); return g.second - g.first; };
      el_ok = width(el[2]) > width(el[1]);
      def_ok = width(def[2]) > width(def[1]);
      why = fmt("wider than z_B2 by %.0f deg", width(el[2]) - width(el[1])) + " (elastic-only), " + fmt("%.0f deg", width(def[2]) - width(def[1])) +
            " (default); the paper gives neither z_B3 nor its range";
    }
    f.verdict = std::string(el_ok ? "reproduced" : "differs") + " with the paper's reading (elastic-only); " + (def_ok ? "also" : "differs") +
                " with the default: " + why;
    f.scenario = std::string("stability/fig10") + letter + (i == 0 ? "-zB1" : i == 1 ? "-zB2" : "-zB3");
    f.view = "Stability, Fig. 10 panel, stiffness elastic-only";
    f.images = {std::string("img/figures/fig10") + letter + ".png"};
    out.push_back(f);
  }
  return out;
}

Figure fig11() {
  const json& paper = paper_values().at("maneuver");
  const double ptf = paper.at("maneuver_ends_s");
  const json& plan = scenario_run("maneuver-plan/fig11-20deg-roll");
  const json& cmd = report_run({{"kind", "maneuver-plan"}, {"params", {{"moment_bound", "command"}}}});
  const double tf = plan.at("final_time_s"), tc = plan.at("continuous").at("final_time_s"), tcmd = cmd.at("final_time_s");
  Figure f;
  f.id = "Fig. 11";
  f.title = fmt("Maneuver strategy for %.0f-deg roll", paper.at("angle_deg").get<double>()) + fmt(" with M_max = %.0f ft lb", paper.at("M_max_ft_lb").get<double>());
  f.claim = "minimum-time bang-bang roll smoothed by the first-order actuator; continuous and discrete switching differ perceptibly only at the "
            "switching states; the maneuver ends at " + fmt("%.2f s", ptf);
  f.ours = fmt("ends at %.3f s", tf) + " with 0.05-s sampling (" + pct(tf, ptf) + fmt("), %.3f s continuous; ", tc) +
           fmt("%.3f s when M_max bounds the command", tcmd);
  f.verdict = std::string(std::abs(tf / ptf - 1) <= 0.02 ? "reproduced" : "differs") + " in the end time: the paper's " + fmt("%.2f s", ptf) +
              " lies between our two readings of M_max (the actuator's steady output and the command bound), and its sampling is not given; "
              "the shape (three smoothed switchings, sampled and continuous nearly equal, " + fmt("%.3f s apart", std::abs(tf - tc)) + ") is reproduced";
  f.scenario = "maneuver-plan/fig11-20deg-roll";
  f.view = "Maneuver, Fig. 11 panels a-d";
  f.images = {"img/figures/fig11.png"};
  return f;
}

std::vector<Figure> maneuver_figures() {
  const json& paper = paper_values().at("maneuver");
  const double angle = paper.at("angle_deg");
  const ManeuverResult& corrected = scenario_maneuver("maneuver/fig12a-rigid-gravity-correction");
  const ManeuverResult& none = scenario_maneuver("maneuver/fig12b-no-correction");
  const ManeuverResult& natural = scenario_maneuver("maneuver/fig12c-natural-control");
  const ManeuverResult& shape = scenario_maneuver("maneuver/fig14-shape-control");
  const ManeuverResult& both = scenario_maneuver("maneuver/fig15-shape-and-natural");
  const ManeuverResult& sched = scenario_maneuver("maneuver/fig16-gain-schedule");
  const ManeuverResult& disc = scenario_maneuver("maneuver/fig16-discrete-actuators");
  std::vector<Figure> out;
  auto fig = [&](std::string id, std::string title, std::string claim, std::string ours, std::string verdict, std::string scenario, std::string view,
                 std::vector<std::string> images) {
    out.push_back({std::move(id), std::move(title), std::move(claim), std::move(ours), std::move(verdict), "maneuver/" + scenario, std::move(view), std::move(images)});
  };
  const std::string lapse = "Maneuver, 3D time-lapse, \"Overlay all\", FACT 1";
  // Fig. 12: time-lapse plots.
  const double e12a = deg(corrected.summary.rotation_error_at_end.x());
  fig("Fig. 12a", "Time-lapse, rigid-body maneuver moments with the gravity correction", "the rigid assumption overcompensates gravity: errors of the order of the maneuver angle itself",
      fmt("roll error at 8 s: %.1f deg", e12a) + fmt(" (maneuver %.0f deg)", angle),
      std::string(std::abs(e12a) > 0.5 * angle ? "reproduced" : "differs") + ": the error is of the order of the maneuver angle",
      "fig12a-rigid-gravity-correction", lapse, {"img/figures/fig12a.png"});
  const double e12b = deg(none.summary.rotation_error_at_maneuver_end.x()), e12b8 = deg(none.summary.rotation_error_at_end.x());
  fig("Fig. 12b", "Time-lapse, no gravity correction, no vibration control", "little rigid-body error, but a large deformation of the appendage under gravity",
      fmt("roll error at the maneuver's end %.2f deg", e12b) + fmt(", at 8 s %.1f deg (swinging back, period ~30 s)", e12b8),
      std::string(std::abs(e12b) < 0.2 * angle ? "reproduced" : "differs") +
          " at the maneuver's end; after it the uncorrected gravity swings the shuttle back (the text does not say how far by 8 s)",
      "fig12b-no-correction", lapse, {"img/figures/fig12b.png"});
  const double hn = std::abs(none.summary.hub_rotation_x_at_end), hc = std::abs(natural.summary.hub_rotation_x_at_end),
               hb = std::abs(both.summary.hub_rotation_x_at_end);
  fig("Fig. 12c", "Time-lapse, natural control", "the appendage still lags its desired position, though the error has been reduced (a steady error from gravity)",
      fmt("hub x_O rotation at 8 s %.4f rad", hc) + fmt(" (no control: %.4f rad)", hn),
      std::string(hc < hn && hc > 0.1 * hn ? "reproduced" : "differs") + fmt(": the lag is reduced to %.0f %% and remains", hc / hn * 100),
      "fig12c-natural-control", lapse, {"img/figures/fig12c.png"});
  fig("Fig. 12d", "Time-lapse, shape and natural control", "excellent performance", fmt("hub x_O rotation at 8 s %.2e rad", hb) + fmt(" (%.1e of no control)", hb / hn),
      std::string(hb < 0.05 * hn ? "reproduced" : "differs") + ": the appendage holds its shape at the new attitude", "fig15-shape-and-natural", lapse,
      {"img/figures/fig12d.png"});
  // Fig. 13: energy.
  const int mode = paper.at("mainly_excited_mode_fig13a");
  const double fe = natural.summary.final_energy / none.summary.final_energy, pe = natural.summary.peak_energy / none.summary.peak_energy;
  fig("Fig. 13", "Energy during the 20-deg roll maneuver, a) no control, b) natural control",
      "a) the mode mainly excited is the second flexible mode, mode " + std::to_string(mode) + "; b) natural control reduces both the fluctuations during the maneuver and the steady energy level",
      "a) dominant mode " + std::to_string(none.summary.dominant_mode) + fmt("; b) / a): energy at 8 s %.2e", fe) + fmt(", peak %.3f", pe),
      std::string(none.summary.dominant_mode == mode && fe < 1 && pe < 1 ? "reproduced" : "differs") + ": same mode, both reduced",
      "fig12b-no-correction, maneuver/fig12c-natural-control", "Maneuver, energy plot, runs fig12b and fig12c", {"img/figures/fig13.png"});
  // Fig. 14: shape control alone.
  const double rise = post_maneuver_energy_rise(shape.history);
  fig("Fig. 14a", "Distributed shape control opposing gravity, energy",
      "the energy fluctuates but the mean level rises only slightly; \"without vibration control, the system is actually unstable\"",
      fmt("mean vibration energy, second half of 4.4-8 s / first half: %.3f", rise),
      std::string(rise > 1 ? "partly reproduced" : "differs") +
          ": the slight rise is there, the instability is not: with every stiffness reading we tried, frozen in time, the held 20-deg attitude "
          "stays stable (docs/validation.md, Fig. 10 section), so nothing here shows the slight rise to be a growth (a time-varying run with the elastic-only stiffness was not made)",
      "fig14-shape-control", "Maneuver, energy plot", {"img/figures/fig14a.png"});
  const double pm = paper.at("shape_control_steady_moment_ft_lb"), m = shape.summary.steady_shuttle_moment_x;
  double mm = 0;
  for (Eigen::Index i = 0; i < shape.history.maneuver_moment.cols(); ++i) mm = std::max(mm, std::abs(shape.history.maneuver_moment(0, i)));
  fig("Fig. 14b", "Command moments on the shuttle", fmt("the shape control moment dwarfs the maneuver moment; a steady moment of about %.0f ft lb", pm),
      fmt("steady %.1f ft lb", m) + " (" + pct(m, pm) + fmt("); the maneuver moment peaks at %.1f ft lb", mm),
      std::string(std::abs(m / pm - 1) <= 0.1 && std::abs(m) > 2 * mm ? "reproduced" : "differs") + ": within 10 % of the paper's steady moment, several times the maneuver moment",
      "fig14-shape-control", "Maneuver, shuttle moment plot", {"img/figures/fig14b.png"});
  // Fig. 15: shape and natural control.
  const double f15 = both.summary.final_energy / none.summary.final_energy;
  double sd[3] = {0, 0, 0};
  {
    const std::size_t a = at_time(both.history, both.history.maneuver_end), e = both.history.t.size();
    for (int j = 0; j < 3; ++j) {
      double s = 0, s2 = 0;
      for (std::size_t i = a; i < e; ++i) s += both.history.hub_rotation(j, i), s2 += both.history.hub_rotation(j, i) * both.history.hub_rotation(j, i);
      const double n = double(e - a);
      sd[j] = std::sqrt(std::max(0.0, s2 / n - (s / n) * (s / n)));
    }
  }
  fig("Fig. 15a", "Distributed shape and natural control, energy", "excellent performance: the antenna rotations are virtually nullified soon after the maneuver",
      fmt("energy at 8 s / no control: %.1e", f15) + fmt(" (%.2e ft lb)", both.summary.final_energy),
      std::string(f15 < 0.1 ? "reproduced" : "differs") + ": the vibration energy is nearly gone by 8 s", "fig15-shape-and-natural", "Maneuver, energy plot",
      {"img/figures/fig15a.png"});
  fig("Fig. 15b", "Rotation of the antenna hub in the x_O direction", "the most active of the antenna's vibrational rotations is that about x_O",
      fmt("hub rotation after the maneuver, standard deviation x/y/z: %.2e", sd[0]) + fmt(" / %.2e", sd[1]) + fmt(" / %.2e rad", sd[2]),
      std::string(sd[0] >= sd[1] && sd[0] >= sd[2] ? "reproduced" : "differs") + ": x_O is the most active axis", "fig15-shape-and-natural",
      "Maneuver, hub rotation plot", {"img/figures/fig15b.png"});
  // Fig. 16: the gain schedule.
  const double below = paper.at("gain_schedule").at("steady_error_ratio_after_2s_below");
  const double rs = steady_hub_ratio(sched.history), rn = steady_hub_ratio(both.history), rd = steady_hub_ratio(disc.history);
  auto slope = [](const ManeuverHistory& h, double a, double b) {
    return (h.modal_effort[at_time(h, b)] - h.modal_effort[at_time(h, a)]) / (h.t[at_time(h, b)] - h.t[at_time(h, a)]);
  };
  const double s0 = slope(sched.history, 4.5, 5.0), s1 = slope(sched.history, 5.0, 5.5);
  const double sn = slope(both.history, 5.0, 7.0), ss = slope(sched.history, 5.0, 7.0);
  const std::string runs16 = "fig16-gain-schedule, maneuver/fig15-shape-and-natural, maneuver/fig16-discrete-actuators";
  fig("Fig. 16a", "Projected control with R decreasing from t = 5.0 s, energy", "(the energy plot; the text states no number for it)",
      fmt("energy at 8 s %.2e ft lb", sched.summary.final_energy) + fmt(" (without the schedule %.2e)", both.summary.final_energy), "shown: no claim to test",
      runs16, "Maneuver, energy plot, runs fig16, fig15 and fig16-discrete", {"img/figures/fig16a.png"});
  fig("Fig. 16b", "Modal control effort", "a considerable effort for shape control; the slope increases at t = 5.0 s with the gains",
      fmt("effort rate (d/dt of the integral of f^T f) 4.5-5 s %.4g", s0) + fmt(", 5-5.5 s %.4g", s1) + fmt("; 5-7 s %.4g", ss) +
          fmt(" against %.4g without the schedule", sn),
      s1 > 1.05 * s0 ? fmt("reproduced: the rate rises by %.0f %% at 5 s", (s1 / s0 - 1) * 100)
                     : fmt("differs: the open-loop shape-control force dominates the effort; the schedule's added feedback changes its rate by %+.1f %%", (ss / sn - 1) * 100) +
                           ", too little for a visible kink at 5 s",
      runs16, "Maneuver, modal effort plot, runs fig16, fig15 and fig16-discrete", {"img/figures/fig16b.png"});
  fig("Fig. 16c", "Antenna vibrational rotation in x_O",
      fmt("the steady-state error is reduced by more than one-half within 2 s (ratio below %g)", below) + "; the paper's run used 23 discrete actuators",
      fmt("hub x_O, mean 6.5-7 s / 4.5-5 s: %.3f", rs) + fmt(" distributed (unscheduled %.3f); ", rn) + fmt("%.3f", rd) + " with the 19 discrete pairs, 24 modes",
      std::string(rs < below ? "reproduced" : "differs") + " with distributed actuators; " + (rd < below ? "also" : "differs") +
          " with the discrete ones (the paper's 23 actuators are 19 pairs we can place; their 24-mode spillover keeps a steady error)",
      runs16, "Maneuver, hub rotation plot, runs fig16, fig15 and fig16-discrete", {"img/figures/fig16c.png"});
  return out;
}

std::vector<Figure> all_figures() {
  std::vector<Figure> f = mode_figures();
  f.push_back(fig9());
  for (auto& x : fig10()) f.push_back(x);
  f.push_back(fig11());
  for (auto& x : maneuver_figures()) f.push_back(x);
  return f;
}

std::string verdict_word(const std::string& v) { return v.substr(0, v.find(':')); }

// "a, b" as "`a`, `b`".
std::string ticked(const std::string& list) {
  std::string out = "`";
  for (char c : list) out += c == ',' ? std::string("`,") : c == ' ' && out.back() == ',' ? std::string(" `") : std::string(1, c);
  return out + "`";
}

}  // namespace

std::vector<std::string> figures_report_images() {
  std::vector<std::string> out;
  for (const Figure& f : all_figures())
    for (const auto& i : f.images) out.push_back(i);
  return out;
}

std::string figures_report_markdown() {
  const std::vector<Figure> figs = all_figures();
  std::ostringstream md;
  md << "# Figures: the paper's Figs. 5-16 from the engine\n\n"
     << "Generated by `scole figures` from the engine (the named scenarios of GET /api/presets, the runs docs/validation.md\n"
     << "shares); do not edit. A test fails when this file is out of date or a picture is missing. The pictures are the\n"
     << "dashboard's, rendered in headless Chromium from the same scenarios by `scripts/update-figures.sh`\n"
     << "(tests/browser/figures.mjs). Units: ft, slug, lb, s. The paper's numbers: docs/reference/paper-values.json; the\n"
     << "tables (3-5) and the control checks: docs/validation.md.\n\n"
     << "| figure | paper's claim | ours | verdict | scenario |\n|---|---|---|---|---|\n";
  for (const Figure& f : figs)
    md << "| [" << f.id << "](#" << [&] {
      std::string a;
      for (char c : f.id)  // GitHub's heading anchor: lower case, punctuation dropped, spaces to '-'
        if (std::isalnum(static_cast<unsigned char>(c))) a += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        else if (c == ' ') a += '-';
      return a;
    }() << ") | " << f.claim << " | " << f.ours << " | " << verdict_word(f.verdict) << " | " << ticked(f.scenario) << " |\n";
  for (const Figure& f : figs) {
    md << "\n## " << f.id << "\n\n"
       << "*" << f.title << "*\n\n"
       << "- Paper: " << f.claim << ".\n"
       << "- Ours: " << f.ours << ".\n"
       << "- Verdict: **" << verdict_word(f.verdict) << "**" << f.verdict.substr(verdict_word(f.verdict).size()) << ".\n"
       << "- Scenario: " << ticked(f.scenario) << "; dashboard: " << f.view << ".\n\n";
    for (const auto& i : f.images) md << "![" << f.id << "](" << i << ")\n";
  }
  return md.str();
}

}  // namespace scole::api
