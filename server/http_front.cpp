#include "server/http_front.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <spdlog/spdlog.h>
#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string_view>

#include "api/errors.hpp"

namespace scole::server {

using Clock = std::chrono::steady_clock;

constexpr std::uint32_t kReadEvents = EPOLLIN | EPOLLRDHUP;

namespace {

Clock::duration seconds(double s) { return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s)); }

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i]))) return false;
  return true;
}

bool is_token(std::string_view s) {
  static constexpr std::string_view kExtra = "!#$%&'*+-.^_`|~";
  for (char c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && kExtra.find(c) == std::string_view::npos) return false;
  return !s.empty();
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

const char* reason_phrase(int status) {
  switch (status) {
    case 400: return "Bad Request";
    case 408: return "Request Timeout";
    case 411: return "Length Required";
    case 413: return "Payload Too Large";
    case 415: return "Unsupported Media Type";
    case 417: return "Expectation Failed";
    case 431: return "Request Header Fields Too Large";
    case 500: return "Internal Server Error";
    case 503: return "Service Unavailable";
    default: return "Error";
  }
}

// A whole response for errors the front answers itself (before any handler), always closing.
std::string error_response(int status, const std::string& code, const std::string& message) {
  const std::string body =
      api::error_body(code, message).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string r = "HTTP/1.1 " + std::to_string(status) + " " + reason_phrase(status) + "\r\n";
  r += "Content-Type: application/json\r\nContent-Length: " + std::to_string(body.size()) + "\r\n";
  r += "Connection: close\r\n\r\n";
  r += body;
  return r;
}

// A connection's output: its head (or whole response) and the shared body after it.
std::size_t output_size(const std::string& out, std::size_t body_length) { return out.size() + body_length; }

void set_nonblocking(int fd) { ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL, 0) | O_NONBLOCK); }

std::pair<std::string, int> address_of(const sockaddr_storage& ss) {
  char buf[INET6_ADDRSTRLEN] = {0};
  int port = 0;
  if (ss.ss_family == AF_INET) {
    const auto* a = reinterpret_cast<const sockaddr_in*>(&ss);
    ::inet_ntop(AF_INET, &a->sin_addr, buf, sizeof buf);
    port = ntohs(a->sin_port);
  } else if (ss.ss_family == AF_INET6) {
    const auto* a = reinterpret_cast<const sockaddr_in6*>(&ss);
    ::inet_ntop(AF_INET6, &a->sin6_addr, buf, sizeof buf);
    port = ntohs(a->sin6_port);
  }
  return {buf, port};
}

// httplib's request processing reads the request from, and writes the response into, memory.
class MemoryStream final : public httplib::Stream {
 public:
  MemoryStream(const std::string& in, std::string& out, int fd, const std::string& remote_ip, int remote_port,
               const std::string& local_ip, int local_port)
      : in_(in), out_(out), fd_(fd), remote_ip_(remote_ip), remote_port_(remote_port), local_ip_(local_ip),
        local_port_(local_port) {}
  bool is_readable() const override { return pos_ < in_.size(); }
  bool is_writable() const override { return true; }
  ssize_t read(char* ptr, size_t size) override {
    const size_t n = std::min(size, in_.size() - pos_);
    std::memcpy(ptr, in_.data() + pos_, n);
    pos_ += n;
    return static_cast<ssize_t>(n);
  }
  ssize_t write(const char* ptr, size_t size) override {
    out_.append(ptr, size);
    return static_cast<ssize_t>(size);
  }
  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    ip = remote_ip_;
    port = remote_port_;
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    ip = local_ip_;
    port = local_port_;
  }
  socket_t socket() const override { return fd_; }

 private:
  const std::string& in_;
  size_t pos_ = 0;
  std::string& out_;
  int fd_;
  const std::string& remote_ip_;
  int remote_port_;
  const std::string& local_ip_;
  int local_port_;
};

// What the front needs to know of a request's head before any handler sees it.
struct RequestHead {
  std::size_t header_end = 0;           // offset just past the blank line
  std::optional<std::size_t> content_length;
  bool chunked_or_other_transfer_encoding = false;
  bool compressed_body = false;
  bool expect_continue = false;
  bool unsupported_expectation = false;
  bool bad = false;
  std::string bad_reason;
  std::string rewritten;                // request line + headers as handed to httplib, blank line included
};

