#pragma once
// The paper's analysis cases of the laboratory structure (Tables 4 and 5).
#include <optional>
#include <string>

#include "engine/analysis/floating_system.hpp"
#include "engine/analysis/modal_analysis.hpp"
#include "engine/model/lab_preset.hpp"

namespace scole {

enum class LabCase {
  Actual,         // suspended by the cable, gravity, static equilibrium
  MasslessCable,  // as Actual with the cable's mass neglected (condensed onto the joint)
  ZeroGravity,    // free in space: no cable, no gravity, six rigid-body modes
  RigidAntenna,   // ZeroGravity with the antenna rigid
  Cantilever      // appendage clamped at the mast base, gravity at a roll angle
};

std::optional<LabCase> parse_lab_case(const std::string& name);
std::string lab_case_name(LabCase c);

// Where the universal joint goes (the paper's Table 3 gives absolute coordinates, placed
// above the paper's own computed true mass centre).
enum class JointPlacement {
  Table3,             // the joint at Table 3's coordinates (or LabParams::joint_*)
  AboveTrueMassCenter // directly above this model's deformed mass centre, at the paper's height
                      // above it (0.01193408 ft): the equilibrium is horizontal, as in the paper
};
inline constexpr double kPaperJointAboveTrueMassCenter = 0.49366246 - 0.48172838;

struct LabCaseModel {
  Structure structure;
  SystemOptions options;
  ModalOptions modal;
};

// The structure and analysis options of a case. `roll_deg` rotates gravity about x_O
// for the cantilever (0 = appendage hanging below its base, 180 = above it).
LabCaseModel build_lab_case(LabCase c, const LabParams& params, const SystemOptions& base_options, double roll_deg = 0.0,
                            JointPlacement placement = JointPlacement::Table3);

// Table 4 pairs the paper's rows with our modes by shape, not by position (docs/validation.md).
// A mode's family: rigid (eigenvalue 0), cable string (more than kCableStringShare of its kinetic
// energy in the cable), or the rest (shuttle and appendage: pendulum, bending, bounce).
enum class ModeFamily { Rigid, CableString, Structure };
inline constexpr double kCableStringShare = 0.5;
ModeFamily mode_family(const Mode& m);
std::string mode_family_name(ModeFamily f);  // "rigid", "cable-string", "structure"
// The paper's rows and our modes, each with its family (a paper row's family: 0 Hz rigid; the
// rows the massless-cable column leaves empty, 12, 13, 16, 17, cable string; the others
// structure). The k-th row of a family is paired with the k-th mode (ascending frequency) of the
// same family: the result gives each row's mode index, or -1 when that family has no mode left.
std::vector<int> pair_rows_by_family(const std::vector<ModeFamily>& rows, const std::vector<ModeFamily>& modes);

// The deformed mass centre of the suspended structure held horizontal (independent of B).
Vector3d true_mass_center(const LabParams& params, const SystemOptions& options);

}  // namespace scole
