#include "engine/sim/sundials_serial_ops.hpp"

// The code below follows SUNDIALS 6.4.1 (BSD-3-Clause, Lawrence Livermore National Security and
// Southern Methodist University): src/nvector/serial/nvector_serial.c, src/sundials/sundials_dense.c,
// src/sunmatrix/dense/sunmatrix_dense.c and src/sunlinsol/dense/sunlinsol_dense.c, operation for
// operation. Keep it so: any change of an operation's order changes CVODE's results.
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "engine/sim/wide_loops.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <new>
#include <type_traits>
#include <vector>
#include <utility>

// The hot loops also in an AVX2 version (engine/sim/wide_loops.hpp): the same bits.
namespace scole::sundials_ops {

namespace {

constexpr realtype kOne = 1.0, kZero = 0.0;

inline sunindextype length(N_Vector v) { return NV_LENGTH_S(v); }
inline realtype* data(N_Vector v) { return NV_DATA_S(v); }

SCOLE_WIDE void v_copy(N_Vector x, N_Vector z) {
  const sunindextype n = length(x);
  const realtype* xd = data(x);
  realtype* zd = data(z);
  for (sunindextype i = 0; i < n; i++) zd[i] = xd[i];
}
SCOLE_WIDE void v_sum(N_Vector x, N_Vector y, N_Vector z) {
  const sunindextype n = length(x);
  const realtype *xd = data(x), *yd = data(y);
  realtype* zd = data(z);
  for (sunindextype i = 0; i < n; i++) zd[i] = xd[i] + yd[i];
}
SCOLE_WIDE void v_diff(N_Vector x, N_Vector y, N_Vector z) {
  const sunindextype n = length(x);
  const realtype *xd = data(x), *yd = data(y);
  realtype* zd = data(z);
  for (sunindextype i = 0; i < n; i++) zd[i] = xd[i] - yd[i];
}
SCOLE_WIDE void v_neg(N_Vector x, N_Vector z) {
  const sunindextype n = length(x);
  const realtype* xd = data(x);
  realtype* zd = data(z);
  for (sunindextype i = 0; i < n; i++) zd[i] = -xd[i];
}
SCOLE_WIDE void v_scale_sum(realtype c, N_Vector x, N_Vector y, N_Vector z) {
  const sunindextype n = length(x);
  const realtype *xd = data(x), *yd = data(y);
  realtype* zd = data(z);
  for (sunindextype i = 0; i < n; i++) zd[i] = c * (xd[i] + yd[i]);
}
SCOLE_WIDE void v_scale_diff(realtype c, N_Vector x, N_Vector y, N_Vector z) {
  const sunindextype n = length(x);
  const realtype *xd = data(x), *yd = data(y);
  realtype* zd = data(z);
  for (sunindextype i = 0; i < n; i++) zd[i] = c * (xd[i] - yd[i]);
}
SCOLE_WIDE void v_lin1(realtype a, N_Vector x, N_Vector y, N_Vector z) {  // z = a x + y
  const sunindextype n = length(x);
  const realtype *xd = data(x), *yd = data(y);
  realtype* zd = data(z);
  for (sunindextype i = 0; i < n; i++) zd[i] = (a * xd[i]) + yd[i];
}
SCOLE_WIDE void v_lin2(realtype a, N_Vector x, N_Vector y, N_Vector z) {  // z = a x - y
  const sunindextype n = length(x);
  const realtype *xd = data(x), *yd = data(y);
  realtype* zd = data(z);
  for (sunindextype i = 0; i < n; i++) zd[i] = (a * xd[i]) - yd[i];
}
SCOLE_WIDE void v_axpy(realtype a, N_Vector x, N_Vector y) {  // y <- a x + y
  const sunindextype n = length(x);
  const realtype* xd = data(x);
  realtype* yd = data(y);
  if (a == kOne) {
    for (sunindextype i = 0; i < n; i++) yd[i] += xd[i];
    return;
  }
  if (a == -kOne) {
    for (sunindextype i = 0; i < n; i++) yd[i] -= xd[i];
    return;
  }
  for (sunindextype i = 0; i < n; i++) yd[i] += a * xd[i];
}
SCOLE_WIDE void v_scale_by(realtype a, N_Vector x) {
  const sunindextype n = length(x);
  realtype* xd = data(x);
  for (sunindextype i = 0; i < n; i++) xd[i] *= a;
}

// SUNDIALS' compatibleMatrices (sunmatrix_dense.c).
bool compatible(SUNMatrix A, SUNMatrix B) {
  return SUNMatGetID(A) == SUNMATRIX_DENSE && SUNMatGetID(B) == SUNMATRIX_DENSE && SM_ROWS_D(A) == SM_ROWS_D(B) &&
         SM_COLUMNS_D(A) == SM_COLUMNS_D(B);
}

int mat_zero(SUNMatrix A) {
  realtype* a = SM_DATA_D(A);
  const sunindextype n = SM_LDATA_D(A);
  for (sunindextype i = 0; i < n; i++) a[i] = kZero;
  return SUNMAT_SUCCESS;
}
SCOLE_WIDE int mat_copy(SUNMatrix A, SUNMatrix B) {
  if (!compatible(A, B)) return SUNMAT_ILL_INPUT;
  const sunindextype rows = SM_ROWS_D(A), cols = SM_COLUMNS_D(A);
  for (sunindextype j = 0; j < cols; j++) {
    const realtype* a = SM_COLUMN_D(A, j);
    realtype* b = SM_COLUMN_D(B, j);
    for (sunindextype i = 0; i < rows; i++) b[i] = a[i];
  }
  return SUNMAT_SUCCESS;
}
SCOLE_WIDE int mat_scale_add_identity(realtype c, SUNMatrix A) {  // A = c A + I
  const sunindextype rows = SM_ROWS_D(A), cols = SM_COLUMNS_D(A);
  for (sunindextype j = 0; j < cols; j++) {
    realtype* a = SM_COLUMN_D(A, j);
    for (sunindextype i = 0; i < rows; i++) a[i] *= c;
    if (j < rows) a[j] += kOne;
  }
  return SUNMAT_SUCCESS;
}
SUNMatrix mat_clone(SUNMatrix A) {  // SUNMatClone_Dense, with these operations
  SUNMatrix B = SUNDenseMatrix(SM_ROWS_D(A), SM_COLUMNS_D(A), A->sunctx);
  if (B) install(B);
  return B;
}

// The dense solver's content with the last factorisation kept: SUNDIALS' own content first (its
// functions read it at the start of S->content), then the cache.
//
// CVODE sets up again where gamma or the Jacobian changed, but often the matrix I - gamma J
// has the same bits as at the last setup (the same step size and saved Jacobian): then the
// factorisation kept is the one getrf would give (the same input, the same output bits) and
// setup does nothing. To keep the factors without copying them, the factorised buffer is
// swapped out of A (A gets the previous one: CVODE writes A afresh before every setup and
// reads it nowhere else) and the solve uses the kept factors; only the input is copied (to
// compare the next setup's with it).
struct FactorCache {
  std::vector<realtype> input;       // the last matrix factorised, as it came in
  realtype* factors = nullptr;       // its LU factors (malloc'd: the buffers trade places with A's)
  std::vector<realtype*> factor_cols;
  sunindextype flag = 0;
  bool valid = false;
  long reused = 0;
  ~FactorCache() { std::free(factors); }
};
struct CachedDenseContent {
  _SUNLinearSolverContent_Dense dense;
  FactorCache* cache;
};
static_assert(std::is_standard_layout_v<CachedDenseContent>);

int ls_free(SUNLinearSolver S) {
  if (S == nullptr) return SUNLS_SUCCESS;
  if (S->content) delete static_cast<CachedDenseContent*>(S->content)->cache;
  return SUNLinSolFree_Dense(S);  // frees the pivots, the content (malloc'd), the ops and S
}

FactorCache* cache_of(SUNLinearSolver S) {
  return S->ops->free == ls_free ? static_cast<CachedDenseContent*>(S->content)->cache : nullptr;
}

int ls_setup(SUNLinearSolver S, SUNMatrix A) {
  if (A == nullptr || S == nullptr) return SUNLS_MEM_NULL;
  auto* content = static_cast<SUNLinearSolverContent_Dense>(S->content);
  if (SUNMatGetID(A) != SUNMATRIX_DENSE) {
    content->last_flag = SUNLS_ILL_INPUT;
    return SUNLS_ILL_INPUT;
  }
  realtype** cols = SUNDenseMatrix_Cols(A);
  if (cols == nullptr || content->pivots == nullptr) {
    content->last_flag = SUNLS_MEM_FAIL;
    return SUNLS_MEM_FAIL;
  }
  const sunindextype m = SUNDenseMatrix_Rows(A), n = SUNDenseMatrix_Columns(A);
  FactorCache* cache = cache_of(S);
  if (cache == nullptr) {
    content->last_flag = dense_getrf(cols, m, n, content->pivots);
    return content->last_flag > 0 ? SUNLS_LUFACT_FAIL : SUNLS_SUCCESS;
  }
  realtype* data = SUNDenseMatrix_Data(A);
  const std::size_t size = static_cast<std::size_t>(m) * static_cast<std::size_t>(n);
  if (cache->valid && cache->input.size() == size && std::memcmp(cache->input.data(), data, size * sizeof(realtype)) == 0) {
    content->last_flag = cache->flag;  // the pivots are still those of that factorisation
    ++cache->reused;
    return content->last_flag > 0 ? SUNLS_LUFACT_FAIL : SUNLS_SUCCESS;
  }
  if (cache->input.size() != size) {
    std::free(cache->factors);
    cache->factors = static_cast<realtype*>(std::malloc(size * sizeof(realtype)));
    if (cache->factors == nullptr) {
      cache->input.clear();
      cache->valid = false;
      content->last_flag = SUNLS_MEM_FAIL;
      return SUNLS_MEM_FAIL;
    }
    cache->factor_cols.resize(n);
  }
  cache->input.assign(data, data + size);
  content->last_flag = dense_getrf(cols, m, n, content->pivots);
  SUNMatrixContent_Dense a = SM_CONTENT_D(A);
  std::swap(a->data, cache->factors);
  for (sunindextype j = 0; j < n; j++) {
    a->cols[j] = a->data + j * m;
    cache->factor_cols[j] = cache->factors + j * m;
  }
  cache->flag = content->last_flag;
  cache->valid = true;
  return content->last_flag > 0 ? SUNLS_LUFACT_FAIL : SUNLS_SUCCESS;
}
int ls_solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, realtype /*tol*/) {
  if (A == nullptr || S == nullptr || x == nullptr || b == nullptr) return SUNLS_MEM_NULL;
  auto* content = static_cast<SUNLinearSolverContent_Dense>(S->content);
  N_VScale(kOne, b, x);
  realtype** cols = SUNDenseMatrix_Cols(A);
  realtype* xd = N_VGetArrayPointer(x);
  if (cols == nullptr || xd == nullptr || content->pivots == nullptr) {
    content->last_flag = SUNLS_MEM_FAIL;
    return SUNLS_MEM_FAIL;
  }
  FactorCache* cache = cache_of(S);
  dense_getrs(cache && cache->valid ? cache->factor_cols.data() : cols, SUNDenseMatrix_Rows(A), content->pivots, xd);
  content->last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}

}  // namespace