// Parses the head in `in` (which holds at least up to header_end). Rewrites it for httplib:
// Accept-Encoding is renamed (handlers compress, httplib never does), Expect is answered here,
// a multi-range Range is dropped (the whole entity is sent instead of building every part).
// uri-host [":" port] (RFC 9110 7.2): a reg-name, IPv4 or [IPv6] without spaces, "@" or "/",
// then digits for the port. Empty is allowed (a target without authority).
bool valid_host(std::string_view v) {
  std::size_t port_at = std::string_view::npos;
  if (!v.empty() && v.front() == '[') {
    const auto close = v.find(']');
    if (close == std::string_view::npos) return false;
    if (close + 1 < v.size()) {
      if (v[close + 1] != ':') return false;
      port_at = close + 2;
    }
  } else {
    const auto colon = v.find(':');
    if (colon != std::string_view::npos) port_at = colon + 1;
    for (std::size_t i = 0; i < std::min(colon, v.size()); ++i) {
      const unsigned char ch = static_cast<unsigned char>(v[i]);
      if (ch <= ' ' || ch == '@' || ch == '/' || ch == '\\' || ch == '[' || ch == ']' || ch >= 0x7f) return false;
    }
  }
  if (port_at != std::string_view::npos)
    for (std::size_t i = port_at; i < v.size(); ++i)
      if (v[i] < '0' || v[i] > '9') return false;
  return true;
}

bool has_bare_lf(std::string_view text) {
  for (std::size_t at = text.find('\n'); at != std::string_view::npos; at = text.find('\n', at + 1))
    if (at == 0 || text[at - 1] != '\r') return true;
  return false;
}

RequestHead parse_head(const std::string& in, std::size_t header_end, const std::function<bool(std::string_view)>& range_policy) {
  RequestHead h;
  h.header_end = header_end;
  std::string_view head(in.data(), header_end - 4);  // without the final CRLFCRLF
  const auto eol = head.find("\r\n");
  const std::string_view request_line = head.substr(0, eol);
  const auto sp1 = request_line.find(' ');
  const auto sp2 = sp1 == std::string_view::npos ? sp1 : request_line.find(' ', sp1 + 1);
  if (sp1 == std::string_view::npos || sp2 == std::string_view::npos || sp1 == 0 || sp2 == sp1 + 1 ||
      request_line.find('\0') != std::string_view::npos ||
      request_line.substr(sp2 + 1).rfind("HTTP/1.", 0) != 0) {
    h.bad = true;
    h.bad_reason = "malformed request line";
    return h;
  }
  const std::string_view target = request_line.substr(sp1 + 1, sp2 - sp1 - 1);
  const bool http11 = request_line.substr(sp2 + 1) != "HTTP/1.0";
  int hosts = 0;
  bool range_checked = false, range_kept = true;  // the policy is asked only when a Range comes
  h.rewritten.reserve(header_end + 64);
  h.rewritten.append(request_line);
  h.rewritten += "\r\n";
  std::string_view rest = eol == std::string_view::npos ? std::string_view() : head.substr(eol + 2);
  while (!rest.empty()) {
    const auto e = rest.find("\r\n");
    const std::string_view line = rest.substr(0, e);
    rest = e == std::string_view::npos ? std::string_view() : rest.substr(e + 2);
    const auto colon = line.find(':');
    // RFC 9112 5.1/5.2: a field name is a token right before the colon (no whitespace, which a
    // lenient proxy might read differently: request smuggling), no obsolete line folding, and
    // no NUL or bare CR in a value.
    if (colon == std::string_view::npos || colon == 0 || !is_token(line.substr(0, colon)) ||
        line.find('\0') != std::string_view::npos || line.find('\r') != std::string_view::npos) {
      h.bad = true;
      h.bad_reason = "malformed header line";
      return h;
    }
    const std::string_view name = line.substr(0, colon);
    const std::string_view value = trim(line.substr(colon + 1));
    if (iequals(name, "Host")) {
      // RFC 9112 3.2: one Host line, uri-host [":" port]; the policy checks which hosts.
      if (++hosts > 1 || !valid_host(value)) {
        h.bad = true;
        h.bad_reason = hosts > 1 ? "more than one Host header" : "invalid Host header";
        return h;
      }
    } else if (iequals(name, "Content-Length")) {
      std::size_t n = 0;
      auto [p, ec] = std::from_chars(value.data(), value.data() + value.size(), n);
      if (value.empty() || ec != std::errc() || p != value.data() + value.size() ||
          (h.content_length && *h.content_length != n)) {
        h.bad = true;
        h.bad_reason = "invalid Content-Length";
        return h;
      }
      h.content_length = n;
    } else if (iequals(name, "Transfer-Encoding")) {
      h.chunked_or_other_transfer_encoding = true;
    } else if (iequals(name, "Content-Encoding")) {
      if (!iequals(value, "identity")) h.compressed_body = true;
      continue;
    } else if (iequals(name, "Expect")) {
      if (iequals(value, "100-continue")) h.expect_continue = true;
      else h.unsupported_expectation = true;
      continue;
    } else if (iequals(name, "Accept-Encoding")) {
      h.rewritten += kAcceptEncodingHeader;
      h.rewritten += ": ";
      h.rewritten.append(value);
      h.rewritten += "\r\n";
      continue;
    } else if (iequals(name, kAcceptEncodingHeader)) {
      continue;  // only the front sets it
    } else if (iequals(name, "Range")) {
      if (value.find(',') != std::string_view::npos) continue;  // several ranges: answered whole (RFC 9110 lets a server ignore Range)
      if (!range_checked) {
        range_kept = !range_policy || range_policy(target);
        range_checked = true;
      }
      if (!range_kept) continue;  // a target without byte ranges: answered whole
    }
    h.rewritten.append(line);
    h.rewritten += "\r\n";
  }
  if (http11 && hosts == 0) {  // RFC 9112 3.2: a server MUST answer 400
    h.bad = true;
    h.bad_reason = "an HTTP/1.1 request needs a Host header";
    return h;
  }
  h.rewritten += "\r\n";
  return h;
}

}  // namespace

