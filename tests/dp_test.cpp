// Tests of the phase-plane dynamic programming method (methods/dp, issue 5). Every solution is
// measured with the independent evaluator, not only with the method's own numbers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "harness/evaluator.h"
#include "methods/dp/dp.h"
#include "problems/problem_file.h"
#include "tests/testing/closed_forms.h"
#include "tests/testing/test_size.h"

namespace tebench {
namespace {

// point-mass.json: m = 2 kg, D = 1.5 m, |tau| <= 10 N.
constexpr double kMass = 2.0, kDistance = 1.5, kForce = 10.0;

DpOptions grid(int stages, int velocity_points, int threads = 1) {
  DpOptions o;
  o.stages = stages;
  o.velocity_points = velocity_points;
  o.threads = threads;
  return o;
}

// Least-squares slope of log(err) against log(N_s): minus the convergence order.
double observedOrder(const std::vector<int>& Ns, const std::vector<double>& err) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(Ns.size());
  for (size_t i = 0; i < Ns.size(); ++i) {
    const double x = std::log(static_cast<double>(Ns[i])), y = std::log(err[i]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  return -(n * sxy - sx * sy) / (n * sxx - sx * sx);
}

// With eps2 = 0 the grid top is the discrete max-acceleration / max-deceleration envelope, so the
// bang-bang profile lies on the grid and even N_s puts the switch on a stage: the optimum of the
// transcription is the exact optimum, whatever N_v.
TEST(DpPointMass, TimeOptimalIsExactOnTheEnvelope) {
  const PathProblem problem = loadProblem("point-mass");
  const double T = closed_form::pointMassTimeOptimal(kMass, kDistance, kForce);
  for (int nv : {2, 7, 50}) {
    const Solution sol = solveDp(problem, 0.0, grid(40, nv));
    ASSERT_EQ(sol.status, Status::kSolved) << sol.message;
    const Metrics m = evaluate(problem, sol, 0.0);
    ASSERT_TRUE(m.valid) << m.error;
    // 1e-9: rounding of the envelope LP and of the evaluator's sums, far below any grid effect
    EXPECT_NEAR(m.motion_time, T, 1e-9 * T) << "N_v = " << nv;
    EXPECT_NEAR(sol.motion_time, T, 1e-9 * T) << "N_v = " << nv;
    EXPECT_LE(m.max_torque_violation, 2e-9);  // the admissibility slack (kTorqueSlack) and rounding
  }
}

// For eps2 > 0 the grid error of a b-grid DP is of order (N_s / N_v) (torque jumps where the
// optimum crosses grid lines, see docs/method-dp.md), so convergence needs N_v to grow faster
// than N_s: the refinement path here is N_v = N_s^2 / 5.
class DpPointMassConvergence : public ::testing::TestWithParam<double> {};

TEST_P(DpPointMassConvergence, CostErrorShrinksUnderRefinement) {
  const double eps2 = GetParam();
  const PathProblem problem = loadProblem("point-mass");
  const closed_form::PointMassOptimum opt = closed_form::pointMassTimeEnergy(kMass, kDistance, kForce, eps2);
  const std::vector<int> Ns = {20, 40, 80};
  std::vector<double> err;
  for (int ns : Ns) {
    const Solution sol = solveDp(problem, eps2, grid(ns, ns * ns / 5, 2));
    ASSERT_EQ(sol.status, Status::kSolved) << sol.message;
    const Metrics m = evaluate(problem, sol, eps2);
    ASSERT_TRUE(m.valid) << m.error;
    // The point mass has constant m and c = 0: every profile the DP returns is feasible (up to the
    // slack), so its measured cost cannot beat the true optimum.
    EXPECT_LE(m.max_torque_violation, 2e-9);
    EXPECT_GE(m.cost, opt.cost - 1e-9 * opt.cost) << "N_s = " << ns;
    err.push_back(std::abs(m.cost - opt.cost));
    std::printf("point-mass eps2 = %g: N_s = %d, N_v = %d: cost %.9f (closed form %.9f), error %.3e\n", eps2, ns,
                ns * ns / 5, m.cost, opt.cost, err.back());
  }
  for (size_t i = 1; i < err.size(); ++i) EXPECT_LT(err[i], err[i - 1]) << "N_s = " << Ns[i];
  const double order = observedOrder(Ns, err);
  std::printf("point-mass eps2 = %g: observed order in N_s (N_v = N_s^2/5): %.2f\n", eps2, order);
  RecordProperty("observed_order", std::to_string(order));
  // Expected about 2 (measured 1.5 to 2); at least first order is what the analysis guarantees.
  EXPECT_GT(order, 1.0);
}

INSTANTIATE_TEST_SUITE_P(Eps2, DpPointMassConvergence, ::testing::Values(1e-3, 0.1),
                         [](const auto& p) { return p.param == 1e-3 ? "eps2_1e_3" : "eps2_0_1"; });

// Checking the torque limits only at the stages: along a transition (constant s'', b linear in s)
// tau(s) is smooth and within the limits at both ends, so it exceeds them by at most
// h^2/8 max |d^2 tau / ds^2|, where tau'' = m'' a + c'' b + 4 c' a + g''. This is that bound,
// relative to the limit, for a profile with stage spacing h.
class StageCheckBound {
 public:
  explicit StageCheckBound(const PathProblem& problem) : problem_(problem) {
    const int n = problem.dof();
    const double sf = problem.length();
    m2_ = c2_ = g2_ = c1_ = VectorXd::Zero(n);
    // max over the path of |m''|, |c''|, |g''| (central differences of the exact first
    // derivatives) and |c'|, per joint
    const int samples = 2000;
    const double ds = 1e-5 * sf;
    for (int k = 0; k <= samples; ++k) {
      const double s = std::clamp(sf * k / samples, ds, sf - ds);
      const PathPoint pp = problem.evaluate(s + ds), pm = problem.evaluate(s - ds), p0 = problem.evaluate(s);
      m2_ = m2_.cwiseMax(((pp.dm - pm.dm) / (2 * ds)).cwiseAbs());
      c2_ = c2_.cwiseMax(((pp.dc - pm.dc) / (2 * ds)).cwiseAbs());
      g2_ = g2_.cwiseMax(((pp.dg - pm.dg) / (2 * ds)).cwiseAbs());
      c1_ = c1_.cwiseMax(p0.dc.cwiseAbs());
    }
  }
  double operator()(const Solution& sol) const {
    double amax = 0.0, bmax = 0.0, h = 0.0;
    for (size_t k = 0; k + 1 < sol.s.size(); ++k) {
      const double b0 = sol.sdot[k] * sol.sdot[k], b1 = sol.sdot[k + 1] * sol.sdot[k + 1];
      amax = std::max(amax, std::abs(b1 - b0) / (2 * (sol.s[k + 1] - sol.s[k])));
      bmax = std::max(bmax, std::max(b0, b1));
      h = std::max(h, sol.s[k + 1] - sol.s[k]);
    }
    double bound = 0.0;
    for (int i = 0; i < problem_.dof(); ++i) {
      const double lim = std::min(std::abs(problem_.limits().tau_max[i]), std::abs(problem_.limits().tau_min[i]));
      bound = std::max(bound, h * h / 8 * (m2_[i] * amax + c2_[i] * bmax + 4 * c1_[i] * amax + g2_[i]) / lim);
    }
    return bound;
  }

 private:
  const PathProblem& problem_;
  VectorXd m2_, c2_, g2_, c1_;
};

// Two-link arm: no closed form. The cost must converge under refinement (differences to the
// finest grid shrink) and the DP's own trapezoid cost must approach the evaluator's.
TEST(DpTwoLink, CostConvergesUnderRefinement) {
  const PathProblem problem = loadProblem("two-link-line");
  const StageCheckBound bound(problem);
  const double eps2 = 1e-3;
  const std::vector<int> Ns = {16, 32, 64, 128};
  std::vector<double> cost, claim_gap;
  for (int ns : Ns) {
    const int nv = ns * ns / 4;
    const Solution sol = solveDp(problem, eps2, grid(ns, nv, 2));
    ASSERT_EQ(sol.status, Status::kSolved) << sol.message;
    const Metrics m = evaluate(problem, sol, eps2);
    ASSERT_TRUE(m.valid) << m.error;
    cost.push_back(m.cost);
    claim_gap.push_back(std::abs(sol.cost - m.cost));
    std::printf("two-link eps2 = %g: N_s = %d, N_v = %d: measured cost %.9f, own cost %.9f, violation %.2e\n", eps2,
                ns, nv, m.cost, sol.cost, m.max_torque_violation);
    EXPECT_LE(m.max_torque_violation, bound(sol) + 2e-9) << "N_s = " << ns;  // 2e-9: the slack at the stages
  }
  std::vector<double> diff;
  for (size_t i = 0; i + 1 < cost.size(); ++i) diff.push_back(std::abs(cost[i] - cost.back()));
  for (size_t i = 1; i < diff.size(); ++i) EXPECT_LT(diff[i], diff[i - 1]) << "N_s = " << Ns[i];
  for (size_t i = 1; i < claim_gap.size(); ++i) EXPECT_LT(claim_gap[i], claim_gap[i - 1]) << "N_s = " << Ns[i];
  // Successive differences give the order without knowing the limit.
  const double order1 = std::log2((cost[0] - cost[1]) / (cost[1] - cost[2]));
  const double order2 = std::log2((cost[1] - cost[2]) / (cost[2] - cost[3]));
  std::printf("two-link eps2 = %g: order from successive differences %.2f, %.2f; Richardson limit %.9f\n", eps2,
              order1, order2, cost[3] - (cost[2] - cost[3]) / (std::pow(2.0, order2) - 1.0));
  RecordProperty("observed_order", std::to_string(order2));
  EXPECT_GT(order2, 1.0);
}

// Time-optimal two-link profiles ride the torque limits, so here the violation between stages is
// not zero: it must stay within the bound and shrink like h^2.
TEST(DpTwoLink, TorqueViolationIsWithinTheStageCheck) {
  const PathProblem problem = loadProblem("two-link-line");
  const StageCheckBound bound(problem);
  std::vector<double> viol;
  for (int n : {50, 100, 200, 400}) {
    DpOptions o = grid(n, n, 2);
    o.final_check = false;  // the grid's own excess (the flag: FinalCheckFlagsExcessBetweenStages)
    const Solution sol = solveDp(problem, 0.0, o);
    ASSERT_TRUE(hasProfile(sol.status)) << sol.message;
    const Metrics m = evaluate(problem, sol, 0.0);
    ASSERT_TRUE(m.valid) << m.error;
    std::printf("two-link eps2 = 0: N = %d: T = %.9f, violation %.3e, bound %.3e\n", n, m.motion_time,
                m.max_torque_violation, bound(sol));
    EXPECT_LE(m.max_torque_violation, bound(sol) + 2e-9) << "N = " << n;
    viol.push_back(m.max_torque_violation);
  }
  EXPECT_GT(viol.front(), 0.0);
  EXPECT_LT(viol.back(), viol.front() / 16);  // 8x finer: h^2 gives 64x, ask for 16x
}

// The final check reads the profile between the stages as the evaluator does. On two-link-line at
// 50 x 50 the torque exceeds a limit inside a stage by ~8e-6 (> 1e-6) without it (status
// `acceptable`, the evaluator measuring the same excess); with it (the default) the violated
// intervals' limits are tightened and the DP re-run, and the answer is solved and feasible. (The
// flag of what tightening cannot fix: RandomProblems.FormerlyInfeasibleClaimsAreFeasibleOrFlagged.)
TEST(DpTwoLink, FinalCheckTightensExcessBetweenStages) {
  const PathProblem problem = loadProblem("two-link-line");
  DpOptions off = grid(50, 50, 2);
  off.final_check = false;
  const Solution kept = solveDp(problem, 0.0, off);
  ASSERT_EQ(kept.status, Status::kAcceptable) << kept.message;
  EXPECT_NE(kept.message.find("final check off"), std::string::npos) << kept.message;
  const Metrics m = evaluate(problem, kept, 0.0);
  ASSERT_TRUE(m.valid) << m.error;
  EXPECT_GT(m.max_torque_violation, 1e-6);
  EXPECT_NEAR(kept.details.numbers.at("checked_torque_violation"), m.max_torque_violation,
              0.05 * m.max_torque_violation);
  const Solution checked = solveDp(problem, 0.0, grid(50, 50, 2));
  ASSERT_EQ(checked.status, Status::kSolved) << checked.message;
  EXPECT_GE(checked.details.numbers.at("tightening_rounds"), 1.0);
  const Metrics mc = evaluate(problem, checked, 0.0);
  ASSERT_TRUE(mc.valid) << mc.error;
  EXPECT_LE(mc.max_torque_violation, 1e-6);
  // The tightening costs time, not much accuracy: within 1 % of the unchecked cost at this grid.
  EXPECT_NEAR(mc.cost, m.cost, 1e-2 * m.cost);
}

// The final check on two-link-line at the defaults (200 x 1000): its time is recorded and is part
// of the solve's. Its share is measured in bench/bench_dp.cpp (check_ms), not asserted here: a
// share of wall time depends on the machine's load.
TEST(DpTwoLink, FinalCheckIsTimed) {
  const PathProblem problem = loadProblem("two-link-line");
  DpOptions o;
  o.threads = 1;
  const Solution sol = solveDp(problem, 1e-3, o);
  ASSERT_TRUE(hasProfile(sol.status)) << sol.message;
  const double check = sol.details.numbers.at("final_check_time_s");
  std::printf("dp two-link-line defaults: solve %.1f ms, of which final check %.2f ms (%.1f %%), %g rounds\n",
              1e3 * sol.solve_time_s, 1e3 * check, 100.0 * check / sol.solve_time_s,
              sol.details.numbers.at("tightening_rounds"));
  EXPECT_GT(check, 0.0);
  EXPECT_LE(check, sol.solve_time_s);
}

// The capped second pass spends the N_v points on the range the optimum uses. It keeps the
// cheaper profile by its own cost, which cannot fail; what can: measured by the evaluator against
// an independent reference (the point mass's closed form), the kept profile is never further
// from the optimum than the single pass's, and at large eps2 (the optimum far below the envelope)
// the capped pass is used and closer. On two-link-line it must win by the evaluator's cost there.
TEST(DpCapPass, ImprovesLargeEps2AndNeverLoses) {
  const PathProblem pm = loadProblem("point-mass");
  for (double eps2 : {1e-3, 0.1, 1.0}) {
    DpOptions plain = grid(100, 300, 2), capped = grid(100, 300, 2);
    plain.cap_pass = false;
    const Solution a = solveDp(pm, eps2, plain), b = solveDp(pm, eps2, capped);
    ASSERT_EQ(a.status, Status::kSolved) << a.message;
    ASSERT_EQ(b.status, Status::kSolved) << b.message;
    const double ref = closed_form::pointMassTimeEnergy(kMass, kDistance, kForce, eps2).cost;
    const double ea = std::abs(evaluate(pm, a, eps2).cost - ref) / ref;
    const double eb = std::abs(evaluate(pm, b, eps2).cost - ref) / ref;
    std::printf("point-mass eps2 = %g, 100 x 300: cost error %.3e without, %.3e with the capped pass\n", eps2, ea, eb);
    EXPECT_LE(eb, ea) << "eps2 = " << eps2;
    if (eps2 >= 0.1) {
      EXPECT_EQ(b.details.text.at("cap_pass"), "used");
      EXPECT_LT(eb, 0.5 * ea) << "eps2 = " << eps2;
    }
  }
  const PathProblem problem = loadProblem("two-link-line");
  for (double eps2 : {1e-3, 0.1, 1.0}) {
    DpOptions plain = grid(100, 300, 2), capped = grid(100, 300, 2);
    plain.cap_pass = false;
    const Solution a = solveDp(problem, eps2, plain), b = solveDp(problem, eps2, capped);
    ASSERT_EQ(a.status, Status::kSolved) << a.message;
    ASSERT_EQ(b.status, Status::kSolved) << b.message;
    const Metrics ma = evaluate(problem, a, eps2), mb = evaluate(problem, b, eps2);
    std::printf("two-link eps2 = %g, 100 x 300: measured cost %.6f without, %.6f with the capped pass (%s)\n", eps2,
                ma.cost, mb.cost, b.details.text.count("cap_pass") ? b.details.text.at("cap_pass").c_str() : "not run");
    if (eps2 >= 0.1) {
      EXPECT_EQ(b.details.text.at("cap_pass"), "used");
      EXPECT_LT(mb.cost, ma.cost) << "eps2 = " << eps2;
      EXPECT_LE(mb.max_torque_violation, 2e-9);
    }
  }
}

TEST(DpThreads, TwoThreadsGiveTheSameProfileAsOne) {
  const PathProblem problem = loadProblem("two-link-line");
  for (double eps2 : {0.0, 1e-3}) {
    const Solution one = solveDp(problem, eps2, grid(150, 300, 1));
    ASSERT_EQ(one.status, Status::kSolved) << one.message;
    // With 3 and 4 threads the last stage's single row falls to a helper's range (the caller
    // computes it when that helper has not started by then).
    for (int t : {2, 3, 4}) {
      const Solution many = solveDp(problem, eps2, grid(150, 300, t));
      ASSERT_EQ(many.status, Status::kSolved) << many.message;
      EXPECT_EQ(many.details.numbers.at("threads"), t);
      EXPECT_EQ(one.s, many.s);
      EXPECT_EQ(one.sdot, many.sdot) << t << " threads, eps2 = " << eps2;
      EXPECT_EQ(one.cost, many.cost);
      EXPECT_EQ(one.details.numbers.at("transitions"), many.details.numbers.at("transitions"));
      // the final check split into parts measures the same numbers
      EXPECT_EQ(one.details.numbers.at("checked_torque_violation"),
                many.details.numbers.at("checked_torque_violation"));
    }
  }
}

TEST(DpThreads, PooledTeamsGiveTheSameAnswerRepeatedlyAndConcurrently) {
  // The thread teams are kept between solves: a team used again (after solves of other sizes,
  // and by several solves running at once from different threads of the caller) gives the same
  // answer as a 1-thread solve, bit for bit.
  const PathProblem problem = loadProblem("two-link-line");
  const Solution one = solveDp(problem, 1e-3, grid(120, 256, 1));
  ASSERT_EQ(one.status, Status::kSolved) << one.message;
  for (int round = 0; round < 3; ++round) {
    std::vector<Solution> sols(4);
    std::vector<std::thread> callers;
    for (size_t c = 0; c < sols.size(); ++c)
      callers.emplace_back([&, c] { sols[c] = solveDp(problem, 1e-3, grid(120, 256, 2 + static_cast<int>(c % 2))); });
    for (auto& th : callers) th.join();
    for (const Solution& sol : sols) {
      ASSERT_EQ(sol.status, Status::kSolved) << sol.message;
      EXPECT_EQ(one.sdot, sol.sdot) << "round " << round;
      EXPECT_EQ(one.cost, sol.cost);
      EXPECT_EQ(one.details.numbers.at("transitions"), sol.details.numbers.at("transitions"));
    }
  }
}

TEST(DpThreads, MeasuredSharesAndEmptyBlocksKeepTheAnswerBitForBit) {
  // After its first pass a team knows its workers' measured speeds, and every later layout gives
  // them unequal shares of a stage (the measured rates are never exactly equal; the shares stay
  // within 15 % of equal); the outer edge blocks of the first and last ranges are empty and never
  // claimed. Over a family of problems, eps2 and grid shapes (odd sizes, so that the cuts fall
  // anywhere) and repeated solves of 2 and 3 threads, the answer is the 1-thread one bit for bit.
  struct Case {
    const char* problem;
    double eps2;
    int stages, velocity_points;
  };
  const std::vector<Case> cases = {{"two-link-line", 0.0, 97, 333},   {"two-link-line", 0.1, 64, 257},
                                   {"point-mass", 1e-3, 81, 199},      {"two-link-asymmetric", 1e-3, 75, 301},
                                   {"puma560-joint-spline", 1e-3, 60, 230}, {"two-link-arc", 1.0, 70, 211}};
  for (const Case& c : cases) {
    const PathProblem problem = loadProblem(c.problem);
    const Solution one = solveDp(problem, c.eps2, grid(c.stages, c.velocity_points, 1));
    ASSERT_TRUE(hasProfile(one.status)) << c.problem << ": " << one.message;
    for (int round = 0; round < 3; ++round)
      for (int t : {2, 3}) {
        const Solution many = solveDp(problem, c.eps2, grid(c.stages, c.velocity_points, t));
        ASSERT_EQ(many.status, one.status) << c.problem << ": " << many.message;
        EXPECT_EQ(many.details.numbers.at("threads"), t);
        EXPECT_EQ(one.sdot, many.sdot) << c.problem << ", eps2 = " << c.eps2 << ", " << t << " threads, round "
                                       << round;
        EXPECT_EQ(one.cost, many.cost);
        EXPECT_EQ(one.details.numbers.at("transitions"), many.details.numbers.at("transitions"));
      }
  }
}

TEST(DpStatus, GridTooCoarseIsInfeasibleWithTheSizes) {
  for (const std::string name : {"point-mass", "two-link-line"}) {
    const PathProblem problem = loadProblem(name);
    // One interval: both of its ends are at rest, so no transition has a finite time.
    const Solution sol = solveDp(problem, 1e-3, grid(1, 50));
    EXPECT_EQ(sol.status, Status::kInfeasible) << name;
    EXPECT_NE(sol.message.find("N_s = 1"), std::string::npos) << sol.message;
    EXPECT_NE(sol.message.find("N_v = 50"), std::string::npos) << sol.message;
    EXPECT_TRUE(sol.s.empty());
    EXPECT_FALSE(std::isinf(sol.cost));
    EXPECT_FALSE(hasProfile(sol.status));
  }
}

TEST(DpStatus, TimeLimitIsAStatus) {
  const PathProblem problem = loadProblem("two-link-line");
  DpOptions o = grid(300, 300);
  o.time_limit_s = 1e-9;
  const Solution sol = solveDp(problem, 1e-3, o);
  EXPECT_EQ(sol.status, Status::kTimeLimit);
  EXPECT_NE(sol.message.find("time limit"), std::string::npos) << sol.message;
}

TEST(DpOptions, BadOptionsAreRejected) {
  const MethodInfo info = dpMethodInfo();
  EXPECT_EQ(info.name, "dp");
  EXPECT_NO_THROW(info.make(
      {{"stages", "20"}, {"velocity_points", "30"}, {"threads", "2"}, {"time_limit_s", "5"}, {"cap_pass", "false"}}));
  for (const OptionMap& bad : std::vector<OptionMap>{{{"stages", "0"}},
                                                     {{"stages", "ten"}},
                                                     {{"velocity_points", "1"}},
                                                     {{"threads", "-1"}},
                                                     {{"time_limit_s", "0"}},
                                                     {{"cap_pass", "maybe"}},
                                                     {{"stages", "100000"}, {"velocity_points", "100000"}},
                                                     {{"grid", "mvc"}}}) {
    EXPECT_THROW(info.make(bad), InputError) << bad.begin()->first << "=" << bad.begin()->second;
  }
  const PathProblem problem = loadProblem("point-mass");
  DpOptions o = grid(10, 10);
  EXPECT_THROW(solveDp(problem, -1.0, o), InputError);
  EXPECT_THROW(solveDp(problem, std::nan(""), o), InputError);
  o.velocity_points = 1;
  EXPECT_THROW(solveDp(problem, 0.0, o), InputError);
  EXPECT_FALSE(o.validate().empty());
}

// Every catalogue problem, eps2 from 0 to 1, through the registry's interface.
TEST(DpCatalogue, EveryProblemAndEps2GivesAMeasurableProfile) {
  const MethodInfo info = dpMethodInfo();
  // A coarse grid exceeds the limits between stages on some problems (2.8e-5 on
  // planar3r-csv-spline): the final check off reports it as `acceptable` (the flag is tested in
  // FinalCheckFlagsExcessBetweenStages).
  const auto method =
      info.make({{"stages", "60"}, {"velocity_points", "120"}, {"threads", "2"}, {"final_check", "false"}});
  // Under the sanitizers (~10x slower: 130 s of a loaded machine for the whole catalogue) every
  // third problem at three eps2: the same code paths on planar, spatial and Cartesian problems.
  const std::vector<std::string> names = catalogueNames();
  const size_t stride = tebench::testing::bySize<size_t>(1, 3);
  for (size_t k = 0; k < names.size(); k += stride) {
    const std::string& name = names[k];
    const PathProblem problem = loadProblem(name);
    const std::vector<double> eps2 = tebench::testing::bySize<std::vector<double>>({0.0, 1e-5, 1e-3, 0.1, 1.0}, {0.0, 1e-3, 1.0});
    const std::vector<Solution> sols = method->solveSweep(problem, eps2);
    ASSERT_EQ(sols.size(), eps2.size());
    double prev_time = 0.0;
    for (size_t i = 0; i < eps2.size(); ++i) {
      const Solution& sol = sols[i];
      ASSERT_TRUE(hasProfile(sol.status)) << name << " eps2 = " << eps2[i] << ": " << sol.message;
      // 60 stages: 1000 evaluator intervals resolve them; the error estimate is not needed here.
      EvalOptions eval;
      eval.intervals = 1000;
      eval.estimate_error = false;
      const Metrics m = evaluate(problem, sol, eps2[i], eval);
      ASSERT_TRUE(m.valid) << name << ": " << m.error;
      EXPECT_TRUE(std::isfinite(m.cost) && std::isfinite(sol.cost));
      EXPECT_NEAR(m.start_speed, 0.0, 0.0);
      EXPECT_NEAR(m.end_speed, 0.0, 0.0);
      // Own (trapezoid) cost vs measured: a coarse grid, so a loose 2 % (it converges, see above).
      EXPECT_NEAR(sol.cost, m.cost, 0.02 * m.cost) << name << " eps2 = " << eps2[i];
      // The DP minimises exactly over one grid, so its motion time cannot decrease with eps2
      // (trading time for torque); 1e-12 for rounding of equal times.
      EXPECT_GE(sol.motion_time, prev_time - 1e-12) << name << " eps2 = " << eps2[i];
      prev_time = sol.motion_time;
    }
  }
}

}  // namespace
}  // namespace tebench
