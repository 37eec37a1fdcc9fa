#include "server/workers.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <filesystem>
#include <utility>

#include "api/job_failure.hpp"
#include "api/job_kind.hpp"
#include "db/sha256.hpp"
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
    : store_(store), queue_(queue), config_(config), claims_(store.shared()), thread_tokens_(-1, config.job_runner == "thread") {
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
  for (int i = 0; i < n; ++i) threads_.emplace_back([this] { claims_ ? claim_loop() : loop(); });
  if (claims_ && n > 0) lease_thread_ = std::thread([this] { lease_loop(); });
  if (claims_ && n > 0 && store_.notifies_queued()) listen_thread_ = std::thread([this] { listen_loop(); });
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
  if (lease_thread_.joinable()) lease_thread_.join();
  if (listen_thread_.joinable()) listen_thread_.join();
}

bool WorkerPool::request_cancel(const std::string& id) {
  std::lock_guard lock(running_mutex_);
  auto it = running_.find(id);
  if (it == running_.end()) return false;
  it->second->cancel = true;
  std::string child;
  {
    std::lock_guard l(it->second->m);
    child = it->second->inline_child;
  }
  // A study stops the case it is running on its own thread at once, too.
  if (!child.empty())
    if (auto c = running_.find(child); c != running_.end()) c->second->cancel = true;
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

namespace {
constexpr auto kListenSlice = std::chrono::milliseconds(250);  // stop() waits for the listener no longer
constexpr auto kPollWhileListening = std::chrono::milliseconds(5000);
}  // namespace

void WorkerPool::listen_loop() {
  bool warned = false;  // once per outage
  while (!stopping_) {
    try {
      const bool heard = store_.wait_for_queued(kListenSlice);
      warned = false;
      if (!listening_.exchange(true)) spdlog::info("listening for queued jobs in the shared store");
      if (heard) {
        {
          std::lock_guard lock(stop_mutex_);
          ++queued_word_;
        }
        stop_cv_.notify_all();
      }
    } catch (const std::exception& e) {
      listening_ = false;
      if (!std::exchange(warned, true))
        spdlog::warn("not listening for queued jobs (workers poll every {} s meanwhile): {}", config_.claim_poll_s, e.what());
      if (!sleep_unless_stopping(std::chrono::milliseconds(1000))) break;
    }
  }
}

std::uint64_t WorkerPool::queued_word() {
  std::lock_guard lock(stop_mutex_);
  return queued_word_;
}

bool WorkerPool::wait_for_work(std::chrono::milliseconds d, std::uint64_t seen) {
  std::unique_lock lock(stop_mutex_);
  stop_cv_.wait_for(lock, d, [&] { return stopping_.load() || queued_word_ != seen; });
  return !stopping_;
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

// Shared store: take the oldest queued job from the store (FOR UPDATE SKIP LOCKED: two workers
// never get the same one); with none queued, look again after config_.claim_poll_s.
void WorkerPool::claim_loop() {
  const auto idle = std::chrono::milliseconds(static_cast<int>(config_.claim_poll_s * 1000));
  while (!stopping_) {
    int failures = 0;
    std::optional<std::optional<db::JobRecord>> claimed;
    const std::uint64_t seen = queued_word();  // before the claim: word that comes during it counts
    try {
      claimed = with_store_retry("claim a job", "-", true, failures, [&] { return store_.claim_next(); });
    } catch (const std::exception& e) {
      spdlog::error("cannot claim a job: {}", e.what());
      if (!sleep_unless_stopping(idle)) break;
      continue;
    }
    if (!claimed) break;  // stopping
    if (!*claimed) {
      if (!wait_for_work(listening_ ? std::max(idle, kPollWhileListening) : idle, seen)) break;
      continue;
    }
    const db::JobRecord& job = **claimed;
    auto r = std::make_shared<Running>();
    {
      std::lock_guard lock(running_mutex_);
      running_[job.id] = r;
    }
    try {
      run_marked(job, r);
    } catch (const std::exception& e) {
      spdlog::error("job {}: worker error: {}", job.id, e.what());
    }
    unregister_running(job.id, r);
  }
}

// Shared store: every lease_s / 3, renew this process's leases (a job whose lease is gone is
// stopped without writing anything: another worker may run it now), pass on cancellations
// requested through the store, and take back expired leases (any worker's).
void WorkerPool::lease_loop() {
  const auto every = std::chrono::milliseconds(std::max(50, static_cast<int>(config_.lease_s * 1000 / 3)));
  while (sleep_unless_stopping(every)) {
    std::vector<std::string> ids;
    {
      std::lock_guard lock(running_mutex_);
      for (const auto& [id, r] : running_) ids.push_back(id);
    }
    try {
      if (!ids.empty()) {
        const auto held = store_.renew_leases(ids);
        note_write(true);
        for (const auto& id : ids) {
          auto it = held.find(id);
          if (it == held.end()) {
            std::lock_guard lock(running_mutex_);
            if (auto r = running_.find(id); r != running_.end() && !r->second->lease_lost) {
              spdlog::warn("job {}: its lease expired (another worker may run it now); stopping it here", id);
              r->second->lease_lost = true;
              r->second->interrupted = true;
            }
          } else if (it->second.cancel_requested) {
            request_cancel(id);
          }
        }
      }
      const auto rep = store_.expire_leases(config_.max_attempts);
      if (rep.requeued || rep.failed)
        spdlog::warn("{} job(s) whose worker stopped (lease expired): {} queued again, {} failed after {} attempts",
                     rep.requeued + rep.failed, rep.requeued, rep.failed, config_.max_attempts);
    } catch (const std::exception& e) {
      note_write(false, e.what());
      spdlog::warn("cannot renew leases: {}", e.what());
    }
  }
}

void WorkerPool::unregister_running(const std::string& id, const std::shared_ptr<Running>& r) {
  std::lock_guard lock(running_mutex_);
  // Only this run's entry: after a lost lease this process may have claimed the job again.
  if (auto it = running_.find(id); it != running_.end() && it->second == r) running_.erase(it);
  // No job runs, so none holds a thread token: put back any a killed job process took with it.
  if (running_.empty()) thread_tokens_.refill();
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
    const std::shared_ptr<Running>& r;
    ~Unregister() { pool->unregister_running(id, r); }
  } unregister{this, id, r};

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
  run_marked(job, r);
}

void WorkerPool::run_marked(const db::JobRecord& job, const std::shared_ptr<Running>& rp) {
  const std::string& id = job.id;
  Running* r = rp.get();
  if (stopping_) {  // claimed just as the pool stopped: nothing runs
    record(id, {Outcome::Kind::requeue, {}, {}, {}, {}}, 0.0);
    return;
  }
  spdlog::info("job {} ({}) started", id, job.kind);

  const auto started = Clock::now();
  r->last_persist = started;
  const auto deadline = started + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>(config_.job_timeout_s));
  bool composite = false;
  try {
    composite = api::runs_children(json::parse(job.spec));
  } catch (const std::exception&) {
  }
  const Outcome outcome = composite                         ? run_composite(job, *r)
                          : config_.job_runner == "thread" ? run_in_thread(job, *r, deadline)
                                                            : run_in_child(job, *r, deadline);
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
    return result_outcome(api::run_spec(spec, progress).dump());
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

// A finished run's serialised result: stored, unless it is above the result size limit.
WorkerPool::Outcome WorkerPool::result_outcome(std::string text) const {
  if (text.size() > config_.max_result_bytes)
    return {Outcome::Kind::failed, {}, "result_too_large",
            "the result has " + std::to_string(text.size()) + " bytes, above the limit of " +
                std::to_string(config_.max_result_bytes),
            std::nullopt};
  return {Outcome::Kind::succeeded, std::move(text), {}, {}, {}};
}

WorkerPool::Outcome WorkerPool::failed_outcome(const db::JobRecord& rec, const api::JobFailure& f) {
  if (!f.detail.empty()) spdlog::error("job {} ({}): {}: {}", rec.id, rec.kind, f.code, f.detail);
  return {Outcome::Kind::failed, {}, f.code, f.message, f.field.empty() ? std::nullopt : std::optional<std::string>(f.field)};
}

WorkerPool::Outcome WorkerPool::run_in_child(const db::JobRecord& rec, Running& r, Clock::time_point deadline) {
  using job_process::StopRequest;
  const job_process::ChildOptions options{config_.runner_executable, config_.job_memory_mb, config_.max_result_bytes,
                                          thread_tokens_.read_fd(), thread_tokens_.write_fd()};
  const auto child = job_process::run_in_child(
      options, rec.spec, [&](double fraction, std::string_view stage) { relay_progress(rec.id, r, fraction, stage); },
      [&] {
        if (r.cancel) return StopRequest::cancel;
        if (r.interrupted || stopping_) return StopRequest::shutdown;
        if (Clock::now() > deadline) return StopRequest::timeout;
        return StopRequest::none;
      });
  // A child killed inside a parallel loop took its thread tokens with it: back at once, so the
  // jobs still running or still to come do not run short until the pool is idle.
  if (child.threads_when_killed > 1) thread_tokens_.give_back_lost(child.threads_when_killed - 1);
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

WorkerPool::Outcome WorkerPool::run_composite(const db::JobRecord& rec, Running& r) {
  // No time limit of its own: each case has the job time limit.
  ProgressFn progress = [&](double fraction, std::string_view stage) -> bool {
    relay_progress(rec.id, r, fraction, stage);
    return !(r.cancel || r.interrupted || stopping_);
  };
  const api::ChildRunner runner = [&](std::size_t count, const std::function<json(std::size_t)>& spec_of,
                                      const api::ChildDone& done, const ProgressFn& p) {
    run_children(rec.id, r, count, spec_of, done, p);
  };
  json spec;
  try {
    spec = json::parse(rec.spec);
    return result_outcome(api::run_spec(spec, progress, runner).dump());
  } catch (const Cancelled&) {
    if (r.cancel) return {Outcome::Kind::cancelled, {}, "cancelled", "cancelled by request", {}};
    return {Outcome::Kind::requeue, {}, {}, {}, {}};
  } catch (...) {
    return failed_outcome(rec, api::job_failure_of(std::current_exception(), spec));
  }
}

// The cases of a study, each a stored job (content-hash cached like any job). At most `window`
// are submitted and unfinished at a time. Deadlock-free by construction: while it waits, the
// study's own worker runs its next still-queued case itself (run_one, on this thread), so the
// study progresses even when every other worker is busy, or is itself a study waiting likewise;
// idle workers take the other queued cases from the shared queue. The store's queued -> running
// transition decides who runs a case when two try.
void WorkerPool::run_children(const std::string& parent, Running& r, std::size_t count,
                              const std::function<json(std::size_t)>& spec_of, const api::ChildDone& done,
                              const ProgressFn& progress) {
  // On a shared store the cases are claimed by every worker process, so the window is that of
  // a cluster (config_.study_window), not of this pool.
  const std::size_t local = std::max<std::size_t>(4, 2 * std::max<std::size_t>(1, threads_.size()));
  const std::size_t window = claims_ ? std::max<std::size_t>(local, config_.study_window) : local;
  struct Pending {
    std::size_t index;
    std::string id;
  };
  std::vector<Pending> pending;
  std::size_t next = 0, finished = 0;
  int failures = 0;
  auto stage = [&] { return std::to_string(finished) + " of " + std::to_string(count) + " cases"; };
  auto collect = [&](std::size_t index, const db::JobRecord& child, bool cached) {
    api::ChildResult res;
    res.job_id = child.id;
    res.cached = cached;
    if (child.status == db::kSucceeded) {
      auto text = with_store_retry("read a case's result", child.id, false, failures, [&] { return store_.result(child.id); });
      if (!text) throw Cancelled();
      if (*text) {
        res.succeeded = true;
        res.result = json::parse(**text);
      } else {
        res.code = "result_missing";
        res.message = "the case succeeded but its result is not stored";
      }
    } else {
      res.code = child.error_code.value_or(child.status);
      res.message = child.error_message.value_or(child.status);
      res.field = child.error_field.value_or("");
    }
    done(index, res);
    ++finished;
  };
  auto stop_all = [&] {
    for (const auto& p : pending) {
      bool was_queued = false;
      try {
        was_queued = store_.finish_cancelled(p.id, "its study was stopped");
      } catch (const std::exception& e) {
        spdlog::warn("study {}: cannot cancel case {}: {}", parent, p.id, e.what());
      }
      if (was_queued) {
        queue_.remove(p.id);
      } else if (!request_cancel(p.id)) {
        try {
          store_.request_cancel(p.id);  // running in another process (shared store)
        } catch (const std::exception& e) {
          spdlog::warn("study {}: cannot cancel case {}: {}", parent, p.id, e.what());
        }
      }
    }
    throw Cancelled();
  };
  while (next < count || !pending.empty()) {
    if (!progress(static_cast<double>(finished) / static_cast<double>(count), stage())) stop_all();
    while (pending.size() < window && next < count) {
      const std::size_t index = next++;
      json child_spec;
      try {
        child_spec = spec_of(index);
      } catch (...) {
        const api::JobFailure f = api::job_failure_of(std::current_exception(), child_spec);
        api::ChildResult res;
        res.code = f.code;
        res.message = f.message;
        res.field = f.field;
        done(index, res);
        ++finished;
        continue;
      }
      const std::string canonical = child_spec.dump();
      const std::string hash = db::sha256_hex(canonical);
      const std::string kind = child_spec.at("kind").get<std::string>();
      // Linked to the study in the store: when the study runs again (its worker died, or a
      // shutdown), it finds this case's job instead of submitting the case again.
      auto linked = with_store_retry("store a case", parent, true, failures, [&] {
        return store_.link_study_case(parent, static_cast<std::int64_t>(index), kind, canonical, hash, true);
      });
      if (!linked) throw Cancelled();
      const db::JobRecord& child = linked->job;
      if (db::is_terminal_status(child.status)) {
        collect(index, child, linked->cached || (linked->existed && child.cached_from.has_value()));
        continue;
      }
      // A new queued case goes to this pool's queue; one linked before is already queued in the
      // store (and in the queue rebuilt from it at start), or running.
      if (!claims_ && !linked->existed) queue_.push_unbounded(child.id);
      pending.push_back({index, child.id});
    }
    // Collect the finished cases; remember the first one still queued.
    std::vector<std::string> queued;  // still queued, oldest first
    bool any = false;
    std::vector<std::string> ids;
    for (const auto& p : pending) ids.push_back(p.id);
    auto now_all = with_store_retry("read the cases", parent, false, failures, [&] { return store_.get_many(ids); });
    if (!now_all) throw Cancelled();
    std::unordered_map<std::string, const db::JobRecord*> by_id;
    for (const auto& rec : *now_all) by_id[rec.id] = &rec;
    for (std::size_t k = 0; k < pending.size();) {
      auto it = by_id.find(pending[k].id);
      if (it == by_id.end()) {  // cannot happen (jobs are never deleted); count it as failed
        api::ChildResult res;
        res.job_id = pending[k].id;
        res.code = "lost";
        res.message = "the case's job is missing from the store";
        done(pending[k].index, res);
        ++finished;
      } else if (db::is_terminal_status(it->second->status)) {
        collect(pending[k].index, *it->second, false);
      } else {
        if (it->second->status == db::kQueued) queued.push_back(pending[k].id);
        ++k;
        continue;
      }
      pending.erase(pending.begin() + static_cast<std::ptrdiff_t>(k));
      any = true;
    }
    if (any || pending.empty()) continue;
    if (!progress(static_cast<double>(finished) / static_cast<double>(count), stage())) stop_all();
    if (!queued.empty()) {
      // Run a few of them here before reading the cases' states again (each read covers the
      // whole window); stop early when the study is being stopped.
      constexpr std::size_t kInlineBatch = 16;
      for (std::size_t q = 0; q < std::min(queued.size(), kInlineBatch); ++q) {
        if (r.cancel || r.interrupted || stopping_) break;
        queue_.remove(queued[q]);  // another worker popping it would find it running and skip it
        {
          std::lock_guard lock(r.m);
          r.inline_child = queued[q];
        }
        run_one(queued[q]);
        {
          std::lock_guard lock(r.m);
          r.inline_child.clear();
        }
      }
      continue;
    }
    std::unique_lock lock(finished_mutex_);
    // Other processes' ends are seen only by reading the store: poll it less often then.
    finished_cv_.wait_for(lock, std::chrono::milliseconds(claims_ ? 100 : 50));
  }
  progress(1.0, stage());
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
  {
    std::lock_guard lock(finished_mutex_);
  }
  finished_cv_.notify_all();
  if (!stored)
    spdlog::warn("job {}: not recorded before the pool stopped; it stays running in the store and is queued again at the next start",
                 id);
}

}  // namespace scole::server
