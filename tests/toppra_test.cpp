// Tests of TOPP-RA (methods/toppra): the point-mass closed forms (with and without gravity and
// speed limits), agreement with the bang-bang integrator on two-link-line and on random joint
// splines, first-order convergence in N (measured), zero-inertia points on and off the grid, the
// evaluator reading the profile exactly, statuses and options.
#include "methods/toppra/toppra.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "harness/evaluator.h"
#include "harness/registry.h"
#include "methods/common/limit_check.h"
#include "methods/bangbang/bangbang.h"
#include "problems/paths.h"
#include "problems/planar2r.h"
#include "problems/point_mass.h"
#include "problems/problem_file.h"
#include "tests/testing/closed_forms.h"
#include "tests/testing/same_check.h"
#include "tests/testing/test_size.h"

namespace tebench {
namespace {

PathProblem pointMass(double mass, double gravity_force, double distance, double F, double vmax = 0.0) {
  Limits lim;
  lim.tau_max = VectorXd::Constant(1, F);
  lim.tau_min = -lim.tau_max;
  if (vmax > 0.0) lim.velocity_max = VectorXd::Constant(1, vmax);
  return PathProblem("point-mass-test", std::make_unique<PointMass>(mass, gravity_force),
                     std::make_unique<JointLinePath>(VectorXd::Zero(1), VectorXd::Constant(1, distance)), lim);
}

ToppraOptions withN(int N, ToppraOptions::Grid grid = ToppraOptions::Grid::kUniform) {
  ToppraOptions o;
  o.N = N;
  o.grid = grid;
  return o;
}

// The tip line of the brief through a zero-inertia point of the catalogue arm, in the catalogue
// format.
PathProblem zeroInertiaTipLine() {
  return parseProblem(R"({
    "name": "two-link-tip-line-zero-inertia",
    "robot": {"type": "planar2r", "link_lengths": [1.0, 1.0], "com_distances": [0.5, 0.5],
              "masses": [1.0, 1.0], "inertias": [0.08, 0.08], "gravity": 0.0},
    "path": {"type": "planar2r_line", "start": [1.8, -0.2], "end": [-0.6, 1.2], "elbow": "up"},
    "limits": {"torque_max": [40.0, 20.0]}
  })",
                      "toppra_test");
}

double bangBangTime(const PathProblem& p) {
  BangBangOptions o;
  o.rtol = 1e-12;
  o.atol = 1e-14;
  const Solution sol = solveBangBang(p, 0.0, o);
  EXPECT_EQ(sol.status, Status::kSolved) << sol.message;
  return sol.motion_time;
}

TEST(Toppra, PointMassIsExactWhenTheSwitchIsAGridPoint) {
  const PathProblem pb = loadProblem("point-mass");
  const double T = closed_form::pointMassTimeOptimal(2.0, 1.5, 10.0);
  // b = 2 a s up to D/2 and 2 a (D - s) after: both linear in s, so on a grid holding D/2 the
  // profile is the exact optimum (up to the 1e-9 slack and rounding).
  for (int N : {2, 10, 1000}) {
    const Solution sol = solveToppra(pb, 0.0, withN(N));
    ASSERT_EQ(sol.status, Status::kSolved) << sol.message;
    EXPECT_NEAR(sol.motion_time / T, 1.0, 1e-9) << "N = " << N;
    const Metrics m = evaluate(pb, sol, 0.0);
    ASSERT_TRUE(m.valid) << m.error;
    EXPECT_NEAR(m.motion_time / T, 1.0, 1e-9) << "N = " << N;
    EXPECT_LT(m.max_torque_violation, 3e-9);
    EXPECT_EQ(m.start_speed, 0.0);
    EXPECT_EQ(m.end_speed, 0.0);
  }
  // Odd N: the switch falls inside an interval, which the greedy step crosses with a chord of b
  // below the optimum's kink: slower, by O(h^2) (one interval of width h with an O(h) error in b).
  double prev = INFINITY;
  for (int N : {11, 101, 1001}) {
    const Solution sol = solveToppra(pb, 0.0, withN(N));
    ASSERT_EQ(sol.status, Status::kSolved) << sol.message;
    const double err = sol.motion_time / T - 1.0;
    EXPECT_GT(err, 0.0) << "N = " << N;
    EXPECT_LT(err, 2.0 / (static_cast<double>(N) * N)) << "N = " << N;
    EXPECT_LT(err, prev / 50.0) << "N = " << N;  // ~100x per 10x N
    prev = err;
  }
}

