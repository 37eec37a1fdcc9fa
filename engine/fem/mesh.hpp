#pragma once
// Discretisation of a Structure's members into beam elements.
#include <map>
#include <string>
#include <vector>

#include "engine/model/structure.hpp"

namespace scole {

struct Element {
  int a = 0, b = 0;  // mesh node indices
  BeamSection section;
  std::string group;
  int member = 0;    // index of the Structure member it discretises
  Vector3d orientation = Vector3d::Zero();  // local y hint (Member::orientation)
  ReleaseMask releases_a = 0, releases_b = 0;  // the member's end releases on its end elements
};

using Matrix6d = Eigen::Matrix<double, 6, 6>;

struct Mesh {
  std::vector<Vector3d> nodes;        // structure nodes first (same indices), then interior nodes
  std::vector<Element> elements;
  std::vector<Matrix6d> lumped_mass;  // per mesh node: rigid-offset mass and rotary inertia
  std::vector<Spring> springs;        // Structure::springs (structure node indices)
  std::vector<RigidLink> links;       // Structure::links
  std::map<std::string, int> node_tags;
  double length(const Element& e) const { return (nodes[e.b] - nodes[e.a]).norm(); }
};

// Limits on problem size, checked before anything is allocated.
inline constexpr int kMaxElements = 4000;
inline constexpr int kMaxElementsPerMember = 500;
// Member::elements == kAutoElements: the count is chosen for the modes wanted
// (engine/analysis/element_count.hpp); build_mesh alone uses kStartElements for it.
inline constexpr int kAutoElements = 0;
inline constexpr int kStartElements = 4;

// The 6x6 nodal mass matrix of a point mass m with inertia J about its centre at `offset` from
// the node: [m I, -m r~; m r~, J + m (r.r I - r r^T)] (u_centre = u + theta x r).
Matrix6d offset_mass_matrix(double m, const Matrix3d& J, const Vector3d& offset);

// Throws InputError (naming "members[i]...") for degenerate input.
Mesh build_mesh(const Structure& s);

// Nodes reachable from `seeds` through elements, springs between nodes and rigid links,
// without passing through `barriers`.
std::vector<int> connected_nodes(const Mesh& mesh, const std::vector<int>& seeds, const std::vector<int>& barriers);

}  // namespace scole
