#pragma once
// One declaration per parameter (issue 14): a job kind's parameters as a table of ParamDecl
// (key, type, default, range, unit, description, enum values, nullability), from which
//   - normalize_params: defaults filled in, ranges checked, unknown keys rejected with the allowed
//     list, every error a 400 naming the field,
//   - params_schema: the JSON Schema of "params" (OpenAPI 3.0 forms: "nullable": true),
//   - the typed engine spec: ParamTable<S>::apply writes each bound parameter into its member of S,
// all come from the same entries. A binding's engine default (the member's initializer in S{}) is
// published by engine_defaults(), so one test checks schema default = normalized default = engine
// default for every parameter of every kind. Rules that relate several fields stay small explicit
// checks in the kind after normalize_params.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "api/validate.hpp"

namespace scole::api {

enum class ParamType { Number, Integer, Boolean, Choice, NumberArray, Object };

// What normalize writes for a parameter that the spec omits and that has no default.
enum class WhenAbsent {
  Null,  // null (the kind computes it, or it is off)
  Omit   // nothing (the normalized spec has no such key)
};

struct ParamDecl {
  std::string key;
  ParamType type = ParamType::Number;
  std::optional<json> default_value;     // written when absent, published as the schema's "default"
  WhenAbsent when_absent = WhenAbsent::Null;  // only without a default
  bool nullable = false;                 // null is accepted as a value
  Range range;                           // Number; NumberArray items
  std::int64_t int_min = 0, int_max = 0; // Integer
  std::vector<std::string> choices;      // Choice
  std::size_t min_items = 0, max_items = 0;  // NumberArray
  std::vector<ParamDecl> fields;         // Object
  std::string unit, description;

  // Modifiers for the table's one-line declarations.
  ParamDecl& accepts_null() { return nullable = true, *this; }
  ParamDecl& omitted_when_absent() { return when_absent = WhenAbsent::Omit, *this; }
  ParamDecl& null_by_default() { return nullable = true, default_value = json(nullptr), *this; }
};

// ---- normalize

inline std::string allowed_keys_text(const std::vector<ParamDecl>& decls) {
  std::string list;
  for (const auto& d : decls) list += (list.empty() ? "" : ", ") + d.key;
  return list;
}

inline std::int64_t checked_integer(const json& v, const std::string& path, std::int64_t min, std::int64_t max) {
  if (!v.is_number_integer() && !(v.is_number_float() && std::isfinite(v.get<double>()) && std::floor(v.get<double>()) == v.get<double>()))
    throw invalid_field(path, "must be an integer");
  const auto range_error = [&] { return invalid_field(path, "must be between " + std::to_string(min) + " and " + std::to_string(max)); };
  if (v.is_number_unsigned()) {  // JSON's non-negative integers (up to 2^64 - 1)
    const std::uint64_t u = v.get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(max) || static_cast<std::int64_t>(u) < min) throw range_error();
    return static_cast<std::int64_t>(u);
  }
  if (v.is_number_float()) {
    const double x = v.get<double>();
    if (x < static_cast<double>(min) || x > static_cast<double>(max)) throw range_error();
    return static_cast<std::int64_t>(x);
  }
  const std::int64_t x = v.get<std::int64_t>();
  if (x < min || x > max) throw range_error();
  return x;
}

inline json normalize_params(const std::vector<ParamDecl>& decls, const json& params, const std::string& path);

// One present value of `d` (path: its field, e.g. "params.gain_schedule.R_to").
inline json normalize_value(const ParamDecl& d, const json& v, const std::string& path) {
  if (v.is_null() && d.nullable) return nullptr;
  switch (d.type) {
    case ParamType::Number:
      return checked_number(v, path, d.range);
    case ParamType::Integer:
      return checked_integer(v, path, d.int_min, d.int_max);
    case ParamType::Boolean:
      if (!v.is_boolean()) throw invalid_field(path, "must be true or false");
      return v.get<bool>();
    case ParamType::Choice: {
      if (!v.is_string()) throw invalid_field(path, "must be a string");
      for (const auto& c : d.choices)
        if (c == v.get<std::string>()) return c;
      std::string list;
      for (const auto& c : d.choices) list += (list.empty() ? "" : ", ") + c;
      throw invalid_field(path, "must be one of: " + list);
    }
    case ParamType::NumberArray: {
      const bool fixed = d.min_items == d.max_items;
      if (!v.is_array() || v.size() < d.min_items || v.size() > d.max_items)
        throw invalid_field(path, fixed ? "must be an array of " + std::to_string(d.max_items) + " numbers"
                                        : "must be an array of at most " + std::to_string(d.max_items) + " numbers");
      json out = json::array();
      for (std::size_t i = 0; i < v.size(); ++i) out.push_back(checked_number(v[i], path + "[" + std::to_string(i) + "]", d.range));
      return out;
    }
    case ParamType::Object:
      return normalize_params(d.fields, require_object(v, path), path);
  }
  return nullptr;
}

