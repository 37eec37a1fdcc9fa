#include "db/pg_job_store.hpp"

#include <libpq-fe.h>
#include <sqlite3.h>  // SQLITE_TOOBIG: DbError's code for "the data itself is refused"
#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "db/gzip.hpp"

namespace scole::db {

namespace {

// Migration i brings the schema from version i to i+1. Append only; never edit a shipped one.
// The same tables as SQLite's schema version 3, plus the lease columns.
const std::vector<std::string>& migrations() {
  static const std::vector<std::string> m = {
      R"SQL(
CREATE TABLE jobs (
  seq              BIGSERIAL PRIMARY KEY,
  id               TEXT NOT NULL UNIQUE,
  kind             TEXT NOT NULL,
  spec             TEXT NOT NULL,
  spec_hash        TEXT NOT NULL,
  status           TEXT NOT NULL CHECK (status IN ('queued','running','succeeded','failed','cancelled')),
  progress         DOUBLE PRECISION NOT NULL DEFAULT 0,
  stage            TEXT,
  attempts         INTEGER NOT NULL DEFAULT 0,
  error_code       TEXT,
  error_message    TEXT,
  error_field      TEXT,
  cached_from      TEXT,
  result_job       TEXT,
  created_at       TEXT NOT NULL,
  updated_at       TEXT NOT NULL,
  started_at       TEXT,
  finished_at      TEXT,
  worker           TEXT,
  lease_expires_at TIMESTAMPTZ,
  cancel_requested BOOLEAN NOT NULL DEFAULT false
);
CREATE INDEX jobs_status_seq ON jobs(status, seq);
CREATE INDEX jobs_kind_seq ON jobs(kind, seq);
CREATE INDEX jobs_hash_succeeded ON jobs(spec_hash) WHERE status = 'succeeded';
CREATE INDEX jobs_lease ON jobs(lease_expires_at) WHERE status = 'running';
CREATE TABLE results (
  job_id TEXT PRIMARY KEY REFERENCES jobs(id),
  body   TEXT NOT NULL,
  bytes  BIGINT NOT NULL,
  gzip   BYTEA
);
CREATE TABLE study_cases (
  study_id   TEXT NOT NULL,
  case_index BIGINT NOT NULL,
  child_id   TEXT NOT NULL,
  PRIMARY KEY (study_id, case_index)
);
)SQL",
      // 1 -> 2: word of every job that becomes queued, so idle workers wake at once (LISTEN
      // scole_job_queued) instead of finding it at their next poll. One trigger covers every
      // path: a submission, a study's cases, a shutdown's or an expired lease's re-queue.
      R"SQL(
CREATE FUNCTION scole_notify_job_queued() RETURNS trigger LANGUAGE plpgsql AS $$
BEGIN
  PERFORM pg_notify('scole_job_queued', '');
  RETURN NULL;
END
$$;
CREATE TRIGGER jobs_notify_queued AFTER INSERT OR UPDATE OF status ON jobs
  FOR EACH ROW WHEN (NEW.status = 'queued') EXECUTE FUNCTION scole_notify_job_queued();
)SQL",
  };
  return m;
}

constexpr const char* kJobColumns =
    "seq, id, kind, spec, spec_hash, status, progress, stage, attempts, error_code, error_message, "
    "error_field, cached_from, created_at, updated_at, started_at, finished_at";

constexpr std::int64_t kMigrationLock = 0x5c07e15;  // pg_advisory_xact_lock key

struct Param {
  std::optional<std::string> value;
  bool binary = false;
};
Param P(const std::string& s) { return {s, false}; }
Param P(const std::optional<std::string>& s) { return {s, false}; }
Param P(std::int64_t v) { return {std::to_string(v), false}; }
Param P(int v) { return {std::to_string(v), false}; }
Param P(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return {std::string(buf), false};
}
Param Blob(const std::string& bytes) { return {bytes, true}; }

// '{a,b}' for $n::text[] (ids are hex digits: nothing to quote, but quote anyway).
std::string text_array(const std::vector<std::string>& items) {
  std::string out = "{";
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i) out += ',';
    out += '"';
    for (char ch : items[i]) {
      if (ch == '"' || ch == '\\') out += '\\';
      out += ch;
    }
    out += '"';
  }
  return out + "}";
}