TEST(Toppra, PointMassWithGravityMatchesClosedForm) {
  // a1 = (F - f_g)/m up, a2 = (F + f_g)/m down; switch at s1 = a2 D / (a1 + a2) (derivation in
  // bangbang_test). s1 = 1.05 = 0.7 D: on the grid for N a multiple of 10.
  const double m = 2.0, fg = 4.0, F = 10.0, D = 1.5;
  const PathProblem pb = pointMass(m, fg, D, F);
  const double a1 = (F - fg) / m, a2 = (F + fg) / m;
  const double s1 = a2 * D / (a1 + a2), v = std::sqrt(2.0 * a1 * s1);
  const double T = v / a1 + v / a2;
  const Solution sol = solveToppra(pb, 0.0, withN(100));
  ASSERT_EQ(sol.status, Status::kSolved) << sol.message;
  EXPECT_NEAR(sol.motion_time / T, 1.0, 1e-9);
  const Solution odd = solveToppra(pb, 0.0, withN(1001));
  ASSERT_EQ(odd.status, Status::kSolved) << odd.message;
  EXPECT_GT(odd.motion_time / T - 1.0, 0.0);
  EXPECT_LT(odd.motion_time / T - 1.0, 2e-6);
}

TEST(Toppra, PointMassVelocityLimitTrapezoidAndTriangle) {
  const double m = 2.0, D = 1.5, F = 10.0;  // a = 5, unlimited peak speed sqrt(a D) = 2.74
  for (double v : {1.5, 2.5, 5.0}) {
    SCOPED_TRACE("v_max = " + std::to_string(v));
    const PathProblem pb = pointMass(m, 0.0, D, F, v);
    const double T = closed_form::pointMassTimeOptimalVelocityLimited(m, D, F, v);
    // Every grid value is the optimum's b(s_i) exactly: K_i's top is min(v^2, 2 a (D - s_i)) and
    // the greedy step from b(s_i) reaches min(2 a s_{i+1}, K_{i+1}'s top).
    for (int N : {20, 33, 400}) {
      const Solution sol = solveToppra(pb, 0.0, withN(N));
      ASSERT_EQ(sol.status, Status::kSolved) << sol.message;
      for (size_t i = 0; i < sol.s.size(); ++i) {
        const double b = closed_form::pointMassVelocityLimitedB(m, D, F, v, sol.s[i]);
        EXPECT_NEAR(sol.sdot[i] * sol.sdot[i], b, 1e-8 * v * v) << "N = " << N << ", s = " << sol.s[i];
      }
      // Between grid points the chord of b lies under the concave optimum: slower, by O(h^2)
      // from the (at most two) intervals holding a kink; exact when the kinks are grid points
      // (N = 20 and 400 for v = 1.5: kinks at 0.15 D and 0.85 D).
      const double err = sol.motion_time / T - 1.0;
      EXPECT_GT(err, -1e-12) << "N = " << N;
      EXPECT_LT(err, 4.0 / (static_cast<double>(N) * N)) << "N = " << N;
      const Metrics met = evaluate(pb, sol, 0.0);
      ASSERT_TRUE(met.valid) << met.error;
      EXPECT_NEAR(met.motion_time / sol.motion_time, 1.0, 1e-12) << "N = " << N;
      EXPECT_LT(met.max_torque_violation, 3e-9) << "N = " << N;
      EXPECT_LT(met.max_velocity_violation, 1e-12) << "N = " << N;
    }
    if (v == 1.5) {
      const Solution exact = solveToppra(pb, 0.0, withN(20));
      EXPECT_NEAR(exact.motion_time / T, 1.0, 1e-9);
    }
  }
}