struct HttpFront::Connection {
  enum class State { Reading, Handling, Writing, Draining };
  int fd = -1;
  std::uint64_t seq = 0;  // accept order: the oldest waiting connection is evicted first
  std::string client;     // remote address
  int remote_port = 0;
  std::string local_ip;
  int local_port = 0;
  State state = State::Reading;
  bool registered = false;
  std::uint32_t events = 0;
  bool idle = true;  // no byte of the next request yet (keep-alive timeout applies)
  Clock::time_point deadline;
  std::string in;
  bool continue_sent = false;
  int requests = 0;
  // Handed to a handler thread:
  std::string request;
  bool last = false;
  // Written back: `out`, then (a prebuilt response) body_length bytes of the shared `body`.
  std::string out;
  std::shared_ptr<const std::string> body;
  std::size_t body_offset = 0;
  std::size_t body_length = 0;
  std::size_t out_pos = 0;  // of out.size() + body_length
  bool advancing = false;   // advance() is running for this connection (no recursion)
  bool rearmed = false;     // the handler registered the socket for reading again (under done_mutex_)
  bool pipelined = false;   // at dispatch, c->in held more (the loop must take it up at once)
  std::size_t counted_output = 0;  // bytes of `out` counted in pending_output_bytes_
  bool close_after_write = false;
  // The handler thread sends the response itself as far as the socket takes it (one wake-up of
  // the loop less before the client sees its answer); the loop may close the descriptor
  // meanwhile (shutdown, a hang-up), so both do so under this lock, and the handler never sends
  // on a closed (possibly reused) number.
  std::mutex fd_mutex;
  bool fd_closed = false;
};

HttpFront::HttpFront(Router& app, HttpFrontOptions options) : app_(app), options_(std::move(options)) {}

HttpFront::~HttpFront() {
  stop();
  if (listen_fd_ >= 0) ::close(listen_fd_);
  if (epoll_fd_ >= 0) ::close(epoll_fd_);
  if (wake_fd_ >= 0) ::close(wake_fd_);
}

int HttpFront::bind() {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
  addrinfo* res = nullptr;
  const std::string port = std::to_string(options_.port);
  const int gai = ::getaddrinfo(options_.host.c_str(), port.c_str(), &hints, &res);
  if (gai != 0) throw std::runtime_error("cannot resolve '" + options_.host + "': " + gai_strerror(gai));
  std::string last_error = "no address";
  for (addrinfo* ai = res; ai; ai = ai->ai_next) {
    const int fd = ::socket(ai->ai_family, ai->ai_socktype | SOCK_CLOEXEC, ai->ai_protocol);
    if (fd < 0) continue;
    // SO_REUSEADDR only (not SO_REUSEPORT, which would let a second server share the port).
    int yes = 1;
    ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    if (::bind(fd, ai->ai_addr, ai->ai_addrlen) == 0 && ::listen(fd, 1024) == 0) {
      listen_fd_ = fd;
      break;
    }
    last_error = std::strerror(errno);
    ::close(fd);
  }
  ::freeaddrinfo(res);
  if (listen_fd_ < 0) throw std::runtime_error("cannot listen on " + options_.host + ":" + port + ": " + last_error);
  set_nonblocking(listen_fd_);
  sockaddr_storage ss{};
  socklen_t len = sizeof ss;
  ::getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&ss), &len);
  const int bound_port = address_of(ss).second;

  epoll_fd_ = ::epoll_create1(EPOLL_CLOEXEC);
  wake_fd_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (epoll_fd_ < 0 || wake_fd_ < 0) throw std::runtime_error(std::string("epoll/eventfd: ") + std::strerror(errno));
  epoll_event ev{};
  ev.events = EPOLLIN;
  ev.data.fd = listen_fd_;
  ::epoll_ctl(epoll_fd_, EPOLL_CTL_ADD, listen_fd_, &ev);
  ev.data.fd = wake_fd_;
  ::epoll_ctl(epoll_fd_, EPOLL_CTL_ADD, wake_fd_, &ev);

  for (int i = 0; i < std::max(1, options_.handler_threads); ++i) handlers_.emplace_back([this] { handler_loop(); });
  return bound_port;
}