class Result {
 public:
  explicit Result(PGresult* r) : r_(r) {}
  ~Result() { PQclear(r_); }
  Result(const Result&) = delete;
  Result(Result&& o) noexcept : r_(o.r_) { o.r_ = nullptr; }
  int rows() const { return PQntuples(r_); }
  bool null(int row, int col) const { return PQgetisnull(r_, row, col) != 0; }
  std::string text(int row, int col) const {
    return std::string(PQgetvalue(r_, row, col), static_cast<std::size_t>(PQgetlength(r_, row, col)));
  }
  std::optional<std::string> opt(int row, int col) const {
    if (null(row, col)) return std::nullopt;
    return text(row, col);
  }
  std::int64_t integer(int row, int col) const { return std::strtoll(PQgetvalue(r_, row, col), nullptr, 10); }
  double real(int row, int col) const { return std::strtod(PQgetvalue(r_, row, col), nullptr); }
  int affected() const {
    const char* n = PQcmdTuples(r_);
    return n && *n ? std::atoi(n) : 0;
  }

 private:
  PGresult* r_;
};

DbError pg_error(PGconn* c, PGresult* r, const std::string& what) {
  std::string message = what + ": ";
  const char* sqlstate = r ? PQresultErrorField(r, PG_DIAG_SQLSTATE) : nullptr;
  const char* text = r ? PQresultErrorMessage(r) : nullptr;
  message += (text && *text) ? text : PQerrorMessage(c);
  while (!message.empty() && (message.back() == '\n' || message.back() == ' ')) message.pop_back();
  // Class 22 (data exception), 23 (integrity constraint), 54 (program limit exceeded): the
  // write's own data is refused; trying it again fails the same way (DbError::refuses_the_data).
  int code = 0;
  if (sqlstate && (std::strncmp(sqlstate, "22", 2) == 0 || std::strncmp(sqlstate, "23", 2) == 0 ||
                   std::strncmp(sqlstate, "54", 2) == 0))
    code = SQLITE_TOOBIG;
  return DbError(code, message);
}

JobRecord read_job(const Result& r, int row) {
  JobRecord j;
  j.seq = r.integer(row, 0);
  j.id = r.text(row, 1);
  j.kind = r.text(row, 2);
  j.spec = r.text(row, 3);
  j.spec_hash = r.text(row, 4);
  j.status = r.text(row, 5);
  j.progress = r.real(row, 6);
  j.stage = r.opt(row, 7);
  j.attempts = static_cast<int>(r.integer(row, 8));
  j.error_code = r.opt(row, 9);
  j.error_message = r.opt(row, 10);
  j.error_field = r.opt(row, 11);
  j.cached_from = r.opt(row, 12);
  j.created_at = r.text(row, 13);
  j.updated_at = r.text(row, 14);
  j.started_at = r.opt(row, 15);
  j.finished_at = r.opt(row, 16);
  return j;
}

std::string random_suffix() {
  const std::string id = new_job_id();
  return id.substr(0, 8);
}

}  // namespace

std::string redact_url(const std::string& url) {
  // postgresql://user:password@host/db -> postgresql://user@host/db; password=... in the query too.
  std::string out = url;
  const auto scheme = out.find("://");
  if (scheme != std::string::npos) {
    const auto at = out.find('@', scheme + 3);
    const auto slash = out.find('/', scheme + 3);
    if (at != std::string::npos && (slash == std::string::npos || at < slash)) {
      const auto colon = out.find(':', scheme + 3);
      if (colon != std::string::npos && colon < at) out.erase(colon, at - colon);
    }
  }
  const auto pw = out.find("password=");
  if (pw != std::string::npos) {
    const auto end = out.find('&', pw);
    out.replace(pw, (end == std::string::npos ? out.size() : end) - pw, "password=***");
  }
  return out;
}

class PgJobStore::Conn {
 public:
  explicit Conn(const std::string& url) : c_(PQconnectdb(url.c_str())) {
    if (!c_ || PQstatus(c_) != CONNECTION_OK) {
      std::string why = c_ ? PQerrorMessage(c_) : "out of memory";
      while (!why.empty() && why.back() == '\n') why.pop_back();
      PQfinish(c_);
      c_ = nullptr;
      throw DbError(0, "cannot connect to PostgreSQL at " + redact_url(url) + ": " + why);
    }
    PQsetNoticeProcessor(c_, [](void*, const char*) {}, nullptr);  // "relation exists, skipping"
  }
  ~Conn() { PQfinish(c_); }
  Conn(const Conn&) = delete;
  Conn& operator=(const Conn&) = delete;

