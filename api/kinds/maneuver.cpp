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
#include "api/model_body.hpp"
#include "api/model_spec.hpp"
#include "api/node_ref.hpp"
#include "api/param_table.hpp"
#include "api/reference.hpp"
#include "api/validate.hpp"
#include "engine/common/errors.hpp"
#include "engine/model/lab_data.hpp"
#include "engine/sim/maneuver_simulation.hpp"

namespace scole::api {

namespace {

constexpr int kMaxPlanSamples = 5001, kMaxOutputSamples = 20001, kMaxSnapshots = 40, kMaxModes = 40;
constexpr double kMaxDuration = 60.0;
constexpr int kMaxScheduleLevels = 1000;
// The paper's values (Sec. IX.D, Fig. 14b), from docs/reference/paper-values.json.
const double kPaperManeuverEnd = paper_values().at("maneuver").at("maneuver_ends_s").get<double>();
const double kPaperShapeMoment = paper_values().at("maneuver").at("shape_control_steady_moment_ft_lb").get<double>();

// The number ranges of the parameter tables below.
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

// "maneuver-plan": the plan's parameters, the inertia (null: the model's I_B) and the output samples.
const ParamTable<MinTimeManeuverSpec>& maneuver_plan_params() {
  using S = MinTimeManeuverSpec;
  static const ParamTable<S> table = [] {
    ParamTable<S> t = plan_params();
    t.number("inertia_slug_ft2", kInertia, std::nullopt, "slug ft^2", "moment of inertia about the axis; null (default): the paper's I_B",
             &S::inertia)
        .null_by_default();
    t.integer("samples", 2, kMaxPlanSamples, 201, "", "");
    return t;
  }();
  return table;
}

// Fig. 16's schedule of natural control's R.
const ParamTable<GainSchedule>& gain_schedule_params() {
  using S = GainSchedule;
  static const ParamTable<S> table = [] {
    ParamTable<S> t;
    t.number("start_s", kScheduleStart, 5.0, "s", "", &S::t_start);
    t.number("R_to", kScheduleRTo, 0.0005, "", "", &S::R_to);
    t.number("decrease", kScheduleDecrease, 0.1, "", "", &S::decrease);
    t.number("sample_dt_s", kScheduleDt, 0.01, "s", "", &S::sample_dt);
    return t;
  }();
  return table;
}

// "maneuver": the plan's parameters, then the simulation's, bound to ManeuverSimulationSpec.
const ParamTable<ManeuverSimulationSpec>& maneuver_params() {
  using S = ManeuverSimulationSpec;
  using Reference = ManeuverSimulationSpec::ShapeReference;
  static const ParamTable<S> table = [] {
    ParamTable<S> t;
    t.include(plan_params(), &S::plan);
    t.choice<ManeuverActuation>("maneuver_actuation", {{"shuttle", ManeuverActuation::Shuttle}, {"distributed", ManeuverActuation::Distributed}},
                                "shuttle", "shuttle: Eq. 7 moment on the shuttle only; distributed: Eq. 12 forces cancel the inertial loads",
                                &S::actuation);
    t.boolean("gravity_correction", false, "maneuver moments offset the rigid-body gravity torque (Fig. 12a)", &S::gravity_correction);
    t.boolean("shape_control", false, "open-loop distributed force opposing the change of gravity (Figs. 14, 15)", &S::shape_control);
    t.choice<Reference>("shape_reference", {{"undeformed", Reference::Undeformed}, {"premaneuver", Reference::Premaneuver}}, "undeformed",
                        "undeformed: total structural shape control (the whole gravity load cancelled); premaneuver: only its change, "
                        "keeping the premaneuver deflection",
                        &S::shape_reference);
    t.boolean("time_varying_terms", true, "Gbar(t), Kbar(t) of Eq. 17", &S::time_varying_terms);
    using Realization = ManeuverSimulationSpec::ActuatorRealization;
    t.choice<Realization>("actuator_realization", {{"distributed", Realization::Distributed}, {"discrete", Realization::Discrete}}, "distributed",
                          "how shape control and the modal laws act and sense (Fig. 16): distributed (modal forces and measurements); "
                          "discrete: through the paper's collocated actuator/sensor pairs (or `actuators`), modal forces realized by least "
                          "squares and modal estimates from the sensors, so that the modes they cannot reach get spillover",
                          &S::realization);
    t.choice<FeedbackLaw>("control",
                          {{"none", FeedbackLaw::None},
                           {"natural", FeedbackLaw::Natural},
                           {"pole-placement", FeedbackLaw::PolePlacement},
                           {"uniform-damping", FeedbackLaw::UniformDamping},
                           {"decentralized", FeedbackLaw::Decentralized}},
                          "none",
                          "vibration control: modal (Eqs. 20-32) or decentralized collocated with the paper's actuators (Eq. 34; its "
                          "list names 19 of the 23 it mentions)",
                          [](S& s) -> FeedbackLaw& { return s.feedback.law; });
    // The number of modes builds the quasimodal model, not the simulation spec: read by run.
    t.integer("modes", 1, kMaxModes, 12, "", "premaneuver modes simulated");
    t.integer("controlled_modes", 0, kMaxModes, 9, "", "the lowest modes under feedback: at most modes (without it: the default, or modes when fewer)",
              [](S& s) -> int& { return s.feedback.controlled_modes; });
    t.integer("rigid_body_modes", 0, kMaxModes, 5, "", "lowest modes weighted q (not q w^2) by natural control",
              [](S& s) -> int& { return s.feedback.rigid_body_modes; });
    t.number("R", kWeightR, 0.01, "", "without it: the default, or gain_schedule.R_to when that is higher", [](S& s) -> double& { return s.feedback.R; });
    t.number("q", kWeightQ, 1.0, "", "natural control: q_r = q w_r^2 (elastic), q (rigid-body)", [](S& s) -> double& { return s.feedback.q; });
    t.number("decay_rate", kDecayRate, -1.0, "1/s", "rho of Eqs. 27, 32", [](S& s) -> double& { return s.feedback.rho; });
    t.number("real_pole", kRealPole, -20.0, "1/s", "gamma of Eq. 27 (pole placement)", [](S& s) -> double& { return s.feedback.gamma; });
    t.object<GainSchedule>("gain_schedule", gain_schedule_params(),
                           "Fig. 16: R lowered from start_s by the fraction decrease every sample_dt_s down to R_to (defaults: the paper's); natural control only",
                           [](S& s) -> std::optional<GainSchedule>& { return s.feedback.schedule; });
    t.number("duration_s", kDuration, 8.0, "s", "", &S::duration);
    t.number("output_dt_s", kOutputDt, 0.02, "s", "", &S::output_dt);
    // Snapshots are the api's output (the time-lapse of Fig. 12), not the engine's: read by run.
    t.number_array("snapshot_times_s", kSnapshotTime, 0, kMaxSnapshots, json::array({0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0}), "s",
                   "times of the shape snapshots; those after duration_s are dropped");
    return t;
  }();
  return table;
}

Vector3d axis_of(const json& p) { return axis_vector(p.at("axis")); }

// ---- custom structures: the model's own inertia, actuators and output node on named nodes ----

// A custom model's maneuver needs its rigid body (free-floating or suspended).
void require_body(const ModelSpec& model, const char* kind) {
  if (model.is_lab) return;
  if (!model.custom.body)
    throw invalid_field("model.rigid_body", std::string(kind) + " slews a rigid body: this structure has none (it is " +
                                                support_name(support_of(model.custom)) + ")");
}

// The structure the maneuver simulates: the paper neglects the cable's mass (Sec. IX.B).
LabCaseModel maneuver_case(const ModelSpec& model) {
  if (model.is_lab) return build_lab_case(LabCase::MasslessCable, model.lab, model.system, 0.0, model.joint_placement);
  LabCaseModel m{massless_cable(model.custom), model.system, {}};
  m.modal.condense_massless_ground = model.custom.joint.has_value();
  return m;
}

// The floating part's inertia about the reference point (suspended: the joint; free-floating:
// by default the mass centre), as the maneuver's plant computes it.
Matrix3d model_inertia(const ModelSpec& model) {
  const LabCaseModel m = maneuver_case(model);
  const FloatingSystem fs(m.structure, m.options);
  const LinearSystem lin = fs.linearize(fs.solve_held(Matrix3d::Identity()));
  return Matrix3d(lin.M.toDense().block(lin.offset_rotation(), lin.offset_rotation(), 3, 3));
}

// The structure node references resolve against (the lab's tags or the custom node names).
Structure reference_structure(const ModelSpec& model) { return model.is_lab ? build_lab_structure(model.lab) : model.custom; }

// Nodes an actuator or the output may sit on: those of the members the rigid body carries.
bool carried_by_body(const Structure& s, int node) {
  if (s.joint && node == s.joint->ground_node) return false;
  for (const Member& m : s.members)
    if (m.group != "cable" && (m.from == node || m.to == node)) return true;
  return false;
}

// params.actuators: [{"type": "force" | "torque", "at": "joint" | node, "direction": "x" | "y" | "z"}].
json normalize_actuators(const json& a, const Structure& s) {
  const std::string path = "params.actuators";
  if (!a.is_array() || a.empty() || a.size() > 200) throw invalid_field(path, "must be an array of 1 to 200 actuators");
  json out = json::array();
  for (size_t i = 0; i < a.size(); ++i) {
    const std::string p = path + "[" + std::to_string(i) + "]";
    const json& e = require_object(a[i], p);
    reject_unknown_keys(e, p, {"type", "at", "direction"});
    for (const char* k : {"type", "at", "direction"})
      if (!e.contains(k)) throw invalid_field(p + "." + k, "missing");
    const std::string type = get_choice(e, "type", p, "force", {"force", "torque"});
    const std::string dir = get_choice(e, "direction", p, "x", {"x", "y", "z"});
    json at;
    if (e.at("at").is_string() && e.at("at").get<std::string>() == "joint") {
      at = "joint";
    } else {
      const int n = resolve_node_ref(e.at("at"), p + ".at", s);
      if (!carried_by_body(s, n)) throw invalid_field(p + ".at", "must be \"joint\" or a node of the members the rigid body carries");
      at = n;
    }
    out.push_back({{"type", type}, {"at", at}, {"direction", dir}});
  }
  return out;
}

std::vector<Actuator> actuators_of(const json& a) {
  std::vector<Actuator> out;
  for (const auto& e : a) {
    Actuator act;
    act.kind = e.at("type") == "torque" ? Actuator::Kind::Moment : Actuator::Kind::Force;
    act.location = e.at("at").is_string() ? std::string("joint") : "node:" + std::to_string(e.at("at").get<int>());
    act.direction = e.at("direction") == "y" ? 1 : e.at("direction") == "z" ? 2 : 0;
    out.push_back(act);
  }
  return out;
}

// The paper's actuator list needs the lab's node tags.
bool has_paper_actuator_nodes(const Structure& s) {
  for (const char* t : {"mast_base", "mast_tip", "hub", "vertex_3", "vertex_4", "vertex_5"})
    if (!s.node_tags.count(t)) return false;
  return true;
}

// The keys the parameter table does not see: a vector axis, actuators and the output node
// (normalized here, against the model's structure), taken out of `p` and returned.
json take_extras(json& p, const ModelSpec& model) {
  json extra = json::object();
  if (!p.is_object()) return extra;
  const json axis = take_vector_axis(p, "params.axis");
  if (!axis.is_null()) extra["axis"] = axis;
  const Structure s = reference_structure(model);
  if (p.contains("actuators")) {
    if (!p.at("actuators").is_null()) extra["actuators"] = normalize_actuators(p.at("actuators"), s);
    p.erase("actuators");
  }
  if (p.contains("output_node")) {
    if (!p.at("output_node").is_null()) {
      const int n = resolve_node_ref(p.at("output_node"), "params.output_node", s);
      if (!carried_by_body(s, n)) throw invalid_field("params.output_node", "must be a node of the members the rigid body carries");
      extra["output_node"] = n;
    }
    p.erase("output_node");
  }
  return extra;
}

// The normalized params as the table reads them (a vector axis named, the extras left out).
json table_view(const json& p) {
  json t = with_named_axis(p);
  t.erase("actuators");
  t.erase("output_node");
  return t;
}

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
  json p = params_of(spec);
  const json axis = take_vector_axis(p, "params.axis");
  json out = maneuver_plan_params().normalize(p);
  if (!axis.is_null()) out["axis"] = axis;
  if (spec.contains("model") && !spec.at("model").is_null()) {
    const ModelSpec model = parse_model(spec.at("model"));
    // A custom model's inertia about the axis is the plan's (the lab's normalized spec keeps no model: I_B is the paper's).
    if (!model.is_lab) {
      require_body(model, "the maneuver plan");
      return {{"kind", "maneuver-plan"}, {"model", model.normalized}, {"params", out}};
    }
  }
  return {{"kind", "maneuver-plan"}, {"params", out}};
}

json run_plan(const json& spec, const ProgressFn& progress) {
  const json& p = spec.at("params");
  MinTimeManeuverSpec s = plan_spec(with_named_axis(p));
  const Vector3d axis = axis_of(p);
  const bool custom = spec.contains("model");
  const Matrix3d I = custom ? model_inertia(parse_model(spec.at("model"))) : lab::inertia_about_joint();
  s.inertia = p.at("inertia_slug_ft2").is_null() ? axis.dot(I * axis) : p.at("inertia_slug_ft2").get<double>();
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
    out["sampled"] = {{"sample_dt_s", s.sample_dt}, {"sample_count", plan.sample_count()},
                      {"command_levels_ft_lb", plan.command_levels()}};
    MinTimeManeuverSpec c = s;
    c.sample_dt = 0;
    const MinTimeManeuver cont(c);
    out["continuous"] = {{"final_time_s", cont.final_time()}, {"switch_times_s", cont.switch_times()},
                         {"samples", samples_json(cont.sample(n))}};
  }
  out["units"] = {{"time", "s"}, {"angle", "deg"}, {"moment", "ft lb"}, {"inertia", "slug ft^2"}};
  if (custom) out["axis_vector"] = {axis.x(), axis.y(), axis.z()};
  return out;
}

