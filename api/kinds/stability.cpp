// Job kinds "stability" (Figs. 9, 10) and "joint-placement" (Eq. 13 reversed).
#include <algorithm>
#include <cmath>

#include "api/cost.hpp"
#include "api/errors.hpp"
#include "api/geometry_json.hpp"
#include "api/job_kind.hpp"
#include "api/kinds/maneuver_params.hpp"
#include "api/model_body.hpp"
#include "api/model_spec.hpp"
#include "api/param_table.hpp"
#include "api/reference.hpp"
#include "api/validate.hpp"
#include "engine/analysis/stability.hpp"
#include "engine/model/lab_data.hpp"

namespace scole::api {

namespace {

constexpr int kMaxAngles = 3601;

// The number parameters, each declared once: normalize checks these, the schema shows them.
constexpr Range kRollLimit{-180, 180, 0, false, "deg"};
// 0.1 deg resolves every stability boundary of Figs. 9-10 far below the model's accuracy.
constexpr Range kStepDeg{0.1, 90, 0, false, "deg between angles"};
constexpr Range kJointZ{0.3, 2.0, 0, false, "ft above O"};
constexpr Range kHeldRoll{-90, 90, 0, false, "deg"};
constexpr Range kHeldPitch{-90, 90, 0, false, "deg"};
constexpr Range kMarginFt{0, 5, 0, false, "ft above the deformed mass centre"};
constexpr Range kStableFrom{-90, 0, 0, false, "deg"};
constexpr Range kStableTo{0, 90, 0, false, "deg"};

const auto& v3 = vec3_json;

// The stability matrix's appendage stiffness (engine StabilityStiffness), one parameter shared by
// both kinds' tables.
const std::vector<std::pair<std::string, StabilityStiffness>>& stiffness_readings() {
  static const std::vector<std::pair<std::string, StabilityStiffness>> v = {{"preloaded", StabilityStiffness::Preloaded},
                                                                            {"elastic-only", StabilityStiffness::ElasticOnly}};
  return v;
}
const char* const kStiffnessDefault = "preloaded";
const char* const kStiffnessDescription =
    "appendage stiffness K_A of the static stability matrix (Eq. 13b): preloaded = elastic + gravity-preload geometric "
    "stiffness, the model of the eigenvalue tables; elastic-only = elastic stiffness alone, Eq. 13b read literally, "
    "the reading that reproduces Fig. 10 (docs/stability.md). Bending frequencies always use the preloaded model";
StabilityStiffness stiffness_of(const json& p) {
  for (const auto& [name, value] : stiffness_readings())
    if (p.at("stiffness").get<std::string>() == name) return value;
  return StabilityStiffness::Preloaded;  // normalize admits only the names above
}
std::vector<std::string> stiffness_names() {
  std::vector<std::string> n;
  for (const auto& r : stiffness_readings()) n.push_back(r.first);
  return n;
}

// The lab model with the joint where the params put it.
LabCaseModel lab_with_joint(const ModelSpec& model, const json& p) {
  LabParams L = model.lab;
  JointPlacement placement = model.joint_placement;
  if (p.contains("joint_z") && !p.at("joint_z").is_null()) {
    const double z = p.at("joint_z").get<double>();
    if (p.at("joint_reference").get<std::string>() == "model-mass-center") {
      // Same height above this model's deformed mass centre as z is above the paper's.
      const Vector3d mc = true_mass_center(L, model.system);
      L.joint_x = mc.x();
      L.joint_y = mc.y();
      L.joint_z = mc.z() + (z - lab::kTrueMassCenter.z());
    } else {
      L.joint_x = lab::kUniversalJoint.x();
      L.joint_y = lab::kUniversalJoint.y();
      L.joint_z = z;
    }
    placement = JointPlacement::Table3;
  }
  return build_lab_case(LabCase::Actual, L, model.system, 0.0, placement);
}

const ParamTable<StabilityOptions>& stability_params() {
  using S = StabilityOptions;
  static const ParamTable<S> table = [] {
    const json& fig10 = paper_values().at("stability_fig10");
    ParamTable<S> t;
    // Absent: the model's joint (null); it moves the joint of the model, not a sweep option.
    t.number("joint_z", kJointZ, std::nullopt, "ft",
             "z_B (paper: " + number_text(fig10.at("zB1")) + ", " + number_text(fig10.at("zB2")) + "); omitted: the model's joint");
    t.choice("joint_reference", {"absolute", "model-mass-center"}, "absolute", "");
    t.number("roll_from_deg", kRollLimit, -90.0, "deg", "without it: the default, or roll_to_deg when that is below", &S::roll_from_deg);
    t.number("roll_to_deg", kRollLimit, 90.0, "deg", "without it: the default, or roll_from_deg when that is above", &S::roll_to_deg);
    t.number("step_deg", kStepDeg, 1.0, "deg", "", &S::step_deg);
    t.integer("count", 1, 3, 3, "", "", &S::count);
    t.boolean("bending", true, "", &S::bending);
    t.choice<Vector3d>("axis", {{"roll", Vector3d::UnitX()}, {"pitch", Vector3d::UnitY()}, {"yaw", Vector3d::UnitZ()}}, "roll",
                       "body axis of the sweep; or a vector [x, y, z] in body axes (normalized)", &S::axis);
    t.choice<StabilityStiffness>("stiffness", stiffness_readings(), kStiffnessDefault, kStiffnessDescription, &S::stiffness);
    return t;
  }();
  return table;
}

json normalize_stability(const json& spec) {
  const ModelSpec model = parse_model(model_of(spec));
  json p = params_of(spec);
  if (!model.is_lab) {
    if (support_of(model.custom) != Support::Suspended)
      throw invalid_field("model.suspension", "a stability sweep needs a suspended structure (rigid_body + suspension, under gravity); this one is " +
                                                  support_name(support_of(model.custom)));
    if (p.is_object() && p.contains("joint_z") && !p.at("joint_z").is_null())
      throw invalid_field("params.joint_z", "moves the lab's joint; a custom structure's joint is its suspension.joint_node");
  }
  const json vector_axis = take_vector_axis(p, "params.axis");
  json out = stability_params().normalize(p);
  if (!vector_axis.is_null()) out["axis"] = vector_axis;
  // Either end alone never contradicts the other's default: -90..90 widened to include it.
  if (!p.contains("roll_from_deg")) out["roll_from_deg"] = std::min(out["roll_from_deg"].get<double>(), out["roll_to_deg"].get<double>());
  if (!p.contains("roll_to_deg")) out["roll_to_deg"] = std::max(out["roll_to_deg"].get<double>(), out["roll_from_deg"].get<double>());
  if (out["roll_to_deg"].get<double>() < out["roll_from_deg"].get<double>())
    throw invalid_field("params.roll_to_deg", "must be >= roll_from_deg");
  const double n = (out["roll_to_deg"].get<double>() - out["roll_from_deg"].get<double>()) / out["step_deg"].get<double>() + 1;
  if (n > kMaxAngles) throw invalid_field("params.step_deg", "too many angles (at most " + std::to_string(kMaxAngles) + ")");
  enforce_budget(stability_cost(model, static_cast<int>(std::floor(n + 1e-9)), out["bending"].get<bool>()));
  return {{"kind", "stability"}, {"model", model.normalized}, {"params", out}};
}

json run_stability(const json& spec, const ProgressFn& progress) {
  const ModelSpec model = parse_model(spec.at("model"));
  const json& p = spec.at("params");
  const LabCaseModel lc = model.is_lab ? lab_with_joint(model, p) : LabCaseModel{model.custom, model.system, {}};
  const FloatingSystem fs(lc.structure, lc.options);
  StabilityOptions opt = stability_params().spec(with_named_axis(p));
  opt.axis = axis_vector(p.at("axis"));
  const StabilityResult r = stability_sweep(fs, opt, progress);
  json roll = json::array(), eig = json::array(), bend = json::array(), stable = json::array(), hold = json::array();
  for (const auto& pt : r.points) {
    roll.push_back(pt.roll_deg);
    eig.push_back(pt.eigenvalues);
    bend.push_back({pt.bending_hz[0], pt.bending_hz[1]});
    stable.push_back(pt.stable);
    hold.push_back(v3(pt.holding_moment));
  }
  json ranges = json::array();
  for (const auto& [a, b] : r.stable_ranges_deg) ranges.push_back({a, b});
  const JointProposal jp = place_joint(fs, Matrix3d::Identity(), 0.0, 1e-4, opt.stiffness);
  json out = {{"roll_deg", roll}, {"eigenvalues", eig}, {"bending_hz", bend}, {"stable", stable},
              {"stable_ranges_deg", ranges}, {"holding_moment", hold}, {"joint", v3(fs.joint())},
              {"joint_z", fs.joint().z()}, {"axis", p.at("axis")},
              {"critical_joint_z_at_0_deg", jp.mass_center.z() + jp.critical_margin},
              {"units", {{"eigenvalues", "rad^2/s^2 (quasi-static reduction onto the shuttle rotations)"},
                         {"bending_hz", "Hz"}, {"holding_moment", "ft lb, body axes"}, {"joint", "ft, body axes"}}}};
  if (!model.is_lab) {
    // Gravity need not be along -z: the critical joint as a point and as a height above the mass centre.
    out["support"] = "suspended";
    out["mass_center_at_0_deg"] = v3(jp.mass_center);
    out["critical_margin_ft_at_0_deg"] = jp.critical_margin;
    out["critical_joint_at_0_deg"] = v3(jp.mass_center - jp.critical_margin * jp.gravity_direction);
    out["joint_above_mass_center_ft"] = (fs.joint() - jp.mass_center).dot(-jp.gravity_direction);
    out["angle_deg"] = out["roll_deg"];  // the sweep angle about `axis` (named roll_deg for the lab's roll sweeps)
  }
  return out;
}

const ParamTable<NoEngineSpec>& placement_params() {
  static const ParamTable<NoEngineSpec> table = [] {
    ParamTable<NoEngineSpec> t;
    t.number("roll_deg", kHeldRoll, 0.0, "deg", "");
    t.number("pitch_deg", kHeldPitch, 0.0, "deg", "");
    // Table 3: the universal joint's height above the true mass centre.
    t.number("margin_ft", kMarginFt, 0.01193408, "ft", "");
    t.number("stable_from_deg", kStableFrom, std::nullopt, "deg", "with stable_to_deg: the lowest joint stable over that roll range");
    t.number("stable_to_deg", kStableTo, std::nullopt, "deg", "with stable_from_deg");
    t.choice("stiffness", stiffness_names(), kStiffnessDefault, kStiffnessDescription);
    return t;
  }();
  return table;
}

json normalize_placement(const json& spec) {
  const ModelSpec model = parse_model(model_of(spec));
  if (!model.is_lab && support_of(model.custom) != Support::Suspended)
    throw invalid_field("model.suspension", "joint placement needs a suspended structure (rigid_body + suspension, under gravity); this one is " +
                                                support_name(support_of(model.custom)));
  json out = placement_params().normalize(params_of(spec));
  if (out["stable_from_deg"].is_null() != out["stable_to_deg"].is_null())
    throw invalid_field("params.stable_to_deg", "give both stable_from_deg and stable_to_deg, or neither");
  const int sweep_angles = out["stable_from_deg"].is_null()
                               ? 0
                               : static_cast<int>(std::floor(out["stable_to_deg"].get<double>() - out["stable_from_deg"].get<double>() + 1e-9)) + 1;
  enforce_budget(placement_cost(model, sweep_angles));
  return {{"kind", "joint-placement"}, {"model", model.normalized}, {"params", out}};
}

json run_placement(const json& spec, const ProgressFn& progress) {
  const ModelSpec model = parse_model(spec.at("model"));
  const json& p = spec.at("params");
  const LabCaseModel lc = model.is_lab ? build_lab_case(LabCase::Actual, model.lab, model.system, 0.0, JointPlacement::Table3)
                                        : LabCaseModel{model.custom, model.system, {}};
  const FloatingSystem fs(lc.structure, lc.options);
  const Matrix3d R = roll_pitch_orientation(p.at("roll_deg").get<double>(), p.at("pitch_deg").get<double>());
  report_progress(progress, 0.1, "equilibrium");
  const StabilityStiffness reading = stiffness_of(p);
  const JointProposal jp = place_joint(fs, R, p.at("margin_ft").get<double>(), 1e-4, reading);
  json out = {{"joint", v3(jp.joint)}, {"mass_center", v3(jp.mass_center)}, {"gravity_direction", v3(jp.gravity_direction)},
              {"critical_margin_ft", jp.critical_margin}, {"margin_ft", jp.margin},
              {"units", {{"joint", "ft, body axes"}, {"margin_ft", "ft above the deformed mass centre"}}}};
  if (!p.at("stable_from_deg").is_null()) {
    // Lowest joint height (above the horizontal mass centre) stable over the requested roll range:
    // bisection on z with a 1-degree sweep at each trial.
    const double a = p.at("stable_from_deg"), b = p.at("stable_to_deg");
    // The lab's joint moves along z; a custom structure's along -g (through the mass centre).
    const Vector3d up = -jp.gravity_direction;
    auto stable_over = [&](double z) {
      LabCaseModel m;
      if (model.is_lab) {
        LabParams L = model.lab;
        L.joint_x = jp.mass_center.x();
        L.joint_y = jp.mass_center.y();
        L.joint_z = z;
        m = build_lab_case(LabCase::Actual, L, model.system, 0.0, JointPlacement::Table3);
      } else {
        // z - mc.z: the height above the mass centre along -g
        m = {with_joint_at(model.custom, jp.mass_center + (z - jp.mass_center.z()) * up), model.system, {}};
      }
      const FloatingSystem f(m.structure, m.options);
      StabilityOptions o;
      o.roll_from_deg = a;
      o.roll_to_deg = b;
      o.step_deg = 1.0;
      o.bending = false;
      o.stiffness = reading;
      for (const auto& pt : stability_sweep(f, o).points)
        if (!pt.stable) return false;
      return true;
    };
    double lo = jp.mass_center.z(), hi = jp.mass_center.z() + 0.05;
    int grow = 0;
    while (!stable_over(hi) && grow++ < 8) hi += 2 * (hi - lo);
    if (!stable_over(hi)) throw ApiError(422, "infeasible", "no joint height up to " + std::to_string(hi) + " ft is stable over that range", "params.stable_to_deg");
    for (int it = 0; it < 30 && hi - lo > 1e-6; ++it) {
      report_progress(progress, 0.2 + 0.8 * it / 30.0, "bisection on the joint height");
      const double mid = 0.5 * (lo + hi);
      (stable_over(mid) ? hi : lo) = mid;
    }
    out["joint_z_for_range"] = hi;
    if (!model.is_lab) {
      out["joint_height_for_range_ft"] = hi - jp.mass_center.z();  // above the mass centre, against gravity
      out["joint_for_range"] = v3(jp.mass_center + (hi - jp.mass_center.z()) * up);
    }
    out["stable_range_deg"] = {a, b};
  }
  return out;
}

}  // namespace

JobKind stability_job_kind() {
  JobKind k;
  k.name = "stability";
  k.summary = "Lowest eigenvalues and first two bending frequencies vs roll angle; stable ranges (Figs. 9, 10)";
  k.normalize = normalize_stability;
  k.run = run_stability;
  k.params_schema = stability_params().schema();
  // Besides one scenario per enumerated value (axis, joint reference, stiffness): one per paper figure
  // (docs/figures.md), Fig. 10's panels with the paper's reading of Eq. 13b.
  json sc = json::array();
  sc.push_back({{"name", "fig9-bending-frequencies"},
                {"summary", "Fig. 9: the first two bending frequencies vs roll at the laboratory's z_B2 (preloaded model)"},
                {"params", {{"joint_z", fig10_joint_z(1)}, {"bending", true}, {"step_deg", 1}}}});
  const char* panels[3] = {"fig10a-zB1", "fig10b-zB2", "fig10c-zB3"};
  const char* heights[3] = {"the paper's z_B1", "the paper's z_B2 (the laboratory's)", "our z_B3 (the paper gives no value)"};
  for (int i = 0; i < 3; ++i)
    sc.push_back({{"name", panels[i]},
                  {"summary", std::string("Fig. 10") + char('a' + i) + ": the lowest three eigenvalues vs roll at " + heights[i] +
                                  ", stiffness = elastic-only (the paper's reading)"},
                  {"params", {{"joint_z", fig10_joint_z(i)}, {"bending", false}, {"step_deg", 1}, {"stiffness", "elastic-only"}}}});
  k.params_schema["x-scenarios-extra"] = sc;
  k.engine_defaults = [] { return stability_params().engine_defaults(); };
  return k;
}

JobKind joint_placement_job_kind() {
  JobKind k;
  k.name = "joint-placement";
  k.summary = "Universal-joint location for a desired stable equilibrium orientation or roll range (Eq. 13 reversed)";
  k.normalize = normalize_placement;
  k.run = run_placement;
  k.params_schema = placement_params().schema();
  const json& paper_range = paper_values().at("stability_fig10").at("zB2_stable_roll_range_deg");
  k.params_schema["x-scenarios"] = json::array(
      {{{"name", "level"}, {"summary", "joint above the deformed mass centre, shuttle level"}, {"params", json::object()}},
       {{"name", "paper-stable-range"},
        {"summary", "lowest joint stable from " + paper_range[0].dump() + " to " + paper_range[1].dump() + " deg roll (the paper's z_B2 range)"},
        {"params", {{"stable_from_deg", paper_range[0]}, {"stable_to_deg", paper_range[1]}}}}});
  return k;
}

}  // namespace scole::api
