#pragma once
// Settings of `scole serve`; the defaults are the documented limits (README, "Limits").
#include <cstddef>
#include <string>

namespace scole::server {

struct ServiceConfig {
  std::string host = "127.0.0.1";  // loopback unless told otherwise
  int port = 8080;                 // 0 = any free port (see Service::port())
  std::string db_path = "scole.db";
  int workers = 0;                 // 0 = std::thread::hardware_concurrency()
  std::string web_dir;             // empty = SCOLE_DEFAULT_WEB_DIR
  std::string token;               // non-empty: required on POST/DELETE
  std::string cors_origin;         // non-empty: Access-Control-Allow-Origin value
  std::size_t queue_capacity = 1000;               // queued jobs; more -> 503 queue_full
  double job_timeout_s = 600.0;                    // per job (thread runner: checked at progress points)
  std::size_t max_result_bytes = 64u << 20;        // serialized result
  std::size_t max_body_bytes = 1u << 20;           // request body; more -> 413
  int max_attempts = 3;                            // starts of one job before "interrupted"
  int http_threads = 32;                           // > browser's 6-8 connections + API clients
  double progress_persist_interval_s = 1.0;        // how often live progress is written to SQLite
  // "process": each job runs in its own child `scole job-runner` (a crash fails only that job);
  // "thread": in the server's process, on the worker thread (no crash isolation, no memory limit).
  std::string job_runner = "process";
  std::string runner_executable;                   // the `scole` binary; empty = this one (/proc/self/exe)
  std::size_t job_memory_mb = 4096;                // RLIMIT_AS of a job process
};

}  // namespace scole::server
