// The speed-ups of issue 11 that must not change a number: the LDL^T factorisation that adopts
// an earlier symbolic analysis, the eigensolver's B operator, and the stability sweep's shared
// analyses and worker threads. Each is compared bit for bit with the computation it replaces.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <random>

#include "engine/analysis/eigen_solver.hpp"
#include "engine/analysis/floating_system.hpp"
#include "engine/analysis/lab_cases.hpp"
#include "engine/analysis/stability.hpp"
#include "engine/fem/ldlt_analysis_cache.hpp"
#include "engine/fem/lower_symmetric_product.hpp"

namespace scole {
namespace {

// A symmetric positive definite banded matrix with a few long-range couplings; `seed` changes
// the values only, `extra` adds one more coupling (another pattern).
SparseMatrix spd(int n, unsigned seed, bool extra = false) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Triplet<double>> t;
  auto sym = [&](int i, int j, double v) {
    t.emplace_back(i, j, v);
    if (i != j) t.emplace_back(j, i, v);
  };
  for (int i = 0; i < n; ++i) {
    sym(i, i, 10.0 + u(rng));
    if (i + 1 < n) sym(i + 1, i, u(rng));
    if (i + 7 < n) sym(i + 7, i, u(rng));
    if (i % 13 == 0 && i + 40 < n) sym(i + 40, i, u(rng));
  }
  if (extra) sym(n - 1, 0, 0.5);
  SparseMatrix A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

bool bitwise_equal(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() && std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

// The lab at Fig. 10's z_B2 and a roll sweep with the bending frequencies (Fig. 9).
LabCaseModel lab_at_zb2() {
  LabParams p = lab_defaults();
  p.joint_z = 0.493662;
  return build_lab_case(LabCase::Actual, p, SystemOptions{}, 0, JointPlacement::Table3);
}
StabilityOptions bending_sweep(double from_deg, double to_deg, double step_deg) {
  StabilityOptions o;
  o.roll_from_deg = from_deg;
  o.roll_to_deg = to_deg;
  o.step_deg = step_deg;
  o.bending = true;
  return o;
}

TEST(LdltAnalysisCache, AdoptedAnalysisGivesTheSameBitsAsCompute) {
  const LdltAnalysisCache cache;
  const Eigen::MatrixXd rhs = Eigen::MatrixXd::Random(200, 3);
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const SparseMatrix A = spd(200, seed);
    const Eigen::SimplicialLDLT<SparseMatrix> fresh(A);
    const auto shared = cache.factorize(A);
    ASSERT_EQ(shared->info(), Eigen::Success);
    EXPECT_TRUE(bitwise_equal(fresh.solve(rhs), shared->solve(rhs))) << "seed " << seed;
    EXPECT_TRUE(bitwise_equal(fresh.vectorD(), shared->vectorD()));
    EXPECT_EQ(fresh.permutationP().indices(), shared->permutationP().indices());
  }
  EXPECT_EQ(cache.patterns(), 1u);  // four matrices, one pattern: analysed once
}

TEST(LdltAnalysisCache, AnotherPatternIsAnalysedAgain) {
  const LdltAnalysisCache cache(2);
  const SparseMatrix A = spd(120, 1), B = spd(120, 2, /*extra=*/true), C = spd(60, 3);
  const Eigen::VectorXd b = Eigen::VectorXd::Random(120);
  cache.factorize(A);
  const auto fb = cache.factorize(B);
  EXPECT_EQ(cache.patterns(), 2u);
  EXPECT_TRUE(bitwise_equal(Eigen::SimplicialLDLT<SparseMatrix>(B).solve(b), fb->solve(b)));
  // Beyond the limit a pattern is factorised on its own, still correctly.
  const auto fc = cache.factorize(C);
  EXPECT_EQ(cache.patterns(), 2u);
  const Eigen::VectorXd c = Eigen::VectorXd::Random(60);
  EXPECT_TRUE(bitwise_equal(Eigen::SimplicialLDLT<SparseMatrix>(C).solve(c), fc->solve(c)));
}

TEST(LowerSymmetricProduct, SameBitsAsEigensSelfAdjointProduct) {
  const SparseMatrix M = spd(300, 9);
  const LowerSymmetricProduct op(M);
  for (int k = 0; k < 3; ++k) {
    const Eigen::VectorXd x = Eigen::VectorXd::Random(300);
    const Eigen::VectorXd expected = M.selfadjointView<Eigen::Lower>() * x;  // Spectra's SparseSymMatProd
    Eigen::VectorXd y(300);
    op.perform_op(x.data(), y.data());
    EXPECT_TRUE(bitwise_equal(expected, y));
    op.perform_op(x.data(), y.data());  // the kept product of the same input
    EXPECT_TRUE(bitwise_equal(expected, y));
  }
}

TEST(LowerSymmetricProduct, EigensolverWithAndWithoutSharedAnalysisAgreeBitwise) {
  const SparseMatrix K = spd(250, 5), M = spd(250, 6);
  EigenOptions o;
  o.count = 6;
  o.method = EigenMethod::ShiftInvert;
  o.shift = -1.0;
  const EigenResult plain = lowest_modes(K, M, o);
  const LdltAnalysisCache cache;
  o.analysis_cache = &cache;
  const EigenResult first = lowest_modes(K, M, o), second = lowest_modes(K, M, o);
  EXPECT_TRUE(bitwise_equal(plain.eigenvalues, first.eigenvalues));
  EXPECT_TRUE(bitwise_equal(plain.vectors, second.vectors));
  o.method = EigenMethod::Dense;
  const EigenResult dense = lowest_modes(K, M, o);
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(plain.eigenvalues(k), dense.eigenvalues(k), 1e-9 * std::abs(dense.eigenvalues(k)));
}

// The sweep's points equal the held-state computation of each angle done alone, bit for bit,
// with the bending frequencies (the shared analyses, the cached ground solution and the worker
// threads change nothing).
TEST(LabStability, SweepPointsEqualOneAngleSweepsBitwise) {
  const LabCaseModel m = lab_at_zb2();
  const FloatingSystem fs(m.structure, m.options);
  const StabilityOptions o = bending_sweep(-40, 40, 10);
  const StabilityResult sweep = stability_sweep(fs, o);
  ASSERT_EQ(sweep.points.size(), 9u);
  for (const StabilityPoint& pt : sweep.points) {
    const FloatingSystem alone(m.structure, m.options);  // its own caches
    StabilityOptions one = o;
    one.roll_from_deg = one.roll_to_deg = pt.roll_deg;
    const StabilityPoint q = stability_sweep(alone, one).points.at(0);
    EXPECT_EQ(pt.bending_hz[0], q.bending_hz[0]) << pt.roll_deg;
    EXPECT_EQ(pt.bending_hz[1], q.bending_hz[1]) << pt.roll_deg;
    EXPECT_EQ(pt.eigenvalues, q.eigenvalues) << pt.roll_deg;
    EXPECT_EQ(pt.holding_moment, q.holding_moment) << pt.roll_deg;
  }
}

}  // namespace
}  // namespace scole