json normalize_maneuver(const json& spec) {
  const ModelSpec model = parse_model(model_of(spec));
  require_body(model, "the maneuver");
  json p = params_of(spec);
  const json extra = take_extras(p, model);
  json out = maneuver_params().normalize(p);
  for (const auto& e : extra.items()) out[e.key()] = e.value();
  if (!model.is_lab) {
    // A free-floating structure has six rigid-body modes (three translations, three rotations).
    if (!p.contains("rigid_body_modes") && support_of(model.custom) == Support::FreeFloating) out["rigid_body_modes"] = 6;
    if (out["control"] == "decentralized" && !extra.contains("actuators") && !has_paper_actuator_nodes(model.custom))
      throw invalid_field("params.actuators", "decentralized control on this structure needs actuators (the paper's list names the lab's nodes)");
    if (out["actuator_realization"] == "discrete" && !extra.contains("actuators") && !has_paper_actuator_nodes(model.custom))
      throw invalid_field("params.actuators", "discrete actuators on this structure need actuators (the paper's list names the lab's nodes)");
  }
  if (extra.contains("actuators") && out["control"] != "decentralized" && out["actuator_realization"] != "discrete")
    throw invalid_field("params.actuators", "places the discrete actuators: needs control = decentralized or actuator_realization = discrete");
  // Rules across fields.
  const int modes = out["modes"];
  if (!p.contains("controlled_modes")) out["controlled_modes"] = std::min(out["controlled_modes"].get<int>(), modes);
  if (out["controlled_modes"].get<int>() > modes)
    throw invalid_field("params.controlled_modes", "must be at most modes (" + std::to_string(modes) + ")");
  int schedule_levels = 0;
  if (!out["gain_schedule"].is_null()) {
    const json& gs = out["gain_schedule"];
    // R defaults to 0.01, or to the schedule's end when that is higher (a one-level schedule).
    if (!p.contains("R")) out["R"] = std::max(out["R"].get<double>(), gs["R_to"].get<double>());
    if (out["control"] != "natural") throw invalid_field("params.gain_schedule", "lowers natural control's R: needs control = natural");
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
    schedule_levels = static_cast<int>(levels);
  }
  if (out["duration_s"].get<double>() / out["output_dt_s"].get<double>() + 1 > kMaxOutputSamples)
    throw invalid_field("params.output_dt_s", "too many output samples (at most " + std::to_string(kMaxOutputSamples) + ")");
  json kept = json::array();
  for (const auto& t : out["snapshot_times_s"])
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
  return {{"termination", s.completed() ? "completed" : "failed"}, {"message", s.message},
          {"peak_energy", s.peak_energy}, {"peak_energy_time_s", s.peak_energy_time}, {"dominant_mode", s.dominant_mode},
          {"final_energy", s.final_energy}, {"final_energy_from_undeformed", s.final_energy_from_undeformed},
          {"energy_round_off_ft_lb", kEnergyRoundOff * s.energy_scale}, {"moment_round_off_ft_lb", kMomentRoundOff * s.moment_scale},
          {"rotation_error_deg_at_end", degrees_json(s.rotation_error_at_end)},
          {"rotation_error_deg_at_maneuver_end", degrees_json(s.rotation_error_at_maneuver_end)},
          {"hub_rotation_x_rad_at_end", s.hub_rotation_x_at_end}, {"steady_shuttle_moment_x_ft_lb", s.steady_shuttle_moment_x},
          {"paper_shape_control_moment_ft_lb", kPaperShapeMoment}, {"warnings", s.warnings}};
}

