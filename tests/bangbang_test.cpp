// Tests of the time-optimal bang-bang integrator (methods/bangbang): analytic anchors, the
// independent evaluator, saturation, convergence in the integrator tolerance, switching points.
#include "methods/bangbang/bangbang.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "harness/evaluator.h"
#include "methods/common/capabilities.h"
#include "harness/registry.h"
#include "problems/paths.h"
#include "problems/planar2r.h"
#include "problems/point_mass.h"
#include "problems/problem_file.h"
#include "tests/testing/closed_forms.h"
#include "tests/testing/random_problems.h"
#include "tests/testing/test_size.h"

namespace tebench {
namespace {

PathProblem pointMassProblem(double mass, double gravity_force, double distance, double tau_min,
                             double tau_max) {
  Limits lim;
  lim.tau_min = VectorXd::Constant(1, tau_min);
  lim.tau_max = VectorXd::Constant(1, tau_max);
  return PathProblem("point-mass-test", std::make_unique<PointMass>(mass, gravity_force),
                     std::make_unique<JointLinePath>(VectorXd::Zero(1), VectorXd::Constant(1, distance)),
                     lim);
}

// The catalogue arm (Shiller's Table 1) on a joint-space spline whose elbow reverses: the arm has
// to slow down in the middle, with switching points on the MVC.
PathProblem twoLinkSpline(std::vector<Eigen::Vector2d> waypoints) {
  std::vector<VectorXd> w;
  for (const auto& p : waypoints) w.emplace_back(p);
  Limits lim;
  lim.tau_max = Eigen::Vector2d(40.0, 20.0);
  lim.tau_min = -lim.tau_max;
  return PathProblem("two-link-spline", std::make_unique<Planar2R>(Planar2RParams{}),
                     std::make_unique<JointSplinePath>(w), lim);
}

// Relative distance of the nearest joint to its torque limit at (s, a, b), and the largest
// relative excess over a limit (<= 0 when inside).
struct LimitDistance {
  double nearest, excess;
};
LimitDistance limitDistance(const PathProblem& pb, const PathPoint& p, double a, double b) {
  const VectorXd tau = PathProblem::torque(p, a, b);
  LimitDistance d{1e300, -1e300};
  for (int i = 0; i < pb.dof(); ++i) {
    const double up = (pb.limits().tau_max[i] - tau[i]) / std::abs(pb.limits().tau_max[i]);
    const double lo = (tau[i] - pb.limits().tau_min[i]) / std::abs(pb.limits().tau_min[i]);
    d.nearest = std::min({d.nearest, std::abs(up), std::abs(lo)});
    d.excess = std::max({d.excess, -up, -lo});
  }
  return d;
}

TEST(BangBang, PointMassMatchesClosedForm) {
  const PathProblem pb = loadProblem("point-mass");
  const Solution sol = solveBangBang(pb, 0.0);
  ASSERT_EQ(sol.status, Status::kSolved) << sol.message;
  const double T = closed_form::pointMassTimeOptimal(2.0, 1.5, 10.0);
  // The arcs are polynomials in time, which Adams integrates exactly up to rounding and the
  // fixed-point corrector's tolerance: far better than the issue's 1e-6.
  EXPECT_NEAR(sol.motion_time / T - 1.0, 0.0, 1e-9);
  // The profile is exactly piecewise linear in b = s'^2 with its junction at D/2 on the
  // evaluator's grid, so the evaluator's time is exact too.
  const Metrics m = evaluate(pb, sol, 0.0);
  ASSERT_TRUE(m.valid) << m.error;
  EXPECT_NEAR(m.motion_time / T - 1.0, 0.0, 1e-9);
  EXPECT_LT(m.max_torque_violation, 1e-9);
  EXPECT_EQ(sol.details.numbers.at("switching_points"), 0.0);
}

TEST(BangBang, PointMassWithGravityMatchesClosedForm) {
  // m s'' + f_g = tau, |tau| <= F: accelerate at a1 = (F - f_g)/m, decelerate at a2 = (F + f_g)/m.
  // Peak speed v at the switch s1: v^2 = 2 a1 s1 = 2 a2 (D - s1), so s1 = a2 D / (a1 + a2) and
  // T = v/a1 + v/a2.
  const double m = 2.0, fg = 4.0, F = 10.0, D = 1.5;
  const PathProblem pb = pointMassProblem(m, fg, D, -F, F);
  const Solution sol = solveBangBang(pb, 0.0);
  ASSERT_EQ(sol.status, Status::kSolved) << sol.message;
  const double a1 = (F - fg) / m, a2 = (F + fg) / m;
  const double s1 = a2 * D / (a1 + a2), v = std::sqrt(2.0 * a1 * s1);
  const double T = v / a1 + v / a2;
  EXPECT_NEAR(sol.motion_time / T - 1.0, 0.0, 1e-9);
  const Metrics met = evaluate(pb, sol, 0.0);
  ASSERT_TRUE(met.valid) << met.error;
  // The junction s1 = 1.05 is not on the evaluator's grid: the one interval containing it has
  // b linear across a kink, which costs O(h^2) relative time; h = D/4000.
  EXPECT_NEAR(met.motion_time / T - 1.0, 0.0, 1e-6);
  EXPECT_LT(met.max_torque_violation, 1e-9);
}

TEST(BangBang, EpsilonPositiveIsNotApplicable) {
  const PathProblem pb = loadProblem("two-link-line");
  const Solution sol = solveBangBang(pb, 1e-3);
  EXPECT_EQ(sol.status, Status::kNotApplicable);
  EXPECT_FALSE(sol.message.empty());
  EXPECT_THROW(solveBangBang(pb, -1.0), InputError);
  // Through the registry, as the harness calls it.
  auto method = findMethod("bangbang").make({});
  EXPECT_EQ(method->solve(pb, 0.1).status, Status::kNotApplicable);
  EXPECT_THROW(findMethod("bangbang").make({{"no_such_option", "1"}}), InputError);
  EXPECT_THROW(findMethod("bangbang").make({{"rtol", "-1"}}), InputError);
}

TEST(BangBang, LimitsAndUnsupportedProblemsGiveStatuses) {
  // A problem that needs 4 arcs (two switching points) with room for 2: iteration_limit naming s.
  const PathProblem pb = twoLinkSpline({{0.0, 0.3}, {1.0, 0.3}, {1.0, 1.3}, {2.0, 1.3}});
  BangBangOptions few;
  few.max_arcs = 2;
  const Solution si = solveBangBang(pb, 0.0, few);
  EXPECT_EQ(si.status, Status::kIterationLimit);
  EXPECT_NE(si.message.find("s = "), std::string::npos) << si.message;
  BangBangOptions quick;
  quick.time_limit_s = 1e-9;
  EXPECT_EQ(solveBangBang(pb, 0.0, quick).status, Status::kTimeLimit);
  BangBangOptions bad;
  bad.profile_points = 1;
  EXPECT_THROW(solveBangBang(pb, 0.0, bad), InputError);
}

// Seeded randomised regression (the input is printed on failure): the two-link arm on random
// joint splines with and without gravity, most of which reach the MVC. Every solve must succeed,
// converge (default vs tight tolerance) and pass the evaluator.
TEST(BangBang, RandomSplinesSolveAndConverge) {
  TEBENCH_RELEASE_PASS_ONLY();
  std::mt19937 rng(20261212);
  std::uniform_real_distribution<double> coord(-2.5, 2.5);
  int with_switches = 0, cases = 0;
  double max_violation = 0.0;
  for (int it = 0; cases < 40; ++it) {
    std::vector<Eigen::Vector2d> w;
    for (int k = 0; k < 2 + it % 4; ++k) w.emplace_back(coord(rng), coord(rng));
    std::vector<VectorXd> wx(w.begin(), w.end());
    Planar2RParams prm;
    prm.gravity = (it % 3 == 0) ? 9.81 : 0.0;
    Limits lim;
    lim.tau_max = Eigen::Vector2d(40.0, 20.0);
    lim.tau_min = -lim.tau_max;
    const PathProblem pb("random-spline", std::make_unique<Planar2R>(prm), std::make_unique<JointSplinePath>(wx), lim);
    try {
      pb.checkHoldable();
    } catch (const std::invalid_argument&) {
      continue;  // gravity cannot be held somewhere: not a time-optimal problem
    }
    ++cases;
    std::ostringstream input;
    input << "case " << it << ", gravity " << prm.gravity << ", waypoints";
    for (const auto& p : w) input << " (" << p.x() << ", " << p.y() << ")";
    // The integration itself (its excess between samples is measured below); the final check's
    // flag is tested in BangBang.FinalCheckFlagsWhatExceedsTheTolerance.
    BangBangOptions raw;
    raw.final_check = false;
    const Solution sol = solveBangBang(pb, 0.0, raw);
    ASSERT_TRUE(hasProfile(sol.status)) << input.str() << ": " << sol.message;
    BangBangOptions tight;
    tight.rtol = 1e-13;
    tight.atol = 1e-15;
    tight.final_check = false;
    const Solution ref = solveBangBang(pb, 0.0, tight);
    ASSERT_TRUE(hasProfile(ref.status)) << input.str() << ": " << ref.message;
    EXPECT_LT(std::abs(sol.motion_time / ref.motion_time - 1.0), 1e-8) << input.str();
    const Metrics m = evaluate(pb, sol, 0.0);
    ASSERT_TRUE(m.valid) << input.str() << ": " << m.error;
    // The feasibility tolerance (it was 1e-3: up to 1.9e-4 was measured on this set before the
    // knot restarts, the crossing refinement, rtol 1e-12 and the profile refinement).
    EXPECT_LT(m.max_torque_violation, 1e-6) << input.str();
    max_violation = std::max(max_violation, m.max_torque_violation);
    EXPECT_NEAR(m.motion_time / sol.motion_time - 1.0, 0.0, 1e-5) << input.str();
    with_switches += sol.details.numbers.at("switching_points") > 0;
  }
  EXPECT_GE(with_switches, 10);  // the set does exercise switching points
  std::cout << "largest torque violation on the random splines: " << max_violation << "\n";
}

TEST(BangBang, TwoLinkLineRespectsTorqueLimits) {
  const PathProblem pb = loadProblem("two-link-line");
  // The profile carries s'' at its samples and is read as smooth arcs (cubic Hermite in b), so
  // the measured violation is the method's: ~2e-8 at rtol 1e-10 (the integration's own error
  // in b between samples), ~3e-10 at the default rtol 1e-12 (evaluator_test). A finer output must
  // not make it worse than that (the chord reading of old shrank only like 1/profile_points).
  const Solution sol = solveBangBang(pb, 0.0);
  ASSERT_EQ(sol.status, Status::kSolved) << sol.message;
  const Metrics m = evaluate(pb, sol, 0.0);
  ASSERT_TRUE(m.valid) << m.error;
  EXPECT_LT(m.max_torque_violation, 1e-7);
  BangBangOptions fine;
  fine.profile_points = 16001;
  const Solution sol_fine = solveBangBang(pb, 0.0, fine);
  ASSERT_EQ(sol_fine.status, Status::kSolved) << sol_fine.message;
  EvalOptions eo;
  eo.intervals = 16000;
  const Metrics mf = evaluate(pb, sol_fine, 0.0, eo);
  ASSERT_TRUE(mf.valid) << mf.error;
  EXPECT_LT(mf.max_torque_violation, 1e-7);
  // The evaluator's time agrees with the method's to the integration tolerance.
  EXPECT_NEAR(m.motion_time / sol.motion_time - 1.0, 0.0, 1e-9);
  EXPECT_NEAR(mf.motion_time / sol.motion_time - 1.0, 0.0, 1e-9);
}

TEST(BangBang, TwoLinkLineHasAJointAtItsLimitAlmostEverywhere) {
  const PathProblem pb = loadProblem("two-link-line");
  const Solution sol = solveBangBang(pb, 0.0);
  ASSERT_EQ(sol.status, Status::kSolved) << sol.message;
  // Re-evaluate torques from the PathProblem at the midpoint of every profile interval, with b
  // interpolated linearly and s'' = the chord slope (both second-order accurate at the midpoint:
  // O(h^2) ~ 1e-7 relative for h = s_f/4000).
  constexpr double kAtLimit = 1e-5;
  PathPoint p(pb.dof());
  PathWorkspace ws(pb.dof());
  int at_limit = 0, total = 0;
  double worst_excess = -1.0;
  for (size_t k = 0; k + 1 < sol.s.size(); ++k) {
    const double h = sol.s[k + 1] - sol.s[k];
    const double b0 = sol.sdot[k] * sol.sdot[k], b1 = sol.sdot[k + 1] * sol.sdot[k + 1];
    pb.evaluate(0.5 * (sol.s[k] + sol.s[k + 1]), p, ws);
    const LimitDistance d = limitDistance(pb, p, (b1 - b0) / (2.0 * h), 0.5 * (b0 + b1));
    ++total;
    if (d.nearest < kAtLimit) ++at_limit;
    worst_excess = std::max(worst_excess, d.excess);
  }
  EXPECT_GE(at_limit, 0.99 * total) << at_limit << " of " << total << " midpoints have a joint at its limit";
  EXPECT_LT(worst_excess, kAtLimit);
}

// The final check (methods/common/limit_check.h): at rtol 1e-6 the two-link-line profile exceeds
// the torque limits by ~7.5e-5 as the evaluator reads it. With the check (the default) that is
// flagged, naming the excess, the joint and s; without it the same profile comes back
// `acceptable` and the evaluator confirms the excess. At the default rtol it is solved and feasible.
TEST(BangBang, FinalCheckFlagsWhatExceedsTheTolerance) {
  const PathProblem pb = loadProblem("two-link-line");
  BangBangOptions loose;
  loose.rtol = 1e-6;
  loose.atol = 1e-8;
  const Solution flagged = solveBangBang(pb, 0.0, loose);
  EXPECT_EQ(flagged.status, Status::kNumericalFailure) << flagged.message;
  EXPECT_TRUE(flagged.s.empty());
  EXPECT_NE(flagged.message.find("exceeds the limits by"), std::string::npos) << flagged.message;
  EXPECT_NE(flagged.message.find("on joint "), std::string::npos) << flagged.message;
  EXPECT_GT(flagged.details.numbers.at("checked_torque_violation"), 1e-6);
  loose.final_check = false;
  const Solution kept = solveBangBang(pb, 0.0, loose);
  ASSERT_EQ(kept.status, Status::kAcceptable) << kept.message;
  const Metrics m = evaluate(pb, kept, 0.0);
  ASSERT_TRUE(m.valid) << m.error;
  EXPECT_GT(m.max_torque_violation, 1e-6);
  // The check and the evaluator read the same profile: the same excess up to their sample points.
  EXPECT_NEAR(kept.details.numbers.at("checked_torque_violation"), m.max_torque_violation,
              0.05 * m.max_torque_violation);
  const Solution def = solveBangBang(pb, 0.0);
  ASSERT_EQ(def.status, Status::kSolved) << def.message;
  const Metrics md = evaluate(pb, def, 0.0);
  ASSERT_TRUE(md.valid) << md.error;
  EXPECT_LE(std::max(md.max_torque_violation, md.max_velocity_violation), 1e-6);
}

// The final check reads the path values that the profile output evaluated (PathValueCache) instead
// of evaluating them again; the measurement must be bit for bit the one without the cache
// (final_check = false measures the same profile without it), on torque and velocity limits, and
// a second solve (which reuses the per-thread arrays) must return the same profile.
TEST(BangBang, FinalCheckWithTheProfilesEvaluationsMeasuresTheSame) {
  for (const std::string name : {"two-link-line", "two-link-velocity", "two-link-zero-inertia"}) {
    SCOPED_TRACE(name);
    const PathProblem pb = loadProblem(name);
    for (double rtol : {1e-6, 1e-12}) {
      BangBangOptions o;
      o.rtol = rtol;
      o.atol = 1e-2 * rtol;
      const Solution checked = solveBangBang(pb, 0.0, o);
      o.final_check = false;
      const Solution plain = solveBangBang(pb, 0.0, o);
      ASSERT_TRUE(hasProfile(plain.status)) << plain.message;
      for (const char* key : {"checked_torque_violation", "checked_velocity_violation", "checked_torque_s",
                              "checked_torque_joint"})
        EXPECT_EQ(checked.details.numbers.at(key), plain.details.numbers.at(key)) << key << " at rtol " << rtol;
      o.final_check = true;
      const Solution again = solveBangBang(pb, 0.0, o);
      EXPECT_EQ(again.status, checked.status);
      EXPECT_EQ(again.s, checked.s);
      EXPECT_EQ(again.sdot, checked.sdot);
      EXPECT_EQ(again.sddot, checked.sddot);
    }
  }
}

// On serial chains the check measures a sample inside an interval by one inverse-dynamics pass
// unless the cache holds it (the profile's test points at a quarter and three quarters of each
// interval): those are measured from m, c, g instead, the same to rounding (DH chain and URDF
// chain, each with its own one-pass route).
TEST(BangBang, FinalCheckWithTheProfilesEvaluationsAgreesOnSerialChains) {
  for (const std::string name : {"puma560-joint-spline", "panda-urdf-joint-spline"}) {
    SCOPED_TRACE(name);
    const PathProblem pb = loadProblem(name);
    BangBangOptions o;
    const Solution checked = solveBangBang(pb, 0.0, o);
    o.final_check = false;
    const Solution plain = solveBangBang(pb, 0.0, o);
    ASSERT_EQ(checked.status, Status::kSolved) << checked.message;
    ASSERT_EQ(plain.s, checked.s);
    for (const char* key : {"checked_torque_violation", "checked_velocity_violation"}) {
      const double a = checked.details.numbers.at(key), b = plain.details.numbers.at(key);
      EXPECT_NEAR(a, b, 1e-13) << key;  // relative excesses: rounding of torques ~1e-15 of a limit
    }
    EXPECT_EQ(checked.details.numbers.at("checked_torque_joint"), plain.details.numbers.at("checked_torque_joint"));
  }
}

TEST(BangBang, TwoLinkLineMotionTimeConvergesWithTolerance) {
  const PathProblem pb = loadProblem("two-link-line");
  const std::vector<double> rtols = {1e-6, 1e-8, 1e-10, 1e-12};
  std::vector<double> T;
  for (double r : rtols) {
    BangBangOptions o;
    o.rtol = r;
    o.atol = 1e-2 * r;
    o.final_check = false;  // a loose rtol exceeds the limits (7.5e-5 at 1e-6): reported, not flagged
    const Solution sol = solveBangBang(pb, 0.0, o);
    ASSERT_TRUE(hasProfile(sol.status)) << "rtol " << r << ": " << sol.message;
    T.push_back(sol.motion_time);
  }
  for (size_t k = 0; k + 2 < T.size(); ++k)
    EXPECT_LT(std::abs(T[k + 2] - T[k + 1]), std::abs(T[k + 1] - T[k]))
        << "rtol " << rtols[k] << " -> " << rtols[k + 1] << " -> " << rtols[k + 2];
  EXPECT_LT(std::abs(T[3] / T[2] - 1.0), 1e-9);
  // The default tolerance is within ~1e-9 of the tightest.
  const Solution def = solveBangBang(pb, 0.0);
  EXPECT_LT(std::abs(def.motion_time / T[3] - 1.0), 1e-9);
}

// Paths on which the arm must slow down mid-path, and the kind of switching point each exercises.
struct SwitchCase {
  const char* name;
  std::vector<Eigen::Vector2d> waypoints;
  const char* type;  // Details::switches[].kind: "tangent", "discontinuous" or "zero-inertia"
};

class BangBangSwitching : public ::testing::TestWithParam<SwitchCase> {};

TEST_P(BangBangSwitching, SlowsDownThroughSwitchingPointsUnderTheMvc) {
  const SwitchCase& sc = GetParam();
  const PathProblem pb = twoLinkSpline(sc.waypoints);
  BangBangOptions raw;
  raw.final_check = false;  // the switching points themselves (the excess is bounded below)
  const Solution sol = solveBangBang(pb, 0.0, raw);
  ASSERT_TRUE(hasProfile(sol.status)) << sol.message;
  ASSERT_GE(sol.details.numbers.at("switching_points"), 1.0) << sol.details.text.at("switching_points");
  const auto& sw = sol.details.switches;
  ASSERT_EQ(sw.size(), static_cast<size_t>(sol.details.numbers.at("switching_points")));
  EXPECT_TRUE(std::any_of(sw.begin(), sw.end(), [&](const SwitchPoint& x) { return x.kind == sc.type; }))
      << sol.details.text.at("switching_points");
  std::vector<double> ss, sds;
  for (const SwitchPoint& x : sw) {
    ss.push_back(x.s);
    sds.push_back(x.sdot);
  }
  PathPoint p(pb.dof());
  PathWorkspace ws(pb.dof());
  for (size_t i = 0; i < ss.size(); ++i) {
    // The switching point lies on the MVC and is a sample of the profile.
    pb.evaluate(ss[i], p, ws);
    EXPECT_NEAR(sds[i] * sds[i] / pb.mvcSquared(p), 1.0, 1e-6) << "switching point at s = " << ss[i];
    EXPECT_TRUE(std::find(sol.s.begin(), sol.s.end(), ss[i]) != sol.s.end()) << "s = " << ss[i];
  }
  for (size_t k = 0; k < sol.s.size(); ++k) {
    pb.evaluate(sol.s[k], p, ws);
    EXPECT_LE(sol.sdot[k] * sol.sdot[k], pb.mvcSquared(p) * (1.0 + 1e-9)) << "s = " << sol.s[k];
  }
  // Read as smooth arcs, the violation is the method's integration error in b between samples
  // (measured 8e-6 to 5e-5 at rtol 1e-10, near the switching points, where s'' varies fast); it
  // was ~1e-2 with the chord reading.
  const Metrics m = evaluate(pb, sol, 0.0);
  ASSERT_TRUE(m.valid) << m.error;
  EXPECT_LT(m.max_torque_violation, 2e-4);
  EXPECT_NEAR(m.motion_time / sol.motion_time - 1.0, 0.0, 1e-5);
  BangBangOptions fine;
  fine.profile_points = 16001;
  fine.final_check = false;  // the excess itself is measured below
  EvalOptions eo;
  eo.intervals = 16000;
  const Metrics mf = evaluate(pb, solveBangBang(pb, 0.0, fine), 0.0, eo);
  ASSERT_TRUE(mf.valid) << mf.error;
  EXPECT_LT(mf.max_torque_violation, 2e-4);
  // Converges in the tolerance through the switching points too.
  BangBangOptions tight;
  tight.rtol = 1e-13;
  tight.atol = 1e-15;
  const Solution ref = solveBangBang(pb, 0.0, tight);
  ASSERT_EQ(ref.status, Status::kSolved) << ref.message;
  EXPECT_LT(std::abs(sol.motion_time / ref.motion_time - 1.0), 1e-9);
}

INSTANTIATE_TEST_SUITE_P(
    TwoLinkSplines, BangBangSwitching,
    ::testing::Values(SwitchCase{"elbow_reversal_zero_inertia", {{0.0, 0.5}, {1.0, 1.5}, {0.2, 2.0}}, "zero-inertia"},
                      SwitchCase{"staircase_tangent", {{0.0, 0.3}, {1.0, 0.3}, {1.0, 1.3}, {2.0, 1.3}}, "tangent"}),
    [](const ::testing::TestParamInfo<SwitchCase>& p) { return std::string(p.param.name); });


// A point mass on a joint spline that reverses (q = 0 -> 1 -> 0.5): q' = 0 at the turn, so m = M q'
// vanishes there, a zero-inertia point of a one-joint problem (only c b + g bounds b there; the
// maximum-acceleration arc diverges into it). In q the motion is two rest-to-rest moves,
// 0 -> q_max (arriving with q-dot = 0, which the turn forces) and q_max -> 0.5, each at full force:
// T = 2 sqrt(m q_max / F) + 2 sqrt(m (q_max - 0.5) / F), q_max the spline's maximum (it may
// overshoot 1), located here by bisection on q'.
TEST(BangBang, ReversingSplineIsTwoRestToRestMoves) {
  const double mass = 2.0, F = 10.0;
  Limits lim;
  lim.tau_max = VectorXd::Constant(1, F);
  lim.tau_min = -lim.tau_max;
  std::vector<VectorXd> w = {VectorXd::Constant(1, 0.0), VectorXd::Constant(1, 1.0), VectorXd::Constant(1, 0.5)};
  const PathProblem pb("reversing-spline", std::make_unique<PointMass>(mass, 0.0), std::make_unique<JointSplinePath>(w),
                       lim);
  double lo = 0.0, hi = pb.length();
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (pb.evaluate(mid).dq[0] > 0.0 ? lo : hi) = mid;
  }
  const double q_max = pb.evaluate(lo).q[0];
  ASSERT_GT(q_max, 0.99);
  const double T = 2.0 * std::sqrt(mass * q_max / F) + 2.0 * std::sqrt(mass * (q_max - 0.5) / F);
  const Solution sol = solveBangBang(pb, 0.0);
  ASSERT_EQ(sol.status, Status::kSolved) << sol.message;
  // No blow-up (it once ran 4.5 s to s' = 1.5e21): a bounded amount of integration work, counted
  // rather than timed (a time bound fails on a loaded machine).
  std::printf("reversing spline: %g arcs, %g CVODE steps, %.3f s\n", sol.details.numbers.at("arcs"),
              sol.details.numbers.at("cvode_steps"), sol.solve_time_s);
  EXPECT_LE(sol.details.numbers.at("arcs"), 20.0);
  EXPECT_LE(sol.details.numbers.at("cvode_steps"), 5000.0);
  EXPECT_NEAR(sol.motion_time / T - 1.0, 0.0, 1e-8);
  const Metrics m = evaluate(pb, sol, 0.0);
  ASSERT_TRUE(m.valid) << m.error;
  EXPECT_LT(m.max_torque_violation, 1e-6);
  EXPECT_NEAR(m.motion_time / T - 1.0, 0.0, 1e-6);
  const auto& sw = sol.details.switches;
  ASSERT_EQ(sw.size(), 1u) << sol.details.text.at("switching_points");
  EXPECT_EQ(sw[0].kind, "zero-inertia");
  EXPECT_NEAR(sw[0].s, lo, 1e-9);
}

// The tip line (1.8, -0.2) -> (-0.6, 1.2) of the catalogue arm passes zero-inertia points (the
// profile switches there). Feasible to the evaluator's tolerance, and the motion time agrees with
// the s-domain transcription at a fine grid (midpoint rows: second order, ~1e-6 at N = 4000,
// its bound met only up to O(h) between rows, hence no final check and `acceptable`).
TEST(BangBang, ZeroInertiaTipLineIsFeasibleAndMatchesTheTranscription) {
  const PathProblem pb = parseProblem(R"({
    "name": "two-link-zero-inertia-line",
    "robot": {"type": "planar2r", "link_lengths": [1.0, 1.0], "com_distances": [0.5, 0.5],
              "masses": [1.0, 1.0], "inertias": [0.08, 0.08], "gravity": 0.0},
    "path": {"type": "planar2r_line", "start": [1.8, -0.2], "end": [-0.6, 1.2], "elbow": "up"},
    "limits": {"torque_max": [40.0, 20.0]}})",
                                      "zero-inertia-line");
  ASSERT_FALSE(pb.zeroInertiaPoints().empty());
  const Solution sol = solveBangBang(pb, 0.0);
  ASSERT_EQ(sol.status, Status::kSolved) << sol.message;
  const Metrics m = evaluate(pb, sol, 0.0);
  ASSERT_TRUE(m.valid) << m.error;
  EXPECT_LT(m.max_torque_violation, 1e-6);
  EXPECT_NEAR(m.motion_time / sol.motion_time - 1.0, 0.0, 1e-7);
  const auto ipo = findMethod("ipopt")
                       .make({{"N", "4000"}, {"torque_at", "midpoint"}, {"final_check", "false"}})
                       ->solveSweep(pb, {0.0});
  ASSERT_TRUE(hasProfile(ipo[0].status)) << ipo[0].message;
  const Metrics mi = evaluate(pb, ipo[0], 0.0);
  EXPECT_NEAR(mi.motion_time / sol.motion_time - 1.0, 0.0, 1e-4);
}

