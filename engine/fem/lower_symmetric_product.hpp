#pragma once
// y = M x for a symmetric sparse M held as its lower triangle: the B operator of the shift-invert
// eigensolver (engine/analysis/eigen_solver.cpp), with Spectra's operator interface.
#include <Eigen/Sparse>
#include <algorithm>
#include <cstring>

#include "engine/fem/assembly.hpp"

namespace scole {

// The B operator (y = M x) of the generalized problem, as Spectra's SparseSymMatProd<Lower>
// computes it, but faster with the same arithmetic:
// - it holds only M's lower triangle: Eigen's self-adjoint product over a full column-major
//   matrix steps over the upper entries of each column one by one before using the lower ones,
//   so the stored upper half only costs time (the products are bit-identical);
// - Spectra asks for B x of the same x several times in a row (an inner product, then the norm
//   and the orthogonalisation of the same residual): the last product is kept and returned when
//   the input is bitwise the one before (a third of the products on the lab).
class LowerSymmetricProduct {
 public:
  using Scalar = double;
  explicit LowerSymmetricProduct(const SparseMatrix& M) : lower_(M.triangularView<Eigen::Lower>()), last_in_(M.rows()), last_out_(M.rows()) {
    lower_.makeCompressed();
  }
  // From M's lower triangle itself (compressed), e.g. ShiftedPencilPlan::lower_mass.
  struct FromLower {};
  LowerSymmetricProduct(SparseMatrix lower, FromLower) : lower_(std::move(lower)), last_in_(lower_.rows()), last_out_(lower_.rows()) {
    lower_.makeCompressed();
  }
  Eigen::Index rows() const { return lower_.rows(); }
  Eigen::Index cols() const { return lower_.cols(); }
  void perform_op(const double* x_in, double* y_out) const {
    const Eigen::Index n = lower_.rows();
    if (valid_ && std::memcmp(x_in, last_in_.data(), n * sizeof(double)) == 0) {
      std::memcpy(y_out, last_out_.data(), n * sizeof(double));
      return;
    }
    lower_product(x_in, y_out);
    std::memcpy(last_in_.data(), x_in, n * sizeof(double));
    std::memcpy(last_out_.data(), y_out, n * sizeof(double));
    valid_ = true;
  }
  // y = M x, exactly as Eigen's `lower.selfadjointView<Lower>() * x` (SparseSelfAdjointView.h,
  // sparse_selfadjoint_time_dense_product for a column-major lower triangle): y = 0; for each
  // column j the diagonal term, then the column's entries below it scattered into y and
  // gathered into one sum added to y_j. The same operations in the same order, without the
  // evaluator's per-entry overhead (a third of the instructions).
  void lower_product(const double* x, double* y) const {
    const int n = static_cast<int>(lower_.rows());
    const int* outer = lower_.outerIndexPtr();
    const int* inner = lower_.innerIndexPtr();
    const double* value = lower_.valuePtr();
    std::fill(y, y + n, 0.0);
    for (int j = 0; j < n; ++j) {
      int p = outer[j];
      const int end = outer[j + 1];
      if (p < end && inner[p] == j) y[j] += value[p++] * x[j];
      const double xj = x[j];
      double sum = 0.0;
      for (; p < end; ++p) {
        sum += value[p] * x[inner[p]];
        y[inner[p]] += value[p] * xj;
      }
      y[j] += sum;
    }
  }
  // Spectra's SymGEigsShiftSolver uses only perform_op of its B operator; these complete the
  // interface SparseSymMatProd offers.
  Eigen::MatrixXd operator*(const Eigen::Ref<const Eigen::MatrixXd>& X) const { return lower_.selfadjointView<Eigen::Lower>() * X; }
  double operator()(Eigen::Index i, Eigen::Index j) const { return i >= j ? lower_.coeff(i, j) : lower_.coeff(j, i); }

 private:
  SparseMatrix lower_;
  mutable Eigen::VectorXd last_in_, last_out_;
  mutable bool valid_ = false;
};

}  // namespace scole
