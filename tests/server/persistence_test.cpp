// The store as the routes and `scole serve` see it: stored gzip results, one server per
// database file, damaged files, health's real read, store failures answered 503 without SQL.
#include "test_support.hpp"

#include <sstream>

#include "db/gzip.hpp"
#include "db/job_store.hpp"
#include "db/sqlite.hpp"

using namespace scole::test;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct Exit {
  int code = -1;
  std::string err;
};

// Runs `scole ARGS` with a time limit (a server that starts when it should not is ended by
// `timeout`, exit 124) and returns its exit code and stderr.
Exit run_scole(const TempDir& dir, const std::string& args, const std::string& stdin_text = "") {
  const std::string in = dir.file("stdin.txt"), err = dir.file("stderr.txt");
  write_file(in, stdin_text);
  const std::string cmd = "timeout 20 '" + std::string(SCOLE_EXE) + "' " + args + " <'" + in + "' >/dev/null 2>'" + err + "'";
  const int st = std::system(cmd.c_str());
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, slurp(err)};
}

// The client's Accept-Encoding (the HTTP front end hands it to the routes as
// X-Scole-Accept-Encoding, so that httplib itself never compresses).
httplib::Headers accepting(const std::string& encodings) {
  if (encodings.empty()) return {{"Accept-Encoding", "identity"}};
  return {{"Accept-Encoding", encodings}};
}

struct ResultTest : ::testing::Test {
  TempDir dir;
  std::unique_ptr<RunningService> svc;
  std::string id;
  void SetUp() override {
    svc = std::make_unique<RunningService>(config_in(dir, 1));
    auto c = svc->client();
    id = submit(c, selftest_spec(3, 1));
    ASSERT_EQ(wait_for(c, id)["status"], "succeeded");
  }
  httplib::Result get(const std::string& path, const std::string& encodings) {
    auto c = svc->client();
    c.set_decompress(false);  // see the bytes as sent
    return c.Get(path.c_str(), accepting(encodings));
  }
};

TEST_F(ResultTest, AClientAcceptingGzipGetsTheStoredGzipOfTheIdenticalBody) {
  const std::string url = "/api/jobs/" + id + "/result";
  auto plain = get(url, "");
  ASSERT_TRUE(plain);
  ASSERT_EQ(plain->status, 200);
  EXPECT_FALSE(plain->has_header("Content-Encoding"));
  EXPECT_NE(plain->get_header_value("Vary").find("Accept-Encoding"), std::string::npos);
  EXPECT_EQ(json::parse(plain->body)["steps"], 3);
  for (const char* accept : {"gzip", "gzip, deflate, br", "br;q=1.0, gzip;q=0.5", "GZip", "*", "identity, *;q=0.1"}) {
    auto gz = get(url, accept);
    ASSERT_TRUE(gz) << accept;
    ASSERT_EQ(gz->status, 200) << accept;
    EXPECT_EQ(gz->get_header_value("Content-Encoding"), "gzip") << accept;
    EXPECT_NE(gz->get_header_value("Vary").find("Accept-Encoding"), std::string::npos) << accept;
    EXPECT_NE(gz->get_header_value("Content-Type").find("application/json"), std::string::npos);
    EXPECT_EQ(scole::db::gzip_decompress(gz->body), plain->body) << accept;
  }
  // The bytes sent are the ones stored at finish time.
  EXPECT_EQ(std::optional<std::string>(get(url, "gzip")->body), svc->service->store().result_gzip(id));
}

TEST_F(ResultTest, ResultsAreNeverBrotliAndIdentityUnlessGzipIsAccepted) {
  const std::string url = "/api/jobs/" + id + "/result";
  const std::string plain = get(url, "")->body;
  for (const char* accept : {"br", "br, deflate", "gzip;q=0, br", "gzip;q=0.000, *", "identity", "x-gzip-not"}) {
    auto r = get(url, accept);
    ASSERT_TRUE(r) << accept;
    ASSERT_EQ(r->status, 200) << accept;
    EXPECT_FALSE(r->has_header("Content-Encoding")) << accept << ": " << r->get_header_value("Content-Encoding");
    EXPECT_EQ(r->body, plain) << accept;
  }
}

TEST_F(ResultTest, FieldsAreCompressedOnTheFlyWhenGzipIsAccepted) {
  const std::string url = "/api/jobs/" + id + "/result?fields=steps";
  auto gz = get(url, "gzip");
  ASSERT_TRUE(gz);
  ASSERT_EQ(gz->status, 200);
  EXPECT_EQ(gz->get_header_value("Content-Encoding"), "gzip");
  EXPECT_EQ(json::parse(scole::db::gzip_decompress(gz->body)), json({{"steps", 3}}));
  auto plain = get(url, "br");
  ASSERT_TRUE(plain);
  EXPECT_FALSE(plain->has_header("Content-Encoding"));
  EXPECT_EQ(json::parse(plain->body), json({{"steps", 3}}));
  auto bad = get("/api/jobs/" + id + "/result?fields=nope", "gzip");
  expect_error(bad, 400, "invalid_field");
  EXPECT_FALSE(bad->has_header("Content-Encoding")) << "errors are sent as they are";
}

// Issue 12, item 11: two servers on one file both ran the same jobs.
TEST(OneServerPerDatabase, ASecondServiceOnTheSameFileRefusesToStart) {
  TempDir dir;
  RunningService first(config_in(dir, 1));
  scole::server::Service second(config_in(dir, 1));
  try {
    second.start();
    ADD_FAILURE() << "a second service started on " << dir.file("scole.db");
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("is in use by another scole process (pid " + std::to_string(::getpid()) + ")"),
              std::string::npos)
        << e.what();
  }
  auto c = first.client();
  const std::string id = submit(c, selftest_spec(2, 1));
  EXPECT_EQ(wait_for(c, id)["status"], "succeeded") << "the first service is unaffected";
}

