#include "engine/sim/maneuver_run.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <string>

#include "engine/common/errors.hpp"
#include "engine/sim/control_laws/registry.hpp"
#include "engine/sim/maneuver_loads.hpp"
#include "engine/sim/wide_loops.hpp"

namespace scole {

namespace {

const ManeuverSimulationSpec& validated(const QuasimodalModel& plant, const ManeuverSimulationSpec& s) {
  if (!(s.duration > 0) || !std::isfinite(s.duration)) throw InputError("duration_s", "must be a positive number");
  if (!(s.output_dt > 0) || !std::isfinite(s.output_dt)) throw InputError("output_dt_s", "must be a positive number");
  const FeedbackSpec& f = s.feedback;
  if (f.controlled_modes < 0 || f.controlled_modes > plant.size())
    throw InputError("controlled_modes", "must be between 0 and the number of modes (" + std::to_string(plant.size()) + ")");
  if (f.rigid_body_modes < 0) throw InputError("rigid_body_modes", "must be >= 0");
  if (f.schedule && !control_law(f.law).uses_gain_schedule)
    throw InputError("gain_schedule", "the gain schedule lowers natural control's R: it needs control = natural");
  return s;
}

MinTimeManeuverSpec plan_spec(const QuasimodalModel& plant, const ManeuverSimulationSpec& s) {
  MinTimeManeuverSpec p = s.plan;
  p.inertia = plant.axis().dot(plant.inertia_about_joint() * plant.axis());
  return p;
}

// In this order: the sums of the right-hand side follow it (maneuver moment before the gravity
// correction, shape control's command before the law's).
std::vector<std::unique_ptr<ManeuverContribution>> contributions_of(const QuasimodalModel& plant, const ManeuverSimulationSpec& s) {
  std::vector<std::unique_ptr<ManeuverContribution>> out;
  out.push_back(make_maneuver_moment(plant, s.actuation));
  if (s.gravity_correction) out.push_back(make_gravity_correction(plant));
  if (s.shape_control) out.push_back(make_shape_control(s));
  if (const ControlLawFactory make = control_law(s.feedback.law).make) out.push_back(make(plant, s));
  return out;
}

const DiscreteActuators* discrete_of(const std::vector<std::unique_ptr<ManeuverContribution>>& cs) {
  const DiscreteActuators* found = nullptr;
  for (const auto& c : cs)
    if (const DiscreteActuators* d = c->discrete_actuators()) {
      if (found) throw InputError("control", "only one contribution may command discrete actuators");
      found = d;
    }
  return found;
}

int discrete_count(const DiscreteActuators* d) { return d ? static_cast<int>(d->influence.mass.size()) : 0; }

std::vector<int> modal_commanders_of(const std::vector<std::unique_ptr<ManeuverContribution>>& cs) {
  std::vector<int> out;
  for (std::size_t i = 0; i < cs.size(); ++i)
    if (cs[i]->commands_modal_actuators()) out.push_back(static_cast<int>(i));
  return out;
}

// Share blocks only where powers are recorded and there is something to split: the plain run's
// state (and so its recorded results) stays as it was.
int share_count(const ManeuverSimulationSpec& s, const std::vector<int>& commanders) {
  return s.record_power && commanders.size() > 1 ? static_cast<int>(commanders.size()) - 1 : 0;
}

}  // namespace

ManeuverWorkspace::ManeuverWorkspace(int k, int n)
    : gravity_change(k), gravity_load(k), force(k), load(k), acceleration(k), scratch(k), modal_command(k),
      discrete_command(n), control_force(k), gyroscopic(k, k), stiffness(k, k), follower(k, k), gv_sums(k), ku_sums(k),
      fu_sums(k), gv_v(k), ku_u(k), fu_u(k), term_force(k), share_command(k) {}

ManeuverRun::ManeuverRun(const QuasimodalModel& plant, const ManeuverSimulationSpec& spec)
    : plant_(plant),
      spec_(validated(plant, spec)),
      plan_(plan_spec(plant, spec_)),
      contributions_(contributions_of(plant, spec_)),
      discrete_(discrete_of(contributions_)),
      modal_commanders_(modal_commanders_of(contributions_)),
      shares_(share_count(spec_, modal_commanders_)),
      moment_input_(plant.moment_input()),
      layout_(plant.size(), discrete_count(discrete_), shares_),
      ws_(plant.size(), discrete_count(discrete_)) {
  const int k = plant.size();
  for (Eigen::VectorXd* v : {&f_ol_, &ol_c0_, &ol_c1_, &ref_gravity_change_, &ref_gravity_load_, &ref_rhs_, &ref_rhs2_, &ref_u_, &ref_v_})
    *v = Eigen::VectorXd::Zero(k);
  ref_A_.resize(k, k);
  ref_A2_.resize(k, k);
  ref_kkt_ = Eigen::MatrixXd::Zero(k + 3, k + 3);
  ref_y_ = initial_state();
  if (spec_.realization == ManeuverSimulationSpec::ActuatorRealization::Discrete) {
    discrete_realization_ = true;
    const Eigen::MatrixXd B = actuator_influence(plant, spec_.feedback.actuators).modal;  // k x n
    // P = U_r U_r^T over the singular vectors of B above 1e-10 of the largest singular value.
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(B, Eigen::ComputeThinU);
    const Eigen::VectorXd& sv = svd.singularValues();
    while (actuator_rank_ < sv.size() && sv(actuator_rank_) > 1e-10 * sv(0)) ++actuator_rank_;
    const Eigen::MatrixXd Ur = svd.matrixU().leftCols(actuator_rank_);
    projection_ = Ur * Ur.transpose();
    estimated_y_ = Eigen::VectorXd::Zero(layout_.size);
    estimated_acceleration_ = Eigen::VectorXd::Zero(k);
  }
}

// The open-loop commands at t (the rigid motion's attitude; the state does not enter).
void ManeuverRun::open_loop_command(double t, Eigen::VectorXd& c) {
  ManeuverSample rigid = plan_.at(t);
  plant_.gravity_force_change(rigid.theta, ref_gravity_change_);
  ref_gravity_load_ = ref_gravity_change_ + plant_.eigenvalues().cwiseProduct(plant_.static_deflection());
  const ManeuverPoint p{t, rigid, Vector3d::Zero(), Vector3d::Zero(), ref_y_, layout_, ref_gravity_change_, ref_gravity_load_, ref_v_};
  c.setZero();
  for (const auto& ct : contributions_) ct->add_open_loop_commands(p, c);
  if (discrete_realization_) c = (projection_ * c).eval();  // as the discrete actuators realize it
}

// The static problem at t: the stiffness A and load of the quasimodal equations at rest at
// theta(t), with the open-loop actuator output f_ol.
void ManeuverRun::static_problem(double t, const Eigen::VectorXd& f_ol, Eigen::VectorXd& rhs, Eigen::MatrixXd& A) {
  ManeuverSample rigid = plan_.at(t);
  rigid.omega = rigid.alpha = 0;
  const Eigen::VectorXd& lambda = plant_.eigenvalues();
  plant_.gravity_force_change(rigid.theta, ref_gravity_change_);
  ref_gravity_load_ = ref_gravity_change_ + lambda.cwiseProduct(plant_.static_deflection());
  const ManeuverPoint p{t, rigid, Vector3d::Zero(), Vector3d::Zero(), ref_y_, layout_, ref_gravity_change_, ref_gravity_load_, ref_v_};
  Vector3d moment = Vector3d::Zero();
  for (const auto& c : contributions_) c->add_shuttle_moment(p, moment);
  rhs = ref_gravity_load_ + f_ol;
  for (const auto& c : contributions_) c->add_modal_force(p, rhs);
  rhs.noalias() += moment_input_ * moment;
  A.setZero();
  if (spec_.time_varying_terms) {
    plant_.stiffness_change(rigid.theta, Vector3d::Zero(), Vector3d::Zero(), spec_.actuation == ManeuverActuation::Shuttle, A);
    plant_.follower_moment_stiffness(moment, ref_A2_);
    A += ref_A2_;
  }
  A.diagonal() += lambda;
}

void ManeuverRun::reference(double t, const Eigen::VectorXd& u, const Eigen::VectorXd& v, Eigen::VectorXd& u_ref, Eigen::VectorXd& v_ref) {
  const double a = spec_.plan.a, b = spec_.plan.b;
  if (t <= 0 || t < ol_t_) {  // actuators at rest at t = 0
    f_ol_.setZero();
    ol_t_ = 0;
  }
  // f_ol' = a f_ol + b c(t), exactly for c linear over substeps of at most 1 ms.
  if (t > ol_t_) {
    const int steps = static_cast<int>(std::ceil((t - ol_t_) / 1e-3 - 1e-9));
    const double h = (t - ol_t_) / steps, E = std::exp(a * h), phi1 = (E - 1) / a, phi2 = (phi1 - h) / (a * h);
    open_loop_command(ol_t_, ol_c0_);
    for (int j = 1; j <= steps; ++j) {
      open_loop_command(j == steps ? t : ol_t_ + j * h, ol_c1_);
      f_ol_ = E * f_ol_ + b * (phi1 * ol_c0_ + phi2 * (ol_c1_ - ol_c0_));
      ol_c0_ = ol_c1_;
    }
    ol_t_ = t;
  }
  const int k = plant_.size();
  const auto Xbeta = plant_.modes().middleRows(plant_.rotation_offset(), 3);
  static_problem(t, f_ol_, ref_rhs_, ref_A_);
  ref_kkt_.topLeftCorner(k, k) = ref_A_;
  ref_kkt_.topRightCorner(k, 3) = Xbeta.transpose();
  ref_kkt_.bottomLeftCorner(3, k) = Xbeta;
  ref_kkt_.bottomRightCorner(3, 3).setZero();
  // Minimum-norm where the held structure has no stiffness (a free-floating body's translations).
  // Factorised again only when the matrix changed (a bitwise comparison: the same input gives
  // the decomposition the same bits, so reusing it changes no number).
  if (!ref_cod_reuse_ || !ref_cod_valid_ || ref_kkt_factored_.size() != ref_kkt_.size() ||
      std::memcmp(ref_kkt_factored_.data(), ref_kkt_.data(), sizeof(double) * ref_kkt_.size()) != 0) {
    ref_cod_.setThreshold(1e-12);
    ref_cod_.compute(ref_kkt_);
    ref_kkt_factored_ = ref_kkt_;
    ref_cod_valid_ = true;
    ++ref_factorisations_;
  }
  const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd>& kkt = ref_cod_;
  Eigen::VectorXd r(k + 3);
  r.head(k) = ref_rhs_;
  r.tail(3) = Xbeta * u;  // held at the shuttle's actual attitude
  u_ref = kkt.solve(r).head(k);
  // Its rate with the attitude: A u' = rhs' - A' u with X_beta u' = X_beta v, rhs' and A' by
  // central differences in theta(t), f_ol held (its build-up is a load step: what it sets off is vibration).
  const double d = 1e-4, t0 = std::max(0.0, t - d), t1 = t + d;
  static_problem(t1, f_ol_, ref_rhs2_, ref_A2_);
  const Eigen::MatrixXd A1 = ref_A2_;
  const Eigen::VectorXd rhs1 = ref_rhs2_;
  static_problem(t0, f_ol_, ref_rhs2_, ref_A2_);
  r.head(k) = (rhs1 - ref_rhs2_ - (A1 - ref_A2_) * u_ref) / (t1 - t0);
  r.tail(3) = Xbeta * v;
  v_ref = kkt.solve(r).head(k);
}

Eigen::VectorXd ManeuverRun::initial_state() const {
  Eigen::VectorXd y0 = Eigen::VectorXd::Zero(layout_.size);
  layout_.u.of(y0) = plant_.static_deflection();  // the premaneuver static equilibrium
  return y0;
}

std::vector<double> ManeuverRun::break_times() const {
  // Restart the integrator where the inputs jump: the bang-bang switches, the end of the
  // maneuver and whatever the contributions add (the gain schedule's level changes).
  std::vector<double> breaks = plan_.switch_times();
  breaks.push_back(plan_.final_time());
  for (const auto& c : contributions_) c->add_break_times(spec_.duration, breaks);
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::remove_if(breaks.begin(), breaks.end(), [&](double t) { return !(t > 0 && t < spec_.duration); }), breaks.end());
  return breaks;
}