SCOLE_WIDE void linear_sum(realtype a, N_Vector x, realtype b, N_Vector y, N_Vector z) {
  bool test;
  if ((b == kOne) && (z == y)) return v_axpy(a, x, y);
  if ((a == kOne) && (z == x)) return v_axpy(b, y, x);
  if ((a == kOne) && (b == kOne)) return v_sum(x, y, z);
  if ((test = ((a == kOne) && (b == -kOne))) || ((a == -kOne) && (b == kOne))) {
    N_Vector v1 = test ? y : x, v2 = test ? x : y;
    return v_diff(v2, v1, z);
  }
  if ((test = (a == kOne)) || (b == kOne)) {
    const realtype c = test ? b : a;
    N_Vector v1 = test ? y : x, v2 = test ? x : y;
    return v_lin1(c, v1, v2, z);
  }
  if ((test = (a == -kOne)) || (b == -kOne)) {
    const realtype c = test ? b : a;
    N_Vector v1 = test ? y : x, v2 = test ? x : y;
    return v_lin2(c, v1, v2, z);
  }
  if (a == b) return v_scale_sum(a, x, y, z);
  if (a == -b) return v_scale_diff(a, x, y, z);
  const sunindextype n = length(x);
  const realtype *xd = data(x), *yd = data(y);
  realtype* zd = data(z);
  for (sunindextype i = 0; i < n; i++) zd[i] = (a * xd[i]) + (b * yd[i]);
}

