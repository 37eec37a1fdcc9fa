#include "engine/analysis/eigen_solver.hpp"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>
#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/MatOp/SymShiftInvert.h>
#include <Spectra/SymGEigsShiftSolver.h>
#include <Spectra/Util/SimpleRandom.h>
#include <limits>
#include <optional>
#include <algorithm>
#include <cstring>
#include <numeric>

#include "engine/common/errors.hpp"
#include "engine/fem/lower_symmetric_product.hpp"

namespace scole {

namespace {

constexpr double kTolerance = 1e-11;  // Ritz residual relative to |theta| (Spectra's test)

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
  // y = ldlt.solve(x), bit-identical (engine/fem/ldlt_analysis_cache.hpp).
  void perform_op(const double* x_in, double* y_out) const {
    work_.resize(K_.rows());
    ldlt_.solve_into(x_in, y_out, work_.data());
  }
  const PatternLdlt& factor() const { return ldlt_; }

 private:
  const SparseMatrix& K_;
  const SparseMatrix& M_;
  const LdltAnalysisCache* cache_;
  PatternLdlt ldlt_;
  mutable std::vector<double> work_;
};

// Lanczos for the `count` largest-magnitude eigenvalues theta of the shift-invert operator
// A = (K - sigma M)^-1 M, self-adjoint in the M inner product, i.e. the eigenvalues
// lambda = sigma + 1/theta of K x = lambda M x nearest the shift. Full M-reorthogonalisation
// (classical Gram-Schmidt twice) against the kept basis V and its products M V, so a step costs
// one solve and one product with M. Spectra's implicitly restarted Lanczos recomputes M w for
// every inner product and norm and repeats the orthogonalisation test up to five times (four
// products with M per step on the lab); it has no restart here: the basis grows until the
// Ritz pairs meet Spectra's test (|beta s_m| < tol max(eps^2/3, |theta|)), and a problem that
// needs more than `max_steps` returns nothing (the caller falls back to Spectra). The start
// vector is Spectra's deterministic one, like Spectra's first mapped through A (into A's range:
// M may be singular, e.g. the cable's massless DOFs).
std::optional<EigenResult> lanczos_modes(const PatternLdlt& factor, const LowerSymmetricProduct& B, int count, double shift, double tol,
                                         int max_steps) {
  const int n = static_cast<int>(B.rows());
  max_steps = std::min(max_steps, n);
  if (count < 1 || max_steps < count + 1) return std::nullopt;
  std::vector<double> work(n);
  auto solve = [&](const double* x_in, double* y_out) { factor.solve_into(x_in, y_out, work.data()); };
  // The basis grows in blocks (a lab sweep's 7 modes take 14 columns): allocating all
  // max_steps + 1 columns at once would map and fault in ~160 KB per matrix on every call.
  Eigen::MatrixXd V(n, std::min(max_steps + 1, 2 * count + 8)), BV(n, V.cols());
  Eigen::VectorXd alpha(max_steps), beta(max_steps);
  Eigen::VectorXd w(n), Bw(n), c(max_steps + 1);
  int operations = 0;
  // The first basis vector: A v0, M-normalised.
  {
    const Eigen::VectorXd v0 = Spectra::SimpleRandom<double>(0).random_vec(n);
    B.lower_product(v0.data(), Bw.data());
    solve(Bw.data(), w.data());
    ++operations;
    B.lower_product(w.data(), Bw.data());
    const double nrm = std::sqrt(w.dot(Bw));
    if (!(nrm > 0) || !std::isfinite(nrm)) return std::nullopt;
    V.col(0) = w / nrm;
    BV.col(0) = Bw / nrm;
  }
  const double eps = std::numeric_limits<double>::epsilon(), eps23 = std::pow(eps, 2.0 / 3.0);
  // Ritz pairs are tested from step count + 3 (no lab problem converged earlier), then every
  // max(1, count / 5) steps: the test costs an m x m tridiagonal eigensolution.
  const int first_check = std::min(max_steps, count + 3), check_every = std::max(1, count / 5);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> tri;
  for (int j = 0; j < max_steps; ++j) {
    // w = A v_j = (K - sigma M)^-1 (M v_j), M v_j kept.
    solve(BV.col(j).data(), w.data());
    ++operations;
    // Orthogonalise against v_0..v_j in the M inner product, twice.
    const auto Vj = V.leftCols(j + 1), BVj = BV.leftCols(j + 1);
    alpha(j) = 0.0;
    for (int pass = 0; pass < 2; ++pass) {
      c.head(j + 1).noalias() = BVj.transpose() * w;
      w.noalias() -= Vj * c.head(j + 1);
      alpha(j) += c(j);
    }
    B.lower_product(w.data(), Bw.data());
    const double b = std::sqrt(std::max(0.0, w.dot(Bw)));
    beta(j) = b;
    const int m = j + 1;
    const bool invariant = !(b > eps * std::abs(alpha(j)));  // the Krylov space is invariant (or B-null)
    if (m >= count && (invariant || m == max_steps || (m >= first_check && (m - first_check) % check_every == 0))) {
      tri.computeFromTridiagonal(alpha.head(m), beta.head(m - 1), Eigen::ComputeEigenvectors);
      if (tri.info() != Eigen::Success) return std::nullopt;
      const Eigen::VectorXd& theta = tri.eigenvalues();  // ascending
      std::vector<int> order(m);
      std::iota(order.begin(), order.end(), 0);
      std::stable_sort(order.begin(), order.end(), [&](int a, int bb) { return std::abs(theta(a)) > std::abs(theta(bb)); });
      bool converged = true;
      for (int i = 0; i < count && converged; ++i) {
        const int k = order[i];
        const double resid = invariant ? 0.0 : std::abs(tri.eigenvectors()(m - 1, k)) * b;
        converged = resid < tol * std::max(eps23, std::abs(theta(k)));
      }
      if (converged) {
        std::vector<int> sel(order.begin(), order.begin() + count);
        // Ascending lambda = sigma + 1/theta.
        std::sort(sel.begin(), sel.end(), [&](int a, int bb) { return shift + 1.0 / theta(a) < shift + 1.0 / theta(bb); });
        EigenResult r;
        r.eigenvalues.resize(count);
        Eigen::MatrixXd S(m, count);
        for (int i = 0; i < count; ++i) {
          r.eigenvalues(i) = shift + 1.0 / theta(sel[i]);
          S.col(i) = tri.eigenvectors().col(sel[i]);
        }
        r.vectors.noalias() = V.leftCols(m) * S;
        r.method_used = EigenMethod::ShiftInvert;
        r.operations = operations;
        return r;
      }
    }
    if (invariant) return std::nullopt;
    if (j + 1 >= V.cols()) {
      const Eigen::Index cols = std::min<Eigen::Index>(max_steps + 1, 2 * V.cols());
      V.conservativeResize(Eigen::NoChange, cols);
      BV.conservativeResize(Eigen::NoChange, cols);
    }
    V.col(j + 1) = w / b;
    BV.col(j + 1) = Bw / b;
  }
  return std::nullopt;
}

EigenResult shift_invert_modes(const SparseMatrix& K, const SparseMatrix& M, int count, const EigenOptions& opt) {
  const double shift = opt.shift;
  const LdltAnalysisCache* cache = opt.analysis_cache;
  if (opt.own_lanczos) {
    LdltShiftInvert op(K, M, cache);
    op.set_shift(shift);
    std::optional<EigenResult> r = lanczos_modes(op.factor(), LowerSymmetricProduct(M), count, shift, kTolerance, 3 * count + 30);
    if (r) return std::move(*r);
  }
  using Op = LdltShiftInvert;
  using BOp = LowerSymmetricProduct;
  Op op(K, M, cache);
  BOp bop(M);
  const int n = static_cast<int>(K.rows());
  const int ncv = std::min(n, std::max(count + 10, 2 * count));
  Spectra::SymGEigsShiftSolver<Op, BOp, Spectra::GEigsMode::ShiftInvert> solver(op, bop, count, ncv, shift);
  solver.init();
  solver.compute(Spectra::SortRule::LargestMagn, 1000, kTolerance);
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
  r.operations = static_cast<int>(solver.num_operations());
  return r;
}

}  // namespace

