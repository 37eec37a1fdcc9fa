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
};

struct Mesh {
  std::vector<Vector3d> nodes;        // structure nodes first (same indices), then interior nodes
  std::vector<Element> elements;
  std::vector<double> lumped_mass;    // per mesh node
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

// Throws InputError (naming "members[i]...") for degenerate input.
Mesh build_mesh(const Structure& s);

// Nodes reachable from `seeds` through elements without passing through `barriers`.
std::vector<int> connected_nodes(const Mesh& mesh, const std::vector<int>& seeds, const std::vector<int>& barriers);

}  // namespace scole
