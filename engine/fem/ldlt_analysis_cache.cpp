#include "engine/fem/ldlt_analysis_cache.hpp"

#include <algorithm>

namespace scole {

void PatternLdlt::adopt_analysis_of(const PatternLdlt& analysed) {
  // Eigen keeps the "initialized" flag private to its base: analysing a 1x1 matrix sets it (and
  // every member below is then overwritten with the real analysis).
  if (!m_analysisIsOk) {
    SparseMatrix one(1, 1);
    one.insert(0, 0) = 1.0;
    analyzePattern(one);
  }
  // What SimplicialCholeskyBase::analyzePattern leaves behind: the permutation and its inverse,
  // the elimination tree, the column counts and L's allocated column structure.
  m_P = analysed.m_P;
  m_Pinv = analysed.m_Pinv;
  m_parent = analysed.m_parent;
  m_nonZerosPerCol = analysed.m_nonZerosPerCol;
  m_matrix = analysed.m_matrix;
  m_shiftOffset = analysed.m_shiftOffset;
  m_shiftScale = analysed.m_shiftScale;
  m_info = analysed.m_info;
  m_analysisIsOk = analysed.m_analysisIsOk;
  m_factorizationIsOk = false;
}

void PatternLdlt::factorize_with_analysis_of(const PatternLdlt& analysed, const SparseMatrix& a) {
  adopt_analysis_of(analysed);
  factorize(a);
}

void PatternLdlt::factorize_permuted_with_analysis_of(const PatternLdlt& analysed, const SparseMatrix& ap) {
  adopt_analysis_of(analysed);
  factorize_preordered<true>(ap);  // what factorize(a) does after building ap
}

SparseMatrix PatternLdlt::permuted_upper(const SparseMatrix& a) const {
  // As SimplicialCholeskyBase::factorize (with an ordering): the same expression.
  SparseMatrix tmp(a.rows(), a.cols());
  tmp.selfadjointView<Eigen::Upper>() = a.selfadjointView<Eigen::Lower>().twistedBy(m_P);
  return tmp;
}

void ldlt_solve(const Eigen::SimplicialLDLT<SparseMatrix>& ldlt, const double* d, const double* b, double* x, double* work) {
  const SparseMatrix& L = ldlt.matrixL().nestedExpression();
  const int n = static_cast<int>(L.rows());
  const int* Lp = L.outerIndexPtr();
  const int* Li = L.innerIndexPtr();
  const double* Lx = L.valuePtr();
  const int* nnz = L.innerNonZeroPtr();  // null when compressed
  const bool permuted = ldlt.permutationP().size() > 0;
  const int* P = ldlt.permutationP().indices().data();
  const int* Pinv = ldlt.permutationPinv().indices().data();
  double* y = work;
  if (permuted)
    for (int i = 0; i < n; ++i) y[P[i]] = b[i];  // dest = P b
  else
    std::copy(b, b + n, y);
  if (L.nonZeros() > 0) {
    // L^-1 (unit lower, column-major): each column's entries below the diagonal.
    for (int i = 0; i < n; ++i) {
      const double t = y[i];
      if (t != 0.0) {
        int p = Lp[i];
        const int end = nnz ? p + nnz[i] : Lp[i + 1];
        while (p < end && Li[p] < i) ++p;
        if (p < end && Li[p] == i) ++p;
        for (; p < end; ++p) y[Li[p]] -= t * Lx[p];
      }
    }
  }
  if (d != nullptr)
    for (int i = 0; i < n; ++i) y[i] = (1.0 / d[i]) * y[i];  // D^-1 as asDiagonal().inverse()
  if (L.nonZeros() > 0) {
    // L^-T (unit upper; row i of L^T is column i of L).
    for (int i = n - 1; i >= 0; --i) {
      double t = y[i];
      int p = Lp[i];
      const int end = nnz ? p + nnz[i] : Lp[i + 1];
      while (p < end && Li[p] < i) ++p;
      if (p < end && Li[p] == i) ++p;
      for (; p < end; ++p) t -= Lx[p] * y[Li[p]];
      y[i] = t;
    }
  }
  if (permuted)
    for (int i = 0; i < n; ++i) x[Pinv[i]] = y[i];  // dest = P^-1 dest
  else
    std::copy(y, y + n, x);
}

namespace {
bool same_pattern(const SparseMatrix& a, const std::vector<int>& outer, const std::vector<int>& inner) {
  const std::size_t cols = static_cast<std::size_t>(a.outerSize());
  if (outer.size() != cols + 1 || inner.size() != static_cast<std::size_t>(a.nonZeros())) return false;
  return std::equal(outer.begin(), outer.end(), a.outerIndexPtr()) && std::equal(inner.begin(), inner.end(), a.innerIndexPtr());
}
}  // namespace

std::shared_ptr<const PatternLdlt> LdltAnalysisCache::analysis_for(const SparseMatrix& a) const {
  if (!a.isCompressed() || a.rows() != a.cols()) return nullptr;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const Entry& e : entries_)
      if (same_pattern(a, e.outer, e.inner)) return e.analysed;
    if (entries_.size() >= max_patterns_) return nullptr;
  }
  // Analyse outside the lock; a pattern analysed by two threads at once is stored once.
  auto analysed = std::make_shared<PatternLdlt>();
  analysed->analyzePattern(a);
  std::lock_guard<std::mutex> lock(mutex_);
  for (const Entry& e : entries_)
    if (same_pattern(a, e.outer, e.inner)) return e.analysed;
  if (entries_.size() >= max_patterns_) return analysed;
  Entry e;
  e.outer.assign(a.outerIndexPtr(), a.outerIndexPtr() + a.outerSize() + 1);
  e.inner.assign(a.innerIndexPtr(), a.innerIndexPtr() + a.nonZeros());
  e.analysed = analysed;
  entries_.push_back(std::move(e));
  return analysed;
}

