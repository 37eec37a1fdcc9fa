#include "engine/analysis/eigen_solver.hpp"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>
#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/MatOp/SymShiftInvert.h>
#include <Spectra/SymGEigsShiftSolver.h>
#include <algorithm>
#include <numeric>

#include "engine/common/errors.hpp"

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
// as Spectra's built-in SymShiftInvert, which uses a general sparse LU.
class LdltShiftInvert {
 public:
  using Scalar = double;
  LdltShiftInvert(const SparseMatrix& K, const SparseMatrix& M) : K_(K), M_(M) {}
  Eigen::Index rows() const { return K_.rows(); }
  Eigen::Index cols() const { return K_.cols(); }
  void set_shift(double sigma) {
    ldlt_.compute(SparseMatrix(K_ - sigma * M_));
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
  Eigen::SimplicialLDLT<SparseMatrix> ldlt_;
};

EigenResult shift_invert_modes(const SparseMatrix& K, const SparseMatrix& M, int count, double shift) {
  using Op = LdltShiftInvert;
  using BOp = Spectra::SparseSymMatProd<double>;
  Op op(K, M);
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

bool ReusableLdlt::same_pattern(const SparseMatrix& A) const {
  if (!analysed_ || !A.isCompressed() || static_cast<size_t>(A.outerSize()) + 1 != outer_.size() ||
      static_cast<size_t>(A.nonZeros()) != inner_.size())
    return false;
  return std::equal(outer_.begin(), outer_.end(), A.outerIndexPtr()) && std::equal(inner_.begin(), inner_.end(), A.innerIndexPtr());
}

bool ReusableLdlt::factorize(const SparseMatrix& A) {
  if (!same_pattern(A)) {
    ldlt_.analyzePattern(A);
    analysed_ = A.isCompressed();
    if (analysed_) {
      outer_.assign(A.outerIndexPtr(), A.outerIndexPtr() + A.outerSize() + 1);
      inner_.assign(A.innerIndexPtr(), A.innerIndexPtr() + A.nonZeros());
    }
  }
  ldlt_.factorize(A);
  return ldlt_.info() == Eigen::Success;
}

int ReusableLdlt::negative_pivots() const { return static_cast<int>((ldlt_.vectorD().array() < 0.0).count()); }

std::optional<EigenResult> refine_lowest_modes(const SparseMatrix& K, const SparseMatrix& M, const Eigen::MatrixXd& start,
                                               const std::function<int(const EigenResult&)>& needed,
                                               const SubspaceOptions& opt, SubspaceWorkspace& ws) {
  const int n = static_cast<int>(K.rows()), p = static_cast<int>(start.cols());
  if (p < 2 || start.rows() != n || !start.allFinite()) return std::nullopt;
  if (!ws.shifted.factorize(SparseMatrix(K - opt.shift * M))) return std::nullopt;
  const Eigen::SimplicialLDLT<SparseMatrix>& F = ws.shifted.ldlt();
  EigenResult r;
  r.method_used = EigenMethod::ShiftInvert;
  r.vectors = start;
  int need = -1;
  bool converged = false;
  for (int it = 0; it <= opt.max_iterations && !converged; ++it) {
    const Eigen::MatrixXd MX = M * r.vectors;
    Eigen::MatrixXd Y = F.solve(MX);  // (K - shift M)^-1 M X
    if (!Y.allFinite()) return std::nullopt;
    Eigen::MatrixXd MY = M * Y;
    if (need > 0) {  // are the Ritz pairs of X converged? Residual of the shift-inverted problem.
      converged = true;
      for (int i = 0; i < need && converged; ++i) {
        const double nu = 1.0 / (r.eigenvalues(i) - opt.shift);
        const double res2 = (Y.col(i) - nu * r.vectors.col(i)).dot(MY.col(i) - nu * MX.col(i));
        converged = std::sqrt(std::max(0.0, res2)) <= opt.tolerance * std::abs(nu);
      }
    }
    // Rayleigh-Ritz on span(Y), its columns scaled to unit length first (conditioning).
    for (int j = 0; j < p; ++j) {
      const double nj = Y.col(j).norm();
      if (!(nj > 0)) return std::nullopt;
      Y.col(j) /= nj;
      MY.col(j) /= nj;
    }
    Eigen::MatrixXd Mp = Y.transpose() * MY;
    Mp = 0.5 * (Mp + Mp.transpose()).eval();
    Eigen::MatrixXd Kp = Y.transpose() * (K * Y);
    Kp = 0.5 * (Kp + Kp.transpose()).eval();
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(Kp, Mp);
    if (es.info() != Eigen::Success) return std::nullopt;
    r.eigenvalues = es.eigenvalues();
    r.vectors = Y * es.eigenvectors();  // X^T M X = I
    const int now = needed(r);
    if (now < 1 || now >= p) return std::nullopt;
    if (converged && now != need) converged = false;  // the selection moved: iterate on
    need = now;
  }
  if (!converged) return std::nullopt;
  // Sturm count: exactly `need` eigenvalues below mu, so none was missed below the last one kept.
  const double lo = r.eigenvalues(need - 1), hi = r.eigenvalues(need);
  if (!(hi - lo > 1e-6 * (std::abs(hi) + std::abs(opt.shift)))) return std::nullopt;  // too close to separate reliably
  const double mu = 0.5 * (lo + hi);
  if (!ws.sturm.factorize(SparseMatrix(K - mu * M))) return std::nullopt;
  if (ws.sturm.negative_pivots() != need) return std::nullopt;
  return r;
}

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
  EigenResult r = method == EigenMethod::Dense ? dense_modes(Kr, Mr, count) : shift_invert_modes(Kr, Mr, count, opt.shift);

  if (cond.empty()) return r;
  EigenResult full = r;
  full.vectors = Eigen::MatrixXd::Zero(n, r.vectors.cols());
  for (size_t i = 0; i < keep.size(); ++i) full.vectors.row(keep[i]) = r.vectors.row(i);
  const Eigen::MatrixXd xc = recover * r.vectors;
  for (size_t i = 0; i < cond.size(); ++i) full.vectors.row(cond[i]) = xc.row(i);
  return full;
}

}  // namespace scole
