#include "api/presets.hpp"

#include "api/job_kind.hpp"
#include "api/reference.hpp"

namespace scole::api {

namespace {

// Parameters with a "default" in the schema, as an example "params" object.
json default_params(const json& schema) {
  json params = json::object();
  if (schema.contains("properties") && schema["properties"].is_object())
    for (auto it = schema["properties"].begin(); it != schema["properties"].end(); ++it)
      if (it.value().is_object() && it.value().contains("default")) params[it.key()] = it.value()["default"];
  return params;
}

}  // namespace

json scenarios_of(const JobKind& k) {
  json out = json::array();
  const json& schema = k.params_schema;
  if (schema.contains("x-scenarios") && schema["x-scenarios"].is_array()) {
    for (const auto& s : schema["x-scenarios"]) {
      if (!s.is_object() || !s.contains("name")) continue;
      json params = s.value("params", json::object());
      out.push_back({{"name", k.name + "/" + s["name"].get<std::string>()},
                     {"kind", k.name},
                     {"summary", s.value("summary", std::string())},
                     {"spec", {{"kind", k.name}, {"params", params}}}});
    }
    return out;
  }
  if (schema.contains("properties") && schema["properties"].is_object())
    for (auto it = schema["properties"].begin(); it != schema["properties"].end(); ++it) {
      const json& p = it.value();
      if (!p.is_object() || !p.contains("enum") || !p["enum"].is_array()) continue;
      for (const auto& v : p["enum"]) {
        const std::string label = v.is_string() ? v.get<std::string>() : v.dump();
        json params = default_params(schema);
        params[it.key()] = v;
        out.push_back({{"name", k.name + "/" + label},
                       {"kind", k.name},
                       {"summary", k.summary + " (" + it.key() + " = " + label + ")"},
                       {"spec", {{"kind", k.name}, {"params", params}}}});
      }
    }
  return out;
}

json presets_document() {
  json kinds = json::array();
  json scenarios = json::array();
  for (const auto& k : job_kinds()) {
    kinds.push_back({{"name", k.name},
                     {"summary", k.summary},
                     {"params_schema", k.params_schema},
                     {"example", {{"kind", k.name}, {"params", default_params(k.params_schema)}}}});
    for (auto& s : scenarios_of(k)) scenarios.push_back(std::move(s));
  }
  const json& paper = paper_values();
  json lab = {{"name", "lab"},
              {"summary", "The laboratory SCOLE of the paper: shuttle plate, mast, reflector antenna, "
                          "suspended by a cable through a universal joint (Tables 1-3)"},
              {"units", paper.value("units", json::object())},
              {"default", true}};
  return {{"models", json::array({lab})}, {"kinds", kinds}, {"scenarios", scenarios}};
}

}  // namespace scole::api
