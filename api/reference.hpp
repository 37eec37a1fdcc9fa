#pragma once
// The paper's published numbers (docs/reference/paper-values.json), compiled in.
#include <nlohmann/json.hpp>

namespace scole::api {
const nlohmann::json& paper_values();
// Fig. 10's joint heights, ft above O: the paper's z_B1 and z_B2 (panels 0, 1) and our z_B3
// (panel 2; the paper says only "a further increase").
inline constexpr double kFig10ZB3 = 0.497;
double fig10_joint_z(int panel);
}  // namespace scole::api