void LdltAnalysisCache::factorize(const SparseMatrix& a, PatternLdlt& into) const {
  const auto analysed = analysis_for(a);
  if (analysed && analysed->info() == Eigen::Success) into.factorize_with_analysis_of(*analysed, a);
  else into.compute(a);
}

std::shared_ptr<PatternLdlt> LdltAnalysisCache::factorize(const SparseMatrix& a) const {
  auto out = std::make_shared<PatternLdlt>();
  factorize(a, *out);
  return out;
}

ShiftedPencilPlan::ShiftedPencilPlan(const SparseMatrix& K, const SparseMatrix& M)
    : k_outer_(K.outerIndexPtr(), K.outerIndexPtr() + K.outerSize() + 1),
      k_inner_(K.innerIndexPtr(), K.innerIndexPtr() + K.nonZeros()),
      m_outer_(M.outerIndexPtr(), M.outerIndexPtr() + M.outerSize() + 1),
      m_inner_(M.innerIndexPtr(), M.innerIndexPtr() + M.nonZeros()) {
  // The lower triangle of the pencil's pattern (the union of K's, K^T's and M's, as the sparse
  // sums make it), each entry's value the index of its sources in the lists below.
  const int n = static_cast<int>(K.rows());
  std::vector<std::vector<std::pair<int, int>>> kt(n);  // column j of K^T: (row i, index of K_ji)
  for (int c = 0; c < n; ++c)
    for (int p = k_outer_[c]; p < k_outer_[c + 1]; ++p) kt[k_inner_[p]].emplace_back(c, p);
  std::vector<int> k1, k2, mm;
  std::vector<Eigen::Triplet<double>> t;
  for (int j = 0; j < n; ++j) {
    // Merge the three sorted columns K(:, j), K^T(:, j), M(:, j), rows >= j.
    int a = k_outer_[j], ae = k_outer_[j + 1], b = 0, be = static_cast<int>(kt[j].size()), m = m_outer_[j], me = m_outer_[j + 1];
    while (a < ae && k_inner_[a] < j) ++a;
    while (b < be && kt[j][b].first < j) ++b;
    while (m < me && m_inner_[m] < j) ++m;
    for (;;) {
      int row = n;
      if (a < ae) row = std::min(row, k_inner_[a]);
      if (b < be) row = std::min(row, kt[j][b].first);
      if (m < me) row = std::min(row, m_inner_[m]);
      if (row == n) break;
      k1.push_back(a < ae && k_inner_[a] == row ? a++ : -1);
      k2.push_back(b < be && kt[j][b].first == row ? kt[j][b++].second : -1);
      mm.push_back(m < me && m_inner_[m] == row ? m++ : -1);
      t.emplace_back(row, j, static_cast<double>(k1.size() - 1));
    }
  }
  SparseMatrix lower(n, n);
  lower.setFromTriplets(t.begin(), t.end());
  analysed_.analyzePattern(lower);
  ap_ = analysed_.permuted_upper(lower);
  const int nnz = static_cast<int>(ap_.nonZeros());
  src_k1_.resize(nnz);
  src_k2_.resize(nnz);
  src_m_.resize(nnz);
  for (int p = 0; p < nnz; ++p) {
    const int e = static_cast<int>(ap_.valuePtr()[p]);
    src_k1_[p] = k1[e];
    src_k2_[p] = k2[e];
    src_m_[p] = mm[e];
  }
  // M's lower triangle, each entry's value its index in M.
  SparseMatrix mi = M;
  for (int p = 0; p < mi.nonZeros(); ++p) mi.valuePtr()[p] = p;
  m_lower_ = mi.triangularView<Eigen::Lower>();
  m_lower_.makeCompressed();
  m_lower_src_.resize(m_lower_.nonZeros());
  for (int p = 0; p < m_lower_.nonZeros(); ++p) m_lower_src_[p] = static_cast<int>(m_lower_.valuePtr()[p]);
}