SCOLE_WIDE void constant(realtype c, N_Vector z) {
  const sunindextype n = length(z);
  realtype* zd = data(z);
  for (sunindextype i = 0; i < n; i++) zd[i] = c;
}

SCOLE_WIDE void prod(N_Vector x, N_Vector y, N_Vector z) {
  const sunindextype n = length(x);
  const realtype *xd = data(x), *yd = data(y);
  realtype* zd = data(z);
  for (sunindextype i = 0; i < n; i++) zd[i] = xd[i] * yd[i];
}

SCOLE_WIDE void div(N_Vector x, N_Vector y, N_Vector z) {
  const sunindextype n = length(x);
  const realtype *xd = data(x), *yd = data(y);
  realtype* zd = data(z);
  for (sunindextype i = 0; i < n; i++) zd[i] = xd[i] / yd[i];
}

SCOLE_WIDE void scale(realtype c, N_Vector x, N_Vector z) {
  if (z == x) return v_scale_by(c, x);
  if (c == kOne) return v_copy(x, z);
  if (c == -kOne) return v_neg(x, z);
  const sunindextype n = length(x);
  const realtype* xd = data(x);
  realtype* zd = data(z);
  for (sunindextype i = 0; i < n; i++) zd[i] = c * xd[i];
}

void abs(N_Vector x, N_Vector z) {
  const sunindextype n = length(x);
  const realtype* xd = data(x);
  realtype* zd = data(z);
  for (sunindextype i = 0; i < n; i++) zd[i] = std::fabs(xd[i]);
}