bool HttpFront::run() {
  if (listen_fd_ < 0 || stopping_) return false;
  running_ = true;
  std::vector<epoll_event> events(256);
  auto next_sweep = Clock::now();
  while (!stopping_) {
    const int n = ::epoll_wait(epoll_fd_, events.data(), static_cast<int>(events.size()), 50);
    if (n < 0 && errno != EINTR) {
      spdlog::error("epoll_wait: {}", std::strerror(errno));
      break;
    }
    for (int i = 0; i < n && !stopping_; ++i) {
      const int fd = events[static_cast<size_t>(i)].data.fd;
      const std::uint32_t ev = events[static_cast<size_t>(i)].events;
      if (fd == listen_fd_) {
        accept_all();
        continue;
      }
      if (fd == wake_fd_) {
        std::uint64_t v;
        while (::read(wake_fd_, &v, sizeof v) > 0) {
        }
        continue;
      }
      auto it = connections_.find(fd);
      if (it == connections_.end()) continue;
      ConnectionPtr c = it->second;  // keep alive while handling this event
      if (ev & (EPOLLIN | EPOLLHUP | EPOLLERR | EPOLLRDHUP)) on_readable(c);
      if ((ev & EPOLLOUT) && connections_.count(fd) && c->state == Connection::State::Writing) on_writable(c);
    }
    drain_completions();
    const auto now = Clock::now();
    if (now >= next_sweep) {
      sweep_deadlines();
      next_sweep = now + std::chrono::milliseconds(50);
    }
  }
  // Shutdown: every connection is closed now, whatever its client is doing.
  std::vector<ConnectionPtr> all;
  for (auto& [fd, c] : connections_) all.push_back(c);
  for (auto& c : all) close_connection(c);
  running_ = false;
  return true;
}

void HttpFront::stop() {
  {
    std::lock_guard lock(stop_mutex_);
    if (stopped_) return;
    stopped_ = true;
  }
  stopping_ = true;
  if (wake_fd_ >= 0) {
    const std::uint64_t one = 1;
    [[maybe_unused]] auto w = ::write(wake_fd_, &one, sizeof one);
  }
  while (running_) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  {
    std::lock_guard lock(work_mutex_);
    work_.clear();
  }
  work_cv_.notify_all();
  for (auto& t : handlers_)
    if (t.joinable()) t.join();
  handlers_.clear();
  std::vector<ConnectionPtr> left;
  for (auto& [fd, c] : connections_) left.push_back(c);
  for (auto& c : left) close_connection(c);
  if (listen_fd_ >= 0) {
    ::close(listen_fd_);
    listen_fd_ = -1;
  }
}

HttpFrontStats HttpFront::stats() const {
  std::lock_guard lock(stats_mutex_);
  return stats_;
}

void HttpFront::watch(const ConnectionPtr& c, std::uint32_t events) {
  if (events == 0) {
    if (c->registered) ::epoll_ctl(epoll_fd_, EPOLL_CTL_DEL, c->fd, nullptr);
    c->registered = false;
    c->events = 0;
    return;
  }
  if (c->registered && c->events == events) return;
  epoll_event ev{};
  ev.events = events;
  ev.data.fd = c->fd;
  ::epoll_ctl(epoll_fd_, c->registered ? EPOLL_CTL_MOD : EPOLL_CTL_ADD, c->fd, &ev);
  c->registered = true;
  c->events = events;
}

void HttpFront::make_room_for(const std::string& client) {
  const bool client_full = per_client_[client] >= options_.max_connections_per_client;
  const bool all_full = connections_.size() >= options_.max_connections;
  if (!client_full && !all_full) return;
  // Close the oldest connection that is still waiting for its request (of this client when the
  // client is at its limit): a flood of slow sockets then cannot lock out a new request.
  ConnectionPtr oldest;
  for (auto& [fd, c] : connections_) {
    if (c->state != Connection::State::Reading && c->state != Connection::State::Draining) continue;
    if (client_full && c->client != client) continue;
    if (!oldest || c->seq < oldest->seq) oldest = c;
  }
  if (oldest) {
    close_connection(oldest);
    std::lock_guard lock(stats_mutex_);
    ++stats_.evicted;
  }
}

