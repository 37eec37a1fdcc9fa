#pragma once
// The one way untrusted JSON text (a request body, a spec file) becomes a json value.
#include <nlohmann/json.hpp>
#include <string_view>

namespace scole::api {

// Objects and arrays nested deeper than this are refused while parsing. No job spec needs more
// than a handful of levels; the bound keeps every later step (copies, comparisons, dump(), all
// recursive in nlohmann::json) far from the stack's limit whatever the body size.
inline constexpr int kMaxJsonDepth = 64;

// Parses `text` (iteratively, with a depth check at every object or array start). Throws
// ApiError 400 "invalid_json" for a syntax error, a number out of range (1e400), or nesting
// deeper than kMaxJsonDepth; `what` names the input in the message ("the body", "the spec").
nlohmann::json parse_json(std::string_view text, std::string_view what = "the body");

}  // namespace scole::api
