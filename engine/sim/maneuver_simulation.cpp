#include "engine/sim/maneuver_simulation.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "engine/common/errors.hpp"
#include "engine/sim/maneuver_run.hpp"

namespace scole {

namespace {
std::string seconds_text(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", t);
  return buf;
}
}  // namespace

ManeuverResult simulate_maneuver(const QuasimodalModel& model, const ManeuverSimulationSpec& spec, const ProgressFn& progress) {
  ManeuverRun run(model, spec);
  const ManeuverSimulationSpec& s = run.spec();
  const int k = model.size();
  const std::vector<double> breaks = run.break_times();
  const Eigen::VectorXd y0 = run.initial_state();
  OdeIntegrator ode_int([&run](double t, const Eigen::VectorXd& y, Eigen::VectorXd& ydot) { run.rhs(t, y, ydot); }, 0.0, y0, s.ode);

  const int n = static_cast<int>(std::floor(s.duration / s.output_dt + 1e-9)) + 1;
  ManeuverResult result;
  ManeuverHistory& h = result.history;
  h.maneuver_end = run.plan().final_time();
  h.modal_energy.resize(k, n);
  h.modal_energy_from_undeformed.resize(k, n);
  h.u.resize(k, n);
  h.hub_rotation.resize(3, n);
  h.shuttle_moment.resize(3, n);
  h.maneuver_moment.resize(3, n);
  if (s.record_power) {
    h.power_terms = run.power_terms();
    h.power.resize(static_cast<Eigen::Index>(h.power_terms.size()), n);
  }
  int reached = 0;  // output samples recorded
  try {
    size_t next_break = 0;
    Eigen::VectorXd y = y0;
    if (!breaks.empty()) ode_int.set_stop_time(breaks[0]);
    for (int i = 0; i < n; ++i) {
      const double t = i * s.output_dt;
      while (next_break < breaks.size() && breaks[next_break] <= t + 1e-12) {
        if (breaks[next_break] > ode_int.time()) {
          const Eigen::VectorXd at_break = ode_int.advance_to(breaks[next_break]);
          ode_int.reinit(at_break);
        }
        ++next_break;
        // CVODE keeps a reached stop time after a restart: always move it on (past the end at last).
        ode_int.set_stop_time(next_break < breaks.size() ? breaks[next_break] : 2 * s.duration + 1);
      }
      y = ode_int.advance_to(t);  // the current state when t is the restart time itself
      run.record_sample(i, t, y, h);
      if (s.record_power) run.powers(t, y, h.power.col(i));
      reached = i + 1;
      report_progress(progress, static_cast<double>(i + 1) / n, "integrating");
    }
  } catch (const NumericalError& e) {
    result.summary.termination = ManeuverTermination::Failed;
    result.summary.message = e.what();
    h.modal_energy.conservativeResize(k, reached);
    h.modal_energy_from_undeformed.conservativeResize(k, reached);
    h.u.conservativeResize(k, reached);
    h.hub_rotation.conservativeResize(3, reached);
    h.shuttle_moment.conservativeResize(3, reached);
    h.maneuver_moment.conservativeResize(3, reached);
    if (s.record_power) h.power.conservativeResize(h.power.rows(), reached);
  }
  run.finish(h);
  h.stats = ode_int.stats();

  const ManeuverTermination termination = reached == n ? ManeuverTermination::Completed : ManeuverTermination::Failed;
  std::string message = result.summary.message;
  result.summary = summarize_maneuver(model, h, s.output_dt);
  result.summary.termination = termination;
  result.summary.message = termination == ManeuverTermination::Completed
                               ? "integrated to " + seconds_text(s.duration) + " s: " + std::to_string(h.stats.steps) + " steps, " +
                                     std::to_string(h.stats.rhs_evaluations) + " right-hand sides, " + std::to_string(breaks.size()) + " restarts"
                               : message;
  return result;
}

}  // namespace scole