SCOLE_WIDE void inv(N_Vector x, N_Vector z) {
  const sunindextype n = length(x);
  const realtype* xd = data(x);
  realtype* zd = data(z);
  for (sunindextype i = 0; i < n; i++) zd[i] = kOne / xd[i];
}

SCOLE_WIDE void add_const(N_Vector x, realtype b, N_Vector z) {
  const sunindextype n = length(x);
  const realtype* xd = data(x);
  realtype* zd = data(z);
  for (sunindextype i = 0; i < n; i++) zd[i] = xd[i] + b;
}

realtype dot_prod(N_Vector x, N_Vector y) {
  const sunindextype n = length(x);
  const realtype *xd = data(x), *yd = data(y);
  realtype sum = kZero;
  for (sunindextype i = 0; i < n; i++) sum += xd[i] * yd[i];
  return sum;
}

realtype max_norm(N_Vector x) {
  const sunindextype n = length(x);
  const realtype* xd = data(x);
  realtype max = kZero;
  for (sunindextype i = 0; i < n; i++)
    if (std::fabs(xd[i]) > max) max = std::fabs(xd[i]);
  return max;
}

realtype wsqrsum_local(N_Vector x, N_Vector w) {
  const sunindextype n = length(x);
  const realtype *xd = data(x), *wd = data(w);
  realtype sum = kZero;
  for (sunindextype i = 0; i < n; i++) {
    const realtype prodi = xd[i] * wd[i];
    sum += prodi * prodi;
  }
  return sum;
}

