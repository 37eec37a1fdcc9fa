#include "engine/analysis/lab_cases.hpp"

namespace scole {

std::optional<LabCase> parse_lab_case(const std::string& n) {
  if (n == "actual") return LabCase::Actual;
  if (n == "massless-cable") return LabCase::MasslessCable;
  if (n == "zero-gravity") return LabCase::ZeroGravity;
  if (n == "rigid-antenna") return LabCase::RigidAntenna;
  if (n == "cantilever") return LabCase::Cantilever;
  return std::nullopt;
}

std::string lab_case_name(LabCase c) {
  switch (c) {
    case LabCase::Actual: return "actual";
    case LabCase::MasslessCable: return "massless-cable";
    case LabCase::ZeroGravity: return "zero-gravity";
    case LabCase::RigidAntenna: return "rigid-antenna";
    case LabCase::Cantilever: return "cantilever";
  }
  return "actual";
}

Vector3d true_mass_center(const LabParams& params, const SystemOptions& options) {
  LabParams p = params;
  p.include_cable = false;
  const FloatingSystem fs(build_lab_structure(p), options);
  const StaticState st = fs.solve_held(Matrix3d::Identity());
  return fs.joint() + st.first_moment / fs.floating_mass();
}

LabCaseModel build_lab_case(LabCase c, const LabParams& params, const SystemOptions& base, double roll_deg,
                            JointPlacement placement) {
  LabCaseModel m;
  LabParams p = params;
  if (placement == JointPlacement::AboveTrueMassCenter && p.gravity > 0) {
    const Vector3d mc = true_mass_center(p, base);
    p.joint_x = mc.x();
    p.joint_y = mc.y();
    p.joint_z = mc.z() + kPaperJointAboveTrueMassCenter;
  }
  m.options = base;
  m.modal.lab_descriptions = true;  // Table 4's wording, eigenvectors as solved
  switch (c) {
    case LabCase::Actual: break;
    case LabCase::MasslessCable:
      p.cable_massless = true;
      m.modal.condense_massless_ground = true;
      break;
    case LabCase::ZeroGravity:
    case LabCase::RigidAntenna:
      p.include_cable = false;
      p.gravity = 0.0;
      m.options.rigid_group = (c == LabCase::RigidAntenna);
      break;
    case LabCase::Cantilever: p.include_cable = false; break;
  }
  m.structure = build_lab_structure(p);
  if (c == LabCase::Cantilever) {
    // Appendage alone, clamped at the mast base; gravity seen in a frame rolled by roll_deg.
    m.structure.body.reset();
    m.structure.supports = {m.structure.node_tags.at("mast_base")};
    const Matrix3d roll = Eigen::AngleAxisd(deg2rad(roll_deg), Vector3d::UnitX()).toRotationMatrix();
    m.structure.gravity = roll.transpose() * Vector3d(0, 0, -p.gravity);
  }
  return m;
}

ModeFamily mode_family(const Mode& m) {
  if (m.rigid) return ModeFamily::Rigid;
  return m.energy_share.ground > kCableStringShare ? ModeFamily::CableString : ModeFamily::Structure;
}

std::string mode_family_name(ModeFamily f) {
  switch (f) {
    case ModeFamily::Rigid: return "rigid";
    case ModeFamily::CableString: return "cable-string";
    case ModeFamily::Structure: break;
  }
  return "structure";
}

std::vector<int> pair_rows_by_family(const std::vector<ModeFamily>& rows, const std::vector<ModeFamily>& modes) {
  std::vector<int> out(rows.size(), -1);
  std::vector<size_t> next(3, 0);  // per family: the next mode to look at
  for (size_t i = 0; i < rows.size(); ++i) {
    size_t& k = next[static_cast<int>(rows[i])];
    while (k < modes.size() && modes[k] != rows[i]) ++k;
    if (k < modes.size()) out[i] = static_cast<int>(k++);
  }
  return out;
}

}  // namespace scole
