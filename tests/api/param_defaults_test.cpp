// Issue 14 item 1: every parameter is declared once (api/param_table.hpp), so its three published
// forms cannot drift: for every parameter of every kind, the schema's default (what /api/presets
// and the dashboard show) = the normalized default (what runs and is hashed) = the engine's default
// (the member initializer of the engine spec the parameter fills, where it fills one). Integer
// ranges are checked too: the schema's bounds are accepted, one beyond them refused naming the
// field (the number ranges are param_ranges_test's).
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "api/errors.hpp"
#include "api/job_kind.hpp"
#include "api/presets.hpp"

using nlohmann::json;
using namespace scole::api;

namespace {

// Equal as JSON, numbers to 1e-14 relative (a unit conversion, e.g. deg -> rad -> deg, may round).
bool same_value(const json& a, const json& b) {
  if (a.is_number() && b.is_number()) {
    const double x = a.get<double>(), y = b.get<double>();
    return x == y || std::abs(x - y) <= 1e-14 * std::max(std::abs(x), std::abs(y));
  }
  if (a.is_array() && b.is_array()) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (!same_value(a[i], b[i])) return false;
    return true;
  }
  return a == b;
}

std::optional<json> normalized(const json& spec) {
  try {
    return normalize_spec(spec);
  } catch (const ApiError&) {
    return std::nullopt;
  }
}

// The bare kind, then its scenarios: the specs a parameter is tried in.
std::vector<json> base_specs(const JobKind& k) {
  std::vector<json> bases = {{{"kind", k.name}, {"params", json::object()}}};
  for (const auto& s : scenarios_of(k)) bases.push_back(s["spec"]);
  return bases;
}

// The normalized params of the first base spec that accepts `edit` (params[key] = value).
std::optional<json> normalized_with(const JobKind& k, const std::string& key, const json& value) {
  for (json spec : base_specs(k)) {
    spec["params"][key] = value;
    if (auto n = normalized(spec)) return (*n)["params"];
  }
  return std::nullopt;
}

// schema default and normalized default of one parameter path ("R", "gain_schedule.R_to").
struct Defaults {
  std::optional<json> schema, normalized;
};

Defaults defaults_of(const JobKind& k, const std::string& path) {
  Defaults d;
  const json& props = k.params_schema["properties"];
  const auto dot = path.find('.');
  const json bare = normalize_spec({{"kind", k.name}})["params"];
  if (dot == std::string::npos) {
    if (props.contains(path) && props[path].contains("default")) d.schema = props[path]["default"];
    if (bare.contains(path)) d.normalized = bare[path];
    return d;
  }
  const std::string parent = path.substr(0, dot), field = path.substr(dot + 1);
  if (props.contains(parent) && props[parent].contains("properties") && props[parent]["properties"].contains(field) &&
      props[parent]["properties"][field].contains("default"))
    d.schema = props[parent]["properties"][field]["default"];
  // An object parameter given as {}: its fields' defaults.
  if (const auto n = normalized_with(k, parent, json::object()); n && n->contains(parent) && (*n)[parent].contains(field))
    d.normalized = (*n)[parent][field];
  return d;
}

TEST(ParamDefaults, SchemaNormalizedAndEngineDefaultsAreTheSame) {
  int engine_checked = 0, schema_checked = 0;
  for (const JobKind& k : job_kinds()) {
    SCOPED_TRACE(k.name);
    // Every parameter the schema gives a default: normalize writes the same.
    const json& props = k.params_schema["properties"];
    for (auto it = props.begin(); it != props.end(); ++it) {
      std::vector<std::string> paths;
      if (it.value().contains("default")) paths.push_back(it.key());
      if (it.value().contains("properties"))
        for (auto f = it.value()["properties"].begin(); f != it.value()["properties"].end(); ++f)
          if (f.value().contains("default")) paths.push_back(it.key() + "." + f.key());
      for (const auto& path : paths) {
        const Defaults d = defaults_of(k, path);
        ASSERT_TRUE(d.schema.has_value()) << path;
        ASSERT_TRUE(d.normalized.has_value()) << path << ": normalize writes no default";
        EXPECT_TRUE(same_value(*d.schema, *d.normalized)) << path << ": schema " << d.schema->dump() << ", normalized " << d.normalized->dump();
        ++schema_checked;
      }
    }
    // Every parameter bound to an engine spec member: the member's initializer is that default too.
    if (!k.engine_defaults) continue;
    const json engine = k.engine_defaults();
    for (auto it = engine.begin(); it != engine.end(); ++it) {
      const Defaults d = defaults_of(k, it.key());
      ASSERT_TRUE(d.schema.has_value()) << it.key() << ": bound to the engine but the schema has no default";
      ASSERT_TRUE(d.normalized.has_value()) << it.key() << ": bound to the engine but normalize writes no default";
      EXPECT_TRUE(same_value(*d.schema, it.value())) << it.key() << ": schema " << d.schema->dump() << ", engine " << it.value().dump();
      EXPECT_TRUE(same_value(*d.normalized, it.value())) << it.key() << ": normalized " << d.normalized->dump() << ", engine " << it.value().dump();
      ++engine_checked;
    }
  }
  EXPECT_GE(schema_checked, 60);  // the walk really saw the kinds' parameters
  EXPECT_GE(engine_checked, 30);  // plan 7 twice, maneuver 15 + 4 schedule fields, stability 6, modes 1
}

TEST(ParamDefaults, EveryIntegerParameterHasItsDeclaredRangeEnforced) {
  int checked = 0;
  for (const JobKind& k : job_kinds()) {
    const json& props = k.params_schema["properties"];
    for (auto it = props.begin(); it != props.end(); ++it) {
      if (it.value().value("type", json()) != "integer") continue;
      SCOPED_TRACE(k.name + " params." + it.key());
      ASSERT_TRUE(it.value().contains("minimum") && it.value().contains("maximum")) << "no declared range: " << it.value().dump();
      const auto lo = it.value()["minimum"].get<std::int64_t>(), hi = it.value()["maximum"].get<std::int64_t>();
      // The bounds in the bare kind, or with its other parameters at their widest (controlled_modes <= modes).
      json wide = json::object();
      for (auto o = props.begin(); o != props.end(); ++o)
        if (o.key() != it.key() && o.value().value("type", json()) == "integer" && o.value().contains("maximum")) wide[o.key()] = o.value()["maximum"];
      for (std::int64_t x : {lo, hi}) {
        json spec = {{"kind", k.name}, {"params", {{it.key(), x}}}};
        json spec_wide = {{"kind", k.name}, {"params", wide}};
        spec_wide["params"][it.key()] = x;
        EXPECT_TRUE(normalized(spec) || normalized(spec_wide)) << x << " (a declared bound) refused";
      }
      for (std::int64_t x : {lo - 1, hi + 1}) {
        try {
          normalize_spec({{"kind", k.name}, {"params", {{it.key(), x}}}});
          ADD_FAILURE() << x << " accepted outside the declared range";
        } catch (const ApiError& e) {
          EXPECT_EQ(e.http_status, 400);
          EXPECT_EQ(e.field, "params." + it.key()) << e.what();
        }
      }
      ++checked;
    }
  }
  EXPECT_GE(checked, 10);
}

}  // namespace
