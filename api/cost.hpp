#pragma once
// What one accepted job may cost. Each kind's normalize estimates its run's CPU time, peak memory
// and result size from the spec alone (a few multiplications, no meshing beyond counting nodes)
// and refuses a spec over the budget with 400 "over_budget" naming the field that drives the cost.
//
// The model (constants calibrated on measured runs, listed in cost.cpp), n = 6 x mesh nodes (DOF):
//   stability angle (static solve, reduction, 10 bending modes)      ~ n^1.25 time, n^1.5 memory per angle in flight
//   joint-placement: up to 39 one-degree sweeps without bending       ~ sweeps x angles x n^1.6
//   shift-invert eigensolution of k modes, v = 2k + 20 vectors        ~ n v^2 time, n v memory
//   dense eigensolution (eigen_solver "dense", or a small problem)    ~ n^3 time, n^2 memory
//   mode shapes in a result                                           ~ k x nodes (130 bytes each)
//   state-space A, B, C, D: (n + outputs) x (n + inputs) numbers, n = 2k (+ inputs)
//   maneuver history                                                  ~ samples x (k + 3)^2 time, samples x (k + 20) bytes
// and the result held as a json value (1.5 x its text) adds to the memory.
#include <string>

#include "api/model_spec.hpp"

namespace scole::api {

// The budget of one job (README.md, Limits, repeats these figures).
struct CostBudget {
  double cpu_s;      // CPU seconds on one core of a 2020s x86-64 machine
  double memory_mb;  // peak resident memory of the computation
  double result_mb;  // serialized result JSON
};
inline constexpr CostBudget kCostBudget{120.0, 512.0, 32.0};

struct CostEstimate {
  double cpu_s = 0, memory_mb = 0, result_mb = 0;
  std::string field;   // the input that drives the cost, e.g. "params.step_deg"
  std::string advice;  // what to change, e.g. "a larger params.step_deg or a coarser mesh"
};

// Throws ApiError(400, "over_budget", <estimate, limit, advice>, e.field) when a figure is over.
void enforce_budget(const CostEstimate& e);

struct ModelSize {
  int nodes = 0;  // mesh nodes (structure nodes and interior nodes of the members)
  int dof = 0;    // 6 per node
};
ModelSize model_size(const ModelSpec& model);

// The spec-driven estimates of the kinds that can be expensive.
CostEstimate modes_cost(const ModelSpec& model, int count, bool shapes);
CostEstimate stability_cost(const ModelSpec& model, int angles, bool bending);
CostEstimate placement_cost(const ModelSpec& model, int angles_per_sweep);  // 0: no stable range asked
// The modal analysis of `modes` modes (shapes kept in memory), and A, B, C, D of
// n = 2 modes (+ inputs with actuator dynamics) states in the result.
CostEstimate state_space_cost(const ModelSpec& model, int modes, int inputs, int outputs, bool actuator_dynamics);
CostEstimate maneuver_cost(const ModelSpec& model, double angle_deg, int modes, int samples, int snapshots, int schedule_levels);

}  // namespace scole::api
