#include "db/job_store.hpp"

#include <sqlite3.h>
#include <sys/random.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>

#include "db/gzip.hpp"

namespace scole::db {

namespace {

// Migration i brings the schema from version i to i+1. Append only; never edit a shipped one.
const std::vector<std::string>& migrations() {
  static const std::vector<std::string> m = {
      // 0 -> 1: jobs and results.
      R"SQL(
CREATE TABLE jobs (
  seq           INTEGER PRIMARY KEY AUTOINCREMENT,
  id            TEXT NOT NULL UNIQUE,
  kind          TEXT NOT NULL,
  spec          TEXT NOT NULL,
  spec_hash     TEXT NOT NULL,
  status        TEXT NOT NULL CHECK (status IN ('queued','running','succeeded','failed','cancelled')),
  progress      REAL NOT NULL DEFAULT 0,
  stage         TEXT,
  attempts      INTEGER NOT NULL DEFAULT 0,
  error_code    TEXT,
  error_message TEXT,
  error_field   TEXT,
  cached_from   TEXT,
  created_at    TEXT NOT NULL,
  updated_at    TEXT NOT NULL,
  started_at    TEXT,
  finished_at   TEXT
);
CREATE INDEX jobs_status_seq ON jobs(status, seq);
CREATE INDEX jobs_kind_seq ON jobs(kind, seq);
CREATE INDEX jobs_hash_succeeded ON jobs(spec_hash) WHERE status = 'succeeded';
CREATE TABLE results (
  job_id TEXT PRIMARY KEY REFERENCES jobs(id),
  body   TEXT NOT NULL,
  bytes  INTEGER NOT NULL
);
)SQL",
      // 1 -> 2: a result is stored once. A job answered from the cache references the results
      // row of the job that computed it (jobs.result_job) instead of carrying a copy (127
      // cached POSTs of a 4 MB result had grown a file to 1 GB), and the row keeps the result
      // gzip-compressed too (NULL in rows from version 1: compressed on first use). Version-1
      // copies are dropped where the source's row holds the same body; the freed pages are
      // reused by SQLite (VACUUM shrinks the file).
      R"SQL(
ALTER TABLE jobs ADD COLUMN result_job TEXT REFERENCES results(job_id);
ALTER TABLE results ADD COLUMN gzip BLOB;
UPDATE jobs SET result_job = id WHERE id IN (SELECT job_id FROM results);
UPDATE jobs SET result_job = cached_from
 WHERE cached_from IS NOT NULL
   AND cached_from IN (SELECT job_id FROM results)
   AND (SELECT body FROM results WHERE job_id = jobs.cached_from) = (SELECT body FROM results WHERE job_id = jobs.id);
DELETE FROM results WHERE job_id NOT IN (SELECT result_job FROM jobs WHERE result_job IS NOT NULL);
)SQL",
      // 2 -> 3: a study's cases, linked to their jobs (link_study_case), so that a study that
      // runs again after an interruption reuses the cases it had submitted.
      R"SQL(
CREATE TABLE study_cases (
  study_id   TEXT NOT NULL,
  case_index INTEGER NOT NULL,
  child_id   TEXT NOT NULL,
  PRIMARY KEY (study_id, case_index)
);
)SQL",
  };
  return m;
}

constexpr const char* kJobColumns =
    "seq, id, kind, spec, spec_hash, status, progress, stage, attempts, error_code, error_message, "
    "error_field, cached_from, created_at, updated_at, started_at, finished_at";

JobRecord read_job(const Statement& s) {
  JobRecord r;
  r.seq = s.column_int(0);
  r.id = s.column_text(1);
  r.kind = s.column_text(2);
  r.spec = s.column_text(3);
  r.spec_hash = s.column_text(4);
  r.status = s.column_text(5);
  r.progress = s.column_double(6);
  r.stage = s.column_optional_text(7);
  r.attempts = static_cast<int>(s.column_int(8));
  r.error_code = s.column_optional_text(9);
  r.error_message = s.column_optional_text(10);
  r.error_field = s.column_optional_text(11);
  r.cached_from = s.column_optional_text(12);
  r.created_at = s.column_text(13);
  r.updated_at = s.column_text(14);
  r.started_at = s.column_optional_text(15);
  r.finished_at = s.column_optional_text(16);
  return r;
}

