#include "api/job_kind.hpp"

#include <atomic>

#include "api/errors.hpp"
#include "api/kinds/builtin.hpp"

namespace scole::api {

const std::vector<JobKind>& job_kinds() {
  static const std::vector<JobKind> kinds = builtin_job_kinds();
  return kinds;
}

const JobKind* find_job_kind(const std::string& name) {
  for (const auto& k : job_kinds())
    if (k.name == name) return &k;
  return nullptr;
}

static std::string known_kinds_list() {
  std::string s;
  for (const auto& k : job_kinds()) s += (s.empty() ? "" : ", ") + k.name;
  return s.empty() ? "(none)" : s;
}

json normalize_spec(const json& spec) {
  if (!spec.is_object()) throw ApiError(400, "invalid_spec", "a job spec must be a JSON object", "");
  if (!spec.contains("kind")) throw invalid_field("kind", "missing (known kinds: " + known_kinds_list() + ")");
  if (!spec["kind"].is_string()) throw invalid_field("kind", "must be a string");
  const std::string name = spec["kind"].get<std::string>();
  const JobKind* kind = find_job_kind(name);
  if (!kind) throw ApiError(400, "unknown_kind", "unknown kind '" + name + "' (known kinds: " + known_kinds_list() + ")", "kind");
  for (auto it = spec.begin(); it != spec.end(); ++it)
    if (it.key() != "kind" && it.key() != "model" && it.key() != "params")
      throw invalid_field(it.key(), "unknown top-level field (allowed: kind, model, params)");
  return kind->normalize(spec);
}

json run_spec(const json& normalized_spec, const ProgressFn& progress) {
  const JobKind* kind = find_job_kind(normalized_spec.at("kind").get<std::string>());
  if (!kind) throw ApiError(400, "unknown_kind", "unknown kind", "kind");
  // The engine's exceptions pass through: api::job_failure_of names them (api/job_failure.hpp).
  return kind->run(normalized_spec, progress);
}

namespace {
std::atomic<bool> g_dedicated_job_process{false};
}

void set_dedicated_job_process(bool dedicated) { g_dedicated_job_process = dedicated; }
bool dedicated_job_process() { return g_dedicated_job_process; }

}  // namespace scole::api