void HttpFront::accept_all() {
  for (int round = 0; round < 256 && !stopping_; ++round) {
    sockaddr_storage ss{};
    socklen_t len = sizeof ss;
    const int fd = ::accept4(listen_fd_, reinterpret_cast<sockaddr*>(&ss), &len, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) {
      if (errno == EINTR || errno == ECONNABORTED) continue;
      if (errno == EMFILE || errno == ENFILE) {
        // Out of descriptors: free the oldest waiting connection so the next accept succeeds.
        const std::size_t before = connections_.size();
        make_room_for("");
        if (connections_.size() == before) {
          // Nothing to evict: close the listener's backlog head by accepting into a spare is
          // not possible; leave the rest queued for the next round.
          spdlog::warn("accept: {}", std::strerror(errno));
          return;
        }
        continue;
      }
      return;  // EAGAIN: no more pending connections
    }
    // Responses are written whole; without TCP_NODELAY a keep-alive client's next answer waits
    // for its delayed ACK (40 ms per request).
    // The option is read back (getsockopt) for the count in the stats, so a test sees what the
    // kernel holds for the accepted socket, not what was asked for.
    int yes = 1, got = 0;
    socklen_t got_len = sizeof got;
    const bool nodelay = ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof yes) == 0 &&
                         ::getsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &got, &got_len) == 0 && got != 0;
    auto c = std::make_shared<Connection>();
    c->fd = fd;
    c->seq = next_seq_++;
    std::tie(c->client, c->remote_port) = address_of(ss);
    sockaddr_storage local{};
    socklen_t local_len = sizeof local;
    ::getsockname(fd, reinterpret_cast<sockaddr*>(&local), &local_len);
    std::tie(c->local_ip, c->local_port) = address_of(local);
    make_room_for(c->client);
    if (per_client_[c->client] >= options_.max_connections_per_client || connections_.size() >= options_.max_connections) {
      ::close(fd);  // every connection is busy with a request: refuse
      std::lock_guard lock(stats_mutex_);
      ++stats_.evicted;
      continue;
    }
    c->deadline = Clock::now() + seconds(options_.request_timeout_s);
    c->idle = false;  // a new connection must send its request within request_timeout_s
    connections_[fd] = c;
    ++per_client_[c->client];
    watch(c, kReadEvents);
    std::lock_guard lock(stats_mutex_);
    ++stats_.accepted;
    if (nodelay) ++stats_.nodelay_set;
    stats_.open_connections = connections_.size();
  }
}

void HttpFront::on_readable(const ConnectionPtr& c) {
  if (c->state == Connection::State::Writing) {
    // Only errors arrive here (EPOLLIN is not watched while writing).
    close_connection(c);
    return;
  }
  const std::size_t cap = options_.max_header_bytes + options_.max_body_bytes + 64 * 1024;
  char buf[16384];
  bool peer_closed = false;
  for (;;) {
    const ssize_t n = ::recv(c->fd, buf, sizeof buf, 0);
    if (n > 0) {
      if (c->state == Connection::State::Draining) continue;  // discarded
      c->in.append(buf, static_cast<size_t>(n));
      if (c->idle) {
        c->idle = false;
        c->deadline = Clock::now() + seconds(options_.request_timeout_s);
      }
      if (c->in.size() > cap) break;
      continue;
    }
    if (n == 0) peer_closed = true;
    else if (errno == EINTR) continue;
    else if (errno != EAGAIN && errno != EWOULDBLOCK) peer_closed = true;
    break;
  }
  if (c->state == Connection::State::Draining) {
    if (peer_closed) close_connection(c);
    return;
  }
  if (c->state == Connection::State::Reading) advance(c);
  if (peer_closed && connections_.count(c->fd) && c->state == Connection::State::Reading) close_connection(c);
}

void HttpFront::advance(const ConnectionPtr& c) {
  // A prebuilt response written whole brings the connection back here (on_writable); the loop
  // below then takes its next pipelined request, instead of a recursion as deep as the pipeline.
  if (c->advancing) return;
  c->advancing = true;
  while (c->state == Connection::State::Reading && advance_one(c)) {
  }
  c->advancing = false;
}