// The measured convergence study of docs/method-toppra.md: the motion-time error against the
// bang-bang integrator (rtol 1e-12) on two-link-line, first order in 1/N for both schemes:
// collocation below the optimum (the limits hold at the grid points only), interpolation above.
TEST(Toppra, TwoLinkLineConvergesAtFirstOrderToBangBang) {
  const PathProblem pb = loadProblem("two-link-line");
  const double T = bangBangTime(pb);
  const std::vector<int> Ns = {250, 500, 1000, 2000, 4000, 8000, 16000};
  std::printf("two-link-line, T_bangbang = %.12f s\n", T);
  for (auto scheme : {ToppraOptions::Scheme::kCollocation, ToppraOptions::Scheme::kInterpolation}) {
    const bool colloc = scheme == ToppraOptions::Scheme::kCollocation;
    std::printf("  %s\n  N      (T - T_bb)/T_bb  order   solve ms   evaluator violation\n",
                colloc ? "collocation" : "interpolation");
    std::vector<double> err;
    for (int N : Ns) {
      ToppraOptions o = withN(N);
      o.scheme = scheme;
      o.final_check = false;  // the schemes themselves (the final check's tightening is tested below)
      const Solution sol = solveToppra(pb, 0.0, o);
      // acceptable: the final check (off) measured an excess between the grid points
      ASSERT_TRUE(hasProfile(sol.status)) << sol.message;
      const Metrics m = evaluate(pb, sol, 0.0);
      ASSERT_TRUE(m.valid) << m.error;
      // The evaluator reads the profile exactly (b linear in s between samples).
      EXPECT_NEAR(m.motion_time / sol.motion_time, 1.0, 1e-12);
      EXPECT_NEAR(sol.cost, sol.motion_time, 0.0);
      EXPECT_LE(sol.details.numbers.at("max_grid_torque_excess"), 1e-12);
      err.push_back(sol.motion_time / T - 1.0);
      const double order = err.size() > 1 ? std::log2(err[err.size() - 2] / err.back()) : NAN;
      std::printf("  %-6d %+.3e      %.3f   %.3f      %.2e\n", N, err.back(), order, 1e3 * sol.solve_time_s,
                  m.max_torque_violation);
      // Interpolation imposes the limits at both ends of every interval, which is where the
      // evaluator checks them too; inside, tau(s) is smooth: O(h^2) (as dp). Collocation leaves
      // the far end unchecked: O(h).
      if (colloc) {
        EXPECT_LT(m.max_torque_violation, 8.0 / N);
      } else {
        EXPECT_LT(m.max_torque_violation, 50.0 / (static_cast<double>(N) * N));
      }
    }
    for (size_t k = 0; k < err.size(); ++k) EXPECT_EQ(err[k] < 0.0, colloc) << "N = " << Ns[k];
    for (size_t k = 1; k < err.size(); ++k) {
      const double order = std::log2(err[k - 1] / err[k]);
      EXPECT_GT(order, 0.9) << "N = " << Ns[k - 1] << " -> " << Ns[k];
      EXPECT_LT(order, 1.1) << "N = " << Ns[k - 1] << " -> " << Ns[k];
    }
  }
}

// Seeded random joint splines of the two-link arm (with and without gravity, holdable), where
// bangbang applies: both schemes within C/N of the bang-bang time on both grids, the error
// shrinking ~4x from N = 1000 to 4000. (Collocation is not always below the optimum here: where
// the profile dips to a switching point, imposing the limits at s_i for the whole interval can
// cost time; the measured largest |error| * N is printed.)
TEST(Toppra, RandomSplinesAgreeWithBangBang) {
  std::mt19937 rng(20261216);
  std::uniform_real_distribution<double> coord(-2.5, 2.5);
  int cases = 0;
  double worst = 0.0;
  for (int it = 0; cases < 12; ++it) {
    std::vector<VectorXd> w;
    for (int k = 0; k < 2 + it % 3; ++k) w.emplace_back(Eigen::Vector2d(coord(rng), coord(rng)));
    Planar2RParams prm;
    prm.gravity = (it % 2 == 0) ? 9.81 : 0.0;
    Limits lim;
    lim.tau_max = Eigen::Vector2d(40.0, 20.0);
    lim.tau_min = -lim.tau_max;
    const PathProblem pb("random-spline", std::make_unique<Planar2R>(prm), std::make_unique<JointSplinePath>(w), lim);
    try {
      pb.checkHoldable();
    } catch (const std::invalid_argument&) {
      continue;
    }
    ++cases;
    std::ostringstream input;
    input << "case " << it << ", gravity " << prm.gravity << ", waypoints";
    for (const auto& p : w) input << " (" << p[0] << ", " << p[1] << ")";
    SCOPED_TRACE(input.str());
    const double T = bangBangTime(pb);
    for (auto grid : {ToppraOptions::Grid::kUniform, ToppraOptions::Grid::kBreakpoints}) {
      for (auto scheme : {ToppraOptions::Scheme::kCollocation, ToppraOptions::Scheme::kInterpolation}) {
        std::vector<double> err;
        for (int N : {1000, 2000, 4000}) {
          ToppraOptions o = withN(N, grid);
          o.scheme = scheme;
          o.final_check = false;  // the schemes themselves
          const Solution sol = solveToppra(pb, 0.0, o);
          ASSERT_TRUE(hasProfile(sol.status)) << sol.message;
          // the promise, 2 * tolerance (measured up to 1e-9 on the breakpoints grid with gravity)
          EXPECT_LE(sol.details.numbers.at("max_grid_torque_excess"), 2e-9) << sol.message;
          err.push_back(std::abs(sol.motion_time / T - 1.0));
          EXPECT_LT(err.back() * N, 5.0) << sol.message;
          worst = std::max(worst, err.back() * N);
        }
        EXPECT_LT(err[2], 0.4 * err[0]) << "grid " << static_cast<int>(grid) << ", scheme " << static_cast<int>(scheme);
      }
    }
  }
  std::printf("random splines: largest |T - T_bb| / T_bb * N = %.3f\n", worst);
}

