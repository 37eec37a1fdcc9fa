// CVODE wrapper: closed-form harmonic oscillator, energy drift, failures reported.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/common/errors.hpp"
#include "engine/sim/ode_integrator.hpp"

namespace scole {
namespace {

constexpr double kW = 2 * 3.14159265358979323846;  // 1 Hz

void oscillator(double, const Eigen::VectorXd& y, Eigen::VectorXd& ydot) {
  ydot.resize(2);
  ydot << y(1), -kW * kW * y(0);
}

class OdeIntegratorTest : public ::testing::TestWithParam<OdeMethod> {};

TEST_P(OdeIntegratorTest, HarmonicOscillatorOverFiftyPeriodsMatchesTheClosedForm) {
  OdeOptions opt;
  opt.method = GetParam();
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  Eigen::VectorXd y0(2);
  y0 << 1.0, 0.0;
  OdeIntegrator ode(oscillator, 0.0, y0, opt);
  for (int i = 1; i <= 500; ++i) {
    const double t = 0.1 * i;
    const Eigen::VectorXd& y = ode.advance_to(t);
    ASSERT_NEAR(y(0), std::cos(kW * t), 2e-6) << "t = " << t;
  }
  const Eigen::VectorXd& y = ode.advance_to(50.0);
  const double energy = 0.5 * (y(1) * y(1) + kW * kW * y(0) * y(0)) / (0.5 * kW * kW);
  EXPECT_NEAR(energy, 1.0, 1e-6);  // the engineering notes: loose tolerances drift by percent
  EXPECT_GT(ode.stats().steps, 100);
}

INSTANTIATE_TEST_SUITE_P(Methods, OdeIntegratorTest, ::testing::Values(OdeMethod::Adams, OdeMethod::Bdf));

TEST(OdeIntegrator, ReinitContinuesFromTheGivenState) {
  Eigen::VectorXd y0(2);
  y0 << 1.0, 0.0;
  OdeIntegrator ode(oscillator, 0.0, y0, {});
  ode.advance_to(0.25);  // x = cos(pi/2) = 0
  Eigen::VectorXd kicked(2);
  kicked << 1.0, 0.0;   // restart as if released again at t = 0.25
  ode.reinit(kicked);
  EXPECT_NEAR(ode.advance_to(0.75)(0), std::cos(kW * 0.5), 1e-6);
}

TEST(OdeIntegrator, AThrowingRightHandSideBecomesANumericalError) {
  auto bad = [](double t, const Eigen::VectorXd& y, Eigen::VectorXd& ydot) {
    if (t > 0.5) throw std::runtime_error("model blew up");
    ydot = -y;
  };
  OdeIntegrator ode(bad, 0.0, Eigen::VectorXd::Ones(1), {});
  try {
    ode.advance_to(1.0);
    FAIL() << "expected a NumericalError";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("model blew up"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace scole