  // Reusable: connected and outside any transaction.
  bool reusable() const { return PQstatus(c_) == CONNECTION_OK && PQtransactionStatus(c_) == PQTRANS_IDLE; }
  PGconn* handle() const { return c_; }

  Result exec(const char* sql, const std::vector<Param>& params = {}, bool binary_result = false) {
    std::vector<const char*> values(params.size());
    std::vector<int> lengths(params.size()), formats(params.size());
    for (std::size_t i = 0; i < params.size(); ++i) {
      values[i] = params[i].value ? params[i].value->data() : nullptr;
      lengths[i] = params[i].value ? static_cast<int>(params[i].value->size()) : 0;
      formats[i] = params[i].binary ? 1 : 0;
    }
    PGresult* r = PQexecParams(c_, sql, static_cast<int>(params.size()), nullptr, values.data(), lengths.data(),
                               formats.data(), binary_result ? 1 : 0);
    const auto st = r ? PQresultStatus(r) : PGRES_FATAL_ERROR;
    if (st != PGRES_COMMAND_OK && st != PGRES_TUPLES_OK) {
      DbError e = pg_error(c_, r, "PostgreSQL");
      PQclear(r);
      throw e;
    }
    return Result(r);
  }
  void script(const std::string& sql) {
    PGresult* r = PQexec(c_, sql.c_str());
    const auto st = r ? PQresultStatus(r) : PGRES_FATAL_ERROR;
    if (st != PGRES_COMMAND_OK && st != PGRES_TUPLES_OK) {
      DbError e = pg_error(c_, r, "PostgreSQL");
      PQclear(r);
      throw e;
    }
    PQclear(r);
  }

 private:
  PGconn* c_;
};

struct PgJobStore::Lease {
  PgJobStore* store;
  std::unique_ptr<Conn> c;
  Lease(PgJobStore* s, std::unique_ptr<Conn> conn) : store(s), c(std::move(conn)) {}
  Lease(Lease&&) = default;
  ~Lease() {
    if (c) store->give_back(std::move(c));
  }
  Conn* operator->() { return c.get(); }
  Conn& operator*() { return *c; }
};

namespace {
// BEGIN ... COMMIT, rolled back on destruction unless committed.
class Tx {
 public:
  explicit Tx(PgJobStore::Conn& c) : c_(c) { c_.script("BEGIN"); }
  ~Tx() {
    if (!done_) try {
        c_.script("ROLLBACK");
      } catch (...) {
      }
  }
  void commit() {
    c_.script("COMMIT");
    done_ = true;
  }

 private:
  PgJobStore::Conn& c_;
  bool done_ = false;
};

std::optional<JobRecord> get_job(PgJobStore::Conn& c, const std::string& id) {
  const std::string sql = std::string("SELECT ") + kJobColumns + " FROM jobs WHERE id = $1";
  auto r = c.exec(sql.c_str(), {P(id)});
  if (r.rows() == 0) return std::nullopt;
  return read_job(r, 0);
}

std::string lease_interval(double s) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3f seconds", s);
  return buf;
}
}  // namespace

PgJobStore::PgJobStore(const std::string& url, JobStoreOptions options)
    : url_(url), worker_(options.worker_id), lease_(lease_interval(options.lease_s)) {
  if (worker_.empty()) {
    char host[256] = {0};
    ::gethostname(host, sizeof host - 1);
    worker_ = std::string(host) + ":" + std::to_string(::getpid()) + ":" + random_suffix();
  }
  auto c = acquire();
  {
    // "postgresql://host:port/db" (a unix socket folder shows as localhost): no credentials,
    // and its last component is the database's name (/api/health shows that one).
    const char* host = PQhost(c->handle());
    std::string h = host ? host : "";
    if (h.empty() || h[0] == '/') h = "localhost";
    const char* port = PQport(c->handle());
    const char* db = PQdb(c->handle());
    display_ = "postgresql://" + h + (port && *port ? std::string(":") + port : "") + "/" + (db ? db : "");
  }
  Tx tx(*c);
  c->exec("SELECT pg_advisory_xact_lock($1)", {P(kMigrationLock)});
  c->script("CREATE TABLE IF NOT EXISTS schema_version (version INTEGER NOT NULL)");
  int current = static_cast<int>(c->exec("SELECT COALESCE(MAX(version), 0) FROM schema_version").integer(0, 0));
  const int latest = static_cast<int>(migrations().size());
  if (current > latest)
    throw DbError(0, "database schema version " + std::to_string(current) +
                         " is newer than this program supports (" + std::to_string(latest) + ")");
  for (int v = current; v < latest; ++v) {
    c->script(migrations()[static_cast<std::size_t>(v)]);
    c->script("DELETE FROM schema_version");
    c->exec("INSERT INTO schema_version(version) VALUES ($1)", {P(v + 1)});
  }
  tx.commit();
}