// The brief's tip line through a zero-inertia point of the catalogue arm, where the original
// library failed ("incoherent bounds") at some grid sizes. Every N, both grids (breakpoints puts
// a grid point on the zero-inertia point itself), both schemes: solved, within tolerance at the
// grid points, converging to bangbang.
TEST(Toppra, ZeroInertiaTipLineNeverFails) {
  const PathProblem pb = zeroInertiaTipLine();
  const std::vector<double> zi = pb.zeroInertiaPoints();
  ASSERT_FALSE(zi.empty()) << "the test path must pass a zero-inertia point";
  // The breakpoints grid does hit m_j(s) ~ 0 there.
  {
    const PathPoint p = pb.evaluate(zi[0]);
    EXPECT_LT(p.m.cwiseAbs().minCoeff(), 1e-9 * p.m.cwiseAbs().maxCoeff());
  }
  const double T = bangBangTime(pb);
  int checked_solved = 0, checked_total = 0;
  for (auto scheme : {ToppraOptions::Scheme::kCollocation, ToppraOptions::Scheme::kInterpolation}) {
    for (auto grid : {ToppraOptions::Grid::kUniform, ToppraOptions::Grid::kBreakpoints}) {
      // Under the sanitizers (~10x slower) the odd, even and power-of-two sizes around 100 and 1000.
      for (int N : tebench::testing::bySize<std::vector<int>>({10, 37, 100, 101, 255, 256, 999, 1000, 1001, 2048, 4097, 10000},
                                                     {10, 37, 101, 256, 1000})) {
        ToppraOptions o = withN(N, grid);
        o.scheme = scheme;
        // With the final check: feasible as the evaluator measures it, or flagged with the excess.
        const Solution checked = solveToppra(pb, 0.0, o);
        if (checked.status == Status::kSolved) {
          const Metrics mc = evaluate(pb, checked, 0.0);
          ASSERT_TRUE(mc.valid) << mc.error;
          EXPECT_LE(mc.max_torque_violation, 1e-6) << "N = " << N << ": " << checked.message;
          ++checked_solved;
        } else {
          EXPECT_EQ(checked.status, Status::kNumericalFailure) << "N = " << N << ": " << checked.message;
          EXPECT_NE(checked.message.find("exceeds the limits by"), std::string::npos) << checked.message;
          EXPECT_TRUE(checked.s.empty());
          // Collocation leaves O(1/N) at the far end of an interval, which four tightening rounds
          // do not always bring below 1e-6 (measured up to 3e-3 at N = 1001); interpolation,
          // the default, always gets there on this path.
          EXPECT_EQ(scheme, ToppraOptions::Scheme::kCollocation) << checked.message;
        }
        ++checked_total;
        // The passes themselves never fail here (the original library's "incoherent bounds").
        o.final_check = false;
        const Solution sol = solveToppra(pb, 0.0, o);
        ASSERT_TRUE(hasProfile(sol.status)) << "N = " << N << ": " << sol.message;
        // The method allows 2 * tolerance = 2e-9. Where it needs the slack (relaxed steps, ~17 % of
        // the steps here, riding the top of K) it takes the middle of the crossed exact bounds, so
        // the excess is usually at rounding level (measured <= 3e-13 here); on some random splines
        // (gravity, breakpoints grid) the crossing is larger and the slack is used, up to 1e-9.
        EXPECT_LE(sol.details.numbers.at("max_grid_torque_excess"), 2e-9) << sol.message;
        if (grid == ToppraOptions::Grid::kBreakpoints) {
          EXPECT_TRUE(std::find(sol.s.begin(), sol.s.end(), zi[0]) != sol.s.end()) << "N = " << N;
        }
        const Metrics m = evaluate(pb, sol, 0.0);
        ASSERT_TRUE(m.valid) << m.error;
        EXPECT_NEAR(m.motion_time / sol.motion_time, 1.0, 1e-12);
        if (N >= 100) {
          EXPECT_LT(std::abs(sol.motion_time / T - 1.0), 5.0 / N) << sol.message;
        }
        const auto& d = sol.details.numbers;
        if (N == 1000 || N == 10000 || d.at("relaxed_sets") + d.at("relaxed_steps") + d.at("collapsed_sets") > 0)
          std::printf("tip line %-13s %-11s N = %5d: (T - T_bb)/T_bb = %+.3e, relaxed sets %g, relaxed steps %g, "
                      "collapsed %g, grid excess %.1e\n",
                      scheme == ToppraOptions::Scheme::kCollocation ? "collocation" : "interpolation",
                      grid == ToppraOptions::Grid::kUniform ? "uniform" : "breakpoints", N, sol.motion_time / T - 1.0,
                      d.at("relaxed_sets"), d.at("relaxed_steps"), d.at("collapsed_sets"),
                      d.at("max_grid_torque_excess"));
      }
    }
  }
  std::printf("tip line with the final check: %d of %d solved (feasible), the others flagged\n", checked_solved,
              checked_total);
  EXPECT_GE(checked_solved, checked_total / 2);
}

