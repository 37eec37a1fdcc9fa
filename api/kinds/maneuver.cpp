// Job kinds "maneuver-plan" (the minimum-time rigid maneuver, Eq. 19, Fig. 11) and "maneuver"
// (the quasimodal simulation with shape and vibration control, Eqs. 14-32, Figs. 12-16).
#include <algorithm>
#include <chrono>
#include <cmath>

#include "api/cost.hpp"
#include "api/errors.hpp"
#include "api/geometry_json.hpp"
#include "api/job_kind.hpp"
#include "api/kinds/maneuver_params.hpp"
#include "api/kinds/maneuver_run.hpp"
#include "api/model_spec.hpp"
#include "api/validate.hpp"
#include "engine/common/errors.hpp"
#include "engine/model/lab_data.hpp"
#include "engine/sim/maneuver_simulation.hpp"

namespace scole::api {

namespace {

constexpr int kMaxPlanSamples = 5001, kMaxOutputSamples = 20001, kMaxSnapshots = 40, kMaxModes = 40;
constexpr double kMaxDuration = 60.0;
constexpr int kMaxScheduleLevels = 1000;
constexpr double kPaperManeuverEnd = 4.77, kPaperShapeMoment = -26.0;

// The number parameters, each declared once: normalize checks these, the schema shows them.
constexpr Range kInertia{1e-3, 1e6, 0, false, "slug ft^2"};
// Riccati weights: below 1e-6 the gains (~ 1/sqrt(R)) make the closed loop too stiff to integrate.
constexpr Range kWeightR{1e-6, 1e6, 0, false, "natural control weight (Eq. 24a)"};
constexpr Range kWeightQ{1e-6, 1e6, 0, false, "natural control state weight"};
constexpr Range kDecayRate{-1000, -1e-3, 0, false, "1/s, negative"};
constexpr Range kRealPole{-1000, -1e-3, 0, false, "1/s, negative"};
constexpr Range kScheduleStart{0, kMaxDuration, 0, false, "s"};
constexpr Range kScheduleRTo{1e-6, 1e6, 0, false, "final R, at most R"};
constexpr Range kScheduleDecrease{0.01, 0.99, 0, false, "fraction R drops per sample"};
constexpr Range kScheduleDt{1e-3, 1, 0, false, "s between R steps"};
constexpr Range kDuration{0.01, kMaxDuration, 0, false, "simulated time, s"};
constexpr Range kOutputDt{1e-3, 1, 0, false, "output sampling period, s"};
constexpr Range kSnapshotTime{0, kMaxDuration, 0, false, "s"};

Vector3d axis_of(const json& p) { return p.at("axis") == "pitch" ? Vector3d::UnitY() : Vector3d::UnitX(); }

json samples_json(const std::vector<ManeuverSample>& s) {
  json t = json::array(), th = json::array(), w = json::array(), al = json::array(), m = json::array(), c = json::array();
  for (const auto& x : s) {
    t.push_back(x.t);
    th.push_back(rad2deg(x.theta));
    w.push_back(rad2deg(x.omega));
    al.push_back(rad2deg(x.alpha));
    m.push_back(x.moment);
    c.push_back(x.command);
  }
  return {{"t_s", t}, {"theta_deg", th}, {"omega_deg_s", w}, {"alpha_deg_s2", al}, {"moment_ft_lb", m}, {"command_ft_lb", c}};
}

json normalize_plan(const json& spec) {
  if (spec.contains("model") && !spec.at("model").is_null()) {
    const ModelSpec model = parse_model(spec.at("model"));
    if (!model.is_lab) throw invalid_field("model", "the maneuver plan applies to the lab preset");
  }
  const json& p = params_of(spec);
  reject_unknown_keys(p, "params", {"angle_deg", "axis", "moment_max_ft_lb", "actuator_a", "actuator_b", "moment_bound",
                                    "instantaneous_actuator", "sample_dt_s", "inertia_slug_ft2", "samples"});
  json out;
  normalize_plan_params(p, out);
  out["samples"] = get_int(p, "samples", "params", 201, 2, kMaxPlanSamples);
  const bool inertia_given = p.contains("inertia_slug_ft2") && !p.at("inertia_slug_ft2").is_null();
  out["inertia_slug_ft2"] = inertia_given ? json(get_number(p, "inertia_slug_ft2", "params", 0, kInertia)) : json(nullptr);
  return {{"kind", "maneuver-plan"}, {"params", out}};
}

json run_plan(const json& spec, const ProgressFn& progress) {
  const json& p = spec.at("params");
  MinTimeManeuverSpec s = plan_spec(p);
  const Vector3d axis = axis_of(p);
  s.inertia = p.at("inertia_slug_ft2").is_null() ? axis.dot(lab::inertia_about_joint() * axis) : p.at("inertia_slug_ft2").get<double>();
  report_progress(progress, 0.1, "switching times");
  const MinTimeManeuver plan(s);
  const int n = p.at("samples");
  json out = {{"final_time_s", plan.final_time()}, {"switch_times_s", plan.switch_times()},
              {"rigid_bang_bang_time_s", plan.rigid_bang_bang_time()}, {"command_level_ft_lb", plan.command_level()},
              {"output_bound_ft_lb", plan.output_bound()}, {"inertia_slug_ft2", s.inertia},
              {"paper", {{"final_time_s", kPaperManeuverEnd}}}, {"samples", samples_json(plan.sample(n))}};
  const auto e = plan.terminal_error();
  out["terminal_error"] = {{"angle_rad", e.angle}, {"rate_rad_s", e.rate}, {"moment_ft_lb", e.moment}};
  if (s.sample_dt > 0) {  // Fig. 11 plots the continuous and the discrete switching together
    MinTimeManeuverSpec c = s;
    c.sample_dt = 0;
    const MinTimeManeuver cont(c);
    out["continuous"] = {{"final_time_s", cont.final_time()}, {"switch_times_s", cont.switch_times()},
                         {"samples", samples_json(cont.sample(n))}};
  }
  out["units"] = {{"time", "s"}, {"angle", "deg"}, {"moment", "ft lb"}, {"inertia", "slug ft^2"}};
  return out;
}

const std::vector<std::string> kControls = {"none", "natural", "pole-placement", "uniform-damping", "decentralized"};

json normalize_maneuver(const json& spec) {
  const ModelSpec model = parse_model(model_of(spec));
  if (!model.is_lab) throw invalid_field("model", "the maneuver simulation applies to the lab preset (a suspended structure)");
  const json& p = params_of(spec);
  reject_unknown_keys(p, "params", {"angle_deg", "axis", "moment_max_ft_lb", "actuator_a", "actuator_b", "moment_bound",
                                    "instantaneous_actuator", "sample_dt_s", "maneuver_actuation", "gravity_correction",
                                    "shape_control", "shape_reference", "time_varying_terms", "control", "controlled_modes", "rigid_body_modes",
                                    "R", "q", "decay_rate", "real_pole", "gain_schedule", "modes", "duration_s",
                                    "output_dt_s", "snapshot_times_s"});
  json out;
  normalize_plan_params(p, out);
  out["maneuver_actuation"] = get_choice(p, "maneuver_actuation", "params", "shuttle", {"shuttle", "distributed"});
  out["gravity_correction"] = get_bool(p, "gravity_correction", "params", false);
  out["shape_control"] = get_bool(p, "shape_control", "params", false);
  out["shape_reference"] = get_choice(p, "shape_reference", "params", "undeformed", {"undeformed", "premaneuver"});
  out["time_varying_terms"] = get_bool(p, "time_varying_terms", "params", true);
  out["control"] = get_choice(p, "control", "params", "none", {"none", "natural", "pole-placement", "uniform-damping", "decentralized"});
  out["modes"] = get_int(p, "modes", "params", 12, 1, kMaxModes);
  out["controlled_modes"] = get_int(p, "controlled_modes", "params", std::min(9, out["modes"].get<int>()), 0, out["modes"].get<int>());
  out["rigid_body_modes"] = get_int(p, "rigid_body_modes", "params", 5, 0, kMaxModes);
  const bool scheduled = p.contains("gain_schedule") && !p.at("gain_schedule").is_null();
  const json& g = scheduled ? require_object(p.at("gain_schedule"), "params.gain_schedule") : p;
  const double R_to = scheduled ? get_number(g, "R_to", "params.gain_schedule", 0.0005, kScheduleRTo) : 0;
  // R defaults to 0.01, or to the schedule's end when that is higher (a one-level schedule).
  out["R"] = get_number(p, "R", "params", std::max(0.01, R_to), kWeightR);
  out["q"] = get_number(p, "q", "params", 1.0, kWeightQ);
  out["decay_rate"] = get_number(p, "decay_rate", "params", -1.0, kDecayRate);
  out["real_pole"] = get_number(p, "real_pole", "params", -20.0, kRealPole);
  out["gain_schedule"] = nullptr;
  int schedule_levels = 0;
  if (scheduled) {
    reject_unknown_keys(g, "params.gain_schedule", {"start_s", "R_to", "decrease", "sample_dt_s"});
    if (out["control"] != "natural") throw invalid_field("params.gain_schedule", "lowers natural control's R: needs control = natural");
    json gs = {{"start_s", get_number(g, "start_s", "params.gain_schedule", 5.0, kScheduleStart)},
               {"R_to", R_to},
               {"decrease", get_number(g, "decrease", "params.gain_schedule", 0.1, kScheduleDecrease)},
               {"sample_dt_s", get_number(g, "sample_dt_s", "params.gain_schedule", 0.01, kScheduleDt)}};
    if (gs["R_to"].get<double>() > out["R"].get<double>()) throw invalid_field("params.gain_schedule.R_to", "must not exceed R");
    // Every level is a set of Riccati designs and a restart of the integrator: keep them few.
    const double levels = std::ceil(std::log(gs["R_to"].get<double>() / out["R"].get<double>()) / std::log(1 - gs["decrease"].get<double>()) - 1e-9) + 1;
    // Not finite when R_to / R underflows to 0 or 1 - decrease rounds to 1: unboundedly many
    // levels (and casting it to an integer would be undefined).
    if (!std::isfinite(levels) || levels > kMaxScheduleLevels)
      throw invalid_field("params.gain_schedule.decrease",
                          "too many gain levels (" +
                              (std::isfinite(levels) && levels < 1e9 ? std::to_string(static_cast<long>(levels)) : std::string("unbounded")) +
                              "; at most " + std::to_string(kMaxScheduleLevels) + ")");
    out["gain_schedule"] = gs;
    schedule_levels = static_cast<int>(levels);
  }
  out["duration_s"] = get_number(p, "duration_s", "params", 8.0, kDuration);
  out["output_dt_s"] = get_number(p, "output_dt_s", "params", 0.02, kOutputDt);
  if (out["duration_s"].get<double>() / out["output_dt_s"].get<double>() + 1 > kMaxOutputSamples)
    throw invalid_field("params.output_dt_s", "too many output samples (at most " + std::to_string(kMaxOutputSamples) + ")");
  json snaps = json::array({0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0});
  if (p.contains("snapshot_times_s")) {
    const json& s = p.at("snapshot_times_s");
    if (!s.is_array() || s.size() > kMaxSnapshots)
      throw invalid_field("params.snapshot_times_s", "must be an array of at most " + std::to_string(kMaxSnapshots) + " times");
    snaps = json::array();
    for (size_t i = 0; i < s.size(); ++i) {
      const std::string path = "params.snapshot_times_s[" + std::to_string(i) + "]";
      snaps.push_back(checked_number(s[i], path, kSnapshotTime));
    }
  }
  json kept = json::array();
  for (const auto& t : snaps)
    if (t.get<double>() <= out["duration_s"].get<double>() + 1e-9) kept.push_back(t);
  out["snapshot_times_s"] = kept;
  const int samples = static_cast<int>(std::floor(out["duration_s"].get<double>() / out["output_dt_s"].get<double>() + 1e-9)) + 1;
  enforce_budget(maneuver_cost(model, out["angle_deg"].get<double>(), out["modes"].get<int>(), samples,
                               static_cast<int>(kept.size()), schedule_levels));
  return {{"kind", "maneuver"}, {"model", model.normalized}, {"params", out}};
}

json xyz_json(const Eigen::MatrixXd& m) {
  json out;
  const char* names[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    std::vector<double> v(m.cols());
    for (int j = 0; j < m.cols(); ++j) v[j] = m(i, j);
    out[names[i]] = v;
  }
  return out;
}

json degrees_json(const Vector3d& rad) { return {rad2deg(rad.x()), rad2deg(rad.y()), rad2deg(rad.z())}; }

// The engine's summary (engine/sim/maneuver_summary.hpp), as the result's "summary".
json summary_json(const ManeuverSummary& s) {
  return {{"peak_energy", s.peak_energy}, {"peak_energy_time_s", s.peak_energy_time}, {"dominant_mode", s.dominant_mode},
          {"final_energy", s.final_energy}, {"rotation_error_deg_at_end", degrees_json(s.rotation_error_at_end)},
          {"rotation_error_deg_at_maneuver_end", degrees_json(s.rotation_error_at_maneuver_end)},
          {"hub_rotation_x_rad_at_end", s.hub_rotation_x_at_end}, {"steady_shuttle_moment_x_ft_lb", s.steady_shuttle_moment_x},
          {"paper_shape_control_moment_ft_lb", kPaperShapeMoment}, {"warnings", s.warnings}};
}

ManeuverSimulationSpec simulation_spec(const json& p) {
  ManeuverSimulationSpec s;
  s.plan = plan_spec(p);
  s.actuation = p.at("maneuver_actuation") == "distributed" ? ManeuverActuation::Distributed : ManeuverActuation::Shuttle;
  s.gravity_correction = p.at("gravity_correction");
  s.shape_control = p.at("shape_control");
  s.shape_reference = p.at("shape_reference") == "premaneuver" ? ManeuverSimulationSpec::ShapeReference::Premaneuver
                                                               : ManeuverSimulationSpec::ShapeReference::Undeformed;
  s.time_varying_terms = p.at("time_varying_terms");
  const std::string c = p.at("control");
  s.feedback.law = c == "natural"          ? FeedbackLaw::Natural
                   : c == "pole-placement" ? FeedbackLaw::PolePlacement
                   : c == "uniform-damping" ? FeedbackLaw::UniformDamping
                   : c == "decentralized"   ? FeedbackLaw::Decentralized
                                            : FeedbackLaw::None;
  s.feedback.controlled_modes = (c == "none" || c == "decentralized") ? 0 : p.at("controlled_modes").get<int>();
  s.feedback.rigid_body_modes = p.at("rigid_body_modes");
  s.feedback.R = p.at("R");
  s.feedback.q = p.at("q");
  s.feedback.rho = p.at("decay_rate");
  s.feedback.gamma = p.at("real_pole");
  if (!p.at("gain_schedule").is_null()) {
    const json& g = p.at("gain_schedule");
    GainSchedule gs;
    gs.t_start = g.at("start_s");
    gs.R_from = s.feedback.R;
    gs.R_to = g.at("R_to");
    gs.decrease = g.at("decrease");
    gs.sample_dt = g.at("sample_dt_s");
    s.feedback.schedule = gs;
  }
  s.duration = p.at("duration_s");
  s.output_dt = p.at("output_dt_s");
  return s;
}

}  // namespace

ManeuverSimulation simulate_maneuver_spec(const json& spec, const ProgressFn& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  const ModelSpec model = parse_model(spec.at("model"));
  const json& p = spec.at("params");
  ManeuverSimulation out;
  // The paper neglects the cable's mass for the maneuver (Sec. IX.B): the mass matrix is constant.
  out.lab = build_lab_case(LabCase::MasslessCable, model.lab, model.system, 0.0, model.joint_placement);
  out.system = std::make_unique<const FloatingSystem>(out.lab.structure, out.lab.options);
  QuasimodalSetup& qs = out.setup;
  qs.modal = out.lab.modal;
  qs.modal.eigen.count = p.at("modes");
  qs.modal.eigen.method = model.eigen_method;
  qs.axis = axis_of(p);
  const double angle = deg2rad(p.at("angle_deg").get<double>());
  qs.theta_from = std::min(0.0, angle);
  qs.theta_to = std::max(0.0, angle);
  auto sub = [&](double from, double to) {
    return ProgressFn([=](double f, std::string_view stage) { return !progress || progress(from + (to - from) * f, stage); });
  };
  out.model = std::make_unique<const QuasimodalModel>(*out.system, qs, sub(0.0, 0.25));
  const auto t1 = std::chrono::steady_clock::now();
  out.spec = simulation_spec(p);
  out.result = simulate_maneuver(*out.model, out.spec, sub(0.25, 0.98));
  const auto t2 = std::chrono::steady_clock::now();
  out.model_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
  out.integration_ms = std::chrono::duration<double, std::milli>(t2 - t1).count();
  return out;
}

namespace {

json run_maneuver(const json& spec, const ProgressFn& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  const json& p = spec.at("params");
  const ManeuverSimulation ms = simulate_maneuver_spec(spec, progress);
  const ManeuverResult& r = ms.result;
  if (!r.summary.completed()) throw NumericalError(r.summary.message);
  const FloatingSystem& fs = *ms.system;
  const QuasimodalModel& qm = *ms.model;
  const QuasimodalSetup& qs = ms.setup;
  const ManeuverSimulationSpec& sim = ms.spec;
  const ManeuverHistory& h = r.history;

  const int k = qm.size(), n = static_cast<int>(h.t.size());
  json modal_energy = json::array();
  for (int i = 0; i < n; ++i) modal_energy.push_back(std::vector<double>(h.modal_energy.col(i).data(), h.modal_energy.col(i).data() + k));
  json theta = json::array();
  for (double x : h.theta) theta.push_back(rad2deg(x));
  json out = {{"time_s", h.t}, {"theta_deg", theta}, {"energy", h.energy}, {"kinetic_energy", h.kinetic_energy}, {"modal_energy", modal_energy},
              {"hub_rotation_rad", xyz_json(h.hub_rotation)}, {"shuttle_moment_ft_lb", xyz_json(h.shuttle_moment)},
              {"maneuver_moment_ft_lb", xyz_json(h.maneuver_moment)}, {"modal_effort", h.modal_effort}};
  if (!h.R.empty()) out["R"] = h.R;
  const Eigen::VectorXd freqs = qm.frequencies_hz();
  const std::vector<double> f(freqs.data(), freqs.data() + k);
  out["modes"] = {{"frequencies_hz", f}, {"count", k}};
  json gains = json::array();
  for (const auto& g : h.gains) gains.push_back({{"g1", g[0]}, {"g2", g[1]}, {"g3", g[2]}});
  out["gains"] = gains;
  out["maneuver"] = {{"final_time_s", h.maneuver_end}, {"paper_final_time_s", kPaperManeuverEnd},
                     {"inertia_slug_ft2", qs.axis.dot(qm.inertia_about_joint() * qs.axis)}};
  out["summary"] = summary_json(r.summary);

  // Time-lapse (Fig. 12): the perturbation's nodal shape at the requested times (body axes).
  json snaps = json::array();
  for (const auto& ts : p.at("snapshot_times_s")) {
    const int i = std::clamp(static_cast<int>(std::round(ts.get<double>() / sim.output_dt)), 0, n - 1);
    const Eigen::VectorXd x = qm.modes() * (h.u.col(i) - qm.static_deflection());  // from the premaneuver state
    snaps.push_back({{"t_s", h.t[i]}, {"theta_deg", rad2deg(h.theta[i])}, {"shape", nodal_json(fs.nodal_shape(qm.equilibrium(), x))}});
  }
  out["snapshots"] = snaps;
  out["static_deflection"] = nodal_json(fs.nodal_deflection(qm.equilibrium()));
  write_geometry(out, fs);
  out["solver"] = {{"integrator", "CVODE Adams"}, {"steps", h.stats.steps}, {"rhs_evaluations", h.stats.rhs_evaluations}};
  out["timing_ms"] = {{"model", ms.model_ms}, {"integration", ms.integration_ms},
                      {"total", std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count()}};
  out["units"] = {{"time", "s"}, {"angle", "deg"}, {"energy", "ft lb (mass-normalised modes; from the undeformed structure, so it starts at the static deflection's)"}, {"moment", "ft lb, body axes"},
                  {"rotation", "rad, body axes, from the undeformed structure at the commanded attitude"}, {"modal_effort", "integral of |f|^2 dt, modal units"}};
  report_progress(progress, 1.0, "done");
  return out;
}

json maneuver_schema() {
  json props = plan_params_schema();
  props["maneuver_actuation"] = {{"type", "string"}, {"enum", {"shuttle", "distributed"}}, {"default", "shuttle"},
                                 {"description", "shuttle: Eq. 7 moment on the shuttle only; distributed: Eq. 12 forces cancel the inertial loads"}};
  props["gravity_correction"] = {{"type", "boolean"}, {"default", false}, {"description", "maneuver moments offset the rigid-body gravity torque (Fig. 12a)"}};
  props["shape_control"] = {{"type", "boolean"}, {"default", false}, {"description", "open-loop distributed force opposing the change of gravity (Figs. 14, 15)"}};
  props["shape_reference"] = {{"type", "string"}, {"enum", {"undeformed", "premaneuver"}}, {"default", "undeformed"},
                              {"description", "undeformed: total structural shape control (the whole gravity load cancelled); premaneuver: only its change, keeping the premaneuver deflection"}};
  props["time_varying_terms"] = {{"type", "boolean"}, {"default", true}, {"description", "Gbar(t), Kbar(t) of Eq. 17"}};
  props["control"] = {{"type", "string"}, {"enum", kControls}, {"default", "none"}, {"description", "vibration control: modal (Eqs. 20-32) or decentralized collocated with the paper's actuators (Eq. 34; its list names 19 of the 23 it mentions)"}};
  props["modes"] = {{"type", "integer"}, {"minimum", 1}, {"maximum", kMaxModes}, {"default", 12}, {"description", "premaneuver modes simulated"}};
  props["controlled_modes"] = {{"type", "integer"}, {"minimum", 0}, {"default", 9}, {"description", "the lowest modes under feedback"}};
  props["rigid_body_modes"] = {{"type", "integer"}, {"minimum", 0}, {"default", 5}, {"description", "lowest modes weighted q (not q w^2) by natural control"}};
  props["R"] = number_schema(kWeightR, 0.01, "default 0.01, or gain_schedule.R_to when higher");
  props["q"] = number_schema(kWeightQ, 1.0, "natural control: q_r = q w_r^2 (elastic), q (rigid-body)");
  props["decay_rate"] = number_schema(kDecayRate, -1.0, "rho of Eqs. 27, 32");
  props["real_pole"] = number_schema(kRealPole, -20.0, "gamma of Eq. 27 (pole placement)");
  props["gain_schedule"] = {{"type", {"object", "null"}}, {"default", nullptr},
                            {"description", "Fig. 16: {start_s 5, R_to 0.0005, decrease 0.1, sample_dt_s 0.01}; natural control only"},
                            {"properties",
                             {{"start_s", number_schema(kScheduleStart, 5.0)},
                              {"R_to", number_schema(kScheduleRTo, 0.0005)},
                              {"decrease", number_schema(kScheduleDecrease, 0.1)},
                              {"sample_dt_s", number_schema(kScheduleDt, 0.01)}}}};
  props["duration_s"] = number_schema(kDuration, 8);
  props["output_dt_s"] = number_schema(kOutputDt, 0.02);
  props["snapshot_times_s"] = {{"type", "array"}, {"items", number_schema(kSnapshotTime)}, {"maxItems", kMaxSnapshots}, {"default", {0, 1, 2, 3, 4, 5, 6, 8}}};
  json scen = json::array({
      {{"name", "fig12a-rigid-gravity-correction"}, {"summary", "maneuver moments with the rigid-body gravity correction, no vibration control"}, {"params", {{"gravity_correction", true}}}},
      {{"name", "fig12b-no-correction"}, {"summary", "maneuver without gravity correction, no vibration control (Fig. 13a)"}, {"params", json::object()}},
      {{"name", "fig12c-natural-control"}, {"summary", "maneuver + natural control R = 0.01, q = 1, nine modes (Fig. 13b)"}, {"params", {{"control", "natural"}}}},
      {{"name", "fig14-shape-control"}, {"summary", "maneuver + open-loop shape control, no vibration control"}, {"params", {{"shape_control", true}}}},
      {{"name", "fig15-shape-and-natural"}, {"summary", "maneuver + shape + natural control (Figs. 12d, 15)"}, {"params", {{"shape_control", true}, {"control", "natural"}}}},
      {{"name", "fig16-gain-schedule"}, {"summary", "shape + natural control, R lowered 10 % per sample from 0.01 to 0.0005 from t = 5 s"},
       {"params", {{"shape_control", true}, {"control", "natural"}, {"gain_schedule", {{"start_s", 5.0}, {"R_to", 0.0005}, {"decrease", 0.1}, {"sample_dt_s", 0.01}}}}}},
      {{"name", "uniform-damping"}, {"summary", "shape control + uniform damping (Eq. 32), rho = -1/s"}, {"params", {{"shape_control", true}, {"control", "uniform-damping"}}}},
      {{"name", "decentralized"}, {"summary", "shape control + decentralized collocated control (Eq. 34) with the paper's 19 listed actuators, rho = -1/s"},
       {"params", {{"shape_control", true}, {"control", "decentralized"}}}},
      {{"name", "pole-placement"}, {"summary", "shape control + pole placement (Eq. 29), rho = -1/s, gamma = -20/s (faster than the actuator; gamma = a gives uniform damping)"}, {"params", {{"shape_control", true}, {"control", "pole-placement"}}}}});
  return {{"type", "object"}, {"properties", props}, {"x-scenarios", scen}};
}

}  // namespace

JobKind maneuver_plan_job_kind() {
  JobKind k;
  k.name = "maneuver-plan";
  k.summary = "Minimum-time single-axis rigid maneuver with first-order actuators (Eq. 19, Fig. 11)";
  k.normalize = normalize_plan;
  k.run = run_plan;
  json props = plan_params_schema();
  props["inertia_slug_ft2"] = number_schema(kInertia, nullptr, "moment of inertia about the axis; null (default): the paper's I_B");
  props["inertia_slug_ft2"]["type"] = {"number", "null"};
  props["inertia_slug_ft2"]["default"] = nullptr;
  props["samples"] = {{"type", "integer"}, {"minimum", 2}, {"maximum", kMaxPlanSamples}, {"default", 201}};
  k.params_schema = {{"type", "object"}, {"properties", props},
                     {"x-scenarios", json::array({{{"name", "fig11-20deg-roll"}, {"summary", "20-deg roll, M_max = 5 ft lb, a = -10, b = 1, continuous and 0.05 s sampling"},
                                                   {"params", {{"sample_dt_s", 0.05}}}}})}};
  return k;
}

JobKind maneuver_job_kind() {
  JobKind k;
  k.name = "maneuver";
  k.summary = "20-deg roll of the laboratory structure: quasimodal equations with shape and vibration control (Figs. 12-16)";
  k.normalize = normalize_maneuver;
  k.run = run_maneuver;
  k.params_schema = maneuver_schema();
  return k;
}

}  // namespace scole::api
