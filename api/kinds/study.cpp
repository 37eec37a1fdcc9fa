// Job kind "study": parameter sweeps and Monte Carlo dispersions of other job specs
// (api/kinds/study.hpp). normalize validates the base spec, every varied path and every grid
// value (one normalization per value, not per case); run builds case i's spec on demand and
// hands the cases to the caller's ChildRunner (the server stores each as a job).
#include "api/kinds/study.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <stdexcept>

#include "api/errors.hpp"
#include "api/job_failure.hpp"
#include "api/job_kind.hpp"
#include "api/validate.hpp"
#include "engine/common/progress.hpp"

namespace scole::api {

std::vector<PathStep> parse_value_path(const std::string& path) {
  std::vector<PathStep> steps;
  std::size_t i = 0;
  const std::size_t n = path.size();
  if (n == 0) throw std::invalid_argument("empty path");
  if (n > 200) throw std::invalid_argument("longer than 200 characters");
  auto is_key_char = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-'; };
  bool expect_key = true;
  while (i < n) {
    if (path[i] == '[') {
      if (steps.empty()) throw std::invalid_argument("must start with a key");
      std::size_t j = i + 1;
      bool neg = j < n && path[j] == '-';
      if (neg) ++j;
      const std::size_t digits = j;
      while (j < n && std::isdigit(static_cast<unsigned char>(path[j]))) ++j;
      if (j == digits || j >= n || path[j] != ']' || j - digits > 9)
        throw std::invalid_argument("an index is [n] or [-n] with digits");
      PathStep s;
      s.is_index = true;
      s.index = std::stoll(path.substr(digits, j - digits)) * (neg ? -1 : 1);
      steps.push_back(s);
      i = j + 1;
      expect_key = false;
      continue;
    }
    if (!expect_key) {
      if (path[i] != '.') throw std::invalid_argument("expected '.' or '[' at character " + std::to_string(i + 1));
      ++i;
    }
    std::size_t j = i;
    while (j < n && is_key_char(path[j])) ++j;
    if (j == i) throw std::invalid_argument("expected a key (letters, digits, _ or -) at character " + std::to_string(i + 1));
    PathStep s;
    s.key = path.substr(i, j - i);
    steps.push_back(s);
    i = j;
    expect_key = false;
  }
  return steps;
}

const json* find_at_path(const json& value, const std::vector<PathStep>& path) {
  const json* v = &value;
  for (const auto& s : path) {
    if (s.is_index) {
      if (!v->is_array()) return nullptr;
      const long long size = static_cast<long long>(v->size());
      const long long k = s.index < 0 ? size + s.index : s.index;
      if (k < 0 || k >= size) return nullptr;
      v = &(*v)[static_cast<std::size_t>(k)];
    } else {
      if (!v->is_object()) return nullptr;
      auto it = v->find(s.key);
      if (it == v->end()) return nullptr;
      v = &*it;
    }
  }
  return v;
}

double StudyRandom::uniform() { return static_cast<double>(gen_() >> 11) * 0x1.0p-53; }

double StudyRandom::normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  double u1 = 0.0;
  do u1 = uniform();
  while (u1 <= 0.0);
  const double u2 = uniform();
  const double r = std::sqrt(-2.0 * std::log(u1));
  const double a = 6.283185307179586 * u2;
  spare_ = r * std::sin(a);
  has_spare_ = true;
  return r * std::cos(a);
}

json study_statistics(const std::vector<double>& values) {
  std::vector<double> v;
  for (double x : values)
    if (std::isfinite(x)) v.push_back(x);
  json out = {{"count", v.size()}};
  if (v.empty()) return out;
  std::sort(v.begin(), v.end());
  double sum = 0.0;
  for (double x : v) sum += x;
  const double mean = sum / static_cast<double>(v.size());
  double ss = 0.0;
  for (double x : v) ss += (x - mean) * (x - mean);
  out["mean"] = mean;
  out["std"] = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
  out["min"] = v.front();
  out["max"] = v.back();
  auto pct = [&](double p) {
    const double h = (static_cast<double>(v.size()) - 1.0) * p;
    const std::size_t lo = static_cast<std::size_t>(std::floor(h));
    const std::size_t hi = std::min(lo + 1, v.size() - 1);
    return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
  };
  out["percentiles"] = {{"p5", pct(0.05)}, {"p25", pct(0.25)}, {"p50", pct(0.5)}, {"p75", pct(0.75)}, {"p95", pct(0.95)}};
  return out;
}

