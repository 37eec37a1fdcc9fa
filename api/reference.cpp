#include "api/reference.hpp"

namespace scole::api {

const nlohmann::json& paper_values() {
  static const nlohmann::json values = nlohmann::json::parse(
#include "paper_values.inc"
  );
  return values;
}

}  // namespace scole::api
