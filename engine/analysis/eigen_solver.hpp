#pragma once
// Lowest modes of K x = lambda M x (Eq. 16: X^T M X = I, X^T K X = Lambda).
#include <Eigen/Dense>
#include <vector>

#include "engine/fem/assembly.hpp"
#include "engine/fem/ldlt_analysis_cache.hpp"

namespace scole {

enum class EigenMethod {
  Auto,         // shift-invert Lanczos (Spectra) when the problem is large enough, else dense
  ShiftInvert,  // Spectra SymGEigsShiftSolver, sparse LU of K - sigma M
  Dense         // Eigen GeneralizedSelfAdjointEigenSolver on the full matrices
};

struct EigenOptions {
  int count = 20;
  EigenMethod method = EigenMethod::Auto;
  double shift = -0.1;  // (rad/s)^2; below the lowest eigenvalue of a stable structure
  // Optional workspace: symbolic analyses of K - shift M shared by the solves of a sweep (the
  // same numbers; engine/fem/ldlt_analysis_cache.hpp). Not owned.
  const LdltAnalysisCache* analysis_cache = nullptr;
  // Shift-invert by the engine's own Lanczos (full M-reorthogonalisation, one solve and one
  // product with M per step, no restart; eigen_solver.cpp) instead of Spectra's implicitly
  // restarted one, which remains the fallback when it needs more than 3 count + 30 steps. The
  // same eigenpairs to the same test (tolerance 1e-11 on the Ritz residual), at round-off.
  bool own_lanczos = false;
};

struct EigenResult {
  Eigen::VectorXd eigenvalues;  // ascending, (rad/s)^2
  Eigen::MatrixXd vectors;      // columns mass-normalised
  EigenMethod method_used = EigenMethod::Dense;
  int operations = 0;  // shift-invert operator applications (0 for dense)
};

// K and M symmetric (the caller symmetrises K at an equilibrium). `condense` lists
// massless DOFs, removed by static (Guyan) condensation and recovered in the vectors.
EigenResult lowest_modes(const SparseMatrix& K, const SparseMatrix& M, const EigenOptions& opt,
                         const std::vector<int>& condense = {});

// The same for the symmetric part (K + K^T)/2 of a K that may be unsymmetric (no condensation):
// with own_lanczos, K - sigma M is assembled straight into the factorisation's storage
// (ShiftedPencilPlan, bit-identical factors) without forming (K + K^T)/2; otherwise, or when
// the own Lanczos does not converge, lowest_modes((K + K^T)/2, M, opt).
EigenResult lowest_modes_of_symmetric_part(const SparseMatrix& K, const SparseMatrix& M, const EigenOptions& opt);

}  // namespace scole