// The normalized params of `params` (an object; path its field, "params"): every declared key
// present or defaulted (or null / omitted as declared), in the declaration's checks.
inline json normalize_params(const std::vector<ParamDecl>& decls, const json& params, const std::string& path) {
  require_object(params, path);
  for (auto it = params.begin(); it != params.end(); ++it) {
    bool known = false;
    for (const auto& d : decls) known = known || d.key == it.key();
    if (!known) throw invalid_field(join_path(path, it.key()), "unknown field (allowed: " + allowed_keys_text(decls) + ")");
  }
  json out = json::object();
  for (const auto& d : decls) {
    // null = absent for a parameter whose absent form is null: the normalized spec writes it so,
    // and a normalized spec must be accepted again (resubmitting a stored job).
    const bool given = params.contains(d.key) && !(params.at(d.key).is_null() && d.when_absent == WhenAbsent::Null);
    if (given)
      out[d.key] = normalize_value(d, params.at(d.key), join_path(path, d.key));
    else if (d.default_value)
      out[d.key] = *d.default_value;
    else if (d.when_absent == WhenAbsent::Null)
      out[d.key] = nullptr;
  }
  return out;
}

// ---- schema

// The JSON Schema of one parameter (OpenAPI 3.0 Schema Object: nullable, no type arrays).
inline json param_schema(const ParamDecl& d);

inline json params_object_schema(const std::vector<ParamDecl>& decls) {
  json props = json::object();
  for (const auto& d : decls) props[d.key] = param_schema(d);
  return {{"type", "object"}, {"properties", props}, {"additionalProperties", false}};
}

inline json param_schema(const ParamDecl& d) {
  json s;
  switch (d.type) {
    case ParamType::Number:
      s = number_schema(d.range, nullptr, d.description);
      break;
    case ParamType::Integer:
      s = {{"type", "integer"}, {"minimum", d.int_min}, {"maximum", d.int_max}};
      if (!d.description.empty()) s["description"] = d.description;
      break;
    case ParamType::Boolean:
      s = {{"type", "boolean"}};
      if (!d.description.empty()) s["description"] = d.description;
      break;
    case ParamType::Choice:
      s = {{"type", "string"}, {"enum", d.choices}};
      if (!d.description.empty()) s["description"] = d.description;
      break;
    case ParamType::NumberArray:
      s = {{"type", "array"}, {"items", number_schema(d.range)}, {"maxItems", d.max_items}};
      if (d.min_items > 0) s["minItems"] = d.min_items;
      if (!d.description.empty()) s["description"] = d.description;
      break;
    case ParamType::Object:
      s = params_object_schema(d.fields);
      if (!d.description.empty()) s["description"] = d.description;
      break;
  }
  if (d.nullable) s["nullable"] = true;
  if (d.default_value) s["default"] = *d.default_value;
  if (!d.unit.empty()) s["x-unit"] = d.unit;
  return s;
}

// ---- the typed engine spec

// Declarations of one kind's parameters bound to the members of the engine spec S they set.
// Unbound parameters (e.g. the number of modes, which builds the model rather than the spec)
// are read from the normalized JSON by the kind itself.
template <class S>
class ParamTable {
 public:
  // A member of S: a pointer to data member (&S::duration) or a callable S& -> T&
  // ([](S& s) -> double& { return s.feedback.R; }).
  template <class T>
  using Access = std::function<T&(S&)>;

