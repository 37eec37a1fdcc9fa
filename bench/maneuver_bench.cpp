// The maneuver: building the quasimodal model (premaneuver modes + gravity-stiffness table over
// 20 deg) and one 8-s simulation with shape and natural control (CVODE Adams).
#include <benchmark/benchmark.h>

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
BENCHMARK(QuasimodalModelBuild)->Unit(benchmark::kMillisecond);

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
