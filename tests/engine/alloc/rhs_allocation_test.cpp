// The maneuver's right-hand side allocates nothing (issue 14: the plant/workspace split). This
// executable replaces malloc & co. (Eigen allocates through std::malloc, not operator new) with
// counting wrappers around glibc's, and counts the allocations of RHS calls after a warm-up.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <cstring>

#include "engine/analysis/lab_cases.hpp"
#include "engine/sim/maneuver_run.hpp"

extern "C" {
void* __libc_malloc(size_t);
void* __libc_calloc(size_t, size_t);
void* __libc_realloc(void*, size_t);
void* __libc_memalign(size_t, size_t);
void __libc_free(void*);
}

namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
void count() {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

extern "C" {
void* malloc(size_t n) {
  count();
  return __libc_malloc(n);
}
void* calloc(size_t n, size_t m) {
  count();
  return __libc_calloc(n, m);
}
void* realloc(void* p, size_t n) {
  count();
  return __libc_realloc(p, n);
}
void* memalign(size_t a, size_t n) {
  count();
  return __libc_memalign(a, n);
}
void* aligned_alloc(size_t a, size_t n) {
  count();
  return __libc_memalign(a, n);
}
int posix_memalign(void** out, size_t a, size_t n) {
  count();
  *out = __libc_memalign(a, n);
  return *out ? 0 : ENOMEM;
}
void free(void* p) { __libc_free(p); }
}

namespace scole {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

struct Lab {
  LabCaseModel lc = build_lab_case(LabCase::MasslessCable, lab_defaults(), SystemOptions{});
  FloatingSystem fs{lc.structure, lc.options};
  std::unique_ptr<QuasimodalModel> model;
  Lab() {
    QuasimodalSetup qs;
    qs.modal = lc.modal;
    qs.modal.eigen.count = 12;
    qs.theta_to = 20 * kDeg;
    model = std::make_unique<QuasimodalModel>(fs, qs);
  }
};
const Lab& lab() {
  static const Lab l;
  return l;
}

// Allocations during `calls` RHS evaluations spread over the run (during the maneuver, after
// it, across the gain schedule's levels), after one warm-up call.
long rhs_allocations(const ManeuverSimulationSpec& s, int calls = 200) {
  ManeuverRun run(*lab().model, s);
  Eigen::VectorXd y = run.initial_state(), ydot(y.size());
  for (int i = 0; i < y.size(); ++i) y(i) += 1e-3 * std::sin(i + 1.0);  // a state with everything nonzero
  run.rhs(0.0, y, ydot);
  allocations = 0;
  counting = true;
  for (int i = 0; i < calls; ++i) run.rhs(i * s.duration / calls, y, ydot);
  counting = false;
  EXPECT_TRUE(ydot.allFinite());
  return allocations.load();
}

ManeuverSimulationSpec roll20() {
  ManeuverSimulationSpec s;
  s.plan.angle_rad = 20 * kDeg;
  s.duration = 8.0;
  return s;
}

TEST(ManeuverRhs, CountingAllocatorSeesAllocations) {
  // The hook itself works: an Eigen temporary is counted.
  counting = true;
  allocations = 0;
  const Eigen::MatrixXd K = lab().model->stiffness_change(0.1, Vector3d(0.1, 0, 0), Vector3d(0.2, 0, 0));
  counting = false;
  EXPECT_GT(allocations.load(), 0);
  EXPECT_GT(K.norm(), 0.0);
}

TEST(ManeuverRhs, NoAllocationWithEveryModalContribution) {
  ManeuverSimulationSpec s = roll20();
  s.gravity_correction = true;
  s.shape_control = true;
  s.feedback.law = FeedbackLaw::Natural;
  s.feedback.schedule = GainSchedule{};
  EXPECT_EQ(rhs_allocations(s), 0);
}

TEST(ManeuverRhs, NoAllocationForEachLaw) {
  for (FeedbackLaw law : {FeedbackLaw::None, FeedbackLaw::PolePlacement, FeedbackLaw::UniformDamping, FeedbackLaw::Decentralized}) {
    ManeuverSimulationSpec s = roll20();
    s.feedback.law = law;
    EXPECT_EQ(rhs_allocations(s), 0) << static_cast<int>(law);
  }
  ManeuverSimulationSpec d = roll20();
  d.actuation = ManeuverActuation::Distributed;
  d.shape_control = true;
  d.shape_reference = ManeuverSimulationSpec::ShapeReference::Premaneuver;
  EXPECT_EQ(rhs_allocations(d), 0) << "distributed";
}

TEST(ManeuverRhs, NoAllocationInTheCallsCvodeMakes) {
  // The right-hand side as CVODE calls it (through OdeIntegrator), counted around each call
  // only: CVODE itself allocates a little (its difference-quotient Jacobian clones an N_Vector
  // per Jacobian evaluation), which is not the right-hand side's business.
  ManeuverSimulationSpec s = roll20();
  s.shape_control = true;
  s.feedback.law = FeedbackLaw::Natural;
  ManeuverRun run(*lab().model, s);
  bool armed = false;
  long calls = 0;
  OdeIntegrator ode(
      [&](double t, const Eigen::VectorXd& y, Eigen::VectorXd& ydot) {
        counting = armed;
        run.rhs(t, y, ydot);
        counting = false;
        calls += armed;
      },
      0.0, run.initial_state(), s.ode);
  ode.set_stop_time(run.plan().switch_times().at(0));
  ode.advance_to(0.1);
  allocations = 0;
  armed = true;
  ode.advance_to(0.9);  // before the first switch: no restart
  armed = false;
  EXPECT_EQ(allocations.load(), 0);
  EXPECT_GT(calls, 100);
}

}  // namespace
}  // namespace scole
