// The CVODE wrapper: accuracy on a closed form, roots, and that every failure is reported.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "methods/common/cvode_integrator.h"

namespace tebench {
namespace {

// y' = -k y (closed form y0 exp(-k t)) with the root g = y - 1/2; rhs fails after fail_after calls.
struct Decay : OdeSystem {
  double k = 2.0;
  long calls = 0, fail_after = -1;
  int rhs(double, const double* y, double* ydot) override {
    if (fail_after >= 0 && ++calls > fail_after) return -1;
    ydot[0] = -k * y[0];
    return 0;
  }
  int roots(double, const double* y, double* g) override {
    g[0] = y[0] - 0.5;
    return 0;
  }
};

CvodeConfig config(CvodeConfig::Method method) {
  CvodeConfig c;
  c.states = 1;
  c.method = method;
  c.rtol = 1e-10;
  c.atol = 1e-14;
  c.roots = 1;
  c.root_directions = {-1};
  return c;
}

TEST(CvodeIntegrator, MatchesTheClosedFormAndFindsTheRoot) {
  for (auto method : {CvodeConfig::Method::kAdams, CvodeConfig::Method::kBdf}) {
    Decay sys;
    CvodeIntegrator cv(sys, config(method));
    ASSERT_TRUE(cv.ok()) << cv.message();
    cv.state()[0] = 1.0;
    ASSERT_TRUE(cv.reinit(0.0)) << cv.message();
    double t = 0.0, t_prev = 0.0;
    CvodeIntegrator::Step st = CvodeIntegrator::Step::kStep;
    while ((st = cv.step(10.0, &t)) == CvodeIntegrator::Step::kStep) {
      EXPECT_NEAR(cv.state()[0], std::exp(-sys.k * t), 1e-8);
      // inside the last step the interpolant follows the closed form too
      double y = 0.0;
      const double tm = 0.5 * (t_prev + t);
      ASSERT_TRUE(cv.interpolate(tm, &y)) << cv.message();
      EXPECT_NEAR(y, std::exp(-sys.k * tm), 1e-8);
      t_prev = t;
    }
    ASSERT_EQ(st, CvodeIntegrator::Step::kRoot) << cv.message();
    std::vector<int> found;
    ASSERT_TRUE(cv.rootsFound(found));
    ASSERT_EQ(found.size(), 1u);
    EXPECT_NE(found[0], 0);
    // y = 1/2 at t = ln 2 / k; the tolerance is CVODE's (rtol 1e-10, a few steps' accumulation)
    EXPECT_NEAR(t, std::log(2.0) / sys.k, 1e-8);
    EXPECT_NEAR(cv.state()[0], 0.5, 1e-8);
  }
}

TEST(CvodeIntegrator, ReportsFailuresWithTheCallAndFlag) {
  Decay sys;
  sys.fail_after = 20;
  CvodeIntegrator cv(sys, config(CvodeConfig::Method::kAdams));
  ASSERT_TRUE(cv.ok());
  cv.state()[0] = 1.0;
  ASSERT_TRUE(cv.reinit(0.0));
  double t = 0.0;
  CvodeIntegrator::Step st;
  while ((st = cv.step(10.0, &t)) == CvodeIntegrator::Step::kStep) {
  }
  EXPECT_EQ(st, CvodeIntegrator::Step::kFailure);
  EXPECT_LT(cv.lastFlag(), 0);
  EXPECT_NE(cv.message().find("CVode failed (flag "), std::string::npos) << cv.message();
  // A wrong number of root directions is refused, not passed on.
  EXPECT_FALSE(cv.setRootDirections({-1, 1}));
  EXPECT_NE(cv.message().find("CVodeSetRootDirection"), std::string::npos) << cv.message();
  // Interpolating outside the last step is CVODE's error, reported.
  double y = 0.0;
  EXPECT_FALSE(cv.interpolate(1e6, &y));
  EXPECT_NE(cv.message().find("CVodeGetDky failed"), std::string::npos) << cv.message();
}

TEST(CvodeIntegrator, InvalidToleranceFailsTheSetup) {
  Decay sys;
  CvodeConfig c = config(CvodeConfig::Method::kAdams);
  c.rtol = -1.0;
  CvodeIntegrator cv(sys, c);
  EXPECT_FALSE(cv.ok());
  EXPECT_NE(cv.message().find("CVodeSStolerances failed"), std::string::npos) << cv.message();
}


// A stop time: no step goes beyond it, the step that reaches it returns kStop exactly there with
// the closed-form state, and a stop time beyond the range lifts it (integration goes on past).
TEST(CvodeIntegrator, StopsExactlyAtTheStopTime) {
  Decay sys;
  CvodeConfig c = config(CvodeConfig::Method::kAdams);
  c.roots = 0;
  c.root_directions.clear();
  CvodeIntegrator integ(sys, c);
  ASSERT_TRUE(integ.ok()) << integ.message();
  integ.state()[0] = 1.0;
  ASSERT_TRUE(integ.reinit(0.0));
  const double t_stop = 0.3;
  ASSERT_TRUE(integ.setStopTime(t_stop));
  double t = 0.0;
  CvodeIntegrator::Step st = CvodeIntegrator::Step::kStep;
  int steps = 0;
  while (st == CvodeIntegrator::Step::kStep && steps++ < 10000) {
    st = integ.step(10.0, &t);
    ASSERT_LE(t, t_stop);
  }
  ASSERT_EQ(st, CvodeIntegrator::Step::kStop) << integ.message();
  EXPECT_EQ(t, t_stop);
  EXPECT_NEAR(integ.state()[0], std::exp(-sys.k * t_stop), 1e-9);
  ASSERT_TRUE(integ.setStopTime(1e300));
  ASSERT_TRUE(integ.reinit(t));
  EXPECT_EQ(integ.step(10.0, &t), CvodeIntegrator::Step::kStep);
  EXPECT_GT(t, t_stop);
}
}  // namespace
}  // namespace tebench
