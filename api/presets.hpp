#pragma once
// GET /api/presets: the lab model, every registered job kind (summary, params_schema, an
// example spec with defaults) and named scenarios, all derived from the job-kind registry.
#include <nlohmann/json.hpp>

namespace scole::api {
struct JobKind;
nlohmann::json presets_document();
// A kind's named scenarios: its params_schema's "x-scenarios" list ({name, summary, params})
// if present, else one per value of each enumerated parameter (e.g. "case"), other
// parameters at their defaults, followed by its "x-scenarios-extra" list ({name, summary, params})
// if any. Each is {name: "kind/label", kind, summary, spec}.
nlohmann::json scenarios_of(const JobKind& kind);
}  // namespace scole::api
