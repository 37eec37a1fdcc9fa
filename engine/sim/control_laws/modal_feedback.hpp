#pragma once
// Modal feedback (Eqs. 20-25): on each of the `controlled_modes` lowest modes the command
// f_c,r = -(g1 u_r + g2 u_r' + g3 u_r''), u'' from the model (modal observability, as the paper
// assumes). The gains are designed per mode by the law, once per level of the gain schedule
// (Fig. 16; one level without it): the schedule's level changes are restarts of the integrator.
#include <functional>
#include <memory>
#include <string>

#include "engine/control/modal_control.hpp"
#include "engine/sim/maneuver_contribution.hpp"
#include "engine/sim/maneuver_simulation.hpp"

namespace scole {

// design(r, omega_sq, R): the gains of mode r (0-based) with the signed eigenvalue omega_sq (an
// unstable premaneuver mode gets a design for the plant it is) under the natural-control
// weight R of the current schedule level (FeedbackSpec::R without a schedule).
using ModalGainDesign = std::function<ModalGains(int r, double omega_sq, double R)>;

// `records_weight`: the history gets R(t) (natural control).
std::unique_ptr<ManeuverContribution> make_modal_feedback(std::string name, const QuasimodalModel& plant,
                                                          const ManeuverSimulationSpec& spec, const ModalGainDesign& design,
                                                          bool records_weight = false);

}  // namespace scole