// Velocity limits: the point mass accelerates at F/m to v_max, cruises, decelerates (trapezoid):
// T = 2 v / a + (D - v^2 / a) / v with a = F / m, when D > v^2 / a.
TEST(BangBang, VelocityLimitedPointMassIsATrapezoid) {
  const double mass = 2.0, F = 10.0, D = 1.5, v = 1.0, a = F / mass;
  Limits lim;
  lim.tau_max = VectorXd::Constant(1, F);
  lim.tau_min = -lim.tau_max;
  lim.velocity_max = VectorXd::Constant(1, v);
  const PathProblem pb("velocity-limited", std::make_unique<PointMass>(mass, 0.0),
                       std::make_unique<JointLinePath>(VectorXd::Zero(1), VectorXd::Constant(1, D)), lim);
  EXPECT_EQ(explainNotApplicable("bangbang", bangbangMethodInfo().capabilities, attributesOf(pb), 0.0), "");
  const Solution sol = solveBangBang(pb, 0.0);
  ASSERT_EQ(sol.status, Status::kSolved) << sol.message;
  const double T = 2.0 * v / a + (D - v * v / a) / v;
  EXPECT_NEAR(sol.motion_time / T - 1.0, 0.0, 1e-9);
  const Metrics m = evaluate(pb, sol, 0.0);
  ASSERT_TRUE(m.valid) << m.error;
  EXPECT_NEAR(m.motion_time / T - 1.0, 0.0, 1e-6);
  EXPECT_LT(m.max_torque_violation, 1e-9);
  EXPECT_LT(m.max_velocity_violation, 1e-9);
  // Too short to reach v_max: the bang-bang answer 2 sqrt(m D / F) of the unlimited problem.
  Limits high = lim;
  high.velocity_max[0] = 10.0;
  const PathProblem pb2("velocity-not-reached", std::make_unique<PointMass>(mass, 0.0),
                        std::make_unique<JointLinePath>(VectorXd::Zero(1), VectorXd::Constant(1, D)), high);
  const Solution s2 = solveBangBang(pb2, 0.0);
  ASSERT_EQ(s2.status, Status::kSolved) << s2.message;
  EXPECT_NEAR(s2.motion_time / (2.0 * std::sqrt(mass * D / F)) - 1.0, 0.0, 1e-9);
}

