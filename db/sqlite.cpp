#include "db/sqlite.hpp"

#include <sqlite3.h>

namespace scole::db {

namespace {
[[noreturn]] void fail(sqlite3* db, int rc, std::string_view what) {
  std::string msg(what);
  msg += ": ";
  msg += db ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
  throw DbError(rc, msg);
}
}  // namespace

bool DbError::refuses_the_data() const {
  switch (sqlite_code & 0xff) {  // the primary code of an extended one
    case SQLITE_TOOBIG:
    case SQLITE_CONSTRAINT:
    case SQLITE_MISMATCH:
    case SQLITE_RANGE:
      return true;
    default:
      return false;
  }
}

Statement::Statement(sqlite3* db, std::string_view sql) : db_(db) {
  const int rc = sqlite3_prepare_v2(db, sql.data(), static_cast<int>(sql.size()), &stmt_, nullptr);
  if (rc != SQLITE_OK) {
    sqlite3_finalize(stmt_);
    stmt_ = nullptr;
    fail(db, rc, "prepare");
  }
}

Statement::Statement(sqlite3* db, sqlite3_stmt* cached, bool* in_use) : db_(db), stmt_(cached), in_use_(in_use) {
  *in_use_ = true;
}

Statement::~Statement() {
  if (!in_use_) {
    sqlite3_finalize(stmt_);
    return;
  }
  if (stmt_) {
    // Ends the statement's read (a statement left mid-rows would hold its snapshot open).
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
  }
  *in_use_ = false;
}

Statement::Statement(Statement&& o) noexcept : db_(o.db_), stmt_(o.stmt_), in_use_(o.in_use_) {
  o.stmt_ = nullptr;
  o.in_use_ = nullptr;
}

Statement& Statement::bind(int index, std::int64_t value) {
  const int rc = sqlite3_bind_int64(stmt_, index, value);
  if (rc != SQLITE_OK) fail(db_, rc, "bind");
  return *this;
}
Statement& Statement::bind(int index, double value) {
  const int rc = sqlite3_bind_double(stmt_, index, value);
  if (rc != SQLITE_OK) fail(db_, rc, "bind");
  return *this;
}
Statement& Statement::bind(int index, std::string_view value) {
  const int rc = sqlite3_bind_text64(stmt_, index, value.data(), value.size(), SQLITE_TRANSIENT, SQLITE_UTF8);
  if (rc != SQLITE_OK) fail(db_, rc, "bind");
  return *this;
}
Statement& Statement::bind(int index, const std::optional<std::string>& value) {
  return value ? bind(index, std::string_view(*value)) : bind_null(index);
}
Statement& Statement::bind_blob(int index, std::string_view bytes) {
  const int rc = sqlite3_bind_blob64(stmt_, index, bytes.data(), bytes.size(), SQLITE_TRANSIENT);
  if (rc != SQLITE_OK) fail(db_, rc, "bind");
  return *this;
}
Statement& Statement::bind_null(int index) {
  const int rc = sqlite3_bind_null(stmt_, index);
  if (rc != SQLITE_OK) fail(db_, rc, "bind");
  return *this;
}

bool Statement::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  fail(db_, rc, "step");
}

int Statement::exec() {
  while (step()) {
  }
  return sqlite3_changes(db_);
}

void Statement::reset() {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}

bool Statement::is_null(int col) const { return sqlite3_column_type(stmt_, col) == SQLITE_NULL; }
std::int64_t Statement::column_int(int col) const { return sqlite3_column_int64(stmt_, col); }
double Statement::column_double(int col) const { return sqlite3_column_double(stmt_, col); }
std::string Statement::column_text(int col) const {
  const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, col));
  const int n = sqlite3_column_bytes(stmt_, col);
  return p ? std::string(p, static_cast<size_t>(n)) : std::string();
}
std::optional<std::string> Statement::column_optional_text(int col) const {
  if (is_null(col)) return std::nullopt;
  return column_text(col);
}
std::optional<std::string> Statement::column_optional_blob(int col) const {
  if (is_null(col)) return std::nullopt;
  const auto* p = static_cast<const char*>(sqlite3_column_blob(stmt_, col));
  const int n = sqlite3_column_bytes(stmt_, col);
  return p ? std::string(p, static_cast<size_t>(n)) : std::string();
}

