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

int take(int wanted) {
  const int fd = pool_read.load();
  if (wanted <= 0) return 0;
  if (fd < 0) return wanted;
  std::vector<char> tokens(static_cast<std::size_t>(wanted));
  for (;;) {
    const ssize_t n = ::read(fd, tokens.data(), tokens.size());
    if (n >= 0) return static_cast<int>(n);
    if (errno != EINTR) return 0;  // EAGAIN: none free
  }
}

void give_back(int tokens) {
  const int fd = pool_write.load();
  if (fd < 0 || tokens <= 0) return;
  const std::vector<char> bytes(static_cast<std::size_t>(tokens), '+');
  std::size_t off = 0;
  while (off < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + off, bytes.size() - off);
    if (n > 0) off += static_cast<std::size_t>(n);
    else if (n < 0 && errno == EINTR) continue;
    else return;  // the pool is gone (a server that exited): nothing to give back to
  }
}

}  // namespace scole::thread_budget
