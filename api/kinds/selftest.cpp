// "selftest": a diagnostic job kind with no physics. It sleeps `steps` times `step_ms`,
// reporting progress at each step, and fails on request. The queue, cancel, timeout and
// crash tests use it so that they do not depend on the engine.
#include <chrono>
#include <thread>

#include "api/errors.hpp"
#include "api/job_kind.hpp"
#include "api/validate.hpp"
#include "engine/common/errors.hpp"

namespace scole::api {

namespace {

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
    if (it.key() != "steps" && it.key() != "step_ms" && it.key() != "fail")
      throw invalid_field("params." + it.key(), "unknown parameter (allowed: steps, step_ms, fail)");
  bool fail = false;
  if (params.contains("fail")) {
    if (!params.at("fail").is_boolean()) throw invalid_field("params.fail", "must be true or false");
    fail = params.at("fail").get<bool>();
  }
  return {{"kind", "selftest"},
          {"params",
           {{"steps", int_param(params, "steps", 5, 1, 1000)},
            {"step_ms", int_param(params, "step_ms", 10, 0, 10000)},
            {"fail", fail}}}};
}

json run(const json& spec, const ProgressFn& progress) {
  const json& p = spec.at("params");
  const int steps = p.at("steps").get<int>();
  const int step_ms = p.at("step_ms").get<int>();
  report_progress(progress, 0.0, "start");
  for (int i = 1; i <= steps; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(step_ms));
    report_progress(progress, static_cast<double>(i) / steps, "step " + std::to_string(i) + "/" + std::to_string(steps));
  }
  if (p.at("fail").get<bool>()) throw NumericalError("selftest: failure requested (params.fail = true)");
  return {{"steps", steps}};
}

}  // namespace

JobKind selftest_job_kind() {
  JobKind k;
  k.name = "selftest";
  k.summary = "Diagnostic job without physics: sleeps steps x step_ms, reporting progress; fails on request";
  k.normalize = normalize;
  k.run = run;
  k.params_schema = {
      {"type", "object"},
      {"additionalProperties", false},
      {"properties",
       {{"steps", {{"type", "integer"}, {"minimum", 1}, {"maximum", 1000}, {"default", 5}, {"description", "number of progress steps"}}},
        {"step_ms", {{"type", "integer"}, {"minimum", 0}, {"maximum", 10000}, {"default", 10}, {"description", "sleep per step, milliseconds"}}},
        {"fail", {{"type", "boolean"}, {"default", false}, {"description", "fail with a numerical_error after the last step"}}}}}};
  return k;
}

}  // namespace scole::api
