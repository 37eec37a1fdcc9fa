// Where the time goes in the engine: the full "actual" case (assembly, static solve,
// eigensolution, 20 modes), the eigen step alone by method, and a 181-angle stability sweep.
#include <benchmark/benchmark.h>

#include "engine/analysis/lab_cases.hpp"
#include "engine/analysis/stability.hpp"

using namespace scole;

// The whole modes computation of the actual case, from the lab's parameters to 20 described modes.
static void actual_case_20_modes(benchmark::State& state, JointPlacement placement) {
  for (auto _ : state) {
    const LabCaseModel m = build_lab_case(LabCase::Actual, lab_defaults(), SystemOptions{}, 0, placement);
    FloatingSystem fs(m.structure, m.options);
    ModalOptions o = m.modal;
    o.eigen.count = 20;
    benchmark::DoNotOptimize(modal_analysis(fs, o));
  }
}
static void ActualCase20Modes(benchmark::State& state) { actual_case_20_modes(state, JointPlacement::AboveTrueMassCenter); }
// Process CPU time (like the sweep below, whose angles run on worker threads), for the issue 11
// ratio StabilitySweep181/1 over this.
BENCHMARK(ActualCase20Modes)->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond);

// The same with the joint where the default `modes` job puts it (Table 3's coordinates,
// `joint_placement: table3`): no second system for the true mass centre. Issue 11 target 2
// compares this whole job with SciPy's eigsh on the matrices `scole export-matrices` writes
// (the default job's).
static void ActualCase20ModesTable3Joint(benchmark::State& state) { actual_case_20_modes(state, JointPlacement::Table3); }
BENCHMARK(ActualCase20ModesTable3Joint)->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond);

// Issue 11, target 3: the same case with every member's element count multiplied by the
// argument (16 = 160 mast, 64 per antenna tube, 192 cable elements, about 6,000 DOF).
// Target: 16x in at most 20x the 1x time. `dofs` is the size of the linear system.
static void RefinedActualCase20Modes(benchmark::State& state) {
  LabParams p = lab_defaults();
  const int f = static_cast<int>(state.range(0));
  p.mast_elements *= f;
  p.antenna_elements_per_tube *= f;
  p.cable_elements *= f;
  const LabCaseModel m = build_lab_case(LabCase::Actual, p, SystemOptions{}, 0, JointPlacement::AboveTrueMassCenter);
  int dofs = 0;
  for (auto _ : state) {
    FloatingSystem fs(m.structure, m.options);
    ModalOptions o = m.modal;
    o.eigen.count = 20;
    const ModalResult r = modal_analysis(fs, o);
    dofs = r.dofs;
    benchmark::DoNotOptimize(r);
  }
  state.counters["dofs"] = dofs;
}
BENCHMARK(RefinedActualCase20Modes)->Arg(1)->Arg(2)->Arg(4)->Arg(8)->Arg(16)->Unit(benchmark::kMillisecond);

static void EigenStep(benchmark::State& state) {
  const LabCaseModel m = build_lab_case(LabCase::Actual, lab_defaults(), SystemOptions{}, 0, JointPlacement::AboveTrueMassCenter);
  FloatingSystem fs(m.structure, m.options);
  const LinearSystem lin = fs.linearize(fs.solve_free());
  const SparseMatrix Ks = SparseMatrix(0.5 * (lin.K + SparseMatrix(lin.K.transpose())));
  EigenOptions o;
  o.count = 20;
  o.method = state.range(0) ? EigenMethod::Dense : EigenMethod::ShiftInvert;
  for (auto _ : state) benchmark::DoNotOptimize(lowest_modes(Ks, lin.M, o));
  state.SetLabel(state.range(0) ? "dense" : "shift-invert");
}
BENCHMARK(EigenStep)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// Issue 11, target 5: with the bending frequencies in at most 25x ActualCase20Modes. The angles
// run on worker threads, so the CPU column is the process's (all threads).
static void StabilitySweep181(benchmark::State& state) {
  LabParams p = lab_defaults();
  p.joint_z = 0.493662;
  const LabCaseModel m = build_lab_case(LabCase::Actual, p, SystemOptions{}, 0, JointPlacement::Table3);
  FloatingSystem fs(m.structure, m.options);
  StabilityOptions o;
  o.bending = state.range(0) != 0;
  for (auto _ : state) benchmark::DoNotOptimize(stability_sweep(fs, o));
  state.SetLabel(o.bending ? "with bending frequencies" : "eigenvalues only");
}
BENCHMARK(StabilitySweep181)->Arg(0)->Arg(1)->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
