// Job kind "state-space": the modal state-space model (A, B, C, D) of the lab or a custom structure
// about its static state, with chosen modes, modal damping, actuators (inputs) and sensors
// (outputs) on named nodes, optionally with the first-order actuators of Eq. 19 as states
// (engine/analysis/state_space.hpp; docs/state-space.md). The result is JSON; the server also
// writes it as a MATLAB v5 file (GET /api/jobs/{id}/result.mat, `scole run --mat`).
#include <cmath>
#include <cstdio>

#include "api/cost.hpp"
#include "api/errors.hpp"
#include "api/job_kind.hpp"
#include "api/model_spec.hpp"
#include "api/node_ref.hpp"
#include "api/param_table.hpp"
#include "api/validate.hpp"
#include "engine/common/errors.hpp"
#include "engine/analysis/state_space.hpp"

namespace scole::api {

namespace {

constexpr int kMaxModes = 200;
constexpr std::size_t kMaxPorts = 100;      // inputs, outputs
constexpr std::size_t kMaxNameLength = 64;
constexpr Range kDamping{0, 1, 0, false, "modal damping ratio zeta: 0 (undamped) to 1 (critical)"};
constexpr Range kModeNumber{1, kMaxModes, 0, false, "a mode number, 1 = the lowest"};
constexpr Range kActuatorA{-1e4, -1e-3, 0, false, "Eq. 19 actuator pole a, 1/s: negative (stable), |a| >= 1e-3"};
constexpr Range kActuatorB{-1e4, 1e4, 1e-3, false, "Eq. 19 input gain b, 1/s: nonzero"};
constexpr Range kDirectionComponent{-1e6, 1e6, 0, false, "a direction component (the vector is normalised)"};

const std::vector<std::string> kAxisNames = {"x", "y", "z", "-x", "-y", "-z"};
const std::vector<std::string> kInputKinds = {"force", "moment"};
const std::vector<std::string> kOutputKinds = {"displacement", "velocity", "rotation", "rate"};

std::vector<std::string> lab_case_names() {
  std::vector<std::string> names;
  for (LabCase c : {LabCase::Actual, LabCase::MasslessCable, LabCase::ZeroGravity, LabCase::RigidAntenna, LabCase::Cantilever})
    names.push_back(lab_case_name(c));
  return names;
}

const ParamTable<StateSpaceSpec>& state_space_params() {
  using S = StateSpaceSpec;
  static const ParamTable<S> table = [] {
    ParamTable<S> t;
    t.choice("case", lab_case_names(), "actual", "lab only: the analysis case of the modes (as the modes kind)");
    t.integer("modes", 1, kMaxModes, 10, "", "the lowest modes in the model (after rigid-body modes are dropped under rigid_modes = drop)", &S::modes);
    t.number_array("mode_indices", kModeNumber, 1, kMaxModes, std::nullopt, "",
                   "mode numbers (1 = lowest) to use instead of the lowest `modes`")
        .null_by_default();
    t.number("damping", kDamping, 0.005, "", "modal damping ratio zeta of every mode (an assumption: the FE model has no damping)", &S::damping);
    t.number_array("damping_per_mode", kDamping, 1, kMaxModes, std::nullopt, "",
                   "one zeta per mode (in the order of the model's modes, or of mode_indices); replaces damping")
        .null_by_default();
    t.choice<RigidModes>("rigid_modes", {{"keep", RigidModes::Keep}, {"drop", RigidModes::Drop}}, "keep",
                         "zero-frequency (rigid-body) modes: keep (double integrators; A is then singular) or drop", &S::rigid_modes);
    t.boolean("actuator_dynamics", false, "append the first-order actuators of Eq. 19 (dF/dt = a F + b u) as states", &S::actuator_dynamics);
    t.number("actuator_a", kActuatorA, -10.0, "1/s", "Eq. 19 actuator pole a (with actuator_dynamics)", &S::actuator_a);
    t.number("actuator_b", kActuatorB, 1.0, "1/s", "Eq. 19 input gain b (with actuator_dynamics); static gain -b/a", &S::actuator_b);
    return t;
  }();
  return table;
}

// A port (input or output) as the spec writes it: node reference, kind, direction, name.
json port_schema(const std::vector<std::string>& kinds, const std::string& what) {
  const json direction = {
      {"description", "body axes: an axis name or a vector (normalised)"},
      {"oneOf", json::array({{{"type", "string"}, {"enum", kAxisNames}},
                             {{"type", "array"}, {"items", number_schema(kDirectionComponent)}, {"minItems", 3}, {"maxItems", 3}}})}};
  return {{"type", "object"},
          {"required", {"node", "kind", "direction"}},
          {"additionalProperties", false},
          {"description", what},
          {"properties",
           {{"node", node_ref_schema()},
            {"kind", {{"type", "string"}, {"enum", kinds}}},
            {"direction", direction},
            {"name", {{"type", "string"}, {"minLength", 1}, {"maxLength", kMaxNameLength}, {"pattern", "^[ -~]+$"},
                      {"description", "printable ASCII; default: KIND_DIRECTION@NODE"}}}}}};
}

json params_schema() {
  json s = state_space_params().schema();
  s["properties"]["inputs"] = {
      {"type", "array"},
      {"minItems", 1},
      {"maxItems", kMaxPorts},
      {"items", port_schema(kInputKinds, "an actuator: force (lb) or moment (ft lb) along direction at node")},
      {"description",
       "actuators (the columns of B). Default for the lab: the paper's thrusters x and y at mast_tip and hub "
       "(paper nodes 8 and 14) and, except in the cantilever case, the shuttle torquers x, y, z (moments at "
       "mast_base, which is clamped to the shuttle). Required for a custom structure."}};
  s["properties"]["outputs"] = {
      {"type", "array"},
      {"minItems", 1},
      {"maxItems", kMaxPorts},
      {"items", port_schema(kOutputKinds, "a sensor: displacement (ft), velocity (ft/s), rotation (rad) or rate (rad/s) along direction at node")},
      {"description",
       "sensors (the rows of C). Default for the lab: collocated with the default inputs (displacement for a "
       "force, rotation for a moment). Required for a custom structure."}};
  s["x-scenarios"] = json::array(
      {{{"name", "lab"}, {"summary", "the suspended lab, 10 modes, thrusters at mast tip and hub, shuttle torquers"}, {"params", json::object()}},
       {{"name", "lab-actuator-dynamics"}, {"summary", "as lab, with the first-order actuators of Eq. 19 (a = -10, b = 1)"},
        {"params", {{"actuator_dynamics", true}}}},
       {{"name", "zero-gravity-flexible"}, {"summary", "the lab free in space, rigid-body modes dropped"},
        {"params", {{"case", "zero-gravity"}, {"rigid_modes", "drop"}}}},
       {{"name", "first-mode"}, {"summary", "the lowest mode alone (the suspension's pendulum mode), with its own damping ratio"},
        {"params", {{"modes", 1}, {"damping_per_mode", {0.02}}}}}});
  return s;
}

// The lab's default ports for a case: (node, kind, axis).
json lab_default_ports(bool inputs, const std::string& case_name) {
  json out = json::array();
  for (const char* node : {"mast_tip", "hub"})
    for (const char* axis : {"x", "y"}) {
      const std::string kind = inputs ? "force" : "displacement";
      out.push_back({{"node", node}, {"kind", kind}, {"direction", axis}, {"name", kind + "_" + axis + "@" + node}});
    }
  if (case_name != "cantilever")
    for (const char* axis : {"x", "y", "z"}) {
      const std::string kind = inputs ? "moment" : "rotation";
      out.push_back({{"node", "mast_base"}, {"kind", kind}, {"direction", axis}, {"name", kind + "_" + axis + "@mast_base"}});
    }
  return out;
}

std::string ref_text(const json& node) { return node.is_string() ? node.get<std::string>() : node.dump(); }

// "x", or "[0.6,0.8,0]" (%g: no trailing ".0").
std::string direction_text(const json& d) {
  if (d.is_string()) return d.get<std::string>();
  std::string out = "[";
  for (std::size_t i = 0; i < d.size(); ++i) {
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", d[i].get<double>());
    out += (i ? "," : "") + std::string(b);
  }
  return out + "]";
}

Vector3d direction_of(const json& d) {
  if (d.is_string()) {
    const std::string s = d.get<std::string>();
    Vector3d v = Vector3d::Zero();
    v(s.back() - 'x') = s.front() == '-' ? -1.0 : 1.0;
    return v;
  }
  return {d[0].get<double>(), d[1].get<double>(), d[2].get<double>()};
}

// Validates one list of ports against the structure; returns it normalized (names filled in).
json normalize_ports(const json& list, const std::string& path, const std::vector<std::string>& kinds, const Structure& s) {
  if (!list.is_array() || list.empty() || list.size() > kMaxPorts)
    throw invalid_field(path, "must be an array of 1 to " + std::to_string(kMaxPorts) + " {node, kind, direction} objects");
  json out = json::array();
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string p = path + "[" + std::to_string(i) + "]";
    const json& port = require_object(list[i], p);
    reject_unknown_keys(port, p, {"node", "kind", "direction", "name"});
    for (const char* k : {"node", "kind", "direction"})
      if (!port.contains(k)) throw invalid_field(p + "." + k, "missing");
    resolve_node_ref(port.at("node"), p + ".node", s);
    const std::string kind = get_choice(port, "kind", p, "", kinds);
    const json& d = port.at("direction");
    json direction;
    if (d.is_string()) {
      direction = get_choice(port, "direction", p, "", kAxisNames);
    } else {
      if (!d.is_array() || d.size() != 3) throw invalid_field(p + ".direction", "must be an axis name (x, y, z, -x, -y, -z) or [x, y, z]");
      direction = json::array();
      for (std::size_t c = 0; c < 3; ++c)
        direction.push_back(checked_number(d[c], p + ".direction[" + std::to_string(c) + "]", kDirectionComponent));
      if (direction_of(direction).norm() < 1e-9) throw invalid_field(p + ".direction", "must not be (nearly) zero");
    }
    std::string name = kind + "_" + direction_text(direction) + "@" + ref_text(port.at("node"));
    if (port.contains("name")) {
      const json& n = port.at("name");
      if (!n.is_string() || n.get_ref<const std::string&>().empty() || n.get_ref<const std::string&>().size() > kMaxNameLength)
        throw invalid_field(p + ".name", "must be a string of 1 to " + std::to_string(kMaxNameLength) + " characters");
      name = n.get<std::string>();
      // MATLAB's char arrays (the .mat form) and every tool reading them: printable ASCII.
      for (char ch : name)
        if (ch < 0x20 || ch > 0x7e) throw invalid_field(p + ".name", "must be printable ASCII");
    }
    out.push_back({{"node", port.at("node")}, {"kind", kind}, {"direction", direction}, {"name", name}});
  }
  return out;
}

// The structure the ports refer to (the lab's case, or the custom structure).
Structure structure_of(const ModelSpec& model, const std::string& case_name, bool for_run) {
  if (!model.is_lab) return model.custom;
  // Node indices do not depend on where the joint goes: normalize skips that static solve.
  return build_lab_case(*parse_lab_case(case_name), model.lab, model.system, 0.0,
                        for_run ? model.joint_placement : JointPlacement::Table3)
      .structure;
}

// Whole mode numbers, each once (the engine refuses a repeated one too, but only when the job
// runs: here it is a 400 at submission).
void check_mode_numbers(const json& list, const std::string& path) {
  if (list.is_null()) return;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const double v = list[i].get<double>();
    if (std::floor(v) != v) throw invalid_field(path + "[" + std::to_string(i) + "]", "must be an integer (a mode number)");
    for (std::size_t j = 0; j < i; ++j)
      if (list[j].get<double>() == v)
        throw invalid_field(path + "[" + std::to_string(i) + "]", "mode " + std::to_string(static_cast<long long>(v)) + " is listed twice");
  }
}

