#pragma once
// A job in its own process. The worker thread spawns `scole job-runner` (posix_spawn: the
// server is multithreaded), writes the normalized spec on the child's stdin and reads framed
// messages on a dedicated pipe, the child's fd 3: progress, then the result or an error. The
// child's stdout goes to the server's stderr, so a stray print never corrupts the protocol.
//
// Frame: 1 byte type, 8 bytes payload length (little endian), the payload.
//   'P' progress: the fraction (8-byte IEEE double, little endian) + the stage text
//   'R' result:   the result JSON text
//   'E' error:    {"code","message","field","detail"} (api::job_failure_of of the job's exception;
//                 the detail goes to the server's log only)
#include <chrono>
#include <cstddef>
#include <functional>
#include <string>
#include <string_view>

#include "api/job_failure.hpp"

namespace scole::server::job_process {

inline constexpr int kProtocolFd = 3;
// The server's thread-token pipe (server/thread_tokens.hpp), when it gives one: the child's
// parallel loops share the machine's cores with the other jobs through it.
inline constexpr int kThreadTokensReadFd = 4, kThreadTokensWriteFd = 5;
inline constexpr const char* kThreadTokensFlag = "--thread-tokens";
inline constexpr const char* kSubcommand = "job-runner";

// `fd` moved above the fds a child receives (0-5), so that the dup2 file actions of a spawn
// never see fd == newfd. Keeps O_CLOEXEC; closes `fd` when it moves it.
int above_inherited_fds(int fd);

// ---- child side (scole job-runner) ----------------------------------------------------

class ProtocolWriter {
 public:
  explicit ProtocolWriter(int fd) : fd_(fd) {}
  // At most one message per few milliseconds: the parent only shows the latest.
  void progress(double fraction, std::string_view stage);
  void result(std::string_view json_text);
  void error(const api::JobFailure& failure);

 private:
  void frame(char type, std::string_view head, std::string_view body);
  int fd_;
  std::chrono::steady_clock::time_point last_progress_{};
};

// ---- parent side (the worker thread) ---------------------------------------------------

enum class StopRequest { none, cancel, timeout, shutdown };

struct ChildOptions {
  std::string executable;            // the `scole` binary
  std::size_t memory_mb = 0;         // RLIMIT_AS of the child; 0 = none
  std::size_t max_result_bytes = 0;  // a longer result kills the child (result_too_large)
  int thread_tokens_read_fd = -1, thread_tokens_write_fd = -1;  // the pool, or -1: none
};

struct ChildOutcome {
  enum class Kind {
    result,   // `result` holds the result JSON text
    failure,  // `failure`: the job's error, or crashed / out_of_memory / result_too_large /
              // internal_error (could not start) as seen from here
    stopped,  // killed on request: `stop` says why
  } kind = Kind::failure;
  std::string result;
  api::JobFailure failure;
  StopRequest stop = StopRequest::none;
  // The child's threads just before it was killed (/proc/PID/status), 0 when it was not: each
  // beyond the first ran a parallel loop on a thread token it will never give back.
  int threads_when_killed = 0;
};

// Runs `spec_text` in a child process and blocks until it has ended (and been reaped).
// `on_progress` gets every progress message. `should_stop` is asked every few tens of
// milliseconds, whatever the child does; anything but `none` kills the child (SIGKILL).
ChildOutcome run_in_child(const ChildOptions& options, const std::string& spec_text,
                          const std::function<void(double fraction, std::string_view stage)>& on_progress,
                          const std::function<StopRequest()>& should_stop);

// "signal 11 (SIGSEGV)"
std::string describe_signal(int sig);

}  // namespace scole::server::job_process