  const std::vector<ParamDecl>& decls() const { return decls_; }
  json normalize(const json& params, const std::string& path = "params") const { return normalize_params(decls_, params, path); }
  json schema() const { return params_object_schema(decls_); }

  // Writes every bound parameter of normalized `params` into `s` (the other members of s are kept).
  void apply(const json& params, S& s) const {
    for (std::size_t i = 0; i < decls_.size(); ++i)
      if (bindings_[i].apply && params.contains(decls_[i].key)) bindings_[i].apply(params.at(decls_[i].key), s);
  }
  S spec(const json& params) const {
    S s{};
    apply(params, s);
    return s;
  }

  // The engine's defaults of the bound parameters, as the API spells them, keyed by the
  // parameter's path ("duration_s", "gain_schedule.R_to"): the members of a default S{}.
  json engine_defaults() const {
    json out = json::object();
    const S s{};
    for (std::size_t i = 0; i < decls_.size(); ++i) {
      // A number whose default is null is computed by the kind (e.g. the model's inertia): the
      // member's initializer is a placeholder, not a default.
      const bool computed = decls_[i].type != ParamType::Object && decls_[i].default_value && decls_[i].default_value->is_null();
      if (bindings_[i].engine_default && !computed) out[decls_[i].key] = bindings_[i].engine_default(s);
      if (bindings_[i].field_defaults) {
        const json fields = bindings_[i].field_defaults();
        for (auto it = fields.begin(); it != fields.end(); ++it) out[decls_[i].key + "." + it.key()] = it.value();
      }
    }
    return out;
  }

  // ---- declarations (each returns its entry for modifiers such as accepts_null())

  template <class A = std::nullptr_t>
  ParamDecl& number(std::string key, const Range& range, std::optional<double> def, std::string unit, std::string description,
                    A access = nullptr, double (*to_engine)(double) = nullptr, double (*from_engine)(double) = nullptr) {
    ParamDecl& d = add(std::move(key), ParamType::Number, def ? std::optional<json>(json(*def)) : std::nullopt, std::move(unit),
                       std::move(description));
    d.range = range;
    if constexpr (!std::is_same_v<A, std::nullptr_t>) {
      Access<double> at = to_access<double>(access);
      bindings_.back().apply = [at, to_engine](const json& v, S& s) {
        if (!v.is_null()) at(s) = to_engine ? to_engine(v.get<double>()) : v.get<double>();
      };
      bindings_.back().engine_default = [at, from_engine](const S& s) {
        S copy = s;
        return json(from_engine ? from_engine(at(copy)) : at(copy));
      };
    }
    return d;
  }

  template <class A = std::nullptr_t>
  ParamDecl& integer(std::string key, std::int64_t min, std::int64_t max, std::optional<std::int64_t> def, std::string unit,
                     std::string description, A access = nullptr) {
    ParamDecl& d = add(std::move(key), ParamType::Integer, def ? std::optional<json>(json(*def)) : std::nullopt, std::move(unit),
                       std::move(description));
    d.int_min = min;
    d.int_max = max;
    if constexpr (!std::is_same_v<A, std::nullptr_t>) {
      Access<int> at = to_access<int>(access);
      bindings_.back().apply = [at](const json& v, S& s) { at(s) = v.get<int>(); };
      bindings_.back().engine_default = [at](const S& s) {
        S copy = s;
        return json(at(copy));
      };
    }
    return d;
  }

  template <class A = std::nullptr_t>
  ParamDecl& boolean(std::string key, bool def, std::string description, A access = nullptr) {
    ParamDecl& d = add(std::move(key), ParamType::Boolean, json(def), "", std::move(description));
    if constexpr (!std::is_same_v<A, std::nullptr_t>) {
      Access<bool> at = to_access<bool>(access);
      bindings_.back().apply = [at](const json& v, S& s) { at(s) = v.get<bool>(); };
      bindings_.back().engine_default = [at](const S& s) {
        S copy = s;
        return json(at(copy));
      };
    }
    return d;
  }