json normalize_state_space(const json& spec) {
  const ModelSpec model = parse_model(model_of(spec));
  const json& given = params_of(spec);
  // inputs and outputs are lists of objects, checked below; the table has the other parameters.
  for (auto it = given.begin(); it != given.end(); ++it) {
    bool known = it.key() == "inputs" || it.key() == "outputs";
    for (const auto& d : state_space_params().decls()) known = known || d.key == it.key();
    if (!known)
      throw invalid_field("params." + it.key(), "unknown field (allowed: " + allowed_keys_text(state_space_params().decls()) + ", inputs, outputs)");
  }
  json table_part = given;
  table_part.erase("inputs");
  table_part.erase("outputs");
  json out = state_space_params().normalize(table_part);
  const StateSpaceSpec defaults{};
  const std::string c = out["case"];
  if (!model.is_lab && c != "actual") throw invalid_field("params.case", "a custom structure supports only the case 'actual'");

  check_mode_numbers(out["mode_indices"], "params.mode_indices");
  const bool by_index = !out["mode_indices"].is_null();
  if (by_index && out["modes"].get<int>() != defaults.modes)
    throw invalid_field("params.modes", "give either modes (the lowest ones) or mode_indices, not both");
  const std::size_t selected = by_index ? out["mode_indices"].size() : static_cast<std::size_t>(out["modes"].get<int>());
  if (!out["damping_per_mode"].is_null()) {
    if (out["damping"].get<double>() != defaults.damping)
      throw invalid_field("params.damping", "give either damping (one value) or damping_per_mode, not both");
    if (out["damping_per_mode"].size() != selected)
      throw invalid_field("params.damping_per_mode", "needs one value per mode (" + std::to_string(selected) + ")");
  }
  if (!out["actuator_dynamics"].get<bool>())
    for (const char* k : {"actuator_a", "actuator_b"})
      if (out[k].get<double>() != (std::string(k) == "actuator_a" ? defaults.actuator_a : defaults.actuator_b))
        throw invalid_field(std::string("params.") + k, "applies only with actuator_dynamics = true");

  const Structure s = structure_of(model, c, false);
  for (const char* which : {"inputs", "outputs"}) {
    const bool inputs = std::string(which) == "inputs";
    const std::string path = std::string("params.") + which;
    if (given.contains(which) && !given.at(which).is_null())
      out[which] = normalize_ports(given.at(which), path, inputs ? kInputKinds : kOutputKinds, s);
    else if (model.is_lab)
      out[which] = normalize_ports(lab_default_ports(inputs, c), path, inputs ? kInputKinds : kOutputKinds, s);
    else
      throw invalid_field(path, std::string("required for a custom structure (a list of {node, kind, direction}: ") +
                                    (inputs ? "the actuators" : "the sensors") + ")");
  }
  StateSpaceSpec probe = state_space_params().spec(out);
  if (by_index) {
    probe.mode_indices.clear();
    for (const auto& v : out["mode_indices"]) probe.mode_indices.push_back(v.get<int>() - 1);
  }
  enforce_budget(state_space_cost(model, state_space_modes_to_compute(probe), static_cast<int>(out["inputs"].size()),
                                  static_cast<int>(out["outputs"].size()), out["actuator_dynamics"].get<bool>()));
  return {{"kind", "state-space"}, {"model", model.normalized}, {"params", out}};
}

