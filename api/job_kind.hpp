#pragma once
// A job kind is the unit that the CLI, the queue and the server know about.
// Adding a kind = one file in api/kinds/ plus one line in api/kinds/builtin.cpp;
// the queue, the store and the UI shell never change.
#include <cstddef>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/common/progress.hpp"

namespace scole::api {

using nlohmann::json;

// A job made of other jobs (the "study" kind, api/kinds/study.hpp) runs its cases through a
// ChildRunner that whoever runs it passes in: the server's worker pool stores each case as a job
// of its own (content-hash cached, queued for any worker: server/workers.cpp), `scole run` and
// the job process run them one after the other in the process (inline_child_runner). The api
// thereby never includes server or db code.
struct ChildResult {
  std::string job_id;       // the stored child job; empty when run inline
  bool succeeded = false;
  bool cached = false;      // answered from a stored result of an identical spec
  json result;              // succeeded: the child's result (dropped after the callback)
  std::string code, message, field;  // failed or cancelled: its error
};
// Called once per case as it finishes (in any order; never concurrently).
using ChildDone = std::function<void(std::size_t index, const ChildResult& result)>;
// Runs `count` cases; spec_of(i) is case i's normalized spec. Reports progress (fraction of the
// cases finished) through `progress`; when that answers false, the cases not yet finished are
// cancelled and scole::Cancelled is thrown.
using ChildRunner = std::function<void(std::size_t count, const std::function<json(std::size_t)>& spec_of,
                                       const ChildDone& done, const ProgressFn& progress)>;
// Runs the cases one after the other in this process (api::run_spec), nothing stored.
ChildRunner inline_child_runner();

struct JobKind {
  std::string name;     // "modes", "stability", ...
  std::string summary;  // one line for /api/presets, OpenAPI and `scole run --help`
  // Validates a whole spec {"kind","model","params"} and returns it normalized:
  // defaults filled in, so equal normalized specs mean equal results (content hash).
  // Throws ApiError (400, field named) on bad input. Must be fast: runs on HTTP threads.
  std::function<json(const json& spec)> normalize;
  // Runs a normalized spec. Reports progress; throws scole::Cancelled when asked to stop.
  std::function<json(const json& normalized_spec, const ProgressFn& progress)> run;
  // JSON Schema of "params" (for the OpenAPI document and the dashboard's forms).
  json params_schema = json::object();
  // The engine's defaults of the parameters bound to an engine spec member, keyed by parameter
  // path ("duration_s", "gain_schedule.R_to"); from the kind's ParamTable (api/param_table.hpp).
  // A test checks them against params_schema's and normalize's defaults.
  std::function<json()> engine_defaults;
  // Set for a kind made of other jobs (study): run with the caller's ChildRunner. Such a job
  // only coordinates (no physics of its own), so the server runs it on the worker thread, never
  // in a job process; `run` is then the same with inline_child_runner().
  std::function<json(const json& normalized_spec, const ProgressFn& progress, const ChildRunner& children)>
      run_with_children;
};

// All registered kinds, in registration order (built-ins registered on first use).
const std::vector<JobKind>& job_kinds();
const JobKind* find_job_kind(const std::string& name);

// Validates the envelope and dispatches to the kind. Throws ApiError
// ("unknown_kind" 400, "invalid_field" 400, ...); api::job_failure_of maps whatever it throws.
json normalize_spec(const json& spec);
// Runs an already normalized spec. Throws what the kind and the engine throw (InputError,
// NumericalError, Cancelled, ...): api::job_failure_of maps it to the job's error.
json run_spec(const json& normalized_spec, const ProgressFn& progress = {});
// The same for a kind with run_with_children (other kinds ignore `children`).
json run_spec(const json& normalized_spec, const ProgressFn& progress, const ChildRunner& children);
// Whether the kind of this normalized spec runs child jobs (JobKind::run_with_children).
bool runs_children(const json& normalized_spec);

// Whether this process exists only to run the current job (`scole job-runner`, `scole run`):
// only then may a job take the process down on purpose (selftest's params.crash). False in the
// server's own process, where jobs run on worker threads (--job-runner thread).
void set_dedicated_job_process(bool dedicated);
bool dedicated_job_process();

}  // namespace scole::api