namespace scole {
namespace {

// The sweep asks for the 7 lowest modes first: its bending pair must be the pair the 10 lowest
// give (Fig. 9), to round-off.
TEST(LabStability, BendingPairFromSevenModesEqualsTheTenModeSolve) {
  const LabCaseModel m = lab_at_zb2();
  const FloatingSystem fs(m.structure, m.options);
  for (const StabilityPoint& pt : stability_sweep(fs, bending_sweep(-90, 90, 45)).points) {
    const LinearSystem lin = fs.linearize(fs.solve_held(Eigen::AngleAxisd(deg2rad(pt.roll_deg), Vector3d::UnitX()).toRotationMatrix()));
    const SparseMatrix Ks = SparseMatrix(0.5 * (lin.K + SparseMatrix(lin.K.transpose())));
    EigenOptions eo;
    eo.count = 10;
    eo.shift = -1.0;
    const EigenResult er = lowest_modes(Ks, lin.M, eo);
    std::vector<double> hz;
    for (int k = 0; k < er.eigenvalues.size() && hz.size() < 2; ++k) {
      const Eigen::VectorXd x = er.vectors.col(k);
      if (x.dot(lin.M_elastic * x) > 0.5 * x.dot(lin.M * x)) hz.push_back(std::sqrt(er.eigenvalues(k)) / (2 * kPi));
    }
    ASSERT_EQ(hz.size(), 2u);
    EXPECT_NEAR(pt.bending_hz[0], hz[0], 1e-12 * hz[0]) << pt.roll_deg;
    EXPECT_NEAR(pt.bending_hz[1], hz[1], 1e-12 * hz[1]) << pt.roll_deg;
  }
}

}  // namespace
}  // namespace scole

