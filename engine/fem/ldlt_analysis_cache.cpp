#include "engine/fem/ldlt_analysis_cache.hpp"

#include <algorithm>

namespace scole {

void PatternLdlt::factorize_with_analysis_of(const PatternLdlt& analysed, const SparseMatrix& a) {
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
  factorize(a);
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

std::size_t LdltAnalysisCache::patterns() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return entries_.size();
}

}  // namespace scole
