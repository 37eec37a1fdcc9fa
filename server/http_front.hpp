#pragma once
// The HTTP front end: an epoll event loop that owns every client socket, and a small pool of
// handler threads that only ever see complete requests.
//
// Why not httplib's own listen loop: it gives each open connection a thread and reads with a
// per-recv timeout, so a client trickling one byte every few seconds holds a thread forever
// (500 such sockets took all 32 threads and /api/health timed out), SIGTERM waited for those
// clients, and it writes header and body separately without TCP_NODELAY (40 ms per keep-alive
// request). Here a connection costs a file descriptor and a buffer until its whole request
// (headers and body) has arrived within a deadline that a trickle cannot extend; only then does
// a handler thread run httplib's request parser, router and response writer on that request,
// held in memory (httplib::Server::process_request over a memory stream). Responses go out with
// TCP_NODELAY in as few writes as the kernel takes.
//
// The front also enforces what must be decided before a handler runs: body size (413 at once,
// also for `Expect: 100-continue`), no compressed or chunked request bodies (415/411), header
// size (431), connection limits per client address and in total (the oldest connection still
// waiting for its request is closed first, so a new client is served), and at most one byte
// range per request (multi-range requests are answered whole: no amplification).
// httplib never compresses: the client's Accept-Encoding reaches handlers as the header
// X-Scole-Accept-Encoding (kAcceptEncodingHeader) and handlers compress themselves.
//
// Prebuilt responses (set_prebuilt): a complete GET without a body may be answered by the event
// loop itself, without a handler thread and without httplib, when the owner's hook says so
// (Service: a stored result held in the result cache, its body shared with the cache; health
// from a recent store reading). The loop writes the head and the shared body with one sendmsg
// of two pieces, so the body is never copied in user space. The hook runs on the loop thread:
// it must not block (no store query, no lock held for long) and answers nothing it cannot
// answer exactly as the handler would; everything else (and every request refused by a limit
// above) goes the ordinary way. It is offered only requests within the output budget that are
// not the connection's last, so Connection handling stays httplib's. Pipelined requests the
// loop answers are taken one after the other in a loop (no recursion).
//
// A handler that sent its whole response on a kept-alive connection with nothing pipelined
// registers the socket for reading again itself and does not wake the loop, which books the
// completion at its next wake-up (that connection's next request, or its 50 ms tick).
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <unordered_map>
#include <utility>
#include <vector>

#include <httplib.h>

namespace scole::server {

inline constexpr const char* kAcceptEncodingHeader = "X-Scole-Accept-Encoding";

struct HttpFrontOptions {
  std::string host = "127.0.0.1";
  int port = 0;                               // 0 = any free port
  int handler_threads = 8;                    // threads running complete requests
  std::size_t max_body_bytes = 1u << 20;      // larger: 413 before the body is read
  std::size_t max_header_bytes = 32 * 1024;   // request line + headers; larger: 431
  double request_timeout_s = 10.0;            // a whole request (headers + body) must arrive within this
  double keep_alive_timeout_s = 5.0;          // idle keep-alive connections are closed after this
  double write_timeout_s = 30.0;              // a response that makes no progress for this long is dropped
  int keep_alive_max_requests = 1000;         // requests per connection before it is closed
  std::size_t max_connections = 10000;        // open client sockets in total
  std::size_t max_connections_per_client = 512;  // per remote address
  std::size_t max_pending_output_bytes = 256u << 20;  // responses not yet read by their clients
};

// A GET as the loop hands it to the prebuilt-response hook: views into the connection's buffer,
// valid during the call. Header values are trimmed; Accept-Encoding arrives renamed to
// kAcceptEncodingHeader, as handlers see it.
struct PrebuiltRequest {
  std::string_view method, target, version;
  std::vector<std::pair<std::string_view, std::string_view>> headers;
  std::size_t head_bytes = 0;  // request line and headers, as received
};

// A response the loop writes itself: `head` (status line, headers, blank line) followed by
// `body_length` bytes of `*body` from `body_offset`, sent from that shared buffer (no copy).
struct PrebuiltResponse {
  std::string head;
  std::shared_ptr<const std::string> body;
  std::size_t body_offset = 0;
  std::size_t body_length = 0;
  int status = 200;  // for the log
};

// Returns a response, or nothing to let the request go to a handler thread as usual.
using PrebuiltHook = std::function<std::optional<PrebuiltResponse>(const PrebuiltRequest&)>;

// httplib's router with its request processing reachable: process_request parses one request
// from a stream, routes it and writes the response (protected in httplib 0.11).
class Router : public httplib::Server {
 public:
  bool handle(httplib::Stream& stream, bool close_connection, bool& connection_closed) {
    return process_request(stream, close_connection, connection_closed, nullptr);
  }
};

struct HttpFrontStats {
  std::size_t open_connections = 0;
  std::size_t waiting_for_request = 0;  // connections whose next request has not fully arrived
  std::uint64_t accepted = 0;
  std::uint64_t evicted = 0;            // closed to make room (limits)
  std::uint64_t timed_out = 0;          // request or write deadline passed
  std::uint64_t requests = 0;
  std::uint64_t nodelay_set = 0;        // accepted sockets with TCP_NODELAY on (read back by getsockopt)
  std::uint64_t refused_busy = 0;       // 503: too many unread responses held
  std::uint64_t prebuilt = 0;           // requests answered by the loop from a prebuilt response (of `requests`)
  std::size_t pending_output_bytes = 0; // responses (or their rest) not yet taken by the kernel
};

class HttpFront {
 public:
  // `app` holds the routes and handlers (httplib's router); it must outlive the front.
  HttpFront(Router& app, HttpFrontOptions options);
  ~HttpFront();
  HttpFront(const HttpFront&) = delete;
  HttpFront& operator=(const HttpFront&) = delete;

