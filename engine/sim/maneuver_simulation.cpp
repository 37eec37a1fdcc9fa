#include "engine/sim/maneuver_simulation.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/common/errors.hpp"
#include "engine/control/modal_control.hpp"

namespace scole {

namespace {

void validate(const QuasimodalModel& model, const ManeuverSimulationSpec& s) {
  if (!(s.duration > 0) || !std::isfinite(s.duration)) throw InputError("params.duration_s", "must be a positive number");
  if (!(s.output_dt > 0) || !std::isfinite(s.output_dt)) throw InputError("params.output_dt_s", "must be a positive number");
  const FeedbackSpec& f = s.feedback;
  if (f.controlled_modes < 0 || f.controlled_modes > model.size())
    throw InputError("params.controlled_modes", "must be between 0 and the number of modes (" + std::to_string(model.size()) + ")");
  if (f.rigid_body_modes < 0) throw InputError("params.rigid_body_modes", "must be >= 0");
  if (f.schedule && f.law != FeedbackLaw::Natural)
    throw InputError("params.gain_schedule", "the gain schedule lowers natural control's R: it needs control = natural");
}

// Per-mode gains for each level of the schedule (one level without a schedule).
std::vector<std::vector<ModalGains>> design_gains(const QuasimodalModel& model, const ManeuverSimulationSpec& s) {
  const FeedbackSpec& f = s.feedback;
  const double a = s.plan.a, b = s.plan.b;
  // Only the levels reached before the end of the simulation are designed.
  const int levels = f.schedule ? std::min(f.schedule->levels(), f.schedule->level_at(s.duration) + 1) : 1;
  std::vector<std::vector<ModalGains>> out(levels);
  for (int level = 0; level < levels; ++level) {
    const double R = f.schedule ? f.schedule->R_of_level(level) : f.R;
    for (int r = 0; r < f.controlled_modes; ++r) {
      // The signed eigenvalue: an unstable premaneuver mode (joint below the mass centre) gets
      // a design for the plant it is.
      const double w2 = model.eigenvalues()(r);
      switch (f.law) {
        case FeedbackLaw::Natural: {
          const double q_r = (r < f.rigid_body_modes || w2 <= 0.0) ? f.q : f.q * w2;
          out[level].push_back(imsc_gains(w2, a, b, q_r, R));
          break;
        }
        case FeedbackLaw::PolePlacement:
          out[level].push_back(pole_placement_gains(w2, a, b, f.rho, std::sqrt(std::max(w2, 0.0)), f.gamma));
          break;
        case FeedbackLaw::UniformDamping: out[level].push_back(uniform_damping_gains(f.rho, a, b)); break;
        case FeedbackLaw::Decentralized:  // per actuator, not per mode (see simulate_maneuver)
        case FeedbackLaw::None: break;
      }
    }
  }
  return out;
}

}  // namespace

ManeuverHistory simulate_maneuver(const QuasimodalModel& model, const ManeuverSimulationSpec& spec,
                                  const ProgressFn& progress) {
  validate(model, spec);
  const int k = model.size();
  const Vector3d axis = model.axis();
  const Matrix3d& IB = model.inertia_about_joint();
  MinTimeManeuverSpec plan_spec = spec.plan;
  plan_spec.inertia = axis.dot(IB * axis);
  const MinTimeManeuver plan(plan_spec);
  const double a = spec.plan.a, b = spec.plan.b;
  const auto gains = design_gains(model, spec);
  const FeedbackSpec& fb = spec.feedback;
  const Eigen::VectorXd& lambda = model.eigenvalues();
  const Eigen::MatrixXd Bm = model.moment_input();
  const Vector3d g0 = model.gravity_body(0.0);
  // Decentralized control (Eq. 34): the actuators' outputs are extra states after the modal ones.
  const bool decentralized = fb.law == FeedbackLaw::Decentralized;
  const ActuatorInfluence act = decentralized ? actuator_influence(model, fb.actuators) : ActuatorInfluence{};
  const int na = static_cast<int>(act.mass.size());
  const ModalGains ud = decentralized ? uniform_damping_gains(fb.rho, a, b) : ModalGains{};
  Eigen::MatrixXd joint_moments = Eigen::MatrixXd::Zero(3, na);
  for (int j = 0; j < na; ++j)
    if (fb.actuators[j].kind == Actuator::Kind::Moment && fb.actuators[j].location == "joint")
      joint_moments(fb.actuators[j].direction, j) = 1.0;

  // The maneuver moment on the shuttle: Eq. 7 for the planned rigid motion, optionally with the
  // rigid-body gravity torque offset (S_B x the change of C0 g).
  auto gravity_correction = [&](double theta) -> Vector3d {
    return spec.gravity_correction ? Vector3d(-model.first_moment().cross(model.gravity_body(theta) - g0)) : Vector3d::Zero();
  };
  auto maneuver_moment = [&](const ManeuverSample& m) -> Vector3d {
    const Vector3d w = m.omega * axis, wd = m.alpha * axis;
    return IB * wd + w.cross(IB * w) + gravity_correction(m.theta);
  };
  // State y = [u, u', f (modal actuator outputs), F (discrete actuator outputs), effort];
  // returns u'' and the commands f_c (modal) and F_c (discrete).
  auto evaluate = [&](double t, const Eigen::VectorXd& y, Eigen::VectorXd& udd, Eigen::VectorXd& fc, Eigen::VectorXd& fc_act) {
    const ManeuverSample m = plan.at(t);
    const Vector3d w = m.omega * axis, wd = m.alpha * axis;
    const auto u = y.head(k), v = y.segment(k, k), f = y.segment(2 * k, k);
    // u is measured from the undeformed structure (Eq. 9a): the premaneuver static deflection
    // u_st balances the gravity load at theta = 0, so the load is Lambda u_st + its change.
    const Eigen::VectorXd dFg = model.gravity_force_change(m.theta);
    const Eigen::VectorXd static_load = dFg + lambda.cwiseProduct(model.static_deflection());
    Eigen::VectorXd force = f + static_load;
    if (na > 0) force += act.modal * y.segment(3 * k, na);
    if (spec.actuation == ManeuverActuation::Shuttle) force += model.inertial_force(w, wd) + Bm * maneuver_moment(m);
    else force += Bm * gravity_correction(m.theta);
    udd = force - lambda.cwiseProduct(u);
    if (spec.time_varying_terms) {
      // With Eq. 12's body-fixed distributed forces the inertial load's geometric stiffness is
      // cancelled too; a moment on the shuttle is body-fixed (a follower).
      const bool shuttle = spec.actuation == ManeuverActuation::Shuttle;
      udd -= model.gyroscopic(w) * v + model.stiffness_change(m.theta, w, wd, shuttle) * u;
      const Vector3d M_shuttle = shuttle ? maneuver_moment(m) : gravity_correction(m.theta);
      udd -= model.follower_moment_stiffness(M_shuttle) * u;
    }
    fc = Eigen::VectorXd::Zero(k);
    fc_act = Eigen::VectorXd::Zero(na);
    if (spec.shape_control) {  // open loop; the command's steady output cancels the load
      const bool whole = spec.shape_reference == ManeuverSimulationSpec::ShapeReference::Undeformed;
      fc -= (-a / b) * (whole ? static_load : dFg);
    }
    if (decentralized) {  // Eq. 34, collocated: s = b_j^T X u, and its rates
      const Eigen::VectorXd s = act.modal.transpose() * u, sd = act.modal.transpose() * v, sdd = act.modal.transpose() * udd;
      fc_act = -act.mass.cwiseProduct(ud.g1 * s + ud.g2 * sd + ud.g3 * sdd);
    } else if (fb.law != FeedbackLaw::None) {
      const auto& g = gains[fb.schedule ? fb.schedule->level_at(t) : 0];
      for (int r = 0; r < fb.controlled_modes; ++r) fc(r) -= g[r].g1 * u(r) + g[r].g2 * v(r) + g[r].g3 * udd(r);
    }
  };
  Eigen::VectorXd udd_s(k), fc_s(k), fca_s(na);
  const int n_state = 3 * k + na + 1, i_effort = 3 * k + na;
  auto control_force = [&](const Eigen::VectorXd& y) -> Eigen::VectorXd {
    Eigen::VectorXd f = y.segment(2 * k, k);
    if (na > 0) f += act.modal * y.segment(3 * k, na);
    return f;
  };
  auto rhs = [&](double t, const Eigen::VectorXd& y, Eigen::VectorXd& ydot) {
    evaluate(t, y, udd_s, fc_s, fca_s);
    ydot.resize(y.size());
    ydot.head(k) = y.segment(k, k);
    ydot.segment(k, k) = udd_s;
    ydot.segment(2 * k, k) = a * y.segment(2 * k, k) + b * fc_s;
    if (na > 0) ydot.segment(3 * k, na) = a * y.segment(3 * k, na) + b * fca_s;
    ydot(i_effort) = control_force(y).squaredNorm();
  };

  // Restart the integrator where the inputs jump: the bang-bang switches, the end of the
  // maneuver and every change of the scheduled gains; CVODE never steps past the next one.
  std::vector<double> breaks = plan.switch_times();
  breaks.push_back(plan.final_time());
  if (fb.schedule)
    for (int level = 1; level < static_cast<int>(gains.size()); ++level)
      breaks.push_back(fb.schedule->t_start + (level - 1) * fb.schedule->sample_dt);
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::remove_if(breaks.begin(), breaks.end(), [&](double t) { return !(t > 0 && t < spec.duration); }), breaks.end());
  const OdeOptions& ode = spec.ode;
  Eigen::VectorXd y0 = Eigen::VectorXd::Zero(n_state);
  y0.head(k) = model.static_deflection();  // the premaneuver static equilibrium
  OdeIntegrator ode_int(rhs, 0.0, y0, ode);