std::optional<JobRecord> get_job(Connection& c, const std::string& id) {
  auto s = c.prepare(std::string("SELECT ") + kJobColumns + " FROM jobs WHERE id = ?");
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  return read_job(s);
}

bool is_damage(const DbError& e) {
  const int primary = e.sqlite_code & 0xff;
  return primary == SQLITE_CORRUPT || primary == SQLITE_NOTADB;
}

DatabaseDamaged damaged(const std::string& path, const std::string& detail) {
  return DatabaseDamaged(SQLITE_CORRUPT, "database " + path + " is damaged (" + detail +
                                             "); move it away and restore a backup, or start with a new file");
}

void quick_check(Connection& c, const std::string& path) {
  std::string problems;
  try {
    auto s = c.prepare("PRAGMA quick_check(3)");
    while (s.step()) {
      const std::string line = s.column_text(0);
      if (line == "ok") continue;
      problems += (problems.empty() ? "" : "; ") + line;
    }
  } catch (const DbError& e) {  // some damage stops the check itself
    if (!is_damage(e)) throw;
    problems = e.what();
  }
  if (!problems.empty()) throw damaged(path, "PRAGMA quick_check: " + problems);
}

void migrate(Connection& c) {
  Transaction tx(c);
  c.exec_script("CREATE TABLE IF NOT EXISTS schema_version (version INTEGER NOT NULL)");
  int current = 0;
  {
    auto s = c.prepare("SELECT COALESCE(MAX(version), 0) FROM schema_version");
    if (s.step()) current = static_cast<int>(s.column_int(0));
  }
  const int latest = static_cast<int>(migrations().size());
  if (current > latest)
    throw DbError(0, "database schema version " + std::to_string(current) +
                         " is newer than this program supports (" + std::to_string(latest) + ")");
  for (int v = current; v < latest; ++v) {
    c.exec_script(migrations()[static_cast<size_t>(v)]);
    c.exec_script("DELETE FROM schema_version");
    auto ins = c.prepare("INSERT INTO schema_version(version) VALUES (?)");
    ins.bind(1, v + 1).exec();
  }
  tx.commit();
}

}  // namespace

bool is_valid_status(const std::string& s) {
  return s == kQueued || s == kRunning || s == kSucceeded || s == kFailed || s == kCancelled;
}
bool is_terminal_status(const std::string& s) { return s == kSucceeded || s == kFailed || s == kCancelled; }

std::string now_iso() {
  using namespace std::chrono;
  const auto now = system_clock::now();
  const auto ms = duration_cast<milliseconds>(now.time_since_epoch()).count() % 1000;
  const std::time_t t = system_clock::to_time_t(now);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900, tm.tm_mon + 1,
                tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<int>(ms));
  return buf;
}

std::string new_job_id() {
  unsigned char bytes[16];
  std::size_t got = 0;
  while (got < sizeof bytes) {
    const ssize_t n = ::getrandom(bytes + got, sizeof bytes - got, 0);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("getrandom: ") + std::strerror(errno));
    }
    got += static_cast<std::size_t>(n);
  }
  static constexpr char kHex[] = "0123456789abcdef";
  std::string id(32, '0');
  for (std::size_t i = 0; i < sizeof bytes; ++i) {
    id[2 * i] = kHex[bytes[i] >> 4];
    id[2 * i + 1] = kHex[bytes[i] & 0xf];
  }
  return id;
}

