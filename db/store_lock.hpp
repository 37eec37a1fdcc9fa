#pragma once
// One process per database file. Two servers on one file would both run the same jobs (each
// one's start-up recovery re-queues the other's running jobs), so a JobStore holds an
// exclusive flock on the database file itself for its whole lifetime: the lock belongs to the
// file (inode), so a symlink or a hard link to it cannot start a second server. (flock and
// SQLite's fcntl locks are independent on Linux; this descriptor stays open as long as the store,
// so closing it never drops SQLite's locks while connections exist.) The holder's pid is
// written in "<canonical db path>.lock" for the refusal message.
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
  int db_fd_ = -1;  // the flock is on this one
  int fd_ = -1;     // the pid note
};

}  // namespace scole::db
