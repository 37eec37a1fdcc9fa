#include "server/job_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace scole::server::job_process {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

constexpr std::size_t kHeaderBytes = 9;
constexpr std::size_t kMaxSmallFrame = 1u << 20;  // progress and error messages
constexpr auto kPollInterval = std::chrono::milliseconds(20);
constexpr auto kMinProgressInterval = std::chrono::milliseconds(5);
// A child that closed its pipe but does not exit (it never should) is killed after this.
constexpr auto kExitGrace = std::chrono::seconds(2);

void put_u64(char* out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out[i] = static_cast<char>((v >> (8 * i)) & 0xff);
}
std::uint64_t get_u64(const char* in) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(static_cast<unsigned char>(in[i])) << (8 * i);
  return v;
}

void write_all(int fd, const char* p, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("job protocol: write failed: ") + std::strerror(errno));
    }
    p += w;
    n -= static_cast<std::size_t>(w);
  }
}


struct Fd {
  int fd = -1;
  ~Fd() { reset(); }
  void reset() {
    if (fd >= 0) ::close(fd);
    fd = -1;
  }
};

api::JobFailure crashed(const std::string& message) { return {"crashed", message, ""}; }

// Blocks SIGPIPE on this thread while it writes the child's stdin (a child that died early must
// not kill the server); on exit, drops a SIGPIPE left pending and restores the mask.
struct SigpipeBlock {
  sigset_t pipe_set{}, old{};
  SigpipeBlock() {
    sigemptyset(&pipe_set);
    sigaddset(&pipe_set, SIGPIPE);
    pthread_sigmask(SIG_BLOCK, &pipe_set, &old);
  }
  ~SigpipeBlock() {
    if (sigismember(&old, SIGPIPE)) return;
    const timespec zero{0, 0};
    while (sigtimedwait(&pipe_set, nullptr, &zero) > 0) {
    }
    pthread_sigmask(SIG_SETMASK, &old, nullptr);
  }
};

}  // namespace

// Threads: of /proc/PID/status, 0 when it cannot be read.
int threads_of(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("Threads:", 0) == 0) return std::atoi(line.c_str() + 8);
  return 0;
}

int above_inherited_fds(int fd) {
  if (fd > kThreadTokensWriteFd) return fd;
  const int moved = ::fcntl(fd, F_DUPFD_CLOEXEC, kThreadTokensWriteFd + 1);
  ::close(fd);
  return moved;
}

std::string describe_signal(int sig) {
  const char* abbrev = sigabbrev_np(sig);
  return "signal " + std::to_string(sig) + (abbrev ? " (SIG" + std::string(abbrev) + ")" : std::string());
}

// ---- child side -------------------------------------------------------------------------

void ProtocolWriter::frame(char type, std::string_view head, std::string_view body) {
  char header[kHeaderBytes];
  header[0] = type;
  put_u64(header + 1, head.size() + body.size());
  write_all(fd_, header, sizeof header);
  write_all(fd_, head.data(), head.size());
  write_all(fd_, body.data(), body.size());
}

void ProtocolWriter::progress(double fraction, std::string_view stage) {
  const auto now = Clock::now();
  // The first and the last message always go; in between, the latest few per 5 ms.
  if (last_progress_ != Clock::time_point{} && now - last_progress_ < kMinProgressInterval && fraction < 1.0) return;
  last_progress_ = now;
  std::uint64_t bits = 0;
  static_assert(sizeof bits == sizeof fraction);
  std::memcpy(&bits, &fraction, sizeof bits);
  char f[8];
  put_u64(f, bits);
  frame('P', std::string_view(f, sizeof f), stage.substr(0, 1024));
}

void ProtocolWriter::result(std::string_view json_text) { frame('R', {}, json_text); }

void ProtocolWriter::error(const api::JobFailure& failure) {
  json e = {{"code", failure.code}, {"message", failure.message}, {"field", failure.field}, {"detail", failure.detail}};
  frame('E', {}, e.dump(-1, ' ', false, json::error_handler_t::replace));
}

// ---- parent side ------------------------------------------------------------------------

