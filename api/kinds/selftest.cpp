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
#include "api/validate.hpp"
#include "engine/common/errors.hpp"

namespace scole::api {

namespace {

constexpr std::int64_t kMaxAllocateMb = 65536;
constexpr std::int64_t kMaxBlockMs = 3600 * 1000;
constexpr std::int64_t kMaxResultKb = 256 * 1024;

std::int64_t int_param(const json& params, const char* name, std::int64_t def, std::int64_t lo, std::int64_t hi) {
  const std::string field = std::string("params.") + name;
  if (!params.contains(name)) return def;
  const json& v = params.at(name);
  if (!v.is_number_integer()) throw invalid_field(field, "must be an integer");
  if (v.is_number_unsigned() && v.get<std::uint64_t>() > static_cast<std::uint64_t>(hi))
    throw invalid_field(field, "must be between " + std::to_string(lo) + " and " + std::to_string(hi));
  const auto x = v.get<std::int64_t>();
  if (x < lo || x > hi)
    throw invalid_field(field, "must be between " + std::to_string(lo) + " and " + std::to_string(hi));
  return x;
}

json normalize(const json& spec) {
  if (spec.contains("model") && !spec.at("model").is_null())
    throw invalid_field("model", "the selftest kind takes no model");
  const json& params = params_of(spec);  // a reference: user input is never copied
  for (auto it = params.begin(); it != params.end(); ++it)
    if (it.key() != "steps" && it.key() != "step_ms" && it.key() != "fail" && it.key() != "crash" &&
        it.key() != "allocate_mb" && it.key() != "block_ms" && it.key() != "result_kb")
      throw invalid_field("params." + it.key(),
                          "unknown parameter (allowed: steps, step_ms, fail, crash, allocate_mb, block_ms, result_kb)");
  bool fail = false;
  if (params.contains("fail")) {
    if (!params.at("fail").is_boolean()) throw invalid_field("params.fail", "must be true or false");
    fail = params.at("fail").get<bool>();
  }
  std::string crash = "none";
  if (params.contains("crash")) {
    const json& v = params.at("crash");
    if (!v.is_string() || (v != "none" && v != "segfault" && v != "abort"))
      throw invalid_field("params.crash", "must be one of: none, segfault, abort");
    crash = v.get<std::string>();
  }
  return {{"kind", "selftest"},
          {"params",
           {{"steps", int_param(params, "steps", 5, 1, 1000)},
            {"step_ms", int_param(params, "step_ms", 10, 0, 10000)},
            {"fail", fail},
            {"crash", crash},
            {"allocate_mb", int_param(params, "allocate_mb", 0, 0, kMaxAllocateMb)},
            {"block_ms", int_param(params, "block_ms", 0, 0, kMaxBlockMs)},
            {"result_kb", int_param(params, "result_kb", 0, 0, kMaxResultKb)}}}};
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
  k.params_schema = {
      {"type", "object"},
      {"additionalProperties", false},
      {"x-scenarios", json::array()},  // no one-click scenarios from the crash enum
      {"properties",
       {{"steps", {{"type", "integer"}, {"minimum", 1}, {"maximum", 1000}, {"default", 5}, {"description", "number of progress steps"}}},
        {"step_ms", {{"type", "integer"}, {"minimum", 0}, {"maximum", 10000}, {"default", 10}, {"description", "sleep per step, milliseconds"}}},
        {"fail", {{"type", "boolean"}, {"default", false}, {"description", "fail with a numerical_error after the last step"}}},
        {"crash",
         {{"type", "string"},
          {"enum", {"none", "segfault", "abort"}},
          {"default", "none"},
          {"description", "raise SIGSEGV or SIGABRT after the last step (only in a job process: --job-runner process)"}}},
        {"allocate_mb",
         {{"type", "integer"}, {"minimum", 0}, {"maximum", kMaxAllocateMb}, {"default", 0},
          {"description", "allocate and touch this many MiB before the steps (only in a job process)"}}},
        {"block_ms",
         {{"type", "integer"}, {"minimum", 0}, {"maximum", kMaxBlockMs}, {"default", 0},
          {"description", "sleep this long without reporting progress, before the steps"}}},
        {"result_kb",
         {{"type", "integer"}, {"minimum", 0}, {"maximum", kMaxResultKb}, {"default", 0},
          {"description", "pad the result with a string of this many KiB (result limits, storage)"}}}}}};
  return k;
}

}  // namespace scole::api