PgJobStore::~PgJobStore() = default;

PgJobStore::Lease PgJobStore::acquire() {
  {
    std::lock_guard lock(mutex_);
    if (!idle_.empty()) {
      auto c = std::move(idle_.back());
      idle_.pop_back();
      return Lease(this, std::move(c));
    }
  }
  return Lease(this, std::make_unique<Conn>(url_));
}

void PgJobStore::give_back(std::unique_ptr<Conn> c) {
  if (!c->reusable()) return;  // broken, or left inside a transaction: closed
  std::lock_guard lock(mutex_);
  idle_.push_back(std::move(c));
}

int PgJobStore::schema_version() {
  auto c = acquire();
  return static_cast<int>(c->exec("SELECT COALESCE(MAX(version), 0) FROM schema_version").integer(0, 0));
}

bool PgJobStore::ping(std::string* error) {
  try {
    auto c = acquire();
    const std::string newest = std::string("SELECT ") + kJobColumns + " FROM jobs ORDER BY seq DESC LIMIT 1";
    auto r = c->exec(newest.c_str());
    if (r.rows() > 0) get_job(*c, r.text(0, 1));
    c->exec("SELECT COUNT(*) FROM jobs");
    c->exec("SELECT job_id, bytes FROM results LIMIT 1");
    return true;
  } catch (const DbError& e) {
    if (error) *error = e.what();
    return false;
  }
}

JobRecord PgJobStore::create_queued(const std::string& kind, const std::string& spec, const std::string& spec_hash) {
  auto c = acquire();
  const std::string id = new_job_id();
  const std::string now = now_iso();
  const std::string sql = std::string(
                              "INSERT INTO jobs(id, kind, spec, spec_hash, status, progress, stage, created_at, updated_at) "
                              "VALUES ($1, $2, $3, $4, 'queued', 0, 'queued', $5, $5) RETURNING ") +
                          kJobColumns;
  auto r = c->exec(sql.c_str(), {P(id), P(kind), P(spec), P(spec_hash), P(now)});
  return read_job(r, 0);
}

namespace {
// Inside a transaction: a new succeeded job answered by the stored result of an identical
// spec, or nothing.
std::optional<JobRecord> insert_from_cache(PgJobStore::Conn& c, const std::string& kind, const std::string& spec,
                                           const std::string& spec_hash) {
  // Compare the spec text too: a hash collision must never hand out a wrong result.
  auto s = c.exec(
      "SELECT id, result_job FROM jobs WHERE spec_hash = $1 AND status = 'succeeded' AND spec = $2 "
      "AND result_job IS NOT NULL ORDER BY seq LIMIT 1",
      {P(spec_hash), P(spec)});
  if (s.rows() == 0) return std::nullopt;
  const std::string now = now_iso();
  const std::string sql =
      std::string(
          "INSERT INTO jobs(id, kind, spec, spec_hash, status, progress, stage, cached_from, result_job, created_at, "
          "updated_at, started_at, finished_at) VALUES ($1, $2, $3, $4, 'succeeded', 1, 'cached', $5, $6, $7, $7, $7, $7) "
          "RETURNING ") +
      kJobColumns;
  auto r = c.exec(sql.c_str(), {P(new_job_id()), P(kind), P(spec), P(spec_hash), P(s.text(0, 0)), P(s.text(0, 1)), P(now)});
  return read_job(r, 0);
}
}  // namespace

