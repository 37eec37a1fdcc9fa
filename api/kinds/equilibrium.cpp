#include <limits>
// Job kind "equilibrium": the static state (Eq. 13) with the shuttle held at a prescribed
// orientation (roll, pitch, or an axis and angle), or free (Newton from that orientation).
#include "api/errors.hpp"
#include "api/geometry_json.hpp"
#include "api/job_kind.hpp"
#include "api/model_body.hpp"
#include "api/model_spec.hpp"
#include "api/param_table.hpp"
#include "api/validate.hpp"

namespace scole::api {

namespace {

const auto& v3 = vec3_json;

// The number parameters, each declared once: normalize checks these, the schema shows them.
constexpr Range kRoll{-180, 180, 0, false, "deg"};
constexpr Range kPitch{-90, 90, 0, false, "deg"};
constexpr Range kAngle{-180, 180, 0, false, "deg about axis"};
constexpr Range kAxisComponent{-1e6, 1e6, 0, false, "body axes; normalized"};

// The orientation is either roll_deg/pitch_deg (default level) or axis/angle_deg (then the
// normalized spec has no roll_deg/pitch_deg): a rule across fields after the table.
const ParamTable<NoEngineSpec>& equilibrium_params() {
  static const ParamTable<NoEngineSpec> table = [] {
    ParamTable<NoEngineSpec> t;
    t.number("roll_deg", kRoll, 0.0, "deg", "");
    t.number("pitch_deg", kPitch, 0.0, "deg", "");
    t.number_array("axis", kAxisComponent, 3, 3, std::nullopt, "", "body-axis rotation axis (with angle_deg, instead of roll_deg/pitch_deg)")
        .omitted_when_absent();
    t.number("angle_deg", kAngle, std::nullopt, "deg", "with axis").omitted_when_absent();
    t.boolean("free", false, "solve for the free equilibrium starting there");
    return t;
  }();
  return table;
}

json normalize_equilibrium(const json& spec) {
  const ModelSpec model = parse_model(model_of(spec));
  const json& p = params_of(spec);
  json out = equilibrium_params().normalize(p);
  if (!model.is_lab && !model.custom.body) {
    // Clamped (or free-free) members: no rigid body to orient or free.
    if (out["roll_deg"].get<double>() != 0 || out["pitch_deg"].get<double>() != 0 || p.contains("axis") || p.contains("angle_deg"))
      throw invalid_field(p.contains("axis") || p.contains("angle_deg") ? "params.axis" : out["roll_deg"].get<double>() != 0 ? "params.roll_deg" : "params.pitch_deg",
                          "a structure without a rigid_body has no orientation to hold (its supports hold it)");
    if (out["free"].get<bool>()) throw invalid_field("params.free", "a structure without a rigid_body has no orientation to free");
  }
  if (p.contains("axis") || p.contains("angle_deg")) {
    if (p.contains("roll_deg") || p.contains("pitch_deg"))
      throw invalid_field("params.axis", "give either roll_deg/pitch_deg or axis/angle_deg");
    if (!p.contains("axis")) throw invalid_field("params.axis", "must be [x, y, z] in body axes");
    const Vector3d axis(out["axis"][0].get<double>(), out["axis"][1].get<double>(), out["axis"][2].get<double>());
    if (axis.norm() < 1e-12) throw invalid_field("params.axis", "must not be zero");
    // A unit vector stays as it is (dividing it by its norm again can move its last bit, and the
    // normalized spec must normalize to itself).
    out["axis"] = v3(std::abs(axis.norm() - 1.0) <= 4 * std::numeric_limits<double>::epsilon() ? axis : axis.normalized());
    if (!out.contains("angle_deg")) out["angle_deg"] = 0.0;
    out.erase("roll_deg");
    out.erase("pitch_deg");
  }
  return {{"kind", "equilibrium"}, {"model", model.normalized}, {"params", out}};
}

json run_equilibrium(const json& spec, const ProgressFn& progress) {
  const ModelSpec model = parse_model(spec.at("model"));
  const json& p = spec.at("params");
  LabCaseModel lc;
  if (model.is_lab) {
    lc = build_lab_case(LabCase::Actual, model.lab, model.system, 0.0, model.joint_placement);
  } else {
    lc.structure = model.custom;
    lc.options = model.system;
  }
  const FloatingSystem fs(lc.structure, lc.options);
  Matrix3d R;
  if (p.contains("axis")) {
    const Vector3d u(p["axis"][0].get<double>(), p["axis"][1].get<double>(), p["axis"][2].get<double>());
    R = Eigen::AngleAxisd(deg2rad(p["angle_deg"].get<double>()), u).toRotationMatrix();
  } else {
    R = roll_pitch_orientation(p["roll_deg"].get<double>(), p["pitch_deg"].get<double>());
  }
  report_progress(progress, 0.1, "static equilibrium");
  const StaticState st = p["free"].get<bool>() ? fs.solve_free(R) : fs.solve_held(R);
  require_converged(st, "the equilibrium job");
  const Eigen::AngleAxisd aa(st.orientation);
  json out = {{"free", p["free"]},
              {"orientation_axis", v3(aa.axis())},
              {"orientation_angle_deg", rad2deg(aa.angle())},
              {"holding_moment", v3(st.holding_moment)},
              {"holding_moment_magnitude", st.holding_moment.norm()},
              {"iterations", st.iterations},
              {"converged", st.converged},
              {"true_mass_center", fs.has_body() ? v3(fs.joint() + st.first_moment / fs.floating_mass()) : json(nullptr)},
              {"joint", v3(fs.joint())},
              {"deflection", nodal_json(fs.nodal_deflection(st))},
              {"units", {{"holding_moment", "ft lb, body axes"}, {"lengths", "ft, body axes"}}}};
  if (!model.is_lab) {
    // What kind of equilibrium this is (the lab's is always "suspended").
    const Support sup = support_of(fs.structure());
    out["support"] = support_name(sup);
    if (sup == Support::FreeFloating || sup == Support::FreeFree)
      out["note"] = "zero gravity, nothing holds it: the undeformed structure is an equilibrium at any orientation (the state is trivial)";
    else if (sup == Support::Clamped)
      out["note"] = "clamped at its supports: the static deflection under gravity (no rigid body, orientation fixed)";
    else
      out["note"] = p["free"].get<bool>() ? "suspended: Newton on the body's orientation (yaw about gravity fixed) until no moment acts at the joint"
                                          : "suspended, held at the given orientation: holding_moment is what holds it there";
  }
  write_geometry(out, fs);
  report_progress(progress, 1.0, "done");
  return out;
}

}  // namespace

JobKind equilibrium_job_kind() {
  JobKind k;
  k.name = "equilibrium";
  k.summary = "Static equilibrium held at a prescribed orientation, with the holding moment (Eq. 13)";
  k.normalize = normalize_equilibrium;
  k.run = run_equilibrium;
  k.params_schema = equilibrium_params().schema();
  k.params_schema["x-scenarios"] =
      json::array({{{"name", "level"}, {"summary", "held level (Table 3's state)"}, {"params", json::object()}},
                   {{"name", "roll-20deg"}, {"summary", "held at 20 deg roll, the maneuver's end"}, {"params", {{"roll_deg", 20}}}},
                   {{"name", "axis-angle"}, {"summary", "held at 20 deg about x_O, given as axis and angle"},
                    {"params", {{"axis", {1, 0, 0}}, {"angle_deg", 20}}}}});
  return k;
}

}  // namespace scole::api
