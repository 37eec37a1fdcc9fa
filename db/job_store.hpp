#pragma once
// The persistent job store: every accepted job, its status history fields and its result.
// One interface (JobStore), two backends, chosen by open_job_store():
//  - SqliteJobStore (a file path; the embedded default): one process per file (StoreLock),
//    each call takes a pooled connection; every write is one BEGIN IMMEDIATE transaction, so a
//    kill -9 at any moment loses nothing committed.
//  - PgJobStore (db/pg_job_store.hpp; a postgresql:// URL): any number of processes on any
//    number of hosts. Workers claim queued jobs (SELECT ... FOR UPDATE SKIP LOCKED) and hold a
//    lease that they renew while the job runs; a job whose lease expired (its worker died) is
//    queued again, or failed after max_attempts starts, as SQLite's start-up recovery does.
// Thread-safe. A result is stored once, with its gzip: jobs answered from the cache reference it.
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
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
  // SQLite: PRAGMA quick_check before anything else: a damaged file is refused (DbError "...
  // is damaged ...") instead of failing request by request. It reads the whole file.
  bool quick_check = true;
  // PostgreSQL: who holds the leases this store takes (empty: host:pid:random), and for how
  // long a lease lasts unless renewed (seconds, measured on the database's clock).
  std::string worker_id;
  double lease_s = 30.0;
};

// A study's case, linked to the job that computes it (link_study_case).
struct StudyCase {
  JobRecord job;
  bool existed = false;  // linked before (the study runs again after an interruption)
  bool cached = false;   // newly linked and answered from the cache
};

// A running job's lease, as renew_leases found it.
struct LeaseState {
  bool held = false;              // still this worker's (false: expired and taken back)
  bool cancel_requested = false;  // DELETE on any API process asked it to stop
};

class JobStore {
 public:
  virtual ~JobStore() = default;

  // The file path, or the URL without its password (for logs and /api/health).
  virtual const std::string& path() const = 0;
  // true when other processes share the store (PostgreSQL): jobs are claimed from the store,
  // not handed out through an in-process queue, and progress and cancellation go through it.
  virtual bool shared() const { return false; }
  virtual int schema_version() = 0;
  // A real read (the newest job through the table and its id index, the job count, the newest
  // result row), not just the schema table. On failure: false, and the error in *error (for
  // the log: it may name tables).
  virtual bool ping(std::string* error = nullptr) = 0;
  // Test hooks (SQLite only; no effect elsewhere): PRAGMA max_page_count, and the largest
  // string or blob, on every pooled connection (0: SQLite's defaults).
  virtual void set_max_page_count(std::int64_t) {}
  virtual void set_max_value_bytes(int) {}

  // Inserts a queued job (one transaction) and returns it.
  virtual JobRecord create_queued(const std::string& kind, const std::string& spec, const std::string& spec_hash) = 0;
  // If a succeeded job with this spec exists, inserts a new succeeded job that references its
  // stored result (only a jobs row; one transaction) and returns it; otherwise writes nothing.
  virtual std::optional<JobRecord> create_from_cache(const std::string& kind, const std::string& spec,
                                             const std::string& spec_hash) = 0;

  virtual std::optional<JobRecord> get(const std::string& id) = 0;
  // The result JSON of a succeeded job; nullopt if it has none.
  virtual std::optional<std::string> result(const std::string& id) = 0;
  // The same result gzip-compressed (kResultGzipLevel), as stored at finish time. Rows from
  // schema version 1 have none: they are compressed on first use and the gzip stored then.
  virtual std::optional<std::string> result_gzip(const std::string& id) = 0;
  virtual JobPage list(const JobFilter& filter) = 0;
  virtual std::map<std::string, std::int64_t> count_by_status() = 0;
  virtual std::vector<std::string> queued_ids() = 0;

  // State transitions; each returns false (and writes nothing) if the job is not in the
  // expected state.
  virtual bool mark_running(const std::string& id) = 0;                      // queued -> running, attempts+1
  virtual bool set_progress(const std::string& id, double progress, const std::string& stage) = 0;  // running
  // running -> succeeded, storing the result and its gzip (compressed here, on the caller's
  // thread, before the write transaction).
  virtual bool finish_succeeded(const std::string& id, const std::string& result_json) = 0;
  virtual bool finish_failed(const std::string& id, const std::string& code, const std::string& message,
                     const std::optional<std::string>& field) = 0;  // running|queued -> failed
  virtual bool finish_cancelled(const std::string& id, const std::string& message) = 0;  // running|queued ->
  virtual bool requeue_interrupted(const std::string& id) = 0;  // running -> queued (shutdown), attempt not counted

