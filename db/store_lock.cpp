#include "db/store_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

namespace scole::db {

namespace {

// The pid the holder wrote, or "unknown" (it may not have written it yet).
std::string holder_pid(int fd) {
  char buf[32] = {};
  const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
  std::string pid;
  for (ssize_t i = 0; i < n && buf[i] >= '0' && buf[i] <= '9'; ++i) pid += buf[i];
  return pid.empty() ? "unknown" : pid;
}

}  // namespace

namespace {
std::string canonical_or_same(const std::string& path) {
  std::error_code ec;
  const auto c = std::filesystem::weakly_canonical(path, ec);
  return ec ? path : c.string();
}
}  // namespace

StoreLock::StoreLock(const std::string& db_path) : lock_path_(canonical_or_same(db_path) + ".lock") {
  // O_CLOEXEC: a program exec'd by this one must not inherit the lock. An empty new file is a
  // valid empty database for SQLite.
  db_fd_ = ::open(db_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (db_fd_ < 0) throw DbError(0, "cannot open the database " + db_path + ": " + std::strerror(errno));
  fd_ = ::open(lock_path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (::flock(db_fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    const std::string pid = fd_ >= 0 ? holder_pid(fd_) : "unknown";
    if (fd_ >= 0) ::close(fd_);
    ::close(db_fd_);
    fd_ = db_fd_ = -1;
    if (err == EWOULDBLOCK)
      throw DatabaseInUse(0, "database " + db_path + " is in use by another scole process (pid " + pid + ")");
    throw DbError(0, "cannot lock " + db_path + ": " + std::strerror(err));
  }
  if (fd_ < 0) return;  // locked; only the pid note is missing
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
    // The lock holds without the pid; a refused second process then says "pid unknown".
  }
}

StoreLock::~StoreLock() {
  if (fd_ >= 0) ::close(fd_);
  if (db_fd_ >= 0) ::close(db_fd_);  // releases the flock
}

}  // namespace scole::db
