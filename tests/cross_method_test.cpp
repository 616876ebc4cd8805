// Cross-method agreement: every registered method on every catalogue problem, measured by the
// one evaluator, against an independent reference (Drake's self-checking examples, Ceres'
// value-parameterised tests over methods x problems).
//
// References: point-mass, the closed forms of docs/closed-forms.md; two-link-line, the convex
// path-coordinate transcription at a fine grid (ipopt, N = 4000), which the tests below also
// check against the indirect method (pmp) and the time-domain collocation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "harness/evaluator.h"
#include "harness/registry.h"
#include "problems/problem_file.h"
#include "tests/testing/closed_forms.h"
#include "tests/testing/test_size.h"

namespace tebench {
namespace {

std::vector<Solution> run(const std::string& method, const OptionMap& opts, const PathProblem& p,
                          const std::vector<double>& eps2) {
  return findMethod(method).make(opts)->solveSweep(p, eps2);
}

const PathProblem& problem(const std::string& name) {
  static std::map<std::string, std::unique_ptr<PathProblem>> cache;
  auto& slot = cache[name];
  if (!slot) slot = std::make_unique<PathProblem>(loadProblem(name));
  return *slot;
}

const std::vector<double> kEps2 = {0.0, 1e-3, 0.1};

// The reference transcription: midpoint rows, second order in cost, without the final check
// (which makes the answer feasible at a first-order cost, docs/method-ipopt.md); its optimum
// exceeds the bounds between rows by O(h), 8e-4 at N = 4000, and comes back `acceptable`.
const OptionMap kReferenceOptions = {{"N", "4000"}, {"torque_at", "midpoint"}, {"final_check", "false"}};

// Reference cost (and motion time) for a catalogue problem at eps2.
std::pair<double, double> reference(const std::string& name, double eps2) {
  if (name == "point-mass") {
    const auto cf = closed_form::pointMassTimeEnergy(2.0, 1.5, 10.0, eps2);
    return {cf.cost, cf.motion_time};
  }
  // Keyed by problem and eps2: each problem gets its own reference.
  static std::map<std::pair<std::string, double>, std::pair<double, double>> cache;
  if (!cache.count({name, eps2})) {
    const auto sols = run("ipopt", kReferenceOptions, problem(name), kEps2);
    for (size_t k = 0; k < kEps2.size(); ++k) {
      EXPECT_TRUE(hasProfile(sols[k].status)) << sols[k].message;
      const Metrics m = evaluate(problem(name), sols[k], kEps2[k]);
      cache[{name, kEps2[k]}] = {m.cost, m.motion_time};
    }
  }
  return cache.at({name, eps2});
}

// What each method promises at its default options, and why.
struct Expectation {
  std::string method;
  double cost_rtol;       // |evaluated cost - reference| / reference
  double violation_tol;   // evaluator's max relative torque-limit violation
};
// How ctest/gtest print a parameter (instead of its bytes).
void PrintTo(const Expectation& e, std::ostream* os) { *os << e.method; }
// Which (problem, eps2) a method addresses is its declared capability set (MethodInfo::
// capabilities); CatalogueAgreement checks that the method keeps to it.

const std::vector<Expectation> kExpect = {
    // CVODE at rtol 1e-10; the violation is the evaluator's chord (b linear in s between 4001
    // samples) across curved saturated arcs: O(h) in s'' with h = s_f / 4000.
    {"bangbang", 1e-6, 2e-3},
    // N = 1000, torque rows at both ends and the midpoint of each interval, then the final
    // check: feasible to 1e-6, first order in cost on saturated arcs (measured 4.8e-4 above the
    // reference on two-link-line at eps2 = 0; 2e-6 at eps2 >= 1e-3 where no bound is active).
    {"ipopt", 1e-3, 1e-6},
    // Hermite-Simpson on 200 segments in time, started from the s-domain optimum mapped to time.
    // With the final check (rows tightened until the profile read with b linear holds the
    // limits to 1e-6): measured 1.1e-3 above the reference at eps2 = 0.
    {"ipopt-time", 2e-3, 1e-6},
    // Shooting converged to a 1e-9 miss with CVODE rtol 1e-10; violation: chords between the
    // recorded samples on bound arcs, as for bangbang.
    {"pmp", 1e-5, 2e-3},
    // 200 stages x 2000 b-points; constraints checked at the stage ends of each transition.
    // First order in the grid spacings: the measured error is ~1 % at eps2 = 0.1, where the
    // motion uses only a small part of the b range (see DpConvergesToTheConvexOptimum).
    {"dp", 2e-2, 1e-3},
    // K = 40 spline coefficients: measured 4.8e-4 (two-link-line) and 1.4e-4 (point mass) at
    // eps2 = 0, less beyond (docs/method-nlopt.md). The spline meets the limits to 1e-6 (its own
    // check) and goes out as smooth arcs the evaluator reads exactly: measured 0 and 3.2e-7.
    {"nlopt", 1e-3, 1e-6},
    // N = 4000, limits at both ends of every interval: first order, measured 1.2e-4 on
    // two-link-line (exact on the point mass, whose switch is a grid point); inside the intervals
    // the excess is O(1/N^2), measured 3e-9 (docs/method-toppra.md).
    {"toppra", 3e-4, 1e-6},
};

class CatalogueAgreement : public ::testing::TestWithParam<std::tuple<Expectation, std::string>> {};

TEST_P(CatalogueAgreement, MatchesReferenceWithinItsTolerance) {
  const auto& [ex, name] = GetParam();
  const PathProblem& p = problem(name);
  const auto sols = run(ex.method, {}, p, kEps2);
  ASSERT_EQ(sols.size(), kEps2.size());
  for (size_t k = 0; k < kEps2.size(); ++k) {
    const double e = kEps2[k];
    SCOPED_TRACE(ex.method + " on " + name + " at eps2 = " + std::to_string(e));
    const std::string why = explainNotApplicable(findMethod(ex.method), p, e);
    if (!why.empty()) {
      EXPECT_EQ(sols[k].status, Status::kNotApplicable) << sols[k].message;
      EXPECT_EQ(sols[k].message, why);  // the method's own check is the declared one
      continue;
    }
    ASSERT_TRUE(hasProfile(sols[k].status)) << toString(sols[k].status) << ": " << sols[k].message;
    const Metrics m = evaluate(p, sols[k], e);
    ASSERT_TRUE(m.valid) << m.error;
    const auto [ref_cost, ref_time] = reference(name, e);
    EXPECT_NEAR(m.cost, ref_cost, ex.cost_rtol * ref_cost);
    EXPECT_LE(m.max_torque_violation, ex.violation_tol);
    EXPECT_EQ(m.start_speed, 0.0);
    EXPECT_EQ(m.end_speed, 0.0);
    // The method's own claim agrees with what the evaluator measured.
    if (std::isfinite(sols[k].cost)) {
      EXPECT_NEAR(sols[k].cost, m.cost, ex.cost_rtol * m.cost);
    }
    EXPECT_GE(sols[k].solve_time_s, 0.0);
  }
}

INSTANTIATE_TEST_SUITE_P(
    AllMethods, CatalogueAgreement,
    ::testing::Combine(::testing::ValuesIn(kExpect), ::testing::Values("point-mass", "two-link-line")),
    [](const auto& param_info) {
      std::string n = std::get<0>(param_info.param).method + "_" + std::get<1>(param_info.param);
      std::replace(n.begin(), n.end(), '-', '_');
      return n;
    });

TEST(CrossMethod, EveryRegisteredMethodIsCovered) {
  for (const auto& m : methodRegistry()) {
    EXPECT_TRUE(std::any_of(kExpect.begin(), kExpect.end(), [&](const auto& e) { return e.method == m.name; }))
        << m.name << " has no expectation in tests/cross_method_test.cpp";
  }
}

// Issue 4: the paper's method against the convex transcription at a fine grid, to 1e-4.
TEST(CrossMethod, PmpMatchesConvexTranscriptionOnTwoLinkLine) {
  TEBENCH_RELEASE_PASS_ONLY();
  const std::vector<double> eps2 = {1e-1, 1e-2, 1e-3, 1e-4, 5.8e-5, 1e-5};
  const PathProblem& p = problem("two-link-line");
  const auto pmp = run("pmp", {}, p, eps2);
  const auto ipo = run("ipopt", kReferenceOptions, p, eps2);
  const auto col = run("ipopt-time", {{"N", "800"}, {"final_check", "false"}}, p, eps2);
  for (size_t k = 0; k < eps2.size(); ++k) {
    SCOPED_TRACE("eps2 = " + std::to_string(eps2[k]));
    ASSERT_TRUE(hasProfile(pmp[k].status)) << pmp[k].message;
    ASSERT_TRUE(hasProfile(ipo[k].status)) << ipo[k].message;
    ASSERT_TRUE(hasProfile(col[k].status)) << col[k].message;
    const double a = evaluate(p, pmp[k], eps2[k]).cost;
    const double b = evaluate(p, ipo[k], eps2[k]).cost;
    const double c = evaluate(p, col[k], eps2[k]).cost;
    EXPECT_NEAR(a, b, 1e-4 * b);
    EXPECT_NEAR(c, b, 1e-4 * b);
    // and the shooting's own cost (integrated along its trajectory) agrees too
    EXPECT_NEAR(pmp[k].cost, b, 1e-4 * b);
  }
}

// As eps2 -> 0 every method's motion time approaches the time-optimal one, from above.
TEST(CrossMethod, TimeEnergyMotionTimeApproachesBangBang) {
  const PathProblem& p = problem("two-link-line");
  const auto bb = run("bangbang", {}, p, {0.0});
  ASSERT_EQ(bb[0].status, Status::kSolved) << bb[0].message;
  const double T0 = evaluate(p, bb[0], 0.0).motion_time;

  const std::vector<double> eps2 = {1e-3, 1e-4, 1e-5, 1e-6};
  const auto pmp = run("pmp", {}, p, eps2);
  double prev = INFINITY;
  int solved = 0;
  for (size_t k = 0; k < eps2.size(); ++k) {
    if (!hasProfile(pmp[k].status)) break;  // the continuation may stop (sensitivity wall)
    const double T = evaluate(p, pmp[k], eps2[k]).motion_time;
    EXPECT_LT(T, prev) << "eps2 = " << eps2[k];
    EXPECT_GT(T, T0 * (1 - 1e-6)) << "eps2 = " << eps2[k];
    prev = T;
    ++solved;
  }
  ASSERT_GE(solved, 3) << "pmp should reach at least eps2 = 1e-5 on two-link-line";
  // At eps2 = 1e-5 the time-energy motion is within 1 % of time-optimal (it is 0.44 % here).
  EXPECT_LT(prev, 1.01 * T0);

  // The direct methods at eps2 = 0 reproduce the bang-bang time within their discretisation.
  const auto ipo = run("ipopt", {{"N", "2000"}, {"torque_at", "midpoint"}, {"final_check", "false"}}, p, {0.0});
  ASSERT_TRUE(hasProfile(ipo[0].status)) << ipo[0].message;
  EXPECT_NEAR(evaluate(p, ipo[0], 0.0).motion_time, T0, 2e-5 * T0);
}

// Issue 5: DP's cost error against the convex optimum shrinks under grid refinement.
TEST(CrossMethod, DpConvergesToTheConvexOptimum) {
  const PathProblem& p = problem("two-link-line");
  const double eps2 = 1e-3;
  const double ref = reference("two-link-line", eps2).first;
  double prev = INFINITY;
  for (int n : {50, 100, 200}) {
    const auto sol = run("dp", {{"stages", std::to_string(n)}, {"velocity_points", std::to_string(10 * n)}}, p, {eps2});
    ASSERT_TRUE(hasProfile(sol[0].status)) << sol[0].message;
    const double err = std::abs(evaluate(p, sol[0], eps2).cost - ref) / ref;
    EXPECT_LT(err, 0.75 * prev) << "grid " << n << " x " << 10 * n;
    prev = err;
  }
}

}  // namespace
}  // namespace tebench
