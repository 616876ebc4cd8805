// The evaluator on profiles whose metrics are known by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "harness/evaluator.h"
#include "methods/common/limit_check.h"
#include "methods/bangbang/bangbang.h"
#include "methods/pmp/pmp.h"
#include "problems/problem_file.h"
#include "tests/testing/closed_forms.h"
#include "tests/testing/same_check.h"

namespace tebench {
namespace {

// Point mass m = 2, D = 1.5, F = 10: bang-bang at a = F/m = 5 up to s = 0.75, then -5.
// b = s'^2 is exactly piecewise linear in s, so three samples describe it exactly.
Solution bangBangPointMass() {
  Solution sol;
  sol.status = Status::kSolved;
  sol.s = {0.0, 0.75, 1.5};
  sol.sdot = {0.0, std::sqrt(2.0 * 5.0 * 0.75), 0.0};
  return sol;
}

TEST(Evaluator, BangBangPointMassByHand) {
  const PathProblem pm = loadProblem("point-mass");
  EvalOptions eo;
  eo.intervals = 1000;  // s = 0.75 is node 500
  const double eps2 = 0.01;
  const Metrics m = evaluate(pm, bangBangPointMass(), eps2, eo);
  ASSERT_TRUE(m.valid) << m.error;
  const double T = 2.0 * std::sqrt(0.3);  // 2 sqrt(mD/F)
  EXPECT_NEAR(m.motion_time, T, 1e-13);
  EXPECT_NEAR(m.energy, 100.0 * T, 1e-10);  // |tau| = 10 throughout
  EXPECT_NEAR(m.cost, T + eps2 * 100.0 * T, 1e-10);
  // s'' = (b_k+1 - b_k) / (2h) loses ~eps_mach * b / |b_k+1 - b_k| ~ 1e-16 * 7.5 / 0.015 relative
  // to cancellation near the peak speed: torques carry ~1e-13 of rounding.
  EXPECT_NEAR(m.peak_torque, 10.0, 1e-11);
  EXPECT_NEAR(m.rms_torque, 10.0, 1e-11);
  EXPECT_LT(m.max_torque_violation, 1e-12);
  EXPECT_EQ(m.max_velocity_violation, 0.0);
  EXPECT_EQ(m.start_speed, 0.0);
  EXPECT_EQ(m.end_speed, 0.0);
  // Node torques: +10 before the switch node, 0 at it (mean of +5 and -5), -10 after, so the
  // total variation is 20 and the only non-zero torque differences are the two 10 N steps
  // around s = 0.75, over intervals of duration dt = 2h / (sqrt(b_k) + sqrt(b_k+1)).
  // (the same rounding, summed over 1000 node differences)
  EXPECT_NEAR(m.torque_total_variation, 20.0, 1e-9);
  const double h = 1.5 / 1000, vpk = std::sqrt(7.5), vnb = std::sqrt(7.5 - 10.0 * h);
  const double dt = 2.0 * h / (vpk + vnb);
  EXPECT_NEAR(m.tau_dot_sq_integral, 2.0 * 100.0 / dt, 1e-6 * 200.0 / dt);
  EXPECT_NEAR(m.peak_tau_dot, 10.0 / dt, 1e-9 * 10.0 / dt);
}

TEST(Evaluator, UnsaturatedTimeEnergyPointMassConverges) {
  // The unsaturated closed form: s(t) = D (3 r^2 - 2 r^3), r = t/T, T = sqrt(6 eps m D).
  const PathProblem pm = loadProblem("point-mass");
  const double m = 2.0, D = 1.5, F = 10.0, eps2 = 0.1;
  const auto cf = closed_form::pointMassTimeEnergy(m, D, F, eps2);
  ASSERT_FALSE(cf.saturated);
  double prev_err = 1.0;
  for (int samples : {200, 800, 3200}) {
    Solution sol;
    sol.status = Status::kSolved;
    for (int k = 0; k <= samples; ++k) {
      // sample uniformly in time so that the ends are resolved
      const double r = static_cast<double>(k) / samples;
      sol.s.push_back(D * (3 * r * r - 2 * r * r * r));
      sol.sdot.push_back(D * (6 * r - 6 * r * r) / cf.motion_time);
    }
    sol.s.back() = D;
    EvalOptions eo;
    eo.intervals = 4 * samples;
    const Metrics mt = evaluate(pm, sol, eps2, eo);
    ASSERT_TRUE(mt.valid) << mt.error;
    const double err = std::abs(mt.cost - cf.cost) / cf.cost;
    EXPECT_LT(std::abs(mt.motion_time - cf.motion_time) / cf.motion_time, 1e-3);
    EXPECT_LT(err, 0.5 * prev_err) << samples;  // second order: 4x finer ~ 16x smaller
    prev_err = err;
    EXPECT_LT(mt.max_torque_violation, 1e-12);
  }
  EXPECT_LT(prev_err, 1e-5);
}

TEST(Evaluator, RejectsMalformedProfiles) {
  const PathProblem pm = loadProblem("point-mass");
  Solution base = bangBangPointMass();
  auto bad = [&](auto mutate, const std::string& word) {
    Solution s = base;
    mutate(s);
    const Metrics m = evaluate(pm, s, 0.0);
    EXPECT_FALSE(m.valid);
    EXPECT_NE(m.error.find(word), std::string::npos) << m.error;
  };
  bad([](Solution& s) { s.sdot.pop_back(); }, "s' values");
  bad([](Solution& s) { s.s.back() = 1.4; }, "not [0, 1.5]");
  bad([](Solution& s) { s.sdot[1] = -1.0; }, "s' >= 0");
  bad([](Solution& s) { s.sdot[1] = std::nan(""); }, "finite");
  bad([](Solution& s) { s.s[1] = 0.0; }, "strictly increasing");
  bad([](Solution& s) { s.s = {0.0, 0.5, 1.0, 1.5}; s.sdot = {0.0, 0.0, 0.0, 0.0}; }, "stops");
}

TEST(Evaluator, MeasuresTorqueViolation) {
  // Accelerating at 6 instead of 5 needs |tau| = 12 > 10: a 20 % violation.
  const PathProblem pm = loadProblem("point-mass");
  Solution sol;
  sol.status = Status::kSolved;
  sol.s = {0.0, 0.75, 1.5};
  sol.sdot = {0.0, std::sqrt(2.0 * 6.0 * 0.75), 0.0};
  const Metrics m = evaluate(pm, sol, 0.0);
  ASSERT_TRUE(m.valid);
  EXPECT_NEAR(m.max_torque_violation, 0.2, 1e-12);
}


// Bang-bang on the point mass read as smooth arcs with the break at the switch: exact.
TEST(Evaluator, SmoothArcsKeepBreaks) {
  const PathProblem pm = loadProblem("point-mass");
  Solution sol = bangBangPointMass();
  sol.profile_kind = Solution::ProfileKind::kSmoothArcs;
  sol.sddot = {5.0, -5.0, -5.0};
  sol.sddot_breaks = {{1, 5.0}};
  const Metrics m = evaluate(pm, sol, 0.0);
  ASSERT_TRUE(m.valid) << m.error;
  // 10-point Gauss-Legendre of ds / sqrt(b) per piece, summed over 1000 pieces: rounding ~1e-13.
  EXPECT_NEAR(m.motion_time, 2.0 * std::sqrt(0.3), 1e-12);
  EXPECT_LT(m.max_torque_violation, 1e-12);
  sol.sddot_breaks.clear();  // without the break the left arc would end decelerating: wrong
  const Metrics w = evaluate(pm, sol, 0.0);
  ASSERT_TRUE(w.valid) << w.error;
  EXPECT_GT(w.max_torque_violation, 0.1);
}

// The methods' final check (methods/common/limit_check.h) reads a profile with the evaluator's
// reader: on both kinds of profile it measures the evaluator's torque violation, and it flags an
// answer above the target with the excess, the joint (from 1) and s in the message.
TEST(Evaluator, FinalCheckMeasuresWhatTheEvaluatorMeasures) {
  const PathProblem pm = loadProblem("point-mass");
  Solution lin;
  lin.status = Status::kSolved;
  lin.s = {0.0, 0.75, 1.5};
  lin.sdot = {0.0, std::sqrt(2.0 * 6.0 * 0.75), 0.0};  // |tau| = 12 > 10 (a 20 % excess)
  Solution smooth = bangBangPointMass();
  smooth.profile_kind = Solution::ProfileKind::kSmoothArcs;
  smooth.sddot = {5.0, -5.0, -5.0};  // no break: the left arc bends and exceeds the limit inside
  for (const Solution* sol : {&lin, &smooth}) {
    const Metrics m = evaluate(pm, *sol, 0.0);
    ASSERT_TRUE(m.valid) << m.error;
    const LimitCheck c = checkLimits(pm, readProfile(*sol), CheckDensity{});
    EXPECT_GT(c.torque, 0.1);
    // Different sample points of the same reading: the check (8000 pieces, every piece's ends)
    // and the evaluator (4000 pieces, ends and 5 Gauss nodes) agree to the variation of the
    // excess over 1/8000 of the path.
    EXPECT_NEAR(c.torque, m.max_torque_violation, 1e-3 * m.max_torque_violation);
    EXPECT_EQ(c.torque_joint, 0);
    Solution flagged = *sol;
    EXPECT_FALSE(finalCheck("test", pm, flagged));
    EXPECT_EQ(flagged.status, Status::kNumericalFailure);
    EXPECT_TRUE(flagged.s.empty());
    EXPECT_NE(flagged.message.find("on joint 1 at s = "), std::string::npos) << flagged.message;
    EXPECT_NEAR(flagged.details.numbers.at("checked_torque_violation"), c.torque, 1e-15);
  }
  // A feasible profile passes and keeps its profile, with the measured excess recorded.
  Solution ok = bangBangPointMass();
  EXPECT_TRUE(finalCheck("test", pm, ok));
  EXPECT_EQ(ok.status, Status::kSolved);
  EXPECT_EQ(ok.s.size(), 3u);
  EXPECT_LT(ok.details.numbers.at("checked_torque_violation"), 1e-12);
  // A profile the reader cannot read is flagged, not passed.
  Solution bad = bangBangPointMass();
  bad.profile_kind = Solution::ProfileKind::kSmoothArcs;
  EXPECT_FALSE(finalCheck("test", pm, bad));
  EXPECT_NE(bad.message.find("cannot read"), std::string::npos) << bad.message;
}

// evaluateValues (what the evaluator and the final check call) gives the very numbers of evaluate:
// q, q', m, c, g and, in the workspace, q'' (the tracking reference reads it), on every kind of
// robot model (closed-form planar2r and point mass: the matrix route; serial chains: the RNEA in
// doubles against its dual-number values) and path (joint line and spline, the two-link tip line,
// Cartesian lines and arcs, a CSV spline).
TEST(Evaluator, EvaluateValuesGivesTheValuesOfEvaluate) {
  for (const char* name : {"two-link-line", "point-mass", "two-link-spline-mvc", "planar3r-tool-line",
                           "planar3r-csv-spline", "puma560-joint-spline-motors", "puma560-tool-arc",
                           "puma560-urdf-joint-spline", "panda-urdf-joint-spline"}) {
    SCOPED_TRACE(name);
    const PathProblem p = loadProblem(name);
    const int n = p.dof();
    PathPoint full(n), values(n);
    PathWorkspace wf(n), wv(n);
    for (int k = 0; k <= 40; ++k) {
      const double s = p.length() * (k == 40 ? 1.0 : std::fmod(0.618033988749895 * k, 1.0));
      p.evaluate(s, full, wf);
      p.evaluateValues(s, values, wv);
      for (int i = 0; i < n; ++i) {
        EXPECT_EQ(values.q[i], full.q[i]) << "s = " << s << ", joint " << i + 1;
        EXPECT_EQ(values.dq[i], full.dq[i]) << "s = " << s << ", joint " << i + 1;
        EXPECT_EQ(wv.path.ddq[i], wf.path.ddq[i]) << "s = " << s << ", joint " << i + 1;
        EXPECT_EQ(values.m[i], full.m[i]) << "s = " << s << ", joint " << i + 1;
        EXPECT_EQ(values.c[i], full.c[i]) << "s = " << s << ", joint " << i + 1;
        EXPECT_EQ(values.g[i], full.g[i]) << "s = " << s << ", joint " << i + 1;
      }
    }
  }
}

// The final check as first written (sorted sample lists, evaluate with the s-derivatives, torques
// through PathProblem::torque at the interval ends, evaluateTorque inside), kept here to pin the
// faster one (merged lists, evaluateValues, joint-by-joint torques) to the same numbers.
LimitCheck plainCheck(const PathProblem& problem, const std::vector<ProfileInterval>& reading,
                      const CheckDensity& density, std::vector<double>& over_hi, std::vector<double>& over_lo) {
  LimitCheck out;
  const int n = problem.dof();
  const size_t nn = static_cast<size_t>(n);
  over_hi.assign(reading.size() * nn, 0.0);
  over_lo.assign(reading.size() * nn, 0.0);
  const Limits& lim = problem.limits();
  const bool vel = lim.velocity_max.size() != 0;
  std::vector<double> knots = problem.path().breakpoints();
  std::sort(knots.begin(), knots.end());
  auto vertex = [](double x0, double f0, double x1, double f1, double x2, double f2) {
    const double d0 = (f1 - f0) / (x1 - x0), d1 = (f2 - f1) / (x2 - x1);
    const double c = (d1 - d0) / (x2 - x0);
    if (!(c < 0.0)) return -std::numeric_limits<double>::infinity();
    const double slope1 = d0 + c * (x1 - x0);
    const double xv = x1 - slope1 / (2.0 * c);
    if (!(xv >= x0 && xv <= x2)) return -std::numeric_limits<double>::infinity();
    return f1 - slope1 * slope1 / (4.0 * c);
  };
  for (size_t k = 0; k < reading.size(); ++k) {
    const ProfileInterval& q = reading[k];
    const int m = std::max({1, density.per_interval,
                            static_cast<int>(std::ceil(density.pieces * q.h / problem.length() - 1e-9))});
    std::vector<std::pair<double, bool>> xs;
    for (int j = 0; j <= m; ++j) xs.emplace_back((j == m) ? q.h : q.h * j / m, false);
    for (double kn : knots)
      if (kn > q.s0 && kn < q.s1) xs.emplace_back(kn - q.s0, true);
    std::sort(xs.begin(), xs.end());
    const size_t ns = xs.size();
    std::vector<double> ss(ns), f[3] = {std::vector<double>(ns * nn), std::vector<double>(ns * nn),
                                        std::vector<double>(ns * nn, 0.0)};
    for (size_t j = 0; j < ns; ++j) {
      const double x = xs[j].first, b = x == 0.0 ? q.b0 : (x == q.h ? q.b1 : q.b(x));
      ss[j] = q.sAt(x);
      const PathPoint p = problem.evaluate(ss[j]);
      VectorXd tau = PathProblem::torque(p, 0.5 * q.db(x), std::max(b, 0.0));
      // Inside an interval the check takes the one-pass torque (equal to the above to rounding:
      // tests/toppra_test.cpp, CheckOnePassTorqueAgreesWithTheValuesRoute), here the same call.
      if (x != 0.0 && x != q.h) {
        PathPoint scratch(problem.dof());
        PathWorkspace ws(problem.dof());
        problem.evaluateTorque(ss[j], 0.5 * q.db(x), std::max(b, 0.0), tau, scratch, ws);
      }
      for (size_t i = 0; i < nn; ++i) {
        const int ii = static_cast<int>(i);
        f[0][j * nn + i] = tau[ii] - lim.tau_max[ii];
        f[1][j * nn + i] = lim.tau_min[ii] - tau[ii];
        if (vel) f[2][j * nn + i] = std::abs(p.dq[ii]) * std::sqrt(std::max(b, 0.0)) - lim.velocity_max[ii];
      }
    }
    auto top = [&](const std::vector<double>& g, size_t i, double* where) {
      size_t jm = 0;
      for (size_t j = 1; j < ns; ++j)
        if (g[j * nn + i] > g[jm * nn + i]) jm = j;
      *where = ss[jm];
      const double v = g[jm * nn + i];
      if (ns < 3) return v;
      const size_t c = std::clamp<size_t>(jm, 1, ns - 2);
      if (xs[c].second) return v;
      return std::max(v, vertex(xs[c - 1].first, g[(c - 1) * nn + i], xs[c].first, g[c * nn + i], xs[c + 1].first,
                                g[(c + 1) * nn + i]));
    };
    for (size_t i = 0; i < nn; ++i) {
      const int ii = static_cast<int>(i);
      double s_hi = 0.0, s_lo = 0.0;
      const double e_hi = top(f[0], i, &s_hi), e_lo = top(f[1], i, &s_lo);
      over_hi[k * nn + i] = e_hi;
      over_lo[k * nn + i] = e_lo;
      const double r_hi = problem.torqueViolation(ii, lim.tau_max[ii] + e_hi);
      const double r_lo = problem.torqueViolation(ii, lim.tau_min[ii] - e_lo);
      const double e = std::max(r_hi, r_lo), se = r_hi >= r_lo ? s_hi : s_lo;
      if (e > out.torque) out.torque = e, out.torque_s = se, out.torque_joint = ii;
      if (vel) {
        double sv = 0.0;
        const double ev = std::max(0.0, top(f[2], i, &sv)) / lim.velocity_max[ii];
        if (ev > out.velocity) out.velocity = ev, out.velocity_s = sv, out.velocity_joint = ii;
      }
    }
  }
  return out;
}

// The final check of a reading asserted equal, bit for bit, to plainCheck's; returns the plain
// check and its per-interval excesses for further comparisons.
struct PlainCheck {
  LimitCheck check;
  std::vector<double> hi, lo;
};
PlainCheck expectPlainCheckNumbers(const PathProblem& p, const std::vector<ProfileInterval>& reading) {
  PlainCheck plain;
  std::vector<double> hi, lo;
  const LimitCheck c = checkLimits(p, reading, CheckDensity{}, &hi, &lo);
  plain.check = plainCheck(p, reading, CheckDensity{}, plain.hi, plain.lo);
  testing::expectSameCheck(c, plain.check);
  EXPECT_EQ(hi, plain.hi);
  EXPECT_EQ(lo, plain.lo);
  return plain;
}

// The final check gives bit for bit what the plain check gives, on profiles that exceed the limits
// and on ones that keep within them, linear and smooth-arc readings, paths with knots (splines)
// and without, with and without velocity limits.
TEST(Evaluator, FinalCheckGivesThePlainChecksNumbers) {
  for (const char* name : {"two-link-line", "two-link-spline-mvc", "two-link-velocity", "planar3r-csv-spline",
                           "puma560-tool-arc", "puma560-joint-spline"}) {
    const PathProblem p = loadProblem(name);
    const double sf = p.length();
    // A rest-to-rest hump b = B sin(pi s / s_f) on 57 intervals (not aligned with any knot), B set
    // from the lowest MVC of the samples.
    double bmin = std::numeric_limits<double>::infinity();
    for (int k = 1; k < 57; ++k) bmin = std::min(bmin, p.mvcSquared(p.evaluate(sf * k / 57)));
    if (!std::isfinite(bmin)) bmin = 1.0;
    for (double scale : {0.3, 2.0}) {
      for (bool smooth : {false, true}) {
        SCOPED_TRACE(std::string(name) + " scale " + std::to_string(scale) + (smooth ? " smooth" : " linear"));
        Solution sol;
        sol.status = Status::kSolved;
        for (int k = 0; k <= 57; ++k) {
          const double x = std::numbers::pi * k / 57, B = scale * bmin;
          sol.s.push_back(sf * k / 57);
          sol.sdot.push_back(k == 0 || k == 57 ? 0.0 : std::sqrt(B * std::sin(x)));
          sol.sddot.push_back(0.5 * B * std::cos(x) * std::numbers::pi / sf);  // b' / 2
        }
        if (smooth) sol.profile_kind = Solution::ProfileKind::kSmoothArcs;
        const PlainCheck plain = expectPlainCheckNumbers(p, readProfile(sol));
        if (scale > 1.0) {
          EXPECT_GT(plain.check.worst(), 1e-3);  // the test covers a violation found
        }
      }
    }
  }
}

// The same on seeded random profiles: uneven intervals (some very short), humps over and under the
// limits, both readings; on the two-link problems (no one-pass torque route) also with every path
// value read from a cache that an earlier recording check filled, inside intervals too.
TEST(Evaluator, FinalCheckGivesThePlainChecksNumbersOnRandomProfiles) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const char* name : {"two-link-line", "two-link-velocity", "two-link-spline-mvc", "planar3r-csv-spline",
                           "puma560-joint-spline"}) {
    const PathProblem p = loadProblem(name);
    const bool two_link = std::string(name).rfind("two-link", 0) == 0;
    const double sf = p.length();
    double bmin = std::numeric_limits<double>::infinity();
    for (int k = 1; k < 64; ++k) bmin = std::min(bmin, p.mvcSquared(p.evaluate(sf * k / 64)));
    if (!std::isfinite(bmin)) bmin = 1.0;
    int exceeded = 0;
    for (int trial = 0; trial < 8; ++trial) {
      const int intervals = 3 + static_cast<int>(u(rng) * 300);
      std::vector<double> s = {0.0, sf};
      for (int k = 1; k < intervals; ++k) {
        const double x = sf * u(rng);
        s.push_back(x);
        if (u(rng) < 0.1) s.push_back(std::min(sf, x + 1e-7 * sf * u(rng)));  // a very short interval
      }
      std::sort(s.begin(), s.end());
      s.erase(std::unique(s.begin(), s.end()), s.end());
      const double B = (trial < 4 ? 0.05 : 1.5) * (0.5 + u(rng)) * bmin, w = 3.0 + 10.0 * u(rng), phase = 6.0 * u(rng);
      Solution sol;
      sol.status = Status::kSolved;
      for (double x : s) {
        const double t = std::numbers::pi * x / sf;
        const double b = x == 0.0 || x == sf ? 0.0 : B * std::sin(t) * (1.0 + 0.2 * std::sin(w * t + phase));
        sol.s.push_back(x);
        sol.sdot.push_back(std::sqrt(std::max(b, 0.0)));
        const double wave = 1.0 + 0.2 * std::sin(w * t + phase), dwave = 0.2 * w * std::cos(w * t + phase);
        const double db = B * std::numbers::pi / sf * (std::cos(t) * wave + std::sin(t) * dwave);  // b' in s
        sol.sddot.push_back(0.5 * db);
      }
      if (trial % 2) sol.profile_kind = Solution::ProfileKind::kSmoothArcs;
      SCOPED_TRACE(std::string(name) + " trial " + std::to_string(trial));
      const auto reading = readProfile(sol);
      const PlainCheck plain = expectPlainCheckNumbers(p, reading);
      if (plain.check.worst() > 1e-3) ++exceeded;
      if (two_link) {
        PathValueCache cache(p.dof());
        std::vector<double> rec_hi, rec_lo, known_hi, known_lo;
        const LimitCheck recorded = checkLimits(p, reading, CheckDensity{}, &rec_hi, &rec_lo, nullptr, &cache);
        cache.setRecording(false);
        const LimitCheck known = checkLimits(p, reading, CheckDensity{}, &known_hi, &known_lo, nullptr, &cache);
        testing::expectSameCheck(recorded, plain.check, "recording cache");
        testing::expectSameCheck(known, plain.check, "filled cache");
        EXPECT_EQ(rec_hi, plain.hi);
        EXPECT_EQ(known_hi, plain.hi);
        EXPECT_EQ(known_lo, plain.lo);
      }
    }
    EXPECT_GT(exceeded, 0) << name;  // the family covers violations found
    EXPECT_LT(exceeded, 8) << name;  // and profiles within the limits
  }
}

