// Shutdown (SIGTERM, Service::stop): the queue closes first, running jobs are stopped at once
// (their processes killed) and go back to "queued", and they run at the next start.
#include "test_support.hpp"

#include "db/job_store.hpp"

using namespace scole::test;

namespace {

TEST(Shutdown, SigtermStopsJobsThatReportNoProgressAndTheyRunAtTheNextStart) {
  TempDir dir;
  const std::string db = dir.file("scole.db");
  std::vector<std::string> running, queued;
  {
    ChildServer child(db, dir.file("server.log"), 2);
    auto c = child.client();
    // Two jobs that reach no progress point for a minute, then three behind them.
    for (int i = 0; i < 2; ++i)
      running.push_back(submit(c, {{"kind", "selftest"}, {"params", {{"steps", 1}, {"step_ms", 0}, {"block_ms", 60000 + i}}}}));
    for (const auto& id : running) ASSERT_FALSE(id.empty());
    for (int i = 0; i < 3; ++i) queued.push_back(submit(c, selftest_spec(1 + i, 0)));
    for (const auto& id : running) ASSERT_EQ(wait_for(c, id, 10, "running")["status"], "running") << id;
    c.stop();  // no idle keep-alive connection for the server to wait on
    // A deadline, not a speed test: waiting for the jobs would take a minute.
    EXPECT_EQ(child.terminate_within(30.0), 0) << "scole serve did not exit within 30 s of SIGTERM: it waited for its jobs";
  }
  {
    scole::db::SqliteJobStore store(db);
    for (const auto& id : running) {
      const auto rec = store.get(id);
      EXPECT_EQ(rec->status, "queued") << id;
      EXPECT_EQ(rec->attempts, 0) << "an interruption by shutdown is not an attempt";
    }
    for (const auto& id : queued) EXPECT_EQ(store.get(id)->status, "queued") << id << ": started during shutdown";
  }
  ChildServer child(db, dir.file("server.log"), 2);
  auto c = child.client();
  for (const auto& id : running) EXPECT_EQ(wait_for(c, id, 10, "running")["status"], "running") << id;
  for (const auto& id : running) c.Delete(("/api/jobs/" + id).c_str());
  for (const auto& id : queued) EXPECT_EQ(wait_for(c, id, 20)["status"], "succeeded") << id;
}

TEST(Shutdown, StopReturnsPromptlyWithBlockedJobsAndStartsNoQueuedOne) {
  TempDir dir;
  auto cfg = config_in(dir, 2);
  std::vector<std::string> ids;
  {
    RunningService svc(cfg);
    auto c = svc.client();
    for (int i = 0; i < 2; ++i)
      ids.push_back(submit(c, {{"kind", "selftest"}, {"params", {{"steps", 1}, {"step_ms", 0}, {"block_ms", 60000 + i}}}}));
    ids.push_back(submit(c, selftest_spec(1, 0)));
    ASSERT_EQ(wait_for(c, ids[0], 10, "running")["status"], "running");
    ASSERT_EQ(wait_for(c, ids[1], 10, "running")["status"], "running");
    std::atomic<bool> stopped{false};
    std::thread stopper([&] {
      svc.stop();
      stopped = true;
    });
    // A deadline, not a speed test: waiting for the blocked jobs would take a minute.
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (!stopped && std::chrono::steady_clock::now() < end) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    EXPECT_TRUE(stopped) << "Service::stop() did not return within 30 s: it waited for the blocked jobs";
    stopper.join();
  }
  scole::db::SqliteJobStore store(cfg.db_path);
  for (const auto& id : ids) EXPECT_EQ(store.get(id)->status, "queued") << id;
}

}  // namespace