bool HttpFront::advance_one(const ConnectionPtr& c) {
  // Blank lines before a request are allowed (RFC 9112, 2.2).
  std::size_t skip = 0;
  while (skip + 1 < c->in.size() && c->in[skip] == '\r' && c->in[skip + 1] == '\n') skip += 2;
  if (skip) c->in.erase(0, skip);
  if (c->in.empty()) return false;
  const auto end = c->in.find("\r\n\r\n");
  // A line ended by a bare LF (RFC 9112 2.2: CRLF; a lenient peer may read it otherwise) is
  // refused at once rather than waited on until the request timeout.
  if (const std::string_view head(c->in.data(), end == std::string::npos ? c->in.size() : end); has_bare_lf(head))
    return answer_error(c, 400, "bad_request", "request lines must end in CRLF, not a bare LF"), false;
  if (end == std::string::npos) {
    if (c->in.size() > options_.max_header_bytes)
      answer_error(c, 431, "headers_too_large",
                   "the request line and headers exceed " + std::to_string(options_.max_header_bytes) + " bytes");
    return false;
  }
  if (end + 4 > options_.max_header_bytes) {
    answer_error(c, 431, "headers_too_large",
                 "the request line and headers exceed " + std::to_string(options_.max_header_bytes) + " bytes");
    return false;
  }
  RequestHead h = parse_head(c->in, end + 4, range_policy_);
  if (h.bad) return answer_error(c, 400, "bad_request", h.bad_reason), false;
  if (h.chunked_or_other_transfer_encoding)
    return answer_error(c, 411, "length_required",
                        "send the request body with a Content-Length (Transfer-Encoding is not accepted)"),
           false;
  if (h.compressed_body)
    return answer_error(c, 415, "unsupported_media_type",
                        "compressed request bodies (Content-Encoding) are not accepted; send plain JSON"),
           false;
  if (h.unsupported_expectation)
    return answer_error(c, 417, "expectation_failed", "only Expect: 100-continue is supported"), false;
  const std::size_t body = h.content_length.value_or(0);
  if (body > options_.max_body_bytes)
    return answer_error(c, 413, "payload_too_large",
                        "the request body is larger than the limit of " + std::to_string(options_.max_body_bytes) +
                            " bytes"),
           false;
  if (c->in.size() < h.header_end + body) {
    if (h.expect_continue && !c->continue_sent) {
      static const char kContinue[] = "HTTP/1.1 100 Continue\r\n\r\n";
      const ssize_t n = ::send(c->fd, kContinue, sizeof kContinue - 1, MSG_NOSIGNAL);
      if (n != static_cast<ssize_t>(sizeof kContinue - 1)) return close_connection(c), false;
      c->continue_sent = true;
    }
    return false;  // the body is still arriving (within the same request deadline)
  }
  const bool last = c->requests + 1 >= options_.keep_alive_max_requests;
  if (body == 0 && prebuilt_ && !last && pending_output_bytes_ <= options_.max_pending_output_bytes &&
      try_prebuilt(c, h.rewritten, h.header_end)) {
    // Answered by the loop; written whole, the connection is reading again (a pipelined next?).
    auto it = connections_.find(c->fd);
    return it != connections_.end() && it->second == c && c->state == Connection::State::Reading;
  }
  std::string request = std::move(h.rewritten);
  request.append(c->in, h.header_end, body);
  c->in.erase(0, h.header_end + body);
  c->continue_sent = false;
  dispatch(c, std::move(request), last);
  return false;
}

bool HttpFront::try_prebuilt(const ConnectionPtr& c, const std::string& head, std::size_t header_end) {
  // Never a connection's last request (advance_one): its Connection: close is httplib's.
  if (head.compare(0, 4, "GET ") != 0) return false;
  // `head` is the request as httplib would get it (parse_head has checked every line).
  PrebuiltRequest r;
  r.head_bytes = header_end;
  std::string_view rest(head);
  const auto eol = rest.find("\r\n");
  const std::string_view line = rest.substr(0, eol);
  const auto sp1 = line.find(' ');
  const auto sp2 = line.find(' ', sp1 + 1);
  r.method = line.substr(0, sp1);
  r.target = line.substr(sp1 + 1, sp2 - sp1 - 1);
  r.version = line.substr(sp2 + 1);
  rest.remove_prefix(eol + 2);
  while (rest.size() > 2) {  // up to the blank line
    const auto e = rest.find("\r\n");
    const std::string_view h = rest.substr(0, e);
    rest.remove_prefix(e + 2);
    const auto colon = h.find(':');
    r.headers.emplace_back(h.substr(0, colon), trim(h.substr(colon + 1)));
  }
  std::optional<PrebuiltResponse> answer;
  try {
    answer = prebuilt_(r);
  } catch (const std::exception& e) {
    spdlog::error("prebuilt response failed: {}", e.what());
    return false;  // the handler answers it
  }
  if (!answer) return false;
  spdlog::debug("{} {} -> {} ({} bytes, prebuilt)", r.method, r.target, answer->status, answer->body_length);
  c->in.erase(0, header_end);
  c->continue_sent = false;
  c->out = std::move(answer->head);
  c->body = std::move(answer->body);
  c->body_offset = answer->body_offset;
  c->body_length = c->body ? answer->body_length : 0;
  c->out_pos = 0;
  c->close_after_write = false;
  ++c->requests;
  {
    std::lock_guard lock(stats_mutex_);
    ++stats_.requests;
    ++stats_.prebuilt;
  }
  start_writing(c);
  return true;
}