ManeuverPoint ManeuverRun::point(double t, const Eigen::VectorXd& y) const {
  ManeuverPoint p{t, plan_.at(t), Vector3d::Zero(), Vector3d::Zero(), y, layout_, ws_.gravity_change, ws_.gravity_load, ws_.acceleration};
  p.w = p.rigid.omega * plant_.axis();
  p.wdot = p.rigid.alpha * plant_.axis();
  return p;
}

// The order of every sum below is the one the recorded results were computed with; where the
// original expressions summed a temporary (a + b evaluated first, then added), `scratch` or
// `load` holds it.
void ManeuverRun::evaluate_loads(const ManeuverPoint& p) {
  const Eigen::VectorXd& lambda = plant_.eigenvalues();
  const auto u = p.u(), v = p.v(), f = layout_.modal_actuators.of(p.y);
  // u is measured from the undeformed structure (Eq. 9a): the premaneuver static deflection
  // u_st balances the gravity load at theta = 0, so the load is Lambda u_st + its change.
  // The plant's terms that depend on the attitude and rates only are rebuilt when those change
  // (bitwise: the same inputs give the same bits). CVODE's difference-quotient Jacobian
  // evaluates the right-hand side once per state at one t, so most evaluations reuse them.
  const std::array<double, 7> attitude{p.rigid.theta, p.w(0), p.w(1), p.w(2), p.wdot(0), p.wdot(1), p.wdot(2)};
  const bool same_attitude = ws_.attitude_valid && std::memcmp(attitude.data(), ws_.attitude.data(), sizeof attitude) == 0;
  if (!same_attitude) {
    plant_.gravity_force_change(p.rigid.theta, ws_.gravity_change);
    ws_.gravity_load = ws_.gravity_change + lambda.cwiseProduct(plant_.static_deflection());
  }
  ws_.force = f + ws_.gravity_load;
  if (layout_.discrete_actuators.size > 0) {
    ws_.scratch.noalias() = discrete_->influence.modal * layout_.discrete_actuators.of(p.y);
    ws_.force += ws_.scratch;
  }
  ws_.shuttle_moment.setZero();
  for (const auto& c : contributions_) c->add_shuttle_moment(p, ws_.shuttle_moment);
  ws_.load.setZero();
  for (const auto& c : contributions_) c->add_modal_force(p, ws_.load);
  ws_.load.noalias() += moment_input_ * ws_.shuttle_moment;
  ws_.force += ws_.load;
  ws_.acceleration = ws_.force - lambda.cwiseProduct(u);
  if (spec_.time_varying_terms) {
    // With Eq. 12's body-fixed distributed forces the inertial load's geometric stiffness is
    // cancelled too; a moment on the shuttle is body-fixed (a follower).
    const bool shuttle = spec_.actuation == ManeuverActuation::Shuttle;
    if (!same_attitude) {
      plant_.gyroscopic(p.w, ws_.gyroscopic);
      plant_.stiffness_change(p.rigid.theta, p.w, p.wdot, shuttle, ws_.stiffness);
      ws_.gv_valid = ws_.ku_valid = false;
    }
    // Written as scratch = G v; scratch += K u; acceleration -= scratch; scratch = F u;
    // acceleration -= scratch. Eigen's products give element i the row sum c_i of the
    // product plus what scratch held (0 for the assignment): here the same row sums in the same
    // order (gemv_sums), kept while matrix and vector keep their bits, and the same additions.
    const int k = plant_.size();
    auto same = [k](const Eigen::VectorXd& kept, const double* x) { return std::memcmp(kept.data(), x, sizeof(double) * k) == 0; };
    if (!ws_.gv_valid || !same(ws_.gv_v, v.data())) {
      gemv_sums(ws_.gv_sums.data(), ws_.gyroscopic.data(), k, k, k, v.data());
      ws_.gv_v = v;
      ws_.gv_valid = true;
    }
    if (!ws_.ku_valid || !same(ws_.ku_u, u.data())) {
      gemv_sums(ws_.ku_sums.data(), ws_.stiffness.data(), k, k, k, u.data());
      ws_.ku_u = u;
      ws_.ku_valid = true;
    }
    for (int i = 0; i < k; ++i) ws_.acceleration(i) -= ws_.ku_sums(i) + (ws_.gv_sums(i) + 0.0);
    if (!ws_.follower_valid || std::memcmp(ws_.follower_moment.data(), ws_.shuttle_moment.data(), sizeof(double) * 3) != 0) {
      plant_.follower_moment_stiffness(ws_.shuttle_moment, ws_.follower);
      ws_.follower_moment = ws_.shuttle_moment;
      ws_.follower_valid = true;
      ws_.fu_valid = false;
    }
    if (!ws_.fu_valid || !same(ws_.fu_u, u.data())) {
      gemv_sums(ws_.fu_sums.data(), ws_.follower.data(), k, k, k, u.data());
      ws_.fu_u = u;
      ws_.fu_valid = true;
    }
    for (int i = 0; i < k; ++i) ws_.acceleration(i) -= ws_.fu_sums(i) + 0.0;
  }
  ws_.attitude = attitude;
  ws_.attitude_valid = true;
}

