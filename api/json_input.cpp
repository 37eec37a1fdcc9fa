#include "api/json_input.hpp"

#include <string>

#include "api/errors.hpp"

namespace scole::api {

namespace {

// The deepest nesting of objects and arrays in `text`, stopping as soon as it passes `limit`:
// one linear pass that skips strings (with their escapes). A pre-scan instead of nlohmann's
// parser callback: with a callback the DOM parser rescans the parent container at every
// object's end, so a body of 350k "{}" took 70 s to parse (quadratic).
int max_depth(std::string_view text, int limit) {
  int depth = 0, deepest = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') ++i;
      else if (c == '"') in_string = false;
      continue;
    }
    if (c == '"') in_string = true;
    else if (c == '[' || c == '{') {
      if (++depth > deepest) deepest = depth;
      if (deepest > limit) return deepest;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return deepest;
}

}  // namespace

nlohmann::json parse_json(std::string_view text, std::string_view what) {
  using json = nlohmann::json;
  if (max_depth(text, kMaxJsonDepth) > kMaxJsonDepth)
    throw ApiError(400, "invalid_json",
                   std::string(what) + " nests objects and arrays deeper than " + std::to_string(kMaxJsonDepth) +
                       " levels (the limit; a job spec needs only a few)");
  try {
    return json::parse(text.begin(), text.end());
  } catch (const json::exception& e) {  // parse_error, or out_of_range for 1e400
    throw ApiError(400, "invalid_json", std::string(what) + " is not valid JSON: " + e.what());
  }
}

}  // namespace scole::api
