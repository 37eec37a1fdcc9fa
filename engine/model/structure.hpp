#pragma once
// A structure description, independent of how it is discretised or analysed.
// Units: ft, slug, lb, s.
#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "engine/common/geometry.hpp"
#include "engine/fem/beam_element.hpp"

namespace scole {

struct Member {
  int from = 0, to = 0;  // indices into Structure::nodes
  BeamSection section;
  int elements = 1;      // finite elements along the member
  std::string group;     // "cable", "mast", "antenna", ... (for display and options)
  // Direction of the section's local y axis (global axes; made normal to the member). Zero:
  // the default rule of beam_local_axes.
  Vector3d orientation = Vector3d::Zero();
  ReleaseMask releases_from = 0, releases_to = 0;  // moment releases (hinges) at each end
};

// DOF indices of a node: 0..5 = ux uy uz rx ry rz (global axes, or member axes for releases).
using DofMask = unsigned;
inline constexpr DofMask kAllDofs = 0x3f;

struct LumpedMass {
  int node = 0;
  double mass = 0;
  std::string name;
  // Rotary inertia about the mass's own centre (global axes), slug ft^2, and the centre's
  // offset from the node (a rigid offset), ft.
  Matrix3d inertia = Matrix3d::Zero();
  Vector3d offset = Vector3d::Zero();
};

// A support fixing some DOFs of a node (global axes).
struct DofSupport {
  int node = 0;
  DofMask dofs = kAllDofs;
};

// A linear spring, per DOF in global axes: between nodes a and b, or from a to the ground
// when b < 0. stiffness[0..2] in lb/ft, stiffness[3..5] in ft lb/rad.
struct Spring {
  int a = 0, b = -1;
  std::array<double, 6> stiffness{};
};

// A rigid link: the slave node's displacements follow the master node's rigidly
// (u_s = u_m + theta_m x (x_s - x_m), theta_s = theta_m), on the DOFs in `dofs` (default all).
struct RigidLink {
  int master = 0, slave = 0;
  DofMask dofs = kAllDofs;
};

// A point mass rigidly carried by the rigid body (used for inertia bookkeeping and display).
struct BodyPointMass {
  std::string name;
  double mass = 0;
  Vector3d position = Vector3d::Zero();
};

// The shuttle: a rigid body with a reference point (the universal joint B) about which
// the rotations are taken, and structure nodes clamped to it (the mast base).
struct RigidBody {
  double mass = 0;                                // total, incl. point masses
  Vector3d mass_center = Vector3d::Zero();        // body frame
  Matrix3d inertia_about_center = Matrix3d::Zero();
  Vector3d reference_point = Vector3d::Zero();    // B
  std::vector<int> attached_nodes;                // nodes clamped to the body
  std::vector<BodyPointMass> point_masses;        // for display (already in mass/inertia)
  std::vector<Vector3d> outline;                  // display only
};

// Universal joint: the ground-side node `ground_node` (cable end) shares its
// translations with the rigid body's reference point; no moment passes.
struct UniversalJoint {
  int ground_node = 0;
};

struct Structure {
  std::vector<Vector3d> nodes;
  std::vector<Member> members;
  std::vector<LumpedMass> lumped_masses;
  std::vector<int> supports;          // clamped nodes (all 6 DOF fixed)
  std::vector<DofSupport> dof_supports;  // nodes with only some DOFs fixed
  std::vector<Spring> springs;
  std::vector<RigidLink> links;
  std::optional<RigidBody> body;      // floating rigid body with attached members
  std::optional<UniversalJoint> joint;
  Vector3d gravity = Vector3d::Zero();  // acceleration vector, ft/s^2
  std::map<std::string, int> node_tags; // "joint", "mast_base", "mast_tip", "hub", "anchor"
  // Named node sets (actuator/sensor placement, descriptions, plots): name -> node indices.
  std::map<std::string, std::vector<int>> node_sets;
  // Held by the ground: a support (any DOFs) or a grounded spring.
  bool is_held() const {
    bool grounded = false;
    for (const auto& sp : springs) grounded = grounded || sp.b < 0;
    return !supports.empty() || !dof_supports.empty() || grounded;
  }
};

}  // namespace scole
