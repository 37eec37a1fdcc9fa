#pragma once
// Field-by-field validation of job specs: every failure names the JSON path and the reason.
#include <cmath>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "api/errors.hpp"

namespace scole::api {

using nlohmann::json;

inline std::string join_path(const std::string& base, const std::string& key) { return base.empty() ? key : base + "." + key; }

inline const json& require_object(const json& j, const std::string& path) {
  if (!j.is_object()) throw invalid_field(path, "must be an object");
  return j;
}

inline void reject_unknown_keys(const json& obj, const std::string& path, std::initializer_list<const char*> allowed) {
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    bool ok = false;
    for (const char* a : allowed) ok = ok || it.key() == a;
    if (!ok) {
      std::string list;
      for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      throw invalid_field(join_path(path, it.key()), "unknown field (allowed: " + list + ")");
    }
  }
}

// Any number of a spec: finite, not subnormal (no quantity in ft, slug, lb, s is below 1e-307, and
// such values overflow the first division by them), and -0 read as 0 (one spelling, one hash).
inline double number_value(const json& v, const std::string& path) {
  if (!v.is_number()) throw invalid_field(path, "must be a number");
  const double x = v.get<double>();
  if (!std::isfinite(x)) throw invalid_field(path, "must be finite");
  if (std::fpclassify(x) == FP_SUBNORMAL)
    throw invalid_field(path, "is a subnormal number (below 2.2e-308 in magnitude): give 0 or a meaningful value");
  return x == 0 ? 0.0 : x;
}

// The accepted values of one number parameter: [min, max], and, when min_abs > 0, no magnitude
// below min_abs (a step, period, length or gain that must not vanish) except 0 itself when
// zero_allowed. Declared once per parameter: get_number checks it, number_schema publishes it.
struct Range {
  double min = -INFINITY, max = INFINITY;
  double min_abs = 0;
  bool zero_allowed = false;
  const char* why = "";  // what the value is, for the error message ("a sampling period, s")
};

inline std::string number_text(double x) { return json(x).dump(); }

inline std::string range_text(const Range& r) {
  std::string s = std::isfinite(r.min) && std::isfinite(r.max) ? "between " + number_text(r.min) + " and " + number_text(r.max)
                  : std::isfinite(r.min)                        ? ">= " + number_text(r.min)
                  : std::isfinite(r.max)                        ? "<= " + number_text(r.max)
                                                                : "finite";
  if (r.min_abs > 0) s += std::string(r.zero_allowed ? ", either 0 or" : ",") + " at least " + number_text(r.min_abs) + " in magnitude";
  return s;
}

inline double checked_number(const json& v, const std::string& path, const Range& r) {
  const double x = number_value(v, path);
  const bool small = r.min_abs > 0 && std::abs(x) < r.min_abs && !(r.zero_allowed && x == 0);
  if (!(x >= r.min && x <= r.max) || small)
    throw invalid_field(path, std::string("must be ") + range_text(r) + (*r.why ? std::string(" (") + r.why + ")" : ""));
  return x;
}

inline double get_number(const json& obj, const char* key, const std::string& path, double fallback, Range r = {}) {
  if (!obj.contains(key)) return fallback;
  return checked_number(obj.at(key), join_path(path, key), r);
}

// The JSON Schema of a number parameter with range `r` (the same Range get_number checks).
inline json number_schema(const Range& r, const json& default_value = nullptr, const std::string& description = "") {
  json s = {{"type", "number"}};
  if (std::isfinite(r.min)) s["minimum"] = r.min;
  if (std::isfinite(r.max)) s["maximum"] = r.max;
  if (r.min_abs > 0) {
    json any = json::array();
    if (r.min < 0) any.push_back({{"maximum", -r.min_abs}});
    if (r.zero_allowed) any.push_back({{"enum", {0}}});
    if (r.max > 0) any.push_back({{"minimum", r.min_abs}});
    s["anyOf"] = any;
  }
  if (!default_value.is_null()) s["default"] = default_value;
  std::string d = description;
  if (*r.why) d += (d.empty() ? "" : "; ") + std::string(r.why);
  if (!d.empty()) s["description"] = d;
  return s;
}

inline int get_int(const json& obj, const char* key, const std::string& path, int fallback, int min, int max) {
  const std::string p = join_path(path, key);
  if (!obj.contains(key)) return fallback;
  const json& v = obj.at(key);
  if (!v.is_number_integer() && !(v.is_number_float() && std::floor(v.get<double>()) == v.get<double>()))
    throw invalid_field(p, "must be an integer");
  const double x = v.get<double>();
  if (x < min || x > max) throw invalid_field(p, "must be between " + std::to_string(min) + " and " + std::to_string(max));
  return static_cast<int>(x);
}

inline bool get_bool(const json& obj, const char* key, const std::string& path, bool fallback) {
  if (!obj.contains(key)) return fallback;
  if (!obj.at(key).is_boolean()) throw invalid_field(join_path(path, key), "must be true or false");
  return obj.at(key).get<bool>();
}

inline std::string get_choice(const json& obj, const char* key, const std::string& path, const std::string& fallback,
                              const std::vector<std::string>& allowed) {
  const std::string p = join_path(path, key);
  if (!obj.contains(key)) return fallback;
  if (!obj.at(key).is_string()) throw invalid_field(p, "must be a string");
  const std::string v = obj.at(key).get<std::string>();
  for (const auto& a : allowed)
    if (a == v) return v;
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  throw invalid_field(p, "must be one of: " + list);
}

// The spec's "model" (null when absent), by reference: user input is never copied.
inline const json& model_of(const json& spec) {
  static const json none;
  return spec.contains("model") ? spec.at("model") : none;
}

// The spec's "params" object, or an empty one when it is absent.
inline const json& params_of(const json& spec) {
  static const json empty = json::object();
  return spec.contains("params") ? require_object(spec.at("params"), "params") : empty;
}

}  // namespace scole::api
