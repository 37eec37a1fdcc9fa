// Issue 12 item 2: every number parameter of every job kind has a physically meaningful range,
// declared in its params_schema, and normalize enforces exactly that range. One generic walk over
// api::job_kinds(): each number-typed parameter (also array items and nested object properties)
// gets the values that crashed or slipped through (denormals, DBL_MIN, -0, +-1e308) and the
// schema's own bounds; each must be rejected with a 400 naming that field, or accepted only
// inside the declared range, and the bounds themselves must be accepted.
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "api/errors.hpp"
#include "api/job_kind.hpp"
#include "api/model_spec.hpp"
#include "api/presets.hpp"

using nlohmann::json;
using namespace scole::api;

namespace {

bool is_number_schema(const json& s) {
  if (!s.is_object() || !s.contains("type")) return false;
  const json& t = s["type"];
  if (t.is_string()) return t == "number";
  if (t.is_array())
    for (const auto& x : t)
      if (x == "number") return true;
  return false;
}

// Whether x satisfies the schema's numeric keywords (minimum, maximum, exclusive*, enum, anyOf).
bool in_declared_range(const json& s, double x) {
  if (s.contains("minimum") && !(x >= s["minimum"].get<double>())) return false;
  if (s.contains("maximum") && !(x <= s["maximum"].get<double>())) return false;
  if (s.contains("exclusiveMinimum") && s["exclusiveMinimum"].is_number() && !(x > s["exclusiveMinimum"].get<double>())) return false;
  if (s.contains("exclusiveMaximum") && s["exclusiveMaximum"].is_number() && !(x < s["exclusiveMaximum"].get<double>())) return false;
  if (s.contains("enum")) {
    bool any = false;
    for (const auto& v : s["enum"]) any = any || (v.is_number() && v.get<double>() == x);
    if (!any) return false;
  }
  if (s.contains("anyOf")) {
    bool any = false;
    for (const auto& sub : s["anyOf"]) any = any || in_declared_range(sub, x);
    if (!any) return false;
  }
  return true;
}

// The schema's own bounds: minimum/maximum here and in anyOf branches (enum values included).
std::vector<double> declared_bounds(const json& s) {
  std::vector<double> b;
  for (const char* k : {"minimum", "maximum"})
    if (s.contains(k)) b.push_back(s[k].get<double>());
  if (s.contains("enum"))
    for (const auto& v : s["enum"])
      if (v.is_number()) b.push_back(v.get<double>());
  if (s.contains("anyOf"))
    for (const auto& sub : s["anyOf"])
      for (double x : declared_bounds(sub)) b.push_back(x);
  return b;
}

// One number input: where it goes in the spec, and its schema.
struct NumberInput {
  std::string label;                      // "maneuver params.gain_schedule.R_to"
  std::string field;                      // the field an error must name
  json schema;                            // the number's own schema
  std::vector<std::string> path;          // keys from the spec root to the value's container
  std::string key;                        // the key holding the value
  int array_items = 0;                    // > 0: the value fills an array of this many items
};

json with_value(json spec, const NumberInput& in, double x) {
  json* at = &spec;
  for (const auto& k : in.path) {
    if (!at->contains(k) || !(*at)[k].is_object()) (*at)[k] = json::object();
    at = &(*at)[k];
  }
  if (in.array_items > 0)
    (*at)[in.key] = json(std::vector<double>(in.array_items, x));
  else
    (*at)[in.key] = x;
  return spec;
}

struct Outcome {
  bool accepted = false;
  int status = 0;
  std::string field, message;
};

Outcome submit(const json& spec) {
  Outcome o;
  try {
    normalize_spec(spec);
    o.accepted = true;
  } catch (const ApiError& e) {
    o.status = e.http_status;
    o.field = e.field;
    o.message = e.what();
  }
  return o;
}

bool names_field(const Outcome& o, const NumberInput& in) {
  if (o.field == in.field) return true;
  if (in.array_items == 0) return false;
  return o.field.rfind(in.field + "[", 0) == 0;  // an item of the array
}

// The specs a value is tried in: the bare kind ("otherwise default params"), then each named
// scenario of the kind (where a parameter needs a companion, e.g. angle_deg needs axis).
std::vector<json> base_specs(const JobKind& k, const json& model = nullptr) {
  std::vector<json> bases = {{{"kind", k.name}}};
  for (const auto& s : scenarios_of(k)) bases.push_back(s["spec"]);
  if (!model.is_null())
    for (auto& b : bases) b["model"] = model;
  return bases;
}

void collect(const json& props, const std::string& label, const std::string& field_prefix,
             const std::vector<std::string>& path, std::vector<NumberInput>& out) {
  for (auto it = props.begin(); it != props.end(); ++it) {
    const json& s = it.value();
    const std::string field = field_prefix + "." + it.key();
    if (is_number_schema(s)) out.push_back({label + " " + field, field, s, path, it.key(), 0});
    if (s.is_object() && s.value("type", json()) == "array" && s.contains("items") && is_number_schema(s["items"]))
      out.push_back({label + " " + field + "[]", field, s["items"], path, it.key(), std::max(1, s.value("minItems", 1))});
    if (s.is_object() && s.contains("properties")) {
      std::vector<std::string> sub = path;
      sub.push_back(it.key());
      collect(s["properties"], label, field, sub, out);
    }
  }
}

const std::vector<double> kProbes = {5e-324, 2.2250738585072014e-308, -0.0, 1e308, -1e308, -5e-324};

// Checks every probe and bound of `in` on the first base spec that accepts the bounds.
void check_input(const NumberInput& in, const std::vector<json>& bases) {
  SCOPED_TRACE(in.label);
  const std::vector<double> bounds = declared_bounds(in.schema);
  // Every number states its range: at least a minimum and a maximum.
  EXPECT_TRUE(in.schema.contains("minimum") && in.schema.contains("maximum")) << "no declared range: " << in.schema.dump();
  std::optional<json> base;
  for (const auto& b : bases) {
    bool all = true;
    for (double x : bounds) all = all && submit(with_value(b, in, x)).accepted;
    if (all) {
      base = b;
      break;
    }
  }
  ASSERT_TRUE(base.has_value()) << "no spec of the kind accepts the schema's bounds " << in.schema.dump();
  std::vector<double> values = kProbes;
  values.insert(values.end(), bounds.begin(), bounds.end());
  for (double x : values) {
    const json spec = with_value(*base, in, x);
    const Outcome o = submit(spec);
    if (o.accepted) {
      EXPECT_TRUE(in_declared_range(in.schema, x)) << x << " accepted outside the declared range " << in.schema.dump();
    } else {
      EXPECT_EQ(o.status, 400) << x << ": " << o.message;
      EXPECT_TRUE(names_field(o, in)) << x << " rejected naming '" << o.field << "' (" << o.message << ")";
    }
  }
  for (double x : bounds) EXPECT_TRUE(submit(with_value(*base, in, x)).accepted) << "schema bound " << x << " refused";
}

TEST(ParamRanges, EveryNumberParameterOfEveryKindHasAMeaningfulEnforcedRange) {
  int checked = 0;
  for (const JobKind& k : job_kinds()) {
    std::vector<NumberInput> inputs;
    collect(k.params_schema.value("properties", json::object()), k.name, "params", {"params"}, inputs);
    const std::vector<json> bases = base_specs(k);
    for (const auto& in : inputs) check_input(in, bases), ++checked;
  }
  EXPECT_GE(checked, 30);  // the walk really found the kinds' numbers
}

// The model's numbers (lab overrides, a custom structure's fields) through the modes kind.
TEST(ParamRanges, EveryNumberOfTheModelHasAMeaningfulEnforcedRange) {
  const JobKind* modes = find_job_kind("modes");
  ASSERT_NE(modes, nullptr);
  const json schema = model_schema();
  ASSERT_TRUE(schema.contains("anyOf")) << "model_schema() declares the lab and custom forms";
  int checked = 0;
  for (const json& form : schema["anyOf"]) {
    const json& props = form["properties"];
    std::vector<NumberInput> inputs;
    if (form["title"] == "lab") {
      collect(props["overrides"]["properties"], "modes", "model.overrides", {"model", "overrides"}, inputs);
      for (const auto& in : inputs) check_input(in, base_specs(*modes, {{"preset", "lab"}})), ++checked;
    } else if (form["title"] == "named preset") {
      continue;  // a name, no numbers
    } else {
      // A two-node cantilever; member fields go to members[0] (its own base per field).
      const json cantilever = {{"nodes", {{0, 0, 0}, {1, 0, 0}}},
                               {"members", {{{"from", 0}, {"to", 1}, {"EI", 1}, {"GJ", 1}, {"EA", 100}, {"mass_per_length", 0.01}}}},
                               {"supports", {0}},
                               // Units stated: any |g| within the components' range is taken (without, |g| must
                               // look like Earth's in ft/s^2, docs/structure-format.md).
                               {"gravity_units", "ft/s^2"}};
      collect(props["members"]["items"]["properties"], "modes", "model.members[0]", {}, inputs);
      for (const auto& in : inputs) {
        SCOPED_TRACE(in.label);
        auto member_with = [&](double x) {
          json spec = {{"kind", "modes"}, {"model", cantilever}};
          spec["model"]["members"][0][in.key] = x;
          return spec;
        };
        std::vector<double> values = kProbes;
        for (double x : declared_bounds(in.schema)) values.push_back(x);
        for (double x : values) {
          const Outcome o = submit(member_with(x));
          if (o.accepted)
            EXPECT_TRUE(in_declared_range(in.schema, x)) << x << " accepted outside " << in.schema.dump();
          else
            EXPECT_EQ(o.field, in.field) << x << ": " << o.message;
        }
        for (double x : declared_bounds(in.schema)) EXPECT_TRUE(submit(member_with(x)).accepted) << "schema bound " << x << " refused";
        EXPECT_TRUE(in.schema.contains("minimum") && in.schema.contains("maximum")) << "no declared range";
        ++checked;
      }
      std::vector<NumberInput> vectors;
      collect(props, "modes", "model", {"model"}, vectors);
      // The rigid body's and the suspension's numbers on a free-floating and a suspended structure.
      json floating = {{"nodes", {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}}},
                       {"members", json::array({{{"from", 0}, {"to", 1}, {"EI", 1}, {"GJ", 1}, {"EA", 100}, {"mass_per_length", 0.01}}})},
                       {"rigid_body", {{"mass", 1.0}, {"mass_center", {0, 0, 0}}, {"inertia", {1, 1, 1}}, {"attached_nodes", json::array({0})}}}};
      json suspended = floating;
      suspended["gravity"] = {0, 0, -32.174};
      suspended["suspension"] = {{"joint_node", 2}, {"length", 2.0}};
      std::vector<json> body_bases = base_specs(*modes, floating);
      for (const auto& b : base_specs(*modes, suspended)) body_bases.push_back(b);
      for (const auto& in : vectors) {
        const bool body = !in.path.empty() && in.path.size() > 1 && (in.path[1] == "rigid_body" || in.path[1] == "suspension");
        check_input(in, body ? body_bases : base_specs(*modes, cantilever)), ++checked;
      }
    }
  }
  EXPECT_GE(checked, 13);  // 7 lab overrides, 5 member sections, the gravity vector
}

}  // namespace
