#include "api/job_kind.hpp"

#include <algorithm>
#include <atomic>

#include "api/errors.hpp"
#include "api/job_failure.hpp"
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

json run_spec(const json& normalized_spec, const ProgressFn& progress, const ChildRunner& children) {
  const JobKind* kind = find_job_kind(normalized_spec.at("kind").get<std::string>());
  if (!kind) throw ApiError(400, "unknown_kind", "unknown kind", "kind");
  if (kind->run_with_children) return kind->run_with_children(normalized_spec, progress, children ? children : inline_child_runner());
  return kind->run(normalized_spec, progress);
}

bool runs_children(const json& normalized_spec) {
  if (!normalized_spec.is_object() || !normalized_spec.contains("kind") || !normalized_spec["kind"].is_string()) return false;
  const JobKind* kind = find_job_kind(normalized_spec["kind"].get<std::string>());
  return kind && bool(kind->run_with_children);
}

ChildRunner inline_child_runner() {
  return [](std::size_t count, const std::function<json(std::size_t)>& spec_of, const ChildDone& done,
            const ProgressFn& progress) {
    for (std::size_t i = 0; i < count; ++i) {
      if (progress && !progress(static_cast<double>(i) / static_cast<double>(count), "case " + std::to_string(i + 1) + " of " + std::to_string(count)))
        throw Cancelled();
      ChildResult r;
      json spec;
      try {
        spec = spec_of(i);
        // A stop asked while a case runs stops that case too (its progress answers false).
        ProgressFn child_progress;
        if (progress)
          child_progress = [&](double f, std::string_view) {
            return progress((static_cast<double>(i) + std::clamp(f, 0.0, 1.0)) / static_cast<double>(count), "case " + std::to_string(i + 1) + " of " + std::to_string(count));
          };
        r.result = run_spec(spec, child_progress);
        r.succeeded = true;
      } catch (const Cancelled&) {
        throw;
      } catch (...) {
        const JobFailure f = job_failure_of(std::current_exception(), spec);
        r.code = f.code;
        r.message = f.message;
        r.field = f.field;
      }
      done(i, r);
    }
    if (progress && !progress(1.0, "cases finished")) throw Cancelled();
  };
}

namespace {
std::atomic<bool> g_dedicated_job_process{false};
}

void set_dedicated_job_process(bool dedicated) { g_dedicated_job_process = dedicated; }
bool dedicated_job_process() { return g_dedicated_job_process; }

}  // namespace scole::api
