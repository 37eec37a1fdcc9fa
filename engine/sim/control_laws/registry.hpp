#pragma once
// The feedback laws of a maneuver run: each is one file in this folder defining a factory, and
// one line in registry.cpp. A law is a ManeuverContribution that commands the modal actuators
// (modal laws, see modal_feedback.hpp) or discrete actuators of its own (decentralized).
#include <memory>
#include <vector>

#include "engine/sim/maneuver_contribution.hpp"
#include "engine/sim/maneuver_simulation.hpp"

namespace scole {

using ControlLawFactory = std::unique_ptr<ManeuverContribution> (*)(const QuasimodalModel& plant, const ManeuverSimulationSpec& spec);

struct ControlLawEntry {
  FeedbackLaw law;
  const char* name;         // as the job spec names it ("natural", ...)
  bool uses_gain_schedule;  // accepts FeedbackSpec::schedule (Fig. 16)
  ControlLawFactory make;   // null: no feedback
};

const std::vector<ControlLawEntry>& control_laws();
const ControlLawEntry& control_law(FeedbackLaw law);  // InputError for an unregistered law

}  // namespace scole
