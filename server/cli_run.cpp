// `scole run SPEC.json|-`: validate a job spec, run it in this process, print the result.
// Exit 0 with the result JSON on stdout; 2 with a JSON error body on stderr for a bad spec;
// 1 for a failed computation (api::job_failure_of decides which). --mat FILE also writes a
// state-space result as a MATLAB v5 file (server/mat_file.hpp).
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>

#include "api/errors.hpp"
#include "api/job_failure.hpp"
#include "api/job_kind.hpp"
#include "api/json_input.hpp"
#include "server/cli.hpp"
#include "server/mat_file.hpp"

namespace scole::cli {

namespace {

struct RunOptions {
  std::string spec_path;
  bool compact = false;
  bool progress = false;
  std::string mat_path;  // write the result as a .mat file too
};

int fail(int code, const nlohmann::json& body) {
  std::cerr << body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  return code;
}

// The exception of normalizing or running `spec`, as api::job_failure_of names it for every
// runner; here the operator is the user, so an internal error's own text is shown too.
int fail_with(std::exception_ptr error, const nlohmann::json& spec) {
  const api::JobFailure f = api::job_failure_of(error, spec);
  nlohmann::json body = api::error_body(f.code, f.message, f.field);
  if (!f.detail.empty()) body["error"]["detail"] = f.detail;
  return fail(f.spec_is_wrong() ? kExitUsage : kExitFailure, body);
}

int run(const RunOptions& o) {
  std::string text;
  if (o.spec_path == "-") {
    text.assign(std::istreambuf_iterator<char>(std::cin), std::istreambuf_iterator<char>());
  } else {
    std::ifstream in(o.spec_path, std::ios::binary);
    if (!in) return fail(kExitUsage, api::error_body("file_not_found", "cannot read '" + o.spec_path + "'", "SPEC"));
    std::ostringstream ss;
    ss << in.rdbuf();
    text = ss.str();
  }
  nlohmann::json spec, normalized;
  try {
    spec = api::parse_json(text, "the spec");  // depth-bounded like POST /api/jobs
    normalized = api::normalize_spec(spec);
  } catch (...) {
    return fail_with(std::current_exception(), spec);
  }
  if (!o.mat_path.empty() && !server::has_mat_form(normalized.at("kind").get<std::string>()))
    return fail(kExitUsage, api::error_body("no_mat_form", "--mat: a '" + normalized.at("kind").get<std::string>() +
                                                               "' result has no .mat form (state-space has)", "--mat"));
  ProgressFn progress;
  if (o.progress)
    progress = [](double f, std::string_view stage) {
      std::cerr << "[" << static_cast<int>(f * 100) << "%] " << stage << "\n";
      return true;
    };
  api::set_dedicated_job_process(true);  // this process runs only this job
  try {
    const nlohmann::json result = api::run_spec(normalized, progress);
    if (!o.mat_path.empty()) {
      std::ofstream out(o.mat_path, std::ios::binary);
      out << server::state_space_mat(result);
      if (!out.flush())
        return fail(kExitFailure, api::error_body("write_failed", "cannot write '" + o.mat_path + "'", "--mat"));
    }
    std::cout << (o.compact ? result.dump() : result.dump(2)) << "\n";
    return kExitOk;
  } catch (...) {
    return fail_with(std::current_exception(), normalized);
  }
}

}  // namespace

Command add_run_command(CLI::App& parent) {
  auto opts = std::make_shared<RunOptions>();
  std::string kinds;
  for (const auto& k : api::job_kinds()) kinds += "\n  " + k.name + ": " + k.summary;
  CLI::App* sub = parent.add_subcommand("run", "Run one job spec {kind, model, params} here and print its result JSON");
  sub->footer("Job kinds:" + (kinds.empty() ? std::string(" (none)") : kinds) +
              "\nExit codes: 0 ok, 1 computation failed, 2 bad spec or usage (JSON error on stderr).");
  sub->add_option("SPEC", opts->spec_path, "Job spec file, or - for standard input")->required();
  sub->add_flag("--compact", opts->compact, "Print the result on one line");
  sub->add_flag("--progress", opts->progress, "Print progress lines on stderr");
  sub->add_option("--mat", opts->mat_path, "Also write the result as a MATLAB v5 .mat file (state-space jobs)");
  return {sub, [opts] { return run(*opts); }};
}

}  // namespace scole::cli
