// `scole serve`: the REST API, the worker pool and the dashboard's static files.
#include <malloc.h>
#include <pthread.h>
#include <signal.h>
#include <sys/resource.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <cstdlib>
#include <iostream>
#include <thread>

#include "db/job_store.hpp"
#include "server/cli.hpp"
#include "server/service.hpp"

namespace scole::cli {

namespace {

struct ServeOptions {
  server::ServiceConfig cfg;
  double max_result_mb = 64;
  double result_cache_mb = 64;
  double max_body_kb = 1024;
  std::string log_level = "info";
  bool workers_given = false;
};

int serve(ServeOptions& o) {
  // CLI11 ignores an empty environment variable; an empty SCOLE_TOKEN is a mistake, never "no auth".
  if (const char* env = std::getenv("SCOLE_TOKEN"); env && !*env && o.cfg.token.empty()) {
    std::cerr << "scole serve: SCOLE_TOKEN is set but empty: the token must not be empty (unset it to run without one)\n";
    return kExitUsage;
  }
  auto logger = spdlog::stderr_color_mt("scole");
  spdlog::set_default_logger(logger);
  spdlog::set_level(spdlog::level::from_str(o.log_level));
  o.cfg.max_result_bytes = static_cast<std::size_t>(o.max_result_mb * 1024 * 1024);
  o.cfg.result_cache_bytes = static_cast<std::size_t>(o.result_cache_mb * 1024 * 1024);
  o.cfg.max_body_bytes = static_cast<std::size_t>(o.max_body_kb * 1024);
  if (o.workers_given && o.cfg.workers == 0) o.cfg.api_only = true;

  // Signals are taken by one thread with sigwait: block them before any thread exists.
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  signal(SIGPIPE, SIG_IGN);

  // Each open connection is a descriptor: take the hard limit, and keep the connection limit
  // below it (with room for the database, the log and job processes).
  rlimit nofile{};
  if (getrlimit(RLIMIT_NOFILE, &nofile) == 0) {
    nofile.rlim_cur = nofile.rlim_max;
    setrlimit(RLIMIT_NOFILE, &nofile);
    if (nofile.rlim_cur != RLIM_INFINITY && nofile.rlim_cur > 128 && o.cfg.max_connections > nofile.rlim_cur - 128) {
      o.cfg.max_connections = static_cast<std::size_t>(nofile.rlim_cur - 128);
      spdlog::warn("--max-connections lowered to {} (open-file limit {})", o.cfg.max_connections, nofile.rlim_cur);
    }
  }

  // Responses of a few hundred KB (stored results) are allocated and freed per request; glibc
  // maps each one above its mmap threshold and trims freed heap tops, so every request paid page
  // faults for its buffers (a third of the CPU of GET .../result, 400 req/s at 1 connection,
  // 1300 with these). Buffers up to 16 MiB stay in the heap; up to 64 MiB of free heap is kept.
  mallopt(M_MMAP_THRESHOLD, 16 << 20);
  mallopt(M_TRIM_THRESHOLD, 64 << 20);

  server::Service service(o.cfg);
  int port = -1;
  try {
    port = service.start();
  } catch (const std::exception& e) {
    spdlog::error("cannot start: {}", e.what());
    return kExitFailure;
  }
  std::cout << "scole listening on http://" << o.cfg.host << ":" << port << std::endl;

  std::atomic<bool> signalled{false};
  std::thread waiter([&] {
    int sig = 0;
    sigwait(&set, &sig);
    signalled = true;
    spdlog::info("signal {} received", sig);
    service.stop();
  });
  const bool ok = service.run();
  if (!signalled) pthread_kill(waiter.native_handle(), SIGTERM);
  waiter.join();
  service.stop();
  return ok ? kExitOk : kExitFailure;
}

}  // namespace

Command add_serve_command(CLI::App& parent) {
  auto o = std::make_shared<ServeOptions>();
  auto& c = o->cfg;
  CLI::App* sub = parent.add_subcommand("serve", "Serve the REST API (/api) and the dashboard (web/) over HTTP");
  sub->add_option("--port", c.port, "TCP port (0 = any free port)")->capture_default_str()->check(CLI::Range(0, 65535));
  sub->add_option("--host", c.host, "Address to bind (loopback by default; 0.0.0.0 opens the service)")->capture_default_str();
  sub->add_option("--db", c.db_path,
                  "SQLite database file (created if missing), or a postgresql:// URL shared with other `scole serve` and `scole worker` processes")
      ->capture_default_str();
  sub->add_option("--workers", c.workers,
                  "Worker threads (default: hardware threads); 0 = serve the API only (PostgreSQL: `scole worker`s run the jobs)")
      ->check(CLI::Range(0, 256));
  sub->add_option("--lease-s", c.lease_s, "PostgreSQL: seconds a running job's lease lasts unless renewed (a dead worker's job is queued again after it)")
      ->capture_default_str()
      ->check(CLI::Range(0.5, 3600.0));
  sub->add_option("--web", c.web_dir, "Folder served at / (default: the source tree's web/)");
  sub->add_option("--token", c.token, "API token required on every /api route but /api/health (Authorization: Bearer TOKEN)")
      ->envname("SCOLE_TOKEN")
      ->check([](const std::string& t) {
        if (t.empty()) return std::string("the token must not be empty (omit --token to run without one)");
        // A token with spaces or control characters could never be sent in an Authorization header.
        for (unsigned char ch : t)
          if (ch <= ' ' || ch == 127) return std::string("the token must not contain spaces or control characters");
        return std::string();
      });
  sub->add_option("--allowed-host", c.allowed_hosts,
                  "Host header name to accept besides localhost/127.0.0.1/::1 (repeatable; on a non-loopback bind, any Host is accepted unless this is given)");
  sub->add_option("--cors", c.cors_origin, "Allowed CORS origin, e.g. http://localhost:5173 (default: CORS off)");
  sub->add_option("--queue-size", c.queue_capacity, "Queued jobs before POST /api/jobs answers 503")->capture_default_str()->check(CLI::Range(1, 1000000));
  add_job_execution_options(sub, c, o->max_result_mb, o->log_level, "the server's process");
  sub->add_option("--result-cache-mb", o->result_cache_mb,
                  "Stored results held in memory for GET .../result, MiB (0: off; one result above an eighth of it is not held)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1048576.0));
  sub->add_option("--max-body-kb", o->max_body_kb, "Largest request body, KiB (more: 413)")->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--max-attempts", c.max_attempts, "Starts of a job interrupted by crashes before it is failed")->capture_default_str()->check(CLI::Range(1, 100));
  sub->add_option("--http-threads", c.http_threads, "Threads handling complete HTTP requests (connections wait in an event loop)")->capture_default_str()->check(CLI::Range(1, 1024));
  sub->add_option("--request-timeout", c.request_timeout_s, "Seconds a client has to send a whole request (headers and body); a trickle cannot extend it")->capture_default_str()->check(CLI::Range(0.1, 3600.0));
  sub->add_option("--max-connections", c.max_connections, "Open client connections in total (the oldest one still waiting for its request is closed first)")->capture_default_str()->check(CLI::Range(16, 1000000));
  sub->add_option("--max-connections-per-client", c.max_connections_per_client, "Open connections per client address")->capture_default_str()->check(CLI::Range(1, 1000000));
  // --workers 0 leaves the jobs to `scole worker`s, which only a PostgreSQL store has.
  sub->parse_complete_callback([o, sub] {
    if (sub->count("--workers") > 0 && o->cfg.workers == 0 && !db::is_postgres_url(o->cfg.db_path))
      throw CLI::ValidationError("--workers", "0 (serve the API only) needs a postgresql:// --db: with an SQLite file nothing else runs the jobs");
  });
  return {sub, [o, sub] {
            o->workers_given = sub->count("--workers") > 0;
            return serve(*o);
          }};
}

}  // namespace scole::cli
