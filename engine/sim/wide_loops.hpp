#pragma once
// SCOLE_WIDE on a function: also compile it for AVX2 (4 doubles per instruction instead of
// baseline x86-64's SSE2 2), the version picked at load time where the CPU has it. Only for loops
// whose every element is computed by the same operations either way: element-wise arithmetic,
// each multiply and add rounded on its own ("avx2" does not enable FMA, so nothing is fused) and
// no reductions reordered (the compiler keeps floating-point sums in order). The results are
// then the same bits on either path (tests/engine/sundials_serial_ops_test.cpp, the goldens).
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define SCOLE_WIDE __attribute__((target_clones("avx2", "default")))
#else
#define SCOLE_WIDE
#endif
