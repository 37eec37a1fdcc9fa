// open_job_store: the backend follows from the target (db/job_store.hpp).
#include "db/job_store.hpp"
#include "db/pg_job_store.hpp"

namespace scole::db {

bool is_postgres_url(const std::string& target) {
  return target.rfind("postgresql://", 0) == 0 || target.rfind("postgres://", 0) == 0;
}

std::unique_ptr<JobStore> open_job_store(const std::string& target, JobStoreOptions options) {
  if (is_postgres_url(target)) return std::make_unique<PgJobStore>(target, std::move(options));
  return std::make_unique<SqliteJobStore>(target, std::move(options));
}

}  // namespace scole::db
