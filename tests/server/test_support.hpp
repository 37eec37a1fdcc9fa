#pragma once
// Shared helpers of the server tests: temp folders, an in-process service on an ephemeral
// loopback port, HTTP helpers, a child `scole serve` process.
#include <gtest/gtest.h>
#include <httplib.h>
#include <signal.h>
#include <spdlog/spdlog.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <thread>

#include "server/service.hpp"

namespace scole::test {

using nlohmann::json;
namespace fs = std::filesystem;

struct TempDir {
  fs::path path;
  TempDir() {
    std::random_device rd;
    path = fs::temp_directory_path() / ("scole-test-" + std::to_string(::getpid()) + "-" + std::to_string(rd()));
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  std::string file(const std::string& name) const { return (path / name).string(); }
};

inline void write_file(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

inline void quiet_logs() { spdlog::set_level(spdlog::level::warn); }

// A service running in this process on 127.0.0.1:<any free port>.
struct RunningService {
  std::unique_ptr<server::Service> service;
  std::thread thread;
  int port = 0;

  explicit RunningService(server::ServiceConfig cfg) {
    quiet_logs();
    cfg.host = "127.0.0.1";
    cfg.port = 0;
    service = std::make_unique<server::Service>(cfg);
    port = service->start();
    thread = std::thread([this] { service->run(); });
  }
  ~RunningService() { stop(); }
  void stop() {
    if (!service) return;
    service->stop();
    if (thread.joinable()) thread.join();
    service.reset();
  }
  httplib::Client client() const {
    httplib::Client c("127.0.0.1", port);
    c.set_connection_timeout(5);
    c.set_read_timeout(20);
    return c;
  }
};

inline server::ServiceConfig config_in(const TempDir& dir, int workers = 2) {
  server::ServiceConfig c;
  c.db_path = dir.file("scole.db");
  c.web_dir = dir.file("web");
  c.workers = workers;
  c.http_threads = 16;
  c.runner_executable = SCOLE_EXE;  // jobs run in `scole job-runner` processes (this binary is the test)
  return c;
}

inline json body_json(const httplib::Result& r) {
  if (!r) return json();
  try {
    return json::parse(r->body);
  } catch (...) {
    return json();
  }
}

// Asserts an error response: status, JSON {"error":{"code","message","field"}}.
inline void expect_error(const httplib::Result& r, int status, const std::string& code) {
  ASSERT_TRUE(r) << "no response";
  EXPECT_EQ(r->status, status) << r->body;
  EXPECT_NE(r->get_header_value("Content-Type").find("application/json"), std::string::npos) << r->body;
  const json b = body_json(r);
  ASSERT_TRUE(b.is_object() && b.contains("error")) << r->body;
  EXPECT_EQ(b["error"].value("code", ""), code) << r->body;
  EXPECT_TRUE(b["error"]["message"].is_string());
  EXPECT_TRUE(b["error"].contains("field"));
}

inline json selftest_spec(int steps, int step_ms, bool fail = false) {
  return {{"kind", "selftest"}, {"params", {{"steps", steps}, {"step_ms", step_ms}, {"fail", fail}}}};
}

// POST /api/jobs; returns the job id (empty on failure).
inline std::string submit(httplib::Client& c, const json& spec, bool cache = false, int* status = nullptr) {
  auto r = c.Post(cache ? "/api/jobs" : "/api/jobs?cache=false", spec.dump(), "application/json");
  if (status) *status = r ? r->status : -100 - static_cast<int>(r.error());  // -100 - httplib::Error
  if (!r || (r->status != 202 && r->status != 200)) return {};
  return body_json(r).value("id", "");
}

inline json get_job(httplib::Client& c, const std::string& id) { return body_json(c.Get(("/api/jobs/" + id).c_str())); }

inline bool is_terminal(const std::string& s) { return s == "succeeded" || s == "failed" || s == "cancelled"; }

// Polls until the job reaches a terminal status (or `want`), or the timeout expires.
inline json wait_for(httplib::Client& c, const std::string& id, double timeout_s = 20,
                     const std::string& want = "") {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  json j;
  while (std::chrono::steady_clock::now() < end) {
    j = get_job(c, id);
    const std::string s = j.value("status", "");
    if (want.empty() ? is_terminal(s) : s == want) return j;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return j;
}

// A child `scole serve` process on a free port; killed (SIGKILL) on destruction if alive.
struct ChildServer {
  pid_t pid = -1;
  int port = 0;

  ChildServer(const std::string& db, const std::string& log, int workers = 2) {
    int out[2];
    if (pipe(out) != 0) throw std::runtime_error("pipe");
    // Everything the child needs is prepared before fork (no allocation after it).
    const std::string w = std::to_string(workers);
    const char* db_path = db.c_str();
    const char* log_path = log.c_str();
    const char* workers_arg = w.c_str();
    pid = fork();
    if (pid == 0) {
      prctl(PR_SET_PDEATHSIG, SIGKILL);  // never outlive the test
      dup2(out[1], STDOUT_FILENO);
      close(out[0]);
      close(out[1]);
      const int fd = open(log_path, O_WRONLY | O_CREAT | O_APPEND, 0644);
      if (fd >= 0) dup2(fd, STDERR_FILENO);
      // --max-attempts above the kill -9 test's 3 kills: a job running at every kill must still be
      // re-queued (the retry limit itself is tested in the db suite).
      execl(SCOLE_EXE, SCOLE_EXE, "serve", "--port", "0", "--db", db_path, "--workers", workers_arg, "--log-level",
            "info", "--max-attempts", "10", static_cast<char*>(nullptr));
      _exit(127);
    }
    close(out[1]);
    // Read the "scole listening on http://127.0.0.1:PORT" line.
    std::string line;
    char ch;
    while (read(out[0], &ch, 1) == 1) {
      if (ch == '\n') break;
      line += ch;
    }
    close(out[0]);
    const auto colon = line.rfind(':');
    if (line.find("listening on") == std::string::npos || colon == std::string::npos)
      throw std::runtime_error("child server did not start: '" + line + "'");
    port = std::stoi(line.substr(colon + 1));
  }
  ~ChildServer() {
    if (pid > 0) kill9();
  }
  void kill9() {
    ::kill(pid, SIGKILL);
    int st = 0;
    waitpid(pid, &st, 0);
    pid = -1;
  }
  int terminate() {  // SIGTERM, returns the exit status
    ::kill(pid, SIGTERM);
    int st = 0;
    waitpid(pid, &st, 0);
    pid = -1;
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  }
  // SIGTERM, then waits up to timeout_s: the exit status, or -2 if it was still running then
  // (it is killed on destruction).
  int terminate_within(double timeout_s) {
    ::kill(pid, SIGTERM);
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    int st = 0;
    while (std::chrono::steady_clock::now() < end) {
      if (waitpid(pid, &st, WNOHANG) == pid) {
        pid = -1;
        return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return -2;
  }
  httplib::Client client() const {
    httplib::Client c("127.0.0.1", port);
    c.set_connection_timeout(5);
    c.set_read_timeout(20);
    return c;
  }
};

}  // namespace scole::test
