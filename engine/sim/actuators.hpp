#pragma once
// Discrete, collocated actuator/sensor pairs (Sec. IX.D) and their influence in modal space:
// an actuator at point i in direction l applies its force (or moment) through b_j, the row of
// the map x -> displacement (or rotation) there, so the modal force is X^T b_j F_j; its sensor
// reads the same row (collocation): s_j = b_j^T X u.
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "engine/sim/quasimodal_model.hpp"

namespace scole {

struct Actuator {
  enum class Kind { Force, Moment } kind = Kind::Force;
  // "joint" (the rigid body's reference point), "node:<index>" (a structure node), a node tag or
  // name ("mast_tip", "hub", "vertex_3", a custom structure's node_names), or "mast@f" (fraction f
  // of the lab's mast from its base). Nodes must be carried by the rigid body (not the cable).
  std::string location;
  int direction = 0;      // 0, 1, 2 = x_O, y_O, z_O
  std::string name() const;
};

// The paper's actuators (it says 23; its list names 6 + 2 + 9 + 2 = 19, which we take), mapped onto our mesh (the paper's Fig. 3 numbering is not printed):
// paper nodes 4-8 = the mast from its base to its tip in quarters, 9-13 = the other hexagon
// vertices (vertex_1..5), 14 = the hub. Joint: thrusters and torquers x, y, z; torquer x at node 4
// (mast base), torquer y at node 6 (mast middle); thrusters x, y, z at 8 (mast tip), 11 (vertex_3)
// and 14 (hub); thruster x at 12 (vertex_4), thruster y at 13 (vertex_5).
std::vector<Actuator> paper_actuators();

struct ActuatorInfluence {
  Eigen::MatrixXd modal;      // k x n_act: modal force per unit actuator force (X^T b_j)
  Eigen::VectorXd mass;       // m_il of Eq. 34: the lumped mass (or inertia) at each actuator
  std::vector<std::string> names;
};

// Throws InputError ("actuators") for an unknown location.
ActuatorInfluence actuator_influence(const QuasimodalModel& model, const std::vector<Actuator>& actuators);

}  // namespace scole
