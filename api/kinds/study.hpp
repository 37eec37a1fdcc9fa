#pragma once
// The "study" kind: a parameter sweep (grid) or a Monte Carlo dispersion of any other job spec.
//   {"kind":"study","params":{"base":<job spec>,
//     "grid":{"params.joint_z":[0.3, 0.5, ...], ...}            (cartesian product), or
//     "monte_carlo":{"samples":N,"seed":S,"dispersions":{"model.overrides.gravity":
//         {"dist":"normal","rel_sigma":0.05} | {"dist":"normal","sigma":s[,"mean":m]} |
//         {"dist":"uniform","rel_half_width":0.1} | {"dist":"uniform","min":a,"max":b}}},
//     "outputs":["stable_ranges_deg[0][1]", "summary.final_energy", "modal_effort[-1]"]}}
// Each case is a job of its own (run through the caller's api::ChildRunner); the result is one
// row per case (varied inputs, collected outputs), statistics per output and the failures.
// Monte Carlo samples come from std::mt19937_64 (its sequence is fixed by the C++ standard)
// through this file's own uniform and Box-Muller transforms, so a seed gives the same cases
// bit for bit wherever libm's log/sqrt/cos agree (std::normal_distribution's output is
// implementation-defined).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

namespace scole::api {

inline constexpr std::size_t kMaxStudyCases = 10000;   // grid product or Monte Carlo samples
inline constexpr std::size_t kMaxStudyOutputs = 32;
inline constexpr std::size_t kMaxStudyVaried = 16;      // grid axes or dispersions

// One step of a path: a key or an array index (negative counts from the end: [-1] = last).
struct PathStep {
  bool is_index = false;
  std::string key;
  long long index = 0;
};
// "a.b[0][1]", "summary.final_energy", "modal_effort[-1]"; throws std::invalid_argument.
std::vector<PathStep> parse_value_path(const std::string& path);
// The value at the path, or nullptr when it does not exist.
const nlohmann::json* find_at_path(const nlohmann::json& value, const std::vector<PathStep>& path);

// The study's random numbers.
class StudyRandom {
 public:
  explicit StudyRandom(std::uint64_t seed) : gen_(seed) {}
  double uniform();   // [0, 1): the top 53 bits of one draw
  double normal();    // Box-Muller (both values used in turn)
 private:
  std::mt19937_64 gen_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

// Statistics of the numbers among `values` (count, mean, std (n-1), min, max, p5..p95 by
// linear interpolation between order statistics).
nlohmann::json study_statistics(const std::vector<double>& values);

}  // namespace scole::api
