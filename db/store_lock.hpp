#pragma once
// One process per database file. Two servers on one file would both run the same jobs (each
// one's start-up recovery re-queues the other's running jobs), so a JobStore holds an
// exclusive flock on "<db>.lock" for its whole lifetime, with the holder's pid written in it.
// flock conflicts between two open file descriptions even in one process; the kernel releases
// it when the process dies, kill -9 included. The file itself stays (removing it would race).
#include <string>

#include "db/sqlite.hpp"

namespace scole::db {

// Another process (or another store in this one) has the database open.
struct DatabaseInUse : DbError {
  using DbError::DbError;
};

class StoreLock {
 public:
  // Throws DatabaseInUse naming the file and the holder's pid, or DbError if the lock file
  // cannot be created.
  explicit StoreLock(const std::string& db_path);
  ~StoreLock();
  StoreLock(const StoreLock&) = delete;
  StoreLock& operator=(const StoreLock&) = delete;

  const std::string& lock_path() const { return lock_path_; }

 private:
  std::string lock_path_;
  int fd_ = -1;
};

}  // namespace scole::db