namespace scole {
namespace {

// The maneuver's gravity-stiffness table linearises K alone: the same K, bit for bit.
TEST(LinearizeParts, StiffnessOnlyIsTheSameKAndLeavesTheRestEmpty) {
  const LabCaseModel m = build_lab_case(LabCase::Actual, lab_defaults(), SystemOptions{}, 0, JointPlacement::Table3);
  const FloatingSystem fs(m.structure, m.options);
  const StaticState st = fs.solve_held(Eigen::AngleAxisd(0.3, Vector3d::UnitX()).toRotationMatrix());
  const LinearSystem all = fs.linearize(st), k_only = fs.linearize(st, FloatingSystem::LinearParts::StiffnessOnly);
  ASSERT_EQ(all.K.nonZeros(), k_only.K.nonZeros());
  EXPECT_TRUE(bitwise_equal(Eigen::MatrixXd(all.K), Eigen::MatrixXd(k_only.K)));
  EXPECT_EQ(k_only.M.nonZeros(), 0);
  EXPECT_EQ(k_only.size(), all.size());
  EXPECT_EQ(k_only.offset_elastic(), all.offset_elastic());
  // The stability sweep's parts: K, M and M_elastic, the same bits; no bookkeeping matrices.
  const LinearSystem km = fs.linearize(st, FloatingSystem::LinearParts::StiffnessAndMass);
  EXPECT_TRUE(bitwise_equal(Eigen::MatrixXd(all.K), Eigen::MatrixXd(km.K)));
  EXPECT_TRUE(bitwise_equal(Eigen::MatrixXd(all.M), Eigen::MatrixXd(km.M)));
  EXPECT_TRUE(bitwise_equal(Eigen::MatrixXd(all.M_elastic), Eigen::MatrixXd(km.M_elastic)));
  EXPECT_EQ(km.K_appendage.nonZeros(), 0);
  EXPECT_EQ(km.M_ground.nonZeros(), 0);
}

}  // namespace
}  // namespace scole

#include <sys/resource.h>

#include <fstream>

namespace scole {
namespace {

// Bytes of address space this process has mapped (VmSize).
long mapped_bytes() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("VmSize:", 0) == 0) return std::stol(line.substr(7)) * 1024;
  return -1;
}

// A job process runs under an address-space limit (--job-memory-mb). Where no thread stack fits
// any more, the sweep must still finish on the calling thread (a std::thread that cannot start
// throws std::system_error; thrown past running threads it would end the process).
TEST(LabStability, SweepFinishesWhenNoThreadCanStart) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer reserves its shadow memory: an address-space limit does not apply";
#else
  // A re-executed child: the parent's earlier tests leave freed thread stacks that glibc would
  // hand out again without mapping anything.
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  const LabCaseModel m = lab_at_zb2();
  const FloatingSystem fs(m.structure, m.options);
  StabilityOptions o = bending_sweep(-20, 20, 10);
  o.bending = false;
  EXPECT_EXIT(
      {
        const long now = mapped_bytes();
        rlimit limit{};
        limit.rlim_cur = limit.rlim_max = static_cast<rlim_t>(now + (6l << 20));  // below one 8 MiB thread stack
        if (now < 0 || setrlimit(RLIMIT_AS, &limit) != 0) std::_Exit(2);
        bool threads_refused = false;
        try {
          std::thread t([] {});
          t.join();
        } catch (const std::system_error&) {
          threads_refused = true;
        }
        if (!threads_refused) std::_Exit(3);  // the limit did not bite: nothing tested
        const StabilityResult r = stability_sweep(fs, o);
        bool same = r.points.size() == 5;
        for (size_t i = 0; same && i < r.points.size(); ++i) {  // each angle alone: one item, no thread
          StabilityOptions one = o;
          one.roll_from_deg = one.roll_to_deg = r.points[i].roll_deg;
          same = r.points[i].eigenvalues == stability_sweep(fs, one).points.at(0).eigenvalues;
        }
        std::_Exit(same ? 0 : 1);
      },
      ::testing::ExitedWithCode(0), "");
#endif
}

}  // namespace
}  // namespace scole