  const int n = static_cast<int>(std::floor(spec.duration / spec.output_dt + 1e-9)) + 1;
  ManeuverHistory h;
  h.maneuver_end = plan.final_time();
  h.modal_energy.resize(k, n);
  h.u.resize(k, n);
  h.hub_rotation.resize(3, n);
  h.shuttle_moment.resize(3, n);
  h.maneuver_moment.resize(3, n);
  size_t next_break = 0;
  Eigen::VectorXd y = y0;
  if (!breaks.empty()) ode_int.set_stop_time(breaks[0]);
  for (int i = 0; i < n; ++i) {
    const double t = i * spec.output_dt;
    while (next_break < breaks.size() && breaks[next_break] <= t + 1e-12) {
      if (breaks[next_break] > ode_int.time()) {
        const Eigen::VectorXd at_break = ode_int.advance_to(breaks[next_break]);
        ode_int.reinit(at_break);
      }
      ++next_break;
      // CVODE keeps a reached stop time after a restart: always move it on (past the end at last).
      ode_int.set_stop_time(next_break < breaks.size() ? breaks[next_break] : 2 * spec.duration + 1);
    }
    y = ode_int.advance_to(t);  // the current state when t is the restart time itself
    const ManeuverSample m = plan.at(t);
    const auto u = y.head(k), v = y.segment(k, k), f = y.segment(2 * k, k);
    h.t.push_back(t);
    h.theta.push_back(m.theta);
    h.modal_energy.col(i) = 0.5 * (v.cwiseAbs2() + lambda.cwiseProduct(u.cwiseAbs2()));
    h.energy.push_back(h.modal_energy.col(i).sum());
    h.kinetic_energy.push_back(0.5 * v.squaredNorm());
    h.u.col(i) = u;
    h.hub_rotation.col(i) = model.hub_rotation() * u;
    const Vector3d Mman = spec.actuation == ManeuverActuation::Shuttle ? maneuver_moment(m) : Vector3d::Zero();
    h.maneuver_moment.col(i) = Mman;
    h.shuttle_moment.col(i) = Mman + model.shuttle_moment_of_modal_force() * f;
    if (na > 0) h.shuttle_moment.col(i) += joint_moments * y.segment(3 * k, na);
    h.modal_effort.push_back(y(i_effort));
    if (fb.law == FeedbackLaw::Natural) h.R.push_back(fb.schedule ? fb.schedule->R_at(t) : fb.R);
    report_progress(progress, static_cast<double>(i + 1) / n, "integrating");
  }
  for (const ModalGains& g : gains.back()) h.gains.push_back({g.g1, g.g2, g.g3});
  h.stats = ode_int.stats();
  return h;
}

}  // namespace scole