void HttpFront::dispatch(const ConnectionPtr& c, std::string request_bytes, bool last) {
  // Responses waiting for slow readers are held in memory: above the budget, new requests are
  // refused (health excepted: it is small and what monitors need) until those drain or time out.
  if (pending_output_bytes_ > options_.max_pending_output_bytes &&
      request_bytes.compare(0, 16, "GET /api/health ") != 0) {
    {
      std::lock_guard lock(stats_mutex_);
      ++stats_.refused_busy;
    }
    c->state = Connection::State::Reading;
    answer_error(c, 503, "busy",
                 "the server holds too many unread responses (" + std::to_string(pending_output_bytes_ >> 20) +
                     " MiB); retry in a few seconds");
    return;
  }
  c->state = Connection::State::Handling;
  c->pipelined = !c->in.empty();
  c->request = std::move(request_bytes);
  c->last = last;
  watch(c, 0);  // nothing to read until the response is out
  {
    std::lock_guard lock(work_mutex_);
    work_.push_back(c);
  }
  work_cv_.notify_one();
}

void HttpFront::handler_loop() {
  for (;;) {
    ConnectionPtr c;
    {
      std::unique_lock lock(work_mutex_);
      work_cv_.wait(lock, [&] { return stopping_ || !work_.empty(); });
      if (stopping_) return;
      c = std::move(work_.front());
      work_.pop_front();
    }
    c->out.clear();
    c->body.reset();
    c->body_length = 0;
    c->out_pos = 0;
    bool closed = false;
    bool ok = false;
    try {
      MemoryStream stream(c->request, c->out, c->fd, c->client, c->remote_port, c->local_ip, c->local_port);
      ok = app_.handle(stream, c->last, closed);
    } catch (const std::exception& e) {
      spdlog::error("request handling failed: {}", e.what());
      c->out = error_response(500, "internal_error", "internal error (see the server log)");
      closed = true;
    }
    if (c->out.empty()) {
      c->out = error_response(400, "bad_request", "the request could not be parsed");
      closed = true;
    }
    c->close_after_write = !ok || closed || c->last;
    c->request.clear();
    c->request.shrink_to_fit();
    const bool sent_whole = send_from_handler(*c);
    {
      std::lock_guard lock(stats_mutex_);
      ++stats_.requests;
    }
    bool rearmed = false;
    {
      // Sent whole on a connection that stays open with no pipelined request waiting: the
      // handler watches for the next request itself, so the loop need not be woken for this
      // completion (it books it at its next wake-up: that request's event, or its 50 ms tick).
      // Under done_mutex_, so the loop sees the completion no later than any event the new
      // registration brings.
      std::lock_guard lock(done_mutex_);
      if (sent_whole && !c->close_after_write && !c->pipelined) rearmed = c->rearmed = rearm_reading(*c);
      done_.push_back(std::move(c));
    }
    if (!rearmed) {
      const std::uint64_t one = 1;
      [[maybe_unused]] auto w = ::write(wake_fd_, &one, sizeof one);
    }
  }
}

bool HttpFront::rearm_reading(Connection& c) {
  std::lock_guard lock(c.fd_mutex);
  if (c.fd_closed) return false;
  epoll_event ev{};
  ev.events = kReadEvents;
  ev.data.fd = c.fd;
  return ::epoll_ctl(epoll_fd_, EPOLL_CTL_ADD, c.fd, &ev) == 0;
}

ssize_t HttpFront::send_output(Connection& c, int flags) {
  const std::size_t head = c.out.size();
  iovec iov[2];
  int pieces = 0;
  if (c.out_pos < head) iov[pieces++] = {c.out.data() + c.out_pos, head - c.out_pos};
  if (c.body_length > 0) {
    const std::size_t from = c.out_pos > head ? c.out_pos - head : 0;
    iov[pieces++] = {const_cast<char*>(c.body->data()) + c.body_offset + from, c.body_length - from};
  }
  msghdr m{};
  m.msg_iov = iov;
  m.msg_iovlen = static_cast<decltype(m.msg_iovlen)>(pieces);
  const ssize_t n = ::sendmsg(c.fd, &m, flags | MSG_NOSIGNAL);
  if (n > 0) c.out_pos += static_cast<size_t>(n);
  return n;
}

bool HttpFront::send_from_handler(Connection& c) {
  std::lock_guard lock(c.fd_mutex);
  if (c.fd_closed) return false;
  while (c.out_pos < output_size(c.out, c.body_length)) {
    const ssize_t n = send_output(c, MSG_DONTWAIT);
    if (n > 0) continue;
    if (n < 0 && errno == EINTR) continue;
    return false;  // full (the loop waits for EPOLLOUT) or an error (the loop's send sees it and closes)
  }
  return true;
}