std::optional<JobRecord> PgJobStore::create_from_cache(const std::string& kind, const std::string& spec,
                                                       const std::string& spec_hash) {
  auto c = acquire();
  Tx tx(*c);
  auto rec = insert_from_cache(*c, kind, spec, spec_hash);
  if (rec) tx.commit();
  return rec;
}

std::optional<JobRecord> PgJobStore::get(const std::string& id) {
  auto c = acquire();
  return get_job(*c, id);
}

std::vector<JobRecord> PgJobStore::get_many(const std::vector<std::string>& ids) {
  std::vector<JobRecord> out;
  if (ids.empty()) return out;
  auto c = acquire();
  const std::string sql = std::string("SELECT ") + kJobColumns + " FROM jobs WHERE id = ANY($1::text[])";
  auto r = c->exec(sql.c_str(), {P(text_array(ids))});
  for (int i = 0; i < r.rows(); ++i) out.push_back(read_job(r, i));
  return out;
}

std::optional<std::string> PgJobStore::result(const std::string& id) {
  auto c = acquire();
  auto r = c->exec("SELECT r.body FROM jobs j JOIN results r ON r.job_id = j.result_job WHERE j.id = $1", {P(id)});
  if (r.rows() == 0) return std::nullopt;
  return r.text(0, 0);
}

std::optional<std::string> PgJobStore::result_gzip(const std::string& id) {
  auto c = acquire();
  // Binary result format: the bytea's bytes as they are.
  auto r = c->exec("SELECT r.gzip FROM jobs j JOIN results r ON r.job_id = j.result_job WHERE j.id = $1", {P(id)}, true);
  if (r.rows() == 0) return std::nullopt;
  if (!r.null(0, 0)) return r.text(0, 0);
  auto body = result(id);  // every row is written with its gzip; kept for safety
  if (!body) return std::nullopt;
  return gzip_compress(*body, kResultGzipLevel);
}

JobPage PgJobStore::list(const JobFilter& f) {
  auto c = acquire();
  std::string where = " WHERE true";
  std::vector<Param> params;
  if (f.status) {
    params.push_back(P(*f.status));
    where += " AND status = $" + std::to_string(params.size());
  }
  if (f.kind) {
    params.push_back(P(*f.kind));
    where += " AND kind = $" + std::to_string(params.size());
  }
  JobPage page;
  page.total = c->exec(("SELECT COUNT(*) FROM jobs" + where).c_str(), params).integer(0, 0);
  params.push_back(P(f.limit));
  params.push_back(P(f.offset));
  const std::string sql = std::string("SELECT ") + kJobColumns + " FROM jobs" + where + " ORDER BY seq DESC LIMIT $" +
                          std::to_string(params.size() - 1) + " OFFSET $" + std::to_string(params.size());
  auto r = c->exec(sql.c_str(), params);
  for (int i = 0; i < r.rows(); ++i) page.jobs.push_back(read_job(r, i));
  return page;
}

std::map<std::string, std::int64_t> PgJobStore::count_by_status() {
  auto c = acquire();
  std::map<std::string, std::int64_t> out = {{kQueued, 0}, {kRunning, 0}, {kSucceeded, 0}, {kFailed, 0}, {kCancelled, 0}};
  auto r = c->exec("SELECT status, COUNT(*) FROM jobs GROUP BY status");
  for (int i = 0; i < r.rows(); ++i) out[r.text(i, 0)] = r.integer(i, 1);
  return out;
}

std::vector<std::string> PgJobStore::queued_ids() {
  auto c = acquire();
  std::vector<std::string> ids;
  auto r = c->exec("SELECT id FROM jobs WHERE status = 'queued' ORDER BY seq");
  for (int i = 0; i < r.rows(); ++i) ids.push_back(r.text(i, 0));
  return ids;
}

namespace {
constexpr const char* kStartRunning =
    "UPDATE jobs SET status = 'running', attempts = attempts + 1, progress = 0, stage = 'starting', "
    "started_at = $1, updated_at = $1, worker = $2, lease_expires_at = now() + $3::interval, cancel_requested = false ";
}

