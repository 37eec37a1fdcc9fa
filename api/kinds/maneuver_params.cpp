#include "api/kinds/maneuver_params.hpp"

#include "api/validate.hpp"
#include "engine/common/geometry.hpp"

namespace scole::api {

namespace {
// The plan's number ranges.
constexpr Range kAngleDeg{-90, 90, 0.01, false, "maneuver angle, deg: nonzero"};
constexpr Range kMomentMax{1e-3, 1000, 0, false, "M_max, ft lb"};
constexpr Range kActuatorA{-1e4, -1e-3, 0, false, "Eq. 19 actuator pole a, 1/s: negative (stable), |a| >= 1e-3"};
constexpr Range kActuatorB{-1e4, 1e4, 1e-3, false, "Eq. 19 input gain b, 1/s: nonzero (M_max |a/b| must stay finite)"};
// A sampling period below 1 ms is no sampling a controller does, and a tiny one overflows
// t / sample_dt (the switch times rounded onto the grid).
constexpr Range kSampleDt{0, 1, 1e-3, true, "sampling period, s: 0 = continuous switching, else 1 ms to 1 s"};
}  // namespace

const ParamTable<MinTimeManeuverSpec>& plan_params() {
  using S = MinTimeManeuverSpec;
  static const ParamTable<S> table = [] {
    ParamTable<S> t;
    t.number("angle_deg", kAngleDeg, 20.0, "deg", "", &S::angle_rad, deg2rad, rad2deg);
    t.choice("axis", {"roll", "pitch", "yaw"}, "roll", "body axis x_O (roll), y_O (pitch) or z_O (yaw); or a vector [x, y, z] in body axes");
    t.number("moment_max_ft_lb", kMomentMax, 5.0, "ft lb", "", &S::moment_max);
    t.number("actuator_a", kActuatorA, -10.0, "1/s", "Eq. 19: dF/dt = a F + b F_c", &S::a);
    t.number("actuator_b", kActuatorB, 1.0, "1/s", "", &S::b);
    t.choice<MomentBound>("moment_bound", {{"steady-output", MomentBound::SteadyOutput}, {"command", MomentBound::Command}}, "steady-output",
                          "steady-output: |F_c| <= M_max |a/b| so the steady actuator output is M_max; command: |F_c| <= M_max", &S::bound);
    t.boolean("instantaneous_actuator", false, "ideal actuator (a -> -infinity)", &S::instantaneous_actuator);
    t.number("sample_dt_s", kSampleDt, 0.0, "s", "> 0: switches on multiples of this sampling time", &S::sample_dt);
    return t;
  }();
  return table;
}

Vector3d axis_vector(const json& axis) {
  if (axis.is_array()) return Vector3d(axis[0].get<double>(), axis[1].get<double>(), axis[2].get<double>()).normalized();
  const std::string a = axis.get<std::string>();
  return a == "pitch" ? Vector3d::UnitY() : a == "yaw" ? Vector3d::UnitZ() : Vector3d::UnitX();
}

json take_vector_axis(json& params, const std::string& path) {
  if (!params.is_object() || !params.contains("axis") || !params.at("axis").is_array()) return nullptr;
  const json& a = params.at("axis");
  if (a.size() != 3) throw invalid_field(path, "must be \"roll\", \"pitch\", \"yaw\" or a vector [x, y, z] in body axes");
  constexpr Range kComponent{-1e6, 1e6, 0, false, "body axes"};
  const Vector3d v(checked_number(a[0], path + "[0]", kComponent), checked_number(a[1], path + "[1]", kComponent),
                   checked_number(a[2], path + "[2]", kComponent));
  if (v.norm() < 1e-12) throw invalid_field(path, "must not be the zero vector");
  const Vector3d u = v.normalized();
  params.erase("axis");
  return {u.x(), u.y(), u.z()};
}

json with_named_axis(const json& params) {
  json p = params;
  if (p.contains("axis") && p.at("axis").is_array()) p["axis"] = "roll";
  return p;
}

void widen_axis_schema(json& schema) {
  if (!schema.contains("properties") || !schema["properties"].contains("axis")) return;
  json named = schema["properties"]["axis"];
  const json def = named.value("default", json("roll"));
  named.erase("default");
  const std::string description = named.value("description", std::string());
  named.erase("description");
  schema["properties"]["axis"] = {
      {"description", description.empty() ? "rotation axis: a body axis name or a vector [x, y, z] in body axes (normalized)" : description},
      {"default", def},
      {"oneOf", json::array({named, {{"type", "array"}, {"items", {{"type", "number"}}}, {"minItems", 3}, {"maxItems", 3}}})}};
}

}  // namespace scole::api
