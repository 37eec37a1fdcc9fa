#include "engine/sim/actuators.hpp"

#include <limits>

#include "engine/common/errors.hpp"

namespace scole {

std::string Actuator::name() const {
  return std::string(kind == Kind::Force ? "thruster " : "torquer ") + "xyz"[direction] + " at " + location;
}

std::vector<Actuator> paper_actuators() {
  using K = Actuator::Kind;
  std::vector<Actuator> a;
  for (int d = 0; d < 3; ++d) a.push_back({K::Force, "joint", d});
  for (int d = 0; d < 3; ++d) a.push_back({K::Moment, "joint", d});
  a.push_back({K::Moment, "mast@0", 0});    // paper node 4
  a.push_back({K::Moment, "mast@0.5", 1});  // paper node 6
  for (const char* at : {"mast_tip", "vertex_3", "hub"})  // paper nodes 8, 11, 14
    for (int d = 0; d < 3; ++d) a.push_back({K::Force, at, d});
  a.push_back({K::Force, "vertex_4", 0});   // paper node 12
  a.push_back({K::Force, "vertex_5", 1});   // paper node 13
  return a;
}

namespace {

// The appendage-set local index of a location (a tag, or the mesh node nearest a mast fraction).
int appendage_local(const FloatingSystem& fs, const std::string& where) {
  const auto& tags = fs.structure().node_tags;
  const NodeSet& app = fs.appendage_set();
  int mesh_node = -1;
  if (where.rfind("node:", 0) == 0) {
    // A structure node by index (structure nodes are the mesh's first nodes).
    const std::string digits = where.substr(5);
    if (digits.empty() || digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos)
      throw InputError("actuators", "bad node location " + where);
    const int n = std::stoi(digits);
    if (n < static_cast<int>(fs.structure().nodes.size())) mesh_node = n;
  } else if (where.rfind("mast@", 0) == 0) {
    if (!tags.count("mast_base") || !tags.count("mast_tip")) throw InputError("actuators", "no mast (mast_base, mast_tip) for " + where);
    const double f = std::stod(where.substr(5));
    const Vector3d base = fs.mesh().nodes[tags.at("mast_base")], tip = fs.mesh().nodes[tags.at("mast_tip")];
    const Vector3d target = base + f * (tip - base);
    double best = std::numeric_limits<double>::infinity();
    for (int n : app.nodes)
      if ((fs.mesh().nodes[n] - target).norm() < best) best = (fs.mesh().nodes[n] - target).norm(), mesh_node = n;
  } else if (auto t = tags.find(where); t != tags.end()) {
    mesh_node = t->second;
  }
  if (mesh_node < 0 || app.local_of[mesh_node] < 0) throw InputError("actuators", "no appendage node at " + where);
  return app.local_of[mesh_node];
}

}  // namespace

ActuatorInfluence actuator_influence(const QuasimodalModel& model, const std::vector<Actuator>& actuators) {
  const FloatingSystem& fs = model.system();
  const Eigen::MatrixXd& X = model.modes();
  const Eigen::MatrixXd motion = fs.appendage_motion(model.equilibrium(), X);  // 6 nA x k, body axes
  const Eigen::MatrixXd joint = fs.joint_translation(model.equilibrium(), X);   // 3 x k
  const Eigen::MatrixXd beta = model.moment_input().transpose();                // 3 x k
  const SparseMatrix& MA = fs.appendage_mass();
  ActuatorInfluence out;
  out.modal.resize(X.cols(), actuators.size());
  out.mass.resize(actuators.size());
  for (size_t j = 0; j < actuators.size(); ++j) {
    const Actuator& a = actuators[j];
    if (a.direction < 0 || a.direction > 2) throw InputError("actuators", "direction must be 0, 1 or 2");
    const bool force = a.kind == Actuator::Kind::Force;
    if (a.location == "joint") {
      out.modal.col(j) = (force ? joint : beta).row(a.direction).transpose();
      out.mass(j) = force ? fs.floating_mass() : model.inertia_about_joint()(a.direction, a.direction);
    } else {
      const int row = 6 * appendage_local(fs, a.location) + (force ? 0 : 3) + a.direction;
      out.modal.col(j) = motion.row(row).transpose();
      // Lumped (row-sum) mass of that nodal DOF over the same-direction DOFs of every node.
      double m = 0;
      for (int c = row % 6; c < MA.cols(); c += 6) m += MA.coeff(row, c);
      out.mass(j) = m;
    }
    out.names.push_back(a.name());
  }
  return out;
}

}  // namespace scole
