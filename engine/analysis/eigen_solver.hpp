#pragma once
// Lowest modes of K x = lambda M x (Eq. 16: X^T M X = I, X^T K X = Lambda).
#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <functional>
#include <optional>
#include <vector>

#include "engine/fem/assembly.hpp"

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

// A sparse LDL^T factorisation that keeps its symbolic analysis (fill-reducing ordering and
// elimination tree) while the matrices it is given keep one sparsity pattern, as along a sweep.
// The numbers are those of a fresh Eigen::SimplicialLDLT (same ordering, same arithmetic).
class ReusableLdlt {
 public:
  // False when a pivot is zero (the matrix is singular).
  bool factorize(const SparseMatrix& A);
  const Eigen::SimplicialLDLT<SparseMatrix>& ldlt() const { return ldlt_; }
  int negative_pivots() const;  // = eigenvalues below 0 (Sylvester's law of inertia)

 private:
  bool same_pattern(const SparseMatrix& A) const;
  Eigen::SimplicialLDLT<SparseMatrix> ldlt_;
  std::vector<int> outer_, inner_;
  bool analysed_ = false;
};

// Factorisations kept from one call of refine_lowest_modes to the next (one per thread).
struct SubspaceWorkspace {
  ReusableLdlt shifted;  // K - shift M
  ReusableLdlt sturm;    // K - mu M, for the count of the eigenvalues below mu
};

struct SubspaceOptions {
  double shift = -1.0;        // (rad/s)^2, below the lowest eigenvalue wanted
  // On the true residual of the shift-inverted problem, |(K - shift M)^-1 M x - nu x|_M / |nu|
  // (nu = 1 / (theta - shift)). Its round-off floor is ~1e-10 on the lab; the Ritz values' error
  // is of the order of its square (Rayleigh-Ritz), so 1e-8 leaves them at round-off.
  double tolerance = 1e-8;
  int max_iterations = 12;
};

// The lowest modes of K x = lambda M x by shift-invert subspace iteration (Rayleigh-Ritz on the
// block) from `start` (n x p, e.g. the lowest modes of a neighbouring problem of a sweep, which
// makes a few iterations enough). `needed` says, from the current Ritz pairs (ascending), how
// many of the lowest must be converged (at most p - 1), or -1 when the block cannot give them.
// The answer is certified: each of the `needed` Ritz pairs passes the convergence test, and a
// Sturm count (the inertia of K - mu M, mu between the last needed Ritz value and the next)
// shows no eigenvalue below mu was missed. Returns the p Ritz pairs (the first `needed`
// converged; eigenvalues ascending, vectors mass-normalised), or nullopt when the block did not
// converge or the count disagrees (the caller then solves cold with lowest_modes).
std::optional<EigenResult> refine_lowest_modes(const SparseMatrix& K, const SparseMatrix& M, const Eigen::MatrixXd& start,
                                               const std::function<int(const EigenResult&)>& needed,
                                               const SubspaceOptions& opt, SubspaceWorkspace& ws);

}  // namespace scole
