#include "engine/analysis/state_space.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/common/errors.hpp"

namespace scole {

namespace {

// "x", "-y", ... for an axis direction, else "[0.6,0.8,0]".
std::string direction_label(const Vector3d& d) {
  const char* axes[] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i)
    if (std::abs(std::abs(d(i)) - 1.0) < 1e-12 && std::abs(d((i + 1) % 3)) < 1e-12 && std::abs(d((i + 2) % 3)) < 1e-12)
      return std::string(d(i) < 0 ? "-" : "") + axes[i];
  char b[96];
  std::snprintf(b, sizeof b, "[%.6g,%.6g,%.6g]", d.x(), d.y(), d.z());
  return b;
}

Vector3d unit_direction(const Vector3d& d, const std::string& field) {
  const double n = d.norm();
  if (!std::isfinite(n) || n < 1e-12) throw InputError(field, "direction must be a nonzero vector");
  return d / n;
}

void check_node(const ModalResult& modal, int node, const std::string& field) {
  if (modal.modes.empty()) return;
  const int n = static_cast<int>(modal.modes.front().shape.size());
  if (node < 0 || node >= n) throw InputError(field, "node " + std::to_string(node) + " is not a node of the mesh");
}

}  // namespace

int state_space_modes_to_compute(const StateSpaceSpec& spec) {
  if (!spec.mode_indices.empty()) return *std::max_element(spec.mode_indices.begin(), spec.mode_indices.end()) + 1;
  // A free body has six rigid-body modes; a dropped one is replaced by the next elastic mode.
  return spec.modes + (spec.rigid_modes == RigidModes::Drop ? 6 : 0);
}

Eigen::RowVectorXd modal_influence(const ModalResult& modal, const std::vector<int>& modes, int node, bool rotation,
                                   const Vector3d& direction) {
  Eigen::RowVectorXd row(modes.size());
  for (size_t k = 0; k < modes.size(); ++k) {
    const NodalVector& s = modal.modes[modes[k]].shape[node];
    row(k) = direction.dot(rotation ? Vector3d(s.tail<3>()) : Vector3d(s.head<3>()));
  }
  return row;
}

