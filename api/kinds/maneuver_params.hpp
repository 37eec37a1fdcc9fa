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

// A rotation axis parameter ("axis" of the maneuver kinds and of stability): "roll", "pitch",
// "yaw" (x_O, y_O, z_O) or a vector [x, y, z] in body axes (normalized to unit length).
Vector3d axis_vector(const json& axis);
// Takes a vector axis out of `params` (validated at `path`; returned as a unit vector) so the
// parameter table sees only the names; null when the axis is a name or absent.
json take_vector_axis(json& params, const std::string& path);
// `params` with a vector axis replaced by "roll", for the table's spec() (the caller sets the axis).
json with_named_axis(const json& params);
// Widens the table's schema of "axis" to a name or a vector.
void widen_axis_schema(json& params_schema);

}  // namespace scole::api