ChildOutcome run_in_child(const ChildOptions& o, const std::string& spec_text,
                          const std::function<void(double, std::string_view)>& on_progress,
                          const std::function<StopRequest()>& should_stop) {
  ChildOutcome out;
  int in_pipe[2], proto_pipe[2];
  if (::pipe2(in_pipe, O_CLOEXEC) != 0) {
    out.failure = {"internal_error", std::string("cannot create a pipe for the job process: ") + std::strerror(errno), ""};
    return out;
  }
  Fd in_r{above_inherited_fds(in_pipe[0])}, in_w{above_inherited_fds(in_pipe[1])};
  if (::pipe2(proto_pipe, O_CLOEXEC) != 0) {
    out.failure = {"internal_error", std::string("cannot create a pipe for the job process: ") + std::strerror(errno), ""};
    return out;
  }
  Fd proto_r{above_inherited_fds(proto_pipe[0])}, proto_w{above_inherited_fds(proto_pipe[1])};

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, in_r.fd, STDIN_FILENO);
  posix_spawn_file_actions_adddup2(&actions, STDERR_FILENO, STDOUT_FILENO);  // stray prints go to the log
  posix_spawn_file_actions_adddup2(&actions, proto_w.fd, kProtocolFd);
  const bool tokens = o.thread_tokens_read_fd > kThreadTokensWriteFd && o.thread_tokens_write_fd > kThreadTokensWriteFd;
  if (tokens) {
    posix_spawn_file_actions_adddup2(&actions, o.thread_tokens_read_fd, kThreadTokensReadFd);
    posix_spawn_file_actions_adddup2(&actions, o.thread_tokens_write_fd, kThreadTokensWriteFd);
  }
  // Nothing else of the server (sockets of HTTP clients, the listening socket) in the child.
  posix_spawn_file_actions_addclosefrom_np(&actions, kThreadTokensWriteFd + 1);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t no_signals, all_signals;
  sigemptyset(&no_signals);
  sigfillset(&all_signals);
  posix_spawnattr_setsigmask(&attr, &no_signals);      // the server blocks SIGTERM/SIGINT for sigwait
  posix_spawnattr_setsigdefault(&attr, &all_signals);  // and ignores SIGPIPE
  posix_spawnattr_setpgroup(&attr, 0);  // a terminal's Ctrl-C goes to the server, which kills the child
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETPGROUP);

  const std::string memory = std::to_string(o.memory_mb);
  std::vector<char*> argv = {const_cast<char*>(o.executable.c_str()), const_cast<char*>(kSubcommand),
                             const_cast<char*>("--memory-mb"), const_cast<char*>(memory.c_str())};
  if (tokens) argv.push_back(const_cast<char*>(kThreadTokensFlag));
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = ::posix_spawn(&pid, o.executable.c_str(), &actions, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  in_r.reset();
  proto_w.reset();
  if (rc != 0) {
    out.failure = {"internal_error", "cannot start the job process '" + o.executable + "': " + std::strerror(rc), ""};
    return out;
  }
  ::fcntl(in_w.fd, F_SETFL, ::fcntl(in_w.fd, F_GETFL) | O_NONBLOCK);
  ::fcntl(proto_r.fd, F_SETFL, ::fcntl(proto_r.fd, F_GETFL) | O_NONBLOCK);

  SigpipeBlock sigpipe_blocked;
  std::size_t spec_written = 0;
  // Frame being read.
  char header[kHeaderBytes];
  std::size_t header_have = 0;
  std::uint64_t payload_len = 0;
  std::string payload;
  bool final_message = false;
  enum class Kill { none, stop, too_large, malformed } kill_reason = Kill::none;
  std::string malformed_what;

  auto complete_frame = [&](char type) {
    if (type == 'P') {
      if (payload.size() < 8) {
        kill_reason = Kill::malformed;
        malformed_what = "a short progress message";
        return;
      }
      const std::uint64_t bits = get_u64(payload.data());
      double fraction = 0;
      std::memcpy(&fraction, &bits, sizeof fraction);
      if (on_progress) on_progress(fraction, std::string_view(payload).substr(8));
    } else if (type == 'R') {
      out.kind = ChildOutcome::Kind::result;
      out.result = std::move(payload);
      final_message = true;
    } else {  // 'E'
      try {
        const json e = json::parse(payload);
        out.kind = ChildOutcome::Kind::failure;
        out.failure.code = e.at("code").get<std::string>();
        out.failure.message = e.at("message").get<std::string>();
        out.failure.field = e.at("field").is_string() ? e.at("field").get<std::string>() : std::string();
        out.failure.detail = e.value("detail", "");
        final_message = true;
      } catch (const json::exception&) {
        kill_reason = Kill::malformed;
        malformed_what = "an unreadable error message";
      }
    }
  };

  // Feeds bytes read from the pipe into the frame parser; sets kill_reason on a bad frame.
  auto consume = [&](const char* p, std::size_t n) {
    while (n > 0 && kill_reason == Kill::none) {
      if (header_have < kHeaderBytes) {
        const std::size_t take = std::min(n, kHeaderBytes - header_have);
        std::memcpy(header + header_have, p, take);
        header_have += take;
        p += take;
        n -= take;
        if (header_have < kHeaderBytes) return;
        const char type = header[0];
        payload_len = get_u64(header + 1);
        if (final_message || (type != 'P' && type != 'R' && type != 'E')) {
          kill_reason = Kill::malformed;
          malformed_what = final_message ? "data after its result" : "an unknown message type";
          return;
        }
        if (type == 'R' && payload_len > o.max_result_bytes) {
          kill_reason = Kill::too_large;
          return;
        }
        if (type != 'R' && payload_len > kMaxSmallFrame) {
          kill_reason = Kill::malformed;
          malformed_what = "an oversized message";
          return;
        }
        payload.clear();
        payload.reserve(static_cast<std::size_t>(payload_len));
      }
      const std::size_t take = std::min<std::size_t>(n, payload_len - payload.size());
      payload.append(p, take);
      p += take;
      n -= take;
      if (payload.size() == payload_len) {
        complete_frame(header[0]);
        header_have = 0;
      }
    }
  };

  std::vector<char> buf(64 * 1024);
  bool eof = false;
  bool reap_by_kill = false;  // the final message is in, but the child lingers
  Clock::time_point final_at{};
  while (!eof && kill_reason == Kill::none) {
    if (final_message) {
      // Nothing more to wait for: a result in hand is recorded whatever is asked now.
      if (final_at == Clock::time_point{}) final_at = Clock::now();
      if (Clock::now() - final_at > kExitGrace) {
        reap_by_kill = true;
        break;
      }
    } else if (const StopRequest stop = should_stop ? should_stop() : StopRequest::none; stop != StopRequest::none) {
      out.stop = stop;
      kill_reason = Kill::stop;
      break;
    }
    pollfd fds[2] = {{proto_r.fd, POLLIN, 0}, {in_w.fd, POLLOUT, 0}};
    const nfds_t nfds = in_w.fd >= 0 ? 2 : 1;
    const int ready = ::poll(fds, nfds, static_cast<int>(kPollInterval.count()));
    if (ready < 0 && errno != EINTR) break;
    if (nfds == 2 && (fds[1].revents & (POLLOUT | POLLERR | POLLHUP))) {
      const ssize_t w = ::write(in_w.fd, spec_text.data() + spec_written, spec_text.size() - spec_written);
      if (w > 0) spec_written += static_cast<std::size_t>(w);
      if ((w < 0 && errno != EAGAIN && errno != EINTR) || spec_written == spec_text.size()) in_w.reset();
    }
    if (fds[0].revents & (POLLIN | POLLHUP | POLLERR)) {
      for (;;) {
        const ssize_t r = ::read(proto_r.fd, buf.data(), buf.size());
        if (r > 0) {
          consume(buf.data(), static_cast<std::size_t>(r));
          if (kill_reason != Kill::none) break;
          continue;
        }
        if (r == 0) eof = true;
        else if (errno == EINTR) continue;
        else if (errno != EAGAIN) eof = true;
        break;
      }
    }
  }
  in_w.reset();
  proto_r.reset();

  const auto kill_and_reap = [&](int& st) {
    out.threads_when_killed = threads_of(pid);
    ::kill(pid, SIGKILL);
    while (::waitpid(pid, &st, 0) < 0 && errno == EINTR) {
    }
  };
  int status = 0;
  if (kill_reason != Kill::none || reap_by_kill) {
    kill_and_reap(status);
  } else {
    // The pipe is closed: the child is exiting. Reap it; until the final message is in, a stop
    // request still kills it.
    const auto give_up = Clock::now() + kExitGrace;
    auto nap = std::chrono::microseconds(100);
    for (;;) {
      const pid_t w = ::waitpid(pid, &status, WNOHANG);
      if (w == pid || (w < 0 && errno != EINTR)) break;
      const StopRequest stop = final_message || !should_stop ? StopRequest::none : should_stop();
      if (stop != StopRequest::none) {
        out.stop = stop;
        kill_reason = Kill::stop;
        kill_and_reap(status);
        break;
      }
      if (Clock::now() > give_up) {
        if (!final_message) {
          kill_reason = Kill::malformed;
          malformed_what = "nothing more, but did not exit";
        }
        reap_by_kill = true;
        kill_and_reap(status);
        break;
      }
      std::this_thread::sleep_for(nap);
      nap = std::min<std::chrono::microseconds>(nap * 2, std::chrono::milliseconds(10));
    }
  }
  if (reap_by_kill && final_message && kill_reason == Kill::none) return out;  // killed by us after its message

  switch (kill_reason) {
    case Kill::stop:
      out.kind = ChildOutcome::Kind::stopped;
      return out;
    case Kill::too_large:
      out.kind = ChildOutcome::Kind::failure;
      out.failure = {"result_too_large",
                     "the result has " + std::to_string(payload_len) + " bytes, above the limit of " +
                         std::to_string(o.max_result_bytes),
                     ""};
      return out;
    case Kill::malformed:
      out.kind = ChildOutcome::Kind::failure;
      out.failure = crashed("the job's process sent " + malformed_what + " and was killed");
      return out;
    case Kill::none:
      break;
  }
  if (WIFSIGNALED(status)) {
    out.kind = ChildOutcome::Kind::failure;
    out.failure = crashed("the job's process died with " + describe_signal(WTERMSIG(status)));
    return out;
  }
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (!final_message || code != 0) {
    out.kind = ChildOutcome::Kind::failure;
    out.failure = crashed("the job's process exited with status " + std::to_string(code) +
                          (final_message ? "" : " without a result"));
  }
  return out;
}

}  // namespace scole::server::job_process
