#pragma once
// Shared parameters of the maneuver job kinds: the minimum-time plan (Eq. 19, Fig. 11).
#include "api/job_kind.hpp"
#include "api/param_table.hpp"
#include "engine/maneuver/min_time.hpp"

namespace scole::api {

// The plan's parameters (angle, axis, M_max, actuator, bound, sampling), bound to the members of
// the engine's MinTimeManeuverSpec (the inertia is filled in by the kind). `axis` is read by the kind.
const ParamTable<MinTimeManeuverSpec>& plan_params();
// The engine spec of normalized plan parameters (the inertia is filled in by the caller).
inline MinTimeManeuverSpec plan_spec(const json& p) { return plan_params().spec(p); }

}  // namespace scole::api