// A velocity limit on the catalogue two-link line, active (it lengthens the motion by more than
// 1 %). Feasible in torque and velocity, and the motion time agrees with the s-domain
// transcription at a fine grid (first order on saturated arcs: within 1e-4 at N = 4000).
TEST(BangBang, VelocityLimitedTwoLinkLineMatchesTheTranscription) {
  const PathProblem base = loadProblem("two-link-line");
  Limits lim = base.limits();
  lim.velocity_max = Eigen::Vector2d(1.5, 2.0);
  const PathProblem pb("two-link-line-velocity", std::make_unique<Planar2R>(Planar2RParams{}),
                       std::make_unique<Planar2RLinePath>(1.0, 1.0, Eigen::Vector2d(1.6, 0.4),
                                                          Eigen::Vector2d(0.4, 1.6), 1),
                       lim);
  const Solution sol = solveBangBang(pb, 0.0);
  ASSERT_EQ(sol.status, Status::kSolved) << sol.message;
  const Metrics m = evaluate(pb, sol, 0.0);
  ASSERT_TRUE(m.valid) << m.error;
  EXPECT_LT(m.max_torque_violation, 1e-6);
  EXPECT_LT(m.max_velocity_violation, 1e-6);
  const Solution nolim = solveBangBang(base, 0.0);
  EXPECT_GT(sol.motion_time, nolim.motion_time * 1.01);  // the limit is active
  const auto ipo = findMethod("ipopt")
                       .make({{"N", "4000"}, {"torque_at", "midpoint"}, {"final_check", "false"}})
                       ->solveSweep(pb, {0.0});
  ASSERT_TRUE(hasProfile(ipo[0].status)) << ipo[0].message;
  const Metrics mi = evaluate(pb, ipo[0], 0.0);
  EXPECT_NEAR(mi.motion_time / sol.motion_time - 1.0, 0.0, 1e-4);
}

