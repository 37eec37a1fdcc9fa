#include "api/kinds/maneuver_params.hpp"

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
    t.choice("axis", {"roll", "pitch"}, "roll", "body axis x_O (roll) or y_O (pitch)");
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

}  // namespace scole::api
