#pragma once
// Premaneuver eigensolution about the static equilibrium (Eq. 8 with omega0 = 0, Eq. 16).
#include <string>
#include <vector>

#include "engine/analysis/eigen_solver.hpp"
#include "engine/analysis/floating_system.hpp"
#include "engine/common/progress.hpp"

namespace scole {

using NodalVector = Eigen::Matrix<double, 6, 1>;

// A mode's kinetic-energy split, x^T M_part x / x^T M x (the three sum to 1): the members not
// carried by the rigid body (the lab's cable), the rigid body itself (the shuttle) and the members
// it carries (the appendage: mast and antenna, rigid and elastic motion). Without a rigid body
// everything is `ground`. It names a mode's family (Table 4's cable-string modes: cable > 0.5).
struct EnergyShare {
  double ground = 0, body = 0, appendage = 0;
};
EnergyShare kinetic_energy_share(const FloatingSystem& system, const StaticState& st, const LinearSystem& lin, const Eigen::VectorXd& x);

struct Mode {
  double eigenvalue = 0;    // (rad/s)^2; exactly 0 for a rigid-body mode (|lambda| <= ModalResult::rigid_threshold)
  double frequency_hz = 0;  // negative for an unstable mode: -sqrt(-lambda)/(2 pi)
  bool stable = true;
  bool rigid = false;       // a rigid-body (zero-frequency) mode
  std::vector<NodalVector> shape;  // per mesh node, body axes
  std::string description;         // derived from the shape
  EnergyShare energy_share;
};

struct ModalOptions {
  EigenOptions eigen;
  bool free_orientation = true;      // solve for the equilibrium orientation (else hold `orientation`)
  int newton_iterations = 50;        // at most, for the free orientation (NumericalError without convergence)
  Matrix3d orientation = Matrix3d::Identity();
  bool condense_massless_ground = false;  // Guyan-condense a massless cable onto the joint
  // The laboratory SCOLE's mode words (checked against Table 4's wording) and its eigenvectors
  // exactly as solved; otherwise the generic descriptions (engine/analysis/mode_description.hpp)
  // and degenerate clusters (rigid-body modes, symmetric pairs) put in a canonical basis.
  bool lab_descriptions = false;
};

// Rigid-body modes: |lambda| <= kRigidModeTolerance * ||K||_F / ||M||_F is a round-off zero
// (||K||/||M|| is the structure's own stiffness-to-mass scale, of the order of its highest
// element frequency squared; round-off in either eigensolver stays below ~1e-14 of it).
// Reported as eigenvalue 0, 0 Hz, stable, rigid.
inline constexpr double kRigidModeTolerance = 1e-12;

struct ModalResult {
  std::vector<Mode> modes;
  Eigen::VectorXd eigenvalues;  // as in `modes`, (rad/s)^2
  Eigen::MatrixXd vectors;      // the modes in x coordinates (Eq. 9a), X^T M X = I (Eq. 16)
  StaticState static_state;
  std::vector<NodalVector> deflection;  // static elastic deflection per mesh node
  Vector3d mass_center = Vector3d::Zero();  // deformed floating part, body frame (absolute)
  int dofs = 0;                         // size of the linear system
  double rigid_threshold = 0;           // (rad/s)^2: kRigidModeTolerance * ||K||_F / ||M||_F
  double asymmetry = 0;                 // |K - K^T| / |K| before symmetrising
  EigenMethod method = EigenMethod::Dense;
  double assembly_ms = 0, static_ms = 0, eigen_ms = 0, total_ms = 0;
};

ModalResult modal_analysis(const FloatingSystem& system, const ModalOptions& opt, const ProgressFn& progress = {});

// Degrees of freedom the eigensolver sees (after condensing massless DOFs): the most modes
// a structure has. modal_analysis throws InputError("count") when more are asked for.
int modal_dof_count(const LinearSystem& lin, const ModalOptions& opt, std::vector<int>* condensed = nullptr);

// Frequency in Hz of an eigenvalue, negative for lambda < 0.
double signed_frequency_hz(double eigenvalue);

}  // namespace scole
