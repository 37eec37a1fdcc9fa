#pragma once
// Continuous algebraic Riccati equation for the modal LQR designs (paper Sec. VII, Eqs. 23-24).
#include <Eigen/Dense>

namespace scole {

// Stabilizing solution P = P^T of A^T P + P A - P B R^-1 B^T P + Q = 0 for a small dense
// system (A n x n, B n x m, Q n x n symmetric PSD, R m x m symmetric PD).
// Method: ordered complex Schur form of the Hamiltonian (Laub), P = X2 X1^-1, symmetrized.
// Throws InputError (field "A", "B", "Q" or "R") for bad shapes/values, NumericalError if no
// stabilizing solution exists (Hamiltonian eigenvalues on the imaginary axis, X1 singular, i.e.
// (A, B) not stabilizable or (Q, A) with unobservable modes on the axis), or if the residual
// or the Hurwitz check of A - B R^-1 B^T P fails.
Eigen::MatrixXd solve_care(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                           const Eigen::MatrixXd& R);

}  // namespace scole