namespace scole {
namespace {

// (K + K^T)/2 - sigma M assembled straight into the factorisation's permuted storage: the same
// factors, bit for bit, as factorising the matrix the sparse expressions build (an unsymmetric
// K with entries on one side only, and the lab's linear system at an angle off equilibrium).
TEST(ShiftedPencilPlan, SameFactorsAsTheSparseExpressions) {
  std::vector<std::pair<SparseMatrix, SparseMatrix>> cases;
  {
    SparseMatrix K = spd(150, 3), M = spd(150, 4, true);
    K.coeffRef(10, 3) += 0.25;  // unsymmetric, and an entry whose mirror is missing
    K.coeffRef(100, 20) = 0.125;
    K.makeCompressed();
    cases.emplace_back(K, M);
  }
  const LabCaseModel m = lab_at_zb2();
  const FloatingSystem fs(m.structure, m.options);
  const LinearSystem lin = fs.linearize(fs.solve_held(Eigen::AngleAxisd(0.4, Vector3d::UnitX()).toRotationMatrix()));
  cases.emplace_back(lin.K, lin.M);
  const LdltAnalysisCache cache;
  for (const auto& [K, M] : cases) {
    const double sigma = -1.0;
    const SparseMatrix Ks = SparseMatrix(0.5 * (K + SparseMatrix(K.transpose())));
    const Eigen::SimplicialLDLT<SparseMatrix> expected(SparseMatrix(Ks - sigma * M));
    ASSERT_EQ(expected.info(), Eigen::Success);
    for (int twice = 0; twice < 2; ++twice) {  // the plan made, then found again
      PatternLdlt f;
      cache.pencil_plan(K, M)->factorize(K, M, sigma, f);
      ASSERT_EQ(f.info(), Eigen::Success);
      EXPECT_TRUE(bitwise_equal(expected.vectorD(), f.vectorD()));
      EXPECT_TRUE(bitwise_equal(Eigen::MatrixXd(expected.matrixL().nestedExpression()), Eigen::MatrixXd(f.matrixL().nestedExpression())));
      EXPECT_EQ(expected.permutationP().indices(), f.permutationP().indices());
    }
    // Through a kept workspace: set up, then refactorised in place (another shift, then this one).
    ShiftedPencilPlan::Workspace ws;
    const auto plan = cache.pencil_plan(K, M);
    for (const double s : {sigma, -2.0, sigma}) {
      plan->factorize(K, M, s, ws);
      PatternLdlt fresh;
      plan->factorize(K, M, s, fresh);
      ASSERT_EQ(ws.factor.info(), Eigen::Success);
      EXPECT_TRUE(bitwise_equal(fresh.vectorD(), ws.factor.vectorD())) << s;
      EXPECT_TRUE(bitwise_equal(Eigen::MatrixXd(fresh.matrixL().nestedExpression()), Eigen::MatrixXd(ws.factor.matrixL().nestedExpression())));
    }
    EXPECT_TRUE(bitwise_equal(expected.vectorD(), ws.factor.vectorD()));
    const SparseMatrix lower = M.triangularView<Eigen::Lower>();
    EXPECT_TRUE(bitwise_equal(Eigen::MatrixXd(lower), Eigen::MatrixXd(cache.pencil_plan(K, M)->lower_mass(M))));
  }
}

// The sweep's own Lanczos finds the modes Spectra's finds, to round-off, from K's symmetric
// part (the plan) as from (K + K^T)/2 itself.
TEST(OwnLanczos, SameModesAsSpectra) {
  const LabCaseModel m = lab_at_zb2();
  const FloatingSystem fs(m.structure, m.options);
  for (const double roll : {-1.2, 0.0, 0.7}) {
    const LinearSystem lin = fs.linearize(fs.solve_held(Eigen::AngleAxisd(roll, Vector3d::UnitX()).toRotationMatrix()));
    const SparseMatrix Ks = SparseMatrix(0.5 * (lin.K + SparseMatrix(lin.K.transpose())));
    for (const int count : {7, 20}) {
      EigenOptions o;
      o.count = count;
      o.shift = -1.0;
      const EigenResult spectra = lowest_modes(Ks, lin.M, o);
      o.own_lanczos = true;
      const EigenResult own = lowest_modes_of_symmetric_part(lin.K, lin.M, o);
      const EigenResult own_ks = lowest_modes(Ks, lin.M, o);
      ASSERT_EQ(own.eigenvalues.size(), count);
      EXPECT_LT(own.operations, spectra.operations) << roll << " rad, " << count << " modes";
      EXPECT_TRUE(bitwise_equal(own.eigenvalues, own_ks.eigenvalues));  // the plan's factors are the same bits
      EXPECT_TRUE(bitwise_equal(own.vectors, own_ks.vectors));
      const double scale = std::abs(spectra.eigenvalues(count - 1));
      for (int k = 0; k < count; ++k) {
        EXPECT_NEAR(own.eigenvalues(k), spectra.eigenvalues(k), 1e-12 * scale) << roll << " rad, mode " << k;
        // The same mode up to sign, mass-normalised.
        const double c = own.vectors.col(k).dot(lin.M * spectra.vectors.col(k));
        EXPECT_NEAR(std::abs(c), 1.0, 1e-8) << roll << " rad, mode " << k;
      }
    }
  }
}

}  // namespace
}  // namespace scole

