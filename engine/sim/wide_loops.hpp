#pragma once
// SCOLE_WIDE on a function: also compile it for AVX2 (4 doubles per instruction instead of
// baseline x86-64's SSE2 2), the version picked at load time where the CPU has it. Only for loops
// whose every element is computed by the same operations either way: element-wise arithmetic,
// each multiply and add rounded on its own ("avx2" does not enable FMA, so nothing is fused) and
// no reductions reordered (the compiler keeps floating-point sums in order). The results are
// then the same bits on either path (tests/engine/sundials_serial_ops_test.cpp,
// tests/engine/wide_loops_test.cpp, the goldens).
//
// Below, the maneuver's per-step matrix sums written as such a loop, each element computed
// exactly as the Eigen expressions they replace compute it (no FMA), so the results keep their
// bits (tests/engine/wide_loops_test.cpp compares them).
#include <cstddef>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define SCOLE_WIDE __attribute__((target_clones("avx2", "default")))
#else
#define SCOLE_WIDE
#endif

namespace scole {

// out = c[0] m[0] + c[1] m[1] + ... over n elements (count >= 2), as Eigen evaluates
// `c0 * M0 + c1 * M1 + c2 * M2` and then `K += c * M`: ((c0 m0 + c1 m1) + c2 m2) + ...
void combine(double* out, std::ptrdiff_t n, int count, const double* c, const double* const* m);

// y = A x (accumulate = false) or y += A x (true) for a column-major rows x cols A (leading
// dimension ld), as Eigen's column-major matrix * vector product computes each element: the
// row's sum c_i = (((0 + a_i0 x_0) + a_i1 x_1) + ...) in column order, then y_i = c_i + y_i
// (y_i = 0 for the assignment). Rows are taken 16 at a time in registers.
void gemv(double* y, const double* A, int rows, int cols, int ld, const double* x, bool accumulate);
// The row sums c_i alone (c = gemv's sums before they are added to y): y = A x is c_i + 0.0,
// y += A x is c_i + y_i.
void gemv_sums(double* c, const double* A, int rows, int cols, int ld, const double* x);

// One stored column of a sparse A times the row x (k values) added to the rows of a row-major
// k-wide Y: for each entry (rows[p] + row_offset, values[p]), y_r[m] += values[p] * x[m], each
// product and sum rounded on its own. Every y_r[m] gets the terms Eigen's column-major
// sparse * dense product (A * X) adds to Y(r, m) for this column, in the same order when the
// columns are visited in order (FloatingSystem::stiffness_times).
void add_scaled_rows(double* yt, int k, const int* rows, const double* values, std::ptrdiff_t count, int row_offset,
                     const double* x);

}  // namespace scole
