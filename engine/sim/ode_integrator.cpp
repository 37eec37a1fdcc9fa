#include "engine/sim/ode_integrator.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/common/errors.hpp"
#include "engine/sim/sundials_serial_ops.hpp"

namespace scole {

struct OdeIntegrator::Impl {
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  void* cvode = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  Rhs rhs;
  Eigen::VectorXd yin, ydot;  // scratch, so the callback does not allocate
  std::string callback_error;

  ~Impl() {
    if (cvode) CVodeFree(&cvode);
    if (LS) SUNLinSolFree(LS);
    if (A) SUNMatDestroy(A);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }

  static int f(realtype t, N_Vector y, N_Vector ydot, void* user) {
    auto* self = static_cast<Impl*>(user);
    const long n = N_VGetLength_Serial(y);
    self->yin = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(y), n);
    try {
      self->rhs(t, self->yin, self->ydot);
    } catch (const std::exception& e) {
      self->callback_error = e.what();
      return -1;  // unrecoverable: CVode returns CV_RHSFUNC_FAIL
    }
    if (!self->ydot.allFinite()) return 1;  // recoverable: CVODE retries with a smaller step
    Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(ydot), n) = self->ydot;
    return 0;
  }
};

namespace {
void check(int flag, const char* what) {
  if (flag < 0) throw NumericalError(std::string("CVODE ") + what + " failed (flag " + std::to_string(flag) + ")");
}
}  // namespace

OdeIntegrator::OdeIntegrator(Rhs rhs, double t0, const Eigen::VectorXd& y0, const OdeOptions& opt)
    : impl_(std::make_unique<Impl>()), t_(t0), y_(y0) {
  Impl& m = *impl_;
  m.rhs = std::move(rhs);
  m.ydot.resize(y0.size());
  const sunindextype n = y0.size();
  check(SUNContext_Create(nullptr, &m.ctx), "SUNContext_Create");
  m.y = N_VNew_Serial(n, m.ctx);
  if (!m.y) throw NumericalError("CVODE: cannot allocate the state vector");
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(m.y), n) = y0;
  // The library's operations, compiled (bit-identical; engine/sim/sundials_serial_ops.hpp).
  // Before CVodeInit: CVODE's work vectors are clones of y and inherit its operations.
  if (opt.compiled_operations) sundials_ops::install(m.y);
  m.cvode = CVodeCreate(opt.method == OdeMethod::Adams ? CV_ADAMS : CV_BDF, m.ctx);
  if (!m.cvode) throw NumericalError("CVODE: CVodeCreate failed");
  check(CVodeInit(m.cvode, &Impl::f, t0, m.y), "CVodeInit");
  check(CVodeSStolerances(m.cvode, opt.rtol, opt.atol), "CVodeSStolerances");
  check(CVodeSetUserData(m.cvode, &m), "CVodeSetUserData");
  check(CVodeSetMaxNumSteps(m.cvode, opt.max_steps_per_output), "CVodeSetMaxNumSteps");
  if (opt.max_step > 0) check(CVodeSetMaxStep(m.cvode, opt.max_step), "CVodeSetMaxStep");
  // Adams uses fixed-point iteration by default in 6.x only if told; a dense Newton solver is
  // robust for both methods at these sizes (tens of states).
  m.A = SUNDenseMatrix(n, n, m.ctx);
  m.LS = SUNLinSol_Dense(m.y, m.A, m.ctx);
  if (!m.A || !m.LS) throw NumericalError("CVODE: cannot allocate the linear solver");
  if (opt.compiled_operations) {
    sundials_ops::install(m.A);
    sundials_ops::install(m.LS);
  }
  check(CVodeSetLinearSolver(m.cvode, m.LS, m.A), "CVodeSetLinearSolver");
}

OdeIntegrator::~OdeIntegrator() = default;

const Eigen::VectorXd& OdeIntegrator::advance_to(double t_out) {
  Impl& m = *impl_;
  // Times within round-off of the current one are the current one (CVODE refuses them).
  if (t_out <= t_ + 1e-12 * std::max(1.0, std::abs(t_))) return y_;
  realtype t = t_;
  const int flag = CVode(m.cvode, t_out, m.y, &t, CV_NORMAL);
  if (flag < 0) {
    std::string why = m.callback_error.empty() ? "" : ": " + m.callback_error;
    throw NumericalError("CVODE failed at t = " + std::to_string(t) + " s (flag " + std::to_string(flag) + ")" + why);
  }
  t_ = t;
  y_ = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(m.y), y_.size());
  return y_;
}

void OdeIntegrator::reinit(const Eigen::VectorXd& y) {
  Impl& m = *impl_;
  before_reinit_ = stats();
  y_ = y;
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(m.y), y.size()) = y;
  check(CVodeReInit(m.cvode, t_, m.y), "CVodeReInit");
}

void OdeIntegrator::set_stop_time(double t_stop) { check(CVodeSetStopTime(impl_->cvode, t_stop), "CVodeSetStopTime"); }

OdeStats OdeIntegrator::stats() const {
  OdeStats s;
  CVodeGetNumSteps(impl_->cvode, &s.steps);
  CVodeGetNumRhsEvals(impl_->cvode, &s.rhs_evaluations);
  s.factorisations_reused = impl_->LS ? sundials_ops::reused_factorisations(impl_->LS) : 0;
  s.steps += before_reinit_.steps;
  s.rhs_evaluations += before_reinit_.rhs_evaluations;
  return s;
}

}  // namespace scole
