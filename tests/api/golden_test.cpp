// Results of every example and scenario in /api/presets, compared with the results recorded in
// tests/api/golden/ before a refactoring: a redesign that is meant to change no behaviour must
// reproduce every number to 1e-12 relative. Long arrays are thinned (the same way on both
// sides) to keep the recorded files small; timings are skipped.
//
// Re-record (only when a change of results is intended, and say so in the commit):
//   SCOLE_UPDATE_GOLDEN=1 build/tests/api/api_tests --gtest_filter='Golden*'
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "api/job_kind.hpp"
#include "api/presets.hpp"

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

constexpr double kRelTol = 1e-12;
constexpr double kAbsTol = 1e-13;
constexpr std::size_t kKeepPerArray = 24;

const fs::path kGoldenDir = fs::path(SCOLE_SOURCE_DIR) / "tests" / "api" / "golden";

bool is_timing_key(const std::string& k) { return k.find("timing") != std::string::npos || k == "elapsed_ms"; }

// Keeps kKeepPerArray evenly spaced entries (and the last) of long arrays, recursively.
json thin(const json& j) {
  if (j.is_object()) {
    json out = json::object();
    for (auto it = j.begin(); it != j.end(); ++it)
      if (!is_timing_key(it.key())) out[it.key()] = thin(it.value());
    return out;
  }
  if (j.is_array()) {
    json out = json::array();
    const std::size_t n = j.size();
    if (n <= kKeepPerArray) {
      for (const auto& v : j) out.push_back(thin(v));
    } else {
      for (std::size_t k = 0; k < kKeepPerArray; ++k) out.push_back(thin(j[k * (n - 1) / (kKeepPerArray - 1)]));
    }
    return out;
  }
  return j;
}

void compare(const json& want, const json& got, const std::string& path, std::vector<std::string>& diffs) {
  if (diffs.size() > 20) return;
  if (want.is_number() && got.is_number()) {
    const double a = want.get<double>(), b = got.get<double>();
    if (std::abs(a - b) > kRelTol * std::max(std::abs(a), std::abs(b)) + kAbsTol) {
      std::ostringstream s;
      s.precision(17);
      s << path << ": recorded " << a << ", now " << b;
      diffs.push_back(s.str());
    }
    return;
  }
  if (want.type() != got.type()) {
    diffs.push_back(path + ": recorded " + want.dump().substr(0, 80) + ", now " + got.dump().substr(0, 80));
    return;
  }
  if (want.is_object()) {
    for (auto it = want.begin(); it != want.end(); ++it) {
      if (!got.contains(it.key())) diffs.push_back(path + "." + it.key() + ": missing now");
      else compare(it.value(), got.at(it.key()), path + "." + it.key(), diffs);
    }
    for (auto it = got.begin(); it != got.end(); ++it)
      if (!want.contains(it.key())) diffs.push_back(path + "." + it.key() + ": new field");
    return;
  }
  if (want.is_array()) {
    if (want.size() != got.size()) {
      diffs.push_back(path + ": " + std::to_string(want.size()) + " entries recorded, " + std::to_string(got.size()) + " now");
      return;
    }
    for (std::size_t i = 0; i < want.size(); ++i) compare(want[i], got[i], path + "[" + std::to_string(i) + "]", diffs);
    return;
  }
  if (want != got) diffs.push_back(path + ": recorded " + want.dump() + ", now " + got.dump());
}

struct Case {
  std::string name;
  json spec;
};

std::vector<Case> cases() {
  std::vector<Case> out;
  const json doc = scole::api::presets_document();
  for (const auto& k : doc["kinds"]) {
    if (k["name"] == "selftest") continue;
    out.push_back({k["name"].get<std::string>() + "/example", k["example"]});
  }
  for (const auto& s : doc["scenarios"]) {
    if (s["kind"] == "selftest") continue;
    out.push_back({s["name"].get<std::string>(), s["spec"]});
  }
  return out;
}

std::string file_name(std::string name) {
  for (auto& ch : name)
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '-' && ch != '_') ch = '_';
  return name + ".json";
}

class Golden : public ::testing::TestWithParam<Case> {};

TEST_P(Golden, ResultsEqualTheRecordedOnes) {
  const Case& c = GetParam();
  const json result = thin(scole::api::run_spec(scole::api::normalize_spec(c.spec)));
  const fs::path file = kGoldenDir / file_name(c.name);
  if (std::getenv("SCOLE_UPDATE_GOLDEN")) {
    fs::create_directories(kGoldenDir);
    std::ofstream(file) << json({{"spec", c.spec}, {"result", result}}).dump() << "\n";
    // No skip: what was written is read back and compared below like any recorded result.
  }
  std::ifstream in(file);
  ASSERT_TRUE(in) << "no recorded result " << file << " (record with SCOLE_UPDATE_GOLDEN=1)";
  const json recorded = json::parse(in);
  ASSERT_EQ(recorded["spec"], c.spec) << "the scenario's spec changed; re-record it deliberately";
  std::vector<std::string> diffs;
  compare(recorded["result"], result, "result", diffs);
  std::string all;
  for (const auto& d : diffs) all += "\n  " + d;
  EXPECT_TRUE(diffs.empty()) << c.name << ":" << all;
}

INSTANTIATE_TEST_SUITE_P(PresetsAndScenarios, Golden, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<Case>& i) {
                           std::string n = i.param.name;
                           for (auto& ch : n)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return n;
                         });

}  // namespace
