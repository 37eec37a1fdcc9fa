#include "engine/analysis/eigen_solver.hpp"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>
#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/MatOp/SymShiftInvert.h>
#include <Spectra/SymGEigsShiftSolver.h>
#include <algorithm>
#include <cstring>
#include <numeric>

#include "engine/common/errors.hpp"
#include "engine/fem/lower_symmetric_product.hpp"

namespace scole {

namespace {

EigenResult dense_modes(const SparseMatrix& K, const SparseMatrix& M, int count) {
  const Eigen::MatrixXd Kd(K), Md(M);
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(Kd, Md);
  if (es.info() != Eigen::Success) throw NumericalError("dense eigensolver failed (is the mass matrix positive definite?)");
  EigenResult r;
  const int n = std::min<int>(count, K.rows());
  r.eigenvalues = es.eigenvalues().head(n);
  r.vectors = es.eigenvectors().leftCols(n);
  r.method_used = EigenMethod::Dense;
  return r;
}

// (K - sigma M)^-1 by a sparse LDL^T factorisation: K - sigma M is symmetric, and positive
// definite for a stable structure with sigma below its lowest eigenvalue. About twice as fast
// as Spectra's built-in SymShiftInvert, which uses a general sparse LU. With an analysis cache
// (a sweep's), the AMD ordering of a pattern seen before is reused: the same numbers.
class LdltShiftInvert {
 public:
  using Scalar = double;
  LdltShiftInvert(const SparseMatrix& K, const SparseMatrix& M, const LdltAnalysisCache* cache) : K_(K), M_(M), cache_(cache) {}
  Eigen::Index rows() const { return K_.rows(); }
  Eigen::Index cols() const { return K_.cols(); }
  void set_shift(double sigma) {
    const SparseMatrix A = K_ - sigma * M_;
    if (cache_) cache_->factorize(A, ldlt_);
    else ldlt_.compute(A);
    if (ldlt_.info() != Eigen::Success) throw NumericalError("shift-invert: K - sigma M is singular");
  }
  void perform_op(const double* x_in, double* y_out) const {
    Eigen::Map<const Eigen::VectorXd> x(x_in, K_.rows());
    Eigen::Map<Eigen::VectorXd> y(y_out, K_.rows());
    y = ldlt_.solve(x);
  }

 private:
  const SparseMatrix& K_;
  const SparseMatrix& M_;
  const LdltAnalysisCache* cache_;
  PatternLdlt ldlt_;
};

EigenResult shift_invert_modes(const SparseMatrix& K, const SparseMatrix& M, int count, double shift, const LdltAnalysisCache* cache) {
  using Op = LdltShiftInvert;
  using BOp = LowerSymmetricProduct;
  Op op(K, M, cache);
  BOp bop(M);
  const int n = static_cast<int>(K.rows());
  const int ncv = std::min(n, std::max(count + 10, 2 * count));
  Spectra::SymGEigsShiftSolver<Op, BOp, Spectra::GEigsMode::ShiftInvert> solver(op, bop, count, ncv, shift);
  solver.init();
  solver.compute(Spectra::SortRule::LargestMagn, 1000, 1e-11);
  if (solver.info() != Spectra::CompInfo::Successful) throw NumericalError("shift-invert eigensolver did not converge");
  EigenResult r;
  Eigen::VectorXd lam = solver.eigenvalues();
  Eigen::MatrixXd vec = solver.eigenvectors();
  std::vector<int> order(lam.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return lam(a) < lam(b); });
  r.eigenvalues.resize(lam.size());
  r.vectors.resize(vec.rows(), lam.size());
  for (size_t i = 0; i < order.size(); ++i) {
    r.eigenvalues(i) = lam(order[i]);
    r.vectors.col(i) = vec.col(order[i]);
  }
  r.method_used = EigenMethod::ShiftInvert;
  return r;
}

}  // namespace

EigenResult lowest_modes(const SparseMatrix& K, const SparseMatrix& M, const EigenOptions& opt, const std::vector<int>& condense) {
  const int n = static_cast<int>(K.rows());
  if (n == 0) throw InputError("", "the model has no free degrees of freedom");
  std::vector<char> is_c(n, 0);
  for (int c : condense) is_c[c] = 1;
  std::vector<int> keep, cond;
  for (int i = 0; i < n; ++i) (is_c[i] ? cond : keep).push_back(i);

  // Reduced matrices (Guyan): K* = Krr - Krc Kcc^-1 Kcr, M* = Mrr (massless c).
  SparseMatrix Kr, Mr;
  Eigen::MatrixXd recover;  // x_c = recover * x_r
  if (cond.empty()) {
    Kr = K;
    Mr = M;
  } else {
    const SparseMatrix Kcc = submatrix(K, cond, cond), Kcr = submatrix(K, cond, keep);
    Eigen::SparseLU<SparseMatrix> lu(Kcc);
    if (lu.info() != Eigen::Success) throw NumericalError("massless DOFs have a singular stiffness");
    recover = -lu.solve(Eigen::MatrixXd(Kcr));
    Kr = submatrix(K, keep, keep) + SparseMatrix((Eigen::MatrixXd(Kcr).transpose() * recover).sparseView(1e-300, 1));
    Mr = submatrix(M, keep, keep);
  }

  const int nr = static_cast<int>(Kr.rows());
  const int count = std::min(opt.count, nr);
  EigenMethod method = opt.method;
  if (method == EigenMethod::Auto) method = (nr > 3 * count + 40) ? EigenMethod::ShiftInvert : EigenMethod::Dense;
  if (method == EigenMethod::ShiftInvert && nr <= count + 1) method = EigenMethod::Dense;
  EigenResult r = method == EigenMethod::Dense ? dense_modes(Kr, Mr, count) : shift_invert_modes(Kr, Mr, count, opt.shift, opt.analysis_cache);

  if (cond.empty()) return r;
  EigenResult full = r;
  full.vectors = Eigen::MatrixXd::Zero(n, r.vectors.cols());
  for (size_t i = 0; i < keep.size(); ++i) full.vectors.row(keep[i]) = r.vectors.row(i);
  const Eigen::MatrixXd xc = recover * r.vectors;
  for (size_t i = 0; i < cond.size(); ++i) full.vectors.row(cond[i]) = xc.row(i);
  return full;
}

}  // namespace scole