void HttpFront::drain_completions() {
  std::vector<ConnectionPtr> done;
  {
    std::lock_guard lock(done_mutex_);
    done.swap(done_);
  }
  for (auto& c : done) finish_handled(c);
}

void HttpFront::finish_handled(const ConnectionPtr& c) {
  if (!connections_.count(c->fd) || connections_.at(c->fd) != c) return;  // closed meanwhile
  ++c->requests;
  if (c->rearmed) {  // the handler registered it for reading again (handler_loop)
    c->rearmed = false;
    c->registered = true;
    c->events = kReadEvents;
  }
  start_writing(c);
}

void HttpFront::start_writing(const ConnectionPtr& c) {
  c->state = Connection::State::Writing;
  c->counted_output = output_size(c->out, c->body_length) - c->out_pos;  // what the handler could not send yet
  pending_output_bytes_ += c->counted_output;
  c->deadline = Clock::now() + seconds(options_.write_timeout_s);
  on_writable(c);
}

void HttpFront::on_writable(const ConnectionPtr& c) {
  while (c->out_pos < output_size(c->out, c->body_length)) {
    const ssize_t n = send_output(*c, 0);
    if (n > 0) {
      c->deadline = Clock::now() + seconds(options_.write_timeout_s);  // progress extends the write deadline
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      watch(c, EPOLLOUT);
      return;
    }
    close_connection(c);
    return;
  }
  release_output(c);
  if (c->close_after_write) {
    // Half-close and discard what the client still sends, so that it reads our answer
    // instead of a reset (e.g. a 413 sent before its body).
    ::shutdown(c->fd, SHUT_WR);
    c->state = Connection::State::Draining;
    c->deadline = Clock::now() + std::chrono::seconds(2);
    watch(c, kReadEvents);
    return;
  }
  c->state = Connection::State::Reading;
  c->idle = c->in.empty();
  c->deadline = Clock::now() + seconds(c->idle ? options_.keep_alive_timeout_s : options_.request_timeout_s);
  watch(c, kReadEvents);
  advance(c);  // a pipelined request may already be here
}

void HttpFront::answer_error(const ConnectionPtr& c, int status, const std::string& code, const std::string& message) {
  spdlog::info("{} {} from {}: {}", status, code, c->client, message);
  c->out = error_response(status, code, message);
  c->body.reset();
  c->body_length = 0;
  c->out_pos = 0;
  c->close_after_write = true;
  c->in.clear();
  start_writing(c);
}

void HttpFront::release_output(const ConnectionPtr& c) {
  pending_output_bytes_ -= c->counted_output;
  c->counted_output = 0;
  c->out.clear();
  c->out.shrink_to_fit();
  c->body.reset();
  c->body_length = 0;
  c->out_pos = 0;
}

void HttpFront::close_connection(const ConnectionPtr& c) {
  auto it = connections_.find(c->fd);
  if (it == connections_.end() || it->second != c) return;
  release_output(c);
  // Only the loop thread closes descriptors. A connection a handler still holds is closed only
  // at shutdown; finish_handled then finds it gone (its number may be reused by then).
  watch(c, 0);
  {
    std::lock_guard lock(c->fd_mutex);
    ::close(c->fd);
    c->fd_closed = true;
  }
  connections_.erase(it);
  if (auto pc = per_client_.find(c->client); pc != per_client_.end() && --pc->second == 0) per_client_.erase(pc);
  std::lock_guard lock(stats_mutex_);
  stats_.open_connections = connections_.size();
}

void HttpFront::sweep_deadlines() {
  const auto now = Clock::now();
  std::vector<ConnectionPtr> expired;
  std::size_t waiting = 0;
  for (auto& [fd, c] : connections_) {
    if (c->state == Connection::State::Handling) continue;
    if (c->state == Connection::State::Reading) ++waiting;
    if (now >= c->deadline) expired.push_back(c);
  }
  for (auto& c : expired) {
    const bool mid_request = c->state == Connection::State::Reading && !c->idle;
    if (mid_request && c->requests == 0 && c->in.empty()) {
      close_connection(c);  // connected and never sent a byte
    } else if (mid_request) {
      answer_error(c, 408, "request_timeout",
                   "the request did not arrive completely within " + std::to_string(options_.request_timeout_s) + " s");
    } else {
      close_connection(c);
    }
  }
  std::lock_guard lock(stats_mutex_);
  stats_.timed_out += expired.size();
  stats_.waiting_for_request = waiting;
  stats_.pending_output_bytes = pending_output_bytes_;
  stats_.open_connections = connections_.size();
}

}  // namespace scole::server