SqliteJobStore::SqliteJobStore(const std::string& path, JobStoreOptions options) : lock_(path), pool_(path) {
  try {
    auto c = pool_.acquire();
    if (options.quick_check) quick_check(*c, path);
    migrate(*c);
  } catch (const DatabaseDamaged&) {
    throw;
  } catch (const DbError& e) {
    if (is_damage(e)) throw damaged(path, e.what());
    throw;
  }
}

int SqliteJobStore::schema_version() {
  auto c = pool_.acquire();
  auto s = c->prepare("SELECT COALESCE(MAX(version), 0) FROM schema_version");
  return s.step() ? static_cast<int>(s.column_int(0)) : 0;
}

std::int64_t SqliteJobStore::page_count() {
  auto c = pool_.acquire();
  auto s = c->prepare("PRAGMA page_count");
  return s.step() ? s.column_int(0) : 0;
}

bool SqliteJobStore::ping(std::string* error) {
  try {
    auto c = pool_.acquire();
    auto newest = c->prepare(std::string("SELECT ") + kJobColumns + " FROM jobs ORDER BY seq DESC LIMIT 1");
    if (newest.step()) get_job(*c, read_job(newest).id);
    auto count = c->prepare("SELECT COUNT(*) FROM jobs");
    count.step();
    auto newest_result = c->prepare("SELECT job_id, bytes FROM results ORDER BY rowid DESC LIMIT 1");
    newest_result.step();
    return true;
  } catch (const DbError& e) {
    if (error) *error = e.what();
    return false;
  }
}

JobRecord SqliteJobStore::create_queued(const std::string& kind, const std::string& spec, const std::string& spec_hash) {
  auto c = pool_.acquire();
  const std::string id = new_job_id();
  const std::string now = now_iso();
  Transaction tx(*c);
  auto s = c->prepare(
      "INSERT INTO jobs(id, kind, spec, spec_hash, status, progress, stage, created_at, updated_at) "
      "VALUES (?, ?, ?, ?, 'queued', 0, 'queued', ?, ?)");
  s.bind(1, id).bind(2, kind).bind(3, spec).bind(4, spec_hash).bind(5, now).bind(6, now).exec();
  auto rec = get_job(*c, id);
  tx.commit();
  return *rec;
}

std::optional<JobRecord> SqliteJobStore::create_from_cache(const std::string& kind, const std::string& spec,
                                                     const std::string& spec_hash) {
  auto c = pool_.acquire();
  Transaction tx(*c);
  std::string source, result_job;
  {
    // Compare the spec text too: a hash collision must never hand out a wrong result.
    auto s = c->prepare(
        "SELECT id, result_job FROM jobs WHERE spec_hash = ? AND status = 'succeeded' AND spec = ? "
        "AND result_job IS NOT NULL ORDER BY seq LIMIT 1");
    s.bind(1, spec_hash).bind(2, spec);
    if (!s.step()) return std::nullopt;
    source = s.column_text(0);
    result_job = s.column_text(1);
  }
  const std::string id = new_job_id();
  const std::string now = now_iso();
  auto ins = c->prepare(
      "INSERT INTO jobs(id, kind, spec, spec_hash, status, progress, stage, cached_from, result_job, created_at, "
      "updated_at, started_at, finished_at) VALUES (?, ?, ?, ?, 'succeeded', 1, 'cached', ?, ?, ?, ?, ?, ?)");
  ins.bind(1, id).bind(2, kind).bind(3, spec).bind(4, spec_hash).bind(5, source).bind(6, result_job);
  ins.bind(7, now).bind(8, now).bind(9, now).bind(10, now).exec();
  auto rec = get_job(*c, id);
  tx.commit();
  return rec;
}

std::optional<JobRecord> SqliteJobStore::get(const std::string& id) {
  auto c = pool_.acquire();
  return get_job(*c, id);
}

std::optional<std::string> SqliteJobStore::result(const std::string& id) {
  auto c = pool_.acquire();
  auto s = c->prepare("SELECT r.body FROM jobs j JOIN results r ON r.job_id = j.result_job WHERE j.id = ?");
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  return s.column_text(0);
}

