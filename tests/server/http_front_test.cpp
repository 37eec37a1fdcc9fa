// The HTTP front end (server/http_front.*) and the request policy (server/request_policy.*)
// attacked the way issue 12 measured them: slow clients, trickles, shutdown under a trickle,
// Expect with a huge body, compressed and chunked bodies, multi-range amplification, keep-alive
// and pipelining, oversized headers, cross-site and rebinding requests, the token, and what the
// web root serves.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <zlib.h>

#include <future>
#include <sstream>

#include "db/sqlite.hpp"
#include "test_support.hpp"

using namespace scole::test;

namespace {

using Clock = std::chrono::steady_clock;

// A raw TCP client, for what httplib's client would never send.
struct RawSocket {
  int fd = -1;
  explicit RawSocket(int port) {
    fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
      ::close(fd);
      fd = -1;
    }
  }
  ~RawSocket() {
    if (fd >= 0) ::close(fd);
  }
  bool ok() const { return fd >= 0; }
  bool send(const std::string& s) const { return ::send(fd, s.data(), s.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(s.size()); }
  // Reads until the peer closes, `until` appears in the data, or the deadline passes.
  std::string read(double timeout_s, const std::string& until = "") const {
    std::string got;
    const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
    while (Clock::now() < end) {
      pollfd p{fd, POLLIN, 0};
      if (::poll(&p, 1, 20) <= 0) continue;
      char buf[65536];
      const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
      if (n <= 0) break;
      got.append(buf, static_cast<size_t>(n));
      if (!until.empty() && got.find(until) != std::string::npos) break;
    }
    return got;
  }
  // True once the peer has closed (recv returns 0 or an error) before the deadline.
  bool closed_within(double timeout_s) const {
    const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
    while (Clock::now() < end) {
      pollfd p{fd, POLLIN, 0};
      if (::poll(&p, 1, 20) <= 0) continue;
      char buf[4096];
      const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
      if (n <= 0) return true;
    }
    return false;
  }
};

int status_of(const std::string& response) {
  if (response.rfind("HTTP/1.1 ", 0) != 0 || response.size() < 12) return -1;
  return std::stoi(response.substr(9, 3));
}

std::string gunzip(const std::string& in) {
  z_stream z{};
  inflateInit2(&z, 15 + 16);
  std::string out;
  char buf[65536];
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data()));
  z.avail_in = static_cast<uInt>(in.size());
  int rc = Z_OK;
  while (rc == Z_OK) {
    z.next_out = reinterpret_cast<Bytef*>(buf);
    z.avail_out = sizeof buf;
    rc = inflate(&z, Z_NO_FLUSH);
    out.append(buf, sizeof buf - z.avail_out);
  }
  inflateEnd(&z);
  return rc == Z_STREAM_END ? out : std::string("<gunzip failed>");
}

struct HttpFrontTest : ::testing::Test {
  TempDir dir;
  std::unique_ptr<RunningService> svc;
  std::string big_file;  // a 600 KB JavaScript file in the web root

  void start(scole::server::ServiceConfig cfg) { svc = std::make_unique<RunningService>(cfg); }
  scole::server::ServiceConfig config() {
    auto cfg = config_in(dir);
    big_file.clear();
    for (int i = 0; big_file.size() < 600 * 1024; ++i) big_file += "var x" + std::to_string(i) + " = " + std::to_string(i * 7) + ";\n";
    write_file(dir.path / "web" / "index.html", "<!doctype html><title>SCOLE</title>");
    write_file(dir.path / "web" / "js" / "big.js", big_file);
    write_file(dir.path / "web" / "package.json", "{\"name\":\"secret\"}");
    write_file(dir.path / "web" / "README.md", "readme");
    write_file(dir.path / "web" / "node_modules" / "x" / "index.js", "module");
    write_file(dir.path / "web" / "test" / "a.test.mjs", "test");
    return cfg;
  }
  bool health_ok() const {
    auto c = svc->client();
    auto r = c.Get("/api/health");
    return r && r->status == 200;
  }
};

TEST_F(HttpFrontTest, HealthAnswersWithAThousandSlowSocketsOpen) {
  auto cfg = config();
  cfg.max_connections_per_client = 5000;  // all 1000 stay open: they cost no thread
  start(cfg);
  std::vector<std::unique_ptr<RawSocket>> slow;
  for (int i = 0; i < 1000; ++i) {
    auto s = std::make_unique<RawSocket>(svc->port);
    ASSERT_TRUE(s->ok()) << "connect " << i;
    if (i % 2 == 0) s->send("GET /api/health HTTP/1.1\r\nHo");  // half a request; the rest send nothing
    slow.push_back(std::move(s));
  }
  // Every probe gets its answer while the slow sockets are open (the client times out after 20 s).
  for (int i = 0; i < 50; ++i) ASSERT_TRUE(health_ok()) << "probe " << i;
  EXPECT_GE(svc->service->http_stats().open_connections, 1000u);
}