EigenResult lowest_modes_of_symmetric_part(const SparseMatrix& K, const SparseMatrix& M, const EigenOptions& opt) {
  const int n = static_cast<int>(K.rows());
  const int count = std::min(opt.count, n);
  EigenMethod method = opt.method;
  if (method == EigenMethod::Auto) method = (n > 3 * count + 40) ? EigenMethod::ShiftInvert : EigenMethod::Dense;
  if (method == EigenMethod::ShiftInvert && n <= count + 1) method = EigenMethod::Dense;
  if (method == EigenMethod::ShiftInvert && opt.own_lanczos && K.isCompressed() && M.isCompressed()) {
    const LdltAnalysisCache local;
    const LdltAnalysisCache& cache = opt.analysis_cache ? *opt.analysis_cache : local;
    const auto plan = cache.pencil_plan(K, M);
    // The thread's workspace: over a sweep's angles (one plan) the analysis and the permuted
    // storage stay in place. `keep` holds the plan the workspace was set up for alive.
    thread_local ShiftedPencilPlan::Workspace ws;
    thread_local std::shared_ptr<const ShiftedPencilPlan> keep;
    if (keep != plan) ws.plan = nullptr;
    keep = plan;
    plan->factorize(K, M, opt.shift, ws);
    const PatternLdlt& factor = ws.factor;
    if (factor.info() != Eigen::Success) {
      ws.plan = nullptr;
      throw NumericalError("shift-invert: K - sigma M is singular");
    }
    const LowerSymmetricProduct B(plan->lower_mass(M), LowerSymmetricProduct::FromLower{});
    std::optional<EigenResult> r = lanczos_modes(factor, B, count, opt.shift, kTolerance, 3 * count + 30);
    if (r) return std::move(*r);
  }
  return lowest_modes(SparseMatrix(0.5 * (K + SparseMatrix(K.transpose()))), M, opt);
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
  EigenResult r = method == EigenMethod::Dense ? dense_modes(Kr, Mr, count) : shift_invert_modes(Kr, Mr, count, opt);

  if (cond.empty()) return r;
  EigenResult full = r;
  full.vectors = Eigen::MatrixXd::Zero(n, r.vectors.cols());
  for (size_t i = 0; i < keep.size(); ++i) full.vectors.row(keep[i]) = r.vectors.row(i);
  const Eigen::MatrixXd xc = recover * r.vectors;
  for (size_t i = 0; i < cond.size(); ++i) full.vectors.row(cond[i]) = xc.row(i);
  return full;
}

}  // namespace scole