namespace scole {
namespace {

// The 3x3 reduction solves K_qq Tq = -K_qb column by column with ldlt_solve and takes M_qq Tq
// from M_elastic: the same eigenvalues, bit for bit, as the formula on copied blocks.
TEST(LabStability, ReducedRotationSameBitsAsTheBlockFormula) {
  const LabCaseModel m = lab_at_zb2();
  const FloatingSystem fs(m.structure, m.options);
  for (const double roll : {-0.9, 0.0, 0.3}) {
    const LinearSystem lin = fs.linearize(fs.solve_held(Eigen::AngleAxisd(roll, Vector3d::UnitX()).toRotationMatrix()));
    const int r0 = lin.offset_rotation(), q0 = lin.offset_elastic(), nq = lin.n_elastic;
    const SparseMatrix Mqq = lin.M.block(q0, q0, nq, nq);
    const Eigen::MatrixXd Kqb = lin.K.block(q0, r0, nq, 3), Kbq = lin.K.block(r0, q0, 3, nq);
    const Eigen::MatrixXd Mqb = lin.M.block(q0, r0, nq, 3);
    const Matrix3d Kbb = Eigen::MatrixXd(lin.K.block(r0, r0, 3, 3)), Mbb = Eigen::MatrixXd(lin.M.block(r0, r0, 3, 3));
    const Eigen::SimplicialLDLT<SparseMatrix> ldlt(SparseMatrix(lin.K.block(q0, q0, nq, nq)));
    const Eigen::MatrixXd Tq = -ldlt.solve(Kqb);
    const Matrix3d K = Kbb + Kbq * Tq;
    const Matrix3d M = Mbb + Mqb.transpose() * Tq + Tq.transpose() * Mqb + Tq.transpose() * (Mqq * Tq);
    Eigen::EigenSolver<Matrix3d> es(M.inverse() * K);
    std::vector<double> expected;
    for (int i = 0; i < 3; ++i) expected.push_back(es.eigenvalues()(i).real());
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(rotational_eigenvalues(lin), expected) << roll;
  }
}

}  // namespace
}  // namespace scole

namespace scole {
namespace {

// ldlt_solve, without Eigen's expression machinery: the same bits as SimplicialLDLT::solve.
TEST(LdltSolve, SameBitsAsEigensSolve) {
  for (unsigned seed = 1; seed <= 3; ++seed) {
    const SparseMatrix A = spd(240, seed, seed == 2);
    PatternLdlt f;
    f.compute(A);
    ASSERT_EQ(f.info(), Eigen::Success);
    const Eigen::VectorXd d = f.vectorD();
    std::vector<double> work(240);
    for (int k = 0; k < 3; ++k) {
      Eigen::VectorXd b = Eigen::VectorXd::Random(240);
      if (k == 2) b.head(17).setZero();  // zero entries: the forward solve skips their columns
      const Eigen::VectorXd expected = f.solve(b);
      Eigen::VectorXd x(240), y(240);
      f.solve_into(b.data(), x.data(), work.data());
      ldlt_solve(f, d.data(), b.data(), y.data(), work.data());
      EXPECT_TRUE(bitwise_equal(expected, x)) << "seed " << seed << " rhs " << k;
      EXPECT_TRUE(bitwise_equal(expected, y)) << "seed " << seed << " rhs " << k;
    }
  }
}

}  // namespace
}  // namespace scole