TEST_F(HttpFrontTest, ASlowFloodFromOneAddressEvictsItsOldestWaitingSockets) {
  auto cfg = config();
  cfg.max_connections_per_client = 64;
  start(cfg);
  std::vector<std::unique_ptr<RawSocket>> slow;
  for (int i = 0; i < 200; ++i) slow.push_back(std::make_unique<RawSocket>(svc->port));
  EXPECT_TRUE(slow.front()->closed_within(5)) << "the oldest waiting socket should have been closed";
  EXPECT_TRUE(health_ok()) << "a new client from the same address must still be served";
  EXPECT_GE(svc->service->http_stats().evicted, 100u);
}

TEST_F(HttpFrontTest, ATrickleCannotExtendTheRequestDeadline) {
  auto cfg = config();
  cfg.request_timeout_s = 1.0;
  start(cfg);
  RawSocket s(svc->port);
  ASSERT_TRUE(s.ok());
  const std::string req = "GET /api/health HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Padding: aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa\r\n";
  std::string got;
  // One byte every 100 ms would take 10 s; the server must answer 408 and close after about 1 s.
  for (size_t i = 0; i < req.size(); ++i) {
    if (!s.send(req.substr(i, 1))) break;
    got += s.read(0.1);
    if (!got.empty()) break;
  }
  got += s.read(3);
  EXPECT_EQ(status_of(got), 408) << got;
  EXPECT_NE(got.find("\"request_timeout\""), std::string::npos) << got;
  EXPECT_TRUE(s.closed_within(5));
}

TEST_F(HttpFrontTest, StopFinishesPromptlyWhileAClientTrickles) {
  auto cfg = config();
  cfg.request_timeout_s = 3600;  // the trickle would hold its request open for an hour
  start(cfg);
  RawSocket s(svc->port);
  ASSERT_TRUE(s.ok());
  std::atomic<bool> done{false};
  std::thread trickler([&] {
    const std::string req = "POST /api/jobs HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: 100000\r\n\r\n";
    for (size_t i = 0; !done; ++i) {  // the headers, then the body byte by byte, until stopped
      if (!s.send(i < req.size() ? req.substr(i, 1) : std::string("x"))) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));  // the trickle's pace; nothing asserts on it
    }
  });
  auto stopped = std::async(std::launch::async, [&] { svc->stop(); });
  // A deadline, not a speed test: a stop that waited for this client would take an hour.
  EXPECT_EQ(stopped.wait_for(std::chrono::seconds(30)), std::future_status::ready) << "stop() hung on a trickling client";
  done = true;
  trickler.join();
  stopped.wait();
}

TEST_F(HttpFrontTest, ExpectContinueWithAHugeBodyGets413NotContinue) {
  start(config());
  RawSocket s(svc->port);
  s.send("POST /api/jobs HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
         "Content-Length: 104857600\r\nExpect: 100-continue\r\n\r\n");
  const std::string got = s.read(5, "}}");
  EXPECT_EQ(status_of(got), 413) << got;
  EXPECT_EQ(got.find("100 Continue"), std::string::npos) << got;
  EXPECT_NE(got.find("payload_too_large"), std::string::npos);
}

// Lines ended by a bare LF are refused at once (they waited for the request timeout's 408), in
// the request line, a header, or the blank line; so is a bare LF inside a header's value.
TEST_F(HttpFrontTest, ABareLineFeedIsRefusedAtOnce) {
  start(config());
  for (const std::string request : {std::string("GET /api/health HTTP/1.1\nHost: 127.0.0.1\n\n"),
                                    std::string("GET /api/health HTTP/1.1\r\nHost: 127.0.0.1\n\r\n"),
                                    std::string("GET /api/health HTTP/1.1\r\nHost: 127.0.0.1\r\nX-A: b\nX-B: c\r\n\r\n")}) {
    RawSocket s(svc->port);
    s.send(request);
    const std::string got = s.read(5, "}}");
    EXPECT_EQ(status_of(got), 400) << got;
    EXPECT_NE(got.find("CRLF"), std::string::npos) << got;
  }
  RawSocket ok(svc->port);
  ok.send("GET /api/health HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n");
  EXPECT_EQ(status_of(ok.read(5, "}")), 200) << "CRLF requests are served as before";
}

// RFC 9112 3.2: an HTTP/1.1 request without Host, with two Host lines or with an invalid one
// gets 400 (they were served; a proxy in front might have read another Host than ours).
TEST_F(HttpFrontTest, HostMustBeThereOnceAndWellFormed) {
  start(config());
  const std::string port = std::to_string(svc->port);
  for (const std::string headers : {std::string(""), std::string("Host: 127.0.0.1\r\nHost: evil.example\r\n"), std::string("Host: localhost:abc\r\n"),
                                    std::string("Host: a b\r\n"), std::string("Host: user@127.0.0.1\r\n"), std::string("Host: [::1\r\n")}) {
    RawSocket s(svc->port);
    s.send("GET /api/health HTTP/1.1\r\n" + headers + "\r\n");
    const std::string got = s.read(5, "}}");
    EXPECT_EQ(status_of(got), 400) << headers << ": " << got;
  }
  for (const std::string request : {"GET /api/health HTTP/1.1\r\nHost: 127.0.0.1:" + port + "\r\n\r\n",
                                    std::string("GET /api/health HTTP/1.1\r\nHost: localhost\r\n\r\n"),
                                    std::string("GET /api/health HTTP/1.1\r\nHost: [::1]:") + port + "\r\n\r\n",
                                    std::string("GET /api/health HTTP/1.0\r\n\r\n")}) {
    RawSocket s(svc->port);
    s.send(request);
    EXPECT_EQ(status_of(s.read(5, "}")), 200) << request;
  }
}

