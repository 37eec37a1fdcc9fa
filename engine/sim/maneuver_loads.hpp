#pragma once
// The contributions every maneuver may have besides its feedback law: the maneuver itself
// (Eq. 7 on the shuttle, or Eq. 12's distributed forces), the rigid-body gravity correction
// (Fig. 12a) and open-loop shape control (Figs. 14, 15).
#include <memory>

#include "engine/sim/maneuver_contribution.hpp"
#include "engine/sim/maneuver_simulation.hpp"

namespace scole {

std::unique_ptr<ManeuverContribution> make_maneuver_moment(const QuasimodalModel& plant, ManeuverActuation actuation);
std::unique_ptr<ManeuverContribution> make_gravity_correction(const QuasimodalModel& plant);
std::unique_ptr<ManeuverContribution> make_shape_control(const ManeuverSimulationSpec& spec);

}  // namespace scole
