#pragma once
// Settings of `scole serve`; the defaults are the documented limits (README, "Limits").
#include <cstddef>
#include <string>
#include <vector>

namespace scole::server {

struct ServiceConfig {
  std::string host = "127.0.0.1";  // loopback unless told otherwise
  int port = 8080;                 // 0 = any free port (see Service::port())
  std::string db_path = "scole.db";  // an SQLite file, or a postgresql:// URL (db::open_job_store)
  int workers = 0;                 // 0 = std::thread::hardware_concurrency()
  bool api_only = false;           // PostgreSQL only: serve the API, run no job (`scole worker`s do)
  std::string web_dir;             // empty = SCOLE_DEFAULT_WEB_DIR
  std::string token;               // non-empty: required on every /api route but /api/health
  std::string cors_origin;         // non-empty: Access-Control-Allow-Origin value
  std::size_t queue_capacity = 1000;               // queued jobs; more -> 503 queue_full
  double job_timeout_s = 600.0;                    // per job (thread runner: checked at progress points)
  std::size_t max_result_bytes = 64u << 20;        // serialized result
  std::size_t result_cache_bytes = 64u << 20;      // stored results held in memory for GET .../result (0: off)
  std::size_t max_body_bytes = 1u << 20;           // request body; more -> 413
  int max_attempts = 3;                            // starts of one job before "interrupted"
  int http_threads = 8;                            // handler threads; they only see complete requests
  double request_timeout_s = 10.0;                 // a whole request (headers + body) must arrive within this
  double keep_alive_timeout_s = 5.0;               // idle keep-alive connections closed after this
  int keep_alive_max_requests = 1000;              // requests per connection
  std::size_t max_connections = 10000;             // open client sockets (also bounded by RLIMIT_NOFILE)
  std::size_t max_connections_per_client = 512;    // per remote address; the oldest waiting one is closed first
  std::size_t max_pending_output_bytes = 256u << 20;  // unread responses held; above: 503 busy (health excepted)
  std::vector<std::string> allowed_hosts;          // Host header names accepted besides the loopback names
  double progress_persist_interval_s = 1.0;        // how often live progress is written to SQLite
  // "process": each job runs in its own child `scole job-runner` (a crash fails only that job);
  // "thread": in the server's process, on the worker thread (no crash isolation, no memory limit).
  std::string job_runner = "process";
  std::string runner_executable;                   // the `scole` binary; empty = this one (/proc/self/exe)
  std::size_t job_memory_mb = 4096;                // RLIMIT_AS of a job process
  // PostgreSQL (a shared store): a claimed job's lease, renewed every lease_s / 3 while it runs;
  // a job whose worker died is queued again lease_s after its last renewal.
  double lease_s = 30.0;
  double claim_poll_s = 0.2;                       // an idle worker looks for a queued job this often
  std::size_t study_window = 256;                  // a study's cases submitted and unfinished at a time
};

}  // namespace scole::server
