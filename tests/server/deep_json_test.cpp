// Issue 12 item 1: one unauthenticated POST with a 131k-deep array (263 KB, under the 1 MiB body
// limit) overflowed the stack and killed the server. Every body is now depth-checked at parse
// time (api::parse_json): 400 invalid_json, and the server keeps answering; `scole run` likewise.
#include "test_support.hpp"

#include <sstream>

#include "api/json_input.hpp"

using namespace scole::test;

namespace {

std::string nested_arrays(int depth) { return std::string(depth, '[') + std::string(depth, ']'); }
std::string selftest_body(const std::string& value) { return R"({"kind":"selftest","params":{"x":)" + value + "}}"; }
std::string custom_group_body(const std::string& value) {
  return R"({"kind":"modes","model":{"nodes":[[0,0,0],[1,0,0]],"members":[{"from":0,"to":1,"EI":1,"GJ":1,"EA":1,)"
         R"("mass_per_length":1,"group":)" + value + "}]}}";
}
constexpr int kIssueDepth = 131000;
constexpr int kSelftestOuter = 2, kGroupOuter = 4;  // containers around the value in each body
constexpr int kLimit = scole::api::kMaxJsonDepth;

struct DeepJsonTest : ::testing::Test {
  TempDir dir;
  std::unique_ptr<RunningService> svc;
  void SetUp() override { svc = std::make_unique<RunningService>(config_in(dir)); }  // default 1 MiB body limit
  httplib::Result post(const std::string& body) {
    auto c = svc->client();
    return c.Post("/api/jobs", body, "application/json");
  }
  void expect_still_serving() {
    auto c = svc->client();
    auto r = c.Get("/api/health");
    ASSERT_TRUE(r) << "the server stopped answering";
    EXPECT_EQ(r->status, 200);
  }
};

TEST_F(DeepJsonTest, A131kDeepBodyIs400InvalidJsonAndTheServerStillAnswers) {
  for (const std::string& body : {selftest_body(nested_arrays(kIssueDepth)), custom_group_body(nested_arrays(kIssueDepth))}) {
    ASSERT_LT(body.size(), std::size_t{1} << 20);
    auto r = post(body);
    expect_error(r, 400, "invalid_json");
    if (r) {
      EXPECT_NE(body_json(r)["error"]["message"].get<std::string>().find(std::to_string(kLimit)), std::string::npos) << r->body;
    }
    expect_still_serving();
  }
}

TEST_F(DeepJsonTest, DepthAtTheLimitIsParsedAndJudgedByTheSchema) {
  auto r = post(selftest_body(nested_arrays(kLimit - kSelftestOuter)));
  expect_error(r, 400, "invalid_field");
  EXPECT_EQ(body_json(r)["error"]["field"], "params.x");
  r = post(custom_group_body(nested_arrays(kLimit - kGroupOuter)));
  expect_error(r, 400, "invalid_field");
  EXPECT_EQ(body_json(r)["error"]["field"], "model.members[0].group");
  expect_error(post(selftest_body(nested_arrays(kLimit - kSelftestOuter + 1))), 400, "invalid_json");
  // A valid spec is of course accepted.
  auto c = svc->client();
  int status = 0;
  EXPECT_FALSE(submit(c, selftest_spec(1, 0), false, &status).empty());
  EXPECT_EQ(status, 202);
  expect_still_serving();
}

TEST(DeepJsonCli, RunRefusesA131kDeepSpecWithExit2) {
  TempDir dir;
  const std::string spec = dir.file("deep.json"), err = dir.file("stderr");
  write_file(spec, custom_group_body(nested_arrays(kIssueDepth)));
  const std::string cmd = std::string("'") + SCOLE_EXE + "' run '" + spec + "' >/dev/null 2>'" + err + "'";
  const int st = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(st)) << "scole run died";
  EXPECT_EQ(WEXITSTATUS(st), 2);
  std::ifstream in(err);
  std::stringstream ss;
  ss << in.rdbuf();
  const json e = json::parse(ss.str(), nullptr, false);
  ASSERT_TRUE(e.is_object()) << ss.str();
  EXPECT_EQ(e["error"]["code"], "invalid_json") << ss.str();
}

}  // namespace