realtype wrms_norm(N_Vector x, N_Vector w) {
  const realtype s = wsqrsum_local(x, w) / length(x);  // SUNRsqrt
  return s <= kZero ? kZero : std::sqrt(s);
}

realtype min(N_Vector x) {
  const sunindextype n = length(x);
  const realtype* xd = data(x);
  realtype m = xd[0];
  for (sunindextype i = 1; i < n; i++)
    if (xd[i] < m) m = xd[i];
  return m;
}

void compare(realtype c, N_Vector x, N_Vector z) {
  const sunindextype n = length(x);
  const realtype* xd = data(x);
  realtype* zd = data(z);
  for (sunindextype i = 0; i < n; i++) zd[i] = (std::fabs(xd[i]) >= c) ? kOne : kZero;
}

sunindextype reference_getrf(realtype** a, sunindextype m, sunindextype n, sunindextype* p) {
  for (sunindextype k = 0; k < n; k++) {
    realtype* col_k = a[k];
    // l = pivot row
    sunindextype l = k;
    for (sunindextype i = k + 1; i < m; i++)
      if (std::fabs(col_k[i]) > std::fabs(col_k[l])) l = i;
    p[k] = l;
    if (col_k[l] == kZero) return k + 1;
    if (l != k) {
      for (sunindextype i = 0; i < n; i++) {
        const realtype temp = a[i][l];
        a[i][l] = a[i][k];
        a[i][k] = temp;
      }
    }
    const realtype mult = kOne / col_k[k];
    for (sunindextype i = k + 1; i < m; i++) col_k[i] *= mult;
    for (sunindextype j = k + 1; j < n; j++) {
      realtype* col_j = a[j];
      const realtype a_kj = col_j[k];
      if (a_kj != kZero)
        for (sunindextype i = k + 1; i < m; i++) col_j[i] -= a_kj * col_k[i];
    }
  }
  return 0;
}

void reference_getrs(realtype** a, sunindextype n, const sunindextype* p, realtype* b) {
  for (sunindextype k = 0; k < n; k++) {
    const sunindextype pk = p[k];
    if (pk != k) {
      const realtype tmp = b[k];
      b[k] = b[pk];
      b[pk] = tmp;
    }
  }
  for (sunindextype k = 0; k < n - 1; k++) {  // L y = b
    const realtype* col_k = a[k];
    const realtype bk = b[k];
    for (sunindextype i = k + 1; i < n; i++) b[i] -= col_k[i] * bk;
  }
  for (sunindextype k = n - 1; k > 0; k--) {  // U x = y
    const realtype* col_k = a[k];
    b[k] /= col_k[k];
    const realtype bk = b[k];
    for (sunindextype i = 0; i < k; i++) b[i] -= col_k[i] * bk;
  }
  b[0] /= a[0][0];
}