namespace {

constexpr Range kRelSigma{0.0, 10.0, 0, false, "relative standard deviation (0.05 = 5 %)"};
constexpr Range kRelHalfWidth{0.0, 10.0, 0, false, "relative half width (0.1 = +-10 %)"};

// Sets `value` at a path of a job spec ("params.x", "model.overrides.y", "params.a[2]"),
// creating missing object keys (the kind then refuses an unknown one, naming it).
void set_at_path(json& spec, const std::vector<PathStep>& path, const json& value) {
  json* v = &spec;
  for (std::size_t k = 0; k < path.size(); ++k) {
    const PathStep& s = path[k];
    if (s.is_index) {
      if (!v->is_array()) throw std::invalid_argument("not an array there in the base spec");
      const long long size = static_cast<long long>(v->size());
      const long long i = s.index < 0 ? size + s.index : s.index;
      if (i < 0 || i >= size) throw std::invalid_argument("no element " + std::to_string(s.index) + " in the base spec");
      v = &(*v)[static_cast<std::size_t>(i)];
    } else {
      if (v->is_null()) *v = json::object();
      if (!v->is_object()) throw std::invalid_argument("not an object there in the base spec");
      v = &(*v)[s.key];
    }
  }
  *v = value;
}

struct Varied {
  std::string path;
  std::vector<PathStep> steps;
};

std::vector<PathStep> varied_steps(const std::string& path, const std::string& field) {
  std::vector<PathStep> steps;
  try {
    steps = parse_value_path(path);
  } catch (const std::invalid_argument& e) {
    throw invalid_field(field, std::string("not a path: ") + e.what());
  }
  if (steps.size() < 2 || steps[0].is_index || (steps[0].key != "params" && steps[0].key != "model"))
    throw invalid_field(field, "a varied path starts with params. or model. (e.g. params.joint_z, model.overrides.gravity)");
  return steps;
}

// The base spec with the given values set, normalized; errors renamed to `field`.
json normalized_with(const json& base, const std::vector<std::pair<const Varied*, json>>& values, const std::string& field) {
  json spec = base;
  try {
    for (const auto& [v, x] : values) set_at_path(spec, v->steps, x);
  } catch (const std::invalid_argument& e) {
    throw invalid_field(field, e.what());
  }
  try {
    return normalize_spec(spec);
  } catch (const ApiError& e) {
    throw invalid_field(field, std::string("in the base spec with this value: ") + e.what());
  }
}

struct Study {
  bool monte_carlo = false;
  json base;                    // normalized
  std::vector<Varied> varied;   // grid axes or dispersions, in path order
  std::vector<json> axes;       // grid: each axis's values
  json resolved = json::object();  // Monte Carlo: per path {dist, mean, sigma} or {dist, min, max}
  std::uint64_t seed = 1;
  std::size_t cases = 0;
  std::vector<std::string> outputs;
  json normalized_params;
};

// {"kind":"study"} alone: a three-case self-test sweep (the kind's example in /api/presets).
const json& default_study_params() {
  static const json p = {{"base", {{"kind", "selftest"}, {"params", {{"step_ms", 0}}}}},
                         {"grid", {{"params.steps", {1, 2, 3}}}},
                         {"outputs", {"steps"}}};
  return p;
}

Study parse_study(const json& spec) {
  if (spec.contains("model")) throw invalid_field("model", "a study has no model of its own: give it in params.base.model");
  reject_unknown_keys(spec, "", {"kind", "params"});
  const json& given = require_object(params_of(spec), "params");
  const json& p = given.empty() ? default_study_params() : given;
  reject_unknown_keys(p, "params", {"base", "grid", "monte_carlo", "outputs"});
  Study st;
  if (!p.contains("base")) throw invalid_field("params.base", "missing: the job spec {kind, model, params} the study varies");
  const json& raw_base = require_object(p.at("base"), "params.base");
  if (raw_base.contains("kind") && raw_base.at("kind") == "study") throw invalid_field("params.base.kind", "a study cannot vary a study (no nested studies)");
  try {
    st.base = normalize_spec(raw_base);
  } catch (const ApiError& e) {
    throw ApiError(e.http_status, e.code, "params.base: " + std::string(e.what()), e.field.empty() ? "params.base" : "params.base." + e.field);
  }
  // outputs
  if (!p.contains("outputs") || !p.at("outputs").is_array() || p.at("outputs").empty())
    throw invalid_field("params.outputs", "missing: a non-empty list of result paths to collect (e.g. [\"final_time_s\"])");
  if (p.at("outputs").size() > kMaxStudyOutputs) throw invalid_field("params.outputs", "at most " + std::to_string(kMaxStudyOutputs) + " outputs");
  for (std::size_t i = 0; i < p.at("outputs").size(); ++i) {
    const json& o = p.at("outputs")[i];
    const std::string f = "params.outputs[" + std::to_string(i) + "]";
    if (!o.is_string()) throw invalid_field(f, "must be a path string");
    try {
      parse_value_path(o.get<std::string>());
    } catch (const std::invalid_argument& e) {
      throw invalid_field(f, std::string("not a path: ") + e.what());
    }
    st.outputs.push_back(o.get<std::string>());
  }
  const bool has_grid = p.contains("grid"), has_mc = p.contains("monte_carlo");
  if (has_grid == has_mc) throw invalid_field(has_grid ? "params.monte_carlo" : "params.grid", has_grid ? "give grid or monte_carlo, not both" : "missing: give grid or monte_carlo");
  json np = {{"base", st.base}, {"outputs", st.outputs}};
  if (has_grid) {
    const json& g = require_object(p.at("grid"), "params.grid");
    if (g.empty()) throw invalid_field("params.grid", "needs at least one path with its values");
    if (g.size() > kMaxStudyVaried) throw invalid_field("params.grid", "at most " + std::to_string(kMaxStudyVaried) + " paths");
    st.cases = 1;
    for (auto it = g.begin(); it != g.end(); ++it) {
      const std::string f = "params.grid." + it.key();
      st.varied.push_back({it.key(), varied_steps(it.key(), f)});
      if (!it.value().is_array() || it.value().empty()) throw invalid_field(f, "must be a non-empty list of values");
      if (it.value().size() > kMaxStudyCases || st.cases * it.value().size() > kMaxStudyCases)
        throw invalid_field(f, "too many cases: the grid's product is at most " + std::to_string(kMaxStudyCases));
      st.cases *= it.value().size();
      st.axes.push_back(it.value());
    }
    // Each value once against the base (the sum of the axes' lengths, not their product).
    for (std::size_t a = 0; a < st.varied.size(); ++a)
      for (std::size_t k = 0; k < st.axes[a].size(); ++k) {
        const json& x = st.axes[a][k];
        const std::string f = "params.grid." + st.varied[a].path + "[" + std::to_string(k) + "]";
        if (!x.is_primitive() || x.is_null()) throw invalid_field(f, "must be a number, string or boolean");
        normalized_with(st.base, {{&st.varied[a], x}}, f);
      }
    np["grid"] = g;
  } else {
    st.monte_carlo = true;
    const json& m = require_object(p.at("monte_carlo"), "params.monte_carlo");
    reject_unknown_keys(m, "params.monte_carlo", {"samples", "seed", "dispersions"});
    st.cases = static_cast<std::size_t>(get_int(m, "samples", "params.monte_carlo", 100, 1, static_cast<int>(kMaxStudyCases)));
    if (m.contains("seed")) {
      const json& s = m.at("seed");
      if (!s.is_number_integer() || (s.is_number_integer() && !s.is_number_unsigned() && s.get<long long>() < 0))
        throw invalid_field("params.monte_carlo.seed", "must be an integer from 0 to 2^64-1");
      st.seed = s.get<std::uint64_t>();
    }
    if (!m.contains("dispersions")) throw invalid_field("params.monte_carlo.dispersions", "missing: {path: {dist, ...}}");
    const json& d = require_object(m.at("dispersions"), "params.monte_carlo.dispersions");
    if (d.empty()) throw invalid_field("params.monte_carlo.dispersions", "needs at least one path");
    if (d.size() > kMaxStudyVaried) throw invalid_field("params.monte_carlo.dispersions", "at most " + std::to_string(kMaxStudyVaried) + " paths");
    json nd = json::object();
    for (auto it = d.begin(); it != d.end(); ++it) {
      const std::string f = "params.monte_carlo.dispersions." + it.key();
      Varied v{it.key(), varied_steps(it.key(), f)};
      const json& ds = require_object(it.value(), f);
      const std::string dist = get_choice(ds, "dist", f, "normal", {"normal", "uniform"});
      const json* nominal_p = find_at_path(st.base, v.steps);
      const bool has_nominal = nominal_p && nominal_p->is_number();
      const double nominal = has_nominal ? nominal_p->get<double>() : 0.0;
      auto need_nominal = [&](const char* key) {
        if (!has_nominal)
          throw invalid_field(f + "." + key, "relative to the base spec's value, but the base spec has no number at " + it.key() +
                                                 (dist == "normal" ? " (give sigma and mean)" : " (give min and max)"));
      };
      json n = {{"dist", dist}};   // resolved (absolute)
      json given = {{"dist", dist}};  // normalized as given (relative stays relative)
      if (dist == "normal") {
        reject_unknown_keys(ds, f, {"dist", "rel_sigma", "sigma", "mean"});
        if (ds.contains("rel_sigma") == ds.contains("sigma")) throw invalid_field(f, "give rel_sigma or sigma (one of them)");
        if (ds.contains("rel_sigma")) {
          need_nominal("rel_sigma");
          if (ds.contains("mean")) throw invalid_field(f + ".mean", "only with sigma (rel_sigma is relative to the base value)");
          const double rs = checked_number(ds.at("rel_sigma"), f + ".rel_sigma", kRelSigma);
          n["mean"] = nominal;
          n["sigma"] = std::abs(nominal) * rs;
          given["rel_sigma"] = rs;
        } else {
          const double s = checked_number(ds.at("sigma"), f + ".sigma", Range{0.0, 1e300, 0, false, "standard deviation"});
          if (!ds.contains("mean")) need_nominal("sigma");
          n["mean"] = ds.contains("mean") ? checked_number(ds.at("mean"), f + ".mean", Range{-1e300, 1e300, 0, false, ""}) : nominal;
          n["sigma"] = s;
          given["sigma"] = s;
          given["mean"] = n["mean"];
        }
      } else {
        reject_unknown_keys(ds, f, {"dist", "rel_half_width", "min", "max"});
        if (ds.contains("rel_half_width")) {
          if (ds.contains("min") || ds.contains("max")) throw invalid_field(f, "give rel_half_width or min and max");
          need_nominal("rel_half_width");
          const double h = checked_number(ds.at("rel_half_width"), f + ".rel_half_width", kRelHalfWidth);
          n["min"] = nominal - std::abs(nominal) * h;
          n["max"] = nominal + std::abs(nominal) * h;
          given["rel_half_width"] = h;
        } else {
          if (!ds.contains("min") || !ds.contains("max")) throw invalid_field(f, "give rel_half_width, or min and max");
          const Range any{-1e300, 1e300, 0, false, ""};
          n["min"] = checked_number(ds.at("min"), f + ".min", any);
          n["max"] = checked_number(ds.at("max"), f + ".max", any);
          if (n["max"].get<double>() < n["min"].get<double>()) throw invalid_field(f + ".max", "must be >= min");
          given["min"] = n["min"];
          given["max"] = n["max"];
        }
      }
      // The path must be one the base kind accepts: the base with its nominal (or mean) set.
      normalized_with(st.base, {{&v, dist == "normal" ? n["mean"] : n["min"]}}, f);
      // A continuous dispersion of a parameter that takes whole numbers only (e.g. a count)
      // would fail every case: refused here. Told by the values half a unit either side of the
      // centre (a whole number) both being refused where the centre is accepted.
      const double centre = dist == "normal" ? n["mean"].get<double>() : 0.5 * (n["min"].get<double>() + n["max"].get<double>());
      const bool spread = dist == "normal" ? n["sigma"].get<double>() > 0 : n["max"].get<double>() > n["min"].get<double>();
      if (spread && std::floor(centre) == centre && std::abs(centre) < 1e15) {
        auto accepted = [&](double x) {
          try {
            normalized_with(st.base, {{&v, x}}, f);
            return true;
          } catch (const ApiError&) {
            return false;
          }
        };
        if (accepted(centre) && !accepted(centre + 0.5) && !accepted(centre - 0.5))
          throw invalid_field(f, "takes whole numbers only: a " + dist +
                                     " dispersion gives fractional values and every case would fail; sweep it with a grid instead");
      }
      nd[it.key()] = given;
      st.resolved[it.key()] = n;
      st.varied.push_back(std::move(v));
    }
    np["monte_carlo"] = {{"samples", st.cases}, {"seed", st.seed}, {"dispersions", nd}};
  }
  st.normalized_params = np;
  return st;
}

// The varied values of every case (grid: the product, the last path fastest; Monte Carlo: the
// draws, case by case and path by path in path order).
std::vector<std::vector<json>> case_inputs(const Study& st) {
  std::vector<std::vector<json>> out(st.cases);
  if (!st.monte_carlo) {
    for (std::size_t c = 0; c < st.cases; ++c) {
      std::size_t rest = c;
      out[c].resize(st.varied.size());
      for (std::size_t a = st.varied.size(); a-- > 0;) {
        out[c][a] = st.axes[a][rest % st.axes[a].size()];
        rest /= st.axes[a].size();
      }
    }
    return out;
  }
  StudyRandom rng(st.seed);
  const json& d = st.resolved;
  for (std::size_t c = 0; c < st.cases; ++c)
    for (const auto& v : st.varied) {
      const json& n = d[v.path];
      if (n["dist"] == "normal")
        out[c].push_back(n["mean"].get<double>() + n["sigma"].get<double>() * rng.normal());
      else
        out[c].push_back(n["min"].get<double>() + (n["max"].get<double>() - n["min"].get<double>()) * rng.uniform());
    }
  return out;
}

json normalize_study(const json& spec) {
  const Study st = parse_study(spec);
  return {{"kind", "study"}, {"params", st.normalized_params}};
}

json run_study(const json& spec, const ProgressFn& progress, const ChildRunner& children) {
  const Study st = parse_study(spec);
  const auto inputs = case_inputs(st);
  std::vector<std::vector<PathStep>> out_paths;
  for (const auto& o : st.outputs) out_paths.push_back(parse_value_path(o));

  json rows = json::array();
  for (std::size_t c = 0; c < st.cases; ++c) rows.push_back(nullptr);
  std::vector<std::vector<double>> numbers(st.outputs.size());
  std::size_t succeeded = 0;
  auto spec_of = [&](std::size_t c) {
    json s = st.base;
    for (std::size_t a = 0; a < st.varied.size(); ++a) set_at_path(s, st.varied[a].steps, inputs[c][a]);
    return normalize_spec(s);
  };
  auto done = [&](std::size_t c, const ChildResult& r) {
    json in = json::object(), out = json::object();
    for (std::size_t a = 0; a < st.varied.size(); ++a) in[st.varied[a].path] = inputs[c][a];
    json row = {{"case", c}, {"inputs", in}, {"status", r.succeeded ? "succeeded" : "failed"}};
    if (!r.job_id.empty()) row["job"] = r.job_id;
    if (r.cached) row["cached"] = true;
    if (r.succeeded) {
      ++succeeded;
      json missing = json::array();
      for (std::size_t k = 0; k < st.outputs.size(); ++k) {
        const json* v = find_at_path(r.result, out_paths[k]);
        if (!v) {
          out[st.outputs[k]] = nullptr;
          missing.push_back(st.outputs[k]);
          continue;
        }
        out[st.outputs[k]] = *v;
        if (v->is_number()) numbers[k].push_back(v->get<double>());
      }
      if (!missing.empty()) row["missing_outputs"] = missing;
    } else {
      for (const auto& o : st.outputs) out[o] = nullptr;
      row["error"] = {{"code", r.code}, {"message", r.message}};
      if (!r.field.empty()) row["error"]["field"] = r.field;
    }
    row["outputs"] = out;
    rows[c] = std::move(row);
  };
  children(st.cases, spec_of, done, progress);

  json failures = json::array(), missing_outputs = json::object();
  for (const auto& row : rows) {
    if (row.is_null()) continue;
    if (row["status"] == "failed") {
      json f = {{"case", row["case"]}, {"inputs", row["inputs"]}};
      f.update(row["error"]);
      if (row.contains("job")) f["job"] = row["job"];
      failures.push_back(f);
    }
    if (row.contains("missing_outputs"))
      for (const auto& m : row["missing_outputs"]) missing_outputs[m.get<std::string>()] = missing_outputs.value(m.get<std::string>(), 0) + 1;
  }
  json stats = json::object();
  for (std::size_t k = 0; k < st.outputs.size(); ++k) stats[st.outputs[k]] = study_statistics(numbers[k]);
  json inputs_list = json::array();
  for (const auto& v : st.varied) inputs_list.push_back(v.path);
  json study = {{"mode", st.monte_carlo ? "monte_carlo" : "grid"}, {"base_kind", st.base.at("kind")}, {"cases", st.cases},
                {"inputs", inputs_list}, {"outputs", st.outputs}, {"succeeded", succeeded}, {"failed", failures.size()}};
  if (st.monte_carlo) {
    study["seed"] = st.seed;
    study["samples"] = st.cases;
    study["dispersions"] = st.resolved;
    study["prng"] = "std::mt19937_64; uniform = top 53 bits / 2^53; normal = Box-Muller (cos, then sin)";
  }
  json out = {{"study", study}, {"rows", rows}, {"statistics", stats}, {"failures", failures}};
  if (!missing_outputs.empty()) out["missing_outputs"] = missing_outputs;
  return out;
}

json study_schema() {
  json dispersion = {{"type", "object"},
                     {"properties",
                      {{"dist", {{"type", "string"}, {"enum", {"normal", "uniform"}}, {"default", "normal"}}},
                       {"rel_sigma", {{"type", "number"}, {"minimum", 0}, {"maximum", 10}, {"description", "normal: sigma relative to the base value"}}},
                       {"sigma", {{"type", "number"}, {"minimum", 0}, {"description", "normal: sigma, in the parameter's unit"}}},
                       {"mean", {{"type", "number"}, {"description", "normal with sigma: the mean (default: the base value)"}}},
                       {"rel_half_width", {{"type", "number"}, {"minimum", 0}, {"maximum", 10}, {"description", "uniform: +- this fraction of the base value"}}},
                       {"min", {{"type", "number"}}},
                       {"max", {{"type", "number"}}}}}};
  json s = {
      {"type", "object"},
      {"description", "Without params: a three-case self-test sweep. A parameter sweep (grid) or Monte Carlo dispersion of another job spec; each case is a job of its own. At most " +
                          std::to_string(kMaxStudyCases) + " cases, " + std::to_string(kMaxStudyVaried) + " varied paths, " +
                          std::to_string(kMaxStudyOutputs) + " outputs; no nested studies."},
      {"properties",
       {{"base", {{"type", "object"}, {"description", "the job spec {kind, model, params} the study varies (not a study)"}}},
        {"grid", {{"type", "object"}, {"description", "path (params.x, model.overrides.y) -> list of values; cases = the product"},
                  {"additionalProperties", {{"type", "array"}}}}},
        {"monte_carlo", {{"type", "object"},
                         {"properties",
                          {{"samples", {{"type", "integer"}, {"minimum", 1}, {"maximum", kMaxStudyCases}, {"description", "cases (without it: 100)"}}},
                           {"seed", {{"type", "integer"}, {"minimum", 0}, {"description", "std::mt19937_64 seed (without it: 1)"}}},
                           {"dispersions", {{"type", "object"}, {"additionalProperties", dispersion}}}}}}},
        {"outputs", {{"type", "array"}, {"items", {{"type", "string"}}}, {"maxItems", kMaxStudyOutputs},
                     {"description", "paths into each case's result: summary.final_energy, stable_ranges_deg[0][1], modal_effort[-1]"}}}}}};
  json joint_z = json::array();
  for (int i = 0; i <= 24; ++i) joint_z.push_back(std::round((0.4 + 0.025 * i) * 1000.0) / 1000.0);  // 0.4 to 1 ft
  s["x-scenarios"] = json::array(
      {{{"name", "stable-range-vs-joint-height"},
        {"summary", "Fig. 10 as a curve: the stable roll range (its ends, deg) vs the joint height z_B from 0.4 to 1 ft"},
        {"params", {{"base", {{"kind", "stability"}, {"params", {{"step_deg", 1.0}, {"bending", false}}}}},
                    {"grid", {{"params.joint_z", joint_z}}},
                    {"outputs", {"stable_ranges_deg[0][0]", "stable_ranges_deg[0][1]"}}}}},
       {{"name", "R-vs-energy-and-effort"},
        {"summary", "natural control: the control weight R vs the vibration energy at 8 s and the modal control effort"},
        {"params", {{"base", {{"kind", "maneuver"}, {"params", {{"control", "natural"}, {"duration_s", 8.0}}}}},
                    {"grid", {{"params.R", {0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1}}}},
                    {"outputs", {"summary.final_energy", "summary.peak_energy", "modal_effort[-1]"}}}}},
       {{"name", "imsc-robustness-stiffness"},
        {"summary", "IMSC (natural control) robustness: +-10 % uniform dispersion of the mast length (its bending stiffness "
                    "EI/L^3 and mass with it; the lab model has no direct stiffness factor), 50 samples, seed 1"},
        {"params", {{"base", {{"kind", "maneuver"}, {"params", {{"control", "natural"}, {"duration_s", 8.0}}}}},
                    {"monte_carlo", {{"samples", 50}, {"seed", 1},
                                     {"dispersions", {{"model.overrides.mast_length", {{"dist", "uniform"}, {"rel_half_width", 0.1}}}}}}},
                    {"outputs", {"summary.final_energy", "summary.peak_energy", "summary.rotation_error_deg_at_end[0]"}}}}}});
  return s;
}

}  // namespace

JobKind study_job_kind() {
  JobKind k;
  k.name = "study";
  k.summary = "parameter sweep or Monte Carlo dispersion of another job spec: one child job per case, a table with statistics";
  k.normalize = normalize_study;
  k.run_with_children = run_study;
  k.run = [](const json& spec, const ProgressFn& progress) { return run_study(spec, progress, inline_child_runner()); };
  k.params_schema = study_schema();
  k.engine_defaults = [] { return json::object(); };
  return k;
}

}  // namespace scole::api
