#pragma once
// The persistent job store: every accepted job, its status history fields and its result.
// Thread-safe: each call takes a pooled connection (one per concurrent thread); every write
// is one BEGIN IMMEDIATE transaction, so a kill -9 at any moment loses nothing committed.
// A result is stored once, with its gzip: jobs answered from the cache reference it.
// One store per file at a time (StoreLock), across processes.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "db/sqlite.hpp"
#include "db/store_lock.hpp"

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
// 128 bits from the kernel's CSPRNG (getrandom), as 32 lowercase hex digits: an id is all a
// client needs to read or cancel a job, so ids must not follow from one another.
std::string new_job_id();

// The gzip level of stored results: zlib's default balance of size and time.
inline constexpr int kResultGzipLevel = 6;

// The file failed PRAGMA quick_check, or SQLite found it corrupt while opening it.
struct DatabaseDamaged : DbError {
  using DbError::DbError;
};

struct JobStoreOptions {
  // PRAGMA quick_check before anything else: a damaged file is refused (DbError "... is
  // damaged ...") instead of failing request by request. It reads the whole file.
  bool quick_check = true;
};

class JobStore {
 public:
  static constexpr int kSchemaVersion = 2;

  // Takes the file's lock (DatabaseInUse if another store has it), checks the file, applies
  // pending migrations. Throws DbError.
  explicit JobStore(const std::string& path, JobStoreOptions options = {});

  const std::string& path() const { return pool_.path(); }
  int schema_version();
  // A real read (the newest job through the table and its id index, the job count, the newest
  // result row), not just the schema table. On failure: false, and the error in *error (for
  // the log: it may name tables).
  bool ping(std::string* error = nullptr);
  // Test hook: PRAGMA max_page_count on every pooled connection (0: SQLite's default).
  void set_max_page_count(std::int64_t pages) { pool_.set_max_page_count(pages); }
  // Test hook: SQLite's largest string or blob on every pooled connection (0: its default).
  void set_max_value_bytes(int bytes) { pool_.set_max_value_bytes(bytes); }

  // Inserts a queued job (one transaction) and returns it.
  JobRecord create_queued(const std::string& kind, const std::string& spec, const std::string& spec_hash);
  // If a succeeded job with this spec exists, inserts a new succeeded job that references its
  // stored result (only a jobs row; one transaction) and returns it; otherwise writes nothing.
  std::optional<JobRecord> create_from_cache(const std::string& kind, const std::string& spec,
                                             const std::string& spec_hash);

  std::optional<JobRecord> get(const std::string& id);
  // The result JSON of a succeeded job; nullopt if it has none.
  std::optional<std::string> result(const std::string& id);
  // The same result gzip-compressed (kResultGzipLevel), as stored at finish time. Rows from
  // schema version 1 have none: they are compressed on first use and the gzip stored then.
  std::optional<std::string> result_gzip(const std::string& id);
  JobPage list(const JobFilter& filter);
  std::map<std::string, std::int64_t> count_by_status();
  std::vector<std::string> queued_ids();

  // State transitions; each returns false (and writes nothing) if the job is not in the
  // expected state.
  bool mark_running(const std::string& id);                      // queued -> running, attempts+1
  bool set_progress(const std::string& id, double progress, const std::string& stage);  // running
  // running -> succeeded, storing the result and its gzip (compressed here, on the caller's
  // thread, before the write transaction).
  bool finish_succeeded(const std::string& id, const std::string& result_json);
  bool finish_failed(const std::string& id, const std::string& code, const std::string& message,
                     const std::optional<std::string>& field);  // running|queued -> failed
  bool finish_cancelled(const std::string& id, const std::string& message);  // running|queued ->
  bool requeue_interrupted(const std::string& id);  // running -> queued (shutdown), attempt not counted

  // Start-up: jobs left "running" go back to "queued", or to "failed" (code "interrupted")
  // once they have been started max_attempts times.
  RecoveryReport recover(int max_attempts);

  // Pages in the database file now (the smallest limit that set_max_page_count accepts).
  std::int64_t page_count();

 private:
  StoreLock lock_;  // first: taken before the file is opened, released after it is closed
  ConnectionPool pool_;
};

}  // namespace scole::db
