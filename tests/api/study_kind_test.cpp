// The "study" kind (api/kinds/study.hpp): paths, the random numbers, statistics, validation
// (400 naming the field), and runs through the inline runner and a test runner that echoes
// each case's spec (so the cases' specs themselves are checked).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "api/errors.hpp"
#include "api/job_kind.hpp"
#include "api/kinds/study.hpp"

namespace scole::api {
namespace {

json selftest_grid() {
  return {{"kind", "study"},
          {"params",
           {{"base", {{"kind", "selftest"}, {"params", {{"step_ms", 0}}}}},
            {"grid", {{"params.steps", {1, 2, 3}}, {"params.fail", {false, true}}}},
            {"outputs", {"steps"}}}}};
}

json gravity_mc(int samples, std::uint64_t seed) {
  return {{"kind", "study"},
          {"params",
           {{"base", {{"kind", "modes"}, {"params", {{"count", 4}}}}},
            {"monte_carlo", {{"samples", samples}, {"seed", seed},
                             {"dispersions", {{"model.overrides.gravity", {{"dist", "normal"}, {"rel_sigma", 0.05}}},
                                              {"model.overrides.cable_length", {{"dist", "uniform"}, {"rel_half_width", 0.1}}}}}}},
            {"outputs", {"model.overrides.gravity", "model.overrides.cable_length", "params.count"}}}}};
}

// Runs nothing: each case "succeeds" with its own spec as the result.
ChildRunner echo_runner(std::vector<json>* specs = nullptr) {
  return [specs](std::size_t n, const std::function<json(std::size_t)>& spec_of, const ChildDone& done, const ProgressFn&) {
    for (std::size_t i = n; i-- > 0;) {  // in reverse: rows must still come out in case order
      ChildResult r;
      r.succeeded = true;
      r.result = spec_of(i);
      if (specs) specs->push_back(r.result);
      done(i, r);
    }
  };
}

std::string field_of(const json& spec) {
  try {
    normalize_spec(spec);
  } catch (const ApiError& e) {
    EXPECT_EQ(e.http_status, 400) << e.what();
    return e.field;
  }
  ADD_FAILURE() << "normalize accepted " << spec.dump();
  return {};
}

TEST(StudyPaths, ParseAndFind) {
  const json v = {{"a", {{"b", {{1, 2}, {3, 4}}}}}, {"x", 5}};
  EXPECT_EQ(*find_at_path(v, parse_value_path("a.b[1][0]")), 3);
  EXPECT_EQ(*find_at_path(v, parse_value_path("a.b[-1][-1]")), 4);
  EXPECT_EQ(*find_at_path(v, parse_value_path("x")), 5);
  EXPECT_EQ(find_at_path(v, parse_value_path("a.b[2]")), nullptr);
  EXPECT_EQ(find_at_path(v, parse_value_path("a.c")), nullptr);
  EXPECT_EQ(find_at_path(v, parse_value_path("x.y")), nullptr);
  for (const char* bad : {"", "[0]", "a..b", "a.", "a[", "a[x]", "a[]", ".a", "a b", "a[1]b"})
    EXPECT_THROW(parse_value_path(bad), std::invalid_argument) << bad;
}

TEST(StudyRandom, RestsOnTheStandardsGeneratorAndHasUnitMoments) {
  // The C++ standard fixes mt19937_64's sequence: its 10000th value from the default seed.
  std::mt19937_64 g;
  g.discard(9999);
  EXPECT_EQ(g(), 9981545732273789042ULL);
  StudyRandom r(7);
  const int n = 200000;
  double s = 0, ss = 0, us = 0;
  for (int i = 0; i < n; ++i) {
    const double z = r.normal();
    s += z;
    ss += z * z;
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    us += u;
  }
  // 5 standard errors: mean 1/sqrt(n) = 0.0022, variance sqrt(2/n) = 0.0032, uniform 0.29/sqrt(n).
  EXPECT_NEAR(s / n, 0.0, 0.012);
  EXPECT_NEAR(ss / n, 1.0, 0.016);
  EXPECT_NEAR(us / n, 0.5, 0.0033);
  StudyRandom a(42), b(42);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(a.normal(), b.normal());
}

TEST(StudyStatistics, ClosedForms) {
  const json s = study_statistics({4.0, 1.0, 3.0, 2.0, NAN});
  EXPECT_EQ(s["count"], 4);
  EXPECT_DOUBLE_EQ(s["mean"].get<double>(), 2.5);
  EXPECT_DOUBLE_EQ(s["std"].get<double>(), std::sqrt(5.0 / 3.0));
  EXPECT_EQ(s["min"], 1.0);
  EXPECT_EQ(s["max"], 4.0);
  EXPECT_DOUBLE_EQ(s["percentiles"]["p50"].get<double>(), 2.5);
  EXPECT_DOUBLE_EQ(s["percentiles"]["p25"].get<double>(), 1.75);
  EXPECT_DOUBLE_EQ(s["percentiles"]["p95"].get<double>(), 3.85);
  EXPECT_EQ(study_statistics({})["count"], 0);
}

TEST(StudyKind, WithoutParamsItIsTheSelfTestSweep) {
  const json n = normalize_spec({{"kind", "study"}});
  EXPECT_EQ(n["params"]["base"]["kind"], "selftest");
  EXPECT_EQ(run_spec(n)["study"]["succeeded"], 3);
}

TEST(StudyKind, NormalizeIsIdempotentAndFillsTheBase) {
  const json n = normalize_spec(selftest_grid());
  EXPECT_EQ(normalize_spec(n), n);
  EXPECT_EQ(n["params"]["base"]["params"]["steps"], 5);  // the base's defaults filled in
  const json m = normalize_spec(gravity_mc(3, 9));
  EXPECT_EQ(normalize_spec(m), m);
  EXPECT_EQ(m["params"]["monte_carlo"]["seed"], 9);
  // Relative stays relative in the spec; the result states the absolute values it drew from.
  EXPECT_EQ(m["params"]["monte_carlo"]["dispersions"]["model.overrides.gravity"], json({{"dist", "normal"}, {"rel_sigma", 0.05}}));
  json no_seed = gravity_mc(3, 1);
  no_seed["params"]["monte_carlo"].erase("seed");
  EXPECT_EQ(normalize_spec(no_seed)["params"]["monte_carlo"]["seed"], 1);
}

TEST(StudyKind, RefusesWithTheFieldNamed) {
  json s = selftest_grid();
  s["params"]["base"] = selftest_grid();
  EXPECT_EQ(field_of(s), "params.base.kind");
  s = selftest_grid();
  s["params"]["grid"] = {{"params.nope", {1}}};
  EXPECT_EQ(field_of(s), "params.grid.params.nope[0]");
  s["params"]["grid"] = {{"nope", {1}}};
  EXPECT_EQ(field_of(s), "params.grid.nope");
  s["params"]["grid"] = {{"params.steps", {1, 2, 100000}}};
  EXPECT_EQ(field_of(s), "params.grid.params.steps[2]");  // out of the kind's range
  s["params"]["grid"] = {{"params.steps", json::array()}};
  EXPECT_EQ(field_of(s), "params.grid.params.steps");
  json many = json::array();
  for (int i = 1; i <= 200; ++i) many.push_back(i);
  json hundred = json::array();
  for (int i = 0; i < 60; ++i) hundred.push_back(i);
  s["params"]["grid"] = {{"params.steps", many}, {"params.step_ms", hundred}};  // 12000 > 10000
  EXPECT_EQ(field_of(s), "params.grid.params.steps");
  s = selftest_grid();
  s["params"]["outputs"] = {"steps", "a..b"};
  EXPECT_EQ(field_of(s), "params.outputs[1]");
  s["params"].erase("outputs");
  EXPECT_EQ(field_of(s), "params.outputs");
  s = selftest_grid();
  s["params"]["monte_carlo"] = gravity_mc(3, 1)["params"]["monte_carlo"];
  EXPECT_EQ(field_of(s), "params.monte_carlo");
  s = gravity_mc(10001, 1);
  EXPECT_EQ(field_of(s), "params.monte_carlo.samples");
  s = gravity_mc(3, 1);
  s["params"]["monte_carlo"]["dispersions"]["model.overrides.gravity"]["rel_sigma"] = -1;
  EXPECT_EQ(field_of(s), "params.monte_carlo.dispersions.model.overrides.gravity.rel_sigma");
  s = gravity_mc(3, 1);
  s["params"]["monte_carlo"]["dispersions"]["model.overrides.stiffness"] = {{"dist", "uniform"}, {"min", 1}, {"max", 2}};
  EXPECT_EQ(field_of(s), "params.monte_carlo.dispersions.model.overrides.stiffness");
  s = gravity_mc(3, 1);
  s["params"]["monte_carlo"]["seed"] = -3;
  EXPECT_EQ(field_of(s), "params.monte_carlo.seed");
  s = gravity_mc(3, 1);
  s["model"] = json::object();
  EXPECT_EQ(field_of(s), "model");
  // A continuous dispersion of a whole-number parameter (every case would fail) is refused; of
  // a number parameter whose base value happens to be whole, it is not.
  s = gravity_mc(3, 1);
  s["params"]["monte_carlo"]["dispersions"] = {{"params.count", {{"dist", "normal"}, {"rel_sigma", 0.2}}}};
  EXPECT_EQ(field_of(s), "params.monte_carlo.dispersions.params.count");
  s["params"]["monte_carlo"]["dispersions"] = {{"model.overrides.mast_elements", {{"dist", "uniform"}, {"min", 8}, {"max", 12}}}};
  EXPECT_EQ(field_of(s), "params.monte_carlo.dispersions.model.overrides.mast_elements");
  s["params"]["monte_carlo"]["dispersions"] = {{"model.overrides.cable_length", {{"dist", "normal"}, {"sigma", 0.5}, {"mean", 11}}}};
  EXPECT_NO_THROW(normalize_spec(s)) << "cable_length takes any number; its mean 11 is only whole by chance";
}

TEST(StudyKind, GridRunsInlineWithRowsStatisticsAndFailures) {
  const json r = run_spec(normalize_spec(selftest_grid()));
  ASSERT_EQ(r["rows"].size(), 6u);
  EXPECT_EQ(r["study"]["cases"], 6);
  EXPECT_EQ(r["study"]["succeeded"], 3);
  EXPECT_EQ(r["study"]["failed"], 3);
  // The last path varies fastest (params.fail after params.steps in path order).
  EXPECT_EQ(r["rows"][0]["inputs"], json({{"params.fail", false}, {"params.steps", 1}}));
  EXPECT_EQ(r["rows"][1]["inputs"], json({{"params.fail", false}, {"params.steps", 2}}));
  EXPECT_EQ(r["rows"][3]["inputs"], json({{"params.fail", true}, {"params.steps", 1}}));
  EXPECT_EQ(r["rows"][2]["outputs"]["steps"], 3);
  EXPECT_EQ(r["rows"][4]["status"], "failed");
  EXPECT_EQ(r["rows"][4]["error"]["code"], "numerical_failure");
  EXPECT_TRUE(r["rows"][4]["outputs"]["steps"].is_null());
  EXPECT_EQ(r["failures"].size(), 3u);
  EXPECT_EQ(r["failures"][0]["case"], 3);
  EXPECT_EQ(r["statistics"]["steps"]["count"], 3);
  EXPECT_DOUBLE_EQ(r["statistics"]["steps"]["mean"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(r["statistics"]["steps"]["std"].get<double>(), 1.0);
}

TEST(StudyKind, UnknownOutputPathsAreReportedPerCase) {
  json s = selftest_grid();
  s["params"]["outputs"] = {"steps", "no.such[0]"};
  const json r = run_spec(normalize_spec(s));
  EXPECT_EQ(r["rows"][0]["missing_outputs"], json({"no.such[0]"}));
  EXPECT_EQ(r["missing_outputs"]["no.such[0]"], 3);
  EXPECT_EQ(r["statistics"]["no.such[0]"]["count"], 0);
}

TEST(StudyKind, MonteCarloIsReproducibleAndDrawsAsDeclared) {
  const json spec = normalize_spec(gravity_mc(400, 12345));
  std::vector<json> specs;
  const json a = run_spec(spec, {}, echo_runner(&specs));
  const json b = run_spec(spec, {}, echo_runner());
  EXPECT_EQ(a, b);  // bit for bit
  EXPECT_EQ(a["study"]["seed"], 12345);
  EXPECT_DOUBLE_EQ(a["study"]["dispersions"]["model.overrides.gravity"]["mean"].get<double>(), 32.174);
  EXPECT_DOUBLE_EQ(a["study"]["dispersions"]["model.overrides.gravity"]["sigma"].get<double>(), 0.05 * 32.174);
  const json c = run_spec(normalize_spec(gravity_mc(400, 12346)), {}, echo_runner());
  EXPECT_NE(a["rows"][0]["inputs"], c["rows"][0]["inputs"]);
  ASSERT_EQ(a["rows"].size(), 400u);
  for (std::size_t i = 0; i < 400; ++i) {
    // The varied inputs are what the case's spec says (the echo's outputs).
    EXPECT_EQ(a["rows"][i]["inputs"]["model.overrides.gravity"], a["rows"][i]["outputs"]["model.overrides.gravity"]);
    EXPECT_EQ(a["rows"][i]["outputs"]["params.count"], 4);
    const double L = a["rows"][i]["inputs"]["model.overrides.cable_length"].get<double>();
    EXPECT_GE(L, 11.0 * 0.9);
    EXPECT_LE(L, 11.0 * 1.1);
  }
  for (const auto& s : specs) EXPECT_EQ(normalize_spec(s), s);  // each case spec is normalized
  const json& g = a["statistics"]["model.overrides.gravity"];
  // 400 samples of N(32.174, 1.6087): 4 standard errors on the mean (0.08) and sigma (0.057).
  EXPECT_NEAR(g["mean"].get<double>(), 32.174, 4 * 1.6087 / 20);
  EXPECT_NEAR(g["std"].get<double>(), 0.05 * 32.174, 4 * 1.6087 / std::sqrt(800.0));
  const json& u = a["statistics"]["model.overrides.cable_length"];
  EXPECT_NEAR(u["mean"].get<double>(), 11.0, 4 * 2.2 / std::sqrt(12.0) / 20);
}

TEST(StudyKind, PresetStudiesNormalize) {
  const JobKind* k = find_job_kind("study");
  ASSERT_NE(k, nullptr);
  const json& sc = k->params_schema.at("x-scenarios");
  ASSERT_EQ(sc.size(), 3u);
  for (const auto& s : sc) {
    const json n = normalize_spec({{"kind", "study"}, {"params", s.at("params")}});
    EXPECT_EQ(normalize_spec(n), n) << s.at("name");
  }
}

}  // namespace
}  // namespace scole::api