  // A string parameter whose values map to engine values of type T (an enum, or e.g. an axis).
  template <class T, class A>
  ParamDecl& choice(std::string key, std::vector<std::pair<std::string, T>> values, std::string def, std::string description, A access) {
    ParamDecl& d = choice(std::move(key), names_of(values), std::move(def), std::move(description));
    Access<T> at = to_access<T>(access);
    bindings_.back().apply = [at, values](const json& v, S& s) {
      for (const auto& [name, value] : values)
        if (name == v.get<std::string>()) at(s) = value;
    };
    bindings_.back().engine_default = [at, values](const S& s) {
      S copy = s;
      for (const auto& [name, value] : values)
        if (value == at(copy)) return json(name);
      return json("(no name for the engine's default)");
    };
    return d;
  }
  // A string parameter the kind reads itself.
  ParamDecl& choice(std::string key, std::vector<std::string> values, std::string def, std::string description) {
    ParamDecl& d = add(std::move(key), ParamType::Choice, json(std::move(def)), "", std::move(description));
    d.choices = std::move(values);
    return d;
  }

  ParamDecl& number_array(std::string key, const Range& items, std::size_t min_items, std::size_t max_items, std::optional<json> def,
                          std::string unit, std::string description) {
    ParamDecl& d = add(std::move(key), ParamType::NumberArray, std::move(def), std::move(unit), std::move(description));
    d.range = items;
    d.min_items = min_items;
    d.max_items = max_items;
    return d;
  }

  // A nullable object parameter (default null) whose fields fill an optional<Sub> member of S.
  template <class Sub, class A>
  ParamDecl& object(std::string key, const ParamTable<Sub>& fields, std::string description, A access) {
    ParamDecl& d = add(std::move(key), ParamType::Object, json(nullptr), "", std::move(description));
    d.fields = fields.decls();
    d.nullable = true;
    Access<std::optional<Sub>> at = to_access<std::optional<Sub>>(access);
    bindings_.back().apply = [at, fields](const json& v, S& s) {
      if (v.is_null()) return at(s).reset();
      at(s) = fields.spec(v);
    };
    bindings_.back().engine_default = [at](const S& s) {
      S copy = s;
      return at(copy) ? json("(an engine default is set)") : json(nullptr);
    };
    bindings_.back().field_defaults = [fields] { return fields.engine_defaults(); };
    return d;
  }

  // Every parameter of `other`, bound to the member of S that holds an Other (e.g. the maneuver's plan).
  template <class Other, class A>
  void include(const ParamTable<Other>& other, A access) {
    Access<Other> at = to_access<Other>(access);
    for (std::size_t i = 0; i < other.decls_.size(); ++i) {
      decls_.push_back(other.decls_[i]);
      Binding b;
      const auto& ob = other.bindings_[i];
      if (ob.apply) b.apply = [at, f = ob.apply](const json& v, S& s) { f(v, at(s)); };
      if (ob.engine_default) b.engine_default = [at, f = ob.engine_default](const S& s) {
        S copy = s;
        return f(at(copy));
      };
      b.field_defaults = ob.field_defaults;
      bindings_.push_back(std::move(b));
    }
  }

 private:
  template <class>
  friend class ParamTable;

  struct Binding {
    std::function<void(const json&, S&)> apply;
    std::function<json(const S&)> engine_default;
    std::function<json()> field_defaults;  // Object: its fields' engine defaults
  };

  template <class T, class A>
  static Access<T> to_access(A access) {
    if constexpr (std::is_member_object_pointer_v<A>)
      return [access](S& s) -> T& { return s.*access; };
    else
      return access;
  }

  template <class T>
  static std::vector<std::string> names_of(const std::vector<std::pair<std::string, T>>& values) {
    std::vector<std::string> names;
    for (const auto& v : values) names.push_back(v.first);
    return names;
  }

  ParamDecl& add(std::string key, ParamType type, std::optional<json> def, std::string unit, std::string description) {
    ParamDecl d;
    d.key = std::move(key);
    d.type = type;
    d.default_value = std::move(def);
    d.unit = std::move(unit);
    d.description = std::move(description);
    decls_.push_back(std::move(d));
    bindings_.emplace_back();
    return decls_.back();
  }

  std::vector<ParamDecl> decls_;
  std::vector<Binding> bindings_;
};

// Kinds whose parameters the engine takes as function arguments rather than one spec struct.
struct NoEngineSpec {};

}  // namespace scole::api
