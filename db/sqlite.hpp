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
};

class Connection {
 public:
  // Opens (creating if needed) with SQLITE_OPEN_NOMUTEX: use from one thread at a time.
  explicit Connection(const std::string& path, int busy_timeout_ms = 10000);
  ~Connection();
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  Statement prepare(std::string_view sql) { return Statement(db_, sql); }
  // Runs one or more SQL statements without parameters (schema, pragmas).
  void exec_script(const std::string& sql);
  std::int64_t changes() const;
  sqlite3* handle() const { return db_; }
  // 0: SQLite's default. Applied only when it differs from this connection's current setting.
  void set_max_page_count(std::int64_t pages);
  // SQLITE_LIMIT_LENGTH, the largest string or blob (0: SQLite's default, 1e9 bytes).
  void set_max_value_bytes(int bytes);

 private:
  sqlite3* db_ = nullptr;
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