// bangbang's two-link-line profile at rtol 1e-12 (its claim accurate to ~1e-12) is measured to
// within 1e-9 in motion time with a torque violation below 1e-9.
TEST(Evaluator, BangBangTwoLinkLineAgreesWithItsTightClaim) {
  const PathProblem pb = loadProblem("two-link-line");
  BangBangOptions tight;
  tight.rtol = 1e-12;
  tight.atol = 1e-14;
  const Solution sol = solveBangBang(pb, 0.0, tight);
  ASSERT_EQ(sol.status, Status::kSolved) << sol.message;
  const Metrics m = evaluate(pb, sol, 0.0);
  ASSERT_TRUE(m.valid) << m.error;
  EXPECT_NEAR(m.motion_time / sol.motion_time - 1.0, 0.0, 1e-9);
  EXPECT_LT(m.max_torque_violation, 1e-9);
  EXPECT_LT(m.eval_error_estimate, 1e-12);
}

// pmp at a tight tolerance: cost and motion time within 1e-9 of its own claims, at its default
// output size. Measured 2e-10 in cost and 2e-11 to 1e-10 in motion time. The motion time is the
// sensitive one: the cost is stationary at the optimum, so a reading error of the profile moves
// it only at second order, while the time moves at first order. Before pmp graded its samples
// towards the rest ends, the piece that reached rest was read 1.7e-8 short in time at eps2 = 1e-3
// (docs/method-pmp.md, "Output").
TEST(Evaluator, PmpTwoLinkLineAgreesWithItsTightClaim) {
  const PathProblem pb = loadProblem("two-link-line");
  PmpOptions tight;
  tight.rtol = 1e-12;
  tight.atol = 1e-14;
  tight.miss_tol = 1e-11;
  for (double eps2 : {1e-1, 1e-3, 1e-5}) {
    const Solution sol = solvePmp(pb, eps2, tight);
    ASSERT_TRUE(hasProfile(sol.status)) << sol.message;
    const Metrics m = evaluate(pb, sol, eps2);
    ASSERT_TRUE(m.valid) << m.error;
    EXPECT_NEAR(m.cost / sol.cost - 1.0, 0.0, 1e-9) << eps2;
    EXPECT_NEAR(m.motion_time / sol.motion_time - 1.0, 0.0, 1e-9) << eps2;
    EXPECT_LT(m.eval_error_estimate, 1e-12);
  }
}

}  // namespace
}  // namespace tebench
