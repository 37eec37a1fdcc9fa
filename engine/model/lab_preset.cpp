#include "engine/model/lab_preset.hpp"

#include <cmath>

#include "engine/fem/assembly.hpp"
#include "engine/fem/mesh.hpp"
#include "engine/model/lab_data.hpp"

namespace scole {

LabParams lab_defaults() {
  LabParams p;
  p.joint_x = lab::kUniversalJoint.x();
  p.joint_y = lab::kUniversalJoint.y();
  p.joint_z = lab::kUniversalJoint.z();
  p.gravity = lab::kStandardGravity;
  p.cable_length = lab::kCableLength;
  p.mast_length = mast_length_from_table3();
  return p;
}

namespace {

Matrix3d point_inertia(double m, const Vector3d& r) { return m * (r.squaredNorm() * Matrix3d::Identity() - r * r.transpose()); }

// Appendage-only structure (mast + antenna + their lumped masses), shared by the full
// model and by the plate-inertia recovery.
void add_appendage(Structure& s, const LabParams& p) {
  const Vector3d base = lab::kMastAttachment;
  const Vector3d tip = base - Vector3d(0, 0, p.mast_length);
  const double a = deg2rad(p.hub_angle_deg);
  const Vector3d hub = tip + lab::kAntennaTube * Vector3d(std::cos(a), std::sin(a), 0);
  const int i0 = static_cast<int>(s.nodes.size());
  s.nodes.push_back(base);  // i0
  s.nodes.push_back(tip);   // i0+1 (vertex 0 of the hexagon)
  s.nodes.push_back(hub);   // i0+2
  // Vertices: the tip sits at angle a+180 deg seen from the hub; the others follow every 60 deg.
  std::vector<int> vertex{i0 + 1};
  for (int k = 1; k < 6; ++k) {
    const double ang = a + kPi + k * kPi / 3.0;
    s.nodes.push_back(hub + lab::kAntennaTube * Vector3d(std::cos(ang), std::sin(ang), 0));
    vertex.push_back(static_cast<int>(s.nodes.size()) - 1);
  }
  s.members.push_back({i0, i0 + 1, lab::kMast, p.mast_elements, "mast"});
  for (int k = 0; k < 6; ++k)
    s.members.push_back({vertex[k], vertex[(k + 1) % 6], lab::kAntenna, p.antenna_elements_per_tube, "antenna"});
  for (int k = 0; k < 6; ++k) s.members.push_back({i0 + 2, vertex[k], lab::kAntenna, p.antenna_elements_per_tube, "antenna"});
  s.lumped_masses.push_back({i0 + 1, lab::kTipMass, "antenna attachment"});
  s.lumped_masses.push_back({i0 + 2, lab::kHubMass, "antenna hub"});
  s.node_tags["mast_base"] = i0;
  s.node_tags["mast_tip"] = i0 + 1;
  s.node_tags["hub"] = i0 + 2;
  for (int k = 1; k < 6; ++k) s.node_tags["vertex_" + std::to_string(k)] = vertex[k];
}

// Rigid-body mass properties of the appendage about point P: {mass, first moment, inertia}.
struct MassProps {
  double mass;
  Vector3d first_moment;
  Matrix3d inertia;
};
MassProps appendage_mass_props(const LabParams& p, const Vector3d& P) {
  Structure s;
  add_appendage(s, p);
  const Mesh mesh = build_mesh(s);
  std::vector<int> all(mesh.nodes.size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  const NodeSet set = make_node_set(mesh, all);
  const Eigen::MatrixXd R = rigid_field(mesh, set, P);
  const Eigen::MatrixXd Mr = R.transpose() * (assemble_mass(mesh, set) * R);
  // Mr = [[m I, -S~], [S~, I_P]] with S the first moment about P.
  const Matrix3d c = Mr.block<3, 3>(3, 0);  // = S~
  return {Mr(0, 0), Vector3d(c(2, 1), c(0, 2), c(1, 0)), Mr.block<3, 3>(3, 3)};
}

}  // namespace

double mast_length_from_table3() {
  // z first moment of the whole structure about O, as a function of the mast length L:
  // shuttle masses + mast (m' L at its midpoint) + antenna and lumped masses at the tip.
  double shuttle = 0;
  for (const auto& pm : lab::kShuttleMasses) shuttle += pm.mass * pm.z;
  const double mast_m = lab::kMast.mass_per_length;
  const double tip_m = 12 * lab::kAntennaTube * lab::kAntenna.mass_per_length + lab::kTipMass + lab::kHubMass;
  const double z0 = lab::kMastAttachment.z();
  auto first_moment = [&](double L) {
    const double total = lab::kPlateMass + 2 * lab::kShuttleMasses[0].mass + lab::kShuttleMasses[2].mass + mast_m * L + tip_m;
    return (shuttle + mast_m * L * (z0 - L / 2) + tip_m * (z0 - L)) / total;
  };
  // Solve first_moment(L) = Table 3 z by Newton (smooth, monotone near 10 ft).
  double L = lab::kMastLength;
  for (int it = 0; it < 50; ++it) {
    const double h = 1e-6, f = first_moment(L) - lab::kRigidMassCenter.z();
    const double df = (first_moment(L + h) - first_moment(L - h)) / (2 * h);
    const double step = f / df;
    L -= step;
    if (std::abs(step) < 1e-13) break;
  }
  return L;
}

Structure build_lab_structure(const LabParams& p) {
  Structure s;
  add_appendage(s, p);
  const Vector3d B(p.joint_x, p.joint_y, p.joint_z);

  // Shuttle: plate at O plus the Table 2 masses. The plate inertia about O is what
  // remains of the paper's I_B (about the Table 3 joint) after every other part.
  const Vector3d B_paper = lab::kUniversalJoint;
  Matrix3d others = Matrix3d::Zero();
  RigidBody body;
  body.mass = lab::kPlateMass;
  Vector3d first = Vector3d::Zero();
  for (const auto& pm : lab::kShuttleMasses) {
    const Vector3d r(pm.x, pm.y, pm.z);
    others += point_inertia(pm.mass, r - B_paper);
    body.mass += pm.mass;
    first += pm.mass * r;
    body.point_masses.push_back({pm.name, pm.mass, r});
  }
  others += appendage_mass_props(p, B_paper).inertia;
  const Matrix3d plate_about_O = lab::inertia_about_joint() - others - point_inertia(lab::kPlateMass, -B_paper);
  body.point_masses.insert(body.point_masses.begin(), {"shuttle plate", lab::kPlateMass, Vector3d::Zero()});
  body.mass_center = first / body.mass;
  // Inertia of the shuttle about its own mass centre.
  Matrix3d about_center = plate_about_O + point_inertia(lab::kPlateMass, -body.mass_center);
  for (const auto& pm : lab::kShuttleMasses)
    about_center += point_inertia(pm.mass, Vector3d(pm.x, pm.y, pm.z) - body.mass_center);
  body.inertia_about_center = about_center;
  body.reference_point = B;
  body.attached_nodes = {s.node_tags.at("mast_base")};
  // Display outline of the plate (planform sketch: rear edge 2.6708 ft behind O).
  body.outline = {{-2.6708, -1.9, 0}, {1.6, -1.9, 0}, {3.6, -0.6, 0}, {3.9, 0, 0},
                  {3.6, 0.6, 0},      {1.6, 1.9, 0},  {-2.6708, 1.9, 0}};
  s.body = body;

  if (p.include_cable) {
    s.nodes.push_back(B + Vector3d(0, 0, p.cable_length));
    const int anchor = static_cast<int>(s.nodes.size()) - 1;
    s.nodes.push_back(B);
    const int end = anchor + 1;
    BeamSection cable = lab::kCable;
    if (p.cable_massless) {
      cable.mass_per_length = 0;
    }
    s.members.push_back({anchor, end, cable, p.cable_elements, "cable"});
    s.supports.push_back(anchor);
    s.joint = UniversalJoint{end};
    s.node_tags["anchor"] = anchor;
    s.node_tags["cable_end"] = end;
  }
  s.gravity = Vector3d(0, 0, -p.gravity);
  return s;
}

}  // namespace scole