bool ShiftedPencilPlan::matches(const SparseMatrix& K, const SparseMatrix& M) const {
  return K.isCompressed() && M.isCompressed() && same_pattern(K, k_outer_, k_inner_) && same_pattern(M, m_outer_, m_inner_);
}

void ShiftedPencilPlan::factorize(const SparseMatrix& K, const SparseMatrix& M, double sigma, PatternLdlt& into) const {
  SparseMatrix ap = ap_;
  fill(K, M, sigma, ap);
  into.factorize_permuted_with_analysis_of(analysed_, ap);
}

void ShiftedPencilPlan::factorize(const SparseMatrix& K, const SparseMatrix& M, double sigma, Workspace& ws) const {
  if (ws.plan != this) {
    ws.plan = nullptr;
    ws.ap = ap_;
    fill(K, M, sigma, ws.ap);
    ws.factor.factorize_permuted_with_analysis_of(analysed_, ws.ap);
    ws.plan = this;
    return;
  }
  fill(K, M, sigma, ws.ap);
  ws.factor.refactorize_permuted(ws.ap);
}

void ShiftedPencilPlan::fill(const SparseMatrix& K, const SparseMatrix& M, double sigma, SparseMatrix& ap) const {
  const double* kv = K.valuePtr();
  const double* mv = M.valuePtr();
  double* v = ap.valuePtr();
  for (std::size_t p = 0; p < src_k1_.size(); ++p) {
    // As 0.5 * (K + K^T) - sigma * M evaluates each entry (Eigen's sparse sums: a missing
    // operand is zero, x + 0 = x, 0 - y = -y).
    const int a = src_k1_[p], b = src_k2_[p], m = src_m_[p];
    double ks = 0.0;
    const bool has_k = a >= 0 || b >= 0;
    if (has_k) ks = 0.5 * (a >= 0 && b >= 0 ? kv[a] + kv[b] : a >= 0 ? kv[a] : kv[b]);
    if (m >= 0) v[p] = has_k ? ks - sigma * mv[m] : 0.0 - sigma * mv[m];
    else v[p] = ks;
  }
}

SparseMatrix ShiftedPencilPlan::lower_mass(const SparseMatrix& M) const {
  SparseMatrix out = m_lower_;
  for (std::size_t p = 0; p < m_lower_src_.size(); ++p) out.valuePtr()[p] = M.valuePtr()[m_lower_src_[p]];
  return out;
}

std::shared_ptr<const ShiftedPencilPlan> LdltAnalysisCache::pencil_plan(const SparseMatrix& K, const SparseMatrix& M) const {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& plan : plans_)
      if (plan->matches(K, M)) return plan;
  }
  auto plan = std::make_shared<const ShiftedPencilPlan>(K, M);
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& other : plans_)
    if (other->matches(K, M)) return other;
  if (plans_.size() < max_patterns_) plans_.push_back(plan);
  return plan;
}

std::size_t LdltAnalysisCache::patterns() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return entries_.size();
}

}  // namespace scole
