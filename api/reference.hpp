#pragma once
// The paper's published numbers (docs/reference/paper-values.json), compiled in.
#include <nlohmann/json.hpp>

namespace scole::api {
const nlohmann::json& paper_values();
}  // namespace scole::api
