// "selftest": a diagnostic job kind with no physics. It sleeps `steps` times `step_ms`,
// reporting progress at each step, and fails on request. The queue, cancel, timeout and
// crash tests use it so that they do not depend on the engine. Its diagnostic params test the
// job process and the store: `allocate_mb` (allocate and touch that much memory first), `block_ms`
// (sleep without progress), `crash` (raise SIGSEGV or SIGABRT after the last step) and
// `result_kb` (pad the result, to test result limits and storage); a crash or an
// allocation is refused in the server's own process (--job-runner thread), where it would take
// the server down.
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <memory>
#include <thread>
#include <vector>

#include "api/errors.hpp"
#include "api/job_kind.hpp"
#include "api/param_table.hpp"
#include "api/validate.hpp"
#include "engine/common/errors.hpp"

namespace scole::api {

namespace {

constexpr std::int64_t kMaxAllocateMb = 65536;
constexpr std::int64_t kMaxBlockMs = 3600 * 1000;
constexpr std::int64_t kMaxResultKb = 256 * 1024;

const ParamTable<NoEngineSpec>& selftest_params() {
  static const ParamTable<NoEngineSpec> table = [] {
    ParamTable<NoEngineSpec> t;
    t.integer("steps", 1, 1000, 5, "", "number of progress steps");
    t.integer("step_ms", 0, 10000, 10, "ms", "sleep per step, milliseconds");
    t.boolean("fail", false, "fail with a numerical_error after the last step");
    t.choice("crash", {"none", "segfault", "abort"}, "none",
             "raise SIGSEGV or SIGABRT after the last step (only in a job process: --job-runner process)");
    t.integer("allocate_mb", 0, kMaxAllocateMb, 0, "MiB", "allocate and touch this many MiB before the steps (only in a job process)");
    t.integer("block_ms", 0, kMaxBlockMs, 0, "ms", "sleep this long without reporting progress, before the steps");
    t.integer("result_kb", 0, kMaxResultKb, 0, "KiB", "pad the result with a string of this many KiB (result limits, storage)");
    return t;
  }();
  return table;
}

json normalize(const json& spec) {
  if (spec.contains("model") && !spec.at("model").is_null())
    throw invalid_field("model", "the selftest kind takes no model");
  return {{"kind", "selftest"}, {"params", selftest_params().normalize(params_of(spec))}};  // params_of: a reference, never a copy
}

// Allocates and touches `mb` MiB (so the pages are really committed), held until it returns.
std::vector<std::unique_ptr<char[]>> allocate_and_touch(std::int64_t mb) {
  constexpr std::size_t kChunk = 16u << 20;
  std::vector<std::unique_ptr<char[]>> chunks;
  for (std::int64_t left = mb << 20; left > 0; left -= static_cast<std::int64_t>(kChunk)) {
    const std::size_t n = std::min<std::size_t>(kChunk, static_cast<std::size_t>(left));
    chunks.emplace_back(new char[n]);
    volatile char* p = chunks.back().get();
    for (std::size_t i = 0; i < n; i += 4096) p[i] = 1;
  }
  return chunks;
}

json run(const json& spec, const ProgressFn& progress) {
  const json& p = spec.at("params");
  const int steps = p.at("steps").get<int>();
  const int step_ms = p.at("step_ms").get<int>();
  // Diagnostic params absent from specs stored before they existed: their defaults.
  const std::string crash = p.value("crash", "none");
  const std::int64_t allocate_mb = p.value("allocate_mb", std::int64_t{0});
  const std::int64_t block_ms = p.value("block_ms", std::int64_t{0});
  const std::int64_t result_kb = p.value("result_kb", std::int64_t{0});
  if (crash != "none" && !dedicated_job_process())
    throw ApiError(422, "refused_in_thread_mode",
                   "params.crash: a crash is only run in a job's own process (--job-runner process); "
                   "here it would take the server down",
                   "params.crash");
  if (allocate_mb > 0 && !dedicated_job_process())
    throw ApiError(422, "refused_in_thread_mode",
                   "params.allocate_mb: the job memory limit applies only to a job's own process "
                   "(--job-runner process); here the allocation could exhaust the server",
                   "params.allocate_mb");
  report_progress(progress, 0.0, "start");
  const auto held = allocate_and_touch(allocate_mb);
  if (block_ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(block_ms));
  for (int i = 1; i <= steps; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(step_ms));
    report_progress(progress, static_cast<double>(i) / steps, "step " + std::to_string(i) + "/" + std::to_string(steps));
  }
  if (crash == "segfault") std::raise(SIGSEGV);
  if (crash == "abort") std::abort();
  if (p.at("fail").get<bool>()) throw NumericalError("selftest: failure requested (params.fail = true)");
  json result = {{"steps", steps}};
  if (allocate_mb > 0) result["allocated_mb"] = allocate_mb;
  if (result_kb > 0) result["padding"] = std::string(static_cast<std::size_t>(result_kb) << 10, 'x');
  return result;
}

}  // namespace

JobKind selftest_job_kind() {
  JobKind k;
  k.name = "selftest";
  k.summary = "Diagnostic job without physics: sleeps steps x step_ms, reporting progress; fails, blocks, "
              "allocates or crashes on request";
  k.normalize = normalize;
  k.run = run;
  k.params_schema = selftest_params().schema();
  k.params_schema["x-scenarios"] = json::array();  // no one-click scenarios from the crash enum
  return k;
}

}  // namespace scole::api