ManeuverSimulationSpec simulation_spec(const json& p) {
  ManeuverSimulationSpec s = maneuver_params().spec(p);
  // Rules across fields: only the modal laws use controlled_modes; the schedule starts from R.
  if (s.feedback.law == FeedbackLaw::None || s.feedback.law == FeedbackLaw::Decentralized) s.feedback.controlled_modes = 0;
  if (s.feedback.schedule) s.feedback.schedule->R_from = s.feedback.R;
  return s;
}

}  // namespace

ManeuverSimulation simulate_maneuver_spec(const json& spec, const ProgressFn& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  const ModelSpec model = parse_model(spec.at("model"));
  const json& p = spec.at("params");
  ManeuverSimulation out;
  // The paper neglects the cable's mass for the maneuver (Sec. IX.B): the mass matrix is constant.
  out.lab = maneuver_case(model);
  out.system = std::make_unique<const FloatingSystem>(out.lab.structure, out.lab.options);
  QuasimodalSetup& qs = out.setup;
  qs.modal = out.lab.modal;
  qs.modal.eigen.count = p.at("modes");
  qs.modal.eigen.method = model.eigen_method;
  qs.axis = axis_of(p);
  if (p.contains("output_node")) qs.output_node = p.at("output_node").get<int>();
  const double angle = deg2rad(p.at("angle_deg").get<double>());
  qs.theta_from = std::min(0.0, angle);
  qs.theta_to = std::max(0.0, angle);
  auto sub = [&](double from, double to) {
    return ProgressFn([=](double f, std::string_view stage) { return !progress || progress(from + (to - from) * f, stage); });
  };
  out.model = std::make_unique<const QuasimodalModel>(*out.system, qs, sub(0.0, 0.25));
  const auto t1 = std::chrono::steady_clock::now();
  out.spec = simulation_spec(table_view(p));
  if (p.contains("actuators")) out.spec.feedback.actuators = actuators_of(p.at("actuators"));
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
  json out = {{"time_s", h.t}, {"theta_deg", theta}, {"energy", h.energy}, {"energy_from_undeformed", h.energy_from_undeformed}, {"kinetic_energy", h.kinetic_energy}, {"modal_energy", modal_energy},
              {"hub_rotation_rad", xyz_json(h.hub_rotation)}, {"shuttle_moment_ft_lb", xyz_json(h.shuttle_moment)},
              {"maneuver_moment_ft_lb", xyz_json(h.maneuver_moment)}, {"modal_effort", h.modal_effort}};
  if (!h.R.empty()) out["R"] = h.R;
  if (sim.realization == ManeuverSimulationSpec::ActuatorRealization::Discrete) {
    out["uncontrolled_energy"] = h.uncontrolled_energy;
    out["actuators"] = {{"count", static_cast<int>(sim.feedback.actuators.size())}, {"influence_rank", h.actuator_rank},
                        {"allocation_exact", h.actuator_rank >= k}};
  }
  const Eigen::VectorXd freqs = qm.frequencies_hz();
  const std::vector<double> f(freqs.data(), freqs.data() + k);
  out["modes"] = {{"frequencies_hz", f}, {"count", k}};
  json gains = json::array();
  for (const auto& g : h.gains) gains.push_back({{"g1", g[0]}, {"g2", g[1]}, {"g3", g[2]}});
  out["gains"] = gains;
  out["maneuver"] = {{"final_time_s", h.maneuver_end}, {"paper_final_time_s", kPaperManeuverEnd},
                     {"inertia_slug_ft2", qs.axis.dot(qm.inertia_about_joint() * qs.axis)}};
  out["summary"] = summary_json(r.summary);
  if (!spec.at("model").contains("preset") || spec.at("model").at("preset") != "lab") {
    // Custom structures and named presets: what the outputs refer to.
    const auto hub = fs.structure().node_tags.find("hub");
    const json node = p.contains("output_node") ? json(p.at("output_node")) : hub != fs.structure().node_tags.end() ? json(hub->second) : json(nullptr);
    out["output_node"] = node;
    out["support"] = support_name(support_of(fs.structure()));
    out["maneuver"]["axis_vector"] = {qs.axis.x(), qs.axis.y(), qs.axis.z()};
    out["maneuver"]["reference_point"] = vec3_json(fs.joint());
  }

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
  out["units"] = {{"time", "s"}, {"angle", "deg"}, {"energy", "ft lb (mass-normalised modes): vibration energy, kinetic plus strain energy of the perturbation from the moving quasi-static equilibrium (the static shape at the current attitude, shuttle held, under gravity and the open-loop shape control as realized); zero before the maneuver"},
                  {"energy_from_undeformed", "ft lb: the same sum measured from the undeformed structure (starts at the static deflection's energy)"}, {"moment", "ft lb, body axes"},
                  {"rotation", "rad, body axes, from the undeformed structure at the commanded attitude"}, {"modal_effort", "integral of |f|^2 dt, modal units"}};
  report_progress(progress, 1.0, "done");
  return out;
}

