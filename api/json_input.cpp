#include "api/json_input.hpp"

#include <string>

#include "api/errors.hpp"

namespace scole::api {

namespace {
struct TooDeep {};  // thrown out of the parser callback, so the parse stops at the first excess level
}  // namespace

nlohmann::json parse_json(std::string_view text, std::string_view what) {
  using json = nlohmann::json;
  // The callback's depth counts the containers around the one starting: 0 for the top level.
  const json::parser_callback_t depth_check = [](int depth, json::parse_event_t event, json&) {
    if ((event == json::parse_event_t::object_start || event == json::parse_event_t::array_start) &&
        depth >= kMaxJsonDepth)
      throw TooDeep{};
    return true;
  };
  try {
    return json::parse(text.begin(), text.end(), depth_check);
  } catch (const TooDeep&) {
    throw ApiError(400, "invalid_json",
                   std::string(what) + " nests objects and arrays deeper than " + std::to_string(kMaxJsonDepth) +
                       " levels (the limit; a job spec needs only a few)");
  } catch (const json::exception& e) {  // parse_error, or out_of_range for 1e400
    throw ApiError(400, "invalid_json", std::string(what) + " is not valid JSON: " + e.what());
  }
}

}  // namespace scole::api
