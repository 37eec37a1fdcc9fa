// Jobs in their own processes: a crash, running out of memory, a job that never reports progress
// or a too large result fails (or stops) only that job; the server keeps serving.
#include "test_support.hpp"

#include "server/job_process.hpp"
#include "server/thread_tokens.hpp"
#include "api/job_kind.hpp"

#include <unistd.h>

#include <algorithm>
#include <thread>

using namespace scole::test;

namespace {

json diagnostic_spec(json params) {
  params.emplace("steps", 1);
  params.emplace("step_ms", 0);
  return {{"kind", "selftest"}, {"params", params}};
}

struct IsolationTest : ::testing::Test {
  TempDir dir;
  std::unique_ptr<RunningService> svc;
  void SetUp() override { start(config_in(dir)); }
  void start(scole::server::ServiceConfig cfg) {
    svc.reset();
    svc = std::make_unique<RunningService>(cfg);
  }
  void expect_next_job_succeeds(httplib::Client& c) {
    const std::string next = submit(c, selftest_spec(2, 0));
    ASSERT_FALSE(next.empty());
    EXPECT_EQ(wait_for(c, next, 20)["status"], "succeeded");
  }
};

TEST_F(IsolationTest, ACrashingJobFailsAsCrashedOnceAndTheServerServesTheNextJob) {
  auto c = svc->client();
  for (const auto& [crash, signal] : {std::pair{"segfault", "signal 11 (SIGSEGV)"}, std::pair{"abort", "signal 6 (SIGABRT)"}}) {
    const std::string id = submit(c, diagnostic_spec({{"crash", crash}, {"steps", 3}}));
    ASSERT_FALSE(id.empty()) << crash;
    const json j = wait_for(c, id, 20);
    EXPECT_EQ(j["status"], "failed") << j.dump();
    EXPECT_EQ(j["error"]["code"], "crashed") << j.dump();
    EXPECT_NE(j["error"]["message"].get<std::string>().find(signal), std::string::npos) << j.dump();
    EXPECT_EQ(j["attempts"], 1) << "a crashed job is not re-queued";
    expect_next_job_succeeds(c);
  }
  EXPECT_EQ(c.Get("/api/health")->status, 200);
}

TEST_F(IsolationTest, ACrashedJobIsNotRunAgainAfterARestart) {
  auto cfg = config_in(dir, 1);
  start(cfg);
  auto c = svc->client();
  const std::string id = submit(c, diagnostic_spec({{"crash", "segfault"}}));
  ASSERT_EQ(wait_for(c, id, 20)["status"], "failed");
  start(cfg);
  auto again = svc->client();
  const json j = get_job(again, id);
  EXPECT_EQ(j["status"], "failed");
  EXPECT_EQ(j["attempts"], 1);
}

TEST_F(IsolationTest, AJobOverTheMemoryLimitFailsWithOutOfMemory) {
  auto cfg = config_in(dir, 1);
  cfg.job_memory_mb = 512;
  start(cfg);
  auto c = svc->client();
  const std::string big = submit(c, diagnostic_spec({{"allocate_mb", 2048}}));
  json j = wait_for(c, big, 30);
  EXPECT_EQ(j["status"], "failed") << j.dump();
  EXPECT_EQ(j["error"]["code"], "out_of_memory") << j.dump();
  // Below the limit the same job succeeds, having touched its memory.
  const std::string small = submit(c, diagnostic_spec({{"allocate_mb", 64}}));
  j = wait_for(c, small, 30);
  ASSERT_EQ(j["status"], "succeeded") << j.dump();
  EXPECT_EQ(body_json(c.Get(("/api/jobs/" + small + "/result").c_str()))["allocated_mb"], 64);
}

TEST_F(IsolationTest, TheTimeLimitStopsAJobThatNeverReportsProgress) {
  auto cfg = config_in(dir, 1);
  cfg.job_timeout_s = 0.3;
  start(cfg);
  auto c = svc->client();
  // A 20 s step (reaches no progress point for 20 s), and a job blocking for a minute.
  for (const json& spec : {selftest_spec(2, 10000), diagnostic_spec({{"block_ms", 60000}})}) {
    const std::string id = submit(c, spec);
    const json j = wait_for(c, id, 8);
    EXPECT_EQ(j["status"], "failed") << spec.dump() << " -> " << j.dump();
    EXPECT_EQ(j["error"]["code"], "timeout") << j.dump();
  }
  expect_next_job_succeeds(c);
}

TEST_F(IsolationTest, CancelStopsAJobThatNeverReportsProgress) {
  auto c = svc->client();
  const std::string id = submit(c, diagnostic_spec({{"block_ms", 60000}}));
  ASSERT_EQ(wait_for(c, id, 10, "running")["status"], "running");
  auto r = c.Delete(("/api/jobs/" + id).c_str());
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 202) << r->body;
  const json j = wait_for(c, id, 8);
  EXPECT_EQ(j["status"], "cancelled") << j.dump();
  EXPECT_EQ(j["error"]["message"], "cancelled by request");
}

