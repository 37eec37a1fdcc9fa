// Restart recovery (stop and start on the same file) and kill -9 of a child `scole serve`.
#include "test_support.hpp"

#include <atomic>
#include <mutex>
#include <set>

#include "db/job_store.hpp"

using namespace scole::test;

namespace {

TEST(Recovery, StopAndStartOnTheSameFileFinishesEveryJob) {
  TempDir dir;
  auto cfg = config_in(dir, 1);
  std::vector<std::string> ids;
  {
    RunningService svc(cfg);
    auto c = svc.client();
    ids.push_back(submit(c, selftest_spec(40, 10)));
    for (int i = 0; i < 5; ++i) ids.push_back(submit(c, selftest_spec(1 + i, 1)));
    ASSERT_EQ(wait_for(c, ids[0], 10, "running")["status"], "running");
    svc.stop();  // interrupts the running job: it goes back to "queued"
  }
  {
    scole::db::SqliteJobStore store(cfg.db_path);
    for (const auto& id : ids) {
      auto rec = store.get(id);
      ASSERT_TRUE(rec) << id;
      EXPECT_EQ(rec->status, "queued") << id;
      EXPECT_EQ(rec->attempts, 0) << "an interruption by shutdown is not an attempt";
    }
  }
  RunningService svc(cfg);
  auto c = svc.client();
  for (const auto& id : ids) EXPECT_EQ(wait_for(c, id, 20)["status"], "succeeded") << id;
  EXPECT_EQ(get_job(c, ids[0])["attempts"], 1);
  EXPECT_EQ(body_json(c.Get("/api/jobs"))["total"], static_cast<int>(ids.size()));
}

TEST(Recovery, SigtermShutsTheChildDownCleanly) {
  TempDir dir;
  ChildServer child(dir.file("scole.db"), dir.file("server.log"));
  auto c = child.client();
  ASSERT_EQ(c.Get("/api/health")->status, 200);
  const std::string id = submit(c, selftest_spec(1000, 10));
  ASSERT_EQ(wait_for(c, id, 10, "running")["status"], "running");
  EXPECT_EQ(child.terminate(), 0);
  scole::db::SqliteJobStore store(dir.file("scole.db"));
  EXPECT_EQ(store.get(id)->status, "queued");
}

TEST(Recovery, KillNineLosesNoAcceptedJob) {
  TempDir dir;
  const std::string db = dir.file("scole.db");
  const std::string log = dir.file("server.log");
  std::vector<std::string> accepted;
  int submitted = 0, refused_or_cut = 0;  // refused_or_cut: submissions without a 202
  constexpr int kRounds = 3;
  int seq = 0;
  for (int round = 0; round < kRounds; ++round) {
    ChildServer child(db, log, 2);
    std::atomic<bool> stop{false};
    std::mutex m;
    std::thread submitter([&] {
      auto c = child.client();
      c.set_read_timeout(2);
      while (!stop) {
        int st = 0;
        // Short jobs (5-25 ms) so that some are queued, some running, some done at the kill.
        json spec = selftest_spec(1 + seq % 5, 5);
        spec["params"]["step_ms"] = 1 + (seq++ / 5) % 10;  // distinct specs: no cache hits
        const std::string id = submit(c, spec, false, &st);
        {
          std::lock_guard lock(m);
          ++submitted;
          if (!id.empty()) accepted.push_back(id);
        }
        if (id.empty()) {
          ++refused_or_cut;  // the server is gone (killed mid-request or before it)
          break;
        }
        // Pacing, so that workers finish some jobs between submissions (nothing asserts on time).
        std::this_thread::sleep_for(std::chrono::milliseconds(3));
      }
    });
    // Let jobs be queued, running and finished, then kill -9 in the middle of it all: once this
    // round's server has accepted a number of jobs (a different one each round), however long
    // that takes on a loaded machine.
    const std::size_t before = [&] {
      std::lock_guard lock(m);
      return accepted.size();
    }();
    const std::size_t wanted = 10 + 5 * static_cast<std::size_t>(round);
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    std::size_t got = 0;
    while (std::chrono::steady_clock::now() < give_up) {
      {
        std::lock_guard lock(m);
        got = accepted.size() - before;
      }
      if (got >= wanted) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));  // pacing of the poll
    }
    child.kill9();
    stop = true;
    submitter.join();
    ASSERT_GE(got, wanted) << "round " << round << ": the server accepted only " << got << " jobs in 60 s";
  }

  ChildServer child(db, log, 2);
  auto c = child.client();
  int succeeded = 0, failed = 0, lost = 0, retried = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(180);  // generous: CI runs suites in parallel
  for (const auto& id : accepted) {
    json j;
    do {
      j = get_job(c, id);
      if (!j.contains("status") || is_terminal(j["status"])) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    } while (std::chrono::steady_clock::now() < deadline);
    const std::string s = j.value("status", "");
    if (s == "succeeded") {
      ++succeeded;
      if (j["attempts"].get<int>() > 1) ++retried;
      EXPECT_EQ(body_json(c.Get(("/api/jobs/" + id + "/result").c_str()))["steps"], j["spec"]["params"]["steps"]);
    } else if (s == "failed") {
      ++failed;
      ADD_FAILURE() << id << " failed: " << j.dump();
    } else {
      ++lost;
      ADD_FAILURE() << id << " not accounted for: " << j.dump();
    }
  }
  const json list = body_json(c.Get("/api/jobs?limit=1"));
  EXPECT_GE(list["total"].get<size_t>(), accepted.size());
  EXPECT_EQ(lost, 0);
  std::cout << "[ figures ] kill -9: " << kRounds << " kills; " << submitted << " submissions, " << accepted.size()
            << " accepted (202), " << refused_or_cut << " cut off by a kill; after restart " << succeeded
            << " succeeded (" << retried << " restarted after a kill), " << failed << " failed, " << lost
            << " lost\n";
}

}  // namespace
