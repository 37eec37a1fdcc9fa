#pragma once
// A custom structure's rigid body and suspension (docs/structure-format.md, "Rigid body and
// suspension"), the named model presets besides the lab ("orbit", "bus-arrays"), and what the
// job kinds ask of a model: is it clamped, free-floating or suspended, where its joint is.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "api/model_spec.hpp"

namespace scole::api {

// Parses model.rigid_body and model.suspension of a custom structure `m` (already parsed into
// spec.custom: nodes, members, supports, gravity) and adds them to spec.custom and
// spec.normalized. The suspension adds a cable member from a new anchor node (supported) to the
// joint node, and a universal joint there. Throws ApiError naming the field.
void parse_body_and_suspension(const nlohmann::json& m, const std::string& path, ModelSpec& spec);

// The JSON Schema of model.rigid_body and model.suspension (properties of the custom model).
nlohmann::json body_schema_properties();

// True when the custom model declares a suspension (gravity then needs no other support).
bool declares_suspension(const nlohmann::json& m);

// The named presets other than "lab" (each a custom structure built in code).
std::vector<std::string> model_preset_names();  // "orbit", "bus-arrays"
// Returns the preset's ModelSpec (is_lab = false) or nullopt for an unknown name.
std::optional<ModelSpec> named_preset(const std::string& name);
// One-line summaries for /api/presets' models.
nlohmann::json model_presets_json();

enum class Support { Clamped, FreeFloating, Suspended, FreeFree };
Support support_of(const Structure& s);
std::string support_name(Support s);  // "clamped", "free-floating", "suspended", "free-free"

// The structure with its universal joint (the body's reference point, the joint node and the
// cable's anchor) moved to `joint` (body axes). Suspended custom structures only.
Structure with_joint_at(const Structure& s, const Vector3d& joint);

// The maneuver's structure: the cable's mass neglected (as the paper does for the lab, Sec. IX.B).
Structure massless_cable(const Structure& s);

}  // namespace scole::api
