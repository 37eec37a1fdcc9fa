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

SCOLE_WIDE void add_scaled_rows(double* __restrict yt, int k, const int* rows, const double* values, std::ptrdiff_t count,
                                int row_offset, const double* __restrict x) {
  for (std::ptrdiff_t p = 0; p < count; ++p) {
    double* __restrict y = yt + static_cast<std::ptrdiff_t>(rows[p] + row_offset) * k;
    const double v = values[p];
    for (int m = 0; m < k; ++m) y[m] += v * x[m];
  }
}

}  // namespace scole