void ManeuverRun::rhs(double t, const Eigen::VectorXd& y, Eigen::VectorXd& ydot) {
  const ManeuverPoint truth = point(t, y);
  evaluate_loads(truth);
  if (discrete_realization_) {
    // The laws see the collocated sensors' modal estimates P u, P u', P u''.
    estimated_y_ = y;
    layout_.u.of(estimated_y_).noalias() = projection_ * layout_.u.of(y);
    layout_.v.of(estimated_y_).noalias() = projection_ * layout_.v.of(y);
    estimated_acceleration_.noalias() = projection_ * ws_.acceleration;
  }
  const ManeuverPoint p = discrete_realization_
                              ? ManeuverPoint{t, truth.rigid, truth.w, truth.wdot, estimated_y_, layout_, ws_.gravity_change, ws_.gravity_load, estimated_acceleration_}
                              : truth;
  ws_.modal_command.setZero();
  ws_.discrete_command.setZero();
  const double a = spec_.plan.a, b = spec_.plan.b;
  const int k = plant_.size();
  int share = 0;
  for (std::size_t i = 0; i < contributions_.size(); ++i) {
    const auto& c = contributions_[i];
    if (share < shares_ && static_cast<int>(i) == modal_commanders_[share]) {
      ws_.share_command.setZero();
      c->add_commands(p, ws_.share_command, ws_.discrete_command);
      if (discrete_realization_) {
        ws_.scratch.noalias() = projection_ * ws_.share_command;
        ws_.share_command = ws_.scratch;
      }
      ws_.modal_command += ws_.share_command;
      const StateBlock block{layout_.modal_actuator_shares.start + share * k, k};
      block.of(ydot) = a * block.of(y) + b * ws_.share_command;
      ++share;
    } else {
      c->add_commands(p, ws_.modal_command, ws_.discrete_command);
    }
  }

  if (discrete_realization_) {  // realized by the discrete actuators: B B^+ f_c (P idempotent: shares stay)
    ws_.scratch.noalias() = projection_ * ws_.modal_command;
    ws_.modal_command = ws_.scratch;
  }
  const auto f = layout_.modal_actuators.of(y);
  layout_.u.of(ydot) = layout_.v.of(y);
  layout_.v.of(ydot) = ws_.acceleration;
  layout_.modal_actuators.of(ydot) = a * f + b * ws_.modal_command;
  ws_.control_force = f;
  if (layout_.discrete_actuators.size > 0) {
    const auto F = layout_.discrete_actuators.of(y);
    layout_.discrete_actuators.of(ydot) = a * F + b * ws_.discrete_command;
    ws_.scratch.noalias() = discrete_->influence.modal * F;
    ws_.control_force += ws_.scratch;
  }
  ydot(layout_.effort) = ws_.control_force.squaredNorm();
}

