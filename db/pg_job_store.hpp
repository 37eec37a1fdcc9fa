#pragma once
// The job store on PostgreSQL (libpq): the same jobs and results as SqliteJobStore, shared by
// any number of API and worker processes on any number of hosts. See db/job_store.hpp for the
// contract; what differs:
//  - jobs are claimed from the table (claim_next: UPDATE ... WHERE seq = (SELECT seq ... FOR
//    UPDATE SKIP LOCKED LIMIT 1)); a running job carries its worker's id and a lease
//    (lease_expires_at, on the database's clock) that the worker renews; writes about a running
//    job succeed only for its lease holder;
//  - recover() does not re-queue every running job (other processes are running them): it
//    expires leases, like expire_leases();
//  - cancellation of a job running elsewhere is a flag (cancel_requested) read at lease renewal.
// Connections are pooled (one per concurrent thread; libpq connections are not shared); a
// broken connection is dropped and a new one opened on the next call. Errors throw DbError.
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "db/job_store.hpp"

struct pg_conn;

namespace scole::db {

class PgJobStore : public JobStore {
 public:
  static constexpr int kSchemaVersion = 2;

  // Connects, applies pending migrations (under an advisory lock: processes starting together
  // migrate once). Throws DbError.
  explicit PgJobStore(const std::string& url, JobStoreOptions options = {});
  ~PgJobStore() override;

  const std::string& path() const override { return display_; }
  bool shared() const override { return true; }
  const std::string& worker_id() const { return worker_; }
  int schema_version() override;
  bool ping(std::string* error = nullptr) override;
  JobRecord create_queued(const std::string& kind, const std::string& spec, const std::string& spec_hash) override;
  std::optional<JobRecord> create_from_cache(const std::string& kind, const std::string& spec,
                                             const std::string& spec_hash) override;
  std::optional<JobRecord> get(const std::string& id) override;
  std::vector<JobRecord> get_many(const std::vector<std::string>& ids) override;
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
  StudyCase link_study_case(const std::string& study, std::int64_t index, const std::string& kind,
                            const std::string& spec, const std::string& spec_hash, bool use_cache) override;
  std::optional<JobRecord> claim_next() override;
  std::map<std::string, LeaseState> renew_leases(const std::vector<std::string>& ids) override;
  bool request_cancel(const std::string& id) override;
  RecoveryReport expire_leases(int max_attempts) override;
  // LISTEN on the channel a trigger notifies whenever a job row becomes queued (inserted,
  // re-queued, its lease expired), on a connection of its own. One waiter at a time (the worker
  // pool's listener thread); a broken connection is opened again on the next call.
  bool wait_for_queued(std::chrono::milliseconds timeout) override;
  bool notifies_queued() const override { return true; }
  static constexpr const char* kQueuedChannel = "scole_job_queued";

  class Conn;  // one libpq connection (pg_job_store.cpp)

 private:
  struct Lease;
  Lease acquire();
  void give_back(std::unique_ptr<Conn> c);

  std::string url_, display_, worker_, lease_;
  std::mutex mutex_;
  std::vector<std::unique_ptr<Conn>> idle_;
  std::mutex listen_mutex_;
  std::unique_ptr<Conn> listener_;
};

// The URL without its password, for logs.
std::string redact_url(const std::string& url);

}  // namespace scole::db
