#pragma once
// The persistent job store: every accepted job, its status history fields and its result.
// Thread-safe: each call takes a pooled connection (one per concurrent thread); every write
// is one BEGIN IMMEDIATE transaction, so a kill -9 at any moment loses nothing committed.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "db/sqlite.hpp"

namespace scole::db {

inline constexpr const char* kQueued = "queued";
inline constexpr const char* kRunning = "running";
inline constexpr const char* kSucceeded = "succeeded";
inline constexpr const char* kFailed = "failed";
inline constexpr const char* kCancelled = "cancelled";
bool is_valid_status(const std::string& s);
bool is_terminal_status(const std::string& s);

struct JobRecord {
  std::int64_t seq = 0;  // insertion order
  std::string id;
  std::string kind;
  std::string spec;       // normalized spec, canonical JSON text
  std::string spec_hash;  // sha256 of `spec`
  std::string status;
  double progress = 0.0;
  std::optional<std::string> stage;
  int attempts = 0;  // times a worker started it
  std::optional<std::string> error_code, error_message, error_field;
  std::optional<std::string> cached_from;  // id of the job whose stored result answered this one
  std::string created_at, updated_at;
  std::optional<std::string> started_at, finished_at;
};

struct JobFilter {
  std::optional<std::string> status;
  std::optional<std::string> kind;
  int limit = 50;
  int offset = 0;
};

struct JobPage {
  std::vector<JobRecord> jobs;
  std::int64_t total = 0;  // matching jobs, ignoring limit/offset
};

struct RecoveryReport {
  int requeued = 0;                     // left "running" by a crash, queued again
  int failed = 0;                       // left "running" too often: failed with code "interrupted"
  std::vector<std::string> queued_ids;  // every queued job, oldest first
};

// UTC, ISO 8601 with milliseconds: 2026-01-02T03:04:05.678Z
std::string now_iso();
// 32 random hex digits.
std::string new_job_id();

class JobStore {
 public:
  static constexpr int kSchemaVersion = 1;

  // Opens or creates the file and applies pending migrations. Throws DbError.
  explicit JobStore(const std::string& path);

  const std::string& path() const { return pool_.path(); }
  int schema_version();
  bool ping();

  // Inserts a queued job (one transaction) and returns it.
  JobRecord create_queued(const std::string& kind, const std::string& spec, const std::string& spec_hash);
  // If a succeeded job with this hash exists, inserts a new succeeded job carrying a copy of
  // its result (one transaction) and returns it; otherwise nothing is written.
  std::optional<JobRecord> create_from_cache(const std::string& kind, const std::string& spec,
                                             const std::string& spec_hash);

  std::optional<JobRecord> get(const std::string& id);
  std::optional<std::string> result(const std::string& id);
  JobPage list(const JobFilter& filter);
  std::map<std::string, std::int64_t> count_by_status();
  std::vector<std::string> queued_ids();

  // State transitions; each returns false (and writes nothing) if the job is not in the
  // expected state.
  bool mark_running(const std::string& id);                      // queued -> running, attempts+1
  bool set_progress(const std::string& id, double progress, const std::string& stage);  // running
  bool finish_succeeded(const std::string& id, const std::string& result_json);         // running ->
  bool finish_failed(const std::string& id, const std::string& code, const std::string& message,
                     const std::optional<std::string>& field);  // running|queued -> failed
  bool finish_cancelled(const std::string& id, const std::string& message);  // running|queued ->
  bool requeue_interrupted(const std::string& id);  // running -> queued (shutdown), attempt not counted

  // Start-up: jobs left "running" go back to "queued", or to "failed" (code "interrupted")
  // once they have been started max_attempts times.
  RecoveryReport recover(int max_attempts);

  // Test hook: simulates a full disk (writes that need a new page fail with SQLITE_FULL) on
  // every pooled connection, current and future; 0 lifts it. See ConnectionPool.
  void set_max_page_count(std::int64_t pages) { pool_.set_max_page_count(pages); }
  // Pages in the database file now (the smallest limit that set_max_page_count accepts).
  std::int64_t page_count();

 private:
  ConnectionPool pool_;
};

}  // namespace scole::db
