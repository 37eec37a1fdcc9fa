#include "api/kinds/maneuver_params.hpp"

#include "api/errors.hpp"
#include "api/validate.hpp"
#include "engine/common/geometry.hpp"

namespace scole::api {

namespace {
// The plan's number parameters, each declared once: normalize checks these, the schema shows them.
constexpr Range kAngleDeg{-90, 90, 0.01, false, "maneuver angle, deg: nonzero"};
constexpr Range kMomentMax{1e-3, 1000, 0, false, "M_max, ft lb"};
constexpr Range kActuatorA{-1e4, -1e-3, 0, false, "Eq. 19 actuator pole a, 1/s: negative (stable), |a| >= 1e-3"};
constexpr Range kActuatorB{-1e4, 1e4, 1e-3, false, "Eq. 19 input gain b, 1/s: nonzero (M_max |a/b| must stay finite)"};
// A sampling period below 1 ms is no sampling a controller does, and a tiny one overflows
// t / sample_dt (the switch times rounded onto the grid).
constexpr Range kSampleDt{0, 1, 1e-3, true, "sampling period, s: 0 = continuous switching, else 1 ms to 1 s"};
}  // namespace

void normalize_plan_params(const json& p, json& out) {
  out["angle_deg"] = get_number(p, "angle_deg", "params", 20.0, kAngleDeg);
  out["axis"] = get_choice(p, "axis", "params", "roll", {"roll", "pitch"});
  out["moment_max_ft_lb"] = get_number(p, "moment_max_ft_lb", "params", 5.0, kMomentMax);
  out["actuator_a"] = get_number(p, "actuator_a", "params", -10.0, kActuatorA);
  out["actuator_b"] = get_number(p, "actuator_b", "params", 1.0, kActuatorB);
  out["moment_bound"] = get_choice(p, "moment_bound", "params", "steady-output", {"steady-output", "command"});
  out["instantaneous_actuator"] = get_bool(p, "instantaneous_actuator", "params", false);
  out["sample_dt_s"] = get_number(p, "sample_dt_s", "params", 0.0, kSampleDt);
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
      {"angle_deg", number_schema(kAngleDeg, 20)},
      {"axis", {{"type", "string"}, {"enum", {"roll", "pitch"}}, {"default", "roll"}, {"description", "body axis x_O (roll) or y_O (pitch)"}}},
      {"moment_max_ft_lb", number_schema(kMomentMax, 5)},
      {"actuator_a", number_schema(kActuatorA, -10, "Eq. 19: dF/dt = a F + b F_c")},
      {"actuator_b", number_schema(kActuatorB, 1)},
      {"moment_bound", {{"type", "string"}, {"enum", {"steady-output", "command"}}, {"default", "steady-output"},
                        {"description", "steady-output: |F_c| <= M_max |a/b| so the steady actuator output is M_max; command: |F_c| <= M_max"}}},
      {"instantaneous_actuator", {{"type", "boolean"}, {"default", false}, {"description", "ideal actuator (a -> -infinity)"}}},
      {"sample_dt_s", number_schema(kSampleDt, 0, "> 0: switches on multiples of this sampling time")}};
}

}  // namespace scole::api