TEST_F(HttpFrontTest, ExpectContinueWithinTheLimitIsAnswered) {
  start(config());
  RawSocket s(svc->port);
  const std::string body = selftest_spec(1, 0).dump();
  s.send("POST /api/jobs HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\nContent-Length: " +
         std::to_string(body.size()) + "\r\nExpect: 100-continue\r\n\r\n");
  const std::string interim = s.read(5, "\r\n\r\n");
  EXPECT_EQ(interim.rfind("HTTP/1.1 100 Continue\r\n\r\n", 0), 0u) << interim;
  s.send(body);
  const std::string got = s.read(5, "}");
  EXPECT_EQ(status_of(got), 202) << got;
}

TEST_F(HttpFrontTest, CompressedAndChunkedRequestBodiesAreRefused) {
  start(config());
  {
    // A gzip bomb: 1 MB inflating to 1000 MiB used to be inflated before any check.
    RawSocket s(svc->port);
    s.send("POST /api/jobs HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
           "Content-Encoding: gzip\r\nContent-Length: 4\r\n\r\nabcd");
    const std::string got = s.read(5, "}}");
    EXPECT_EQ(status_of(got), 415) << got;
  }
  {
    RawSocket s(svc->port);
    s.send("POST /api/jobs HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
           "Transfer-Encoding: chunked\r\n\r\n4\r\nabcd\r\n0\r\n\r\n");
    const std::string got = s.read(5, "}}");
    EXPECT_EQ(status_of(got), 411) << got;
  }
  EXPECT_TRUE(health_ok());
}