void ManeuverRun::record_sample(int i, double t, const Eigen::VectorXd& y, ManeuverHistory& h) {
  const ManeuverPoint p = point(t, y);
  const Eigen::VectorXd& lambda = plant_.eigenvalues();
  const auto u = p.u(), v = p.v(), f = layout_.modal_actuators.of(y);
  h.t.push_back(t);
  h.theta.push_back(p.rigid.theta);
  h.modal_energy_from_undeformed.col(i) = 0.5 * (v.cwiseAbs2() + lambda.cwiseProduct(u.cwiseAbs2()));
  h.energy_from_undeformed.push_back(h.modal_energy_from_undeformed.col(i).sum());
  Eigen::VectorXd u_ref(u.size()), v_ref(u.size());
  reference(t, u, v, u_ref, v_ref);
  h.modal_energy.col(i) = 0.5 * ((v - v_ref).cwiseAbs2() + lambda.cwiseProduct((u - u_ref).cwiseAbs2()));
  h.energy.push_back(h.modal_energy.col(i).sum());
  if (discrete_realization_) {
    const int c = spec_.feedback.controlled_modes;
    h.uncontrolled_energy.push_back(h.modal_energy.col(i).tail(u.size() - c).sum());
    h.actuator_rank = actuator_rank_;
  }
  h.kinetic_energy.push_back(0.5 * v.squaredNorm());
  h.u.col(i) = u;
  h.hub_rotation.col(i) = plant_.hub_rotation() * u;
  // The maneuver moment as reported: the contributions' moments on the shuttle under shuttle
  // actuation; with distributed actuation none is reported (the gravity correction's moment
  // still acts: kept as the recorded results have it).
  Vector3d Mman = Vector3d::Zero();
  if (spec_.actuation == ManeuverActuation::Shuttle)
    for (const auto& c : contributions_) c->add_shuttle_moment(p, Mman);
  h.maneuver_moment.col(i) = Mman;
  h.shuttle_moment.col(i) = Mman + plant_.shuttle_moment_of_modal_force() * f;
  if (layout_.discrete_actuators.size > 0) h.shuttle_moment.col(i) += discrete_->joint_moments * layout_.discrete_actuators.of(y);
  h.modal_effort.push_back(y(layout_.effort));
  for (const auto& c : contributions_) c->record(t, h);
}

