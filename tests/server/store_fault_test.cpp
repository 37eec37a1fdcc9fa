// A full disk (simulated with the store's max_page_count hook): writes fail with SQLITE_FULL.
// No acknowledged job may stay queued forever and no computed result may be lost: the workers
// retry every state change until the store takes it, and /api/health reports the failures.
#include "test_support.hpp"

#include "db/job_store.hpp"

using namespace scole::test;

namespace {

json health_of(httplib::Client& c) { return body_json(c.Get("/api/health")); }

json padded_spec(int steps, int step_ms, int result_kb) {
  return {{"kind", "selftest"}, {"params", {{"steps", steps}, {"step_ms", step_ms}, {"result_kb", result_kb}}}};
}

TEST(StoreFaults, AFullDiskLosesNoAcknowledgedJobAndNoComputedResult) {
  TempDir dir;
  RunningService svc(config_in(dir, 2));
  auto& store = svc.service->store();
  auto c = svc.client();

  // Two jobs computing for 3 s whose 64 KiB results need new pages, three acknowledged behind them.
  std::vector<std::string> computing, queued, fillers;
  for (int i = 0; i < 2; ++i) computing.push_back(submit(c, padded_spec(300 + i, 10, 64)));
  for (const auto& id : computing) ASSERT_EQ(wait_for(c, id, 10, "running")["status"], "running");
  for (int i = 0; i < 3; ++i) queued.push_back(submit(c, padded_spec(1 + i, 0, 16)));
  for (const auto& id : queued) ASSERT_FALSE(id.empty());

  // The disk fills up: no page beyond the current ones, and submissions take the space left
  // (each one accepted is acknowledged like any other).
  store.set_max_page_count(store.page_count());
  for (int i = 0; i < 1000; ++i) {
    auto r = c.Post("/api/jobs?cache=false", selftest_spec(1 + i, 0).dump(), "application/json");
    ASSERT_TRUE(r);
    if (r->status == 202) {
      fillers.push_back(body_json(r)["id"]);
      continue;
    }
    ASSERT_EQ(r->status, 503) << r->body;
    ASSERT_EQ(body_json(r)["error"]["code"], "database_error") << r->body;
    break;
  }
  for (const auto& id : computing)
    ASSERT_EQ(get_job(c, id)["status"], "running") << "the store filled up too late for this test";

  // The results are computed but cannot be stored: the jobs stay running, the workers retry.
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  json h;
  bool computed = false;
  do {
    h = health_of(c);
    computed = true;
    for (const auto& id : computing) {
      const json j = get_job(c, id);
      computed = computed && j["status"] == "running" && j["progress"] == 1.0;
    }
    if (computed && h["store"]["write_failures"].get<int>() >= 2) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  } while (std::chrono::steady_clock::now() < end);
  ASSERT_TRUE(computed) << "the results were not held while the store was full";
  ASSERT_GE(h["store"]["write_failures"].get<int>(), 2) << h.dump();
  EXPECT_EQ(h["status"], "degraded") << h.dump();
  EXPECT_NE(h["store"]["last_write_error"].get<std::string>().find("full"), std::string::npos) << h.dump();
  EXPECT_TRUE(h["store"]["last_write_error_at"].is_string()) << h.dump();

  // Space again: every acknowledged job ends, with its result.
  store.set_max_page_count(0);
  for (const auto& ids : {computing, queued, fillers})
    for (const auto& id : ids) {
      const json j = wait_for(c, id, 60);
      ASSERT_EQ(j["status"], "succeeded") << j.dump();
      const json result = body_json(c.Get(("/api/jobs/" + id + "/result").c_str()));
      EXPECT_EQ(result["steps"], j["spec"]["params"]["steps"]) << id;
      EXPECT_EQ(result.value("padding", "").size(), j["spec"]["params"]["result_kb"].get<size_t>() * 1024) << id;
    }
  h = health_of(c);
  EXPECT_EQ(h["status"], "ok") << h.dump();
  EXPECT_EQ(h["jobs"]["queued"], 0) << h.dump();
  EXPECT_EQ(h["jobs"]["running"], 0) << h.dump();
  std::cout << "[ figures ] full disk: " << computing.size() + queued.size() + fillers.size()
            << " acknowledged jobs all succeeded after " << h["store"]["write_failures"] << " failed store writes\n";
}

TEST(StoreFaults, AResultTheStoreRefusesFailsItsJobWithoutSqliteText) {
  TempDir dir;
  RunningService svc(config_in(dir, 1));
  auto& store = svc.service->store();
  auto c = svc.client();

  // SQLite refuses any value above 64 KiB (SQLITE_TOOBIG): trying again cannot help.
  store.set_max_value_bytes(64 * 1024);
  const std::string id = submit(c, padded_spec(1, 0, 128));
  ASSERT_FALSE(id.empty());
  const json j = wait_for(c, id, 60);
  ASSERT_EQ(j["status"], "failed") << "a refused result must fail its job, not be retried forever: " << j.dump();
  EXPECT_EQ(j["error"]["code"], "result_not_stored") << j.dump();
  const std::string message = j["error"]["message"];
  EXPECT_NE(message.find("the database could not store the result"), std::string::npos) << message;
  for (const char* sqlite_text : {"too big", "bind", "step", "INSERT", "UPDATE", "SQL"})
    EXPECT_EQ(message.find(sqlite_text), std::string::npos) << "SQLite's text in the job's error: " << message;

  // The worker goes on: the next job is stored as usual.
  store.set_max_value_bytes(0);
  const std::string next = submit(c, padded_spec(2, 0, 128));
  EXPECT_EQ(wait_for(c, next, 60)["status"], "succeeded");
}

}  // namespace
