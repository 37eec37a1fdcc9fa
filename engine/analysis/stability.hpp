#pragma once
// Stability of the suspended structure vs roll angle (paper Sec. IX.C, Figs. 9 and 10) and
// universal-joint placement (Eq. 13 used the other way round).
#include <vector>

#include "engine/analysis/floating_system.hpp"
#include "engine/common/progress.hpp"

namespace scole {

struct StabilityOptions {
  double roll_from_deg = -90, roll_to_deg = 90, step_deg = 1;
  int count = 3;                 // lowest eigenvalues reported per angle (at most 3)
  bool bending = true;           // also the first two appendage bending frequencies (Fig. 9)
  Vector3d axis = Vector3d::UnitX();  // rotation axis in body axes (roll = x_O)
  // Appendage stiffness of the stability matrix (floating_system.hpp); the bending frequencies
  // (Fig. 9) always come from the preloaded dynamic model.
  StabilityStiffness stiffness = StabilityStiffness::Preloaded;
};

struct StabilityPoint {
  double roll_deg = 0;
  std::vector<double> eigenvalues;  // ascending (rad/s)^2: quasi-static reduction onto the shuttle rotations
  double bending_hz[2] = {0, 0};
  bool stable = true;
  Vector3d holding_moment = Vector3d::Zero();  // body axes, ft lb
};

struct StabilityResult {
  std::vector<StabilityPoint> points;
  std::vector<std::pair<double, double>> stable_ranges_deg;
};

// Quasi-static (Guyan) reduction of the held structure onto beta: K_red = Eq. 13b with q
// condensed out, M_red the matching reduced inertia. Eigenvalues of M_red^-1 K_red, ascending
// by real part (one is the free yaw about the cable, zero up to round-off).
std::vector<double> rotational_eigenvalues(const FloatingSystem& fs, const StaticState& st,
                                          StabilityStiffness reading = StabilityStiffness::Preloaded);
std::vector<double> rotational_eigenvalues(const LinearSystem& lin);

StabilityResult stability_sweep(const FloatingSystem& fs, const StabilityOptions& opt, const ProgressFn& progress = {});

struct JointProposal {
  Vector3d mass_center;       // deformed mass centre at the desired orientation (body axes)
  Vector3d gravity_direction; // unit, body axes
  double critical_margin = 0; // joint must be at least this far above the mass centre (ft)
  Vector3d joint;             // the proposed joint: margin above the mass centre along -g
  double margin = 0;
};

// The joint location (on the vertical through the deformed mass centre) that makes
// `orientation` a stable equilibrium, `margin` ft above the mass centre (raised to the
// critical margin plus `min_excess` if that is larger); the critical margin on `reading`'s
// stability matrix.
JointProposal place_joint(const FloatingSystem& fs, const Matrix3d& orientation, double margin, double min_excess = 1e-4,
                          StabilityStiffness reading = StabilityStiffness::Preloaded);

}  // namespace scole
