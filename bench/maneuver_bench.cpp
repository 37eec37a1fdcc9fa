// The maneuver: building the quasimodal model (premaneuver modes + gravity-stiffness table over
// 20 deg), one 8-s simulation with shape and natural control (CVODE Adams), and the whole job.
#include <benchmark/benchmark.h>

#include <stdexcept>

#include "api/job_kind.hpp"
#include "api/presets.hpp"
#include "engine/analysis/lab_cases.hpp"
#include "engine/sim/maneuver_simulation.hpp"

using namespace scole;

namespace {
QuasimodalSetup roll_setup(const LabCaseModel& m) {
  QuasimodalSetup qs;
  qs.modal = m.modal;
  qs.modal.eigen.count = 12;
  qs.theta_to = 20 * kPi / 180;
  return qs;
}
}  // namespace

static void QuasimodalModelBuild(benchmark::State& state) {
  const LabCaseModel m = build_lab_case(LabCase::MasslessCable, lab_defaults(), SystemOptions{});
  const FloatingSystem fs(m.structure, m.options);
  for (auto _ : state) benchmark::DoNotOptimize(QuasimodalModel(fs, roll_setup(m)));
}
BENCHMARK(QuasimodalModelBuild)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

static void ManeuverShapeAndNatural8s(benchmark::State& state) {
  const LabCaseModel m = build_lab_case(LabCase::MasslessCable, lab_defaults(), SystemOptions{});
  const FloatingSystem fs(m.structure, m.options);
  const QuasimodalModel qm(fs, roll_setup(m));
  ManeuverSimulationSpec s;
  s.plan.angle_rad = 20 * kPi / 180;
  s.shape_control = true;
  s.feedback.law = FeedbackLaw::Natural;
  for (auto _ : state) benchmark::DoNotOptimize(simulate_maneuver(qm, s));
}
BENCHMARK(ManeuverShapeAndNatural8s)->Unit(benchmark::kMillisecond);

// The whole maneuver job in-process, as a worker runs it: api::run_spec of a normalized spec
// (model build, integration and the result document). CPU time of the whole process: the
// gravity-stiffness table is built on worker threads. The preset scenario
// maneuver/fig15-shape-and-natural (8 s, shape + natural control, 12 modes) and the same with a
// 60-s horizon and 40 modes (issue 11 item 4's two cases).
namespace {
scole::api::json fig15_spec() {
  const scole::api::json doc = scole::api::presets_document();
  for (const auto& s : doc["scenarios"])
    if (s["name"] == "maneuver/fig15-shape-and-natural") return s["spec"];
  throw std::runtime_error("no scenario maneuver/fig15-shape-and-natural");
}
void run_job(benchmark::State& state, const scole::api::json& spec) {
  const scole::api::json normalized = scole::api::normalize_spec(spec);
  for (auto _ : state) benchmark::DoNotOptimize(scole::api::run_spec(normalized));
}
}  // namespace

static void ManeuverJobFig15(benchmark::State& state) { run_job(state, fig15_spec()); }
BENCHMARK(ManeuverJobFig15)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

static void ManeuverJobFig15Horizon60s40Modes(benchmark::State& state) {
  scole::api::json spec = fig15_spec();
  spec["params"]["duration_s"] = 60.0;
  spec["params"]["modes"] = 40;
  run_job(state, spec);
}
BENCHMARK(ManeuverJobFig15Horizon60s40Modes)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
