#pragma once
// Element counts for members without an explicit count (Member::elements == kAutoElements):
// fine enough that every requested mode is converged.
//
// Criterion, per member, from the highest requested circular frequency w (rad/s) of the current
// mesh (an upper bound of the converged one, so the choice is on the safe side):
//   bending  k_b = (w^2 m / EI)^(1/4),  h <= kBendingKh / k_b   (Hermite cubic, consistent mass:
//            frequency error ~ (k h)^4 / 1440, about 0.07 % at k h = 1)
//   axial    k_a = w sqrt(m / EA),      h <= kBarKh / k_a       (linear, error ~ (k h)^2 / 24,
//   torsion  k_t = w sqrt(m r^2 / GJ),  h <= kBarKh / k_t        about 0.09 % at k h = 0.15)
// starting from kStartElements per member (at least enough degrees of freedom for the modes
// asked for), refining until the mesh meets the criterion of its own frequencies (at most
// kMaxRefinements solves), within kMaxElementsPerMember and kMaxElements in all.
#include <memory>
#include <vector>

#include "engine/analysis/modal_analysis.hpp"
#include "engine/fem/mesh.hpp"

namespace scole {

// kAutoElements and kStartElements are in engine/fem/mesh.hpp (build_mesh meshes an automatic
// member with kStartElements when nobody chose).
inline constexpr double kBendingKh = 1.0;
inline constexpr double kBarKh = 0.15;
inline constexpr int kMaxRefinements = 4;

struct ElementChoice {
  bool automatic = false;           // some member had no explicit count
  std::vector<int> per_member;      // final counts (explicit ones unchanged)
  int total = 0;
  int solves = 0;                   // eigensolutions done to choose
  bool converged = true;            // false when the limits stopped the refinement
  double criterion_frequency_hz = 0;  // the highest requested mode's frequency on the final mesh
};

// Elements a member needs for circular frequency `omega` (the criterion above), >= 1.
int elements_for_frequency(const Member& m, double length, double omega);

// Modes of `s` with automatic element counts resolved: the final structure, its system and the
// modal result on it (the last solve; no extra one). With no automatic member it is one solve.
struct ConvergedModes {
  Structure structure;
  std::unique_ptr<FloatingSystem> system;
  ModalResult result;
  ElementChoice choice;
};
ConvergedModes modes_with_converged_mesh(const Structure& s, const SystemOptions& so, const ModalOptions& opt,
                                         const ProgressFn& progress = {});

// Automatic counts replaced by kStartElements (for callers that need a mesh before any solve,
// e.g. cost estimates and other kinds until they choose their own).
Structure with_start_elements(const Structure& s);

}  // namespace scole