TEST_F(IsolationTest, TheThreadRunnerRefusesACrashAndAnAllocationButRunsOtherJobs) {
  auto cfg = config_in(dir, 1);
  cfg.job_runner = "thread";
  start(cfg);
  auto c = svc->client();
  for (const auto& [params, field] : {std::pair{json{{"crash", "segfault"}}, "params.crash"},
                                      std::pair{json{{"allocate_mb", 64}}, "params.allocate_mb"}}) {
    const std::string id = submit(c, diagnostic_spec(params));
    const json j = wait_for(c, id, 10);
    EXPECT_EQ(j["status"], "failed") << j.dump();
    EXPECT_EQ(j["error"]["code"], "refused_in_thread_mode") << j.dump();
    EXPECT_EQ(j["error"]["field"], field) << j.dump();
  }
  expect_next_job_succeeds(c);
}

TEST_F(IsolationTest, HealthStaysUpWhileJobsCrashInParallel) {
  auto cfg = config_in(dir, 2);
  start(cfg);
  auto c = svc->client();
  std::vector<std::string> ids;
  for (int i = 0; i < 6; ++i) ids.push_back(submit(c, diagnostic_spec({{"crash", i % 2 ? "abort" : "segfault"}, {"steps", 1 + i}})));
  for (const auto& id : ids) EXPECT_EQ(wait_for(c, id, 20)["error"]["code"], "crashed") << id;
  EXPECT_EQ(body_json(c.Get("/api/health"))["jobs"]["failed"], 6);
}

// The real crash of issue 12: a maneuver with a denormal sample_dt_s segfaulted in an Eigen
// product and took the whole server down (and again at every restart). In a child `scole serve`,
// so that the old behaviour failed the test instead of killing the test binary.
TEST(IsolationChild, TheDenormalManeuverFailsOnlyItselfAndTheServerKeepsServing) {
  TempDir dir;
  ChildServer child(dir.file("scole.db"), dir.file("server.log"), 1);
  auto c = child.client();
  int status = 0;
  const std::string id = submit(c, {{"kind", "maneuver"}, {"params", {{"sample_dt_s", 5e-324}}}}, false, &status);
  if (status == 400) {
    // The validation fix has landed: the spec never reaches a worker. The selftest crash tests
    // above keep covering the isolation.
    SUCCEED() << "sample_dt_s = 5e-324 is refused by validation";
  } else {
    ASSERT_FALSE(id.empty()) << status;
    const json j = wait_for(c, id, 120);
    EXPECT_TRUE(is_terminal(j.value("status", ""))) << j.dump();
    std::cout << "[ figures ] denormal maneuver: " << j["status"] << " " << j["error"].dump() << "\n";
  }
  auto health = c.Get("/api/health");
  ASSERT_TRUE(health && health->status == 200) << "the server died";
  const std::string next = submit(c, selftest_spec(2, 0));
  EXPECT_EQ(wait_for(c, next, 20)["status"], "succeeded");
}

TEST(JobProcess, AChildWithoutAResultIsCrashedAndAMissingExecutableIsReported) {
  using namespace scole::server::job_process;
  const auto never_stop = [] { return StopRequest::none; };
  auto out = run_in_child({"/bin/true", 0, 1000}, "{}", {}, never_stop);
  EXPECT_EQ(out.kind, ChildOutcome::Kind::failure);
  EXPECT_EQ(out.failure.code, "crashed");
  EXPECT_NE(out.failure.message.find("exited with status 0 without a result"), std::string::npos) << out.failure.message;
  out = run_in_child({"/nonexistent/scole", 0, 1000}, "{}", {}, never_stop);
  EXPECT_EQ(out.kind, ChildOutcome::Kind::failure);
  EXPECT_EQ(out.failure.code, "internal_error");
  EXPECT_NE(out.failure.message.find("/nonexistent/scole"), std::string::npos) << out.failure.message;
}

