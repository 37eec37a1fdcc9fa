// The compiled copies of SUNDIALS' serial-vector, dense-matrix and dense-LU operations
// (engine/sim/sundials_serial_ops) give bit for bit what the library's own functions give, on
// every branch of each operation; and a whole maneuver integrated with them is bit for bit the
// one integrated with the library's operations.
#include <gtest/gtest.h>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_dense.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cstring>
#include <random>
#include <vector>

#include "engine/analysis/lab_cases.hpp"
#include "engine/sim/maneuver_simulation.hpp"
#include "engine/sim/sundials_serial_ops.hpp"

namespace scole {
namespace {

namespace ops = sundials_ops;

struct Context {
  SUNContext ctx = nullptr;
  Context() { SUNContext_Create(nullptr, &ctx); }
  ~Context() { SUNContext_Free(&ctx); }
};

// Values over many binades, both signs, some exact zeros and ones.
std::vector<double> values(int n, unsigned seed) {
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> mant(-1, 1);
  std::uniform_int_distribution<int> ex(-30, 30), pick(0, 19);
  std::vector<double> v(n);
  for (double& x : v) {
    const int p = pick(g);
    x = p == 0 ? 0.0 : p == 1 ? 1.0 : p == 2 ? -0.0 : std::ldexp(mant(g), ex(g));
  }
  return v;
}

class Vec {
 public:
  Vec(SUNContext ctx, const std::vector<double>& v) : v_(N_VNew_Serial(static_cast<sunindextype>(v.size()), ctx)) {
    std::memcpy(N_VGetArrayPointer(v_), v.data(), v.size() * sizeof(double));
  }
  ~Vec() { N_VDestroy(v_); }
  Vec(const Vec&) = delete;
  operator N_Vector() const { return v_; }
  std::vector<double> data() const {
    const double* d = N_VGetArrayPointer(v_);
    return std::vector<double>(d, d + N_VGetLength(v_));
  }

