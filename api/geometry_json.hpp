#pragma once
// The discretised structure as JSON (for drawing): nodes, elements, groups, tags, shuttle.
#include <nlohmann/json.hpp>
#include <vector>

#include "engine/analysis/floating_system.hpp"
#include "engine/analysis/modal_analysis.hpp"

namespace scole::api {

nlohmann::json vec3_json(const Vector3d& v);
void write_geometry(nlohmann::json& out, const FloatingSystem& system);
nlohmann::json nodal_json(const std::vector<NodalVector>& v);
// Rigid motion of the shuttle frame in a nodal shape vector: {"translation":[..],"rotation":[..]} of B.
nlohmann::json shuttle_motion_json(const FloatingSystem& system, const std::vector<NodalVector>& shape);

}  // namespace scole::api