TEST(JobProcess, TheProtocolCarriesProgressAndTheResultAndAStopKillsTheChild) {
  using namespace scole::server::job_process;
  const std::string spec = R"({"kind":"selftest","params":{"steps":4,"step_ms":20,"fail":false}})";
  std::vector<double> seen;
  auto out = run_in_child(
      {SCOLE_EXE, 4096, 1 << 20}, spec, [&](double f, std::string_view) { seen.push_back(f); },
      [] { return StopRequest::none; });
  ASSERT_EQ(out.kind, ChildOutcome::Kind::result) << out.failure.code << ": " << out.failure.message;
  EXPECT_EQ(json::parse(out.result), json({{"steps", 4}}));
  ASSERT_FALSE(seen.empty());
  EXPECT_DOUBLE_EQ(seen.back(), 1.0);
  // The result limit: the child is killed as soon as the header announces more.
  out = run_in_child({SCOLE_EXE, 4096, 5}, spec, {}, [] { return StopRequest::none; });
  EXPECT_EQ(out.failure.code, "result_too_large");
  // A stop request kills a child that blocks.
  const std::string blocking = R"({"kind":"selftest","params":{"steps":1,"step_ms":0,"fail":false,"block_ms":60000}})";
  int asked = 0;
  out = run_in_child({SCOLE_EXE, 4096, 1000}, blocking, {}, [&] { return ++asked > 5 ? StopRequest::cancel : StopRequest::none; });
  EXPECT_EQ(out.kind, ChildOutcome::Kind::stopped);
  EXPECT_EQ(out.stop, StopRequest::cancel);
}

}  // namespace

namespace {

// The server's share of the cores (server/thread_tokens.hpp) reaches its job processes: a
// stability sweep in a child takes its loop's extra thread from the pool while it runs, gives it
// back when it ends, and a pool missing tokens (a child killed inside a loop) is refilled.
TEST(JobProcess, AChildTakesItsLoopsThreadsFromTheServersTokensAndGivesThemBack) {
  using namespace scole::server::job_process;
  if (std::thread::hardware_concurrency() < 2) GTEST_SKIP() << "one core: a loop asks for no extra thread";
  scole::server::ThreadTokens pool(3);
  ASSERT_EQ(pool.free_tokens(), 3);
  // About 1,800 angles, a second or so: long enough to see the loop from here.
  const std::string spec = scole::api::normalize_spec(json::parse(R"({"kind":"stability","params":{"step_deg":0.1,"bending":true}})")).dump();
  int fewest_free = pool.tokens();
  auto out = run_in_child({SCOLE_EXE, 4096, 64 << 20, pool.read_fd(), pool.write_fd()}, spec,
                          [&](double f, std::string_view stage) {
                            if (stage == "roll sweep" && f < 0.8) fewest_free = std::min(fewest_free, pool.free_tokens());
                          },
                          [] { return StopRequest::none; });
  ASSERT_EQ(out.kind, ChildOutcome::Kind::result) << out.failure.code << ": " << out.failure.message;
  EXPECT_EQ(fewest_free, pool.tokens() - 1) << "the sweep's loop (one thread per core, 2 here at least) held a token";
  EXPECT_EQ(pool.free_tokens(), pool.tokens()) << "and gave it back";
  // A token that never comes back (its process was killed with it) is put back by refill.
  char token;
  ASSERT_EQ(::read(pool.read_fd(), &token, 1), 1);
  EXPECT_EQ(pool.free_tokens(), pool.tokens() - 1);
  pool.refill();
  EXPECT_EQ(pool.free_tokens(), pool.tokens());
  pool.refill();
  EXPECT_EQ(pool.free_tokens(), pool.tokens()) << "refill tops up, never above the pool's size";
  ASSERT_EQ(::write(pool.write_fd(), "++", 2), 2);
  pool.refill();
  EXPECT_EQ(pool.free_tokens(), pool.tokens()) << "and takes out what a wrong guess put beyond it";
}

// A child killed inside its loop keeps its token: the parent sees its threads before the kill
// and puts that many back at once (the worker pool does, ThreadTokens::give_back_lost), never
// beyond the pool's size.
TEST(JobProcess, AChildKilledInItsLoopIsSeenHoldingItsTokenWhichGoesBack) {
  using namespace scole::server::job_process;
  if (std::thread::hardware_concurrency() < 2) GTEST_SKIP() << "one core: a loop asks for no extra thread";
  scole::server::ThreadTokens pool(3);
  const std::string spec = scole::api::normalize_spec(json::parse(R"({"kind":"stability","params":{"step_deg":0.1,"bending":true}})")).dump();
  bool in_loop = false;
  auto out = run_in_child({SCOLE_EXE, 4096, 64 << 20, pool.read_fd(), pool.write_fd()}, spec,
                          [&](double f, std::string_view stage) { in_loop = in_loop || (stage == "roll sweep" && f < 0.8 && pool.free_tokens() == 2); },
                          [&] { return in_loop ? StopRequest::cancel : StopRequest::none; });
  ASSERT_EQ(out.kind, ChildOutcome::Kind::stopped) << "the sweep ended before it was seen in its loop";
  EXPECT_EQ(out.threads_when_killed, 2);
  EXPECT_EQ(pool.free_tokens(), 2) << "the killed child's token is gone";
  pool.give_back_lost(out.threads_when_killed - 1);
  EXPECT_EQ(pool.free_tokens(), 3);
  pool.give_back_lost(5);
  EXPECT_EQ(pool.free_tokens(), 3) << "never beyond the pool's size";
}

}  // namespace
