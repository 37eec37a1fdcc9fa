// `scole job-runner` (hidden): runs one job for the server's worker pool in this process, so that
// a job that crashes or runs out of memory takes down only itself. Reads the normalized spec on
// stdin, writes progress and then the result or the error on fd 3 (server/job_process.hpp).
#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <iterator>

#include "api/job_failure.hpp"
#include "api/job_kind.hpp"
#include "engine/common/thread_budget.hpp"
#include "server/cli.hpp"
#include "server/job_process.hpp"

namespace scole::cli {

namespace {

using server::job_process::kProtocolFd;

int job_runner(std::size_t memory_mb, bool thread_tokens) {
  // Never outlive the worker thread that started us (e.g. the server was killed).
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::fcntl(kProtocolFd, F_GETFD) < 0) {
    std::cerr << "scole job-runner: runs jobs for `scole serve`, which gives it a protocol pipe on fd "
              << kProtocolFd << "; use `scole run` to run a spec by hand\n";
    return kExitUsage;
  }
  if (memory_mb > 0) {
    const rlim_t bytes = static_cast<rlim_t>(memory_mb) << 20;
    const rlimit limit{bytes, bytes};
    if (setrlimit(RLIMIT_AS, &limit) != 0) std::perror("scole job-runner: setrlimit(RLIMIT_AS)");
  }
  // The server's share of the cores (server/thread_tokens.hpp): this job's parallel loops take
  // their extra threads from it, as the server's other jobs do.
  if (thread_tokens && ::fcntl(server::job_process::kThreadTokensReadFd, F_GETFD) >= 0)
    thread_budget::use_pipe(server::job_process::kThreadTokensReadFd, server::job_process::kThreadTokensWriteFd);
  api::set_dedicated_job_process(true);
  server::job_process::ProtocolWriter out(kProtocolFd);
  nlohmann::json spec;
  try {
    const std::string text((std::istreambuf_iterator<char>(std::cin)), std::istreambuf_iterator<char>());
    spec = nlohmann::json::parse(text);
    const nlohmann::json result = api::run_spec(spec, [&](double fraction, std::string_view stage) {
      out.progress(fraction, stage);
      return true;  // the parent stops a job by killing this process
    });
    out.result(result.dump());
  } catch (...) {
    out.error(api::job_failure_of(std::current_exception(), spec));  // the worker logs its detail
  }
  // Skip static destructors: nothing of this process outlives the job, and a crash in them must
  // not turn a delivered result into a "crashed" job.
  std::fflush(stdout);
  std::fflush(stderr);
  std::_Exit(kExitOk);
}

}  // namespace

Command add_job_runner_command(CLI::App& parent) {
  auto memory_mb = std::make_shared<std::size_t>(0);
  auto thread_tokens = std::make_shared<bool>(false);
  CLI::App* sub = parent.add_subcommand(server::job_process::kSubcommand,
                                        "Run one job for `scole serve` (internal; reads the spec on stdin)");
  sub->group("");  // not listed in --help
  sub->add_option("--memory-mb", *memory_mb, "Address-space limit of this process, MiB (0 = none)");
  sub->add_flag(server::job_process::kThreadTokensFlag, *thread_tokens,
                "Take parallel loops' extra threads from the server's token pipe on fds 4 and 5");
  return {sub, [memory_mb, thread_tokens] { return job_runner(*memory_mb, *thread_tokens); }};
}

}  // namespace scole::cli
