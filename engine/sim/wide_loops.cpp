#include "engine/sim/wide_loops.hpp"

namespace scole {

// One pass for up to four terms.
SCOLE_WIDE void combine(double* out, std::ptrdiff_t n, int count, const double* c, const double* const* m) {
  const double c0 = c[0], c1 = c[1], *m0 = m[0], *m1 = m[1];
  if (count == 2) {
    for (std::ptrdiff_t e = 0; e < n; ++e) out[e] = c0 * m0[e] + c1 * m1[e];
    return;
  }
  const double c2 = c[2], *m2 = m[2];
  if (count == 3) {
    for (std::ptrdiff_t e = 0; e < n; ++e) {
      double x = c0 * m0[e] + c1 * m1[e];
      x += c2 * m2[e];
      out[e] = x;
    }
    return;
  }
  const double c3 = c[3], *m3 = m[3];
  for (std::ptrdiff_t e = 0; e < n; ++e) {
    double x = c0 * m0[e] + c1 * m1[e];
    x += c2 * m2[e];
    x += c3 * m3[e];
    out[e] = x;
  }
  for (int t = 4; t < count; ++t) {
    const double ct = c[t], *mt = m[t];
    for (std::ptrdiff_t e = 0; e < n; ++e) out[e] += ct * mt[e];
  }
}

namespace {
typedef double v4d __attribute__((vector_size(32), aligned(8)));
}

namespace {
enum class Store { Assign, Accumulate, Sums };
inline double stored(double c, double y, Store mode) {
  return mode == Store::Accumulate ? c + y : mode == Store::Assign ? c + 0.0 : c;
}
}  // namespace

SCOLE_WIDE static void gemv_impl(double* __restrict y, const double* __restrict A, int rows, int cols, int ld,
                                 const double* __restrict x, Store mode) {
  int i = 0;
  for (; i + 16 <= rows; i += 16) {
    v4d c0 = {0, 0, 0, 0}, c1 = c0, c2 = c0, c3 = c0;
    for (int j = 0; j < cols; ++j) {
      const double* a = A + static_cast<std::ptrdiff_t>(j) * ld + i;
      const double b = x[j];
      const v4d bj = {b, b, b, b};
      v4d a0, a1, a2, a3;
      __builtin_memcpy(&a0, a, 32);
      __builtin_memcpy(&a1, a + 4, 32);
      __builtin_memcpy(&a2, a + 8, 32);
      __builtin_memcpy(&a3, a + 12, 32);
      c0 = c0 + a0 * bj;
      c1 = c1 + a1 * bj;
      c2 = c2 + a2 * bj;
      c3 = c3 + a3 * bj;
    }
    const double* c[4] = {reinterpret_cast<const double*>(&c0), reinterpret_cast<const double*>(&c1),
                          reinterpret_cast<const double*>(&c2), reinterpret_cast<const double*>(&c3)};
    for (int r = 0; r < 16; ++r) {
      const double s = c[r / 4][r % 4];
      y[i + r] = stored(s, y[i + r], mode);
    }
  }
  for (; i + 4 <= rows; i += 4) {
    v4d c0 = {0, 0, 0, 0};
    for (int j = 0; j < cols; ++j) {
      const double b = x[j];
      const v4d bj = {b, b, b, b};
      v4d a0;
      __builtin_memcpy(&a0, A + static_cast<std::ptrdiff_t>(j) * ld + i, 32);
      c0 = c0 + a0 * bj;
    }
    for (int r = 0; r < 4; ++r) y[i + r] = stored(c0[r], y[i + r], mode);
  }
  for (; i < rows; ++i) {
    double c0 = 0;
    for (int j = 0; j < cols; ++j) c0 += A[static_cast<std::ptrdiff_t>(j) * ld + i] * x[j];
    y[i] = stored(c0, y[i], mode);
  }
}

void gemv(double* y, const double* A, int rows, int cols, int ld, const double* x, bool accumulate) {
  gemv_impl(y, A, rows, cols, ld, x, accumulate ? Store::Accumulate : Store::Assign);
}

void gemv_sums(double* c, const double* A, int rows, int cols, int ld, const double* x) {
  gemv_impl(c, A, rows, cols, ld, x, Store::Sums);
}

SCOLE_WIDE void add_scaled_rows(double* __restrict yt, int k, const int* rows, const double* values, std::ptrdiff_t count,
                                int row_offset, const double* __restrict x) {
  for (std::ptrdiff_t p = 0; p < count; ++p) {
    double* __restrict y = yt + static_cast<std::ptrdiff_t>(rows[p] + row_offset) * k;
    const double v = values[p];
    for (int m = 0; m < k; ++m) y[m] += v * x[m];
  }
}

}  // namespace scole
