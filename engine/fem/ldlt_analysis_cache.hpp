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

// x = ldlt.solve(b) for one right-hand side, bit-identical: the same operations in the same
// order as SimplicialLDLT::_solve_impl (x = P b; the unit-lower solve by columns, zero entries
// skipped; (1/d_i) x_i; the unit-upper solve by rows of L^T; P^-1 x), without its expression
// templates, sparse iterators and temporaries (on the lab 13 % fewer instructions; nnz(L) is
// 3,800 at n = 387). `d` is ldlt.vectorD().data() (Eigen returns D by value: the caller
// keeps it; null for an empty D); `b` and `x` must not overlap; `work` holds n doubles. The factorisation must have
// succeeded. Eigen's solve of a matrix right-hand side does this column by column: the same bits.
void ldlt_solve(const Eigen::SimplicialLDLT<SparseMatrix>& ldlt, const double* d, const double* b, double* x, double* work);

// Eigen's SimplicialLDLT (lower triangle read, AMD ordering) that can adopt the symbolic
// analysis of another one instead of computing its own.
class PatternLdlt : public Eigen::SimplicialLDLT<SparseMatrix> {
 public:
  // `analysed` has run analyzePattern on a matrix of exactly `a`'s pattern. Afterwards *this
  // holds the factorisation compute(a) would have made (same ordering, same numbers).
  void factorize_with_analysis_of(const PatternLdlt& analysed, const SparseMatrix& a);
  // The same from the matrix already in the form factorize() would make of `a` (the upper
  // triangle of P a P^T, `permuted_upper` below): the copy and the permutation left out.
  void factorize_permuted_with_analysis_of(const PatternLdlt& analysed, const SparseMatrix& ap);
  // The same when *this holds that analysis already (an earlier factorisation with it).
  void refactorize_permuted(const SparseMatrix& ap) { factorize_preordered<true>(ap); }
  // The upper triangle of P a P^T as this (analysed) object's factorize(a) builds it, `a`'s lower
  // triangle read: the matrix factorize_preordered works on.
  SparseMatrix permuted_upper(const SparseMatrix& a) const;
  // ldlt_solve with this factorisation's own D (no copy).
  void solve_into(const double* b, double* x, double* work) const { ldlt_solve(*this, m_diag.data(), b, x, work); }

 private:
  void adopt_analysis_of(const PatternLdlt& analysed);
};

// (K + K^T)/2 - sigma M assembled straight into the storage an LDL^T factorisation works on.
//
// Why: a sweep's shift-invert step symmetrised K, formed K_s - sigma M, and the factorisation
// then copied its lower triangle into the permuted upper one: three sparse passes that made a
// third of the cost of the factorisation itself. The plan (built once per pair of patterns)
// holds, for every entry of the permuted matrix, the K and M entries it is made of; filling it
// does each entry's arithmetic exactly as the sparse expressions did (0.5 (k_ij + k_ji) -
// sigma m_ij, a missing entry taken as zero), so the factors are bit-identical to
// SimplicialLDLT(K_s - sigma M) (tests/engine/ldlt_analysis_cache_test.cpp).
class ShiftedPencilPlan {
 public:
  // K square (any pattern), M symmetric of K's size.
  ShiftedPencilPlan(const SparseMatrix& K, const SparseMatrix& M);
  bool matches(const SparseMatrix& K, const SparseMatrix& M) const;
  // LDL^T of (K + K^T)/2 - sigma M into `into` (check its info()).
  void factorize(const SparseMatrix& K, const SparseMatrix& M, double sigma, PatternLdlt& into) const;
  // The same with a workspace kept between calls (e.g. a thread's, over a sweep's angles): when
  // it last factorised with this plan, its analysis and permuted storage are used as they are
  // (nothing copied); otherwise they are taken from the plan. The same bits either way.
  struct Workspace {
    const ShiftedPencilPlan* plan = nullptr;  // the plan `factor` and `ap` were set up for
    PatternLdlt factor;
    SparseMatrix ap;
  };
  void factorize(const SparseMatrix& K, const SparseMatrix& M, double sigma, Workspace& ws) const;
  // M's lower triangle (with M's values), compressed: what LowerSymmetricProduct holds.
  SparseMatrix lower_mass(const SparseMatrix& M) const;

 private:
  std::vector<int> k_outer_, k_inner_, m_outer_, m_inner_;  // the patterns the plan is for
  PatternLdlt analysed_;                                    // analysis of the pencil's pattern
  SparseMatrix ap_;                                         // permuted upper pattern (values overwritten)
  std::vector<int> src_k1_, src_k2_, src_m_;                // per entry of ap_: K_ij, K_ji, M_ij (-1: none)
  SparseMatrix m_lower_;                                    // M's lower pattern
  std::vector<int> m_lower_src_;                            // M index of each of its entries
  void fill(const SparseMatrix& K, const SparseMatrix& M, double sigma, SparseMatrix& ap) const;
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

  // The plan for K's and M's patterns (made on first use; at most `max_patterns` kept, beyond
  // that one is made for each call).
  std::shared_ptr<const ShiftedPencilPlan> pencil_plan(const SparseMatrix& K, const SparseMatrix& M) const;

 private:
  struct Entry {
    std::vector<int> outer, inner;  // the pattern (compressed column storage)
    std::shared_ptr<const PatternLdlt> analysed;
  };
  std::shared_ptr<const PatternLdlt> analysis_for(const SparseMatrix& a) const;

  std::size_t max_patterns_;
  mutable std::mutex mutex_;
  mutable std::vector<Entry> entries_;
  mutable std::vector<std::shared_ptr<const ShiftedPencilPlan>> plans_;
};

}  // namespace scole
