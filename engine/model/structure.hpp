#pragma once
// A structure description, independent of how it is discretised or analysed.
// Units: ft, slug, lb, s.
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
};

struct LumpedMass {
  int node = 0;
  double mass = 0;
  std::string name;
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
  std::optional<RigidBody> body;      // floating rigid body with attached members
  std::optional<UniversalJoint> joint;
  Vector3d gravity = Vector3d::Zero();  // acceleration vector, ft/s^2
  std::map<std::string, int> node_tags; // "joint", "mast_base", "mast_tip", "hub", "anchor"
};

}  // namespace scole