json maneuver_schema() {
  json schema = maneuver_params().schema();
  widen_axis_schema(schema);
  schema["properties"]["actuators"] = {
      {"description", "decentralized control's collocated actuator/sensor pairs (default: the paper's 19 on the lab's nodes): "
                      "type force (lb) or torque (ft lb), at \"joint\" (the rigid body's reference point) or a node (index or name) "
                      "of the members the rigid body carries, direction x, y or z (body axes)"},
      {"type", "array"},
      {"items", {{"type", "object"},
                 {"required", {"type", "at", "direction"}},
                 {"properties", {{"type", {{"type", "string"}, {"enum", {"force", "torque"}}}},
                                 {"at", {{"oneOf", json::array({{{"type", "string"}, {"enum", {"joint"}}}, node_ref_schema()})}}},
                                 {"direction", {{"type", "string"}, {"enum", {"x", "y", "z"}}}}}}}},
      {"minItems", 1},
      {"maxItems", 200}};
  json output_node = node_ref_schema();  // or null (OpenAPI 3.0: nullable)
  output_node["nullable"] = true;
  output_node["description"] = "the node whose rotation is reported as hub_rotation_rad (default: the node named \"hub\"; none: zeros)";
  schema["properties"]["output_node"] = output_node;
  schema["x-scenarios"] = json::array({
      {{"name", "fig12a-rigid-gravity-correction"}, {"summary", "maneuver moments with the rigid-body gravity correction, no vibration control"}, {"params", {{"gravity_correction", true}}}},
      {{"name", "fig12b-no-correction"}, {"summary", "maneuver without gravity correction, no vibration control (Fig. 13a)"}, {"params", json::object()}},
      {{"name", "fig12c-natural-control"}, {"summary", "maneuver + natural control R = 0.01, q = 1, nine modes (Fig. 13b)"}, {"params", {{"control", "natural"}}}},
      {{"name", "fig14-shape-control"}, {"summary", "maneuver + open-loop shape control, no vibration control"}, {"params", {{"shape_control", true}}}},
      {{"name", "fig15-shape-and-natural"}, {"summary", "maneuver + shape + natural control (Figs. 12d, 15)"}, {"params", {{"shape_control", true}, {"control", "natural"}}}},
      {{"name", "fig16-gain-schedule"}, {"summary", "shape + natural control, R lowered 10 % per sample from 0.01 to 0.0005 from t = 5 s"},
       {"params", {{"shape_control", true}, {"control", "natural"}, {"gain_schedule", {{"start_s", 5.0}, {"R_to", 0.0005}, {"decrease", 0.1}, {"sample_dt_s", 0.01}}}}}},
      {{"name", "fig16-discrete-actuators"},
       {"summary", "Fig. 16 with the paper's 19 discrete collocated actuator/sensor pairs, 24 modes (12 would be allocated exactly), gain schedule from t = 5 s"},
       {"params", {{"shape_control", true}, {"control", "natural"}, {"actuator_realization", "discrete"}, {"modes", 24},
                   {"gain_schedule", {{"start_s", 5.0}, {"R_to", 0.0005}, {"decrease", 0.1}, {"sample_dt_s", 0.01}}}}}},
      {{"name", "uniform-damping"}, {"summary", "shape control + uniform damping (Eq. 32), rho = -1/s"}, {"params", {{"shape_control", true}, {"control", "uniform-damping"}}}},
      {{"name", "decentralized"}, {"summary", "shape control + decentralized collocated control (Eq. 34) with the paper's 19 listed actuators, rho = -1/s"},
       {"params", {{"shape_control", true}, {"control", "decentralized"}}}},
      {{"name", "pole-placement"}, {"summary", "shape control + pole placement (Eq. 29), rho = -1/s, gamma = -20/s (faster than the actuator; gamma = a gives uniform damping)"}, {"params", {{"shape_control", true}, {"control", "pole-placement"}}}}});
  return schema;
}

}  // namespace