std::optional<std::string> SqliteJobStore::result_gzip(const std::string& id) {
  auto c = pool_.acquire();
  std::string owner;
  {
    auto s = c->prepare("SELECT r.job_id, r.gzip FROM jobs j JOIN results r ON r.job_id = j.result_job WHERE j.id = ?");
    s.bind(1, id);
    if (!s.step()) return std::nullopt;
    if (auto gz = s.column_optional_blob(1)) return gz;
    owner = s.column_text(0);
  }
  // A row from schema version 1: compress it now and keep the gzip for the next request.
  std::string body;
  {
    auto s = c->prepare("SELECT body FROM results WHERE job_id = ?");
    s.bind(1, owner);
    if (!s.step()) return std::nullopt;
    body = s.column_text(0);
  }
  std::string gz = gzip_compress(body, kResultGzipLevel);
  try {
    Transaction tx(*c);
    auto up = c->prepare("UPDATE results SET gzip = ? WHERE job_id = ? AND gzip IS NULL");
    up.bind_blob(1, gz).bind(2, owner).exec();
    tx.commit();
  } catch (const DbError&) {
    // Keeping it is an optimisation: the next request compresses again.
  }
  return gz;
}

JobPage SqliteJobStore::list(const JobFilter& f) {
  auto c = pool_.acquire();
  std::string where = " WHERE 1=1";
  if (f.status) where += " AND status = ?1";
  if (f.kind) where += " AND kind = ?2";
  JobPage page;
  {
    auto s = c->prepare("SELECT COUNT(*) FROM jobs" + where);
    if (f.status) s.bind(1, *f.status);
    if (f.kind) s.bind(2, *f.kind);
    if (s.step()) page.total = s.column_int(0);
  }
  auto s = c->prepare(std::string("SELECT ") + kJobColumns + " FROM jobs" + where +
                      " ORDER BY seq DESC LIMIT ?3 OFFSET ?4");
  if (f.status) s.bind(1, *f.status);
  if (f.kind) s.bind(2, *f.kind);
  s.bind(3, f.limit).bind(4, f.offset);
  while (s.step()) page.jobs.push_back(read_job(s));
  return page;
}

std::map<std::string, std::int64_t> SqliteJobStore::count_by_status() {
  auto c = pool_.acquire();
  std::map<std::string, std::int64_t> out = {
      {kQueued, 0}, {kRunning, 0}, {kSucceeded, 0}, {kFailed, 0}, {kCancelled, 0}};
  auto s = c->prepare("SELECT status, COUNT(*) FROM jobs GROUP BY status");
  while (s.step()) out[s.column_text(0)] = s.column_int(1);
  return out;
}

std::vector<std::string> SqliteJobStore::queued_ids() {
  auto c = pool_.acquire();
  std::vector<std::string> ids;
  auto s = c->prepare("SELECT id FROM jobs WHERE status = 'queued' ORDER BY seq");
  while (s.step()) ids.push_back(s.column_text(0));
  return ids;
}

bool SqliteJobStore::mark_running(const std::string& id) {
  auto c = pool_.acquire();
  const std::string now = now_iso();
  Transaction tx(*c);
  auto s = c->prepare(
      "UPDATE jobs SET status = 'running', attempts = attempts + 1, progress = 0, stage = 'starting', "
      "started_at = ?, updated_at = ? WHERE id = ? AND status = 'queued'");
  const int n = s.bind(1, now).bind(2, now).bind(3, id).exec();
  tx.commit();
  return n == 1;
}

bool SqliteJobStore::set_progress(const std::string& id, double progress, const std::string& stage) {
  auto c = pool_.acquire();
  Transaction tx(*c);
  auto s = c->prepare("UPDATE jobs SET progress = ?, stage = ?, updated_at = ? WHERE id = ? AND status = 'running'");
  const int n = s.bind(1, progress).bind(2, stage).bind(3, now_iso()).bind(4, id).exec();
  tx.commit();
  return n == 1;
}

