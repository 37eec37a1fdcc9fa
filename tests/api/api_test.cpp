// Job specs (envelope + selftest kind), presets and the OpenAPI builder.
#include <gtest/gtest.h>

#include "api/errors.hpp"
#include "api/job_kind.hpp"
#include "api/openapi.hpp"
#include "api/presets.hpp"
#include "api/reference.hpp"
#include "engine/common/errors.hpp"

using namespace scole::api;

namespace {

ApiError error_of(const json& spec) {
  try {
    normalize_spec(spec);
  } catch (const ApiError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for " << spec.dump();
  return ApiError(0, "", "");
}

TEST(Spec, EnvelopeErrorsNameTheField) {
  EXPECT_EQ(error_of(json::array()).code, "invalid_spec");
  EXPECT_EQ(error_of(json::object()).field, "kind");
  EXPECT_EQ(error_of({{"kind", 1}}).field, "kind");
  auto e = error_of({{"kind", "nope"}});
  EXPECT_EQ(e.code, "unknown_kind");
  EXPECT_EQ(e.http_status, 400);
  EXPECT_EQ(error_of({{"kind", "selftest"}, {"bogus", 1}}).field, "bogus");
}

TEST(Selftest, IsRegisteredAndNormalizesWithDefaults) {
  ASSERT_NE(find_job_kind("selftest"), nullptr);
  EXPECT_EQ(normalize_spec({{"kind", "selftest"}}),
            json::parse(R"({"kind":"selftest","params":{"steps":5,"step_ms":10,"fail":false,"crash":"none",)"
                        R"("allocate_mb":0,"block_ms":0,"result_kb":0}})"));
  const json n = normalize_spec({{"kind", "selftest"}, {"params", {{"steps", 1000}, {"step_ms", 0}, {"fail", true}}}});
  EXPECT_EQ(n["params"]["steps"], 1000);
  // Equal normalized specs whatever the spelling.
  EXPECT_EQ(normalize_spec(json::parse(R"({"params":{"steps":5},"kind":"selftest"})")).dump(),
            normalize_spec(json::parse(R"({"kind":"selftest","params":{"fail":false,"step_ms":10}})")).dump());
}

TEST(Selftest, RejectsBadParams) {
  for (const char* p : {R"({"steps":0})", R"({"steps":1001})", R"({"steps":"3"})", R"({"steps":2.5})", R"({"steps":true})",
                        R"({"step_ms":-1})", R"({"step_ms":10001})", R"({"fail":1})", R"({"other":1})",
                        R"({"steps":18446744073709551615})", R"({"crash":"sometimes"})", R"({"crash":true})",
                        R"({"allocate_mb":-1})", R"({"allocate_mb":65537})", R"({"block_ms":3600001})",
                        R"({"result_kb":-1})"}) {
    auto e = error_of({{"kind", "selftest"}, {"params", json::parse(p)}});
    EXPECT_EQ(e.http_status, 400) << p;
    EXPECT_EQ(e.field.rfind("params.", 0), 0u) << p << " -> " << e.field;
  }
  EXPECT_EQ(error_of({{"kind", "selftest"}, {"params", 3}}).field, "params");
  EXPECT_EQ(error_of({{"kind", "selftest"}, {"model", {{"x", 1}}}}).field, "model");
}

TEST(Selftest, RefusesACrashOrAnAllocationOutsideADedicatedJobProcess) {
  ASSERT_FALSE(dedicated_job_process()) << "a test binary is not a job process";
  for (const auto& [params, field] : {std::pair{json{{"crash", "segfault"}}, "params.crash"},
                                      std::pair{json{{"crash", "abort"}}, "params.crash"},
                                      std::pair{json{{"allocate_mb", 1}}, "params.allocate_mb"}}) {
    json p = params;
    p["step_ms"] = 0;
    try {
      run_spec(normalize_spec({{"kind", "selftest"}, {"params", p}}));
      ADD_FAILURE() << p.dump() << " ran in the test's own process";
    } catch (const ApiError& e) {
      EXPECT_EQ(e.code, "refused_in_thread_mode");
      EXPECT_EQ(e.field, field);
    }
  }
  // A spec stored before the diagnostic params existed still runs (their defaults).
  EXPECT_EQ(run_spec(json::parse(R"({"kind":"selftest","params":{"steps":1,"step_ms":0,"fail":false}})")),
            json({{"steps", 1}}));
  EXPECT_EQ(run_spec(normalize_spec({{"kind", "selftest"}, {"params", {{"step_ms", 0}, {"result_kb", 2}}}}))["padding"].get<std::string>().size(),
            2048u);
}

TEST(Selftest, RunsReportsProgressCancelsAndFails) {
  std::vector<double> seen;
  const json r = run_spec(normalize_spec({{"kind", "selftest"}, {"params", {{"steps", 4}, {"step_ms", 0}}}}),
                          [&](double f, std::string_view) {
                            seen.push_back(f);
                            return true;
                          });
  EXPECT_EQ(r, json({{"steps", 4}}));
  EXPECT_EQ(seen, (std::vector<double>{0.0, 0.25, 0.5, 0.75, 1.0}));
  int calls = 0;
  EXPECT_THROW(run_spec(normalize_spec({{"kind", "selftest"}, {"params", {{"steps", 100}, {"step_ms", 0}}}}),
                        [&](double, std::string_view) { return ++calls < 3; }),
               scole::Cancelled);
  EXPECT_EQ(calls, 3);
  EXPECT_THROW(run_spec(normalize_spec({{"kind", "selftest"}, {"params", {{"steps", 1}, {"step_ms", 0}, {"fail", true}}}})),
               scole::NumericalError);  // passed on: api::job_failure_of names it
}

TEST(Presets, ListEveryKindAndTheLabModel) {
  const json p = presets_document();
  EXPECT_EQ(p["models"][0]["name"], "lab");
  EXPECT_EQ(p["models"][0]["units"]["length"], "ft");
  ASSERT_EQ(p["kinds"].size(), job_kinds().size());
  for (const auto& k : p["kinds"]) EXPECT_NO_THROW(normalize_spec(k["example"])) << k.dump();
}

TEST(Presets, ScenariosComeFromEnumsOrAnExplicitList) {
  JobKind k;
  k.name = "demo";
  k.summary = "Demo";
  k.params_schema = {{"type", "object"},
                     {"properties", {{"case", {{"type", "string"}, {"enum", {"a", "b"}}}}, {"count", {{"type", "integer"}, {"default", 20}}}}}};
  json s = scenarios_of(k);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0]["name"], "demo/a");
  EXPECT_EQ(s[1]["spec"], json::parse(R"({"kind":"demo","params":{"case":"b","count":20}})"));
  k.params_schema["x-scenarios"] = json::array({{{"name", "table4"}, {"summary", "Table 4"}, {"params", {{"case", "a"}}}}});
  s = scenarios_of(k);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0]["name"], "demo/table4");
  EXPECT_EQ(s[0]["spec"]["params"]["case"], "a");
}

