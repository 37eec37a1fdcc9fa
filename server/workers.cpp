#include "server/workers.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <filesystem>

#include "api/job_failure.hpp"
#include "api/job_kind.hpp"
#include "engine/common/progress.hpp"
#include "server/job_process.hpp"

namespace scole::server {

using nlohmann::json;

namespace {

constexpr auto kFirstRetryDelay = std::chrono::milliseconds(50);
constexpr auto kMaxRetryDelay = std::chrono::milliseconds(5000);

std::string seconds_text(double s) { return fmt::format("{:g} s", s); }

}  // namespace

WorkerPool::WorkerPool(db::JobStore& store, JobQueue& queue, const ServiceConfig& config)
    : store_(store), queue_(queue), config_(config) {
  if (config_.job_runner != "process" && config_.job_runner != "thread")
    throw std::runtime_error("unknown job runner '" + config_.job_runner + "' (process or thread)");
  if (config_.job_runner == "process") {
    if (config_.runner_executable.empty()) {
      std::error_code ec;
      const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
      if (ec) throw std::runtime_error("cannot find this program's executable (/proc/self/exe): " + ec.message());
      config_.runner_executable = self.string();
    }
    if (::access(config_.runner_executable.c_str(), X_OK) != 0)
      throw std::runtime_error("the job runner executable '" + config_.runner_executable +
                               "' cannot be run (use --job-runner thread to run jobs in the server's process)");
  }
}

WorkerPool::~WorkerPool() { stop(); }

void WorkerPool::start(int n) {
  for (int i = 0; i < n; ++i) threads_.emplace_back([this] { loop(); });
}

void WorkerPool::stop() {
  queue_.close();  // first: no worker takes another id
  {
    std::lock_guard lock(stop_mutex_);
    stopping_ = true;
  }
  stop_cv_.notify_all();
  {
    std::lock_guard lock(running_mutex_);
    for (auto& [id, r] : running_) r->interrupted = true;
  }
  for (auto& t : threads_)
    if (t.joinable()) t.join();
  threads_.clear();
}

bool WorkerPool::request_cancel(const std::string& id) {
  std::lock_guard lock(running_mutex_);
  auto it = running_.find(id);
  if (it == running_.end()) return false;
  it->second->cancel = true;
  return true;
}

std::optional<LiveProgress> WorkerPool::live_progress(const std::string& id) const {
  std::shared_ptr<Running> r;
  {
    std::lock_guard lock(running_mutex_);
    auto it = running_.find(id);
    if (it == running_.end()) return std::nullopt;
    r = it->second;
  }
  std::lock_guard lock(r->m);
  return r->live;
}

std::size_t WorkerPool::running() const {
  std::lock_guard lock(running_mutex_);
  return running_.size();
}

std::int64_t WorkerPool::store_write_failures() const {
  std::lock_guard lock(health_mutex_);
  return health_.write_failures;
}

StoreWriteHealth WorkerPool::store_write_health() const {
  std::lock_guard lock(health_mutex_);
  return health_;
}

void WorkerPool::note_write(bool ok, const std::string& error) {
  std::lock_guard lock(health_mutex_);
  if (ok) {
    health_.degraded = false;
    return;
  }
  ++health_.write_failures;
  health_.last_write_error = error;
  health_.last_write_error_at = db::now_iso();
  health_.degraded = true;
}

bool WorkerPool::sleep_unless_stopping(std::chrono::milliseconds d) {
  std::unique_lock lock(stop_mutex_);
  return !stop_cv_.wait_for(lock, d, [&] { return stopping_.load(); });
}

template <class Op>
auto WorkerPool::with_store_retry(const char* what, const std::string& id, bool is_write, int& failures, Op&& op)
    -> std::optional<decltype(op())> {
  auto delay = kFirstRetryDelay;
  for (;;) {
    try {
      auto value = op();
      if (is_write) note_write(true);
      return value;
    } catch (const db::DbError& e) {
      ++failures;
      if (is_write) note_write(false, e.what());
      if (e.refuses_the_data()) throw;
      if (stopping_) {
        spdlog::warn("job {}: cannot {} ({}); stopping: the store keeps the job as it was", id, what, e.what());
        return std::nullopt;
      }
      spdlog::warn("job {}: cannot {} ({}); retrying in {} ms", id, what, e.what(), delay.count());
      if (!sleep_unless_stopping(delay)) return std::nullopt;
      delay = std::min(delay * 2, kMaxRetryDelay);
    }
  }
}

void WorkerPool::loop() {
  while (!stopping_) {
    auto id = queue_.pop();
    if (!id) break;
    try {
      run_one(*id);
    } catch (const std::exception& e) {
      // Not a store error (those are retried): keep the worker alive; the store still holds
      // the job and start-up recovery takes it.
      spdlog::error("job {}: worker error: {}", *id, e.what());
    }
  }
}

void WorkerPool::run_one(const std::string& id) {
  int read_failures = 0;
  auto rec = with_store_retry("read the job", id, false, read_failures, [&] { return store_.get(id); });
  if (!rec) return;                                          // stopping: still queued in the store
  if (!*rec || (*rec)->status != db::kQueued) return;        // cancelled while queued
  if (stopping_) return;                                     // popped just before the queue closed
  const db::JobRecord& job = **rec;

  auto r = std::make_shared<Running>();
  {
    std::lock_guard lock(running_mutex_);
    running_[id] = r;
  }
  struct Unregister {
    WorkerPool* pool;
    const std::string& id;
    ~Unregister() {
      std::lock_guard lock(pool->running_mutex_);
      pool->running_.erase(id);
    }
  } unregister{this, id};

  int mark_failures = 0;
  auto marked = with_store_retry("mark it running", id, true, mark_failures, [&] { return store_.mark_running(id); });
  if (!marked) return;  // the pool stopped first: the job is still queued in the store
  if (!*marked && mark_failures > 0) {
    // A failed try may have been committed after all (an error reported after the write):
    // then the job is running in the store, and it is this worker's.
    try {
      auto now = store_.get(id);
      marked = now && now->status == db::kRunning;
    } catch (const std::exception&) {
    }
  }
  if (!*marked) return;  // no longer queued (cancelled meanwhile)
  if (stopping_) {       // stop() came while it was being marked: nothing runs
    record(id, {Outcome::Kind::requeue, {}, {}, {}, {}}, 0.0);
    return;
  }
  spdlog::info("job {} ({}) started", id, job.kind);

  const auto started = Clock::now();
  r->last_persist = started;
  const auto deadline = started + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>(config_.job_timeout_s));
  const Outcome outcome =
      config_.job_runner == "thread" ? run_in_thread(job, *r, deadline) : run_in_child(job, *r, deadline);
  record(id, outcome, std::chrono::duration<double>(Clock::now() - started).count());
}

