#pragma once
// docs/validation.md, generated from the engine through the same job specs users submit:
// paper value, ours, difference for every Table 3-5 entry and the closed-form checks.
#include <string>

namespace scole::api {
std::string validation_report_markdown();
// The maneuver and control section (api/validation_maneuver.cpp).
std::string maneuver_validation_markdown();
}  // namespace scole::api