// x-scenarios-extra adds named scenarios after the enum ones, which stay as they were (their specs
// are recorded in tests/api/golden/).
TEST(Presets, ExtraScenariosFollowTheEnumOnes) {
  JobKind k;
  k.name = "demo";
  k.params_schema = {{"type", "object"}, {"properties", {{"case", {{"type", "string"}, {"enum", {"a", "b"}}}}, {"count", {{"type", "integer"}, {"default", 20}}}}}};
  k.params_schema["x-scenarios-extra"] = json::array({{{"name", "fig9"}, {"summary", "Fig. 9"}, {"params", {{"count", 3}}}}});
  const json s = scenarios_of(k);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0]["spec"], json::parse(R"({"kind":"demo","params":{"case":"a","count":20}})"));
  EXPECT_EQ(s[2]["name"], "demo/fig9");
  EXPECT_EQ(s[2]["spec"], json::parse(R"({"kind":"demo","params":{"count":3}})"));
}

TEST(OpenApi, DocumentsRoutesParametersAndKinds) {
  std::vector<RouteDoc> routes = {
      {"GET", "/api/health", "Health", true, {}, "", "Health", {{200, "ok"}}},
      {"GET", "/api/things/{id}", "Get a thing", false, {{"fields", "some", {{"type", "string"}}}}, "", "Job", {{200, "ok"}, {404, "unknown"}}},
      {"POST", "/api/things", "Make a thing", false, {}, "JobSpec", "JobAccepted", {{202, "queued"}}},
  };
  const json d = openapi_document(routes);
  EXPECT_EQ(d["openapi"], "3.0.3");
  const json& get = d["paths"]["/api/things/{id}"]["get"];
  EXPECT_EQ(get["parameters"][0]["name"], "id");
  EXPECT_EQ(get["parameters"][0]["in"], "path");
  EXPECT_EQ(get["parameters"][1]["name"], "fields");
  EXPECT_EQ(get["responses"]["404"]["content"]["application/json"]["schema"]["$ref"], "#/components/schemas/Error");
  const json& post = d["paths"]["/api/things"]["post"];
  EXPECT_EQ(post["requestBody"]["content"]["application/json"]["schema"]["$ref"], "#/components/schemas/JobSpec");
  EXPECT_TRUE(post.contains("security"));
  EXPECT_TRUE(get.contains("security")) << "with a token every route but the public ones needs it";
  EXPECT_FALSE(d["paths"]["/api/health"]["get"].contains("security"));
  EXPECT_EQ(d["components"]["schemas"]["JobSpec"]["oneOf"].size(), job_kinds().size());
}

TEST(Errors, BodyShape) {
  const json b = error_body("x", "y");
  EXPECT_EQ(b["error"]["code"], "x");
  EXPECT_TRUE(b["error"]["field"].is_null());
  EXPECT_EQ(error_body(invalid_field("params.a", "bad"))["error"]["field"], "params.a");
}

TEST(Reference, PaperValuesAreCompiledIn) { EXPECT_EQ(paper_values()["units"]["mass"], "slug"); }

}  // namespace