namespace {

// Steps 0..kend-1 of the elimination applied to column c (rows 0..m-1): the row swaps p[0..kend-1]
// in order, then the updates c[i] -= c[k] * L_k[i] (i > k) for k = 0..kend-1 in order, skipping
// c[k] == 0 as the library does. The swaps only permute rows below k consistently in c and in
// the L columns (stored permuted by every swap so far), so doing them first changes no value.
// Eight steps at a time share each load and store of c[i], every element still taking its
// updates one by one in k order: the library's right-looking elimination, operation for operation.
// Rows i0..m-1 of c take the updates c[i] -= u[s] * L[s][i], s = 0..N-1 in order (one load and
// store of c[i] for all N).
template <int N>
inline __attribute__((always_inline)) void update_rows(realtype* c, sunindextype i0, sunindextype m, const realtype* u,
                                                      const realtype* const* L) {
  for (sunindextype i = i0; i < m; i++) {
    realtype x = c[i];
    for (int s = 0; s < N; ++s) x -= u[s] * L[s][i];
    c[i] = x;
  }
}

SCOLE_WIDE void apply_steps(realtype** a, sunindextype m, const sunindextype* p, sunindextype kend, realtype* c) {
  constexpr int B = 8;  // steps per block
  for (sunindextype k = 0; k < kend; k++)
    if (p[k] != k) std::swap(c[k], c[p[k]]);
  sunindextype k = 0;
  for (; k + B <= kend; k += B) {
    const realtype* L[B];
    realtype u[B];
    int nz = 0;
    for (int s = 0; s < B; ++s) {  // the block's own rows k+1..k+B-1
      const realtype* ls = a[k + s];
      const realtype us = c[k + s];
      if (us == kZero) continue;
      for (sunindextype i = k + s + 1; i < k + B; i++) c[i] -= us * ls[i];
      L[nz] = ls;
      u[nz++] = us;
    }
    const sunindextype i0 = k + B;
    switch (nz) {  // the rows below: each of the block's nonzero steps in order
      case 8: update_rows<8>(c, i0, m, u, L); break;
      case 7: update_rows<7>(c, i0, m, u, L); break;
      case 6: update_rows<6>(c, i0, m, u, L); break;
      case 5: update_rows<5>(c, i0, m, u, L); break;
      case 4: update_rows<4>(c, i0, m, u, L); break;
      case 3: update_rows<3>(c, i0, m, u, L); break;
      case 2: update_rows<2>(c, i0, m, u, L); break;
      case 1: update_rows<1>(c, i0, m, u, L); break;
      default: break;
    }
  }
  for (; k < kend; k++) {
    const realtype* lk = a[k];
    const realtype uk = c[k];
    if (uk != kZero)
      for (sunindextype i = k + 1; i < m; i++) c[i] -= uk * lk[i];
  }
}

}  // namespace

// SUNDlsMat_denseGETRF computed column by column (left-looking): column j takes the steps
// 0..j-1 (apply_steps), then its pivot, swap and scaling as the library's step j.
sunindextype dense_getrf(realtype** a, sunindextype m, sunindextype n, sunindextype* p) {
  for (sunindextype j = 0; j < n; j++) {
    realtype* c = a[j];
    apply_steps(a, m, p, j, c);
    sunindextype l = j;
    for (sunindextype i = j + 1; i < m; i++)
      if (std::fabs(c[i]) > std::fabs(c[l])) l = i;
    p[j] = l;
    if (c[l] == kZero) {  // as the library leaves it: steps 0..j-1 done in every later column
      for (sunindextype jj = j + 1; jj < n; jj++) apply_steps(a, m, p, j, a[jj]);
      return j + 1;
    }
    if (l != j)  // rows j and l in the columns done so far; later columns swap in apply_steps
      for (sunindextype i = 0; i <= j; i++) std::swap(a[i][l], a[i][j]);
    const realtype mult = kOne / c[j];
    for (sunindextype i = j + 1; i < m; i++) c[i] *= mult;
  }
  return 0;
}