bool PgJobStore::wait_for_queued(std::chrono::milliseconds timeout) {
  std::lock_guard lock(listen_mutex_);
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  if (!listener_ || PQstatus(listener_->handle()) != CONNECTION_OK) {
    listener_.reset();
    listener_ = std::make_unique<Conn>(url_);  // throws DbError when the database is away
    listener_->script(std::string("LISTEN ") + kQueuedChannel);
  }
  PGconn* c = listener_->handle();
  bool heard = false;
  for (;;) {
    if (PQconsumeInput(c) == 0) {  // the connection broke: a new one next time
      const std::string why = PQerrorMessage(c);
      listener_.reset();
      throw DbError(0, "PostgreSQL: listening for queued jobs: " + why);
    }
    while (PGnotify* n = PQnotifies(c)) {
      heard = true;
      PQfreemem(n);
    }
    if (heard) return true;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    pollfd p{PQsocket(c), POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(left.count())) < 0 && errno != EINTR) return false;
  }
}

std::optional<JobRecord> PgJobStore::claim_next() {
  auto c = acquire();
  const std::string sql = std::string(kStartRunning) +
                          "WHERE seq = (SELECT seq FROM jobs WHERE status = 'queued' ORDER BY seq "
                          "FOR UPDATE SKIP LOCKED LIMIT 1) AND status = 'queued' RETURNING " +
                          kJobColumns;
  auto r = c->exec(sql.c_str(), {P(now_iso()), P(worker_), P(lease_)});
  if (r.rows() == 0) return std::nullopt;
  return read_job(r, 0);
}

bool PgJobStore::mark_running(const std::string& id) {
  auto c = acquire();
  const std::string sql = std::string(kStartRunning) + "WHERE id = $4 AND status = 'queued'";
  return c->exec(sql.c_str(), {P(now_iso()), P(worker_), P(lease_), P(id)}).affected() == 1;
}

std::map<std::string, LeaseState> PgJobStore::renew_leases(const std::vector<std::string>& ids) {
  std::map<std::string, LeaseState> out;
  if (ids.empty()) return out;
  auto c = acquire();
  auto r = c->exec(
      "UPDATE jobs SET lease_expires_at = now() + $1::interval WHERE id = ANY($2::text[]) AND status = 'running' "
      "AND worker = $3 RETURNING id, cancel_requested",
      {P(lease_), P(text_array(ids)), P(worker_)});
  for (int i = 0; i < r.rows(); ++i) out[r.text(i, 0)] = LeaseState{true, r.text(i, 1) == "t"};
  return out;
}

bool PgJobStore::request_cancel(const std::string& id) {
  auto c = acquire();
  return c->exec("UPDATE jobs SET cancel_requested = true WHERE id = $1 AND status = 'running'", {P(id)}).affected() == 1;
}

bool PgJobStore::set_progress(const std::string& id, double progress, const std::string& stage) {
  auto c = acquire();
  return c->exec(
              "UPDATE jobs SET progress = $1, stage = $2, updated_at = $3 WHERE id = $4 AND status = 'running' AND worker = $5",
              {P(progress), P(stage), P(now_iso()), P(id), P(worker_)})
             .affected() == 1;
}

bool PgJobStore::finish_succeeded(const std::string& id, const std::string& result_json) {
  const std::string gz = gzip_compress(result_json, kResultGzipLevel);
  auto c = acquire();
  Tx tx(*c);
  if (c->exec("UPDATE jobs SET status = 'succeeded', progress = 1, stage = 'done', finished_at = $1, updated_at = $1, "
              "result_job = id, lease_expires_at = NULL WHERE id = $2 AND status = 'running' AND worker = $3",
              {P(now_iso()), P(id), P(worker_)})
          .affected() != 1)
    return false;  // rolled back
  c->exec("INSERT INTO results(job_id, body, bytes, gzip) VALUES ($1, $2, $3, $4) ON CONFLICT (job_id) DO UPDATE "
          "SET body = excluded.body, bytes = excluded.bytes, gzip = excluded.gzip",
          {P(id), P(result_json), P(static_cast<std::int64_t>(result_json.size())), Blob(gz)});
  tx.commit();
  return true;
}

bool PgJobStore::finish_failed(const std::string& id, const std::string& code, const std::string& message,
                               const std::optional<std::string>& field) {
  auto c = acquire();
  return c->exec("UPDATE jobs SET status = 'failed', stage = 'failed', error_code = $1, error_message = $2, "
                 "error_field = $3, finished_at = $4, updated_at = $4, lease_expires_at = NULL "
                 "WHERE id = $5 AND (status = 'queued' OR (status = 'running' AND worker = $6))",
                 {P(code), P(message), P(field), P(now_iso()), P(id), P(worker_)})
             .affected() == 1;
}