// TOPP-RA's motion time is first order in 1/N (docs/method-toppra.md): the Richardson value
// T(4N) - (T(N) - T(4N)) / 3 from N = 16000 and 64000 is an independent reference (measured to
// agree with bangbang to 1e-9 on two-link-velocity and two-link-reversal).
double toppraExtrapolated(const PathProblem& pb) {
  double t[2];
  int k = 0;
  for (const char* N : {"16000", "64000"}) {
    const auto sol = findMethod("toppra").make({{"N", N}})->solveSweep(pb, {0.0});
    EXPECT_EQ(sol[0].status, Status::kSolved) << sol[0].message;
    t[k++] = sol[0].motion_time;
  }
  return t[1] - (t[0] - t[1]) / 3.0;
}

// Catalogue two-link-velocity: the joint-speed limits cut the MVC over most of the path and the
// optimum rides them (the acceleration arc reaches the cap, follows it as a boundary arc with
// s'' = b_cap'/2 and leaves it on maximum acceleration where the cap rises faster). Feasible in
// torque and speed, on the cap (a joint at its speed limit), and its motion time agrees with
// TOPP-RA extrapolated from N = 16000 and 64000 (measured: 1e-9) and with ipopt at its defaults
// (first order on saturated arcs: 8.7e-5 measured).
TEST(BangBang, CatalogueVelocityLimitsAgreeWithToppraAndIpopt) {
  const PathProblem pb = loadProblem("two-link-velocity");
  EXPECT_EQ(explainNotApplicable("bangbang", bangbangMethodInfo().capabilities, attributesOf(pb), 0.0), "");
  const Solution sol = solveBangBang(pb, 0.0);
  ASSERT_EQ(sol.status, Status::kSolved) << sol.message;
  const Metrics m = evaluate(pb, sol, 0.0);
  ASSERT_TRUE(m.valid) << m.error;
  EXPECT_LT(m.max_torque_violation, 1e-6);
  EXPECT_LT(m.max_velocity_violation, 1e-6);
  double ride = 0.0;  // the largest |q_i'| s' / v_i over the samples: 1 on the cap
  for (size_t k = 0; k < sol.s.size(); ++k) {
    const PathPoint p = pb.evaluate(sol.s[k]);
    for (int i = 0; i < pb.dof(); ++i)
      ride = std::max(ride, std::abs(p.dq[i]) * sol.sdot[k] / pb.limits().velocity_max[i]);
  }
  EXPECT_NEAR(ride, 1.0, 1e-9);
  EXPECT_NEAR(sol.motion_time / toppraExtrapolated(pb) - 1.0, 0.0, 1e-7);
  const auto ipo = findMethod("ipopt").make({})->solveSweep(pb, {0.0});
  ASSERT_EQ(ipo[0].status, Status::kSolved) << ipo[0].message;
  EXPECT_GT(ipo[0].motion_time, sol.motion_time);  // a feasible profile cannot be faster than the optimum
  EXPECT_NEAR(ipo[0].motion_time / sol.motion_time - 1.0, 0.0, 2e-4);
}

