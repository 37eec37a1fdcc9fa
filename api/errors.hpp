#pragma once
// API errors: every 4xx/5xx body is {"error":{"code":..,"message":..,"field":..}}.
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace scole::api {

struct ApiError : std::runtime_error {
  int http_status;    // 400, 404, 409, 413, 422, 429, 503, 500 ...
  std::string code;   // machine-readable, e.g. "invalid_field", "unknown_kind"
  std::string field;  // JSON path of the offending input ("params.count"), or empty
  ApiError(int status, std::string error_code, const std::string& message, std::string field_path = {})
      : std::runtime_error(message), http_status(status), code(std::move(error_code)), field(std::move(field_path)) {}
};

// Shorthand for the common 400 "this field is wrong" error.
inline ApiError invalid_field(const std::string& field, const std::string& reason) {
  return ApiError(400, "invalid_field", field + ": " + reason, field);
}

inline nlohmann::json error_body(const std::string& code, const std::string& message, const std::string& field = {}) {
  nlohmann::json e = {{"code", code}, {"message", message}};
  e["field"] = field.empty() ? nlohmann::json(nullptr) : nlohmann::json(field);
  return {{"error", e}};
}
inline nlohmann::json error_body(const ApiError& e) { return error_body(e.code, e.what(), e.field); }

}  // namespace scole::api
