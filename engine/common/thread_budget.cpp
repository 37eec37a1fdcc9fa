#include "engine/common/thread_budget.hpp"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <vector>

namespace scole::thread_budget {

namespace {
std::atomic<int> pool_read{-1}, pool_write{-1};
}

void use_pipe(int read_fd, int write_fd) {
  pool_read = -1;  // no loop reads the old pipe while the pair changes
  pool_write = write_fd;
  pool_read = read_fd;
}

int pipe_in_use() { return pool_read.load(); }

int read_tokens(int read_fd, int n) {
  if (read_fd < 0 || n <= 0) return 0;
  std::vector<char> tokens(static_cast<std::size_t>(n));
  for (;;) {
    const ssize_t got = ::read(read_fd, tokens.data(), tokens.size());
    if (got >= 0) return static_cast<int>(got);
    if (errno != EINTR) return 0;  // EAGAIN: none free
  }
}

void write_tokens(int write_fd, int n) {
  if (write_fd < 0 || n <= 0) return;
  const std::vector<char> bytes(static_cast<std::size_t>(n), '+');
  std::size_t off = 0;
  while (off < bytes.size()) {
    const ssize_t w = ::write(write_fd, bytes.data() + off, bytes.size() - off);
    if (w > 0) off += static_cast<std::size_t>(w);
    else if (w < 0 && errno == EINTR) continue;
    else return;  // the pool is gone (a server that exited): nothing to give back to
  }
}

int take(int wanted) {
  const int fd = pool_read.load();
  if (wanted <= 0) return 0;
  return fd < 0 ? wanted : read_tokens(fd, wanted);
}

void give_back(int tokens) { write_tokens(pool_write.load(), tokens); }

}  // namespace scole::thread_budget
