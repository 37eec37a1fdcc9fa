#pragma once
// Sparse LDL^T factorisations that share their symbolic analysis between matrices of one
// sparsity pattern.
//
// Why: a stability sweep factorises the preloaded appendage stiffness and K - sigma M at every
// roll angle, and Newton's static solve at every iterate; the patterns repeat, but Eigen's
// SimplicialLDLT::compute runs the AMD ordering and the elimination-tree analysis each time (on
// the lab, 70 of the 100 us of one K - sigma M factorisation). The ordering and the tree depend
// on the pattern only, so a factorisation that takes them from an earlier analysis of the same
// pattern performs exactly the same arithmetic as compute(): the factors and every solve are
// bit-identical (tests/engine/ldlt_analysis_cache_test.cpp).
#include <Eigen/SparseCholesky>
#include <cstddef>
#include <memory>
#include <mutex>
#include <vector>

#include "engine/fem/assembly.hpp"

namespace scole {

// Eigen's SimplicialLDLT (lower triangle read, AMD ordering) that can adopt the symbolic
// analysis of another one instead of computing its own.
class PatternLdlt : public Eigen::SimplicialLDLT<SparseMatrix> {
 public:
  // `analysed` has run analyzePattern on a matrix of exactly `a`'s pattern. Afterwards *this
  // holds the factorisation compute(a) would have made (same ordering, same numbers).
  void factorize_with_analysis_of(const PatternLdlt& analysed, const SparseMatrix& a);
};

// A thread-safe store of analyses by pattern (at most `max_patterns`; beyond that a pattern is
// analysed for each call, as compute() does). Shared by the threads of one sweep or the
// iterations of one static solve; it holds no numbers of any matrix it factorised.
class LdltAnalysisCache {
 public:
  explicit LdltAnalysisCache(std::size_t max_patterns = 4) : max_patterns_(max_patterns) {}
  LdltAnalysisCache(const LdltAnalysisCache&) = delete;
  LdltAnalysisCache& operator=(const LdltAnalysisCache&) = delete;

  // The LDL^T factorisation of the symmetric `a` (check info()), bit-identical to
  // Eigen::SimplicialLDLT<SparseMatrix>(a).
  std::shared_ptr<PatternLdlt> factorize(const SparseMatrix& a) const;
  // The same, into an existing object (e.g. a solver's own member).
  void factorize(const SparseMatrix& a, PatternLdlt& into) const;

  std::size_t patterns() const;

 private:
  struct Entry {
    std::vector<int> outer, inner;  // the pattern (compressed column storage)
    std::shared_ptr<const PatternLdlt> analysed;
  };
  std::shared_ptr<const PatternLdlt> analysis_for(const SparseMatrix& a) const;

  std::size_t max_patterns_;
  mutable std::mutex mutex_;
  mutable std::vector<Entry> entries_;
};

}  // namespace scole
