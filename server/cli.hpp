#pragma once
// `scole` subcommands. Each lives in its own cli_NAME.cpp and is registered from main.cpp:
// adding `scole validate` = server/cli_validate.cpp defining add_validate_command, plus its
// declaration here and one line in main.cpp's table.
#include <CLI/CLI.hpp>
#include <functional>
#include <string>

#include "server/config.hpp"

namespace scole::cli {

struct Command {
  CLI::App* app = nullptr;      // the subcommand, owned by the parent App
  std::function<int()> run;     // called after a successful parse; returns the exit code
};

Command add_serve_command(CLI::App& parent);  // cli_serve.cpp
Command add_worker_command(CLI::App& parent);  // cli_worker.cpp (PostgreSQL: jobs only)
Command add_run_command(CLI::App& parent);    // cli_run.cpp
Command add_validate_command(CLI::App& parent);  // cli_validate.cpp
Command add_figures_command(CLI::App& parent);   // cli_figures.cpp
Command add_export_matrices_command(CLI::App& parent);  // cli_export.cpp
Command add_job_runner_command(CLI::App& parent);  // cli_job_runner.cpp (hidden: the server's job process)

// The options `scole serve` and `scole worker` share (both run jobs): --job-timeout, --job-runner,
// --job-memory-mb, --max-result-mb (into *max_result_mb, MiB) and --log-level, declared once.
// `runner_place` names where --job-runner thread runs jobs ("the server's process", "this process").
void add_job_execution_options(CLI::App* sub, server::ServiceConfig& c, double& max_result_mb, std::string& log_level,
                               const std::string& runner_place);

// Exit codes shared by the subcommands.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;  // the computation failed (numerical, engine, I/O)
inline constexpr int kExitUsage = 2;    // bad command line or bad input spec

}  // namespace scole::cli
