#pragma once
// The laboratory SCOLE built from the paper's data. Every reconstruction choice the
// paper leaves open is a named parameter here (see docs/model.md).
#include <string>

#include "engine/model/structure.hpp"

namespace scole {

enum class MastPreload {
  Distributed,   // each mast section carries the weight below it (from the static solution)
  UniformWeight  // the whole mast carries the full appendage weight (the paper's apparent choice)
};

struct LabParams {
  // Converged mesh (frequencies change < 0.1 % on refinement); the paper's Fig. 3 is not printed.
  int mast_elements = 10;
  int antenna_elements_per_tube = 4;
  int cable_elements = 12;
  double hub_angle_deg = 60.0;   // direction mast tip -> hub, from +x_O toward +y_O
  double gravity = 32.174;       // ft/s^2, along -Z
  double joint_x = 0, joint_y = 0, joint_z = 0;  // defaults: Table 3 universal joint (set in lab_defaults)
  bool include_cable = true;
  bool cable_massless = false;
  double cable_length = 11.0;
  // Clamped (free) length of the mast below the Table 3 attachment point. Default: derived
  // so that the rigid-body mass centre z equals Table 3's (9.955 ft; the text says a 10-ft tube).
  double mast_length = 10.0;
};

LabParams lab_defaults();

// The mast length that puts the rigid-body mass centre at Table 3's z (the appendage's mass
// kept, its antenna plane raised): the z first moment is linear in the length.
double mast_length_from_table3();

// Builds the structure in the body frame x_O y_O z_O (origin: shuttle plate mass centre).
// The plate inertia is recovered from the paper's I_B minus every other part about B.
Structure build_lab_structure(const LabParams& p);

}  // namespace scole
