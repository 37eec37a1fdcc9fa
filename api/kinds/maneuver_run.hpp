#pragma once
// The engine half of the "maneuver" job kind: a normalized spec's simulation, before it becomes
// JSON. The kind's run() serialises it; the validation report (api/validation_maneuver.cpp)
// reads the engine's results and summary from it directly.
#include <memory>

#include "api/job_kind.hpp"
#include "engine/analysis/lab_cases.hpp"
#include "engine/sim/maneuver_simulation.hpp"

namespace scole::api {

struct ManeuverSimulation {
  LabCaseModel lab;
  std::unique_ptr<const FloatingSystem> system;  // the model refers to it: stable address
  QuasimodalSetup setup;
  std::unique_ptr<const QuasimodalModel> model;
  ManeuverSimulationSpec spec;
  ManeuverResult result;
  double model_ms = 0, integration_ms = 0;
};

// `normalized_spec`: a "maneuver" spec as normalize_spec returns it. Throws as the engine does;
// an integration that fails is returned (result.summary), not thrown.
ManeuverSimulation simulate_maneuver_spec(const json& normalized_spec, const ProgressFn& progress = {});

}  // namespace scole::api