// Inside each interval the check measures one (s'', s'^2) per sample with one inverse-dynamics
// pass (PathProblem::evaluateTorque); with a recording cache it takes m, c, g everywhere. The two
// routes agree to rounding on serial chains (where the one-pass route differs: the PUMA 560 from
// DH and from URDF, the Panda) and bit for bit on the closed-form two-link arm (its default
// pathTorque is m s'' + c s'^2 + g itself), at a feasible and at a tightened-to-violation profile.
TEST(Toppra, CheckOnePassTorqueAgreesWithTheValuesRoute) {
  for (const std::string name : {"puma560-joint-spline", "puma560-urdf-joint-spline", "panda-urdf-joint-spline",
                                 "two-link-line"}) {
    SCOPED_TRACE(name);
    const PathProblem pb = loadProblem(name);
    ToppraOptions o = withN(60);
    o.final_check = false;
    Solution sol = solveToppra(pb, 0.0, o);
    ASSERT_TRUE(hasProfile(sol.status)) << sol.message;
    for (int round = 0; round < 2; ++round) {
      if (round == 1)  // 2 % faster everywhere: over the limits
        for (double& v : sol.sdot) v *= 1.02;
      const std::vector<ProfileInterval> reading = readProfile(sol);
      std::vector<double> hi0, lo0, hi1, lo1;
      const LimitCheck a = checkLimits(pb, reading, CheckDensity{}, &hi0, &lo0);
      PathValueCache values(pb.dof());  // recording: every sample through m, c, g
      const LimitCheck b = checkLimits(pb, reading, CheckDensity{}, &hi1, &lo1, nullptr, &values);
      EXPECT_GT(values.size(), 4 * reading.size());
      double scale = 0.0;
      for (int i = 0; i < pb.dof(); ++i)
        scale = std::max({scale, std::abs(pb.limits().tau_max[i]), std::abs(pb.limits().tau_min[i])});
      ASSERT_EQ(hi0.size(), hi1.size());
      for (size_t k = 0; k < hi0.size(); ++k) {
        EXPECT_NEAR(hi0[k], hi1[k], 1e-12 * scale) << k;
        EXPECT_NEAR(lo0[k], lo1[k], 1e-12 * scale) << k;
      }
      EXPECT_NEAR(a.torque, b.torque, 1e-12);
      EXPECT_EQ(a.velocity, b.velocity);  // q' is the path's in both
      if (round == 1) {
        EXPECT_GT(a.torque, 1e-3);
      }
      if (name == "two-link-line") {
        EXPECT_EQ(hi0, hi1);
        EXPECT_EQ(lo0, lo1);
      }
    }
  }
}

