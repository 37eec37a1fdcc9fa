#include "engine/control/riccati.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Jacobi>
#include <cmath>
#include <complex>
#include <limits>
#include <string>

#include "engine/common/errors.hpp"

namespace scole {

namespace {

using Eigen::Index;
using Eigen::MatrixXcd;
using Eigen::MatrixXd;
using cd = std::complex<double>;
constexpr double kEps = std::numeric_limits<double>::epsilon();

void check_matrix(const MatrixXd& M, Index rows, Index cols, const char* field) {
  if (M.rows() != rows || M.cols() != cols)
    throw InputError(field, "must be " + std::to_string(rows) + " x " + std::to_string(cols));
  if (!M.allFinite()) throw InputError(field, "entries must be finite");
}

bool symmetric(const MatrixXd& M) { return (M - M.transpose()).norm() <= 1e-12 * M.norm(); }

// Swaps the adjacent diagonal entries k, k+1 of the upper-triangular T = U^H H U with one
// Givens rotation whose first column is the eigenvector of t22 in the 2x2 block (LAPACK ztrexc).
void swap_adjacent(MatrixXcd& T, MatrixXcd& U, Index k) {
  const cd t11 = T(k, k), t22 = T(k + 1, k + 1);
  Eigen::JacobiRotation<cd> G;
  G.makeGivens(T(k, k + 1), t22 - t11);  // G^H (t12, t22 - t11) = (r, 0)
  T.applyOnTheLeft(k, k + 1, G.adjoint());
  T.applyOnTheRight(k, k + 1, G);
  U.applyOnTheRight(k, k + 1, G);
  T(k, k) = t22;
  T(k + 1, k + 1) = t11;
  T(k + 1, k) = 0;
}

}  // namespace

MatrixXd solve_care(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q, const MatrixXd& R) {
  const Index n = A.rows(), m = B.cols();
  if (n == 0) throw InputError("A", "must be a non-empty square matrix");
  check_matrix(A, n, n, "A");
  if (m == 0) throw InputError("B", "must have at least one column");
  check_matrix(B, n, m, "B");
  check_matrix(Q, n, n, "Q");
  check_matrix(R, m, m, "R");
  if (!symmetric(Q)) throw InputError("Q", "must be symmetric");
  if (Eigen::SelfAdjointEigenSolver<MatrixXd>(Q, Eigen::EigenvaluesOnly).eigenvalues().minCoeff() < -1e-12 * Q.norm())
    throw InputError("Q", "must be positive semidefinite");
  const Eigen::LLT<MatrixXd> llt(R);
  if (!symmetric(R) || llt.info() != Eigen::Success) throw InputError("R", "must be symmetric positive definite");

  const MatrixXd G = B * llt.solve(B.transpose());  // B R^-1 B^T
  MatrixXd H(2 * n, 2 * n);
  H << A, -G, -Q, -A.transpose();
  const double h_norm = H.norm();

  Eigen::ComplexSchur<MatrixXcd> schur(H.cast<cd>());
  if (schur.info() != Eigen::Success) throw NumericalError("Riccati: Schur decomposition of the Hamiltonian failed");
  MatrixXcd T = schur.matrixT(), U = schur.matrixU();
  // Hamiltonian eigenvalues come in pairs (s, -s); a pair on the imaginary axis means no
  // stabilizing solution. The test is relative to each eigenvalue (sqrt(eps): a defective axis
  // pair splits by O(sqrt(eps))) plus round-off of the whole matrix: a tolerance scaled by |H|
  // alone rejected well-posed modal problems whose |H| is dominated by a w^2 or 1/R (|H| ~ 1e8).
  for (Index j = 0; j < 2 * n; ++j)
    if (std::abs(T(j, j).real()) <= 1e3 * kEps * h_norm + std::sqrt(kEps) * std::abs(T(j, j)))
      throw NumericalError("Riccati: Hamiltonian eigenvalue on the imaginary axis (a mode that is uncontrollable "
                           "or unobserved by Q lies on the axis); no stabilizing solution");
  Index stable = 0;
  for (Index j = 0; j < 2 * n; ++j) {
    if (T(j, j).real() > 0) continue;
    for (Index k = j; k > stable; --k) swap_adjacent(T, U, k - 1);
    ++stable;
  }
  if (stable != n) throw NumericalError("Riccati: stable subspace of the Hamiltonian has the wrong dimension");

  // Stable invariant subspace span [X1; X2]; X1 singular <=> (A, B) not stabilizable.
  const MatrixXcd X1 = U.topLeftCorner(n, n), X2 = U.bottomLeftCorner(n, n);
  const auto sv = X1.jacobiSvd().singularValues();
  if (sv(n - 1) <= 10 * static_cast<double>(n) * kEps)
    throw NumericalError("Riccati: (A, B) is not stabilizable (singular X1)");
  const MatrixXd Pc = X1.transpose().fullPivLu().solve(X2.transpose()).transpose().real();
  const MatrixXd P = 0.5 * (Pc + Pc.transpose());

  // Verify: relative residual, with an absolute floor for the exact solution P = 0 (Q = 0,
  // A stable) where round-off in P cannot be small relative to ||P||.
  const MatrixXd res = A.transpose() * P + P * A - P * G * P + Q;
  const double scale = Q.norm() + 2 * A.norm() * P.norm() + G.norm() * P.squaredNorm();
  if (!(res.norm() <= 1e-8 * scale + 1e-13 * h_norm))
    throw NumericalError("Riccati: residual check failed (relative residual " + std::to_string(res.norm() / scale) + ")");
  const Eigen::VectorXcd cl = Eigen::EigenSolver<MatrixXd>(A - G * P, false).eigenvalues();
  if (!(cl.real().maxCoeff() < 0)) throw NumericalError("Riccati: closed loop A - B R^-1 B^T P is not Hurwitz");
  return P;
}

}  // namespace scole
