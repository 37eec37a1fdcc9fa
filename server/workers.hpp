#pragma once
// The worker pool: N threads take job ids from the queue and run each job, never on an HTTP
// thread. With job_runner "process" (the default) a job runs in its own child process
// (server/job_process.hpp): cancel, the time limit and shutdown kill it at once, and a crash or
// running out of memory fails only that job. With "thread" it runs on the worker thread
// (api::run_spec), and those act at the job's next progress point (its ProgressFn returns false).
//
// On a shared store (PostgreSQL: db::JobStore::shared()) the workers claim jobs from the store
// instead of the in-memory queue (any number of processes on any number of hosts), and one
// lease thread renews the leases of this process's running jobs every lease_s / 3, stops a job
// whose cancellation was requested through the store (DELETE on any API process) or whose lease
// was lost, and re-queues (or fails) jobs whose lease expired, whoever held them.
//
// A worker never drops a job on a store error: every state change is retried with backoff until
// it is stored or the pool stops (then the store still holds the job as it was, and start-up
// recovery takes it); a computed result is kept in memory until it is stored.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

#include "api/job_failure.hpp"
#include "api/job_kind.hpp"
#include "db/job_store.hpp"
#include "server/config.hpp"
#include "server/job_queue.hpp"
#include "server/thread_tokens.hpp"

namespace scole::server {

struct LiveProgress {
  double progress = 0.0;
  std::string stage;
};

// The pool's writes to the job store (GET /api/health "store").
struct StoreWriteHealth {
  std::int64_t write_failures = 0;
  std::optional<std::string> last_write_error, last_write_error_at;  // text, ISO time
  bool degraded = false;  // the last write failed and none has succeeded since
};

class WorkerPool {
 public:
  // Throws std::runtime_error when the job runner is unusable (unknown kind, no executable).
  WorkerPool(db::JobStore& store, JobQueue& queue, const ServiceConfig& config);
  ~WorkerPool();

  void start(int n);
  // Closes the queue first (no job starts after this), stops running jobs (their processes are
  // killed; they go back to "queued" in the store) and joins the threads. With the process
  // runner it returns within a fraction of a second whatever the jobs do; with the thread runner
  // it waits for each running job's next progress point.
  void stop();

  // Asks a running job to stop; false if this pool is not running it.
  bool request_cancel(const std::string& id);
  std::optional<LiveProgress> live_progress(const std::string& id) const;
  std::size_t running() const;
  int size() const { return static_cast<int>(threads_.size()); }

  std::int64_t store_write_failures() const;
  StoreWriteHealth store_write_health() const;
  const std::string& runner_executable() const { return config_.runner_executable; }

 private:
  using Clock = std::chrono::steady_clock;
  struct Running {
    std::atomic<bool> cancel{false};
    std::atomic<bool> timed_out{false};
    std::atomic<bool> interrupted{false};
    std::atomic<bool> lease_lost{false};  // shared store: another worker may have it now
    mutable std::mutex m;
    LiveProgress live;
    Clock::time_point last_persist{};
    std::string inline_child;  // a study: the child it runs on its own thread now (under m)
  };
  // What a run ended with, to be written to the store.
  struct Outcome {
    enum class Kind { succeeded, failed, cancelled, requeue } kind = Kind::failed;
    std::string result;  // succeeded
    std::string code, message;
    std::optional<std::string> field;
  };

  void loop();
  void claim_loop();
  void lease_loop();
  // Runs a queued job (this thread marks it running); returns at once if it is not queued.
  void run_one(const std::string& id);
  // Runs a job already marked running by this pool (claimed); `r` is registered in running_.
  void run_marked(const db::JobRecord& job, const std::shared_ptr<Running>& r);
  Outcome run_in_thread(const db::JobRecord& rec, Running& r, Clock::time_point deadline);
  Outcome run_in_child(const db::JobRecord& rec, Running& r, Clock::time_point deadline);
  // A job made of other jobs (api::JobKind::run_with_children, the study kind): runs on this
  // worker thread, submitting its cases as stored jobs (run_children).
  Outcome run_composite(const db::JobRecord& rec, Running& r);
  void run_children(const std::string& parent, Running& r, std::size_t count,
                    const std::function<nlohmann::json(std::size_t)>& spec_of, const api::ChildDone& done,
                    const ProgressFn& progress);
  void relay_progress(const std::string& id, Running& r, double fraction, std::string_view stage);
  void record(const std::string& id, const Outcome& outcome, double elapsed_s);

  // The job's failure as api::job_failure_of named it; its detail (never stored) is logged.
  static Outcome failed_outcome(const db::JobRecord& rec, const api::JobFailure& failure);
  Outcome result_outcome(std::string text) const;

  // Runs `op` until it does not throw db::DbError, sleeping 50 ms doubling to 5 s between
  // tries; nullopt if the pool stops first (`op` is tried at least once). `failures` counts the
  // failed tries. Write failures feed store_write_health(). A write the store refuses for its
  // data (DbError::refuses_the_data, e.g. a result too big for SQLite) would fail forever: its
  // DbError is rethrown.
  template <class Op>
  auto with_store_retry(const char* what, const std::string& id, bool is_write, int& failures, Op&& op)
      -> std::optional<decltype(op())>;
  // Sleeps for `d` unless the pool stops meanwhile; false if it did.
  bool sleep_unless_stopping(std::chrono::milliseconds d);
  void note_write(bool ok, const std::string& error = {});

  db::JobStore& store_;
  JobQueue& queue_;
  ServiceConfig config_;
  std::vector<std::thread> threads_;
  std::thread lease_thread_;
  bool claims_ = false;  // the store is shared: claim jobs from it
  // The cores its jobs' parallel loops share (thread_tokens.hpp); refilled whenever no job runs.
  ThreadTokens thread_tokens_;
  void unregister_running(const std::string& id, const std::shared_ptr<Running>& r);
  std::atomic<bool> stopping_{false};
  std::mutex stop_mutex_;
  std::condition_variable stop_cv_;
  // Shared store with notifications (PostgreSQL's LISTEN): a listener thread counts the word of
  // queued jobs (under stop_mutex_) and wakes the idle claimers at once; while it listens they
  // poll only as a safety net, every kPollWhileListening.
  std::thread listen_thread_;
  std::uint64_t queued_word_ = 0;
  std::atomic<bool> listening_{false};
  void listen_loop();
  std::uint64_t queued_word();
  // Waits until word of a queued job newer than `seen`, `d` or the pool's stop; false if it stopped.
  bool wait_for_work(std::chrono::milliseconds d, std::uint64_t seen);
  mutable std::mutex running_mutex_;
  std::unordered_map<std::string, std::shared_ptr<Running>> running_;
  std::mutex finished_mutex_;
  std::condition_variable finished_cv_;  // notified after every recorded end (studies wait on it)
  mutable std::mutex health_mutex_;
  StoreWriteHealth health_;
};

}  // namespace scole::server