void WorkerPool::relay_progress(const std::string& id, Running& r, double fraction, std::string_view stage) {
  if (!(fraction >= 0.0)) fraction = 0.0;  // also catches NaN
  if (fraction > 1.0) fraction = 1.0;
  {
    std::lock_guard lock(r.m);
    r.live.progress = fraction;
    r.live.stage = std::string(stage);
  }
  const auto now = Clock::now();
  const auto persist_every = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(config_.progress_persist_interval_s));
  if (now - r.last_persist < persist_every) return;
  r.last_persist = now;
  try {
    store_.set_progress(id, fraction, std::string(stage));
    note_write(true);
  } catch (const std::exception& e) {
    note_write(false, e.what());
    spdlog::warn("job {}: cannot persist progress: {}", id, e.what());
  }
}

WorkerPool::Outcome WorkerPool::run_in_thread(const db::JobRecord& rec, Running& r, Clock::time_point deadline) {
  ProgressFn progress = [&](double fraction, std::string_view stage) -> bool {
    relay_progress(rec.id, r, fraction, stage);
    if (r.cancel || r.interrupted || stopping_) return false;
    if (Clock::now() > deadline) {
      r.timed_out = true;
      return false;
    }
    return true;
  };
  json spec;
  try {
    spec = json::parse(rec.spec);
    const json result = api::run_spec(spec, progress);
    std::string text = result.dump();
    if (text.size() > config_.max_result_bytes)
      return {Outcome::Kind::failed, {}, "result_too_large",
              "the result has " + std::to_string(text.size()) + " bytes, above the limit of " +
                  std::to_string(config_.max_result_bytes),
              std::nullopt};
    return {Outcome::Kind::succeeded, std::move(text), {}, {}, {}};
  } catch (const Cancelled&) {
    if (r.cancel) return {Outcome::Kind::cancelled, {}, "cancelled", "cancelled by request", {}};
    if (r.timed_out)
      return {Outcome::Kind::failed, {}, "timeout",
              "the job ran longer than the limit of " + seconds_text(config_.job_timeout_s), std::nullopt};
    if (r.interrupted || stopping_) return {Outcome::Kind::requeue, {}, {}, {}, {}};
    return {Outcome::Kind::cancelled, {}, "cancelled", "the job stopped itself", {}};
  } catch (...) {
    return failed_outcome(rec, api::job_failure_of(std::current_exception(), spec));
  }
}

