#include "api/presets.hpp"

#include "api/job_kind.hpp"
#include "api/model_body.hpp"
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

// The named model presets' scenarios (api/model_body.cpp): each preset through the kinds it is for.
json preset_scenarios() {
  auto scenario = [](const std::string& preset, const std::string& kind, const std::string& name, const std::string& summary, json params) {
    return json{{"name", preset + "/" + kind + "/" + name},
                {"kind", kind},
                {"summary", summary},
                {"spec", {{"kind", kind}, {"model", {{"preset", preset}}}, {"params", std::move(params)}}}};
  };
  const json tip_actuators = json::array({{{"type", "force"}, {"at", "tip_right"}, {"direction", "x"}},
                                          {{"type", "force"}, {"at", "tip_left"}, {"direction", "x"}},
                                          {{"type", "force"}, {"at", "mid_right"}, {"direction", "x"}},
                                          {{"type", "force"}, {"at", "mid_left"}, {"direction", "x"}},
                                          {{"type", "torque"}, {"at", "joint"}, {"direction", "z"}}});
  return json::array(
      {scenario("orbit", "modes", "free-floating", "the SCOLE in orbit: six rigid-body modes (zero), then the elastic ones", {{"count", 12}}),
       scenario("orbit", "maneuver", "roll-natural-control", "20-deg roll of the SCOLE in orbit (no cable, zero g), natural control",
                {{"control", "natural"}, {"duration_s", 6.0}}),
       scenario("bus-arrays", "maneuver-plan", "yaw", "minimum-time 20-deg yaw of the bus with its arrays (its own inertia about z)",
                {{"axis", "yaw"}}),
       scenario("bus-arrays", "maneuver", "yaw-decentralized",
                "20-deg yaw slew of the bus, decentralized control with thrusters at the arrays' tips and middles and a yaw torquer on the bus",
                {{"axis", "yaw"}, {"control", "decentralized"}, {"actuators", tip_actuators}, {"output_node", "tip_right"},
                 {"duration_s", 20.0}, {"modes", 12}})});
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
  // and the kind's own named ones besides (e.g. one per paper figure, docs/figures.md)
  if (schema.contains("x-scenarios-extra") && schema["x-scenarios-extra"].is_array())
    for (const auto& s : schema["x-scenarios-extra"]) {
      if (!s.is_object() || !s.contains("name")) continue;
      out.push_back({{"name", k.name + "/" + s["name"].get<std::string>()},
                     {"kind", k.name},
                     {"summary", s.value("summary", std::string())},
                     {"spec", {{"kind", k.name}, {"params", s.value("params", json::object())}}}});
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
  for (auto& s : preset_scenarios()) scenarios.push_back(std::move(s));
  const json& paper = paper_values();
  json lab = {{"name", "lab"},
              {"summary", "The laboratory SCOLE of the paper: shuttle plate, mast, reflector antenna, "
                          "suspended by a cable through a universal joint (Tables 1-3)"},
              {"units", paper.value("units", json::object())},
              {"default", true}};
  json models = json::array({lab});
  for (const auto& m : model_presets_json()) models.push_back(m);
  return {{"models", models}, {"kinds", kinds}, {"scenarios", scenarios}};
}

}  // namespace scole::api
