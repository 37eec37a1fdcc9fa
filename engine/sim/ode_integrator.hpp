#pragma once
// A thin, RAII wrapper of SUNDIALS CVODE for y' = f(t, y): one SUNContext per integrator,
// so concurrent jobs never share solver state (thread-safe by construction).
#include <Eigen/Dense>
#include <functional>
#include <memory>

namespace scole {

enum class OdeMethod {
  Adams,  // non-stiff, preserves the energy of lightly damped modes well (engineering notes)
  Bdf     // stiff problems
};

struct OdeOptions {
  OdeMethod method = OdeMethod::Adams;
  double rtol = 1e-8, atol = 1e-10;
  double max_step = 0;        // s; 0 = no limit. Set it below any discontinuity spacing (controls)
  long max_steps_per_output = 100000;
  // CVODE's vector, dense-matrix and dense-solver operations from sundials_serial_ops (compiled
  // copies, bit-identical) instead of the library's own (Debian builds them unoptimised). false:
  // the library's, as the reference the copies are tested against.
  bool compiled_operations = true;
};

struct OdeStats {
  long steps = 0, rhs_evaluations = 0;
  long factorisations_reused = 0;  // linear-solver setups that took the kept LU (the same matrix bits)
};

class OdeIntegrator {
 public:
  using Rhs = std::function<void(double t, const Eigen::VectorXd& y, Eigen::VectorXd& ydot)>;
  OdeIntegrator(Rhs rhs, double t0, const Eigen::VectorXd& y0, const OdeOptions& opt = {});
  ~OdeIntegrator();
  OdeIntegrator(const OdeIntegrator&) = delete;
  OdeIntegrator& operator=(const OdeIntegrator&) = delete;

  // Advances to t_out (> current time) and returns the state there; throws NumericalError.
  const Eigen::VectorXd& advance_to(double t_out);
  // Restart at the current time with a changed state (e.g. after a discrete event).
  void reinit(const Eigen::VectorXd& y);
  // CVODE will not step past t_stop (set it at the next discontinuity of the right-hand side).
  void set_stop_time(double t_stop);
  double time() const { return t_; }
  OdeStats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double t_ = 0;
  Eigen::VectorXd y_;
  OdeStats before_reinit_;  // CVodeReInit resets CVODE's counters
};

}  // namespace scole
