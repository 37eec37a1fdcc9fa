#pragma once
// The "model" part of a job spec: the lab preset (with named overrides) or a custom structure.
#include <nlohmann/json.hpp>

#include "engine/analysis/eigen_solver.hpp"
#include "engine/analysis/lab_cases.hpp"

namespace scole::api {

struct ModelSpec {
  bool is_lab = true;
  LabParams lab;
  SystemOptions system;
  JointPlacement joint_placement = JointPlacement::Table3;
  EigenMethod eigen_method = EigenMethod::Auto;
  Structure custom;              // when !is_lab
  nlohmann::json normalized;     // the model with every default written out
};

// Throws ApiError naming the field (e.g. "model.members[2].EI").
ModelSpec parse_model(const nlohmann::json& model);

// JSON Schema of the model (for OpenAPI).
nlohmann::json model_schema();

}  // namespace scole::api