  // Start-up: jobs left "running" go back to "queued", or to "failed" (code "interrupted")
  // once they have been started max_attempts times.
  virtual RecoveryReport recover(int max_attempts) = 0;

  // Pages in the database file now (the smallest limit that set_max_page_count accepts; 0 when
  // the backend has no pages).
  virtual std::int64_t page_count() { return 0; }

  // Several records at once (those that exist, in no particular order).
  virtual std::vector<JobRecord> get_many(const std::vector<std::string>& ids);
  // Case `index` of study `study`: the job linked to it if there is one, else a new job for
  // `spec` (from the cache when use_cache and a succeeded job has it, else queued), linked in
  // the same transaction. A study that runs again after an interruption (its worker died, or
  // a shutdown) therefore finds the cases it had already submitted instead of submitting them
  // twice.
  virtual StudyCase link_study_case(const std::string& study, std::int64_t index, const std::string& kind,
                                    const std::string& spec, const std::string& spec_hash, bool use_cache) = 0;

  // Shared stores only (PostgreSQL; the SQLite store throws DbError):
  // The oldest queued job, marked running (attempts+1) under this store's lease; nullopt if
  // none is queued. Concurrent claimers never get the same job (FOR UPDATE SKIP LOCKED).
  // mark_running takes the same lease on a shared store.
  virtual std::optional<JobRecord> claim_next();
  // Extends this worker's leases on these running jobs; a job missing from the answer is no
  // longer this worker's (its lease expired and it was queued again or failed). On a shared
  // store set_progress, finish_succeeded and requeue_interrupted (and finish_failed and
  // finish_cancelled of a running job) change only a job whose lease this worker holds, so a
  // worker that lost its lease can never store a second result.
  virtual std::map<std::string, LeaseState> renew_leases(const std::vector<std::string>& ids);
  // Asks the worker running this job to stop it (the flag renew_leases reports); false if the
  // job is not running.
  virtual bool request_cancel(const std::string& id);
  // Jobs whose lease expired go back to "queued", or to "failed" (code "interrupted") once
  // started max_attempts times: what recover() does at an SQLite start, done continuously.
  virtual RecoveryReport expire_leases(int max_attempts);
  // Waits up to `timeout` for word that a job was queued, by any process (a shared store's
  // notification); true when word came. A store that sends none (SQLite: its only queue is the
  // server's own) returns false at once, and its workers poll.
  virtual bool wait_for_queued(std::chrono::milliseconds timeout);
  virtual bool notifies_queued() const { return false; }
};

// A file path opens SqliteJobStore; a postgresql:// or postgres:// URL opens PgJobStore.
std::unique_ptr<JobStore> open_job_store(const std::string& target, JobStoreOptions options = {});
bool is_postgres_url(const std::string& target);

class SqliteJobStore : public JobStore {
 public:
  static constexpr int kSchemaVersion = 3;

  // Takes the file's lock (DatabaseInUse if another store has it), checks the file, applies
  // pending migrations. Throws DbError.
  explicit SqliteJobStore(const std::string& path, JobStoreOptions options = {});

  const std::string& path() const override { return pool_.path(); }
  int schema_version() override;
  bool ping(std::string* error = nullptr) override;
  void set_max_page_count(std::int64_t pages) override { pool_.set_max_page_count(pages); }
  void set_max_value_bytes(int bytes) override { pool_.set_max_value_bytes(bytes); }
  JobRecord create_queued(const std::string& kind, const std::string& spec, const std::string& spec_hash) override;
  std::optional<JobRecord> create_from_cache(const std::string& kind, const std::string& spec,
                                             const std::string& spec_hash) override;
  std::optional<JobRecord> get(const std::string& id) override;
  std::optional<std::string> result(const std::string& id) override;
  std::optional<std::string> result_gzip(const std::string& id) override;
  JobPage list(const JobFilter& filter) override;
  std::map<std::string, std::int64_t> count_by_status() override;
  std::vector<std::string> queued_ids() override;
  bool mark_running(const std::string& id) override;
  bool set_progress(const std::string& id, double progress, const std::string& stage) override;
  bool finish_succeeded(const std::string& id, const std::string& result_json) override;
  bool finish_failed(const std::string& id, const std::string& code, const std::string& message,
                     const std::optional<std::string>& field) override;
  bool finish_cancelled(const std::string& id, const std::string& message) override;
  bool requeue_interrupted(const std::string& id) override;
  RecoveryReport recover(int max_attempts) override;
  std::int64_t page_count() override;
  StudyCase link_study_case(const std::string& study, std::int64_t index, const std::string& kind,
                            const std::string& spec, const std::string& spec_hash, bool use_cache) override;

 private:
  StoreLock lock_;  // first: taken before the file is opened, released after it is closed
  ConnectionPool pool_;
};

}  // namespace scole::db
