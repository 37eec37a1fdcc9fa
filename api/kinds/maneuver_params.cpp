#include "api/kinds/maneuver_params.hpp"

#include "api/errors.hpp"
#include "api/validate.hpp"
#include "engine/common/geometry.hpp"

namespace scole::api {

void normalize_plan_params(const json& p, json& out) {
  out["angle_deg"] = get_number(p, "angle_deg", "params", 20.0, {-90, 90});
  if (out["angle_deg"].get<double>() == 0.0) throw invalid_field("params.angle_deg", "must be nonzero");
  out["axis"] = get_choice(p, "axis", "params", "roll", {"roll", "pitch"});
  out["moment_max_ft_lb"] = get_number(p, "moment_max_ft_lb", "params", 5.0, {0, 1000, true});
  out["actuator_a"] = get_number(p, "actuator_a", "params", -10.0, {-10000, 0});
  if (out["actuator_a"].get<double>() == 0.0) throw invalid_field("params.actuator_a", "must be negative (a stable actuator)");
  out["actuator_b"] = get_number(p, "actuator_b", "params", 1.0, {-10000, 10000});
  if (out["actuator_b"].get<double>() == 0.0) throw invalid_field("params.actuator_b", "must be nonzero");
  out["moment_bound"] = get_choice(p, "moment_bound", "params", "steady-output", {"steady-output", "command"});
  out["instantaneous_actuator"] = get_bool(p, "instantaneous_actuator", "params", false);
  out["sample_dt_s"] = get_number(p, "sample_dt_s", "params", 0.0, {0, 1});
}

MinTimeManeuverSpec plan_spec(const json& p) {
  MinTimeManeuverSpec s;
  s.angle_rad = deg2rad(p.at("angle_deg").get<double>());
  s.moment_max = p.at("moment_max_ft_lb");
  s.a = p.at("actuator_a");
  s.b = p.at("actuator_b");
  s.bound = p.at("moment_bound") == "command" ? MomentBound::Command : MomentBound::SteadyOutput;
  s.instantaneous_actuator = p.at("instantaneous_actuator");
  s.sample_dt = p.at("sample_dt_s");
  return s;
}

json plan_params_schema() {
  return {
      {"angle_deg", {{"type", "number"}, {"default", 20}, {"minimum", -90}, {"maximum", 90}, {"description", "maneuver angle, deg (nonzero)"}}},
      {"axis", {{"type", "string"}, {"enum", {"roll", "pitch"}}, {"default", "roll"}, {"description", "body axis x_O (roll) or y_O (pitch)"}}},
      {"moment_max_ft_lb", {{"type", "number"}, {"default", 5}, {"exclusiveMinimum", 0}, {"maximum", 1000}, {"description", "M_max, ft lb"}}},
      {"actuator_a", {{"type", "number"}, {"default", -10}, {"description", "Eq. 19: dF/dt = a F + b F_c (a < 0), 1/s"}}},
      {"actuator_b", {{"type", "number"}, {"default", 1}, {"description", "Eq. 19 input gain, 1/s (nonzero)"}}},
      {"moment_bound", {{"type", "string"}, {"enum", {"steady-output", "command"}}, {"default", "steady-output"},
                        {"description", "steady-output: |F_c| <= M_max |a/b| so the steady actuator output is M_max; command: |F_c| <= M_max"}}},
      {"instantaneous_actuator", {{"type", "boolean"}, {"default", false}, {"description", "ideal actuator (a -> -infinity)"}}},
      {"sample_dt_s", {{"type", "number"}, {"default", 0}, {"minimum", 0}, {"maximum", 1},
                       {"description", "0: continuous switching; > 0: switches on multiples of this sampling time, s"}}}};
}

}  // namespace scole::api