StateSpaceModel build_state_space(const ModalResult& modal, const StateSpaceSpec& spec) {
  const int available = static_cast<int>(modal.modes.size());
  if (spec.inputs.empty()) throw InputError("inputs", "at least one input (actuator) is needed");
  if (spec.outputs.empty()) throw InputError("outputs", "at least one output (sensor) is needed");
  if (spec.actuator_dynamics && !(spec.actuator_a < 0)) throw InputError("actuator_a", "must be negative (a stable actuator)");

  // The selection, with each selected mode's damping.
  std::vector<int> candidates;
  std::vector<double> zeta;
  if (!spec.mode_indices.empty()) {
    for (int i : spec.mode_indices) {
      if (i < 0 || i >= available)
        throw InputError("mode_indices", "mode " + std::to_string(i + 1) + " was not computed (the structure has " +
                                             std::to_string(available) + " modes)");
      if (std::count(spec.mode_indices.begin(), spec.mode_indices.end(), i) > 1)
        throw InputError("mode_indices", "mode " + std::to_string(i + 1) + " is listed twice");
    }
    candidates = spec.mode_indices;
  } else {
    for (int i = 0; i < available; ++i) candidates.push_back(i);
  }
  if (!spec.damping_per_mode.empty()) {
    const size_t want = spec.mode_indices.empty() ? static_cast<size_t>(spec.modes) : spec.mode_indices.size();
    if (spec.damping_per_mode.size() != want)
      throw InputError("damping_per_mode", "needs one value per selected mode (" + std::to_string(want) + ")");
  }
  StateSpaceModel out;
  std::vector<int> chosen;
  for (size_t c = 0; c < candidates.size(); ++c) {
    const int i = candidates[c];
    const bool rigid = modal.modes[i].eigenvalue == 0.0;  // modal_analysis reports rigid-body modes as exactly 0
    const size_t slot = spec.mode_indices.empty() ? chosen.size() : c;  // the damping entry of this mode
    if (spec.mode_indices.empty() && static_cast<int>(chosen.size()) == spec.modes) break;
    if (rigid && spec.rigid_modes == RigidModes::Drop) {
      out.dropped_rigid.push_back(i);
      continue;
    }
    chosen.push_back(i);
    zeta.push_back(spec.damping_per_mode.empty() ? spec.damping : spec.damping_per_mode[slot]);
  }
  if (spec.mode_indices.empty() && static_cast<int>(chosen.size()) < spec.modes)
    throw InputError("modes", "the structure has only " + std::to_string(chosen.size()) +
                                  (spec.rigid_modes == RigidModes::Drop ? " elastic" : "") + " modes among the " +
                                  std::to_string(available) + " computed; asked for " + std::to_string(spec.modes));
  if (chosen.empty()) throw InputError("mode_indices", "no mode left once the rigid-body modes are dropped");
  for (double z : zeta)
    if (!(z >= 0) || !std::isfinite(z)) throw InputError("damping", "damping ratios must be >= 0");

  const int k = static_cast<int>(chosen.size());
  const int ni = static_cast<int>(spec.inputs.size()), no = static_cast<int>(spec.outputs.size());
  const int na = spec.actuator_dynamics ? ni : 0;
  const int n = 2 * k + na;
  out.modes = chosen;
  out.frequencies_hz.resize(k);
  out.damping.resize(k);

  // Influence matrices.
  Eigen::MatrixXd Phi_a(ni, k), Phi_s(no, k);
  for (int j = 0; j < ni; ++j) {
    const StateSpaceInput& in = spec.inputs[j];
    const std::string field = "inputs[" + std::to_string(j) + "]";
    check_node(modal, in.node, field + ".node");
    const Vector3d d = unit_direction(in.direction, field + ".direction");
    Phi_a.row(j) = modal_influence(modal, chosen, in.node, in.kind == StateSpaceInput::Kind::Moment, d);
    out.input_names.push_back(!in.name.empty() ? in.name
                                               : std::string(in.kind == StateSpaceInput::Kind::Force ? "force_" : "moment_") +
                                                     direction_label(d) + "@" + std::to_string(in.node));
  }
  std::vector<bool> from_rate(no);
  for (int j = 0; j < no; ++j) {
    const StateSpaceOutput& s = spec.outputs[j];
    const std::string field = "outputs[" + std::to_string(j) + "]";
    check_node(modal, s.node, field + ".node");
    const Vector3d d = unit_direction(s.direction, field + ".direction");
    using K = StateSpaceOutput::Kind;
    const bool rotation = s.kind == K::Rotation || s.kind == K::Rate;
    from_rate[j] = s.kind == K::Velocity || s.kind == K::Rate;
    Phi_s.row(j) = modal_influence(modal, chosen, s.node, rotation, d);
    static const char* kinds[] = {"displacement_", "velocity_", "rotation_", "rate_"};
    out.output_names.push_back(!s.name.empty() ? s.name
                                              : std::string(kinds[static_cast<int>(s.kind)]) + direction_label(d) + "@" +
                                                    std::to_string(s.node));
  }

  out.A = Eigen::MatrixXd::Zero(n, n);
  out.B = Eigen::MatrixXd::Zero(n, ni);
  out.C = Eigen::MatrixXd::Zero(no, n);
  out.D = Eigen::MatrixXd::Zero(no, ni);
  for (int m = 0; m < k; ++m) {
    const Mode& mode = modal.modes[chosen[m]];
    // Omega^2 is the eigenvalue (negative for an unstable mode: then -Omega^2 > 0 in A); the
    // damping term uses |omega| = sqrt(|lambda|).
    const double omega = std::sqrt(std::abs(mode.eigenvalue));
    out.frequencies_hz(m) = mode.frequency_hz;
    out.damping(m) = zeta[m];
    out.A(m, k + m) = 1.0;
    out.A(k + m, m) = -mode.eigenvalue;
    out.A(k + m, k + m) = -2.0 * zeta[m] * omega;
  }
  const Eigen::MatrixXd modal_input = Phi_a.transpose();  // k x ni: generalized force per unit input
  if (spec.actuator_dynamics) {
    out.A.block(k, 2 * k, k, ni) = modal_input;
    out.A.block(2 * k, 2 * k, ni, ni) = spec.actuator_a * Eigen::MatrixXd::Identity(ni, ni);
    out.B.block(2 * k, 0, ni, ni) = spec.actuator_b * Eigen::MatrixXd::Identity(ni, ni);
  } else {
    out.B.block(k, 0, k, ni) = modal_input;
  }
  for (int j = 0; j < no; ++j) out.C.block(j, from_rate[j] ? k : 0, 1, k) = Phi_s.row(j);

  // (append, not "q" + std::string: GCC 12's -Wrestrict misfires on "q" + std::string.)
  for (int m = 0; m < k; ++m) out.state_names.push_back(std::string("q").append(std::to_string(chosen[m] + 1)));
  for (int m = 0; m < k; ++m) out.state_names.push_back(std::string("q").append(std::to_string(chosen[m] + 1)).append("_dot"));
  for (int j = 0; j < na; ++j) out.state_names.push_back("F:" + out.input_names[j]);
  return out;
}

}  // namespace scole
