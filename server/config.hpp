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
  double job_timeout_s = 600.0;                    // per job, checked at progress points
  std::size_t max_result_bytes = 64u << 20;        // serialized result
  std::size_t max_body_bytes = 1u << 20;           // request body; more -> 413
  int max_attempts = 3;                            // starts of one job before "interrupted"
  int http_threads = 32;                           // > browser's 6-8 connections + API clients
  double progress_persist_interval_s = 1.0;        // how often live progress is written to SQLite
};

}  // namespace scole::server
