#pragma once
// The modal state-space model (A, B, C, D) of a structure about its static state (docs/state-space.md).
//
// From the modes X of a modal analysis (X^T M X = I, X^T K X = Omega^2, Eq. 16) and the selected
// modes' coordinates q (x = X q):
//   state  s = [q; q_dot]                          (+ the actuator outputs F with actuator dynamics)
//   q_ddot + 2 zeta Omega q_dot + Omega^2 q = Phi_a^T u
//   A = [[0, I], [-Omega^2, -2 zeta Omega]],  B = [0; Phi_a^T],  C = [Phi_s, 0] or [0, Phi_s],  D = 0
// where Phi_a (n_inputs x k) holds, per actuator, the generalized displacement (force) or rotation
// (moment) along its direction at its node for each mode, and Phi_s (n_outputs x k) the same for
// the sensors (displacement/rotation read from q, velocity/rate from q_dot). Collocated force and
// displacement give C = [B^T-part, 0].
//
// With actuator dynamics (the first-order actuator of Eq. 19, engine/maneuver/min_time.hpp):
// every input drives its own actuator state F_j, dF_j/dt = a F_j + b u_j, and F (not u) loads the
// structure: A = [[A_s, B_s], [0, a I]], B = [0; b I], C = [C_s, 0]. The static gain of one
// actuator is -b/a (0.1 with the paper's a = -10, b = 1).
//
// Units: ft, slug, lb, s. q is in slug^(1/2) ft (mass-normalised modes); inputs in lb (force) or
// ft lb (moment); outputs in ft, ft/s, rad or rad/s. Directions are in body axes (the axes of
// FloatingSystem::nodal_shape, i.e. of the structure's coordinates at the static orientation).
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "engine/analysis/modal_analysis.hpp"

namespace scole {

// An actuator: a force (lb) or a moment (ft lb) at a mesh node along a unit direction.
struct StateSpaceInput {
  enum class Kind { Force, Moment } kind = Kind::Force;
  int node = 0;                           // mesh node (structure nodes keep their index)
  Vector3d direction = Vector3d::UnitX();  // normalised by the engine (must not vanish)
  std::string name;                       // "" = generated ("force_x@3")
};

// A sensor: displacement (ft), velocity (ft/s), rotation (rad) or rate (rad/s) at a mesh node
// along a unit direction.
struct StateSpaceOutput {
  enum class Kind { Displacement, Velocity, Rotation, Rate } kind = Kind::Displacement;
  int node = 0;
  Vector3d direction = Vector3d::UnitX();
  std::string name;
};

// Rigid-body (zero-frequency) modes: kept as double integrators (A has zero eigenvalues, so
// -C A^-1 B does not exist), or dropped for a purely flexible model.
enum class RigidModes { Keep, Drop };

struct StateSpaceSpec {
  int modes = 10;                        // the lowest `modes` (rigid ones excluded under Drop)
  std::vector<int> mode_indices;         // 0-based indices into the modal result; empty: by `modes`
  double damping = 0.005;                // modal damping ratio zeta of every selected mode
  // One zeta per mode: `modes` values (in order of the kept modes), or one per mode_indices entry
  // (a dropped rigid mode's value is unused). Empty: `damping` for every mode.
  std::vector<double> damping_per_mode;
  RigidModes rigid_modes = RigidModes::Keep;
  bool actuator_dynamics = false;        // append the first-order actuators of Eq. 19 as states
  double actuator_a = -10, actuator_b = 1;  // Eq. 19: dF/dt = a F + b u, 1/s (the paper's values)
  std::vector<StateSpaceInput> inputs;
  std::vector<StateSpaceOutput> outputs;
};

struct StateSpaceModel {
  Eigen::MatrixXd A, B, C, D;
  std::vector<std::string> state_names, input_names, output_names;
  std::vector<int> modes;          // 0-based indices into the modal result, in state order
  Eigen::VectorXd frequencies_hz;  // of the selected modes (signed as Mode::frequency_hz)
  Eigen::VectorXd damping;         // zeta per selected mode
  std::vector<int> dropped_rigid;  // 0-based indices of rigid modes left out (RigidModes::Drop)
  int mode_count() const { return static_cast<int>(modes.size()); }
};

// How many modes the modal analysis must compute for `spec` (the rigid ones may be dropped, so
// a few more than `modes` under Drop).
int state_space_modes_to_compute(const StateSpaceSpec& spec);

// Builds the model from a modal result with shapes (modal_analysis). Throws InputError naming
// "modes", "mode_indices", "damping_per_mode", "inputs", "outputs" or "actuator_a" for input
// it cannot use (an index beyond the computed modes, a zero direction, a node out of range...).
StateSpaceModel build_state_space(const ModalResult& modal, const StateSpaceSpec& spec);

// The influence row of a port: per selected mode, direction . (translation or rotation) at node.
Eigen::RowVectorXd modal_influence(const ModalResult& modal, const std::vector<int>& modes, int node, bool rotation,
                                   const Vector3d& direction);

}  // namespace scole