WorkerPool::Outcome WorkerPool::failed_outcome(const db::JobRecord& rec, const api::JobFailure& f) {
  if (!f.detail.empty()) spdlog::error("job {} ({}): {}: {}", rec.id, rec.kind, f.code, f.detail);
  return {Outcome::Kind::failed, {}, f.code, f.message, f.field.empty() ? std::nullopt : std::optional<std::string>(f.field)};
}

WorkerPool::Outcome WorkerPool::run_in_child(const db::JobRecord& rec, Running& r, Clock::time_point deadline) {
  using job_process::StopRequest;
  const job_process::ChildOptions options{config_.runner_executable, config_.job_memory_mb, config_.max_result_bytes};
  const auto child = job_process::run_in_child(
      options, rec.spec, [&](double fraction, std::string_view stage) { relay_progress(rec.id, r, fraction, stage); },
      [&] {
        if (r.cancel) return StopRequest::cancel;
        if (r.interrupted || stopping_) return StopRequest::shutdown;
        if (Clock::now() > deadline) return StopRequest::timeout;
        return StopRequest::none;
      });
  switch (child.kind) {
    case job_process::ChildOutcome::Kind::result:
      return {Outcome::Kind::succeeded, child.result, {}, {}, {}};
    case job_process::ChildOutcome::Kind::stopped:
      if (child.stop == StopRequest::cancel) return {Outcome::Kind::cancelled, {}, "cancelled", "cancelled by request", {}};
      if (child.stop == StopRequest::timeout)
        return {Outcome::Kind::failed, {}, "timeout",
                "the job ran longer than the limit of " + seconds_text(config_.job_timeout_s), std::nullopt};
      return {Outcome::Kind::requeue, {}, {}, {}, {}};
    case job_process::ChildOutcome::Kind::failure:
      break;
  }
  const api::JobFailure& f = child.failure;
  if (f.code == "cancelled") return {Outcome::Kind::cancelled, {}, f.code, f.message, {}};
  if (f.code == "crashed") spdlog::error("job {} ({}): {}", rec.id, rec.kind, f.message);
  return failed_outcome(rec, f);
}

void WorkerPool::record(const std::string& id, const Outcome& o, double elapsed_s) {
  int failures = 0;
  std::optional<bool> stored;
  switch (o.kind) {
    case Outcome::Kind::succeeded:
      try {
        stored = with_store_retry("store its result", id, true, failures, [&] { return store_.finish_succeeded(id, o.result); });
      } catch (const db::DbError& e) {
        // Refused for good (e.g. larger than SQLite's largest value): the job fails. SQLite's
        // text stays in the log; the job's error says only what happened.
        spdlog::error("job {}: the database refused its result ({} bytes): {}", id, o.result.size(), e.what());
        record(id,
               {Outcome::Kind::failed, {}, "result_not_stored",
                "the database could not store the result (" + std::to_string(o.result.size()) + " bytes; see the server log)",
                std::nullopt},
               elapsed_s);
        return;
      }
      if (stored && *stored) spdlog::info("job {} succeeded in {:.3f} s ({} bytes)", id, elapsed_s, o.result.size());
      break;
    case Outcome::Kind::failed:
      stored = with_store_retry("record its failure", id, true, failures,
                                [&] { return store_.finish_failed(id, o.code, o.message, o.field); });
      if (stored && *stored) spdlog::info("job {} failed after {:.3f} s: {}: {}", id, elapsed_s, o.code, o.message);
      break;
    case Outcome::Kind::cancelled:
      stored = with_store_retry("record its cancellation", id, true, failures,
                                [&] { return store_.finish_cancelled(id, o.message); });
      if (stored && *stored) spdlog::info("job {} cancelled after {:.3f} s ({})", id, elapsed_s, o.message);
      break;
    case Outcome::Kind::requeue:
      stored = with_store_retry("queue it again", id, true, failures, [&] { return store_.requeue_interrupted(id); });
      if (stored && *stored) spdlog::info("job {} interrupted by shutdown; queued again", id);
      break;
  }
  if (!stored)
    spdlog::warn("job {}: not recorded before the pool stopped; it stays running in the store and is queued again at the next start",
                 id);
}

}  // namespace scole::server
