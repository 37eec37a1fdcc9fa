#include "server/workers.hpp"

#include <spdlog/spdlog.h>

#include "api/errors.hpp"
#include "api/job_kind.hpp"
#include "engine/common/errors.hpp"
#include "engine/common/progress.hpp"

namespace scole::server {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

WorkerPool::WorkerPool(db::JobStore& store, JobQueue& queue, const ServiceConfig& config)
    : store_(store), queue_(queue), config_(config) {}

WorkerPool::~WorkerPool() { stop(); }

void WorkerPool::start(int n) {
  for (int i = 0; i < n; ++i) threads_.emplace_back([this] { loop(); });
}

void WorkerPool::stop() {
  stopping_ = true;
  {
    std::lock_guard lock(running_mutex_);
    for (auto& [id, r] : running_) r->interrupted = true;
  }
  queue_.close();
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

void WorkerPool::loop() {
  while (!stopping_) {
    auto id = queue_.pop();
    if (!id) break;
    try {
      run_one(*id);
    } catch (const std::exception& e) {
      // A store failure here leaves the job "queued"/"running" in SQLite: the next start-up
      // recovers it. Keep the worker alive.
      spdlog::error("job {}: worker error: {}", *id, e.what());
    }
  }
}

void WorkerPool::run_one(const std::string& id) {
  auto rec = store_.get(id);
  if (!rec || rec->status != db::kQueued) return;  // cancelled while queued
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

  if (!store_.mark_running(id)) return;
  if (stopping_) r->interrupted = true;
  spdlog::info("job {} ({}) started", id, rec->kind);

  const auto started = Clock::now();
  const auto deadline = started + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>(config_.job_timeout_s));
  auto last_persist = started;
  const auto persist_every = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(config_.progress_persist_interval_s));

  ProgressFn progress = [&](double fraction, std::string_view stage) -> bool {
    if (!(fraction >= 0.0)) fraction = 0.0;  // also catches NaN
    if (fraction > 1.0) fraction = 1.0;
    {
      std::lock_guard lock(r->m);
      r->live.progress = fraction;
      r->live.stage = std::string(stage);
    }
    const auto now = Clock::now();
    if (now - last_persist >= persist_every) {
      last_persist = now;
      try {
        store_.set_progress(id, fraction, std::string(stage));
      } catch (const std::exception& e) {
        spdlog::warn("job {}: cannot persist progress: {}", id, e.what());
      }
    }
    if (r->cancel || r->interrupted || stopping_) return false;
    if (now > deadline) {
      r->timed_out = true;
      return false;
    }
    return true;
  };

  const auto elapsed_s = [&] { return std::chrono::duration<double>(Clock::now() - started).count(); };
  auto fail = [&](const std::string& code, const std::string& message, const std::optional<std::string>& field) {
    store_.finish_failed(id, code, message, field);
    spdlog::info("job {} failed after {:.3f} s: {}: {}", id, elapsed_s(), code, message);
  };

  try {
    const json spec = json::parse(rec->spec);
    const json result = api::run_spec(spec, progress);
    const std::string text = result.dump();
    if (text.size() > config_.max_result_bytes) {
      fail("result_too_large",
           "the result has " + std::to_string(text.size()) + " bytes, above the limit of " +
               std::to_string(config_.max_result_bytes),
           std::nullopt);
      return;
    }
    if (store_.finish_succeeded(id, text))
      spdlog::info("job {} succeeded in {:.3f} s ({} bytes)", id, elapsed_s(), text.size());
  } catch (const Cancelled&) {
    if (r->cancel) {
      store_.finish_cancelled(id, "cancelled by request");
      spdlog::info("job {} cancelled after {:.3f} s", id, elapsed_s());
    } else if (r->timed_out) {
      fail("timeout", "the job ran longer than the limit of " + std::to_string(config_.job_timeout_s) + " s",
           std::nullopt);
    } else if (r->interrupted || stopping_) {
      store_.requeue_interrupted(id);
      spdlog::info("job {} interrupted by shutdown; queued again", id);
    } else {
      store_.finish_cancelled(id, "the job stopped itself");
    }
  } catch (const api::ApiError& e) {
    fail(e.code, e.what(), e.field.empty() ? std::nullopt : std::optional<std::string>(e.field));
  } catch (const InputError& e) {
    fail("invalid_input", e.what(), e.field.empty() ? std::nullopt : std::optional<std::string>(e.field));
  } catch (const NumericalError& e) {
    fail("numerical_error", e.what(), std::nullopt);
  } catch (const json::exception& e) {
    fail("internal_error", std::string("JSON error: ") + e.what(), std::nullopt);
  } catch (const std::bad_alloc&) {
    fail("out_of_memory", "the job ran out of memory", std::nullopt);
  } catch (const std::exception& e) {
    fail("internal_error", e.what(), std::nullopt);
  }
}

}  // namespace scole::server
