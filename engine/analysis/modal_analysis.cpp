#include "engine/analysis/modal_analysis.hpp"

#include <chrono>
#include <cmath>

#include "engine/analysis/mode_description.hpp"

namespace scole {

namespace {
double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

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
  if (opt.condense_massless_ground)
    for (int i = 0; i < lin.n_ground; ++i) {
      // The joint's translations carry the body's mass; every other cable DOF is massless.
      if (std::abs(lin.M.coeff(i, i)) == 0.0) condense.push_back(i);
    }
  out.assembly_ms = ms_since(t);

  report_progress(progress, 0.5, "eigensolution");
  t = std::chrono::steady_clock::now();
  const EigenResult er = lowest_modes(Ks, lin.M, opt.eigen, condense);
  out.eigen_ms = ms_since(t);
  out.method = er.method_used;
  out.vectors = er.vectors;
  out.eigenvalues = er.eigenvalues;

  report_progress(progress, 0.9, "mode shapes");
  for (int k = 0; k < er.eigenvalues.size(); ++k) {
    Mode m;
    m.eigenvalue = er.eigenvalues(k);
    // Round-off zero: a rigid-body mode of a free or suspended structure.
    const double scale = std::max(1.0, std::abs(er.eigenvalues(er.eigenvalues.size() - 1)));
    if (std::abs(m.eigenvalue) < 1e-10 * scale) m.eigenvalue = out.eigenvalues(k) = 0.0;
    m.frequency_hz = signed_frequency_hz(m.eigenvalue);
    m.stable = m.eigenvalue >= 0.0;
    const Eigen::VectorXd x = er.vectors.col(k);
    m.shape = system.nodal_shape(out.static_state, x);
    m.description = describe_mode(system, lin, x, m.eigenvalue, m.shape);
    out.modes.push_back(std::move(m));
  }
  out.total_ms = ms_since(t0);
  report_progress(progress, 1.0, "done");
  return out;
}

}  // namespace scole
