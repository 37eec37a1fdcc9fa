#include "api/reference.hpp"

namespace scole::api {

const nlohmann::json& paper_values() {
  static const nlohmann::json values = nlohmann::json::parse(
#include "paper_values.inc"
  );
  return values;
}

double fig10_joint_z(int panel) {
  const nlohmann::json& f10 = paper_values().at("stability_fig10");
  return panel == 0 ? f10.at("zB1").get<double>() : panel == 1 ? f10.at("zB2").get<double>() : kFig10ZB3;
}

}  // namespace scole::api
