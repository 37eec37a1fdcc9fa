#include "api/cost.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <thread>

#include "api/errors.hpp"
#include "engine/fem/mesh.hpp"

namespace scole::api {

namespace {

// Calibration: `scole run` in Release on the 2-core CI machine, CPU seconds (user + sys) and peak
// RSS from /usr/bin/time (issue 12 item 15). n = DOF, v = 2k + 20 Lanczos vectors for k modes.
//   modes, custom chain 4001 nodes, k = 20 / 200:  0.5 / 12.1 s, 69 / 417 MB, 10.6 / 102 MB result
//   modes, dense, 1560 DOF:                         3.8 s, 118 MB
//   stability, default / max mesh, per angle:        4.4 / 130 ms; max mesh in flight 68 MB per angle
//   joint-placement, default / max mesh, per angle and sweep (39 sweeps bound): 0.55 / 46 ms
//   maneuver, 40 modes, 10001 samples:               5.6 s, 11.7 MB result
constexpr double kEigenSPerDofVector2 = 2.1e-9;    // shift-invert Lanczos: s per n v^2
constexpr double kDenseSPerDof3 = 1.0e-9;          // dense generalized eigensolver: s per n^3
constexpr double kAngleSPerDof125 = 2.5e-6;        // one stability angle with bending: s per n^1.25
constexpr double kAngleNoBendSPerDof16 = 3.85e-8;  // one joint-placement angle: s per n^1.6
constexpr double kStaticSPerDof125 = 0.8e-6;       // one static solve (Newton, sparse LDLT): s per n^1.25
constexpr double kManeuverSPerSampleMode2 = 3.0e-7;  // CVODE between two outputs: s per (k + 3)^2
constexpr double kSPerResultMb = 0.03;             // building and writing the result JSON
constexpr double kBytesPerDofVector = 3 * 8;       // Lanczos basis and vectors: bytes per n v
constexpr double kSparseBytesPerDof = 500;         // sparse K, M and factors: bytes per n
constexpr double kDenseBytesPerDof2 = 5 * 8;       // dense K, M, vectors, workspace: bytes per n^2
constexpr double kAngleBytesPerDof15 = 147;        // one angle in flight: bytes per n^1.5
constexpr double kPlacementMemoryFactor = 1.7;     // joint placement keeps two systems per angle
constexpr double kResultDomFactor = 1.5;           // the result as a json value, per byte of its text
constexpr double kBaseMemoryMb = 30;               // the process without the job
constexpr double kResultBytesPerNodeMode = 130;    // shape (6 numbers) + shuttle motion, JSON text
constexpr double kResultBytesPerNode = 400;        // geometry, static deflection
constexpr double kResultBytesPerAngle = 200;       // one stability angle
constexpr double kResultBytesPerNumber = 20;       // one number of a maneuver history
constexpr double kMb = 1024.0 * 1024.0;

// Angles the sweep runs at once (the engine's choice: twice the hardware threads).
int angles_in_flight(int angles) {
  return std::min(angles, 2 * static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
}

std::string fmt(double x) {
  char b[32];
  std::snprintf(b, sizeof b, x < 10 ? "%.2g" : "%.0f", x);
  return b;
}

bool dense_method(const ModelSpec& m, int n, int count) {
  return m.eigen_method == EigenMethod::Dense || (m.eigen_method == EigenMethod::Auto && n <= 3 * count + 40);
}

// Time and memory of one eigensolution of `count` modes.
void add_eigen(CostEstimate& e, const ModelSpec& m, int n, int count) {
  if (dense_method(m, n, count)) {
    e.cpu_s += kDenseSPerDof3 * std::pow(n, 3);
    e.memory_mb = std::max(e.memory_mb, kBaseMemoryMb + kDenseBytesPerDof2 * double(n) * n / kMb);
  } else {
    const double vectors = 2.0 * count + 20;
    e.cpu_s += kEigenSPerDofVector2 * n * vectors * vectors;
    e.memory_mb = std::max(e.memory_mb, kBaseMemoryMb + (kSparseBytesPerDof * n + kBytesPerDofVector * n * vectors) / kMb);
  }
}

// The result's own cost: writing it, and holding it as a json value next to the computation's memory.
void add_result(CostEstimate& e) {
  e.cpu_s += kSPerResultMb * e.result_mb;
  e.memory_mb += kResultDomFactor * e.result_mb;
}

std::string mesh_advice(const ModelSpec& m) {
  return m.is_lab ? "fewer elements in model.overrides (mast_elements, antenna_elements_per_tube, cable_elements)"
                  : "fewer elements in model.members";
}

}  // namespace

ModelSize model_size(const ModelSpec& model) {
  const Structure s = model.is_lab ? build_lab_structure(model.lab) : model.custom;
  long nodes = static_cast<long>(s.nodes.size());
  // An automatic count (engine/analysis/element_count.hpp) is estimated at its starting mesh.
  for (const Member& mem : s.members) nodes += std::max(0, (mem.elements == kAutoElements ? kStartElements : mem.elements) - 1);
  return {static_cast<int>(nodes), static_cast<int>(6 * nodes)};
}

void enforce_budget(const CostEstimate& e) {
  const struct {
    const char* what;
    double estimate, limit;
    const char* unit;
  } figures[] = {{"CPU time", e.cpu_s, kCostBudget.cpu_s, " s"},
                 {"memory", e.memory_mb, kCostBudget.memory_mb, " MB"},
                 {"result size", e.result_mb, kCostBudget.result_mb, " MB"}};
  for (const auto& f : figures)
    if (f.estimate > f.limit)
      throw ApiError(400, "over_budget",
                     std::string("estimated ") + f.what + " " + fmt(f.estimate) + f.unit + " exceeds the limit of " +
                         fmt(f.limit) + f.unit + " per job: use " + e.advice,
                     e.field);
}

CostEstimate modes_cost(const ModelSpec& model, int count, bool shapes) {
  const ModelSize sz = model_size(model);
  CostEstimate e;
  e.cpu_s = kStaticSPerDof125 * std::pow(sz.dof, 1.25);
  add_eigen(e, model, sz.dof, count);
  e.result_mb = (sz.nodes * kResultBytesPerNode + (shapes ? count * sz.nodes * kResultBytesPerNodeMode : 0)) / kMb;
  add_result(e);
  const bool many_modes = shapes && count * sz.nodes * kResultBytesPerNodeMode > kCostBudget.result_mb * kMb;
  e.field = many_modes ? "params.count" : "model";
  e.advice = many_modes ? "a smaller params.count, include_shapes = false, or " + mesh_advice(model) : mesh_advice(model);
  if (model.eigen_method == EigenMethod::Dense) e.advice += ", or model.overrides.eigen_solver \"auto\"";
  return e;
}

CostEstimate stability_cost(const ModelSpec& model, int angles, bool bending) {
  const ModelSize sz = model_size(model);
  CostEstimate e;
  const double per_angle = bending ? kAngleSPerDof125 * std::pow(sz.dof, 1.25) : 2 * kStaticSPerDof125 * std::pow(sz.dof, 1.25);
  e.cpu_s = angles * per_angle;
  e.memory_mb = kBaseMemoryMb + angles_in_flight(angles) * kAngleBytesPerDof15 * std::pow(sz.dof, 1.5) / kMb;
  e.result_mb = angles * kResultBytesPerAngle / kMb;
  add_result(e);
  // Blame what is further above its default: the angles (181) or the mesh.
  static const int default_dof = model_size(parse_model(nullptr)).dof;
  const double mesh_ratio = sz.dof / double(default_dof);
  e.field = angles / 181.0 >= mesh_ratio ? "params.step_deg" : "model.overrides";
  e.advice = "a larger params.step_deg or a narrower roll range (" + std::to_string(angles) + " angles), or " + mesh_advice(model);
  return e;
}

CostEstimate placement_cost(const ModelSpec& model, int angles_per_sweep) {
  const ModelSize sz = model_size(model);
  CostEstimate e;
  // With a range: at most 9 growth steps and 30 bisection steps, each a 1-deg sweep without bending.
  const int sweeps = angles_per_sweep > 0 ? 39 : 0;
  e.cpu_s = 2 * kStaticSPerDof125 * std::pow(sz.dof, 1.25) + sweeps * angles_per_sweep * kAngleNoBendSPerDof16 * std::pow(sz.dof, 1.6);
  e.memory_mb = kBaseMemoryMb + (angles_per_sweep > 0 ? kPlacementMemoryFactor * angles_in_flight(angles_per_sweep) : 1) *
                                    kAngleBytesPerDof15 * std::pow(sz.dof, 1.5) / kMb;
  e.result_mb = 0.001;
  e.field = "params.stable_to_deg";
  e.advice = "a narrower stable_from_deg..stable_to_deg range, or " + mesh_advice(model);
  return e;
}

CostEstimate state_space_cost(const ModelSpec& model, int modes, int inputs, int outputs, bool actuator_dynamics) {
  const ModelSize sz = model_size(model);
  CostEstimate e;
  e.cpu_s = kStaticSPerDof125 * std::pow(sz.dof, 1.25);
  add_eigen(e, model, sz.dof, modes);
  // The modal result keeps every mode's shape (6 doubles per node); A, B, C, D are dense.
  const double n = 2.0 * modes + (actuator_dynamics ? inputs : 0);
  e.memory_mb += modes * sz.nodes * 6 * 8.0 / kMb;
  e.result_mb = ((n + outputs) * (n + inputs) * kResultBytesPerNumber + modes * 200.0) / kMb;
  add_result(e);
  e.field = "params.modes";
  e.advice = "fewer params.modes, or " + mesh_advice(model);
  return e;
}

CostEstimate maneuver_cost(const ModelSpec& model, double angle_deg, int modes, int samples, int snapshots, int schedule_levels) {
  const ModelSize sz = model_size(model);
  CostEstimate e;
  // The premaneuver modes, then the modal stiffness every 0.5 deg over the maneuver angle.
  const double table = std::ceil(std::abs(angle_deg) / 0.5) + 2;
  e.cpu_s = table * kStaticSPerDof125 * std::pow(sz.dof, 1.25);
  add_eigen(e, model, sz.dof, modes);
  e.cpu_s += samples * kManeuverSPerSampleMode2 * (modes + 3.0) * (modes + 3.0) * (1 + schedule_levels / 100.0);
  e.memory_mb = std::max(e.memory_mb, kBaseMemoryMb + table * 8.0 * modes * modes / kMb + kSparseBytesPerDof * sz.dof / kMb);
  e.result_mb = (samples * (modes + 20.0) * kResultBytesPerNumber + (snapshots + 2) * sz.nodes * 6 * kResultBytesPerNumber +
                 sz.nodes * kResultBytesPerNode) / kMb;
  add_result(e);
  e.field = "params.output_dt_s";
  e.advice = "a larger params.output_dt_s, a shorter params.duration_s, fewer params.modes or snapshots, or " + mesh_advice(model);
  return e;
}

}  // namespace scole::api
