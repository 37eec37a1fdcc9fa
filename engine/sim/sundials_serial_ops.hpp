#pragma once
// Compiled copies of the SUNDIALS 6.4.1 operations CVODE spends its time in: the serial
// N_Vector's element-wise operations and norms, the dense SUNMatrix's copy / zero / A = cA + I,
// and the dense linear solver's LU factorisation and solve (SUNDlsMat_denseGETRF / GETRS).
//
// Why: Debian's libsundials (6.4.1+dfsg1-3) is built without optimisation (-O0: every loop
// index and operand goes through the stack), so these loops cost 10-20 instructions per
// element. The copies below are the library's own code, operation for operation and in the
// same order (no reassociation, no fused multiply-add: the engine is built for baseline
// x86-64, and the reductions stay sequential), compiled with the project's flags; the results
// are bit-identical to the library's (tests/engine/sundials_serial_ops_test.cpp compares
// them with the library's exported functions, and the maneuver goldens at 1e-12 pin the whole
// integration). Fused and vector-array operations stay off, as the library has them by
// default, so CVODE's generic fallbacks (loops over these operations) are used unchanged.
#include <nvector/nvector_serial.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

namespace scole::sundials_ops {

// Replace the operations of a serial vector (before CVodeInit: CVODE clones its work vectors
// from it, and clones copy the operation table).
void install(N_Vector serial);
// Replace the operations of a dense matrix; its clones (CVODE's saved Jacobian) get them too.
void install(SUNMatrix dense);
// Replace setup (LU) and solve of a SUNLinSol_Dense solver. With reuse_factorisation, a setup
// whose matrix has the bits of the last one factorised takes the kept factors and pivots
// instead of factorising again (the same numbers; CVODE often sets up I - gamma J unchanged).
void install(SUNLinearSolver dense, bool reuse_factorisation = true);
// How many setups took the kept factorisation.
long reused_factorisations(SUNLinearSolver dense);

// The copies themselves (for the test that compares them with the library's).
void linear_sum(realtype a, N_Vector x, realtype b, N_Vector y, N_Vector z);
void constant(realtype c, N_Vector z);
void prod(N_Vector x, N_Vector y, N_Vector z);
void div(N_Vector x, N_Vector y, N_Vector z);
void scale(realtype c, N_Vector x, N_Vector z);
void abs(N_Vector x, N_Vector z);
void inv(N_Vector x, N_Vector z);
void add_const(N_Vector x, realtype b, N_Vector z);
realtype dot_prod(N_Vector x, N_Vector y);
realtype max_norm(N_Vector x);
realtype wrms_norm(N_Vector x, N_Vector w);
realtype wsqrsum_local(N_Vector x, N_Vector w);
realtype min(N_Vector x);
void compare(realtype c, N_Vector x, N_Vector z);
// The LU factorisation and solve: the library's loops reordered for speed (left-looking, four
// columns at a time) with each element's operations unchanged; and the library's loops as they are.
sunindextype dense_getrf(realtype** a, sunindextype m, sunindextype n, sunindextype* p);
void dense_getrs(realtype** a, sunindextype n, const sunindextype* p, realtype* b);
sunindextype reference_getrf(realtype** a, sunindextype m, sunindextype n, sunindextype* p);
void reference_getrs(realtype** a, sunindextype n, const sunindextype* p, realtype* b);

}  // namespace scole::sundials_ops
