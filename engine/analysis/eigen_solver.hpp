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
};

struct EigenResult {
  Eigen::VectorXd eigenvalues;  // ascending, (rad/s)^2
  Eigen::MatrixXd vectors;      // columns mass-normalised
  EigenMethod method_used = EigenMethod::Dense;
};

// K and M symmetric (the caller symmetrises K at an equilibrium). `condense` lists
// massless DOFs, removed by static (Guyan) condensation and recovered in the vectors.
EigenResult lowest_modes(const SparseMatrix& K, const SparseMatrix& M, const EigenOptions& opt,
                         const std::vector<int>& condense = {});

}  // namespace scole
