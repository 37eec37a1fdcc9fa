#include "engine/sim/maneuver_loads.hpp"

namespace scole {

namespace {

// Shuttle actuation: the moment of Eq. 7 for the planned rigid motion, I_B w' + w x I_B w, on
// the shuttle, and the inertial (tangential and centrifugal) loads X^T Q0 of Eq. 11 it leaves
// on the appendage. Distributed actuation (Eq. 12): forces proportional to the rigid rotation
// field cancel the whole inertial load, so nothing is left in the perturbation equations.
class ManeuverMoment final : public ManeuverContribution {
 public:
  ManeuverMoment(const QuasimodalModel& plant, ManeuverActuation actuation)
      : plant_(plant), shuttle_(actuation == ManeuverActuation::Shuttle), inertial_(plant.size()) {}
  std::string name() const override { return shuttle_ ? "maneuver moment (Eq. 7, shuttle)" : "maneuver forces (Eq. 12, distributed)"; }
  bool applies_load() const override { return true; }
  void add_shuttle_moment(const ManeuverPoint& p, Vector3d& moment) override {
    if (!shuttle_) return;
    const Matrix3d& IB = plant_.inertia_about_joint();
    moment += IB * p.wdot + p.w.cross(IB * p.w);
  }
  void add_modal_force(const ManeuverPoint& p, Eigen::VectorXd& force) override {
    if (!shuttle_) return;
    plant_.inertial_force(p.w, p.wdot, inertial_);
    force += inertial_;
  }

 private:
  const QuasimodalModel& plant_;
  bool shuttle_;
  Eigen::VectorXd inertial_;
};

// The rigid-body gravity torque offset on the shuttle: -S_B x (C0 g - C0(0) g) (Fig. 12a).
class GravityCorrection final : public ManeuverContribution {
 public:
  explicit GravityCorrection(const QuasimodalModel& plant) : plant_(plant), g0_(plant.gravity_body(0.0)) {}
  std::string name() const override { return "gravity correction (Fig. 12a)"; }
  bool applies_load() const override { return true; }
  void add_shuttle_moment(const ManeuverPoint& p, Vector3d& moment) override {
    moment += Vector3d(-plant_.first_moment().cross(plant_.gravity_body(p.rigid.theta) - g0_));
  }

 private:
  const QuasimodalModel& plant_;
  Vector3d g0_;
};

// Open loop: the command (-a/b) times minus the gravity load, so that the modal actuators'
// steady output cancels it: the whole load (the undeformed reference, the paper's total
// structural shape control) or only its change (the premaneuver reference).
class ShapeControl final : public ManeuverContribution {
 public:
  explicit ShapeControl(const ManeuverSimulationSpec& s)
      : gain_(-s.plan.a / s.plan.b), whole_(s.shape_reference == ManeuverSimulationSpec::ShapeReference::Undeformed) {}
  std::string name() const override { return "shape control (Figs. 14, 15)"; }
  bool commands_modal_actuators() const override { return true; }
  void add_commands(const ManeuverPoint& p, Eigen::VectorXd& modal, Eigen::VectorXd&) override {
    modal -= gain_ * (whole_ ? p.gravity_load : p.gravity_change);
  }
  void add_open_loop_commands(const ManeuverPoint& p, Eigen::VectorXd& modal) override {
    modal -= gain_ * (whole_ ? p.gravity_load : p.gravity_change);
  }

 private:
  double gain_;
  bool whole_;
};

}  // namespace

std::unique_ptr<ManeuverContribution> make_maneuver_moment(const QuasimodalModel& plant, ManeuverActuation actuation) {
  return std::make_unique<ManeuverMoment>(plant, actuation);
}
std::unique_ptr<ManeuverContribution> make_gravity_correction(const QuasimodalModel& plant) {
  return std::make_unique<GravityCorrection>(plant);
}
std::unique_ptr<ManeuverContribution> make_shape_control(const ManeuverSimulationSpec& spec) {
  return std::make_unique<ShapeControl>(spec);
}

}  // namespace scole