TEST_F(HttpFrontTest, ManyRangesAreAnsweredWholeNotAmplified) {
  start(config());
  std::string ranges = "bytes=0-";
  for (int i = 1; i < 400; ++i) ranges += ",0-";
  auto c = svc->client();
  auto r = c.Get("/js/big.js", {{"Range", ranges}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->body.size(), big_file.size());
  // One range still works.
  r = c.Get("/js/big.js", {{"Range", "bytes=10-19"}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 206);
  EXPECT_EQ(r->body, big_file.substr(10, 10));
}

TEST_F(HttpFrontTest, KeepAliveAndPipelinedRequestsAreAnsweredInOrder) {
  start(config());
  RawSocket s(svc->port);
  const std::string one = "GET /api/health HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";
  const std::string two = "GET /api/jobs/nope HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";
  s.send(one + two);  // pipelined in one write
  std::string got = s.read(5, "job_not_found");
  ASSERT_EQ(status_of(got), 200) << got;
  EXPECT_NE(got.find("HTTP/1.1 404"), std::string::npos) << got;
  EXPECT_LT(got.find("HTTP/1.1 200"), got.find("HTTP/1.1 404"));
  s.send(one);  // the connection stays open
  got = s.read(5, "\"status\"");
  EXPECT_EQ(status_of(got), 200) << got;
}

// Found from outside: "Transfer-Encoding : chunked" (a space before the colon) was ignored and the
// chunked body answered as a second request (request smuggling behind a lenient proxy).
TEST_F(HttpFrontTest, MalformedHeaderLinesAre400) {
  start(config());
  for (const std::string& bad : {std::string("Transfer-Encoding : chunked\r\n"), std::string("X-A: b\0c\r\n", 10),
                                 std::string(" folded-continuation\r\n"), std::string("Bad Name: x\r\n")}) {
    RawSocket s(svc->port);
    s.send("GET /api/health HTTP/1.1\r\nHost: 127.0.0.1\r\n" + bad + "\r\n");
    const std::string got = s.read(5, "}}");
    EXPECT_EQ(status_of(got), 400) << bad << " -> " << got;
  }
}

// Found from outside: 256 connections asking for the 4.85 MB plotly bundle without reading took
// the server from 12 MB to 1.27 GB. Unread responses now have a budget.
TEST_F(HttpFrontTest, UnreadResponsesHaveAMemoryBudget) {
  auto cfg = config();
  cfg.max_pending_output_bytes = 1u << 20;
  std::string huge(8u << 20, 'x');
  write_file(dir.path / "web" / "js" / "huge.js", huge);
  start(cfg);
  RawSocket stalled(svc->port);
  int small = 4096;
  ::setsockopt(stalled.fd, SOL_SOCKET, SO_RCVBUF, &small, sizeof small);
  stalled.send("GET /js/huge.js HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n");  // and never read
  const auto end = Clock::now() + std::chrono::seconds(10);
  while (svc->service->http_stats().pending_output_bytes <= cfg.max_pending_output_bytes && Clock::now() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_GT(svc->service->http_stats().pending_output_bytes, cfg.max_pending_output_bytes);
  auto c = svc->client();
  expect_error(c.Get("/js/big.js"), 503, "busy");
  EXPECT_TRUE(health_ok()) << "health is answered whatever the budget";
}

TEST_F(HttpFrontTest, OversizedHeadersGet431) {
  start(config());
  RawSocket s(svc->port);
  s.send("GET /api/health HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Big: " + std::string(64 * 1024, 'a') + "\r\n\r\n");
  const std::string got = s.read(5, "}}");
  EXPECT_EQ(status_of(got), 431) << got;
}

TEST_F(HttpFrontTest, BodiesMustBeJsonAndCrossSiteRequestsAreRefused) {
  start(config());
  auto c = svc->client();
  const std::string body = selftest_spec(1, 0).dump();
  // A web page's "simple request" (no preflight) must not submit jobs.
  expect_error(c.Post("/api/jobs", body, "text/plain"), 415, "unsupported_media_type");
  expect_error(c.Post("/api/jobs", body, "application/x-www-form-urlencoded"), 415, "unsupported_media_type");
  auto ok = c.Post("/api/jobs", body, "application/json; charset=utf-8");
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->status, 202) << ok->body;
  // Another origin: refused; the same origin (the dashboard itself): accepted.
  expect_error(c.Post("/api/jobs", {{"Origin", "http://evil.example"}}, body, "application/json"), 403,
               "cross_origin_forbidden");
  const std::string self = "http://127.0.0.1:" + std::to_string(svc->port);
  auto same = c.Get("/api/jobs", {{"Origin", self}});
  ASSERT_TRUE(same);
  EXPECT_EQ(same->status, 200) << same->body;
  // DNS rebinding: evil.example resolving to 127.0.0.1 sends Host: evil.example.
  expect_error(c.Get("/api/jobs", {{"Host", "evil.example:" + std::to_string(svc->port)}}), 403, "host_not_allowed");
  auto local = c.Get("/api/health", {{"Host", "localhost:" + std::to_string(svc->port)}});
  ASSERT_TRUE(local);
  EXPECT_EQ(local->status, 200);
}

TEST_F(HttpFrontTest, AllowedHostNamesAreAccepted) {
  auto cfg = config();
  cfg.allowed_hosts = {"scole.lab.example"};
  start(cfg);
  auto c = svc->client();
  auto r = c.Get("/api/health", {{"Host", "scole.lab.example:8080"}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  expect_error(c.Get("/api/health", {{"Host", "other.example"}}), 403, "host_not_allowed");
}

TEST_F(HttpFrontTest, WithATokenEveryApiRouteButHealthNeedsIt) {
  auto cfg = config();
  cfg.token = "s3cret-token-value";
  start(cfg);
  auto c = svc->client();
  auto h = c.Get("/api/health");
  ASSERT_TRUE(h);
  EXPECT_EQ(h->status, 200);
  expect_error(c.Get("/api/jobs"), 401, "unauthorized");
  expect_error(c.Get("/api/jobs/0123456789abcdef0123456789abcdef/result"), 401, "unauthorized");
  expect_error(c.Get("/api/presets"), 401, "unauthorized");
  expect_error(c.Post("/api/jobs", selftest_spec(1, 0).dump(), "application/json"), 401, "unauthorized");
  auto ok = c.Get("/api/jobs", {{"Authorization", "Bearer s3cret-token-value"}});
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->status, 200);
  // The dashboard's files are public (it asks for the token itself).
  auto page = c.Get("/index.html");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
}

TEST_F(HttpFrontTest, OnlyTheDashboardsFilesAreServed) {
  start(config());
  auto c = svc->client();
  for (const char* p : {"/package.json", "/README.md", "/node_modules/x/index.js", "/test/a.test.mjs"}) {
    auto r = c.Get(p);
    ASSERT_TRUE(r) << p;
    EXPECT_EQ(r->status, 404) << p;
  }
  for (const char* p : {"/", "/index.html", "/js/big.js"}) {
    auto r = c.Get(p);
    ASSERT_TRUE(r) << p;
    EXPECT_EQ(r->status, 200) << p;
  }
}

TEST_F(HttpFrontTest, GzipOnlyNeverBrotliAndTheBodyRoundTrips) {
  start(config());
  auto c = svc->client();
  c.set_decompress(false);
  auto r = c.Get("/js/big.js", {{"Accept-Encoding", "gzip, br"}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->get_header_value("Content-Encoding"), "gzip");
  EXPECT_EQ(gunzip(r->body), big_file);
  r = c.Get("/js/big.js", {{"Accept-Encoding", "br"}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->get_header_value("Content-Encoding"), "");
  EXPECT_EQ(r->body, big_file);
  // A dynamic JSON body (the presets document) is gzipped too, never brotli.
  r = c.Get("/api/presets", {{"Accept-Encoding", "br, gzip"}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->get_header_value("Content-Encoding"), "gzip");
  EXPECT_TRUE(json::accept(gunzip(r->body)));
}

TEST_F(HttpFrontTest, ResponsesAreSentWithTcpNoDelayInOneWrite) {
  // Indirect but deterministic: a keep-alive client's second request is answered (the 40 ms
  // Nagle + delayed-ACK stall is a speed matter, measured in bench/http.sh); here the socket
  // option itself is checked on the server's side of an accepted connection.
  start(config());
  RawSocket s(svc->port);
  s.send("GET /api/health HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n");
  ASSERT_EQ(status_of(s.read(5, "\"status\"")), 200);
  const auto st = svc->service->http_stats();
  EXPECT_GE(st.accepted, 1u);
  EXPECT_EQ(st.nodelay_set, st.accepted);
}

}  // namespace

// ---- prebuilt responses: a cached stored result answered by the event loop (server/http_front.hpp)

namespace {

std::string get_request(const std::string& target, const std::string& extra_headers = "") {
  return "GET " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\n" + extra_headers + "\r\n";
}

// Reads `count` whole responses (each framed by its Content-Length) from `s`.
std::vector<std::string> read_responses(const RawSocket& s, std::size_t count, double timeout_s = 10) {
  std::vector<std::string> out;
  std::string buf;
  const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (out.size() < count && Clock::now() < end) {
    const auto head_end = buf.find("\r\n\r\n");
    if (head_end != std::string::npos) {
      std::size_t length = 0;
      const auto cl = buf.find("Content-Length: ");
      if (cl != std::string::npos && cl < head_end) length = std::stoul(buf.substr(cl + 16));
      if (buf.size() >= head_end + 4 + length) {
        out.push_back(buf.substr(0, head_end + 4 + length));
        buf.erase(0, head_end + 4 + length);
        continue;
      }
    }
    pollfd p{s.fd, POLLIN, 0};
    if (::poll(&p, 1, 20) <= 0) continue;
    char chunk[65536];
    const ssize_t n = ::recv(s.fd, chunk, sizeof chunk, 0);
    if (n <= 0) break;
    buf.append(chunk, static_cast<size_t>(n));
  }
  return out;
}

std::string body_of(const std::string& response) { return response.substr(response.find("\r\n\r\n") + 4); }

}  // namespace

struct PrebuiltResultTest : HttpFrontTest {
  std::string big, small;  // job ids: a result of about 200 KB, and one under 1 KiB
  void start_with_results(scole::server::ServiceConfig cfg) {
    svc.reset();  // one service per database file
    start(cfg);
    auto c = svc->client();
    if (!cfg.token.empty()) c.set_bearer_token_auth(cfg.token);
    json spec = selftest_spec(2, 0);
    spec["params"]["result_kb"] = 200;
    big = submit(c, spec);
    small = submit(c, selftest_spec(1, 0));
    ASSERT_EQ(wait_for(c, big)["status"], "succeeded");
    ASSERT_EQ(wait_for(c, small)["status"], "succeeded");
  }
  std::string url(const std::string& id) const { return "/api/jobs/" + id + "/result"; }
  std::uint64_t prebuilt() const { return svc->service->http_stats().prebuilt; }
  // One request on a fresh connection: the whole response.
  std::string fetch(const std::string& request) const {
    RawSocket s(svc->port);
    s.send(request);
    auto r = read_responses(s, 1);
    return r.empty() ? std::string() : r[0];
  }
};

// The loop's answer must be the handler's, byte for byte: identity and gzip, with and without
// the CORS default headers.
TEST_F(PrebuiltResultTest, TheLoopsAnswerIsTheHandlersByteForByte) {
  for (const std::string cors : {"", "http://lab.example"}) {
    auto cfg = config();
    cfg.cors_origin = cors;
    start_with_results(cfg);
    for (const std::string& id : {big, small}) {
      for (const std::string enc : {"", "Accept-Encoding: gzip\r\n"}) {
        const auto before = prebuilt();
        const std::string from_store = fetch(get_request(url(id), enc));  // a miss: the handler reads the store
        EXPECT_EQ(prebuilt(), before) << "the first read is the handler's";
        // A cache hit on the handler's path: a Connection header keeps a request off the loop's.
        const std::string from_handler = fetch(get_request(url(id), enc + "Connection: keep-alive\r\n"));
        EXPECT_EQ(prebuilt(), before);
        const std::string from_loop = fetch(get_request(url(id), enc));
        EXPECT_EQ(prebuilt(), before + 1) << "a cached result comes from the loop";
        ASSERT_EQ(status_of(from_store), 200) << from_store.substr(0, 300);
        EXPECT_EQ(from_loop, from_store) << "cors '" << cors << "' " << enc << " " << from_loop.substr(0, 300);
        EXPECT_EQ(from_loop, from_handler);
        const std::string head = from_loop.substr(0, from_loop.find("\r\n\r\n"));
        EXPECT_EQ(head.find("Content-Encoding: gzip") != std::string::npos, !enc.empty()) << head;
        EXPECT_EQ(head.find("Access-Control-Allow-Origin: " + cors) != std::string::npos, !cors.empty()) << head;
        const std::string text = enc.empty() ? body_of(from_loop) : gunzip(body_of(from_loop));
        EXPECT_EQ(json::parse(text)["steps"], id == big ? 2 : 1);
      }
    }
    EXPECT_GT(body_of(fetch(get_request(url(big)))).size(), 200u * 1000);
    EXPECT_LT(body_of(fetch(get_request(url(small)))).size(), 1024u);
  }
}

// What the loop cannot answer exactly goes to the handler, with httplib's semantics.
TEST_F(PrebuiltResultTest, RangeCloseQueriesHeadAndEncodedPathsGoToTheHandler) {
  start_with_results(config());
  const std::string whole = fetch(get_request(url(big)));  // cached now
  const std::string body = body_of(whole);
  const auto before = prebuilt();

  const std::string ranged = fetch(get_request(url(big), "Range: bytes=10-19\r\n"));
  EXPECT_EQ(status_of(ranged), 206) << ranged.substr(0, 300);
  EXPECT_NE(ranged.find("Content-Range: bytes 10-19/" + std::to_string(body.size())), std::string::npos) << ranged.substr(0, 300);
  EXPECT_EQ(body_of(ranged), body.substr(10, 10));

  RawSocket s(svc->port);
  s.send(get_request(url(big), "Connection: close\r\n"));
  const auto closing = read_responses(s, 1);
  ASSERT_EQ(closing.size(), 1u);
  EXPECT_NE(closing[0].find("Connection: close"), std::string::npos) << closing[0].substr(0, 300);
  EXPECT_EQ(body_of(closing[0]), body);
  EXPECT_TRUE(s.closed_within(5));

  EXPECT_EQ(json::parse(body_of(fetch(get_request(url(big) + "?fields=steps")))), json({{"steps", 2}}));
  const std::string encoded = "/api/jobs/" + big + "/resul%74";  // httplib decodes the path
  EXPECT_EQ(body_of(fetch(get_request(encoded))), body);
  RawSocket h(svc->port);
  h.send("HEAD " + url(big) + " HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n");
  const std::string head = h.read(5, "\r\n\r\n");
  EXPECT_EQ(status_of(head), 200) << head;
  EXPECT_EQ(prebuilt(), before) << "none of these is the loop's";
}

// A Range is a byte range only of the downloads (the stored result, result.mat) and static
// files: 206 with that part of the identity body. Any other route answers whole with 200 (it
// used to answer 200 with the body cut to the range, which a client stores as the whole).
TEST_F(PrebuiltResultTest, ARangeIsAByteRangeOfADownloadAndIgnoredElsewhere) {
  start_with_results(config());
  const std::string body = body_of(fetch(get_request(url(big))));
  const std::string total = std::to_string(body.size());
  for (const std::string enc : {"", "Accept-Encoding: gzip\r\n"}) {
    const std::string part = fetch(get_request(url(big), enc + "Range: bytes=100-\r\n"));
    EXPECT_EQ(status_of(part), 206) << part.substr(0, 300);
    EXPECT_NE(part.find("Content-Range: bytes 100-" + std::to_string(body.size() - 1) + "/" + total), std::string::npos) << part.substr(0, 300);
    EXPECT_EQ(part.substr(0, part.find("\r\n\r\n")).find("Content-Encoding"), std::string::npos) << "a range of the identity body";
    EXPECT_EQ(body_of(part), body.substr(100));
  }
  for (const std::string target : {"/api/jobs/" + big, std::string("/api/health"), url(big) + "?fields=steps", std::string("/api/jobs")}) {
    const std::string r = fetch(get_request(target, "Range: bytes=0-9\r\n"));
    EXPECT_EQ(status_of(r), 200) << target << ": " << r.substr(0, 300);
    EXPECT_EQ(r.find("Content-Range"), std::string::npos) << target;
    EXPECT_NO_THROW(json::parse(body_of(r))) << target << ": the whole document, not 10 bytes";
  }
  // One Vary for Accept-Encoding on a stored result (the post-routing handler added a second).
  const std::string whole = fetch(get_request(url(big), "Connection: keep-alive\r\n"));
  const std::string head = whole.substr(0, whole.find("\r\n\r\n"));
  std::size_t varies = 0;
  for (std::size_t at = head.find("Vary: Accept-Encoding"); at != std::string::npos; at = head.find("Vary: Accept-Encoding", at + 1)) ++varies;
  EXPECT_EQ(varies, 1u) << head;
}

// The request policy holds on the loop's path: token, Host, Origin.
TEST_F(PrebuiltResultTest, ACachedResultStillNeedsTheTokenAndAnAllowedHostAndOrigin) {
  auto cfg = config();
  cfg.token = "s3cret";
  start_with_results(cfg);
  const std::string auth = "Authorization: Bearer s3cret\r\n";
  const std::string ok = fetch(get_request(url(big), auth));  // cached now
  ASSERT_EQ(status_of(ok), 200);
  const auto before = prebuilt();
  EXPECT_EQ(status_of(fetch(get_request(url(big)))), 401);
  EXPECT_EQ(status_of(fetch(get_request(url(big), "X-Scole-Token: wrong\r\n"))), 401);
  EXPECT_EQ(status_of(fetch("GET " + url(big) + " HTTP/1.1\r\nHost: evil.example\r\n" + auth + "\r\n")), 403);
  EXPECT_EQ(status_of(fetch(get_request(url(big), auth + "Origin: http://evil.example\r\n"))), 403);
  EXPECT_EQ(prebuilt(), before) << "refusals are the handler's";
  EXPECT_EQ(fetch(get_request(url(big), auth)), ok);
  EXPECT_EQ(fetch(get_request(url(big), "X-Scole-Token: s3cret\r\n")), ok);
  EXPECT_EQ(prebuilt(), before + 2);
}

// Pipelined: the loop answers many cached results with a handler's request and a small result
// among them, in order and whole, to a client that starts reading late (so the server's sends
// fill the socket and the rest goes out on EPOLLOUT, from the middle of a shared body).
TEST_F(PrebuiltResultTest, PipelinedPrebuiltResponsesComeWholeAndInOrderToALateReader) {
  start_with_results(config());
  const std::string big_response = fetch(get_request(url(big)));
  const std::string small_response = fetch(get_request(url(small)));
  const auto before = prebuilt();
  RawSocket s(svc->port);
  std::string pipeline;
  const int n = 40;  // 8 MB of responses: more than the socket buffers hold
  for (int i = 0; i < n; ++i)
    pipeline += i == 7 ? get_request("/api/health") : i == 20 ? get_request(url(small)) : get_request(url(big));
  s.send(pipeline);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto got = read_responses(s, n, 30);
  ASSERT_EQ(got.size(), static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    if (i == 7) {
      EXPECT_EQ(json::parse(body_of(got[7]))["status"], "ok");
    } else {
      EXPECT_EQ(got[static_cast<size_t>(i)], i == 20 ? small_response : big_response) << i;
    }
  }
  EXPECT_EQ(prebuilt(), before + n - 1);
  s.send(get_request(url(small)));  // the connection stays open
  const auto again = read_responses(s, 1);
  ASSERT_EQ(again.size(), 1u);
  EXPECT_EQ(again[0], small_response);
}

// The memory budget for unread responses holds for the loop's answers too.
TEST_F(PrebuiltResultTest, ACachedResultIsRefusedWhileTooManyResponsesAreUnread) {
  auto cfg = config();
  cfg.max_pending_output_bytes = 1u << 20;
  write_file(dir.path / "web" / "js" / "huge.js", std::string(8u << 20, 'x'));
  start_with_results(cfg);
  ASSERT_EQ(status_of(fetch(get_request(url(big)))), 200);  // cached now
  RawSocket stalled(svc->port);
  int small_buf = 4096;
  ::setsockopt(stalled.fd, SOL_SOCKET, SO_RCVBUF, &small_buf, sizeof small_buf);
  stalled.send(get_request("/js/huge.js"));  // and never read
  const auto end = Clock::now() + std::chrono::seconds(10);
  while (svc->service->http_stats().pending_output_bytes <= cfg.max_pending_output_bytes && Clock::now() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_GT(svc->service->http_stats().pending_output_bytes, cfg.max_pending_output_bytes);
  const auto before = prebuilt();
  const std::string refused = fetch(get_request(url(big)));
  EXPECT_EQ(status_of(refused), 503) << refused.substr(0, 300);
  EXPECT_NE(refused.find("\"busy\""), std::string::npos) << refused.substr(0, 300);
  EXPECT_EQ(prebuilt(), before);
}

// Health on the loop: the store's part from the last handler's reading (at most
// Service::kStoreHealthTtl old), the rest live; the same document and headers as the handler's.
TEST_F(PrebuiltResultTest, HealthFromTheLoopIsTheHandlersDocument) {
  for (const std::string cors : {"", "http://lab.example"}) {
    auto cfg = config();
    cfg.cors_origin = cors;
    start_with_results(cfg);
    ASSERT_EQ(status_of(fetch(get_request(url(big)))), 200);
    // The second right after the first: the handler reads the store, the loop answers the next
    // (unless the machine stalled the loop past the TTL: then try again).
    std::vector<std::string> got;
    bool from_loop = false;
    for (int attempt = 0; attempt < 5 && !from_loop; ++attempt) {
      std::this_thread::sleep_for(scole::server::Service::kStoreHealthTtl);  // no reading left
      const auto before = prebuilt();
      RawSocket s(svc->port);
      s.send(get_request("/api/health") + get_request("/api/health"));
      got = read_responses(s, 2);
      ASSERT_EQ(got.size(), 2u);
      from_loop = prebuilt() == before + 1;
    }
    EXPECT_TRUE(from_loop) << "the loop never answered health";
    json a = json::parse(body_of(got[0])), b = json::parse(body_of(got[1]));
    EXPECT_LE(a["uptime_s"].get<double>(), b["uptime_s"].get<double>());
    a.erase("uptime_s");
    b.erase("uptime_s");
    EXPECT_EQ(a, b);
    EXPECT_EQ(b["database_ok"], true);
    EXPECT_GE(b["jobs"]["succeeded"].get<int>(), 2);
    EXPECT_EQ(b["result_cache"]["hits"], 0) << "live: the cache's figures now";
    auto head_lines = [](const std::string& r) {
      std::vector<std::string> lines;
      std::stringstream ss(r.substr(0, r.find("\r\n\r\n")));
      for (std::string l; std::getline(ss, l);)
        if (l.rfind("Content-Length:", 0) != 0) lines.push_back(l);  // uptime_s has its own digits
      return lines;
    };
    EXPECT_EQ(head_lines(got[0]), head_lines(got[1])) << got[1].substr(0, 300);
    EXPECT_EQ(head_lines(got[1])[0], "HTTP/1.1 200 OK\r");
  }
}

// Submitting forgets the reading (the next health counts the new job), and a database that
// cannot be read is reported by health once the reading is older than the TTL.
TEST_F(PrebuiltResultTest, HealthCountsANewJobAtOnceAndReportsAnUnreadableDatabase) {
  start_with_results(config());
  const std::string post_body = selftest_spec(500, 10).dump();
  RawSocket s(svc->port);
  s.send(get_request("/api/health") + "POST /api/jobs?cache=false HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\nContent-Length: " +
         std::to_string(post_body.size()) + "\r\n\r\n" + post_body + get_request("/api/health"));
  const auto got = read_responses(s, 3);
  ASSERT_EQ(got.size(), 3u);
  ASSERT_EQ(status_of(got[1]), 202) << got[1];
  auto total = [](const json& h) {
    std::int64_t n = 0;
    for (auto& [k, v] : h["jobs"].items()) n += v.get<std::int64_t>();
    return n;
  };
  EXPECT_EQ(total(json::parse(body_of(got[2]))), total(json::parse(body_of(got[0]))) + 1);

  ASSERT_EQ(status_of(fetch(get_request("/api/health"))), 200);  // a fresh reading
  {
    scole::db::Connection c(dir.file("scole.db"));
    c.exec_script("PRAGMA foreign_keys=OFF; PRAGMA legacy_alter_table=ON; ALTER TABLE jobs RENAME TO jobs_gone;");
  }
  std::this_thread::sleep_for(scole::server::Service::kStoreHealthTtl + std::chrono::milliseconds(20));
  const std::string broken = fetch(get_request("/api/health"));
  EXPECT_EQ(status_of(broken), 503) << broken.substr(0, 300);
  EXPECT_NE(broken.find("database_unavailable"), std::string::npos) << broken.substr(0, 300);
  const auto before = prebuilt();
  EXPECT_EQ(status_of(fetch(get_request("/api/health"))), 503) << "no reading is kept from a failed one";
  EXPECT_EQ(prebuilt(), before);
}

// The loop keeps the health text it built while nothing in it changes but the uptime: a change
// (here the result cache's hits) is in the next answer, and the uptime is always the current one.
TEST_F(PrebuiltResultTest, HealthFromTheLoopFollowsEveryLiveChange) {
  start_with_results(config());
  ASSERT_EQ(status_of(fetch(get_request(url(big)))), 200);  // cached now
  bool from_loop = false;
  for (int attempt = 0; attempt < 5 && !from_loop; ++attempt) {
    std::this_thread::sleep_for(scole::server::Service::kStoreHealthTtl);  // no reading left
    const auto before = prebuilt();
    RawSocket s(svc->port);
    s.send(get_request("/api/health") + get_request("/api/health") + get_request("/api/health") + get_request(url(big)) +
           get_request("/api/health"));
    const auto got = read_responses(s, 5);
    ASSERT_EQ(got.size(), 5u);
    from_loop = prebuilt() == before + 4;
    if (!from_loop) continue;  // the machine stalled the loop past the TTL: again
    const json h1 = json::parse(body_of(got[1])), h2 = json::parse(body_of(got[2])), h3 = json::parse(body_of(got[4]));
    EXPECT_LT(h1["uptime_s"].get<double>(), h2["uptime_s"].get<double>());
    EXPECT_LT(h2["uptime_s"].get<double>(), h3["uptime_s"].get<double>());
    EXPECT_EQ(h2["result_cache"]["hits"], h1["result_cache"]["hits"]);
    EXPECT_EQ(h3["result_cache"]["hits"].get<int>(), h2["result_cache"]["hits"].get<int>() + 1);
  }
  EXPECT_TRUE(from_loop) << "the loop never answered health";
}
