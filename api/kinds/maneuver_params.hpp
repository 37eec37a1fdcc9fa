#pragma once
// Shared parameters of the maneuver job kinds: the minimum-time plan (Eq. 19, Fig. 11).
#include "api/job_kind.hpp"
#include "engine/maneuver/min_time.hpp"

namespace scole::api {

// Validates the plan parameters of `p` into `out` (defaults written out).
void normalize_plan_params(const json& p, json& out);
// The engine spec of normalized plan parameters (the inertia is filled in by the caller).
MinTimeManeuverSpec plan_spec(const json& p);
// JSON Schema properties of the plan parameters.
json plan_params_schema();

}  // namespace scole::api
