// Untrusted JSON: nesting is bounded at parse time, and normalize never deep-copies user input
// (a 131k-deep array inside a spec used to overflow the stack in nlohmann's recursive copy).
#include <gtest/gtest.h>

#include <string>

#include "api/errors.hpp"
#include "api/job_kind.hpp"
#include "api/json_input.hpp"

using nlohmann::json;
using namespace scole::api;

namespace {

// `depth` arrays inside each other, innermost empty: "[[[...]]]".
std::string nested_arrays(int depth) { return std::string(depth, '[') + std::string(depth, ']'); }

// The two places of issue 12 item 1: an unknown selftest parameter, a custom member's group.
std::string selftest_body(const std::string& value) { return R"({"kind":"selftest","params":{"x":)" + value + "}}"; }
std::string custom_group_body(const std::string& value) {
  return R"({"kind":"modes","model":{"nodes":[[0,0,0],[1,0,0]],"members":[{"from":0,"to":1,"EI":1,"GJ":1,"EA":1,)"
         R"("mass_per_length":1,"group":)" + value + "}]}}";
}
// Levels of containers around the value in each body: {spec} {params} / {spec} {model} [members] {member}.
constexpr int kSelftestOuter = 2, kGroupOuter = 4;

// The ApiError of normalizing `spec`, or a failure (never prints the spec: dump() recurses).
ApiError normalize_error(const json& spec) {
  try {
    normalize_spec(spec);
  } catch (const ApiError& e) {
    return e;
  }
  ADD_FAILURE() << "normalize_spec accepted the spec";
  return ApiError(0, "", "");
}

ApiError parse_error(const std::string& text) {
  try {
    parse_json(text);
  } catch (const ApiError& e) {
    return e;
  }
  ADD_FAILURE() << "parse_json accepted " << text.size() << " bytes";
  return ApiError(0, "", "");
}

constexpr int kIssueDepth = 131000;  // a 263 KB body, well under the 1 MiB body limit

TEST(JsonInput, NormalizeRejectsA131kDeepValueWithoutCopyingIt) {
  // Parsed without a depth bound (nlohmann's parser is iterative), as a caller of normalize might.
  const json deep_selftest = json::parse(selftest_body(nested_arrays(kIssueDepth)));
  ApiError e = normalize_error(deep_selftest);
  EXPECT_EQ(e.http_status, 400);
  EXPECT_EQ(e.field, "params.x");
  const json deep_group = json::parse(custom_group_body(nested_arrays(kIssueDepth)));
  e = normalize_error(deep_group);
  EXPECT_EQ(e.http_status, 400);
  EXPECT_EQ(e.field, "model.members[0].group");
}

TEST(JsonInput, ParseRefusesNestingBeyondTheLimitWithInvalidJson) {
  for (const std::string& body : {selftest_body(nested_arrays(kIssueDepth)), custom_group_body(nested_arrays(kIssueDepth)),
                                  nested_arrays(kMaxJsonDepth + 1),
                                  selftest_body(nested_arrays(kMaxJsonDepth - kSelftestOuter + 1))}) {
    const ApiError e = parse_error(body);
    EXPECT_EQ(e.http_status, 400);
    EXPECT_EQ(e.code, "invalid_json");
    EXPECT_NE(std::string(e.what()).find(std::to_string(kMaxJsonDepth) + " levels"), std::string::npos) << e.what();
  }
}

TEST(JsonInput, DepthAtTheLimitParsesAndReachesTheSchema) {
  EXPECT_EQ(parse_json(nested_arrays(kMaxJsonDepth)).size(), 1u);
  // At exactly the limit the body parses; the schema then judges it (neither place takes an array).
  ApiError e = normalize_error(parse_json(selftest_body(nested_arrays(kMaxJsonDepth - kSelftestOuter))));
  EXPECT_EQ(e.code, "invalid_field");
  EXPECT_EQ(e.field, "params.x");
  e = normalize_error(parse_json(custom_group_body(nested_arrays(kMaxJsonDepth - kGroupOuter))));
  EXPECT_EQ(e.code, "invalid_field");
  EXPECT_EQ(e.field, "model.members[0].group");
  // Where the schema allows the value, a body at the limit is accepted.
  const json ok = normalize_spec(parse_json(custom_group_body(R"("mast")")));
  EXPECT_EQ(ok["model"]["members"][0]["group"], "mast");
  json objects = json::object();  // {"a":{"a":...{}}} exactly kMaxJsonDepth objects deep
  std::string text;
  for (int i = 1; i < kMaxJsonDepth; ++i) text += R"({"a":)";
  text += "{}" + std::string(kMaxJsonDepth - 1, '}');
  EXPECT_NO_THROW(objects = parse_json(text));
  EXPECT_EQ(parse_error("{\"a\":" + text + "}").code, "invalid_json");
}

TEST(JsonInput, SyntaxErrorsAndHugeNumbersAreInvalidJson) {
  for (const char* text : {"", "{\"kind\":", "not json", "{\"n\":1e400}", "{\"kind\":\"a\"}\xff"}) {
    const ApiError e = parse_error(text);
    EXPECT_EQ(e.code, "invalid_json") << text;
    EXPECT_EQ(e.http_status, 400) << text;
  }
  EXPECT_EQ(parse_json(R"({"kind":"selftest","params":{"steps":2}})")["params"]["steps"], 2);
}

}  // namespace

TEST(JsonInput, BracketsInsideStringsDoNotCountAsNesting) {
  std::string deep_text(kIssueDepth, '[');
  const std::string body = R"({"kind":"selftest","params":{"note":")" + deep_text + R"(\"[[["}})";
  const auto j = parse_json(body);
  EXPECT_EQ(j["params"]["note"].get<std::string>().size(), deep_text.size() + 4);
}

TEST(JsonInput, ManySmallObjectsParse) {
  // 350k "{}" in one array (the 1 MiB body that took 70 s with the parser callback: quadratic).
  // The speed is measured in bench (ParseManySmallObjects); here: it parses, and is not too deep.
  std::string body = "[";
  for (int i = 0; i < 350000; ++i) body += i ? ",{}" : "{}";
  body += "]";
  EXPECT_EQ(parse_json(body).size(), 350000u);
}
