#pragma once
// Premaneuver eigensolution about the static equilibrium (Eq. 8 with omega0 = 0, Eq. 16).
#include <string>
#include <vector>

#include "engine/analysis/eigen_solver.hpp"
#include "engine/analysis/floating_system.hpp"
#include "engine/common/progress.hpp"

namespace scole {

using NodalVector = Eigen::Matrix<double, 6, 1>;

struct Mode {
  double eigenvalue = 0;    // (rad/s)^2
  double frequency_hz = 0;  // negative for an unstable mode: -sqrt(-lambda)/(2 pi)
  bool stable = true;
  std::vector<NodalVector> shape;  // per mesh node, body axes
  std::string description;         // derived from the shape
};

struct ModalOptions {
  EigenOptions eigen;
  bool free_orientation = true;      // solve for the equilibrium orientation (else hold `orientation`)
  int newton_iterations = 50;        // at most, for the free orientation (NumericalError without convergence)
  Matrix3d orientation = Matrix3d::Identity();
  bool condense_massless_ground = false;  // Guyan-condense a massless cable onto the joint
};

struct ModalResult {
  std::vector<Mode> modes;
  Eigen::VectorXd eigenvalues;  // as in `modes`, (rad/s)^2
  Eigen::MatrixXd vectors;      // the modes in x coordinates (Eq. 9a), X^T M X = I (Eq. 16)
  StaticState static_state;
  std::vector<NodalVector> deflection;  // static elastic deflection per mesh node
  Vector3d mass_center = Vector3d::Zero();  // deformed floating part, body frame (absolute)
  int dofs = 0;                         // size of the linear system
  double asymmetry = 0;                 // |K - K^T| / |K| before symmetrising
  EigenMethod method = EigenMethod::Dense;
  double assembly_ms = 0, static_ms = 0, eigen_ms = 0, total_ms = 0;
};

ModalResult modal_analysis(const FloatingSystem& system, const ModalOptions& opt, const ProgressFn& progress = {});

// Frequency in Hz of an eigenvalue, negative for lambda < 0.
double signed_frequency_hz(double eigenvalue);

}  // namespace scole