// The final check reads the path values at the grid points from toppra's own (a PathValueCache):
// the measurement is bit for bit the one that evaluates every sample itself, on a uniform grid, on
// one with the path's breakpoints and zero-inertia points, and with velocity limits.
TEST(Toppra, CheckWithKnownGridValuesIsIdentical) {
  struct Case {
    PathProblem problem;
    ToppraOptions options;
  };
  std::vector<Case> cases;
  cases.push_back({loadProblem("two-link-line"), withN(100)});
  cases.push_back({zeroInertiaTipLine(), withN(101, ToppraOptions::Grid::kBreakpoints)});
  cases.push_back({pointMass(1.0, 0.0, 1.0, 1.0, 0.6), withN(37)});
  int with_excess = 0;
  for (Case& c : cases) {
    c.options.final_check = false;
    const Solution sol = solveToppra(c.problem, 0.0, c.options);
    ASSERT_TRUE(hasProfile(sol.status)) << sol.message;
    const int n = c.problem.dof();
    PathValueCache known(n);
    known.setRecording(false);  // as toppra uses it: the grid points only
    PathPoint p(n);
    PathWorkspace ws(n);
    for (const double s : sol.s) {
      c.problem.evaluateValues(s, p, ws);
      known.add(s, p);
    }
    std::vector<double> hi0, lo0, hi1, lo1;
    std::vector<IntervalPeak> pk0, pk1;
    const std::vector<ProfileInterval> reading = readProfile(sol);
    const LimitCheck a = checkLimits(c.problem, reading, CheckDensity{}, &hi0, &lo0, &pk0);
    const LimitCheck b = checkLimits(c.problem, reading, CheckDensity{}, &hi1, &lo1, &pk1, &known);
    testing::expectSameCheck(a, b, c.problem.name());
    EXPECT_EQ(hi0, hi1);
    EXPECT_EQ(lo0, lo1);
    ASSERT_EQ(pk0.size(), pk1.size());
    for (size_t k = 0; k < pk0.size(); ++k) {
      EXPECT_EQ(pk0[k].interval, pk1[k].interval);
      EXPECT_EQ(pk0[k].s, pk1[k].s);
      EXPECT_EQ(pk0[k].excess, pk1[k].excess);
    }
    if (a.worst() > 0.0) ++with_excess;
  }
  // Something to compare: an excess inside some interval (the final check is off) on the two arms.
  EXPECT_GE(with_excess, 2);
}

// The final check on two-link-line at the defaults (N = 4000): the profile passes it without a
// tightening round, and its time is reported in the details. How long it takes is measured in
// bench/bench_toppra.cpp (its check_fraction counter), not asserted here: a share of wall time
// depends on the machine's load (this assertion, < 80 %, failed at 88 % on a loaded machine).
TEST(Toppra, FinalCheckPassesWithoutTighteningAndIsTimed) {
  const PathProblem pb = loadProblem("two-link-line");
  const Solution sol = solveToppra(pb, 0.0);
  ASSERT_EQ(sol.status, Status::kSolved) << sol.message;
  EXPECT_EQ(sol.details.numbers.at("tightening_rounds"), 0.0);
  const double check = sol.details.numbers.at("final_check_time_s");
  EXPECT_GT(check, 0.0);
  EXPECT_LE(check, sol.solve_time_s);
  std::printf("toppra two-link-line defaults: solve %.3f ms, of which final check %.3f ms\n", 1e3 * sol.solve_time_s,
              1e3 * check);
}

