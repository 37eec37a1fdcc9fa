// `scole worker --db postgresql://...`: runs jobs only, claimed from a PostgreSQL job store
// shared with `scole serve` API processes and other workers, on this host or any other. The same
// worker pool as `scole serve` (server/workers.hpp) in its claiming mode: jobs claimed with
// FOR UPDATE SKIP LOCKED, each under a lease renewed while it runs; a job whose worker died is
// queued again (or failed after --max-attempts) once its lease expired, by any worker.
// SIGTERM / SIGINT: running jobs are stopped and queued again, then it exits.
#include <pthread.h>
#include <signal.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <iostream>
#include <thread>

#include "db/job_store.hpp"
#include "server/cli.hpp"
#include "server/job_queue.hpp"
#include "server/workers.hpp"

namespace scole::cli {

namespace {

struct WorkerOptions {
  server::ServiceConfig cfg;
  double max_result_mb = 64;
  std::string log_level = "info";
};

int work(WorkerOptions& o) {
  auto logger = spdlog::stderr_color_mt("scole");
  spdlog::set_default_logger(logger);
  spdlog::set_level(spdlog::level::from_str(o.log_level));
  o.cfg.max_result_bytes = static_cast<std::size_t>(o.max_result_mb * 1024 * 1024);
  if (!db::is_postgres_url(o.cfg.db_path)) {
    std::cerr << "scole worker: --db must be a postgresql:// URL (an SQLite file is run by `scole serve` alone)\n";
    return kExitUsage;
  }
  if (o.cfg.workers <= 0) o.cfg.workers = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));

  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  signal(SIGPIPE, SIG_IGN);

  std::unique_ptr<db::JobStore> store;
  std::unique_ptr<server::WorkerPool> pool;
  server::JobQueue unused_queue(1);  // claiming workers take their jobs from the store
  try {
    db::JobStoreOptions so;
    so.lease_s = o.cfg.lease_s;
    store = db::open_job_store(o.cfg.db_path, so);
    const auto rep = store->expire_leases(o.cfg.max_attempts);
    if (rep.requeued || rep.failed)
      spdlog::warn("{} job(s) whose worker stopped: {} queued again, {} failed", rep.requeued + rep.failed, rep.requeued,
                   rep.failed);
    pool = std::make_unique<server::WorkerPool>(*store, unused_queue, o.cfg);
  } catch (const std::exception& e) {
    spdlog::error("cannot start: {}", e.what());
    return kExitFailure;
  }
  pool->start(o.cfg.workers);
  spdlog::info("scole {} worker: {} slots on {} (lease {} s)", SCOLE_VERSION, o.cfg.workers, store->path(), o.cfg.lease_s);
  std::cout << "scole worker running" << std::endl;
  int sig = 0;
  sigwait(&set, &sig);
  spdlog::info("signal {} received: stopping (running jobs are queued again)", sig);
  pool->stop();
  return kExitOk;
}

}  // namespace

Command add_worker_command(CLI::App& parent) {
  auto o = std::make_shared<WorkerOptions>();
  auto& c = o->cfg;
  CLI::App* sub = parent.add_subcommand("worker", "Run jobs claimed from a PostgreSQL job store (no HTTP; `scole serve --db postgresql://...` serves the API)");
  sub->add_option("--db", c.db_path, "postgresql:// URL of the job store")->required();
  sub->add_option("--workers", c.workers, "Job slots (default: hardware threads)")->check(CLI::Range(1, 256));
  sub->add_option("--lease-s", c.lease_s, "Seconds a running job's lease lasts unless renewed (renewed every third of it)")
      ->capture_default_str()
      ->check(CLI::Range(0.5, 3600.0));
  sub->add_option("--claim-poll-s", c.claim_poll_s,
                  "Seconds between an idle slot's looks for a queued job while the store's word of queued jobs "
                  "(LISTEN) is not heard; while it is, every max(this, 5) s as a safety net")
      ->capture_default_str()
      ->check(CLI::Range(0.05, 3600.0));
  sub->add_option("--max-attempts", c.max_attempts, "Starts of a job whose worker died before it is failed")->capture_default_str()->check(CLI::Range(1, 100));
  add_job_execution_options(sub, c, o->max_result_mb, o->log_level, "this process");
  sub->add_option("--study-window", c.study_window, "A study's cases submitted and unfinished at a time (claimed by every worker)")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  return {sub, [o] { return work(*o); }};
}

}  // namespace scole::cli
