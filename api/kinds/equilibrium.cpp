// Job kind "equilibrium": the static state (Eq. 13) with the shuttle held at a prescribed
// orientation (roll, pitch, or an axis and angle), or free (Newton from that orientation).
#include "api/errors.hpp"
#include "api/geometry_json.hpp"
#include "api/job_kind.hpp"
#include "api/model_spec.hpp"
#include "api/validate.hpp"

namespace scole::api {

namespace {

const auto& v3 = vec3_json;

json normalize_equilibrium(const json& spec) {
  const ModelSpec model = parse_model(spec.contains("model") ? spec.at("model") : json());
  if (!model.is_lab) throw invalid_field("model", "equilibrium applies to the lab preset (a suspended structure)");
  const json& p = params_of(spec);
  reject_unknown_keys(p, "params", {"roll_deg", "pitch_deg", "axis", "angle_deg", "free"});
  json out = {{"free", get_bool(p, "free", "params", false)}};
  if (p.contains("axis") || p.contains("angle_deg")) {
    if (p.contains("roll_deg") || p.contains("pitch_deg"))
      throw invalid_field("params.axis", "give either roll_deg/pitch_deg or axis/angle_deg");
    const json& a = p.contains("axis") ? p.at("axis") : json(nullptr);
    if (!a.is_array() || a.size() != 3) throw invalid_field("params.axis", "must be [x, y, z] in body axes");
    const Vector3d axis(number_value(a[0], "params.axis[0]"), number_value(a[1], "params.axis[1]"), number_value(a[2], "params.axis[2]"));
    if (axis.norm() < 1e-12) throw invalid_field("params.axis", "must not be zero");
    const Vector3d u = axis.normalized();
    out["axis"] = v3(u);
    out["angle_deg"] = get_number(p, "angle_deg", "params", 0, {-180, 180});
  } else {
    out["roll_deg"] = get_number(p, "roll_deg", "params", 0, {-180, 180});
    out["pitch_deg"] = get_number(p, "pitch_deg", "params", 0, {-90, 90});
  }
  return {{"kind", "equilibrium"}, {"model", model.normalized}, {"params", out}};
}

json run_equilibrium(const json& spec, const ProgressFn& progress) {
  const ModelSpec model = parse_model(spec.at("model"));
  const json& p = spec.at("params");
  const LabCaseModel lc = build_lab_case(LabCase::Actual, model.lab, model.system, 0.0, model.joint_placement);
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
  const Eigen::AngleAxisd aa(st.orientation);
  json out = {{"free", p["free"]},
              {"orientation_axis", v3(aa.axis())},
              {"orientation_angle_deg", rad2deg(aa.angle())},
              {"holding_moment", v3(st.holding_moment)},
              {"holding_moment_magnitude", st.holding_moment.norm()},
              {"iterations", st.iterations},
              {"converged", st.converged},
              {"true_mass_center", v3(fs.joint() + st.first_moment / fs.floating_mass())},
              {"joint", v3(fs.joint())},
              {"deflection", nodal_json(fs.nodal_deflection(st))},
              {"units", {{"holding_moment", "ft lb, body axes"}, {"lengths", "ft, body axes"}}}};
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
  k.params_schema = {{"type", "object"},
                     {"properties",
                      {{"roll_deg", {{"type", "number"}, {"default", 0}}},
                       {"pitch_deg", {{"type", "number"}, {"default", 0}}},
                       {"axis", {{"type", "array"}, {"items", {{"type", "number"}}}, {"description", "body-axis rotation axis (with angle_deg)"}}},
                       {"angle_deg", {{"type", "number"}}},
                       {"free", {{"type", "boolean"}, {"default", false}, {"description", "solve for the free equilibrium starting there"}}}}}};
  return k;
}

}  // namespace scole::api
