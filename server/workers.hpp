#pragma once
// The worker pool: N threads take job ids from the queue and run them through
// api::run_spec, never on an HTTP thread. Cancellation, the time limit and shutdown all
// act at the job's next progress point (its ProgressFn returns false).
#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

#include "db/job_store.hpp"
#include "server/config.hpp"
#include "server/job_queue.hpp"

namespace scole::server {

struct LiveProgress {
  double progress = 0.0;
  std::string stage;
};

class WorkerPool {
 public:
  WorkerPool(db::JobStore& store, JobQueue& queue, const ServiceConfig& config);
  ~WorkerPool();

  void start(int n);
  // Interrupts running jobs (they go back to "queued" in the store) and joins the threads.
  void stop();

  // Asks a running job to stop; false if this pool is not running it.
  bool request_cancel(const std::string& id);
  std::optional<LiveProgress> live_progress(const std::string& id) const;
  std::size_t running() const;
  int size() const { return static_cast<int>(threads_.size()); }

 private:
  struct Running {
    std::atomic<bool> cancel{false};
    std::atomic<bool> timed_out{false};
    std::atomic<bool> interrupted{false};
    mutable std::mutex m;
    LiveProgress live;
  };
  void loop();
  void run_one(const std::string& id);

  db::JobStore& store_;
  JobQueue& queue_;
  const ServiceConfig config_;
  std::vector<std::thread> threads_;
  std::atomic<bool> stopping_{false};
  mutable std::mutex running_mutex_;
  std::unordered_map<std::string, std::shared_ptr<Running>> running_;
};

}  // namespace scole::server