// SUNDlsMat_denseGETRS with four columns of L (and of U) at a time: each b[i] takes the same
// updates in the same order.
SCOLE_WIDE void dense_getrs(realtype** a, sunindextype n, const sunindextype* p, realtype* b) {
  for (sunindextype k = 0; k < n; k++) {
    const sunindextype pk = p[k];
    if (pk != k) std::swap(b[k], b[pk]);
  }
  sunindextype k = 0;  // L y = b, steps k = 0..n-2
  for (; k + 4 <= n - 1; k += 4) {
    const realtype *l0 = a[k], *l1 = a[k + 1], *l2 = a[k + 2], *l3 = a[k + 3];
    const realtype b0 = b[k];
    b[k + 1] -= l0[k + 1] * b0;
    b[k + 2] -= l0[k + 2] * b0;
    b[k + 3] -= l0[k + 3] * b0;
    const realtype b1 = b[k + 1];
    b[k + 2] -= l1[k + 2] * b1;
    b[k + 3] -= l1[k + 3] * b1;
    const realtype b2 = b[k + 2];
    b[k + 3] -= l2[k + 3] * b2;
    const realtype b3 = b[k + 3];
    for (sunindextype i = k + 4; i < n; i++) {
      realtype x = b[i];
      x -= l0[i] * b0;
      x -= l1[i] * b1;
      x -= l2[i] * b2;
      x -= l3[i] * b3;
      b[i] = x;
    }
  }
  for (; k < n - 1; k++) {
    const realtype* col_k = a[k];
    const realtype bk = b[k];
    for (sunindextype i = k + 1; i < n; i++) b[i] -= col_k[i] * bk;
  }
  k = n - 1;  // U x = y, steps k = n-1..1
  for (; k - 3 >= 1; k -= 4) {
    const realtype *u0 = a[k], *u1 = a[k - 1], *u2 = a[k - 2], *u3 = a[k - 3];
    b[k] /= u0[k];
    const realtype b0 = b[k];
    b[k - 1] -= u0[k - 1] * b0;
    b[k - 2] -= u0[k - 2] * b0;
    b[k - 3] -= u0[k - 3] * b0;
    b[k - 1] /= u1[k - 1];
    const realtype b1 = b[k - 1];
    b[k - 2] -= u1[k - 2] * b1;
    b[k - 3] -= u1[k - 3] * b1;
    b[k - 2] /= u2[k - 2];
    const realtype b2 = b[k - 2];
    b[k - 3] -= u2[k - 3] * b2;
    b[k - 3] /= u3[k - 3];
    const realtype b3 = b[k - 3];
    for (sunindextype i = 0; i < k - 3; i++) {
      realtype x = b[i];
      x -= u0[i] * b0;
      x -= u1[i] * b1;
      x -= u2[i] * b2;
      x -= u3[i] * b3;
      b[i] = x;
    }
  }
  for (; k > 0; k--) {
    const realtype* col_k = a[k];
    b[k] /= col_k[k];
    const realtype bk = b[k];
    for (sunindextype i = 0; i < k; i++) b[i] -= col_k[i] * bk;
  }
  b[0] /= a[0][0];
}

void install(N_Vector v) {
  N_Vector_Ops ops = v->ops;
  ops->nvlinearsum = sundials_ops::linear_sum;
  ops->nvconst = sundials_ops::constant;
  ops->nvprod = sundials_ops::prod;
  ops->nvdiv = sundials_ops::div;
  ops->nvscale = sundials_ops::scale;
  ops->nvabs = sundials_ops::abs;
  ops->nvinv = sundials_ops::inv;
  ops->nvaddconst = sundials_ops::add_const;
  ops->nvdotprod = sundials_ops::dot_prod;
  ops->nvmaxnorm = sundials_ops::max_norm;
  ops->nvwrmsnorm = sundials_ops::wrms_norm;
  ops->nvmin = sundials_ops::min;
  ops->nvcompare = sundials_ops::compare;
  ops->nvdotprodlocal = sundials_ops::dot_prod;
  ops->nvmaxnormlocal = sundials_ops::max_norm;
  ops->nvminlocal = sundials_ops::min;
  ops->nvwsqrsumlocal = sundials_ops::wsqrsum_local;
}

void install(SUNMatrix A) {
  A->ops->clone = mat_clone;
  A->ops->zero = mat_zero;
  A->ops->copy = mat_copy;
  A->ops->scaleaddi = mat_scale_add_identity;
}

void install(SUNLinearSolver S, bool reuse_factorisation) {
  S->ops->setup = ls_setup;
  S->ops->solve = ls_solve;
  if (!reuse_factorisation || S->ops->free == ls_free) return;
  auto* content = static_cast<CachedDenseContent*>(std::malloc(sizeof(CachedDenseContent)));
  if (content == nullptr) throw std::bad_alloc();
  content->dense = *static_cast<SUNLinearSolverContent_Dense>(S->content);
  content->cache = new FactorCache;
  std::free(S->content);
  S->content = content;
  S->ops->free = ls_free;
}

long reused_factorisations(SUNLinearSolver S) {
  return S->ops->free == ls_free ? static_cast<CachedDenseContent*>(S->content)->cache->reused : 0;
}

}  // namespace scole::sundials_ops