 private:
  N_Vector v_;
};

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

constexpr int kN = 37;  // the 12-mode maneuver's state size; an odd length exercises the loops' tails

TEST(SundialsSerialOps, LinearSumMatchesTheLibraryOnEveryBranch) {
  Context c;
  const std::vector<double> x0 = values(kN, 1), y0 = values(kN, 2), z0 = values(kN, 3);
  const double s = 0.3712, t = -2.25e-3;
  const std::vector<std::pair<double, double>> coefficients = {{1, 1}, {1, -1}, {-1, 1}, {1, s}, {s, 1}, {-1, s},
                                                                {s, -1}, {s, s}, {s, -s}, {s, t}, {0, t}, {-1, -1}};
  for (const auto& [a, b] : coefficients) {
    for (int alias = 0; alias < 3; ++alias) {  // z separate, z = y, z = x
      Vec xl(c.ctx, x0), yl(c.ctx, y0), zl(c.ctx, z0), xo(c.ctx, x0), yo(c.ctx, y0), zo(c.ctx, z0);
      N_Vector zlib = alias == 1 ? N_Vector(yl) : alias == 2 ? N_Vector(xl) : N_Vector(zl);
      N_Vector zour = alias == 1 ? N_Vector(yo) : alias == 2 ? N_Vector(xo) : N_Vector(zo);
      N_VLinearSum_Serial(a, xl, b, yl, zlib);
      ops::linear_sum(a, xo, b, yo, zour);
      EXPECT_TRUE(same_bits(xl.data(), xo.data()) && same_bits(yl.data(), yo.data()) && same_bits(zl.data(), zo.data()))
          << "a = " << a << ", b = " << b << ", alias " << alias;
    }
  }
}

TEST(SundialsSerialOps, ElementwiseOperationsAndNormsMatchTheLibrary) {
  Context c;
  const std::vector<double> x0 = values(kN, 4), y0 = values(kN, 5), w0 = values(kN, 6);
  auto unary = [&](void (*lib)(N_Vector, N_Vector), void (*our)(N_Vector, N_Vector), const char* what) {
    Vec xl(c.ctx, x0), zl(c.ctx, y0), xo(c.ctx, x0), zo(c.ctx, y0);
    lib(xl, zl);
    our(xo, zo);
    EXPECT_TRUE(same_bits(zl.data(), zo.data())) << what;
  };
  unary(N_VAbs_Serial, ops::abs, "abs");
  unary(N_VInv_Serial, ops::inv, "inv");
  auto binary = [&](void (*lib)(N_Vector, N_Vector, N_Vector), void (*our)(N_Vector, N_Vector, N_Vector), const char* what) {
    Vec xl(c.ctx, x0), yl(c.ctx, y0), zl(c.ctx, w0), xo(c.ctx, x0), yo(c.ctx, y0), zo(c.ctx, w0);
    lib(xl, yl, zl);
    our(xo, yo, zo);
    EXPECT_TRUE(same_bits(zl.data(), zo.data())) << what;
  };
  binary(N_VProd_Serial, ops::prod, "prod");
  binary(N_VDiv_Serial, ops::div, "div");
  for (double s : {1.0, -1.0, 0.0, 0.731, -1e5}) {
    for (bool in_place : {false, true}) {
      Vec xl(c.ctx, x0), zl(c.ctx, y0), xo(c.ctx, x0), zo(c.ctx, y0);
      N_VScale_Serial(s, xl, in_place ? N_Vector(xl) : N_Vector(zl));
      ops::scale(s, xo, in_place ? N_Vector(xo) : N_Vector(zo));
      EXPECT_TRUE(same_bits(xl.data(), xo.data()) && same_bits(zl.data(), zo.data())) << "scale " << s;
    }
    Vec zl(c.ctx, x0), zo(c.ctx, x0), al(c.ctx, x0), ao(c.ctx, x0), cl(c.ctx, x0), co(c.ctx, x0);
    N_VConst_Serial(s, zl);
    ops::constant(s, zo);
    EXPECT_TRUE(same_bits(zl.data(), zo.data())) << "const " << s;
    N_VAddConst_Serial(Vec(c.ctx, y0), s, al);
    ops::add_const(Vec(c.ctx, y0), s, ao);
    EXPECT_TRUE(same_bits(al.data(), ao.data())) << "addconst " << s;
    N_VCompare_Serial(std::abs(s) * 1e-3, Vec(c.ctx, y0), cl);
    ops::compare(std::abs(s) * 1e-3, Vec(c.ctx, y0), co);
    EXPECT_TRUE(same_bits(cl.data(), co.data())) << "compare " << s;
  }
  Vec x(c.ctx, x0), y(c.ctx, y0), w(c.ctx, w0);
  EXPECT_TRUE(same_bits(N_VDotProd_Serial(x, y), ops::dot_prod(x, y)));
  EXPECT_TRUE(same_bits(N_VMaxNorm_Serial(x), ops::max_norm(x)));
  EXPECT_TRUE(same_bits(N_VWSqrSumLocal_Serial(x, w), ops::wsqrsum_local(x, w)));
  EXPECT_TRUE(same_bits(N_VWrmsNorm_Serial(x, w), ops::wrms_norm(x, w)));
  EXPECT_TRUE(same_bits(N_VMin_Serial(x), ops::min(x)));
}

// LU with partial pivoting and the solve, on general matrices, on ones shaped like CVODE's
// I - gamma J of the maneuver (identity blocks, exact zeros that the elimination skips) and on
// singular ones (a zero pivot part way: the matrix is left as the library leaves it). Both the
// reordered (blocked) and the plain copies.
TEST(SundialsSerialOps, DenseLuFactorisationAndSolveMatchTheLibrary) {
  using Getrf = sunindextype (*)(realtype**, sunindextype, sunindextype, sunindextype*);
  using Getrs = void (*)(realtype**, sunindextype, const sunindextype*, realtype*);
  const std::vector<std::pair<Getrf, Getrs>> ours = {{ops::dense_getrf, ops::dense_getrs}, {ops::reference_getrf, ops::reference_getrs}};
  for (int shape = 0; shape < 3; ++shape) {
    for (int n : {1, 2, 3, 4, 5, 6, 7, 8, 9, 13, 37, 49, 121}) {
      std::vector<double> a = values(n * n, 7 + n);
      if (shape == 1)
        for (int j = 0; j < n; ++j)
          for (int i = 0; i < n; ++i) a[j * n + i] = (i == j) ? 1.0 : ((i + 2 * j) % 3 == 0 ? 0.0 : 1e-3 * a[j * n + i]);
      if (shape == 2)  // column n/2 zero: a zero pivot at step n/2
        for (int i = 0; i < n; ++i) a[(n / 2) * n + i] = 0.0;
      for (const auto& [getrf, getrs] : ours) {
        std::vector<double> al = a, ao = a;
        std::vector<double*> cl(n), co(n);
        for (int j = 0; j < n; ++j) {
          cl[j] = al.data() + j * n;
          co[j] = ao.data() + j * n;
        }
        std::vector<sunindextype> pl(n, -1), po(n, -1);
        const sunindextype fl = SUNDlsMat_denseGETRF(cl.data(), n, n, pl.data());
        const sunindextype fo = getrf(co.data(), n, n, po.data());
        ASSERT_EQ(fl, fo) << n;
        EXPECT_EQ(fl != 0, shape == 2) << n;
        EXPECT_TRUE(same_bits(al, ao) && pl == po) << "LU, n = " << n << ", shape " << shape;
        if (fl != 0) continue;
        std::vector<double> bl = values(n, 99), bo = bl;
        SUNDlsMat_denseGETRS(cl.data(), n, pl.data(), bl.data());
        getrs(co.data(), n, po.data(), bo.data());
        EXPECT_TRUE(same_bits(bl, bo)) << "solve, n = " << n << ", shape " << shape;
      }
    }
  }
}

TEST(SundialsSerialOps, DenseMatrixOperationsMatchTheLibraryAndCarryOverToClones) {
  Context c;
  const int n = 37;
  const std::vector<double> a0 = values(n * n, 11);
  auto dense = [&](bool ours) {
    SUNMatrix A = SUNDenseMatrix(n, n, c.ctx);
    std::memcpy(SUNDenseMatrix_Data(A), a0.data(), a0.size() * sizeof(double));
    if (ours) ops::install(A);
    return A;
  };
  SUNMatrix L = dense(false), O = dense(true);
  SUNMatrix Lc = SUNMatClone(L), Oc = SUNMatClone(O);
  EXPECT_EQ(Oc->ops->copy, O->ops->copy);  // the saved Jacobian is a clone
  EXPECT_NE(Lc->ops->copy, O->ops->copy);
  SUNMatScaleAddI(-0.0137, L);
  SUNMatScaleAddI(-0.0137, O);
  SUNMatCopy(L, Lc);
  SUNMatCopy(O, Oc);
  auto bits = [&](SUNMatrix M) { return std::vector<double>(SUNDenseMatrix_Data(M), SUNDenseMatrix_Data(M) + n * n); };
  EXPECT_TRUE(same_bits(bits(L), bits(O)));
  EXPECT_TRUE(same_bits(bits(Lc), bits(Oc)));
  SUNMatZero(L);
  SUNMatZero(O);
  EXPECT_TRUE(same_bits(bits(L), bits(O)));
  for (SUNMatrix M : {L, O, Lc, Oc}) SUNMatDestroy(M);
}

// The whole 8-s shape + natural control maneuver (12 modes): every recorded number and CVODE's
// step count are the same bits with the compiled operations as with the library's.
TEST(SundialsSerialOps, AWholeManeuverIsBitIdenticalToTheLibraryOperations) {
  const LabCaseModel lc = build_lab_case(LabCase::MasslessCable, lab_defaults(), SystemOptions{});
  const FloatingSystem fs(lc.structure, lc.options);
  QuasimodalSetup qs;
  qs.modal = lc.modal;
  qs.modal.eigen.count = 12;
  qs.theta_to = 20 * kPi / 180;
  const QuasimodalModel model(fs, qs);
  ManeuverSimulationSpec s;
  s.plan.angle_rad = 20 * kPi / 180;
  s.shape_control = true;
  s.feedback.law = FeedbackLaw::Natural;
  s.record_power = true;
  const ManeuverHistory ours = simulate_maneuver(model, s).history;
  s.ode.compiled_operations = false;
  const ManeuverHistory lib = simulate_maneuver(model, s).history;
  EXPECT_EQ(ours.stats.steps, lib.stats.steps);
  EXPECT_EQ(ours.stats.rhs_evaluations, lib.stats.rhs_evaluations);
  EXPECT_TRUE(same_bits(ours.energy, lib.energy));
  EXPECT_TRUE(same_bits(ours.modal_effort, lib.modal_effort));
  auto matrix = [](const Eigen::MatrixXd& m) { return std::vector<double>(m.data(), m.data() + m.size()); };
  EXPECT_TRUE(same_bits(matrix(ours.u), matrix(lib.u)));
  EXPECT_TRUE(same_bits(matrix(ours.power), matrix(lib.power)));
  EXPECT_TRUE(same_bits(matrix(ours.shuttle_moment), matrix(lib.shuttle_moment)));
  EXPECT_GT(ours.stats.steps, 1000);
  EXPECT_GT(ours.stats.factorisations_reused, 0);  // the kept LU was taken, and changed no bit
  EXPECT_EQ(lib.stats.factorisations_reused, 0);
}

// The dense solver keeps its last factorisation: a setup of the same matrix bits takes it (the
// solve gives what getrf's factors and pivots give), one of another matrix factorises.
TEST(SundialsSerialOps, DenseSetupOfTheSameMatrixTakesTheKeptFactorisation) {
  Context c;
  const int n = 13;
  N_Vector y = N_VNew_Serial(n, c.ctx), x = N_VNew_Serial(n, c.ctx), rhs = N_VNew_Serial(n, c.ctx);
  SUNMatrix A = SUNDenseMatrix(n, n, c.ctx);
  SUNLinearSolver S = SUNLinSol_Dense(y, A, c.ctx);
  ops::install(S);
  ASSERT_EQ(SUNLinSolInitialize(S), SUNLS_SUCCESS);
  const std::vector<double> a = values(n * n, 5), b = values(n * n, 6), r = values(n, 7);
  // The library's factorisation and solve of m, r.
  auto library = [&](const std::vector<double>& m) {
    std::vector<double> lu = m, out = r;
    std::vector<double*> cols(n);
    for (int j = 0; j < n; ++j) cols[j] = lu.data() + j * n;
    std::vector<sunindextype> p(n);
    SUNDlsMat_denseGETRF(cols.data(), n, n, p.data());
    SUNDlsMat_denseGETRS(cols.data(), n, p.data(), out.data());
    return out;
  };
  // As CVODE does: A written afresh, set up, then solved (perhaps more than once).
  auto setup_and_solve = [&](const std::vector<double>& m) {
    std::memcpy(SUNDenseMatrix_Data(A), m.data(), m.size() * sizeof(double));
    EXPECT_EQ(SUNLinSolSetup(S, A), SUNLS_SUCCESS);
    std::vector<double> out;
    for (int twice = 0; twice < 2; ++twice) {
      std::memcpy(N_VGetArrayPointer(rhs), r.data(), n * sizeof(double));
      EXPECT_EQ(SUNLinSolSolve(S, A, x, rhs, 0.0), SUNLS_SUCCESS);
      out.assign(N_VGetArrayPointer(x), N_VGetArrayPointer(x) + n);
    }
    return out;
  };
  const std::vector<double> want_a = library(a), want_b = library(b);
  EXPECT_TRUE(same_bits(setup_and_solve(a), want_a));
  EXPECT_EQ(ops::reused_factorisations(S), 0);
  EXPECT_TRUE(same_bits(setup_and_solve(a), want_a));
  EXPECT_EQ(ops::reused_factorisations(S), 1);
  EXPECT_TRUE(same_bits(setup_and_solve(b), want_b));
  EXPECT_EQ(ops::reused_factorisations(S), 1);
  EXPECT_TRUE(same_bits(setup_and_solve(a), want_a));  // a again after b: factorised (only the last is kept)
  EXPECT_EQ(ops::reused_factorisations(S), 1);
  EXPECT_TRUE(same_bits(setup_and_solve(a), want_a));
  EXPECT_EQ(ops::reused_factorisations(S), 2);
  SUNLinSolFree(S);
  SUNMatDestroy(A);
  for (N_Vector v : {y, x, rhs}) N_VDestroy(v);
}

}  // namespace
}  // namespace scole
