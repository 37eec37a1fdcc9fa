#pragma once
// Thin RAII layer over the SQLite C API: every connection gets WAL, busy_timeout and
// synchronous=NORMAL on open; statements are always finalized; write transactions
// start with BEGIN IMMEDIATE (a deferred one that upgrades gets SQLITE_BUSY at once).
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

struct sqlite3;
struct sqlite3_stmt;

namespace scole::db {

struct DbError : std::runtime_error {
  int sqlite_code;
  DbError(int code, const std::string& message) : std::runtime_error(message), sqlite_code(code) {}
  // SQLite refused this write's own data (too big, a constraint, a wrong type): trying the same
  // write again fails the same way, unlike a full disk or a busy file.
  bool refuses_the_data() const;
};

class Statement {
 public:
  Statement(sqlite3* db, std::string_view sql);
  // A statement of a connection's cache: on destruction it is reset and its bindings cleared
  // (kept compiled for the next prepare of the same text) and `*in_use` cleared.
  Statement(sqlite3* db, sqlite3_stmt* cached, bool* in_use);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  Statement(Statement&& o) noexcept;

  // Parameters are 1-based, as in SQLite.
  Statement& bind(int index, std::int64_t value);
  Statement& bind(int index, int value) { return bind(index, static_cast<std::int64_t>(value)); }
  Statement& bind(int index, double value);
  Statement& bind(int index, std::string_view value);
  Statement& bind(int index, const char* value) { return bind(index, std::string_view(value)); }
  Statement& bind(int index, const std::string& value) { return bind(index, std::string_view(value)); }
  Statement& bind(int index, const std::optional<std::string>& value);
  Statement& bind_blob(int index, std::string_view bytes);
  Statement& bind_null(int index);

  // Steps once: true while a row is available, false when done. Throws DbError.
  bool step();
  // Runs a statement that returns no rows; returns sqlite3_changes().
  int exec();
  void reset();

  bool is_null(int col) const;
  std::int64_t column_int(int col) const;
  double column_double(int col) const;
  std::string column_text(int col) const;
  std::optional<std::string> column_optional_text(int col) const;
  std::optional<std::string> column_optional_blob(int col) const;

 private:
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
  bool* in_use_ = nullptr;  // set for a cached statement: returned to the cache, not finalized
};

class Connection {
 public:
  // Opens (creating if needed) with SQLITE_OPEN_NOMUTEX: use from one thread at a time.
  explicit Connection(const std::string& path, int busy_timeout_ms = 10000);
  ~Connection();
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  // Compiled once per connection and text, then reused (SQLite's parser and planner were the
  // largest cost of a small read: GET /api/health spent 40 % of its CPU in SQLite, much of it
  // compiling the same few statements). A text already in use on this connection (a nested
  // prepare of the same query) gets a fresh, uncached statement.
  Statement prepare(std::string_view sql);
  // Statements compiled and kept by prepare (tests).
  std::size_t cached_statements() const { return cache_.size(); }
  static constexpr std::size_t kMaxCachedStatements = 128;
  // Runs one or more SQL statements without parameters (schema, pragmas).
  void exec_script(const std::string& sql);
  std::int64_t changes() const;
  sqlite3* handle() const { return db_; }
  // 0: SQLite's default. Applied only when it differs from this connection's current setting.
  void set_max_page_count(std::int64_t pages);
  // SQLITE_LIMIT_LENGTH, the largest string or blob (0: SQLite's default, 1e9 bytes).
  void set_max_value_bytes(int bytes);

 private:
  struct CachedStatement {
    sqlite3_stmt* stmt = nullptr;
    bool in_use = false;
  };
  sqlite3* db_ = nullptr;
  // Node-based: an element's address (its in_use flag) stays valid while others are added.
  std::unordered_map<std::string, CachedStatement> cache_;
  std::int64_t max_page_count_ = 0;
  int max_value_bytes_ = 0;
};

// BEGIN IMMEDIATE ... COMMIT, rolled back on destruction unless committed.
class Transaction {
 public:
  explicit Transaction(Connection& c);
  ~Transaction();
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void commit();

 private:
  Connection& c_;
  bool done_ = false;
};

// A pool of connections to one file: a thread takes one, uses it alone, gives it back.
class ConnectionPool {
 public:
  explicit ConnectionPool(std::string path) : path_(std::move(path)) {}
  class Lease {
   public:
    Lease(ConnectionPool& pool, std::unique_ptr<Connection> c) : pool_(&pool), c_(std::move(c)) {}
    ~Lease() { if (c_) pool_->give_back(std::move(c_)); }
    Lease(Lease&&) = default;
    Connection& operator*() { return *c_; }
    Connection* operator->() { return c_.get(); }
   private:
    ConnectionPool* pool_;
    std::unique_ptr<Connection> c_;
  };
  Lease acquire();
  const std::string& path() const { return path_; }
  // PRAGMA max_page_count for every connection, idle or new (0: SQLite's default). Tests use
  // it to make writes fail with SQLITE_FULL.
  void set_max_page_count(std::int64_t pages);
  // SQLITE_LIMIT_LENGTH for every connection, idle or new (0: SQLite's default). Tests use it
  // to make a result's write fail with SQLITE_TOOBIG.
  void set_max_value_bytes(int bytes);

 private:
  void give_back(std::unique_ptr<Connection> c);
  std::string path_;
  std::mutex mutex_;
  std::vector<std::unique_ptr<Connection>> idle_;
  std::int64_t max_page_count_ = 0;
  int max_value_bytes_ = 0;
};

}  // namespace scole::db
