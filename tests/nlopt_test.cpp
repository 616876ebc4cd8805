// Tests of the `nlopt` method (methods/nlopt): the B-spline basis, the quadrature against a closed
// form, gradients and constraint rows against finite differences and direct torques, the point-mass
// closed forms, agreement with `ipopt` on two-link-line, convergence in K, honest feasibility
// reports, sweeps, algorithms and options. Numbers quoted are measurements (docs/method-nlopt.md).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "harness/evaluator.h"
#include "harness/registry.h"
#include "methods/nlopt/nlopt_method.h"
#include "methods/nlopt/transcription.h"
#include "problems/problem_file.h"
#include "tests/testing/closed_forms.h"

namespace tebench {
namespace {

using nlopt_detail::CubicSpline;
using nlopt_detail::LinearRows;
using nlopt_detail::SplinePoint;
using nlopt_detail::SplineTranscription;

constexpr double kPi = 3.14159265358979323846;

Solution solveOne(const PathProblem& problem, double eps2, const OptionMap& o = {}) {
  return findMethod("nlopt").make(o)->solve(problem, eps2);
}

double evaluatedCost(const PathProblem& problem, const Solution& sol, double eps2) {
  const Metrics m = evaluate(problem, sol, eps2);
  EXPECT_TRUE(m.valid) << m.error;
  return m.cost;
}

// ---------------------------------------------------------------------------------------------
// The spline.

TEST(NloptSpline, BasisIsAPartitionOfUnityWithMatchingDerivatives) {
  for (int L : {1, 2, 3, 7}) {
    const CubicSpline sp(1.7, L);
    std::array<double, 4> N, dN, Np, dNp, Nm, dNm;
    for (int k = 0; k <= 200; ++k) {
      const double s = 1.7 * k / 200;
      int f;
      sp.basis(s, &f, N, dN);
      double sum = 0.0, dsum = 0.0;
      for (int r = 0; r < 4; ++r) {
        EXPECT_GE(N[r], -1e-15);
        sum += N[r];
        dsum += dN[r];
      }
      EXPECT_NEAR(sum, 1.0, 1e-14) << "L = " << L << ", s = " << s;
      EXPECT_NEAR(dsum, 0.0, 1e-12) << "L = " << L << ", s = " << s;
      // Derivatives against central differences inside a knot span (same span on both sides).
      const double h = 1e-6, u = std::fmod(s, 1.7 / L) / (1.7 / L);
      if (u < 1e-3 || u > 1.0 - 1e-3 || s + h > 1.7) continue;
      int fp, fm;
      sp.basis(s + h, &fp, Np, dNp);
      sp.basis(s - h, &fm, Nm, dNm);
      ASSERT_EQ(fp, f);
      ASSERT_EQ(fm, f);
      for (int r = 0; r < 4; ++r) EXPECT_NEAR(dN[r], (Np[r] - Nm[r]) / (2 * h), 1e-6 * (1.0 + std::abs(dN[r])));
    }
  }
}

// Coefficients of the spline equal to the quadratic b(s) = alpha s (s_f - s) (cubic splines
// reproduce quadratics; coefficient k is the polar form at the knots t_{k+1}, t_{k+2}, t_{k+3}).
std::vector<double> quadraticCoefficients(double sf, int L, double alpha) {
  std::vector<double> t(static_cast<size_t>(L) + 7, 0.0);
  for (int i = 1; i < L; ++i) t[3 + i] = i * sf / L;
  for (int k = L + 3; k < L + 7; ++k) t[k] = sf;
  std::vector<double> x;
  for (int k = 1; k <= L + 1; ++k) {
    const double a = t[k + 1], b = t[k + 2], c = t[k + 3];
    x.push_back(alpha * (sf * (a + b + c) / 3.0 - (a * b + a * c + b * c) / 3.0));
  }
  return x;
}

// b = alpha s (s_f - s) on the point mass (m constant, no c, g): s = s_f (1 - cos theta) / 2 gives
// dt = dtheta / sqrt(alpha), T = pi / sqrt(alpha), tau = m alpha s_f cos(theta) / 2 and
// integral tau^2 dt = (m alpha s_f / 2)^2 pi / (2 sqrt(alpha)). The integrand has 1/sqrt(s)
// singularities at both ends: without the substitution Gauss-Legendre would miss ~1e-2.
TEST(NloptQuadrature, CostOfAQuadraticProfileMatchesTheClosedForm) {
  const PathProblem problem = loadProblem("point-mass");
  const double sf = problem.length(), m = problem.evaluate(0.3 * sf).m[0];
  ASSERT_NEAR(problem.evaluate(0.9 * sf).m[0], m, 1e-14);
  for (int K : {3, 4, 9, 30}) {
    for (double eps2 : {0.0, 0.01, 1.0}) {
      const double alpha = 7.0;
      SplineTranscription tr(problem, K, 8);
      tr.setEps2(eps2);
      const std::vector<double> y = quadraticCoefficients(sf, K - 1, alpha);
      const double T = kPi / std::sqrt(alpha);
      const double E = std::pow(m * alpha * sf / 2.0, 2) * kPi / (2.0 * std::sqrt(alpha));
      // 8 Gauss nodes on the substituted end pieces: the u-integrand 1/sqrt(s_f - len u^2) has
      // its singularity at u = sqrt(s_f / len), which limits the convergence when an end piece is
      // long: up to 1.5e-9 measured at K = 3 (pieces of half the path), 5e-12 at K = 4, less beyond.
      // Far below any discretisation error; without the substitution the error is ~1e-2.
      const double tol = K == 3 ? 3e-9 : 2e-11;
      EXPECT_NEAR(tr.motionTime(y.data()), T, tol * T) << "K = " << K;
      EXPECT_NEAR(tr.objective(y.data(), nullptr), T + eps2 * E, tol * (T + eps2 * E)) << "K = " << K;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Derivatives and rows.

TEST(NloptDerivatives, GradientMatchesFiniteDifferences) {
  for (const char* name : {"two-link-line", "point-mass"}) {
    const PathProblem problem = loadProblem(name);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> U(0.5, 1.5);
    for (int K : {3, 12, 40}) {
      for (double eps2 : {0.0, 1e-3, 1.0}) {
        SplineTranscription tr(problem, K, 8);
        tr.setBRef(50.0);
        tr.setEps2(eps2);
        std::vector<double> y(static_cast<size_t>(K)), g(static_cast<size_t>(K));
        for (double& v : y) v = U(rng);
        tr.objective(y.data(), g.data());
        double scale = 0.0;
        for (double v : g) scale = std::max(scale, std::abs(v));
        for (int j = 0; j < K; ++j) {
          // Central differences: truncation ~h^2, rounding ~1e-16/h, so ~1e-10 relative here.
          const double h = 1e-5 * y[j], y0 = y[j];
          y[j] = y0 + h;
          const double fp = tr.objective(y.data(), nullptr);
          y[j] = y0 - h;
          const double fm = tr.objective(y.data(), nullptr);
          y[j] = y0;
          EXPECT_NEAR(g[j], (fp - fm) / (2 * h), 1e-7 * scale) << name << ", K = " << K << ", eps2 = " << eps2 << ", j = " << j;
        }
      }
    }
  }
}

// The rows are linear in y; their values must be the torques of PathProblem::torque at (b'/2, b).
TEST(NloptDerivatives, RowsAreTheNormalisedTorquesAndVelocityBound) {
  const PathProblem problem = loadProblem("two-link-line");
  const int K = 9, n = problem.dof();
  SplineTranscription tr(problem, K, 8);
  tr.setBRef(20.0);
  std::vector<double> y(K);
  for (int j = 0; j < K; ++j) y[j] = 0.3 + 0.1 * j;
  const Limits& lim = problem.limits();
  for (double s : {0.0, 0.13 * problem.length(), 0.5 * problem.length(), problem.length()}) {
    const SplinePoint p = tr.pointAt(s);
    LinearRows rows;
    tr.appendRows(p, rows);
    ASSERT_GE(rows.rows(), 2 * n);
    const double b = tr.b(p, y.data()), db = tr.db(p, y.data());
    const VectorXd tau = PathProblem::torque(problem.evaluate(s), 0.5 * db, b);
    for (int i = 0; i < n; ++i) {
      const double range = lim.tau_max[i] - lim.tau_min[i];
      double up = rows.r[2 * i], lo = rows.r[2 * i + 1];
      for (int j = 0; j < K; ++j) {
        up += rows.A[static_cast<size_t>(2 * i) * K + j] * y[j];
        lo += rows.A[static_cast<size_t>(2 * i + 1) * K + j] * y[j];
      }
      EXPECT_NEAR(up, (tau[i] - lim.tau_max[i]) / range, 1e-12) << "s = " << s;
      EXPECT_NEAR(lo, (lim.tau_min[i] - tau[i]) / range, 1e-12) << "s = " << s;
    }
    if (s == 0.0) {
      EXPECT_EQ(b, 0.0);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Closed forms, agreement, convergence.

// Point mass, closed forms of tests/testing/closed_forms.h. The time-optimal b is a triangle
// (kink at s_f / 2) and the saturated eps2 > 0 optima have jumps in b'': a C^2 cubic spline
// converges slowly there (measured at the defaults, K = 40: 1.4e-4 at eps2 = 0, 1.2e-6 at 1e-3,
// 9.8e-6 at 0.1 and 1 (unsaturated; the sqrt(s) ends limit the order)). Bounds: 2.5x those.
TEST(NloptClosedForms, PointMassCostWithinDocumentedAccuracy) {
  const PathProblem problem = loadProblem("point-mass");
  const double m = 2.0, D = 1.5, F = 10.0;
  struct Case {
    double eps2, tol;
  };
  for (const Case& c : {Case{0.0, 3.5e-4}, Case{1e-3, 3e-6}, Case{0.1, 2.5e-5}, Case{1.0, 2.5e-5}}) {
    const Solution sol = solveOne(problem, c.eps2);
    ASSERT_EQ(sol.status, Status::kSolved) << sol.message;
    const double ref = closed_form::pointMassTimeEnergy(m, D, F, c.eps2).cost;
    // The optimum of a restricted (spline) family is never below the true optimum.
    EXPECT_GE(sol.cost, ref * (1.0 - 1e-12)) << "eps2 = " << c.eps2;
    EXPECT_NEAR(sol.cost, ref, c.tol * ref) << "eps2 = " << c.eps2;
    EXPECT_NEAR(evaluatedCost(problem, sol, c.eps2), ref, c.tol * ref) << "eps2 = " << c.eps2;
    EXPECT_LE(sol.details.numbers.at("checked_torque_violation"), 1e-6);
  }
}

// ipopt (N = 1000, within ~2e-5 of the fine-grid limit, docs/method-ipopt.md) against nlopt at
// its defaults; nlopt's own error (measured against ipopt N = 8000) dominates: 4.8e-4 at eps2 = 0,
// 2.7e-4 at 1e-4, 1.0e-5 at 1e-2 and 1. Bounds: ~2x those.
TEST(NloptAgreement, TwoLinkLineAgreesWithIpopt) {
  const PathProblem problem = loadProblem("two-link-line");
  const std::vector<double> eps2 = {0.0, 1e-4, 1e-2, 1.0};
  const std::vector<double> tol = {1e-3, 6e-4, 5e-5, 5e-5};
  const std::vector<Solution> a = findMethod("nlopt").make({})->solveSweep(problem, eps2);
  const std::vector<Solution> b = findMethod("ipopt").make({})->solveSweep(problem, eps2);
  for (size_t k = 0; k < eps2.size(); ++k) {
    ASSERT_TRUE(hasProfile(a[k].status)) << a[k].message;
    ASSERT_EQ(b[k].status, Status::kSolved) << b[k].message;
    const double ca = evaluatedCost(problem, a[k], eps2[k]), cb = evaluatedCost(problem, b[k], eps2[k]);
    EXPECT_NEAR(ca, cb, tol[k] * cb) << "eps2 = " << eps2[k];
    EXPECT_NEAR(a[k].cost, b[k].cost, tol[k] * cb) << "eps2 = " << eps2[k];
    EXPECT_LE(a[k].details.numbers.at("checked_torque_violation"), 1e-6);
  }
}

// The error against the closed form shrinks as K grows (K = 10, 20, 40 on the point mass; measured
// 3.0e-3, 6.2e-4, 1.4e-4 at eps2 = 0 and 9.2e-5, 2.9e-5, 9.8e-6 at 1e-2).
TEST(NloptConvergence, ErrorShrinksAsKGrows) {
  const PathProblem problem = loadProblem("point-mass");
  for (double eps2 : {0.0, 1e-2}) {
    const double ref = closed_form::pointMassTimeEnergy(2.0, 1.5, 10.0, eps2).cost;
    double previous = INFINITY;
    for (int K : {10, 20, 40}) {
      const Solution sol = solveOne(problem, eps2, {{"coefficients", std::to_string(K)}});
      ASSERT_EQ(sol.status, Status::kSolved) << sol.message;
      const double err = sol.cost - ref;
      EXPECT_GT(err, -1e-12 * ref);
      EXPECT_LT(err, 0.7 * previous) << "eps2 = " << eps2 << ", K = " << K;
      previous = err;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Feasibility is reported honestly.

// With few samples and no exchange, the limits hold at the samples only: the spline's torque
// bulges past them in between. The method must say so (infeasible) and the evaluator, run on the
// kept profile, must see the violation too.
TEST(NloptFeasibility, ViolationBetweenSamplesIsNotSolved) {
  const PathProblem problem = loadProblem("two-link-line");
  const Solution sol = solveOne(problem, 0.0, {{"samples_per_interval", "3"}, {"coefficients", "10"}, {"exchange_rounds", "0"}});
  ASSERT_EQ(sol.status, Status::kInfeasible) << sol.message;
  const double v = sol.details.numbers.at("checked_torque_violation");
  EXPECT_GT(v, 1e-5);  // measured 4.2e-4
  EXPECT_NE(sol.message.find("between the constraint samples"), std::string::npos) << sol.message;
  ASSERT_FALSE(sol.s.empty());
  const Metrics m = evaluate(problem, sol, 0.0);
  ASSERT_TRUE(m.valid) << m.error;
  EXPECT_GT(m.max_torque_violation, 0.5 * v);

  // The same with exchange rounds: the violated points become rows and the result is feasible.
  const Solution ok = solveOne(problem, 0.0, {{"samples_per_interval", "3"}, {"coefficients", "10"}});
  ASSERT_TRUE(hasProfile(ok.status)) << ok.message;
  EXPECT_LE(ok.details.numbers.at("checked_torque_violation"), 1e-6);
  EXPECT_GT(ok.details.numbers.at("exchange_rounds"), 0.0);
}

// The profile goes out as smooth arcs (b and s'' = b'/2 at the check points): the evaluator's cubic
// Hermite reading reproduces the spline, so its independent measurement agrees with the method's
// check (<= 1e-6; measured 0 on two-link-line, 3.2e-7 on the point mass at eps2 = 0).
TEST(NloptFeasibility, EvaluatorConfirmsTheCheck) {
  for (const char* name : {"two-link-line", "point-mass"}) {
    const PathProblem problem = loadProblem(name);
    for (double eps2 : {0.0, 1e-4}) {
      const Solution sol = solveOne(problem, eps2);
      ASSERT_TRUE(hasProfile(sol.status)) << sol.message;
      EXPECT_EQ(sol.profile_kind, Solution::ProfileKind::kSmoothArcs);
      const Metrics m = evaluate(problem, sol, eps2);
      ASSERT_TRUE(m.valid) << m.error;
      EXPECT_LE(m.max_torque_violation, 1e-6) << name << ", eps2 = " << eps2;
      EXPECT_NEAR(m.cost, sol.cost, 1e-6 * sol.cost) << name << ", eps2 = " << eps2;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Sweeps, algorithms, options.

TEST(NloptSweep, WarmStartedSweepMatchesColdSolves) {
  const PathProblem problem = loadProblem("two-link-line");
  const std::vector<double> eps2 = {1.0, 1e-2, 1e-3};
  const std::vector<Solution> warm = findMethod("nlopt").make({})->solveSweep(problem, eps2);
  for (size_t k = 0; k < eps2.size(); ++k) {
    ASSERT_TRUE(hasProfile(warm[k].status)) << warm[k].message;
    EXPECT_EQ(warm[k].details.numbers.at("warm_started"), k > 0 ? 1.0 : 0.0);
    EXPECT_GT(warm[k].solve_time_s, 0.0);
    const Solution cold = solveOne(problem, eps2[k]);
    ASSERT_TRUE(hasProfile(cold.status)) << cold.message;
    // Same convex problem (modulo the exchanged rows): optima agree to the solver's tolerance.
    EXPECT_NEAR(warm[k].cost, cold.cost, 1e-7 * cold.cost) << "eps2 = " << eps2[k];
  }
}

TEST(NloptAlgorithms, MmaAndCobylaAgreeWithSlsqpOnThePointMass) {
  const PathProblem problem = loadProblem("point-mass");
  const double eps2 = 0.1;
  const OptionMap small = {{"coefficients", "10"}};
  const Solution ref = solveOne(problem, eps2, small);
  ASSERT_EQ(ref.status, Status::kSolved) << ref.message;
  for (const char* alg : {"mma", "cobyla"}) {
    OptionMap o = small;
    o["algorithm"] = alg;
    o["tol"] = "1e-8";
    const Solution sol = solveOne(problem, eps2, o);
    ASSERT_TRUE(hasProfile(sol.status)) << alg << ": " << sol.message;
    EXPECT_EQ(sol.details.text.at("algorithm"), alg);
    // Both stop on relative changes (1e-8), not on a KKT test: agreement to 1e-5.
    EXPECT_NEAR(sol.cost, ref.cost, 1e-5 * ref.cost) << alg;
  }
}

TEST(NloptOptions, BadOptionsAndEps2AreInputErrors) {
  const MethodInfo& info = findMethod("nlopt");
  EXPECT_THROW(info.make({{"coefficients", "2"}}), InputError);
  EXPECT_THROW(info.make({{"samples_per_interval", "0"}}), InputError);
  EXPECT_THROW(info.make({{"algorithm", "bfgs"}}), InputError);
  EXPECT_THROW(info.make({{"bogus", "1"}}), InputError);
  const PathProblem problem = loadProblem("point-mass");
  EXPECT_THROW(info.make({})->solve(problem, -1.0), InputError);
  EXPECT_THROW(info.make({})->solve(problem, NAN), InputError);
  EXPECT_EQ(info.kind, MethodKind::kDirectTranscription);
  for (const char* name : {"point-mass", "two-link-line"})
    EXPECT_EQ(explainNotApplicable(info, loadProblem(name), 0.0), "") << name;
}

TEST(NloptLimits, IterationLimitIsAStatus) {
  const PathProblem problem = loadProblem("two-link-line");
  const Solution sol = solveOne(problem, 0.0, {{"max_eval", "3"}});
  EXPECT_EQ(sol.status, Status::kIterationLimit) << sol.message;
}

}  // namespace
}  // namespace tebench
