// Decentralized collocated control (Eq. 34): each discrete actuator/sensor pair feeds back its
// own displacement, velocity and acceleration, s = b_j^T X u and its rates, with Eq. 32's gains
// times its mass entry m_il: F_c,j = -m_j (g1 s_j + g2 s_j' + g3 s_j''). The actuators' outputs
// are states of their own (Eq. 19).
#include "engine/common/errors.hpp"
#include "engine/control/modal_control.hpp"
#include "engine/sim/control_laws/registry.hpp"

namespace scole {

namespace {

class DecentralizedControl final : public ManeuverContribution {
 public:
  DecentralizedControl(DiscreteActuators act, const ModalGains& g)
      : act_(std::move(act)), g_(g), s_(act_.influence.mass.size()), sd_(s_.size()), sdd_(s_.size()) {}
  std::string name() const override { return "decentralized control (Eq. 34)"; }
  const DiscreteActuators* discrete_actuators() const override { return &act_; }
  void add_commands(const ManeuverPoint& p, Eigen::VectorXd&, Eigen::VectorXd& discrete) override {
    const Eigen::MatrixXd& B = act_.influence.modal;
    s_.noalias() = B.transpose() * p.u();
    sd_.noalias() = B.transpose() * p.v();
    sdd_.noalias() = B.transpose() * p.acceleration;
    discrete += -act_.influence.mass.cwiseProduct(g_.g1 * s_ + g_.g2 * sd_ + g_.g3 * sdd_);
  }

 private:
  DiscreteActuators act_;
  ModalGains g_;
  Eigen::VectorXd s_, sd_, sdd_;  // sensor readings, scratch
};

}  // namespace

std::unique_ptr<ManeuverContribution> make_decentralized_control(const QuasimodalModel& plant, const ManeuverSimulationSpec& s) {
  const FeedbackSpec& f = s.feedback;
  DiscreteActuators act{actuator_influence(plant, f.actuators), {}};
  const int n = static_cast<int>(act.influence.mass.size());
  act.joint_moments = Eigen::MatrixXd::Zero(3, n);
  for (int j = 0; j < n; ++j)
    if (f.actuators[j].kind == Actuator::Kind::Moment && f.actuators[j].location == "joint") act.joint_moments(f.actuators[j].direction, j) = 1.0;
  const ModalGains g = uniform_damping_gains(f.rho, s.plan.a, s.plan.b);
  return std::make_unique<DecentralizedControl>(std::move(act), g);
}

}  // namespace scole
