#pragma once
// A node reference in a job spec: a structure node index (integer) or a node name
// (the custom structure's "node_names", or a lab node tag such as "mast_tip", "hub", "joint").
// One resolver for every place that names a node (supports, springs, actuators, sensors, ...).
#include <nlohmann/json.hpp>
#include <string>

#include "engine/model/structure.hpp"

namespace scole::api {

// Throws ApiError naming `path` for a wrong type, an index out of range or an unknown name
// (the message lists the known names).
int resolve_node_ref(const nlohmann::json& ref, const std::string& path, const Structure& s);

// The JSON Schema of a node reference.
nlohmann::json node_ref_schema();

}  // namespace scole::api