TEST(OneServerPerDatabase, ASecondScoleServeExits1NamingTheFileAndTheOtherPid) {
  TempDir dir;
  const std::string db = dir.file("scole.db");
  ChildServer child(db, dir.file("server.log"));
  const Exit second = run_scole(dir, "serve --port 0 --db '" + db + "'");
  EXPECT_EQ(second.code, 1) << second.err;
  EXPECT_NE(second.err.find("database " + db + " is in use by another scole process (pid " + std::to_string(child.pid) + ")"),
            std::string::npos)
      << second.err;
  // `scole run` does not open the store.
  const Exit run = run_scole(dir, "run -", selftest_spec(1, 0).dump());
  EXPECT_EQ(run.code, 0) << run.err;
  auto c = child.client();
  EXPECT_EQ(c.Get("/api/health")->status, 200);
}

// Issue 12, item 12: with a page corrupted mid-file the server started and said healthy.
TEST(DamagedDatabase, ScoleServeRefusesToStartOnADamagedFile) {
  TempDir dir;
  const std::string db = dir.file("scole.db");
  {
    scole::db::SqliteJobStore store(db);
    for (int i = 0; i < 3000; ++i)
      store.create_queued("selftest", selftest_spec(1 + i % 1000, i / 1000).dump(), std::to_string(i));
  }
  const auto pages = static_cast<std::int64_t>(std::filesystem::file_size(db) / 4096);
  ASSERT_GT(pages, 20);
  {
    std::fstream f(db, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp((pages / 2 - 1) * 4096);
    const std::string junk(64, '\xA5');
    f.write(junk.data(), static_cast<std::streamsize>(junk.size()));
  }
  const Exit r = run_scole(dir, "serve --port 0 --db '" + db + "'");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("database " + db + " is damaged"), std::string::npos) << r.err;
}

// Makes every table the routes read unreadable from under a running service, as a damaged or
// replaced file would: each statement then fails with an SQLite error naming tables.
void break_tables(const std::string& db) {
  scole::db::Connection c(db);
  c.exec_script("PRAGMA foreign_keys=OFF; PRAGMA legacy_alter_table=ON;"
                "ALTER TABLE jobs RENAME TO jobs_gone; ALTER TABLE results RENAME TO results_gone;");
}

bool mentions_sql(const std::string& body) {
  for (const char* word : {"SELECT", "INSERT", "UPDATE", "FROM ", "no such table", "jobs_gone", "results_gone", "sqlite",
                           "prepare", "step:", ".db"})
    if (body.find(word) != std::string::npos) return true;
  return false;
}

TEST(StoreFailures, ApiErrorsNeverCarrySqlTextOrPaths) {
  TempDir dir;
  RunningService svc(config_in(dir, 1));
  auto c = svc.client();
  const std::string done = submit(c, selftest_spec(1, 0));
  ASSERT_EQ(wait_for(c, done)["status"], "succeeded");
  break_tables(dir.file("scole.db"));
  std::vector<httplib::Result> answers;
  answers.push_back(c.Get("/api/health"));
  answers.push_back(c.Post("/api/jobs", selftest_spec(2, 0).dump(), "application/json"));
  answers.push_back(c.Get("/api/jobs"));
  answers.push_back(c.Get(("/api/jobs/" + done).c_str()));
  answers.push_back(c.Get(("/api/jobs/" + done + "/result").c_str()));
  answers.push_back(c.Delete(("/api/jobs/" + done).c_str()));
  for (auto& r : answers) {
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 503) << r->body;
    EXPECT_FALSE(mentions_sql(r->body)) << r->body;
    const json b = body_json(r);
    ASSERT_TRUE(b.contains("error")) << r->body;
    EXPECT_TRUE(b["error"]["message"].is_string());
  }
  EXPECT_EQ(body_json(answers[0])["error"]["code"], "database_unavailable");
}

// POST answers 202 only for what is stored: an insert that fails is a 503 with a JSON error,
// nothing is acknowledged, and every acknowledged job is in the store.
TEST(StoreFailures, APostWhoseInsertFailsGets503AndNothingIsAcknowledged) {
  TempDir dir;
  auto cfg = config_in(dir, 1);
  std::vector<std::string> accepted;
  {
    RunningService svc(cfg);
    auto c = svc.client();
    svc.service->store().set_max_page_count(1);  // the file may not grow from here on
    std::optional<httplib::Response> refused;
    for (int i = 1; i <= 1000 && !refused; ++i) {
      auto r = c.Post("/api/jobs?cache=false", selftest_spec(1000, 100 + i).dump(), "application/json");
      ASSERT_TRUE(r);
      if (r->status == 202)
        accepted.push_back(body_json(r)["id"]);
      else
        refused = *r;
    }
    ASSERT_TRUE(refused) << "the file never filled up";
    EXPECT_EQ(refused->status, 503) << refused->body;
    const json error = json::parse(refused->body);
    EXPECT_EQ(error["error"]["code"], "database_error") << refused->body;
    EXPECT_FALSE(error.contains("id")) << refused->body;
    EXPECT_FALSE(mentions_sql(refused->body)) << refused->body;
    EXPECT_GT(accepted.size(), 0u);
    auto list = body_json(c.Get("/api/jobs?limit=1000"));
    EXPECT_EQ(list["total"], static_cast<int>(accepted.size())) << "only what was acknowledged is stored";
    svc.service->store().set_max_page_count(0);
  }
  scole::db::SqliteJobStore store(cfg.db_path);
  for (const auto& id : accepted) EXPECT_TRUE(store.get(id)) << id;
}

}  // namespace