json matrix_json(const Eigen::MatrixXd& M) {
  json rows = json::array();
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    json row = json::array();
    for (Eigen::Index j = 0; j < M.cols(); ++j) row.push_back(M(i, j));
    rows.push_back(std::move(row));
  }
  return rows;
}

json run_state_space(const json& spec, const ProgressFn& progress) {
  const ModelSpec model = parse_model(spec.at("model"));
  const json& p = spec.at("params");
  const std::string case_name = p.at("case").get<std::string>();
  LabCaseModel lc;
  if (model.is_lab) {
    lc = build_lab_case(*parse_lab_case(case_name), model.lab, model.system, 0.0, model.joint_placement);
  } else {
    lc.structure = model.custom;
    lc.options = model.system;
  }
  StateSpaceSpec ss = state_space_params().spec(p);
  if (!p.at("mode_indices").is_null())
    for (const auto& v : p.at("mode_indices")) ss.mode_indices.push_back(v.get<int>() - 1);
  if (!p.at("damping_per_mode").is_null())
    for (const auto& v : p.at("damping_per_mode")) ss.damping_per_mode.push_back(v.get<double>());
  for (const auto& in : p.at("inputs"))
    ss.inputs.push_back({in.at("kind") == "force" ? StateSpaceInput::Kind::Force : StateSpaceInput::Kind::Moment,
                         resolve_node_ref(in.at("node"), "params.inputs", lc.structure), direction_of(in.at("direction")),
                         in.at("name").get<std::string>()});
  for (const auto& o : p.at("outputs")) {
    using K = StateSpaceOutput::Kind;
    const std::string k = o.at("kind");
    const K kind = k == "displacement" ? K::Displacement : k == "velocity" ? K::Velocity : k == "rotation" ? K::Rotation : K::Rate;
    ss.outputs.push_back({kind, resolve_node_ref(o.at("node"), "params.outputs", lc.structure), direction_of(o.at("direction")),
                          o.at("name").get<std::string>()});
  }
  lc.modal.eigen.method = model.eigen_method;
  const FloatingSystem system(lc.structure, lc.options);
  // Dropping rigid-body modes asks for up to six spare modes: never more than the structure has
  // (the modes asked for themselves are still checked against it, naming params.modes).
  lc.modal.eigen.count = std::min(state_space_modes_to_compute(ss), std::max(ss.modes, system.dofs()));
  ProgressFn modal_progress;
  if (progress) modal_progress = [&progress](double f, std::string_view stage) { return progress(0.9 * f, stage); };
  // The modes the model needs are this kind's `modes` (the eigensolver calls them its count).
  const ModalResult r = [&] {
    try {
      return modal_analysis(system, lc.modal, modal_progress);
    } catch (const InputError& e) {
      if (e.field == "count") throw InputError("modes", e.what());
      throw;
    }
  }();
  report_progress(progress, 0.92, "state-space model");
  const StateSpaceModel m = build_state_space(r, ss);

  json out;
  out["case"] = case_name;
  out["A"] = matrix_json(m.A);
  out["B"] = matrix_json(m.B);
  out["C"] = matrix_json(m.C);
  out["D"] = matrix_json(m.D);
  out["state_names"] = m.state_names;
  out["input_names"] = m.input_names;
  out["output_names"] = m.output_names;
  out["n_states"] = m.A.rows();
  out["n_inputs"] = m.B.cols();
  out["n_outputs"] = m.C.rows();
  json modes = json::array(), freqs = json::array(), zeta = json::array(), numbers = json::array(), dropped = json::array();
  for (int k = 0; k < m.mode_count(); ++k) {
    const Mode& mode = r.modes[m.modes[k]];
    numbers.push_back(m.modes[k] + 1);
    freqs.push_back(m.frequencies_hz(k));
    zeta.push_back(m.damping(k));
    modes.push_back({{"number", m.modes[k] + 1},
                     {"frequency_hz", m.frequencies_hz(k)},
                     {"eigenvalue", mode.eigenvalue},
                     {"damping", m.damping(k)},
                     {"stable", mode.stable},
                     {"description", mode.description}});
  }
  for (int i : m.dropped_rigid) dropped.push_back(i + 1);
  out["mode_numbers"] = numbers;
  out["frequencies_hz"] = freqs;
  out["damping"] = zeta;
  out["modes"] = modes;
  out["dropped_rigid_modes"] = dropped;
  json ports = json::array();
  for (std::size_t j = 0; j < ss.inputs.size(); ++j) {
    const auto& in = p.at("inputs")[j];
    const Vector3d d = direction_of(in.at("direction")).normalized();
    ports.push_back({{"name", m.input_names[j]}, {"node", ss.inputs[j].node}, {"node_ref", in.at("node")}, {"kind", in.at("kind")},
                     {"direction", {d.x(), d.y(), d.z()}}, {"unit", in.at("kind") == "force" ? "lb" : "ft lb"}});
  }
  out["inputs"] = ports;
  ports = json::array();
  for (std::size_t j = 0; j < ss.outputs.size(); ++j) {
    const auto& o = p.at("outputs")[j];
    const Vector3d d = direction_of(o.at("direction")).normalized();
    const std::string k = o.at("kind");
    const char* unit = k == "displacement" ? "ft" : k == "velocity" ? "ft/s" : k == "rotation" ? "rad" : "rad/s";
    ports.push_back({{"name", m.output_names[j]}, {"node", ss.outputs[j].node}, {"node_ref", o.at("node")}, {"kind", k},
                     {"direction", {d.x(), d.y(), d.z()}}, {"unit", unit}});
  }
  out["outputs"] = ports;
  out["actuator_dynamics"] = ss.actuator_dynamics ? json{{"a", ss.actuator_a}, {"b", ss.actuator_b}, {"static_gain", -ss.actuator_b / ss.actuator_a},
                                                         {"equation", "dF/dt = a F + b u (Eq. 19)"}}
                                                  : json(nullptr);
  out["convention"] =
      std::string("x' = A x + B u, y = C x + D u; x = [q; q_dot") + (ss.actuator_dynamics ? "; F" : "") +
      "] with q the modal coordinates of mass-normalised modes (X^T M X = I); directions in body axes";
  out["units"] = {{"length", "ft"}, {"mass", "slug"}, {"force", "lb"}, {"time", "s"}, {"frequency", "Hz"},
                  {"q", "slug^(1/2) ft"}, {"q_dot", "slug^(1/2) ft/s"}, {"F", "lb or ft lb (as its input)"}};
  out["solver"] = {{"eigen", r.method == EigenMethod::Dense ? "dense" : "shift-invert"}, {"dofs", r.dofs},
                   {"modes_computed", static_cast<int>(r.modes.size())}};
  report_progress(progress, 1.0, "done");
  return out;
}

}  // namespace

JobKind state_space_job_kind() {
  JobKind k;
  k.name = "state-space";
  k.summary = "Modal state-space model (A, B, C, D) with chosen modes, damping, actuators and sensors; JSON or MATLAB .mat";
  k.normalize = normalize_state_space;
  k.run = run_state_space;
  k.params_schema = params_schema();
  k.engine_defaults = [] { return state_space_params().engine_defaults(); };
  return k;
}

}  // namespace scole::api