void ManeuverRun::finish(ManeuverHistory& h) const {
  for (const auto& c : contributions_) c->finish(h);
}

std::vector<std::string> ManeuverRun::power_terms() const {
  std::vector<std::string> names;
  for (int i : modal_commanders_) names.push_back("modal actuators: " + contributions_[i]->name());
  names.push_back("gravity load");
  if (layout_.discrete_actuators.size > 0) names.push_back("discrete actuators");
  for (const auto& c : contributions_)
    if (c->applies_load()) names.push_back(c->name());
  if (spec_.time_varying_terms) {
    names.push_back("Gbar (gyroscopic)");
    names.push_back("Kbar (stiffness change)");
    names.push_back("follower stiffness of the shuttle moment");
  }
  return names;
}

void ManeuverRun::powers(double t, const Eigen::VectorXd& y, Eigen::Ref<Eigen::VectorXd> out) {
  const ManeuverPoint p = point(t, y);
  evaluate_loads(p);
  const auto u = p.u(), v = p.v();
  int j = 0;
  // Each commander's share of the actuator outputs; the last one's is what the others leave.
  const int k = plant_.size();
  double shared = 0;
  for (int s = 0; s < shares_; ++s) {
    out(j) = v.dot(StateBlock{layout_.modal_actuator_shares.start + s * k, k}.of(y));
    shared += out(j++);
  }
  if (!modal_commanders_.empty()) out(j++) = v.dot(layout_.modal_actuators.of(y)) - shared;
  out(j++) = v.dot(ws_.gravity_load);
  if (layout_.discrete_actuators.size > 0) {
    ws_.scratch.noalias() = discrete_->influence.modal * layout_.discrete_actuators.of(y);
    out(j++) = v.dot(ws_.scratch);
  }
  for (const auto& c : contributions_) {
    if (!c->applies_load()) continue;
    Vector3d moment = Vector3d::Zero();
    c->add_shuttle_moment(p, moment);
    ws_.term_force.setZero();
    c->add_modal_force(p, ws_.term_force);
    ws_.term_force.noalias() += moment_input_ * moment;
    out(j++) = v.dot(ws_.term_force);
  }
  if (spec_.time_varying_terms) {
    ws_.scratch.noalias() = ws_.gyroscopic * v;
    out(j++) = -v.dot(ws_.scratch);
    ws_.scratch.noalias() = ws_.stiffness * u;
    out(j++) = -v.dot(ws_.scratch);
    ws_.scratch.noalias() = ws_.follower * u;
    out(j++) = -v.dot(ws_.scratch);
  }
}

}  // namespace scole
