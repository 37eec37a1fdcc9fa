#include "server/cli.hpp"

namespace scole::cli {

void add_job_execution_options(CLI::App* sub, server::ServiceConfig& c, double& max_result_mb, std::string& log_level,
                               const std::string& runner_place) {
  sub->add_option("--job-timeout", c.job_timeout_s, "Seconds a job may run")->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--job-runner", c.job_runner,
                  "process: each job in its own process (a crash fails only that job); thread: in " + runner_place)
      ->capture_default_str()
      ->check(CLI::IsMember({"process", "thread"}));
  sub->add_option("--job-memory-mb", c.job_memory_mb, "Address-space limit of a job's process, MiB (more: out_of_memory)")
      ->capture_default_str()
      ->check(CLI::Range(64, 1 << 24));
  sub->add_option("--max-result-mb", max_result_mb, "Largest stored result, MiB")->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--log-level", log_level, "trace, debug, info, warn, error, critical, off")
      ->capture_default_str()
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
}

}  // namespace scole::cli