bool SqliteJobStore::finish_succeeded(const std::string& id, const std::string& result_json) {
  // Compressed once here, on the worker's thread and outside the write lock, so that a GET
  // sends the stored bytes (brotli at its default quality took 10.7 s for a 4 MB result).
  const std::string gz = gzip_compress(result_json, kResultGzipLevel);
  auto c = pool_.acquire();
  const std::string now = now_iso();
  Transaction tx(*c);
  auto up = c->prepare(
      "UPDATE jobs SET status = 'succeeded', progress = 1, stage = 'done', finished_at = ?, updated_at = ? "
      "WHERE id = ? AND status = 'running'");
  if (up.bind(1, now).bind(2, now).bind(3, id).exec() != 1) return false;  // rolled back
  auto ins = c->prepare("INSERT OR REPLACE INTO results(job_id, body, bytes, gzip) VALUES (?, ?, ?, ?)");
  ins.bind(1, id).bind(2, result_json).bind(3, static_cast<std::int64_t>(result_json.size())).bind_blob(4, gz).exec();
  auto link = c->prepare("UPDATE jobs SET result_job = id WHERE id = ?");
  link.bind(1, id).exec();
  tx.commit();
  return true;
}

bool SqliteJobStore::finish_failed(const std::string& id, const std::string& code, const std::string& message,
                             const std::optional<std::string>& field) {
  auto c = pool_.acquire();
  const std::string now = now_iso();
  Transaction tx(*c);
  auto s = c->prepare(
      "UPDATE jobs SET status = 'failed', stage = 'failed', error_code = ?, error_message = ?, error_field = ?, "
      "finished_at = ?, updated_at = ? WHERE id = ? AND status IN ('running', 'queued')");
  const int n = s.bind(1, code).bind(2, message).bind(3, field).bind(4, now).bind(5, now).bind(6, id).exec();
  tx.commit();
  return n == 1;
}

bool SqliteJobStore::finish_cancelled(const std::string& id, const std::string& message) {
  auto c = pool_.acquire();
  const std::string now = now_iso();
  Transaction tx(*c);
  auto s = c->prepare(
      "UPDATE jobs SET status = 'cancelled', stage = 'cancelled', error_code = 'cancelled', error_message = ?, "
      "finished_at = ?, updated_at = ? WHERE id = ? AND status IN ('running', 'queued')");
  const int n = s.bind(1, message).bind(2, now).bind(3, now).bind(4, id).exec();
  tx.commit();
  return n == 1;
}

bool SqliteJobStore::requeue_interrupted(const std::string& id) {
  auto c = pool_.acquire();
  Transaction tx(*c);
  auto s = c->prepare(
      "UPDATE jobs SET status = 'queued', attempts = MAX(attempts - 1, 0), progress = 0, stage = 'queued', "
      "started_at = NULL, updated_at = ? WHERE id = ? AND status = 'running'");
  const int n = s.bind(1, now_iso()).bind(2, id).exec();
  tx.commit();
  return n == 1;
}

RecoveryReport SqliteJobStore::recover(int max_attempts) {
  auto c = pool_.acquire();
  RecoveryReport rep;
  const std::string now = now_iso();
  {
    Transaction tx(*c);
    auto fail = c->prepare(
        "UPDATE jobs SET status = 'failed', stage = 'failed', error_code = 'interrupted', "
        "error_message = 'the server stopped while this job was running, ' || attempts || ' times; not retried', "
        "finished_at = ?, updated_at = ? WHERE status = 'running' AND attempts >= ?");
    rep.failed = fail.bind(1, now).bind(2, now).bind(3, max_attempts).exec();
    auto requeue = c->prepare(
        "UPDATE jobs SET status = 'queued', progress = 0, stage = 'queued (recovered)', started_at = NULL, "
        "updated_at = ? WHERE status = 'running'");
    rep.requeued = requeue.bind(1, now).exec();
    tx.commit();
  }
  auto s = c->prepare("SELECT id FROM jobs WHERE status = 'queued' ORDER BY seq");
  while (s.step()) rep.queued_ids.push_back(s.column_text(0));
  return rep;
}

