// Malformed input gets a 4xx JSON error and leaves the server serving.
#include "test_support.hpp"

using namespace scole::test;

namespace {

struct MalformedTest : ::testing::Test {
  TempDir dir;
  std::unique_ptr<RunningService> svc;
  void SetUp() override {
    auto cfg = config_in(dir);
    cfg.max_body_bytes = 64 * 1024;
    svc = std::make_unique<RunningService>(cfg);
  }
  httplib::Result post(const std::string& body) {
    auto c = svc->client();
    return c.Post("/api/jobs", body, "application/json");
  }
  void TearDown() override {
    auto c = svc->client();
    auto r = c.Get("/api/health");
    ASSERT_TRUE(r) << "the server stopped answering";
    EXPECT_EQ(r->status, 200);
  }
};

TEST_F(MalformedTest, BadJson) {
  expect_error(post("{\"kind\": "), 400, "invalid_json");
  expect_error(post("not json at all"), 400, "invalid_json");
  expect_error(post(""), 400, "invalid_json");
  expect_error(post(std::string("{\"kind\":\"selftest\"}") + "\xff"), 400, "invalid_json");
  expect_error(post(std::string("{\"kind\":\"self\xfe\xfftest\"}")), 400, "invalid_json");
}

TEST_F(MalformedTest, WrongShapesAndTypes) {
  expect_error(post("[1,2,3]"), 400, "invalid_spec");
  expect_error(post("42"), 400, "invalid_spec");
  expect_error(post("{}"), 400, "invalid_field");
  auto r = post(R"({"kind": 7})");
  expect_error(r, 400, "invalid_field");
  EXPECT_EQ(body_json(r)["error"]["field"], "kind");
  r = post(R"({"kind":"selftest","params":{"steps":"five"}})");
  expect_error(r, 400, "invalid_field");
  EXPECT_EQ(body_json(r)["error"]["field"], "params.steps");
  r = post(R"({"kind":"selftest","params":{"steps":2.5}})");
  expect_error(r, 400, "invalid_field");
  r = post(R"({"kind":"selftest","params":{"fail":"yes"}})");
  expect_error(r, 400, "invalid_field");
  EXPECT_EQ(body_json(r)["error"]["field"], "params.fail");
  r = post(R"({"kind":"selftest","params":[]})");
  expect_error(r, 400, "invalid_field");
  r = post(R"({"kind":"selftest","params":{"stepz":1}})");
  expect_error(r, 400, "invalid_field");
  EXPECT_EQ(body_json(r)["error"]["field"], "params.stepz");
  r = post(R"({"kind":"selftest","extra":1})");
  expect_error(r, 400, "invalid_field");
  EXPECT_EQ(body_json(r)["error"]["field"], "extra");
}

TEST_F(MalformedTest, OutOfRangeValues) {
  for (const char* body : {R"({"kind":"selftest","params":{"steps":0}})", R"({"kind":"selftest","params":{"steps":1001}})",
                           R"({"kind":"selftest","params":{"steps":-1}})", R"({"kind":"selftest","params":{"step_ms":10001}})",
                           R"({"kind":"selftest","params":{"steps":18446744073709551615}})",
                           R"({"kind":"selftest","params":{"steps":1e400}})"}) {
    auto r = post(body);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 400) << body << " -> " << r->body;
    EXPECT_TRUE(body_json(r).contains("error")) << body;
  }
}

TEST_F(MalformedTest, UnknownKind) {
  auto r = post(R"({"kind":"warp-drive"})");
  expect_error(r, 400, "unknown_kind");
  EXPECT_EQ(body_json(r)["error"]["field"], "kind");
  EXPECT_NE(body_json(r)["error"]["message"].get<std::string>().find("selftest"), std::string::npos);
}

TEST_F(MalformedTest, OversizedBodyIs413Json) {
  const std::string big = R"({"kind":"selftest","params":{},"pad":")" + std::string(200 * 1024, 'x') + "\"}";
  auto r = post(big);
  ASSERT_TRUE(r) << "no response to an oversized body";
  expect_error(r, 413, "payload_too_large");
}

TEST_F(MalformedTest, DeeplyNestedJsonDoesNotCrash) {
  std::string deep(20000, '[');
  deep += std::string(20000, ']');
  auto r = post(deep);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400);
}

TEST_F(MalformedTest, GarbageRequestLine) {
  httplib::Client c("127.0.0.1", svc->port);
  auto r = c.Get("/api/jobs/../../etc/passwd");
  ASSERT_TRUE(r);
  EXPECT_GE(r->status, 400);
  r = c.Get("/api/jobs/%00");
  ASSERT_TRUE(r);
  EXPECT_GE(r->status, 400);
}

}  // namespace