Connection::Connection(const std::string& path, int busy_timeout_ms) {
  const int flags = SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX;
  const int rc = sqlite3_open_v2(path.c_str(), &db_, flags, nullptr);
  if (rc != SQLITE_OK) {
    std::string msg = "cannot open database '" + path + "': " + (db_ ? sqlite3_errmsg(db_) : sqlite3_errstr(rc));
    sqlite3_close(db_);
    db_ = nullptr;
    throw DbError(rc, msg);
  }
  sqlite3_extended_result_codes(db_, 1);
  // busy_timeout is per connection and defaults to 0; set it before anything can contend.
  sqlite3_busy_timeout(db_, busy_timeout_ms);
  try {
    // journal_mode=WAL persists in the file, but asking again is cheap and covers new files.
    auto wal = prepare("PRAGMA journal_mode=WAL");
    if (wal.step() && wal.column_text(0) != "wal")
      throw DbError(SQLITE_ERROR, "cannot switch '" + path + "' to WAL mode (got " + wal.column_text(0) + ")");
    exec_script("PRAGMA synchronous=NORMAL; PRAGMA foreign_keys=ON;");
  } catch (...) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

Connection::~Connection() {
  for (auto& [sql, c] : cache_) sqlite3_finalize(c.stmt);
  if (db_) sqlite3_close(db_);
}

Statement Connection::prepare(std::string_view sql) {
  auto it = cache_.find(std::string(sql));
  if (it == cache_.end()) {
    // The store's texts are a fixed set; a caller building texts with values in them must not
    // grow the cache without bound.
    if (cache_.size() >= kMaxCachedStatements) return Statement(db_, sql);
    sqlite3_stmt* stmt = nullptr;
    const int rc = sqlite3_prepare_v3(db_, sql.data(), static_cast<int>(sql.size()), SQLITE_PREPARE_PERSISTENT, &stmt, nullptr);
    if (rc != SQLITE_OK) {
      sqlite3_finalize(stmt);
      fail(db_, rc, "prepare");
    }
    it = cache_.emplace(std::string(sql), CachedStatement{stmt, false}).first;
  }
  if (it->second.in_use) return Statement(db_, sql);
  return Statement(db_, it->second.stmt, &it->second.in_use);
}

void Connection::exec_script(const std::string& sql) {
  char* err = nullptr;
  const int rc = sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err);
  if (rc != SQLITE_OK) {
    std::string msg = err ? err : sqlite3_errstr(rc);
    sqlite3_free(err);
    throw DbError(rc, "exec: " + msg);
  }
}

std::int64_t Connection::changes() const { return sqlite3_changes64(db_); }

void Connection::set_max_page_count(std::int64_t pages) {
  if (pages == max_page_count_) return;
  // SQLite never lowers the limit below the file's current size; 0xfffffffe is its ceiling.
  exec_script("PRAGMA max_page_count = " + std::to_string(pages > 0 ? pages : 0xfffffffeLL));
  max_page_count_ = pages;
}

void Connection::set_max_value_bytes(int bytes) {
  if (bytes == max_value_bytes_) return;
  // SQLite clamps a value above its compile-time ceiling to that ceiling, its default.
  sqlite3_limit(db_, SQLITE_LIMIT_LENGTH, bytes > 0 ? bytes : 0x7fffffff);
  max_value_bytes_ = bytes;
}

Transaction::Transaction(Connection& c) : c_(c) { c_.exec_script("BEGIN IMMEDIATE"); }

Transaction::~Transaction() {
  if (!done_) {
    try {
      c_.exec_script("ROLLBACK");
    } catch (...) {
    }
  }
}

void Transaction::commit() {
  c_.exec_script("COMMIT");
  done_ = true;
}

ConnectionPool::Lease ConnectionPool::acquire() {
  std::unique_ptr<Connection> c;
  std::int64_t max_pages = 0;
  int max_value_bytes = 0;
  {
    std::lock_guard lock(mutex_);
    max_pages = max_page_count_;
    max_value_bytes = max_value_bytes_;
    if (!idle_.empty()) {
      c = std::move(idle_.back());
      idle_.pop_back();
    }
  }
  if (!c) c = std::make_unique<Connection>(path_);
  Lease lease(*this, std::move(c));
  lease->set_max_page_count(max_pages);
  lease->set_max_value_bytes(max_value_bytes);
  return lease;
}

void ConnectionPool::set_max_value_bytes(int bytes) {
  std::lock_guard lock(mutex_);
  max_value_bytes_ = bytes;
}

void ConnectionPool::set_max_page_count(std::int64_t pages) {
  std::lock_guard lock(mutex_);
  max_page_count_ = pages;
}

void ConnectionPool::give_back(std::unique_ptr<Connection> c) {
  std::lock_guard lock(mutex_);
  idle_.push_back(std::move(c));
}

}  // namespace scole::db