TEST(Toppra, InfeasibleProblemsNameWhereTheSetBecameEmpty) {
  // A vertical arm (gravity along -y) too weak to hold itself stretched out: the tip line from
  // (0, 1.9) (arm up, little torque) to (1.9, 0) (horizontal, beyond the limits).
  Planar2RParams prm;
  prm.gravity = 9.81;
  Limits lim;
  lim.tau_max = Eigen::Vector2d(15.0, 10.0);
  lim.tau_min = -lim.tau_max;
  const PathProblem pb("weak-arm", std::make_unique<Planar2R>(prm),
                       std::make_unique<Planar2RLinePath>(1.0, 1.0, Eigen::Vector2d(0.0, 1.9), Eigen::Vector2d(1.9, 0.0), 1),
                       lim);
  EXPECT_THROW(pb.checkHoldable(), std::invalid_argument);
  const Solution sol = solveToppra(pb, 0.0, withN(200));
  ASSERT_EQ(sol.status, Status::kInfeasible) << sol.message;
  EXPECT_NE(sol.message.find("s = "), std::string::npos) << sol.message;
  // The set became empty where holding at rest needs more than the limits: check it.
  const double s_empty = sol.details.numbers.at("empty_set_s");
  const PathPoint p = pb.evaluate(s_empty);
  const bool beyond = (p.g.array().abs() > lim.tau_max.array()).any();
  EXPECT_TRUE(beyond || s_empty == pb.length()) << "s = " << s_empty << ", g = " << p.g.transpose();
  // One interval: the only profile stops at both ends: infeasible, saying so.
  const Solution one = solveToppra(loadProblem("point-mass"), 0.0, withN(1));
  EXPECT_EQ(one.status, Status::kInfeasible) << one.message;
  EXPECT_NE(one.message.find("too coarse"), std::string::npos) << one.message;
}

TEST(Toppra, StatusesOptionsAndRegistration) {
  const PathProblem pb = loadProblem("two-link-line");
  const Solution na = solveToppra(pb, 1e-3);
  EXPECT_EQ(na.status, Status::kNotApplicable);
  EXPECT_NE(na.message.find("eps2"), std::string::npos) << na.message;
  EXPECT_THROW(solveToppra(pb, -1.0), InputError);
  ToppraOptions bad;
  bad.N = 0;
  EXPECT_THROW(solveToppra(pb, 0.0, bad), InputError);
  const MethodInfo& info = findMethod("toppra");
  EXPECT_EQ(info.kind, MethodKind::kReachabilityAnalysis);
  EXPECT_TRUE(info.capabilities.eps2_zero);
  EXPECT_FALSE(info.capabilities.eps2_positive);
  EXPECT_TRUE(info.capabilities.velocity_limits);
  EXPECT_TRUE(info.capabilities.zero_inertia_points);
  EXPECT_EQ(info.capabilities.max_dof, 0);
  // solveToppra skips the attribute scan at eps2 = 0 because the declaration handles every
  // problem attribute: keep it so.
  EXPECT_TRUE(info.capabilities.gravity && info.capabilities.velocity_products && info.capabilities.varying_inertia &&
              info.capabilities.asymmetric_limits);
  EXPECT_THROW(info.make({{"no_such_option", "1"}}), InputError);
  EXPECT_THROW(info.make({{"grid", "random"}}), InputError);
  EXPECT_THROW(info.make({{"scheme", "midpoint"}}), InputError);
  EXPECT_THROW(info.make({{"N", "-3"}}), InputError);
  EXPECT_THROW(info.make({{"tolerance", "1"}}), InputError);
  auto method = info.make({{"N", "500"}, {"grid", "breakpoints"}, {"scheme", "interpolation"}, {"tolerance", "1e-10"}});
  const Solution sol = method->solve(pb, 0.0);
  ASSERT_EQ(sol.status, Status::kSolved) << sol.message;
  EXPECT_EQ(sol.s.size(), 501u);
  EXPECT_NE(sol.message.find("interpolation"), std::string::npos) << sol.message;
  EXPECT_EQ(method->solve(pb, 0.1).status, Status::kNotApplicable);
  // A six-joint robot with gravity (the PUMA catalogue problem): any number of joints.
  const PathProblem puma = loadProblem("puma560-joint-spline");
  const Solution ps = solveToppra(puma, 0.0, withN(1000));
  ASSERT_EQ(ps.status, Status::kSolved) << ps.message;
  const double Tp = bangBangTime(puma);
  EXPECT_LT(std::abs(ps.motion_time / Tp - 1.0), 5e-3);
}

}  // namespace
}  // namespace tebench