// Catalogue two-link-reversal: joint 1 reverses (q1' = 0 inside the path), with three
// zero-inertia points. Solved, feasible, and the motion time agrees with extrapolated TOPP-RA
// (measured: 1e-9).
TEST(BangBang, CatalogueReversingPathAgreesWithToppra) {
  const PathProblem pb = loadProblem("two-link-reversal");
  const Solution sol = solveBangBang(pb, 0.0);
  ASSERT_EQ(sol.status, Status::kSolved) << sol.message;
  const Metrics m = evaluate(pb, sol, 0.0);
  ASSERT_TRUE(m.valid) << m.error;
  EXPECT_LT(m.max_torque_violation, 1e-6);
  EXPECT_NEAR(sol.motion_time / toppraExtrapolated(pb) - 1.0, 0.0, 1e-7);
}

// Random regression cases (tests/testing/random_problems.h): the first 40 seeds, and seeds that
// exposed a cause of excess in the read profile: 32 (an Adams step across a spline knot), 8 (a
// crossing located on the cubic interpolant of the other arc), 138 (a velocity switching point
// whose bisection lost the capped joint), 422 and 497 (a 0.04 N m limit beside a 77 N m one,
// s'' varying fast: the uniform samples alone read 1.6e-5 over it). Every one solved at the
// defaults, feasible to 1e-6 as the evaluator measures (before these fixes 14 of the first 40
// were flagged by the final check, 1.1e-6 to 6.4e-5).
TEST(BangBang, RandomCasesAreSolvedFeasibly) {
  std::vector<std::uint64_t> seeds;
  for (std::uint64_t k = 0; k < 40; ++k) seeds.push_back(k);
  for (std::uint64_t k : {138, 422, 497}) seeds.push_back(k);
  for (std::uint64_t seed : seeds) {
    const testing::RandomCase c = testing::randomCase(seed);
    const PathProblem pb = c.problem();
    const Solution sol = solveBangBang(pb, 0.0);
    ASSERT_EQ(sol.status, Status::kSolved) << c.description << ": " << sol.message;
    const Metrics m = evaluate(pb, sol, 0.0);
    ASSERT_TRUE(m.valid) << c.description << ": " << m.error;
    EXPECT_LT(m.max_torque_violation, 1e-6) << c.description;
    EXPECT_LT(m.max_velocity_violation, 1e-6) << c.description;
    EXPECT_TRUE(std::isfinite(sol.motion_time)) << c.description;
  }
}
}  // namespace
}  // namespace tebench
