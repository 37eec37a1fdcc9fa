// GET /api/health, static files, routing rules, OpenAPI coverage, presets, token, CORS.
#include "test_support.hpp"

#include <set>

#include "api/job_kind.hpp"
#include "db/job_store.hpp"

using namespace scole::test;

namespace {

struct ServerTest : ::testing::Test {
  TempDir dir;
  std::unique_ptr<RunningService> svc;
  void SetUp() override {
    write_file(dir.path / "web" / "index.html", "<!doctype html><title>SCOLE Lab</title>");
    write_file(dir.path / "web" / "js" / "app.js", "console.log('scole');");
    // A file that would shadow an API route if static lookup ran first.
    write_file(dir.path / "web" / "api" / "health", "SHADOW");
    write_file(dir.path / "secret.txt", "outside the web root");
    start(config_in(dir));
  }
  void start(scole::server::ServiceConfig cfg) {
    svc.reset();
    svc = std::make_unique<RunningService>(cfg);
  }
};

TEST_F(ServerTest, HealthReportsVersionDatabaseSchemaAndWorkers) {
  auto c = svc->client();
  auto r = c.Get("/api/health");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_NE(r->get_header_value("Content-Type").find("application/json"), std::string::npos);
  const json h = json::parse(r->body);
  EXPECT_EQ(h["status"], "ok");
  EXPECT_EQ(h["version"], SCOLE_VERSION);
  EXPECT_EQ(h["database"], "scole.db") << "the file name only: health needs no token, so it shows no paths";
  EXPECT_EQ(h["web"], true);
  EXPECT_EQ(r->body.find(dir.path.string()), std::string::npos) << r->body;
  EXPECT_EQ(h["schema_version"], scole::db::SqliteJobStore::kSchemaVersion);
  EXPECT_EQ(h["workers"], 2);
  EXPECT_EQ(h["queue_depth"], 0);
  EXPECT_EQ(h["queue"]["capacity"], 1000);
  EXPECT_TRUE(h["kinds"].is_array());
  EXPECT_NE(std::find(h["kinds"].begin(), h["kinds"].end(), "selftest"), h["kinds"].end());
  EXPECT_TRUE(std::filesystem::exists(dir.file("scole.db")));
}

TEST_F(ServerTest, ServesTheWebFolderAtRoot) {
  auto c = svc->client();
  auto r = c.Get("/");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_NE(r->body.find("SCOLE Lab"), std::string::npos);
  EXPECT_NE(r->get_header_value("Content-Type").find("text/html"), std::string::npos);
  r = c.Get("/js/app.js");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_NE(r->get_header_value("Content-Type").find("javascript"), std::string::npos);
  expect_error(c.Get("/missing.html"), 404, "not_found");
}

TEST_F(ServerTest, StaticFilesNeverShadowApiRoutes) {
  auto c = svc->client();
  auto r = c.Get("/api/health");
  ASSERT_TRUE(r);
  EXPECT_NE(r->body, "SHADOW");
  EXPECT_EQ(json::parse(r->body)["status"], "ok");
}

TEST_F(ServerTest, NoPathEscapesTheWebRoot) {
  std::filesystem::create_directory_symlink(dir.path, dir.path / "web" / "link");
  auto c = svc->client();
  for (const char* p : {"/../secret.txt", "/%2e%2e/secret.txt", "/js/../../secret.txt", "/link/secret.txt",
                        "/..%2fsecret.txt", "/.%2e/secret.txt"}) {
    auto r = c.Get(p);
    ASSERT_TRUE(r) << p;
    EXPECT_NE(r->status, 200) << p;
    EXPECT_EQ(r->body.find("outside the web root"), std::string::npos) << p;
  }
}

TEST_F(ServerTest, UnknownApiRoutesAndMethodsAreJsonErrors) {
  auto c = svc->client();
  expect_error(c.Get("/api/nope"), 404, "not_found");
  expect_error(c.Post("/api/nope", "{}", "application/json"), 404, "not_found");
  expect_error(c.Put("/api/jobs", "{}", "application/json"), 405, "method_not_allowed");
  expect_error(c.Delete("/api/health"), 405, "method_not_allowed");
}

TEST_F(ServerTest, OpenApiDocumentListsEveryRegisteredRoute) {
  auto c = svc->client();
  auto r = c.Get("/api/openapi.json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200);
  const json doc = json::parse(r->body);
  EXPECT_EQ(doc["openapi"].get<std::string>().substr(0, 2), "3.");
  const auto& routes = svc->service->route_docs();
  ASSERT_GE(routes.size(), 9u);
  std::set<std::string> seen;
  for (const auto& rt : routes) {
    std::string m = rt.method;
    std::transform(m.begin(), m.end(), m.begin(), ::tolower);
    EXPECT_TRUE(doc["paths"].contains(rt.path)) << rt.path;
    EXPECT_TRUE(doc["paths"][rt.path].contains(m)) << rt.method << " " << rt.path;
    seen.insert(m + " " + rt.path);
  }
  // ...and nothing that is not registered.
  for (auto& [path, ops] : doc["paths"].items())
    for (auto& [m, op] : ops.items()) EXPECT_TRUE(seen.count(m + " " + path)) << m << " " << path;
  // Every job kind's params_schema is in the JobSpec schema.
  const json& variants = doc["components"]["schemas"]["JobSpec"]["oneOf"];
  EXPECT_EQ(variants.size(), scole::api::job_kinds().size());
  for (const auto& k : scole::api::job_kinds()) {
    bool found = false;
    for (const auto& v : variants)
      if (v["properties"]["kind"]["enum"][0] == k.name) found = (v["properties"]["params"] == k.params_schema);
    EXPECT_TRUE(found) << k.name;
  }
  // Every documented path answers something other than "no such route".
  for (const auto& rt : routes) {
    if (rt.method != "GET") continue;
    std::string p = rt.path;
    if (auto i = p.find("{id}"); i != std::string::npos) p.replace(i, 4, "0000");
    auto rr = c.Get(p.c_str());
    ASSERT_TRUE(rr) << p;
    EXPECT_NE(body_json(rr).value("/error/code"_json_pointer, std::string()), "not_found") << p;
  }
}

TEST_F(ServerTest, PresetsAndReferenceComeFromTheRegistryAndThePaper) {
  auto c = svc->client();
  auto r = c.Get("/api/presets");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200);
  const json p = json::parse(r->body);
  EXPECT_EQ(p["models"][0]["name"], "lab");
  ASSERT_EQ(p["kinds"].size(), scole::api::job_kinds().size());
  for (size_t i = 0; i < p["kinds"].size(); ++i) {
    EXPECT_EQ(p["kinds"][i]["name"], scole::api::job_kinds()[i].name);
    EXPECT_EQ(p["kinds"][i]["params_schema"], scole::api::job_kinds()[i].params_schema);
    // The example spec of every kind is valid.
    EXPECT_NO_THROW(scole::api::normalize_spec(p["kinds"][i]["example"])) << p["kinds"][i]["example"].dump();
  }
  for (const auto& s : p["scenarios"]) EXPECT_NO_THROW(scole::api::normalize_spec(s["spec"])) << s.dump();
  r = c.Get("/api/reference");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200);
  EXPECT_EQ(json::parse(r->body)["units"]["length"], "ft");
}

