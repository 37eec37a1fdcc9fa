// The maneuver's per-step matrix sums (engine/sim/wide_loops) give bit for bit what
// the Eigen expressions they replaced give, for the sizes the maneuver uses and odd ones.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstring>
#include <random>

#include "engine/sim/wide_loops.hpp"

namespace scole {
namespace {

// Many binades, both signs, exact zeros of both signs.
Eigen::MatrixXd values(int rows, int cols, unsigned seed) {
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> mant(-1, 1);
  std::uniform_int_distribution<int> ex(-20, 20), pick(0, 15);
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) {
    const int p = pick(g);
    m.data()[i] = p == 0 ? 0.0 : p == 1 ? -0.0 : std::ldexp(mant(g), ex(g));
  }
  return m;
}

bool same_bits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

const int kSizes[] = {1, 2, 3, 5, 7, 12, 24, 37, 40, 41, 121};

TEST(WideLoops, CombineIsTheEigenSumTermByTerm) {
  for (int k : kSizes) {
    Eigen::MatrixXd m[6];
    for (int t = 0; t < 6; ++t) m[t] = values(k, k, 10 * k + t);
    const double c[6] = {0.75, 0.25, -3.5e-3, 1.25e2, 0.0, -7.0};
    const double* p[6];
    for (int t = 0; t < 6; ++t) p[t] = m[t].data();
    Eigen::MatrixXd out(k, k);
    combine(out.data(), out.size(), 2, c, p);
    EXPECT_TRUE(same_bits(out, Eigen::MatrixXd(c[0] * m[0] + c[1] * m[1]))) << k;
    combine(out.data(), out.size(), 3, c, p);
    EXPECT_TRUE(same_bits(out, Eigen::MatrixXd(c[0] * m[0] + c[1] * m[1] + c[2] * m[2]))) << k;
    Eigen::MatrixXd want = c[0] * m[0] + c[1] * m[1];
    for (int t = 2; t < 6; ++t) want += c[t] * m[t];
    combine(out.data(), out.size(), 6, c, p);
    EXPECT_TRUE(same_bits(out, want)) << k;
  }
}

}  // namespace
}  // namespace scole

namespace scole {
namespace {

// The right-hand side's matrix * vector products (y = A x, y += A x) by gemv: Eigen's bits.
TEST(WideLoops, GemvIsEigensMatrixTimesVector) {
  for (int rows : {1, 2, 3, 4, 5, 12, 15, 16, 17, 33, 37, 40, 41, 121})
    for (int cols : {1, 3, 12, 40, 121}) {
      const Eigen::MatrixXd A = values(rows, cols, 7 * rows + cols);
      const Eigen::VectorXd x = values(cols, 1, 11 * rows + cols), y0 = values(rows, 1, 13 * rows + cols);
      Eigen::VectorXd want(rows), got(rows);
      want.noalias() = A * x;
      gemv(got.data(), A.data(), rows, cols, rows, x.data(), false);
      EXPECT_TRUE(same_bits(want, got)) << rows << " x " << cols << " (=)";
      want = y0;
      want.noalias() += A * x;
      got = y0;
      gemv(got.data(), A.data(), rows, cols, rows, x.data(), true);
      EXPECT_TRUE(same_bits(want, got)) << rows << " x " << cols << " (+=)";
      // The row sums alone, added as Eigen adds them.
      Eigen::VectorXd sums(rows);
      gemv_sums(sums.data(), A.data(), rows, cols, rows, x.data());
      for (int i = 0; i < rows; ++i) got(i) = sums(i) + y0(i);
      EXPECT_TRUE(same_bits(want, got)) << rows << " x " << cols << " (sums, +=)";
      want.noalias() = A * x;
      for (int i = 0; i < rows; ++i) got(i) = sums(i) + 0.0;
      EXPECT_TRUE(same_bits(want, got)) << rows << " x " << cols << " (sums, =)";
    }
}

}  // namespace
}  // namespace scole
