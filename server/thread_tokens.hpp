#pragma once
// The server's share of the machine's cores for its jobs' parallel loops (engine/common/
// thread_budget.hpp): a pipe holding cores - 1 tokens, used by the jobs it runs on its own threads
// and handed to its job processes (job_process.cpp puts the ends on fds 4 and 5 of the child).
#include <mutex>

namespace scole::server {

class ThreadTokens {
 public:
  // `tokens`: the extra threads all jobs together may run; -1 = cores - 1. With `in_process`
  // (the thread runner) this pool becomes the process's budget too, unless another pool already
  // is (a test's second server). Throws std::runtime_error if the pipe cannot be made.
  explicit ThreadTokens(int tokens = -1, bool in_process = false);
  ~ThreadTokens();  // the process's loops go back to no pool if this one was theirs
  ThreadTokens(const ThreadTokens&) = delete;
  ThreadTokens& operator=(const ThreadTokens&) = delete;

  int read_fd() const { return read_fd_; }
  int write_fd() const { return write_fd_; }
  int tokens() const { return tokens_; }
  int free_tokens() const;  // in the pipe now

  // Puts back the tokens that are missing, for a moment when no job runs (nothing holds any):
  // a job process killed inside a loop never gave its tokens back. Also takes out any beyond
  // the pool's size (a give_back_lost that guessed too many).
  void refill();
  // Puts back `n` tokens a killed job process held (its threads beyond the first), at once
  // rather than at the next idle moment, never filling the pipe beyond the pool's size.
  void give_back_lost(int n);

 private:
  int tokens_ = 0;
  int read_fd_ = -1, write_fd_ = -1;
  std::mutex refill_mutex_;
};

}  // namespace scole::server