  // Installs the prebuilt-response hook (see the top of this file). Call before run().
  void set_prebuilt(PrebuiltHook hook) { prebuilt_ = std::move(hook); }
  // Which request targets get their (single) Range passed on to the handler; for the others the
  // front drops it and the answer is whole (RFC 9110 15.3.1 lets a server ignore Range): httplib
  // would otherwise cut any 200 body to the range and still say 200. Default: every target.
  // Call before run().
  void set_range_policy(std::function<bool(std::string_view target)> policy) { range_policy_ = std::move(policy); }

  // Binds and listens (backlog 1024, SO_REUSEADDR only). Returns the port; throws on failure.
  int bind();
  // Runs the event loop until stop(). Returns false if bind() was not called.
  bool run();
  // Closes the listening socket and every connection, joins the handler threads. Bounded by the
  // longest request a handler is running (handlers only read and write the store). Idempotent.
  void stop();

  HttpFrontStats stats() const;

 private:
  struct Connection;
  using ConnectionPtr = std::shared_ptr<Connection>;

  void accept_all();
  void on_readable(const ConnectionPtr& c);
  void on_writable(const ConnectionPtr& c);
  // Looks for a complete request in c->in; dispatches it, answers an error, or waits for more.
  void advance(const ConnectionPtr& c);
  // One request of c->in: false when nothing more can be done now (waiting, handed on, closed).
  bool advance_one(const ConnectionPtr& c);
  // Offers the complete bodiless GET whose head (as rewritten for httplib) is `head` to the
  // prebuilt hook; on an answer, consumes it from c->in and starts writing.
  bool try_prebuilt(const ConnectionPtr& c, const std::string& head, std::size_t header_end);
  // Sends from c's output (head, then its shared body) as far as the socket takes it; the
  // result of the last send (or 1 when everything is out).
  static ssize_t send_output(Connection& c, int flags);
  void dispatch(const ConnectionPtr& c, std::string request_bytes, bool last);
  void handler_loop();
  void finish_handled(const ConnectionPtr& c);
  // True when the whole response went out.
  bool send_from_handler(Connection& c);
  // From a handler thread: registers c's socket for reading again (it was removed at dispatch).
  bool rearm_reading(Connection& c);
  void start_writing(const ConnectionPtr& c);
  void answer_error(const ConnectionPtr& c, int status, const std::string& code, const std::string& message);
  void close_connection(const ConnectionPtr& c);
  void release_output(const ConnectionPtr& c);
  void watch(const ConnectionPtr& c, std::uint32_t events);
  void sweep_deadlines();
  void make_room_for(const std::string& client);
  void drain_completions();

  Router& app_;
  const HttpFrontOptions options_;
  PrebuiltHook prebuilt_;
  std::function<bool(std::string_view)> range_policy_;
  int listen_fd_ = -1;
  int epoll_fd_ = -1;
  int wake_fd_ = -1;
  std::atomic<bool> stopping_{false};
  std::atomic<bool> running_{false};
  std::mutex stop_mutex_;
  bool stopped_ = false;

  // Loop thread only.
  std::unordered_map<int, ConnectionPtr> connections_;
  std::unordered_map<std::string, std::size_t> per_client_;
  std::uint64_t next_seq_ = 0;
  std::size_t pending_output_bytes_ = 0;

  // Handler pool.
  std::mutex work_mutex_;
  std::condition_variable work_cv_;
  std::deque<ConnectionPtr> work_;
  std::vector<std::thread> handlers_;

  // Handled connections going back to the loop.
  std::mutex done_mutex_;
  std::vector<ConnectionPtr> done_;

  mutable std::mutex stats_mutex_;
  HttpFrontStats stats_;
};

}  // namespace scole::server