StudyCase SqliteJobStore::link_study_case(const std::string& study, std::int64_t index, const std::string& kind,
                                          const std::string& spec, const std::string& spec_hash, bool use_cache) {
  auto c = pool_.acquire();
  Transaction tx(*c);
  StudyCase out;
  {
    auto s = c->prepare("SELECT child_id FROM study_cases WHERE study_id = ? AND case_index = ?");
    s.bind(1, study).bind(2, index);
    if (s.step()) {
      const std::string child = s.column_text(0);
      if (auto rec = get_job(*c, child)) {
        out.job = *rec;
        out.existed = true;
        return out;  // read only: rolled back
      }
    }
  }
  const std::string id = new_job_id();
  const std::string now = now_iso();
  bool from_cache = false;
  if (use_cache) {
    auto s = c->prepare(
        "SELECT id, result_job FROM jobs WHERE spec_hash = ? AND status = 'succeeded' AND spec = ? "
        "AND result_job IS NOT NULL ORDER BY seq LIMIT 1");
    s.bind(1, spec_hash).bind(2, spec);
    if (s.step()) {
      const std::string source = s.column_text(0), result_job = s.column_text(1);
      auto ins = c->prepare(
          "INSERT INTO jobs(id, kind, spec, spec_hash, status, progress, stage, cached_from, result_job, created_at, "
          "updated_at, started_at, finished_at) VALUES (?, ?, ?, ?, 'succeeded', 1, 'cached', ?, ?, ?, ?, ?, ?)");
      ins.bind(1, id).bind(2, kind).bind(3, spec).bind(4, spec_hash).bind(5, source).bind(6, result_job);
      ins.bind(7, now).bind(8, now).bind(9, now).bind(10, now).exec();
      from_cache = true;
    }
  }
  if (!from_cache) {
    auto ins = c->prepare(
        "INSERT INTO jobs(id, kind, spec, spec_hash, status, progress, stage, created_at, updated_at) "
        "VALUES (?, ?, ?, ?, 'queued', 0, 'queued', ?, ?)");
    ins.bind(1, id).bind(2, kind).bind(3, spec).bind(4, spec_hash).bind(5, now).bind(6, now).exec();
  }
  auto link = c->prepare("INSERT INTO study_cases(study_id, case_index, child_id) VALUES (?, ?, ?)");
  link.bind(1, study).bind(2, index).bind(3, id).exec();
  out.job = *get_job(*c, id);
  out.cached = from_cache;
  tx.commit();
  return out;
}

// ---- defaults of the interface --------------------------------------------------------------

std::vector<JobRecord> JobStore::get_many(const std::vector<std::string>& ids) {
  std::vector<JobRecord> out;
  for (const auto& id : ids)
    if (auto r = get(id)) out.push_back(std::move(*r));
  return out;
}

namespace {
[[noreturn]] void only_shared(const char* what) {
  throw DbError(0, std::string(what) + " needs a shared store (PostgreSQL); this one is one process's SQLite file");
}
}  // namespace

std::optional<JobRecord> JobStore::claim_next() { only_shared("claiming jobs"); }
std::map<std::string, LeaseState> JobStore::renew_leases(const std::vector<std::string>&) { only_shared("leases"); }
bool JobStore::request_cancel(const std::string&) { return false; }
RecoveryReport JobStore::expire_leases(int) { only_shared("leases"); }
bool JobStore::wait_for_queued(std::chrono::milliseconds) { return false; }

}  // namespace scole::db