bool PgJobStore::finish_cancelled(const std::string& id, const std::string& message) {
  auto c = acquire();
  return c->exec("UPDATE jobs SET status = 'cancelled', stage = 'cancelled', error_code = 'cancelled', "
                 "error_message = $1, finished_at = $2, updated_at = $2, lease_expires_at = NULL "
                 "WHERE id = $3 AND (status = 'queued' OR (status = 'running' AND worker = $4))",
                 {P(message), P(now_iso()), P(id), P(worker_)})
             .affected() == 1;
}

bool PgJobStore::requeue_interrupted(const std::string& id) {
  auto c = acquire();
  return c->exec("UPDATE jobs SET status = 'queued', attempts = GREATEST(attempts - 1, 0), progress = 0, "
                 "stage = 'queued', started_at = NULL, updated_at = $1, worker = NULL, lease_expires_at = NULL "
                 "WHERE id = $2 AND status = 'running' AND worker = $3",
                 {P(now_iso()), P(id), P(worker_)})
             .affected() == 1;
}

RecoveryReport PgJobStore::expire_leases(int max_attempts) {
  auto c = acquire();
  RecoveryReport rep;
  const std::string now = now_iso();
  Tx tx(*c);
  rep.failed = c->exec("UPDATE jobs SET status = 'failed', stage = 'failed', error_code = 'interrupted', "
                       "error_message = 'its worker stopped (lease expired) while this job was running, ' || attempts || "
                       "' times; not retried', finished_at = $1, updated_at = $1, lease_expires_at = NULL "
                       "WHERE status = 'running' AND lease_expires_at < now() AND attempts >= $2",
                       {P(now), P(max_attempts)})
                   .affected();
  rep.requeued = c->exec("UPDATE jobs SET status = 'queued', progress = 0, stage = 'queued (recovered)', started_at = NULL, "
                         "updated_at = $1, worker = NULL, lease_expires_at = NULL "
                         "WHERE status = 'running' AND lease_expires_at < now()",
                         {P(now)})
                     .affected();
  tx.commit();
  return rep;
}

RecoveryReport PgJobStore::recover(int max_attempts) {
  RecoveryReport rep = expire_leases(max_attempts);
  rep.queued_ids = queued_ids();
  return rep;
}

StudyCase PgJobStore::link_study_case(const std::string& study, std::int64_t index, const std::string& kind,
                                      const std::string& spec, const std::string& spec_hash, bool use_cache) {
  auto c = acquire();
  auto existing = [&]() -> std::optional<StudyCase> {
    auto r = c->exec("SELECT child_id FROM study_cases WHERE study_id = $1 AND case_index = $2", {P(study), P(index)});
    if (r.rows() == 0) return std::nullopt;
    auto rec = get_job(*c, r.text(0, 0));
    if (!rec) return std::nullopt;
    StudyCase out;
    out.job = *rec;
    out.existed = true;
    return out;
  };
  if (auto e = existing()) return *e;
  {
    Tx tx(*c);
    StudyCase out;
    std::optional<JobRecord> rec;
    if (use_cache) rec = insert_from_cache(*c, kind, spec, spec_hash);
    out.cached = rec.has_value();
    if (!rec) {
      const std::string sql =
          std::string(
              "INSERT INTO jobs(id, kind, spec, spec_hash, status, progress, stage, created_at, updated_at) "
              "VALUES ($1, $2, $3, $4, 'queued', 0, 'queued', $5, $5) RETURNING ") +
          kJobColumns;
      auto r = c->exec(sql.c_str(), {P(new_job_id()), P(kind), P(spec), P(spec_hash), P(now_iso())});
      rec = read_job(r, 0);
    }
    // Two holders of one study (a lease lost while its worker still ran): the first link wins.
    if (c->exec("INSERT INTO study_cases(study_id, case_index, child_id) VALUES ($1, $2, $3) ON CONFLICT DO NOTHING",
                {P(study), P(index), P(rec->id)})
            .affected() == 1) {
      out.job = *rec;
      tx.commit();
      return out;
    }
  }
  if (auto e = existing()) return *e;
  throw DbError(0, "study " + study + ": case " + std::to_string(index) + " could not be linked");
}

}  // namespace scole::db
