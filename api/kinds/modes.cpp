// Job kind "modes": static equilibrium and premaneuver eigensolution (Tables 4 and 5).
#include <cmath>

#include "api/cost.hpp"
#include "api/errors.hpp"
#include "api/geometry_json.hpp"
#include "api/job_kind.hpp"
#include "api/model_spec.hpp"
#include "api/param_table.hpp"
#include "api/validate.hpp"
#include "engine/analysis/element_count.hpp"
#include "engine/analysis/lab_cases.hpp"
#include "engine/common/errors.hpp"
#include "engine/model/lab_data.hpp"

namespace scole::api {

namespace {

constexpr int kMaxModes = 200;
constexpr Range kRollDeg{-360, 360, 0, false, "deg"};

// The case names are the engine's (lab_case_name); the count is the eigensolver's.
std::vector<std::string> lab_case_names() {
  std::vector<std::string> names;
  for (LabCase c : {LabCase::Actual, LabCase::MasslessCable, LabCase::ZeroGravity, LabCase::RigidAntenna, LabCase::Cantilever})
    names.push_back(lab_case_name(c));
  return names;
}

const ParamTable<ModalOptions>& modes_params() {
  static const ParamTable<ModalOptions> table = [] {
    ParamTable<ModalOptions> t;
    t.choice("case", lab_case_names(), "actual", "");
    t.number("roll_deg", kRollDeg, 0.0, "deg", "cantilever only: roll of gravity about x_O");
    t.integer("count", 1, kMaxModes, 20, "",
              "modes to compute, lowest first. At most the structure's degrees of freedom: a larger count given "
              "explicitly is refused (400 naming params.count, with the number); the default is lowered to it. "
              "Rigid-body modes (|eigenvalue| <= 1e-12 ||K||/||M||) are reported as exactly 0 Hz, stable",
              [](ModalOptions& o) -> int& { return o.eigen.count; });
    t.boolean("include_shapes", true, "");
    return t;
  }();
  return table;
}

// The structure and options a modes job analyses (the lab case built, or the custom structure).
LabCaseModel case_model(const ModelSpec& model, const std::string& case_name, double roll) {
  LabCaseModel lc;
  if (model.is_lab) {
    lc = build_lab_case(*parse_lab_case(case_name), model.lab, model.system, roll, model.joint_placement);
  } else {
    lc.structure = model.custom;
    lc.options = model.system;
  }
  return lc;
}

bool has_automatic_elements(const Structure& s) {
  for (const Member& m : s.members)
    if (m.elements == kAutoElements) return true;
  return false;
}

json normalize_modes(const json& spec) {
  const ModelSpec model = parse_model(model_of(spec));
  const json& raw = params_of(spec);
  json out = modes_params().normalize(raw);
  const std::string c = out["case"];
  if (!model.is_lab && c != "actual") throw invalid_field("params.case", "a custom structure supports only the case 'actual'");
  if (out["roll_deg"].get<double>() != 0.0 && c != "cantilever") throw invalid_field("params.roll_deg", "applies to the 'cantilever' case only");
  // A structure has as many modes as degrees of freedom. An explicit count above that is refused;
  // the default count is lowered to it (the normalized spec says so). Automatic element counts
  // refine the mesh until it has enough (engine/analysis/element_count.hpp).
  const LabCaseModel lc = case_model(model, c, out["roll_deg"].get<double>());
  int dofs = kMaxModes;
  if (!has_automatic_elements(lc.structure)) {
    try {
      dofs = FloatingSystem(lc.structure, lc.options).dofs();
    } catch (const NumericalError&) {
      // A structure the engine cannot factorise fails when run, with its own error.
    }
    if (out["count"].get<int>() > dofs) {
      if (raw.is_object() && raw.contains("count"))
        throw invalid_field("params.count", "the structure has " + std::to_string(dofs) + " degrees of freedom, so at most " +
                                                std::to_string(dofs) + " modes (more elements per member give more)");
      out["count"] = dofs;
    }
  }
  enforce_budget(modes_cost(model, out["count"].get<int>(), out["include_shapes"].get<bool>()));
  return {{"kind", "modes"}, {"model", model.normalized}, {"params", out}};
}

json run_modes(const json& spec, const ProgressFn& progress) {
  const ModelSpec model = parse_model(spec.at("model"));
  const json& p = spec.at("params");
  const std::string case_name = p.at("case").get<std::string>();
  const double roll = p.at("roll_deg").get<double>();
  LabCaseModel lc = case_model(model, case_name, roll);
  modes_params().apply(p, lc.modal);
  lc.modal.eigen.method = model.eigen_method;
  const ConvergedModes cm = modes_with_converged_mesh(lc.structure, lc.options, lc.modal, progress);
  const FloatingSystem& system = *cm.system;
  const ModalResult& r = cm.result;

  json out;
  out["case"] = case_name;
  out["roll_deg"] = roll;
  out["units"] = {{"length", "ft"}, {"mass", "slug"}, {"force", "lb"}, {"time", "s"}, {"frequency", "Hz"},
                  {"eigenvalue", "rad^2/s^2"}};
  if (model.is_lab) out["units"]["energy_share"] = "fraction of the mode's kinetic energy (x^T M_part x / x^T M x; the three sum to 1)";
  json freqs = json::array(), eig = json::array(), modes = json::array();
  const bool shapes = p.at("include_shapes").get<bool>();
  for (size_t k = 0; k < r.modes.size(); ++k) {
    const Mode& m = r.modes[k];
    freqs.push_back(m.frequency_hz);
    eig.push_back(m.eigenvalue);
    json mj = {{"index", k + 1}, {"frequency_hz", m.frequency_hz}, {"eigenvalue", m.eigenvalue},
               {"stable", m.stable}, {"description", m.description}};
    if (!model.is_lab) mj["rigid_body"] = m.rigid;
    // The lab's families (Table 4's pairing by shape, docs/validation.md): cable, shuttle, appendage.
    if (model.is_lab) {
      mj["energy_share"] = {{"cable", m.energy_share.ground}, {"shuttle", m.energy_share.body}, {"appendage", m.energy_share.appendage}};
      mj["family"] = mode_family_name(mode_family(m));
    }
    if (shapes) {
      mj["shape"] = nodal_json(m.shape);
      mj["shuttle_motion"] = shuttle_motion_json(system, m.shape);
    }
    modes.push_back(mj);
  }
  out["frequencies_hz"] = freqs;
  out["eigenvalues"] = eig;
  out["modes"] = modes;
  write_geometry(out, system);
  const Matrix3d R = r.static_state.orientation;
  const Vector3d tilt = Eigen::AngleAxisd(R).angle() * Eigen::AngleAxisd(R).axis();
  json st = {{"converged", r.static_state.converged},
             {"iterations", r.static_state.iterations},
             {"deflection", nodal_json(r.deflection)},
             {"orientation_deg", {rad2deg(tilt.x()), rad2deg(tilt.y()), rad2deg(tilt.z())}},
             {"holding_moment", {r.static_state.holding_moment.x(), r.static_state.holding_moment.y(), r.static_state.holding_moment.z()}}};
  if (system.has_body() && system.gravity().norm() > 0) {
    st["true_mass_center"] = vec3_json(r.mass_center);
    st["paper_true_mass_center"] = vec3_json(lab::kTrueMassCenter);
  }
  double max_defl = 0;
  for (const auto& d : r.deflection) max_defl = std::max(max_defl, d.head<3>().norm());
  st["max_deflection"] = max_defl;
  out["static"] = st;
  out["solver"] = {{"eigen", r.method == EigenMethod::Dense ? "dense" : "shift-invert"}, {"stiffness_asymmetry", r.asymmetry},
                   {"dofs", r.dofs}};
  if (!model.is_lab) {
    // Custom structures: the rigid-mode threshold and how the element counts were chosen.
    out["solver"]["rigid_mode_threshold"] = r.rigid_threshold;
    const ElementChoice& ch = cm.choice;
    json mesh = {{"elements_per_member", ch.per_member}, {"elements", ch.total}, {"automatic", ch.automatic}};
    if (ch.automatic) {
      mesh["solves"] = ch.solves;
      mesh["converged"] = ch.converged;
      mesh["criterion_frequency_hz"] = ch.criterion_frequency_hz;
      mesh["criterion"] =
          "members without 'elements': element length h with k h <= " + number_text(kBendingKh) + " for bending (k = (w^2 m/EI)^(1/4)) and <= " +
          number_text(kBarKh) + " for axial and torsion waves, w the highest requested mode (estimated frequency error below 0.1 %)";
      if (!ch.converged) mesh["warning"] = "the element limits stopped the refinement: the highest modes may not be converged";
    }
    out["mesh"] = mesh;
  }
  out["timing_ms"] = {{"assembly", r.assembly_ms}, {"static", r.static_ms}, {"eigen", r.eigen_ms}, {"total", r.total_ms}};
  return out;
}

}  // namespace

JobKind modes_job_kind() {
  JobKind k;
  k.name = "modes";
  k.summary = "Static equilibrium under gravity and the lowest natural modes (paper Tables 4 and 5)";
  k.normalize = normalize_modes;
  k.run = run_modes;
  k.params_schema = modes_params().schema();
  k.engine_defaults = [] { return modes_params().engine_defaults(); };
  return k;
}

}  // namespace scole::api
