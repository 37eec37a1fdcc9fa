// The jobs API: submit, poll, result, fields, cancel, list, cache, limits.
#include "test_support.hpp"

using namespace scole::test;

namespace {

struct JobsTest : ::testing::Test {
  TempDir dir;
  std::unique_ptr<RunningService> svc;
  void SetUp() override { start(config_in(dir)); }
  void start(scole::server::ServiceConfig cfg) {
    svc.reset();
    svc = std::make_unique<RunningService>(cfg);
  }
};

TEST_F(JobsTest, SubmitPollAndFetchTheResult) {
  auto c = svc->client();
  auto r = c.Post("/api/jobs", selftest_spec(3, 5).dump(), "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 202) << r->body;
  const json accepted = json::parse(r->body);
  EXPECT_EQ(accepted["status"], "queued");
  const std::string id = accepted["id"];
  EXPECT_EQ(r->get_header_value("Location"), "/api/jobs/" + id);

  const json j = wait_for(c, id);
  EXPECT_EQ(j["status"], "succeeded") << j.dump();
  EXPECT_EQ(j["id"], id);
  EXPECT_EQ(j["kind"], "selftest");
  EXPECT_DOUBLE_EQ(j["progress"].get<double>(), 1.0);
  EXPECT_TRUE(j["created_at"].is_string());
  EXPECT_TRUE(j["started_at"].is_string());
  EXPECT_TRUE(j["finished_at"].is_string());
  EXPECT_TRUE(j["error"].is_null());
  EXPECT_EQ(j["attempts"], 1);
  // The stored spec is the normalized one (defaults filled in).
  EXPECT_EQ(j["spec"], json::parse(R"({"kind":"selftest","params":{"steps":3,"step_ms":5,"fail":false,"crash":"none",)"
                                   R"("allocate_mb":0,"block_ms":0,"result_kb":0}})"));
  EXPECT_EQ(j["result_url"], "/api/jobs/" + id + "/result");

  r = c.Get(("/api/jobs/" + id + "/result").c_str());
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(json::parse(r->body), json({{"steps", 3}}));

  r = c.Get(("/api/jobs/" + id + "/result?fields=steps").c_str());
  ASSERT_TRUE(r);
  EXPECT_EQ(json::parse(r->body), json({{"steps", 3}}));
  expect_error(c.Get(("/api/jobs/" + id + "/result?fields=steps,nope").c_str()), 400, "invalid_field");
  // An empty list of fields is a mistake, not a request for nothing ({}).
  for (const char* empty : {"?fields=", "?fields=,", "?fields=%20"})
    expect_error(c.Get(("/api/jobs/" + id + "/result" + empty).c_str()), 400, "invalid_field");
}

TEST_F(JobsTest, ProgressAndStageAreReportedWhileRunning) {
  auto c = svc->client();
  const std::string id = submit(c, selftest_spec(200, 10));
  ASSERT_FALSE(id.empty());
  json j = wait_for(c, id, 10, "running");
  ASSERT_EQ(j["status"], "running");
  // The first step's progress, whenever it comes (the job has 200 steps of 10 ms).
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  do {
    j = get_job(c, id);
    if (j["status"] != "running" || j["progress"].get<double>() > 0.0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  } while (std::chrono::steady_clock::now() < end);
  ASSERT_EQ(j["status"], "running") << j.dump();
  EXPECT_GT(j["progress"].get<double>(), 0.0);
  EXPECT_LT(j["progress"].get<double>(), 1.0);
  EXPECT_EQ(j["stage"].get<std::string>().rfind("step ", 0), 0u) << j.dump();
  expect_error(c.Get(("/api/jobs/" + id + "/result").c_str()), 409, "not_finished");
  c.Delete(("/api/jobs/" + id).c_str());
}

TEST_F(JobsTest, ResultOfUnknownJobIs404AndOfFailedJobIs409) {
  auto c = svc->client();
  expect_error(c.Get("/api/jobs/doesnotexist"), 404, "job_not_found");
  expect_error(c.Get("/api/jobs/doesnotexist/result"), 404, "job_not_found");
  const std::string id = submit(c, selftest_spec(1, 0, true));
  const json j = wait_for(c, id);
  EXPECT_EQ(j["status"], "failed");
  EXPECT_EQ(j["error"]["code"], "numerical_failure");
  EXPECT_NE(j["error"]["message"].get<std::string>().find("failure requested"), std::string::npos);
  expect_error(c.Get(("/api/jobs/" + id + "/result").c_str()), 409, "job_failed");
}

TEST_F(JobsTest, CancelARunningJobStopsItAtTheNextProgressPoint) {
  auto c = svc->client();
  const std::string id = submit(c, selftest_spec(1000, 60));  // 60 s if not cancelled
  ASSERT_EQ(wait_for(c, id, 10, "running")["status"], "running");
  auto r = c.Delete(("/api/jobs/" + id).c_str());
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 202) << r->body;
  EXPECT_EQ(json::parse(r->body)["cancel_requested"], true);
  // Stopped, not run to its end: cancelled with most of its steps undone (no clock involved).
  const json j = wait_for(c, id, 30);
  EXPECT_EQ(j["status"], "cancelled") << j.dump();
  EXPECT_LT(j["progress"].get<double>(), 0.5) << j.dump();
  expect_error(c.Get(("/api/jobs/" + id + "/result").c_str()), 409, "job_cancelled");
  expect_error(c.Delete(("/api/jobs/" + id).c_str()), 409, "already_finished");
  expect_error(c.Delete("/api/jobs/doesnotexist"), 404, "job_not_found");
}

TEST_F(JobsTest, CancelAQueuedJobNeverRunsIt) {
  auto cfg = config_in(dir, 1);
  start(cfg);
  auto c = svc->client();
  const std::string blocker = submit(c, selftest_spec(1000, 10));
  const std::string queued = submit(c, selftest_spec(1, 0));
  ASSERT_EQ(wait_for(c, blocker, 10, "running")["status"], "running");
  auto r = c.Delete(("/api/jobs/" + queued).c_str());
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(json::parse(r->body)["status"], "cancelled");
  c.Delete(("/api/jobs/" + blocker).c_str());
  EXPECT_EQ(wait_for(c, blocker)["status"], "cancelled");
  const json j = get_job(c, queued);
  EXPECT_EQ(j["status"], "cancelled");
  EXPECT_EQ(j["attempts"], 0);
  EXPECT_TRUE(j["started_at"].is_null());
}

TEST_F(JobsTest, ListFiltersByStatusAndKindWithPaging) {
  auto c = svc->client();
  std::vector<std::string> ids;
  for (int i = 0; i < 5; ++i) ids.push_back(submit(c, selftest_spec(1, 0)));
  const std::string failing = submit(c, selftest_spec(1, 0, true));
  for (const auto& id : ids) wait_for(c, id);
  wait_for(c, failing);

  json l = body_json(c.Get("/api/jobs"));
  EXPECT_EQ(l["total"], 6);
  EXPECT_EQ(l["jobs"].size(), 6u);
  EXPECT_EQ(l["jobs"][0]["id"], failing);  // newest first
  l = body_json(c.Get("/api/jobs?status=succeeded&kind=selftest&limit=2&offset=1"));
  EXPECT_EQ(l["total"], 5);
  EXPECT_EQ(l["limit"], 2);
  EXPECT_EQ(l["offset"], 1);
  ASSERT_EQ(l["jobs"].size(), 2u);
  EXPECT_EQ(l["jobs"][0]["id"], ids[3]);
  EXPECT_EQ(l["jobs"][1]["id"], ids[2]);
  l = body_json(c.Get("/api/jobs?status=failed"));
  EXPECT_EQ(l["total"], 1);
  l = body_json(c.Get("/api/jobs?kind=modes-that-does-not-exist"));
  EXPECT_EQ(l["total"], 0);
  expect_error(c.Get("/api/jobs?status=bogus"), 400, "invalid_field");
  expect_error(c.Get("/api/jobs?limit=0"), 400, "invalid_field");
  expect_error(c.Get("/api/jobs?limit=abc"), 400, "invalid_field");
  expect_error(c.Get("/api/jobs?offset=-1"), 400, "invalid_field");
}

TEST_F(JobsTest, IdenticalSpecsAreAnsweredFromTheStoredResult) {
  auto c = svc->client();
  // Spelled differently, identical once normalized (defaults filled in).
  auto r = c.Post("/api/jobs", R"({"kind":"selftest","params":{"steps":2}})", "application/json");
  ASSERT_EQ(r->status, 202);
  const std::string first = json::parse(r->body)["id"];
  ASSERT_EQ(wait_for(c, first)["status"], "succeeded");

  r = c.Post("/api/jobs", R"({"params":{"step_ms":10,"steps":2,"fail":false},"kind":"selftest"})", "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200) << r->body;
  const json hit = json::parse(r->body);
  EXPECT_EQ(hit["status"], "succeeded");
  EXPECT_EQ(hit["cached"], true);
  EXPECT_EQ(hit["cached_from"], first);
  const json j = get_job(c, hit["id"]);
  EXPECT_EQ(j["cached"], true);
  EXPECT_EQ(j["attempts"], 0);
  EXPECT_EQ(body_json(c.Get(("/api/jobs/" + hit["id"].get<std::string>() + "/result").c_str())), json({{"steps", 2}}));

  // ?cache=false computes again.
  r = c.Post("/api/jobs?cache=false", R"({"kind":"selftest","params":{"steps":2}})", "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 202);
  EXPECT_EQ(json::parse(r->body)["cached"], false);
  expect_error(c.Post("/api/jobs?cache=maybe", R"({"kind":"selftest"})", "application/json"), 400, "invalid_field");
  // A failed job is not a cache entry.
  const std::string f1 = submit(c, selftest_spec(1, 0, true), true);
  wait_for(c, f1);
  int status = 0;
  submit(c, selftest_spec(1, 0, true), true, &status);
  EXPECT_EQ(status, 202);
}

TEST_F(JobsTest, FullQueueAnswers503WithJsonError) {
  auto cfg = config_in(dir, 1);
  cfg.queue_capacity = 3;
  start(cfg);
  auto c = svc->client();
  std::vector<std::string> ids;
  ids.push_back(submit(c, selftest_spec(1000, 10)));
  ASSERT_EQ(wait_for(c, ids[0], 10, "running")["status"], "running");
  for (int i = 0; i < 3; ++i) {
    int st = 0;
    ids.push_back(submit(c, selftest_spec(1000, 10), false, &st));
    EXPECT_EQ(st, 202);
  }
  auto r = c.Post("/api/jobs?cache=false", selftest_spec(1, 0).dump(), "application/json");
  expect_error(r, 503, "queue_full");
  EXPECT_EQ(r->get_header_value("Retry-After"), "5");
  EXPECT_EQ(body_json(c.Get("/api/health"))["queue"]["depth"], 3);
  // Cancelling a queued job frees its place.
  ASSERT_EQ(c.Delete(("/api/jobs/" + ids[3]).c_str())->status, 200);
  int st = 0;
  ids.push_back(submit(c, selftest_spec(1, 0), false, &st));
  EXPECT_EQ(st, 202);
  for (const auto& id : ids) c.Delete(("/api/jobs/" + id).c_str());
}

TEST_F(JobsTest, JobsOverTheTimeLimitFailWithTimeout) {
  auto cfg = config_in(dir, 1);
  cfg.job_timeout_s = 0.2;
  start(cfg);
  auto c = svc->client();
  const std::string id = submit(c, selftest_spec(1000, 60));  // 60 s without the limit
  const json j = wait_for(c, id, 30);
  EXPECT_EQ(j["status"], "failed") << j.dump();
  EXPECT_EQ(j["error"]["code"], "timeout") << j.dump();
}

TEST_F(JobsTest, ResultsOverTheSizeLimitFail) {
  auto cfg = config_in(dir, 1);
  cfg.max_result_bytes = 5;  // {"steps":1} is 11 bytes
  start(cfg);
  auto c = svc->client();
  const std::string id = submit(c, selftest_spec(1, 0));
  const json j = wait_for(c, id, 5);
  EXPECT_EQ(j["status"], "failed");
  EXPECT_EQ(j["error"]["code"], "result_too_large") << j.dump();
}

}  // namespace

namespace {

TEST_F(JobsTest, AManeuverJobRunsThroughTheQueueWithProgressAndParts) {
  // The wave-2 kind through the same queue, store and routes as every other kind.
  auto c = svc->client();
  const json spec = {{"kind", "maneuver"}, {"params", {{"shape_control", true}, {"control", "natural"}, {"duration_s", 6}}}};
  const std::string id = submit(c, spec);
  ASSERT_FALSE(id.empty());
  const json j = wait_for(c, id, 120);
  ASSERT_EQ(j["status"], "succeeded") << j.dump();
  EXPECT_DOUBLE_EQ(j["progress"].get<double>(), 1.0);
  const json part = body_json(c.Get(("/api/jobs/" + id + "/result?fields=summary,maneuver").c_str()));
  EXPECT_EQ(part.size(), 2u);
  EXPECT_NEAR(part["maneuver"]["final_time_s"].get<double>(), 4.432, 0.01);
  EXPECT_NEAR(part["summary"]["steady_shuttle_moment_x_ft_lb"].get<double>(), -26.0, 0.1 * 26.0);  // Fig. 14b
  // Bad maneuver params never reach the queue.
  auto r = c.Post("/api/jobs", json({{"kind", "maneuver"}, {"params", {{"control", "lqg"}}}}).dump(), "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400);
  EXPECT_EQ(json::parse(r->body)["error"]["field"], "params.control");
}

}  // namespace
