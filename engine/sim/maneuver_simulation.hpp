#pragma once
// The 20-deg roll maneuver of the laboratory structure (Sec. IX.D, Figs. 12-16): the
// minimum-time rigid maneuver (Eq. 19 actuators) drives the quasimodal equations (Eq. 14),
// with optional gravity correction, open-loop shape control and modal vibration control
// (natural control / IMSC, pole placement, uniform damping; Eqs. 20-32), integrated by CVODE.
// The quasimodal model is the const plant, shared by runs; a run (engine/sim/maneuver_run.hpp)
// holds the per-run contributions and the preallocated workspace of the right-hand side.
#include <Eigen/Dense>
#include <optional>
#include <string>
#include <vector>

#include "engine/common/progress.hpp"
#include "engine/control/gain_schedule.hpp"
#include "engine/maneuver/min_time.hpp"
#include "engine/common/geometry.hpp"
#include "engine/sim/actuators.hpp"
#include "engine/sim/maneuver_summary.hpp"
#include "engine/sim/ode_integrator.hpp"
#include "engine/sim/quasimodal_model.hpp"

namespace scole {

enum class ManeuverActuation {
  Shuttle,     // the maneuver moment (Eq. 7) acts on the shuttle only (the paper's Fig. 12 runs)
  Distributed  // Eq. 12: forces proportional to the rigid rotation field cancel the inertial loads
};

// A law is one file in engine/sim/control_laws/ and one line in its registry
// (engine/sim/control_laws/registry.cpp).
enum class FeedbackLaw {
  None,
  Natural,         // IMSC, Eq. 24 (modal, distributed actuators and sensors)
  PolePlacement,   // Eq. 29 (modal)
  UniformDamping,  // Eq. 32 (modal, the same gains for every mode)
  Decentralized    // Eq. 34: each collocated actuator/sensor pair on its own, Eq. 32's gains
};

struct FeedbackSpec {
  FeedbackLaw law = FeedbackLaw::None;
  int controlled_modes = 9;   // the lowest modes get feedback (the paper: nine)
  int rigid_body_modes = 5;   // the lowest modes the paper calls rigid-body (the appendage moves rigidly)
  // Natural control (Eq. 24): Q_r = diag(q_r, 1, 0), q_r = q w_r^2 for elastic modes, q for rigid-body ones.
  double R = 0.01, q = 1.0;
  std::optional<GainSchedule> schedule;  // Fig. 16: R lowered from t_start (natural control only)
  double rho = -1.0;                      // pole placement / uniform damping decay rate, 1/s (< 0)
  double gamma = -20.0;                   // pole placement: real pole, 1/s (< 0; gamma = a is uniform damping)
  std::vector<Actuator> actuators = paper_actuators();  // decentralized control only
};

struct ManeuverSimulationSpec {
  MinTimeManeuverSpec plan;        // angle, M_max, a, b, ...; the inertia is taken from the model
  ManeuverActuation actuation = ManeuverActuation::Shuttle;
  bool gravity_correction = false; // maneuver moments include the rigid-body gravity torque (Fig. 12a)
  bool shape_control = false;      // open-loop distributed force opposing gravity (Figs. 14, 15)
  // What shape control keeps: the undeformed structure (the paper's "total structural shape
  // control": the whole gravity load cancelled, so the premaneuver static deflection is driven
  // out too) or the premaneuver static configuration (only the change of the load cancelled).
  enum class ShapeReference { Undeformed, Premaneuver } shape_reference = ShapeReference::Undeformed;
  bool time_varying_terms = true;  // Gbar(t), Kbar(t) of Eq. 17 (off: the constant premaneuver model)
  // How the modal actuators and sensors of shape control and the modal laws are realized (Fig. 16):
  // Distributed: modal forces and modal measurements as such (the paper's Figs. 12-15);
  // Discrete: through the collocated actuator/sensor pairs `feedback.actuators` (the paper's list):
  // a modal command f_c becomes actuator commands F_c = B^+ f_c (least squares, B = X^T b the
  // influence matrix, k x n), realizing B B^+ f_c; the laws see the modal estimates from the
  // sensors s = B^T u, u_est = (B^T)^+ s. Both are the projection P = B B^+ onto range(B): exact
  // when rank B = k (the 19 pairs and 12 modes), spillover into the rest otherwise.
  enum class ActuatorRealization { Distributed, Discrete } realization = ActuatorRealization::Distributed;
  FeedbackSpec feedback;
  double duration = 8.0;           // s
  double output_dt = 0.02;         // s
  OdeOptions ode;
  // Record each term's power at the output samples (ManeuverHistory::power): the energy balance
  // dE/dt = sum of the powers, term by term. Costs one extra evaluation per sample.
  bool record_power = false;
};

struct ManeuverHistory {
  std::vector<double> t, theta;            // s; commanded angle, rad
  // The vibration energy (Figs. 13-16): kinetic plus strain energy of the perturbation from the
  // moving quasi-static equilibrium u_qs(t) (ManeuverRun::reference: the static shape at the
  // current attitude, the shuttle held there, under the open-loop loads as applied),
  // sum over modes of (e'^2 + lambda e^2)/2 with e = u - u_qs, ft lb; zero at rest before the maneuver.
  std::vector<double> energy;
  Eigen::MatrixXd modal_energy;            // the same per mode, modes x samples
  // The energy measured from the undeformed structure, sum of (u'^2 + lambda u^2)/2: it starts
  // at the static deflection's energy (its powers: `power`).
  std::vector<double> energy_from_undeformed;
  Eigen::MatrixXd modal_energy_from_undeformed;  // modes x samples
  std::vector<double> kinetic_energy;      // |u'|^2 / 2, the vibration's share, ft lb
  // Discrete realization only: the vibration energy of the modes without feedback (those above
  // controlled_modes): the spillover, ft lb; and the rank of the influence matrix B.
  std::vector<double> uncontrolled_energy;
  int actuator_rank = 0;
  Eigen::MatrixXd u;                       // modal coordinates from the undeformed structure, modes x samples
  Eigen::MatrixXd hub_rotation;            // antenna hub rotation from the undeformed, body axes, rad; 3 x samples
  Eigen::MatrixXd shuttle_moment;          // maneuver + the shuttle's share of the control force, ft lb
  Eigen::MatrixXd maneuver_moment;         // maneuver moment alone (incl. gravity correction), ft lb
  std::vector<double> modal_effort;        // cumulative integral of |f|^2 dt, f the modal control force
  std::vector<double> R;                   // natural-control weight in force (empty without it)
  std::vector<std::array<double, 3>> gains;  // per controlled mode at the end: g1, g2, g3
  double maneuver_end = 0;                 // s
  OdeStats stats;
  // With record_power: the power of each term (ft lb/s; names in power_terms), terms x samples.
  // Their sum is dE/dt of `energy_from_undeformed`: the actuators' outputs, the gravity load, each contribution
  // that loads the structure, and the time-varying plant terms (Gbar, Kbar, follower stiffness).
  std::vector<std::string> power_terms;
  Eigen::MatrixXd power;
};

struct ManeuverResult {
  ManeuverHistory history;
  ManeuverSummary summary;
};

// Throws InputError for a bad spec and Cancelled when `progress` says so; an integration that
// fails returns summary.termination = Failed (with the history up to there).
ManeuverResult simulate_maneuver(const QuasimodalModel& model, const ManeuverSimulationSpec& spec,
                                 const ProgressFn& progress = {});

// The summary of a (possibly partial) history; `output_dt` as simulated.
ManeuverSummary summarize_maneuver(const QuasimodalModel& model, const ManeuverHistory& h, double output_dt);

}  // namespace scole
