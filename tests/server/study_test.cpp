// Studies through the server (api/kinds/study.hpp, server/workers.cpp run_children): the cases
// are stored jobs, cached like any job; a study never deadlocks the pool (one worker, or as
// many studies as workers); cancelling a study stops its cases.
#include <set>

#include "test_support.hpp"

using namespace scole::test;

namespace {

json selftest_study(int cases, int step_ms, int steps = 1) {
  json values = json::array();
  for (int i = 0; i < cases; ++i) values.push_back(i);
  return {{"kind", "study"},
          {"params",
           {{"base", {{"kind", "selftest"}, {"params", {{"steps", steps}, {"step_ms", step_ms}}}}},
            {"grid", {{"params.block_ms", values}}},
            {"outputs", {"steps"}}}}};
}

json result_of(httplib::Client& c, const std::string& id) { return body_json(c.Get(("/api/jobs/" + id + "/result").c_str())); }

void expect_all_cases_succeeded(httplib::Client& c, const json& result, int cases) {
  ASSERT_EQ(result["rows"].size(), static_cast<std::size_t>(cases)) << result.dump();
  std::set<std::string> ids;
  for (int i = 0; i < cases; ++i) {
    const json& row = result["rows"][i];
    EXPECT_EQ(row["case"], i);
    EXPECT_EQ(row["status"], "succeeded") << row.dump();
    EXPECT_EQ(row["inputs"]["params.block_ms"], i);
    EXPECT_EQ(row["outputs"]["steps"], 1);
    ASSERT_TRUE(row["job"].is_string());
    ids.insert(row["job"].get<std::string>());
  }
  EXPECT_EQ(ids.size(), static_cast<std::size_t>(cases));
  // Every case is a stored job of its own.
  const json child = get_job(c, result["rows"][cases - 1]["job"]);
  EXPECT_EQ(child["status"], "succeeded");
  EXPECT_EQ(child["kind"], "selftest");
  EXPECT_EQ(child["spec"]["params"]["block_ms"], cases - 1);
}

TEST(StudyServer, CasesAreStoredJobsAndCachedOnTheSecondRun) {
  TempDir dir;
  RunningService svc(config_in(dir, 2));
  auto c = svc.client();
  const std::string id = submit(c, selftest_study(12, 5));
  ASSERT_FALSE(id.empty());
  const json j = wait_for(c, id, 60);
  ASSERT_EQ(j["status"], "succeeded") << j.dump();
  EXPECT_DOUBLE_EQ(j["progress"].get<double>(), 1.0);
  const json r = result_of(c, id);
  expect_all_cases_succeeded(c, r, 12);
  EXPECT_EQ(r["study"]["succeeded"], 12);
  EXPECT_EQ(r["statistics"]["steps"]["mean"], 1.0);
  for (const auto& row : r["rows"]) EXPECT_FALSE(row.value("cached", false));
  // The same study again (the study itself not from the cache): every case from the cache.
  const std::string again = submit(c, selftest_study(12, 5), false);
  const json j2 = wait_for(c, again, 60);
  ASSERT_EQ(j2["status"], "succeeded") << j2.dump();
  for (const auto& row : result_of(c, again)["rows"]) EXPECT_TRUE(row.value("cached", false)) << row.dump();
}

TEST(StudyServer, OneWorkerRunsAStudyAndItsCases) {
  TempDir dir;
  RunningService svc(config_in(dir, 1));
  auto c = svc.client();
  const std::string id = submit(c, selftest_study(5, 1));
  const json j = wait_for(c, id, 60);
  ASSERT_EQ(j["status"], "succeeded") << j.dump();
  expect_all_cases_succeeded(c, result_of(c, id), 5);
}

TEST(StudyServer, AsManyStudiesAsWorkersDoNotDeadlock) {
  TempDir dir;
  auto cfg = config_in(dir, 2);
  cfg.job_runner = "thread";
  RunningService svc(cfg);
  auto c = svc.client();
  std::vector<std::string> ids;
  for (int s = 0; s < 3; ++s) {
    json spec = selftest_study(8, 2);
    spec["params"]["base"]["params"]["steps"] = s + 1;  // distinct cases: no cache between them
    ids.push_back(submit(c, spec));
  }
  for (const auto& id : ids) {
    const json j = wait_for(c, id, 60);
    EXPECT_EQ(j["status"], "succeeded") << j.dump();
  }
}

TEST(StudyServer, CancellingAStudyStopsItsCases) {
  TempDir dir;
  RunningService svc(config_in(dir, 2));
  auto c = svc.client();
  const std::string id = submit(c, selftest_study(40, 100, 3));
  // Wait until some case has finished, then cancel the study as a whole.
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < end && get_job(c, id).value("progress", 0.0) <= 0.0)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_GT(get_job(c, id).value("progress", 0.0), 0.0);
  auto del = c.Delete(("/api/jobs/" + id).c_str());
  ASSERT_TRUE(del);
  EXPECT_TRUE(del->status == 202 || del->status == 200) << del->body;
  const json j = wait_for(c, id, 30);
  EXPECT_EQ(j["status"], "cancelled") << j.dump();
  // No case is left to run: none queued or running once the workers have settled.
  json page;
  const auto settle = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  for (;;) {
    const json q = body_json(c.Get("/api/jobs?kind=selftest&status=queued&limit=100"));
    const json r = body_json(c.Get("/api/jobs?kind=selftest&status=running&limit=100"));
    if ((q.value("total", 1) == 0 && r.value("total", 1) == 0) || std::chrono::steady_clock::now() > settle) {
      EXPECT_EQ(q.value("total", -1), 0) << q.dump();
      EXPECT_EQ(r.value("total", -1), 0) << r.dump();
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const json all = body_json(c.Get("/api/jobs?kind=selftest&limit=100"));
  EXPECT_LT(all.value("total", 100), 40);  // not every case was even created
}

TEST(StudyServer, BadStudiesAre400NamingTheField) {
  TempDir dir;
  RunningService svc(config_in(dir, 1));
  auto c = svc.client();
  json nested = selftest_study(2, 1);
  nested["params"]["base"] = selftest_study(2, 1);
  auto r = c.Post("/api/jobs", nested.dump(), "application/json");
  expect_error(r, 400, "invalid_field");
  EXPECT_EQ(body_json(r)["error"]["field"], "params.base.kind");
  json unknown = selftest_study(2, 1);
  unknown["params"]["grid"] = {{"params.no_such", {1}}};
  r = c.Post("/api/jobs", unknown.dump(), "application/json");
  expect_error(r, 400, "invalid_field");
  EXPECT_EQ(body_json(r)["error"]["field"], "params.grid.params.no_such[0]");
}

}  // namespace
