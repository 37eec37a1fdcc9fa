#pragma once
// Topology and stiffness checks of a structure before it is analysed: connected pieces,
// coincident nodes and mechanisms (DOFs nothing holds). The api turns the findings into
// errors naming the field; the engine itself stays silent about them.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/model/structure.hpp"

namespace scole {

// "ux" "uy" "uz" "rx" "ry" "rz" for d = 0..5.
const char* dof_name(int d);

// Nodes a member, a spring between nodes or a rigid link touches.
std::vector<char> structural_nodes(const Structure& s);

// The connected pieces of the structural nodes (joined by members, springs between nodes and
// rigid links), each sorted, in the order of their lowest node.
std::vector<std::vector<int>> structure_pieces(const Structure& s);

// The first pair (i < j) of nodes closer than `tolerance` (ft) that no spring or rigid link
// joins, if any.
std::optional<std::pair<int, int>> coincident_nodes(const Structure& s, double tolerance);

struct FreeDof {
  int node = 0;  // structure node
  int dof = 0;   // 0..5 (global axes)
};

// Relative tolerance of the mechanism check: a DOF is free when its pivot in the LDL^T
// factorisation of the Jacobi-scaled stiffness (unit diagonal) falls below this.
inline constexpr double kMechanismTolerance = 1e-10;
// The check reports at most this many free DOFs found by factorisation (besides the DOFs with
// no stiffness at all).
inline constexpr int kMaxMechanismDofs = 24;

// The DOFs of a mechanism: the stiffness (one element per member, supports, springs and links
// applied) is Jacobi-scaled and factorised LDL^T (AMD order); the first pivot below
// kMechanismTolerance marks a free DOF, which is grounded and the factorisation repeated
// (a rank-revealing elimination). DOFs with no stiffness at all come first. A structure the
// ground does not hold (no support, no grounded spring) legitimately has 6 rigid-body modes:
// a reference node is held for the check, so that only a mechanism is reported.
std::vector<FreeDof> mechanism_dofs(const Structure& s);

}  // namespace scole