TEST_F(ServerTest, LargeJsonIsGzippedWhenTheClientAcceptsIt) {
  auto c = svc->client();
  c.set_decompress(false);
  auto r = c.Get("/api/reference", {{"Accept-Encoding", "gzip"}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->get_header_value("Content-Encoding"), "gzip");
  r = c.Get("/api/reference", {{"Accept-Encoding", "identity"}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->get_header_value("Content-Encoding"), "");
  EXPECT_NO_THROW(json::parse(r->body));
}

TEST_F(ServerTest, TokenIsRequiredOnEveryApiRouteButHealthWhenSet) {
  auto cfg = config_in(dir);
  cfg.token = "s3cret";
  start(cfg);
  auto c = svc->client();
  const std::string spec = selftest_spec(1, 0).dump();
  expect_error(c.Post("/api/jobs", spec, "application/json"), 401, "unauthorized");
  expect_error(c.Post("/api/jobs", {{"Authorization", "Bearer wrong"}}, spec, "application/json"), 401, "unauthorized");
  auto r = c.Post("/api/jobs", {{"Authorization", "Bearer s3cret"}}, spec, "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 202) << r->body;
  const std::string id = body_json(r)["id"];
  expect_error(c.Delete(("/api/jobs/" + id).c_str()), 401, "unauthorized");
  // Reads need it too (job ids, specs and results are private); health stays open for probes.
  expect_error(c.Get(("/api/jobs/" + id).c_str()), 401, "unauthorized");
  expect_error(c.Get("/api/jobs"), 401, "unauthorized");
  EXPECT_EQ(c.Get(("/api/jobs/" + id).c_str(), {{"Authorization", "Bearer s3cret"}})->status, 200);
  EXPECT_EQ(c.Get("/api/health")->status, 200);
  r = c.Post("/api/jobs", {{"X-Scole-Token", "s3cret"}}, spec, "application/json");
  ASSERT_TRUE(r);
  EXPECT_NE(r->status, 401);
}

TEST_F(ServerTest, CorsIsOffUnlessConfigured) {
  auto c = svc->client();
  auto r = c.Get("/api/health", {{"Origin", "http://example.test"}});
  ASSERT_TRUE(r);
  EXPECT_FALSE(r->has_header("Access-Control-Allow-Origin"));

  auto cfg = config_in(dir);
  cfg.cors_origin = "http://localhost:5173";
  start(cfg);
  auto c2 = svc->client();
  r = c2.Get("/api/health", {{"Origin", "http://localhost:5173"}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->get_header_value("Access-Control-Allow-Origin"), "http://localhost:5173");
  r = c2.Options("/api/jobs", {{"Origin", "http://localhost:5173"}, {"Access-Control-Request-Method", "POST"}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 204);
  EXPECT_NE(r->get_header_value("Access-Control-Allow-Methods").find("POST"), std::string::npos);
}

TEST_F(ServerTest, MissingWebFolderStillServesTheApi) {
  auto cfg = config_in(dir);
  cfg.web_dir = dir.file("no-such-folder");
  start(cfg);
  auto c = svc->client();
  EXPECT_EQ(c.Get("/api/health")->status, 200);
  expect_error(c.Get("/"), 404, "not_found");
}

}  // namespace

TEST_F(ServerTest, StaticFilesCarryAnETagAndRepeatLoadsGet304) {
  auto c = svc->client();
  auto r = c.Get("/js/app.js");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200);
  const std::string etag = r->get_header_value("ETag");
  ASSERT_FALSE(etag.empty());
  auto again = c.Get("/js/app.js", {{"If-None-Match", etag}});
  ASSERT_TRUE(again);
  EXPECT_EQ(again->status, 304);
  EXPECT_TRUE(again->body.empty());
  auto stale = c.Get("/js/app.js", {{"If-None-Match", "\"other\""}});
  ASSERT_TRUE(stale);
  EXPECT_EQ(stale->status, 200);
}

TEST_F(ServerTest, LargeStaticFilesAreGzippedNotBrotli) {
  write_file(dir.path / "web" / "js" / "big.js", std::string(400 * 1024, 'x'));
  auto c = svc->client();
  auto r = c.Get("/js/big.js", {{"Accept-Encoding", "br, gzip"}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->get_header_value("Content-Encoding"), "gzip");
}
