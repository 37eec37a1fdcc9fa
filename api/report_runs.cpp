#include "api/report_runs.hpp"

#include <cmath>
#include <map>
#include <memory>
#include <mutex>

#include "api/job_kind.hpp"
#include "api/kinds/maneuver_run.hpp"
#include "api/reference.hpp"
#include "api/report_format.hpp"
#include "engine/analysis/lab_cases.hpp"
#include "engine/common/errors.hpp"

namespace scole::api {

namespace {

std::mutex& memo_mutex() {
  static std::mutex m;
  return m;
}

}  // namespace

const json& report_run(const json& spec) {
  static std::map<std::string, std::unique_ptr<json>> memo;
  const std::string key = spec.dump();
  {
    std::lock_guard<std::mutex> lock(memo_mutex());
    if (auto it = memo.find(key); it != memo.end()) return *it->second;
  }
  auto r = std::make_unique<json>(run_spec(normalize_spec(spec)));  // outside the lock: runs take seconds
  std::lock_guard<std::mutex> lock(memo_mutex());
  return *memo.emplace(key, std::move(r)).first->second;  // a concurrent twin: the first one stays
}

const ManeuverResult& report_maneuver(const json& params) {
  static std::map<std::string, std::unique_ptr<ManeuverResult>> memo;
  const std::string key = params.dump();
  {
    std::lock_guard<std::mutex> lock(memo_mutex());
    if (auto it = memo.find(key); it != memo.end()) return *it->second;
  }
  auto r = std::make_unique<ManeuverResult>(simulate_maneuver_spec(normalize_spec({{"kind", "maneuver"}, {"params", params}})).result);
  if (!r->summary.completed()) throw NumericalError(r->summary.message);
  std::lock_guard<std::mutex> lock(memo_mutex());
  return *memo.emplace(key, std::move(r)).first->second;
}

std::vector<int> table4_pairing(const std::string& column_key, const json& modes_result) {
  const json& t4 = paper_values().at("table4_natural_frequencies_hz");
  const json& paper = t4.at(column_key);
  std::vector<int> rows;
  std::vector<ModeFamily> row_families, mode_families;
  for (size_t i = 0; i < paper.size(); ++i) {
    if (paper[i].is_null()) continue;
    rows.push_back(static_cast<int>(i));
    row_families.push_back(paper[i].get<double>() == 0.0               ? ModeFamily::Rigid
                           : t4.at("massless_cable")[i].is_null() ? ModeFamily::CableString
                                                                       : ModeFamily::Structure);
  }
  for (const auto& m : modes_result.at("modes"))
    mode_families.push_back(m["family"] == "rigid" ? ModeFamily::Rigid : m["family"] == "cable-string" ? ModeFamily::CableString : ModeFamily::Structure);
  const std::vector<int> pairs = pair_rows_by_family(row_families, mode_families);
  std::vector<int> out(paper.size(), -1);
  for (size_t i = 0; i < rows.size(); ++i) out[rows[i]] = pairs[i];
  return out;
}

double table4_tolerance(int mode) {
  if (mode <= 3) return 0.03;
  if (mode == 12 || mode == 13 || mode == 16 || mode == 17) return 0.015;
  return 0.01;
}

StableRanges fig10_stable_ranges(double z, const std::string& stiffness, bool deformed) {
  json spec = {{"kind", "stability"}, {"params", {{"joint_z", z}, {"step_deg", 1}, {"bending", false}, {"stiffness", stiffness}}}};
  if (deformed) spec["model"] = {{"preset", "lab"}, {"overrides", {{"gravity_moment", "deformed"}}}};
  StableRanges out;
  for (const auto& rg : report_run(spec)["stable_ranges_deg"]) out.ranges_deg.emplace_back(rg[0].get<double>(), rg[1].get<double>());
  // At 0 deg: how many of the plane modes are unstable (the third eigenvalue is the free yaw).
  spec["params"]["roll_from_deg"] = 0;
  spec["params"]["roll_to_deg"] = 0;
  for (const auto& l : report_run(spec)["eigenvalues"][0]) out.unstable_at_0 += l.get<double>() < 0;
  return out;
}

std::string stable_ranges_text(const StableRanges& r) {
  std::string s;
  for (const auto& [a, b] : r.ranges_deg) s += (s.empty() ? "" : ", ") + fmt("[%.0f, ", a) + fmt("%.0f]", b);
  if (s.empty()) s = "unstable everywhere";
  return s + (r.unstable_at_0 ? fmt("; %.0f unstable at 0 deg", double(r.unstable_at_0)) : "");
}

double mean_energy(const ManeuverHistory& h, double from, double to) {
  return window_mean(h.t, [&](std::size_t i) { return h.energy[i]; }, from, to);
}
double mean_hub_x(const ManeuverHistory& h, double from, double to) {
  return window_mean(h.t, [&](std::size_t i) { return h.hub_rotation(0, i); }, from, to);
}
double steady_hub_ratio(const ManeuverHistory& h) { return std::abs(mean_hub_x(h, 6.5, 7.0)) / std::abs(mean_hub_x(h, 4.5, 5.0)); }
double post_maneuver_energy_rise(const ManeuverHistory& h) {
  const double end = h.maneuver_end, mid = 0.5 * (end + 8.0);
  return mean_energy(h, mid, 8.0) / mean_energy(h, end, mid);
}

}  // namespace scole::api
