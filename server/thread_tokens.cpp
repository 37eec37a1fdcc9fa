#include "server/thread_tokens.hpp"

#include <fcntl.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>
#include <thread>

#include "engine/common/thread_budget.hpp"
#include "server/job_process.hpp"

namespace scole::server {

ThreadTokens::ThreadTokens(int tokens, bool in_process) {
  tokens_ = tokens >= 0 ? tokens : static_cast<int>(std::max(1u, std::thread::hardware_concurrency())) - 1;
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error(std::string("cannot create the thread-token pipe: ") + std::strerror(errno));
  // Above the fds a job process receives, so that its dup2 file actions never see fd == newfd.
  read_fd_ = job_process::above_inherited_fds(fds[0]);
  write_fd_ = job_process::above_inherited_fds(fds[1]);
  ::fcntl(read_fd_, F_SETFL, ::fcntl(read_fd_, F_GETFL) | O_NONBLOCK);
  refill();
  if (in_process && thread_budget::pipe_in_use() < 0) thread_budget::use_pipe(read_fd_, write_fd_);
}

ThreadTokens::~ThreadTokens() {
  if (thread_budget::pipe_in_use() == read_fd_) thread_budget::use_pipe(-1, -1);
  ::close(read_fd_);
  ::close(write_fd_);
}

int ThreadTokens::free_tokens() const {
  int n = 0;
  return ::ioctl(read_fd_, FIONREAD, &n) == 0 ? n : 0;
}

void ThreadTokens::refill() {
  std::lock_guard lock(refill_mutex_);
  const int missing = tokens_ - free_tokens();
  if (missing > 0) thread_budget::write_tokens(write_fd_, missing);
  else thread_budget::read_tokens(read_fd_, -missing);  // beyond the pool's size: taken out
}

void ThreadTokens::give_back_lost(int n) {
  std::lock_guard lock(refill_mutex_);
  thread_budget::write_tokens(write_fd_, std::min(n, tokens_ - free_tokens()));
}

}  // namespace scole::server
