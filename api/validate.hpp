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

inline double number_value(const json& v, const std::string& path) {
  if (!v.is_number()) throw invalid_field(path, "must be a number");
  const double x = v.get<double>();
  if (!std::isfinite(x)) throw invalid_field(path, "must be finite");
  return x;
}

struct Range {
  double min = -INFINITY, max = INFINITY;
  bool min_exclusive = false;
};

inline double get_number(const json& obj, const char* key, const std::string& path, double fallback, Range r = {}) {
  const std::string p = join_path(path, key);
  if (!obj.contains(key)) return fallback;
  const double x = number_value(obj.at(key), p);
  if (r.min_exclusive ? !(x > r.min) : !(x >= r.min))
    throw invalid_field(p, std::string("must be ") + (r.min_exclusive ? "> " : ">= ") + json(r.min).dump());
  if (!(x <= r.max)) throw invalid_field(p, "must be <= " + json(r.max).dump());
  return x;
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

// The spec's "params" object, or an empty one when it is absent.
inline const json& params_of(const json& spec) {
  static const json empty = json::object();
  return spec.contains("params") ? require_object(spec.at("params"), "params") : empty;
}

}  // namespace scole::api