JobKind maneuver_plan_job_kind() {
  JobKind k;
  // (the schema's "axis" widened below: a name or a vector)
  k.name = "maneuver-plan";
  k.summary = "Minimum-time single-axis rigid maneuver with first-order actuators (Eq. 19, Fig. 11)";
  k.normalize = normalize_plan;
  k.run = run_plan;
  k.params_schema = maneuver_plan_params().schema();
  widen_axis_schema(k.params_schema);
  k.params_schema["x-scenarios"] = json::array({{{"name", "fig11-20deg-roll"}, {"summary", "20-deg roll, M_max = 5 ft lb, a = -10, b = 1, continuous and 0.05 s sampling"},
                                                 {"params", {{"sample_dt_s", 0.05}}}}});
  k.engine_defaults = [] { return maneuver_plan_params().engine_defaults(); };
  return k;
}

JobKind maneuver_job_kind() {
  JobKind k;
  k.name = "maneuver";
  k.summary = "20-deg roll of the laboratory structure: quasimodal equations with shape and vibration control (Figs. 12-16)";
  k.normalize = normalize_maneuver;
  k.run = run_maneuver;
  k.params_schema = maneuver_schema();
  k.engine_defaults = [] { return maneuver_params().engine_defaults(); };
  return k;
}

}  // namespace scole::api
