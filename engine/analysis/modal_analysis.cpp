#include "engine/analysis/modal_analysis.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include "engine/analysis/mode_description.hpp"
#include "engine/common/errors.hpp"

namespace scole {

namespace {
double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

int modal_dof_count(const LinearSystem& lin, const ModalOptions& opt, std::vector<int>* condensed) {
  std::vector<int> c;
  if (opt.condense_massless_ground)
    for (int i = 0; i < lin.n_ground; ++i) {
      // The joint's translations carry the body's mass; every other cable DOF is massless.
      if (std::abs(lin.M.coeff(i, i)) == 0.0) c.push_back(i);
    }
  const int n = lin.size() - static_cast<int>(c.size());
  if (condensed) *condensed = std::move(c);
  return n;
}

EnergyShare kinetic_energy_share(const FloatingSystem& system, const StaticState& st, const LinearSystem& lin, const Eigen::VectorXd& x) {
  EnergyShare e;
  const double total = x.dot(lin.M * x);
  if (!(total > 0)) return e;
  if (!system.has_body()) {
    e.ground = 1.0;
    return e;
  }
  e.ground = x.dot(lin.M_ground * x) / total;
  const Eigen::VectorXd dA = system.appendage_motion(st, x);
  e.appendage = dA.dot(system.appendage_mass() * dA) / total;
  e.body = std::max(0.0, 1.0 - e.ground - e.appendage);  // M = cable + shuttle + appendage blocks
  return e;
}

double signed_frequency_hz(double lambda) {
  const double f = std::sqrt(std::abs(lambda)) / (2.0 * kPi);
  return lambda < 0 ? -f : f;
}

ModalResult modal_analysis(const FloatingSystem& system, const ModalOptions& opt, const ProgressFn& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  ModalResult out;
  report_progress(progress, 0.05, "static equilibrium");
  auto t = std::chrono::steady_clock::now();
  out.static_state = opt.free_orientation ? system.solve_free(opt.orientation, opt.newton_iterations) : system.solve_held(opt.orientation);
  require_converged(out.static_state, "the modal analysis");  // modes about a non-equilibrium mean nothing
  out.static_ms = ms_since(t);
  out.deflection = system.nodal_deflection(out.static_state);
  if (system.has_body())
    out.mass_center = system.joint() + out.static_state.first_moment / system.floating_mass();

  report_progress(progress, 0.3, "assembly");
  t = std::chrono::steady_clock::now();
  const LinearSystem lin = system.linearize(out.static_state);
  out.dofs = lin.size();
  SparseMatrix Ks = SparseMatrix(0.5 * (lin.K + SparseMatrix(lin.K.transpose())));
  const double knorm = lin.K.norm();
  out.asymmetry = knorm > 0 ? (lin.K - SparseMatrix(lin.K.transpose())).norm() / knorm : 0.0;
  std::vector<int> condense;
  const int solvable = modal_dof_count(lin, opt, &condense);
  if (opt.eigen.count > solvable)
    throw InputError("count", std::to_string(opt.eigen.count) + " modes asked for, but the structure has " + std::to_string(solvable) +
                                  " degrees of freedom (at most " + std::to_string(solvable) + " modes)" +
                                  " - ask for fewer, or mesh the members finer");
  const double mnorm = lin.M.norm();
  out.rigid_threshold = mnorm > 0 ? kRigidModeTolerance * Ks.norm() / mnorm : 0.0;
  out.assembly_ms = ms_since(t);

  report_progress(progress, 0.5, "eigensolution");
  t = std::chrono::steady_clock::now();
  const EigenResult er = lowest_modes(Ks, lin.M, opt.eigen, condense);
  out.eigen_ms = ms_since(t);
  out.method = er.method_used;
  out.vectors = er.vectors;
  out.eigenvalues = er.eigenvalues;

  report_progress(progress, 0.9, "mode shapes");
  std::optional<ElementEnergyTable> energy_table;  // shared by the modes' descriptions
  if (opt.lab_descriptions) energy_table.emplace(system.mesh());
  for (int k = 0; k < out.eigenvalues.size(); ++k)
    if (std::abs(out.eigenvalues(k)) <= out.rigid_threshold) out.eigenvalues(k) = 0.0;  // round-off zero: rigid-body mode
  if (!opt.lab_descriptions) canonical_cluster_basis(system, out.static_state, out.eigenvalues, out.rigid_threshold, out.vectors);
  for (int k = 0; k < out.eigenvalues.size(); ++k) {
    Mode m;
    m.eigenvalue = out.eigenvalues(k);
    m.rigid = m.eigenvalue == 0.0;
    m.frequency_hz = signed_frequency_hz(m.eigenvalue);
    m.stable = m.eigenvalue >= 0.0;
    const Eigen::VectorXd x = out.vectors.col(k);
    m.shape = system.nodal_shape(out.static_state, x);
    m.description = opt.lab_descriptions ? describe_lab_mode(system, lin, x, m.eigenvalue, m.shape, &*energy_table)
                                         : describe_mode(system, lin, x, m.eigenvalue, m.shape);
    m.energy_share = kinetic_energy_share(system, out.static_state, lin, x);
    out.modes.push_back(std::move(m));
  }
  out.total_ms = ms_since(t0);
  report_progress(progress, 1.0, "done");
  return out;
}

}  // namespace scole
