// Tests of the Ipopt transcriptions (methods/ipopt): derivatives, Ipopt's derivative checker,
// closed forms, agreement with bangbang, convergence orders, the eps2 trade-off, statuses,
// options and the process-wide lock. Numbers quoted in comments are measurements on this suite
// (docs/method-ipopt.md).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <thread>

#include "harness/evaluator.h"
#include "harness/reference.h"
#include "harness/registry.h"
#include "methods/ipopt/ipopt.h"
#include "methods/ipopt/nlp.h"
#include "problems/problem_file.h"
#include "tests/testing/closed_forms.h"
#include "tests/testing/test_size.h"

namespace tebench {
namespace {

using ipopt_detail::Nlp;
using ipopt_detail::PathGrid;
using ipopt_detail::PathNlp;
using ipopt_detail::TimeNlp;
using ipopt_detail::TorquePoints;

std::unique_ptr<Method> make(const std::string& name, const OptionMap& o = {}) {
  return findMethod(name).make(o);
}

// ---------------------------------------------------------------------------------------------
// Derivatives against central finite differences.

// Relative step of the central differences; their error is ~step^2 (truncation) + eps/step
// (rounding), ~1e-10 relative for these smooth functions.
constexpr double kFdStep = 1e-6;
// Agreement required, relative to the largest entry of the compared quantity.
constexpr double kFdTol = 1e-6;

struct Dense {
  int rows, cols;
  std::vector<double> v;
  Dense(int r, int c) : rows(r), cols(c), v(static_cast<size_t>(r) * c, 0.0) {}
  double& operator()(int i, int j) { return v[static_cast<size_t>(i) * cols + j]; }
  double maxAbs() const {
    double m = 0.0;
    for (double x : v) m = std::max(m, std::abs(x));
    return m;
  }
};

double step(double x) { return kFdStep * (std::abs(x) + 1e-2); }

// Checks gradient, constraint Jacobian and Lagrangian Hessian of nlp at x (variables with equal
// bounds are fixed in Ipopt and skipped).
void checkDerivatives(Nlp& nlp, std::vector<double> x, const std::string& what) {
  const int nv = nlp.numVariables(), m = nlp.numConstraints();
  std::vector<double> xl(nv), xu(nv), gl(m), gu(m);
  nlp.bounds(xl.data(), xu.data(), gl.data(), gu.data());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::vector<double> lambda(m);
  for (double& l : lambda) l = U(rng);
  const double sigma = 0.7;

  std::vector<double> grad(nv), gp(nv), gm(nv), cp(m), cm(m);
  ASSERT_TRUE(nlp.gradient(x.data(), grad.data())) << what;
  Dense J(m, nv), H(nv, nv);
  {
    const auto& t = nlp.jacobianStructure();
    std::vector<double> val(t.size());
    ASSERT_TRUE(nlp.jacobian(x.data(), val.data())) << what;
    for (int e = 0; e < t.size(); ++e) J(t.row[e], t.col[e]) += val[e];
  }
  {
    const auto& t = nlp.hessianStructure();
    std::vector<double> val(t.size());
    ASSERT_TRUE(nlp.hessian(x.data(), sigma, lambda.data(), val.data())) << what;
    for (int e = 0; e < t.size(); ++e) {
      ASSERT_GE(t.row[e], t.col[e]) << what << ": Hessian entry above the diagonal";
      H(t.row[e], t.col[e]) += val[e];
      if (t.row[e] != t.col[e]) H(t.col[e], t.row[e]) += val[e];
    }
  }
  // grad of the Lagrangian, sigma f' + J^T lambda
  auto lagGrad = [&](const std::vector<double>& xx, std::vector<double>& out) {
    std::vector<double> g(nv);
    EXPECT_TRUE(nlp.gradient(xx.data(), g.data()));
    const auto& t = nlp.jacobianStructure();
    std::vector<double> val(t.size());
    EXPECT_TRUE(nlp.jacobian(xx.data(), val.data()));
    for (int i = 0; i < nv; ++i) out[i] = sigma * g[i];
    for (int e = 0; e < t.size(); ++e) out[t.col[e]] += val[e] * lambda[t.row[e]];
  };

  Dense Gfd(1, nv), Jfd(m, nv), Hfd(nv, nv);
  std::vector<double> lp(nv), lm(nv);
  for (int j = 0; j < nv; ++j) {
    if (xl[j] == xu[j]) continue;
    const double hj = step(x[j]), x0 = x[j];
    double fp, fm;
    x[j] = x0 + hj;
    ASSERT_TRUE(nlp.objective(x.data(), &fp)) << what;
    ASSERT_TRUE(nlp.constraints(x.data(), cp.data())) << what;
    lagGrad(x, lp);
    x[j] = x0 - hj;
    ASSERT_TRUE(nlp.objective(x.data(), &fm)) << what;
    ASSERT_TRUE(nlp.constraints(x.data(), cm.data())) << what;
    lagGrad(x, lm);
    x[j] = x0;
    Gfd(0, j) = (fp - fm) / (2 * hj);
    for (int r = 0; r < m; ++r) Jfd(r, j) = (cp[r] - cm[r]) / (2 * hj);
    for (int i = 0; i < nv; ++i) Hfd(i, j) = (lp[i] - lm[i]) / (2 * hj);
  }
  auto compare = [&](Dense& A, Dense& B, const char* name, bool skip_fixed_rows) {
    const double scale = std::max(B.maxAbs(), 1e-12);
    double worst = 0.0;
    int wi = -1, wj = -1;
    for (int i = 0; i < A.rows; ++i)
      for (int j = 0; j < A.cols; ++j) {
        if (xl[j] == xu[j]) continue;
        if (skip_fixed_rows && xl[i] == xu[i]) continue;
        const double d = std::abs(A(i, j) - B(i, j));
        if (d > worst) worst = d, wi = i, wj = j;
      }
    EXPECT_LE(worst, kFdTol * scale) << what << ": " << name << " differs at (" << wi << ", " << wj
                                     << "): analytic " << A(std::max(wi, 0), std::max(wj, 0))
                                     << ", finite differences " << B(std::max(wi, 0), std::max(wj, 0));
  };
  Dense G(1, nv);
  for (int j = 0; j < nv; ++j) G(0, j) = grad[j];
  compare(G, Gfd, "gradient", false);
  compare(J, Jfd, "constraint Jacobian", false);
  compare(H, Hfd, "Hessian of the Lagrangian", true);
}

// A deterministic perturbation of the initial point, inside the bounds.
std::vector<double> perturbedStart(Nlp& nlp, double rel) {
  const int nv = nlp.numVariables(), m = nlp.numConstraints();
  std::vector<double> x(nv), xl(nv), xu(nv), gl(m), gu(m);
  nlp.initialPoint(x.data());
  nlp.bounds(xl.data(), xu.data(), gl.data(), gu.data());
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> U(-rel, rel);
  for (int j = 0; j < nv; ++j) {
    if (xl[j] == xu[j]) continue;
    x[j] = std::clamp(x[j] * (1.0 + U(rng)) + 0.01 * U(rng), xl[j] + 1e-9 * (std::abs(xl[j]) + 1),
                      xu[j] - 1e-9 * (std::abs(xu[j]) + 1));
  }
  return x;
}

TEST(IpoptDerivatives, PathTranscriptionMatchesFiniteDifferences) {
  const PathProblem problem = loadProblem("two-link-line");
  for (PathGrid grid : {PathGrid::kUniform, PathGrid::kGraded}) {
    for (TorquePoints tp : {TorquePoints::kMidpoint, TorquePoints::kEnds, TorquePoints::kEndsMidpoint}) {
      for (double eps2 : {0.0, 0.01, 1.0}) {
        PathNlp nlp(problem, 12, tp, grid);
        nlp.setEps2(eps2);
        checkDerivatives(nlp, perturbedStart(nlp, 0.3),
                         std::string("ipopt, ") + (grid == PathGrid::kGraded ? "graded" : "uniform") + ", " +
                             (tp == TorquePoints::kEnds ? "ends" : tp == TorquePoints::kMidpoint ? "midpoint" : "ends-midpoint") +
                             ", eps2 = " + std::to_string(eps2));
      }
    }
  }
}

// The graded grid: exact ends, strictly increasing, symmetric about s_f / 2; near the ends the
// spacing goes as sqrt(d) (first interval O(1 / N^2)), in the middle as 1 / N.
TEST(IpoptGrid, GradedNodesClusterAtTheRestEnds) {
  const double sf = 2.5;
  for (int N : {2, 3, 7, 100, 101, 1000}) {
    const std::vector<double> u = ipopt_detail::pathGrid(sf, N, PathGrid::kUniform);
    const std::vector<double> g = ipopt_detail::pathGrid(sf, N, PathGrid::kGraded);
    ASSERT_EQ(u.size(), static_cast<size_t>(N) + 1);
    ASSERT_EQ(g.size(), static_cast<size_t>(N) + 1);
    EXPECT_EQ(g.front(), 0.0);
    EXPECT_EQ(g.back(), sf);
    for (int k = 0; k < N; ++k) {
      EXPECT_GT(g[k + 1], g[k]) << "N = " << N << ", k = " << k;
      EXPECT_NEAR(g[k] + g[N - k], sf, 1e-12 * sf) << "N = " << N << ", k = " << k;
      EXPECT_NEAR(u[k], sf * k / N, 1e-15 * sf);
    }
  }
  const std::vector<double> a = ipopt_detail::pathGrid(sf, 400, PathGrid::kGraded);
  const std::vector<double> b = ipopt_detail::pathGrid(sf, 800, PathGrid::kGraded);
  // First interval: d = (G(u)/(2 sqrt(l)))^2 to leading order, a quarter when N doubles.
  EXPECT_NEAR(b[1] / a[1], 0.25, 0.01);
  EXPECT_LT(a[1], 0.1 * sf / 400);
  // Middle interval: halves when N doubles; it is the widest one.
  EXPECT_NEAR((b[401] - b[400]) / (a[201] - a[200]), 0.5, 0.01);
  for (int k = 0; k < 400; ++k) EXPECT_LE(a[k + 1] - a[k], (a[201] - a[200]) * (1.0 + 1e-12));
  // Near the end, the spacing over sqrt(d) (d at the interval's middle) is the same for intervals
  // a factor 4 apart in d.
  const double r1 = (a[5] - a[4]) / std::sqrt(0.5 * (a[4] + a[5]));
  const double r2 = (a[9] - a[8]) / std::sqrt(0.5 * (a[8] + a[9]));
  EXPECT_NEAR(r1 / r2, 1.0, 0.05);
}

TEST(IpoptDerivatives, TimeTranscriptionMatchesFiniteDifferences) {
  const PathProblem problem = loadProblem("two-link-line");
  for (double eps2 : {0.0, 0.01, 1.0}) {
    TimeNlp nlp(problem, 6);
    nlp.setEps2(eps2);
    checkDerivatives(nlp, perturbedStart(nlp, 0.1), "ipopt-time, eps2 = " + std::to_string(eps2));
    // A refined mesh: segments of unequal length (fractions normalised to sum 1).
    TimeNlp refined(problem, std::vector<double>{1.0, 0.5, 0.5, 2.0, 0.25, 0.25, 1.5});
    refined.setEps2(eps2);
    EXPECT_EQ(refined.segments(), 7);
    EXPECT_NEAR(refined.pointTime(2 * 3 + 1), (1.0 + 0.5 + 0.5 + 1.0) / 6.0, 1e-15);
    checkDerivatives(refined, perturbedStart(refined, 0.1), "ipopt-time refined, eps2 = " + std::to_string(eps2));
  }
}

// The refinement reproduces the uniform transcription when nothing is split, and the cost of a
// refined mesh's Simpson rule is exact for a constant torque: T + eps2 T |tau|^2.
TEST(IpoptTimeMesh, UniformFractionsAreTheUniformMesh) {
  const PathProblem problem = loadProblem("two-link-line");
  TimeNlp a(problem, 5), b(problem, std::vector<double>(5, 3.0));
  a.setEps2(0.1);
  b.setEps2(0.1);
  const std::vector<double> x = perturbedStart(a, 0.1);
  double fa = 0.0, fb = 0.0;
  ASSERT_TRUE(a.objective(x.data(), &fa));
  ASSERT_TRUE(b.objective(x.data(), &fb));
  EXPECT_NEAR(fa, fb, 1e-14 * std::abs(fa));
  std::vector<double> ga(static_cast<size_t>(a.numConstraints())), gb(ga.size());
  ASSERT_TRUE(a.constraints(x.data(), ga.data()));
  ASSERT_TRUE(b.constraints(x.data(), gb.data()));
  for (size_t r = 0; r < ga.size(); ++r) EXPECT_NEAR(ga[r], gb[r], 1e-12 * (1.0 + std::abs(ga[r]))) << r;
}

TEST(IpoptDerivatives, IpoptsCheckerReportsNoErrors) {
  const PathProblem problem = loadProblem("two-link-line");
  for (const std::string name : {"ipopt", "ipopt-time"}) {
    for (const std::string torque : {"midpoint", "ends"}) {
      if (name == "ipopt-time" && torque == "ends") continue;
      OptionMap o = {{"N", "20"}, {"derivative_test", "second-order"}, {"max_iter", "0"}};
      if (name == "ipopt") o["torque_at"] = torque;
      const Solution s = make(name, o)->solve(problem, 0.01);
      ASSERT_TRUE(s.details.numbers.count("derivative_checker_errors")) << name;
      EXPECT_EQ(s.details.numbers.at("derivative_checker_errors"), 0.0)
          << name << " " << torque << ":\n" << s.details.text.at("derivative_checker");
    }
  }
}

// The checker's count is read from Ipopt's output: a wrong gradient must be counted.
class WrongGradient final : public Nlp {
 public:
  explicit WrongGradient(Nlp& inner) : in_(inner) {}
  int numVariables() const override { return in_.numVariables(); }
  int numConstraints() const override { return in_.numConstraints(); }
  void bounds(double* a, double* b, double* c, double* d) const override { in_.bounds(a, b, c, d); }
  void initialPoint(double* x) const override { in_.initialPoint(x); }
  bool objective(const double* x, double* f) override { return in_.objective(x, f); }
  bool gradient(const double* x, double* g) override {
    const bool ok = in_.gradient(x, g);
    g[3] *= 1.5;
    return ok;
  }
  bool constraints(const double* x, double* g) override { return in_.constraints(x, g); }
  const ipopt_detail::Triplets& jacobianStructure() const override { return in_.jacobianStructure(); }
  bool jacobian(const double* x, double* v) override { return in_.jacobian(x, v); }
  const ipopt_detail::Triplets& hessianStructure() const override { return in_.hessianStructure(); }
  bool hessian(const double* x, double s, const double* l, double* v) override {
    return in_.hessian(x, s, l, v);
  }

 private:
  Nlp& in_;
};

TEST(IpoptDerivatives, CheckerCountsAWrongGradient) {
  const PathProblem problem = loadProblem("two-link-line");
  PathNlp nlp(problem, 20);
  nlp.setEps2(0.01);
  WrongGradient wrong(nlp);
  ipopt_detail::IpoptSettings st;
  st.derivative_test = "first-order";
  st.max_iter = 0;
  const auto run = ipopt_detail::runIpopt(wrong, st, {});
  EXPECT_GE(run.derivative_errors, 1) << run.checker_output;
}

// ---------------------------------------------------------------------------------------------
// Point mass against the closed forms (tests/testing/closed_forms.h), both regimes (the switch between
// saturated and unsaturated is at eps2 = 1/F^2 = 0.01).

// Default grids; measured relative errors of the evaluated cost and time: ipopt (N = 1000, graded)
// <= 2.7e-7 (uniform grid: 5.3e-6 in T and 4.0e-6 in J), ipopt-time (N = 200) <= 2.1e-6. The
// bound below is that of the uniform grid's order (1.5) with a factor 3 of margin.
constexpr double kPointMassTol = 2e-5;

class PointMass : public ::testing::TestWithParam<std::string> {};

TEST_P(PointMass, MatchesClosedForms) {
  const PathProblem problem = loadProblem("point-mass");
  const std::vector<double> eps2 = {0.0, 1e-4, 1e-3, 1e-2, 0.1, 1.0};
  const auto sols = make(GetParam())->solveSweep(problem, eps2);
  ASSERT_EQ(sols.size(), eps2.size());
  for (size_t i = 0; i < eps2.size(); ++i) {
    const auto cf = closed_form::pointMassTimeEnergy(2.0, 1.5, 10.0, eps2[i]);
    const Solution& s = sols[i];
    ASSERT_EQ(s.status, Status::kSolved) << GetParam() << " eps2 = " << eps2[i] << ": " << s.message;
    const Metrics m = evaluate(problem, s, eps2[i]);
    ASSERT_TRUE(m.valid) << m.error;
    EXPECT_NEAR(m.motion_time / cf.motion_time, 1.0, kPointMassTol) << GetParam() << " eps2 = " << eps2[i];
    EXPECT_NEAR(m.cost / cf.cost, 1.0, kPointMassTol) << GetParam() << " eps2 = " << eps2[i];
    EXPECT_NEAR(s.cost / cf.cost, 1.0, kPointMassTol) << GetParam() << " claimed, eps2 = " << eps2[i];
    EXPECT_NEAR(s.motion_time / cf.motion_time, 1.0, kPointMassTol) << GetParam() << " claimed";
    // ipopt: tau = m s'' is constant per interval (m constant, c = 0), so the midpoint row is
    // exact. ipopt-time bounds tau only at collocation points; the measured excess of the
    // (b-linear) profile is <= 8.8e-4 for eps2 > 0 and 8.3e-2 at eps2 = 0, where s'' jumps
    // between two collocation points at the switch.
    const double vtol = GetParam() == "ipopt" ? 1e-6 : eps2[i] > 0.0 ? 2e-3 : 0.15;
    EXPECT_LE(m.max_torque_violation, vtol) << GetParam() << " eps2 = " << eps2[i];
  }
}

INSTANTIATE_TEST_SUITE_P(Ipopt, PointMass, ::testing::Values("ipopt", "ipopt-time"),
                         [](const auto& p) { return p.param == "ipopt" ? "path" : "time"; });

// ---------------------------------------------------------------------------------------------
// two-link-line, eps2 = 0: motion time against bangbang (CVODE, ~1e-10 accurate).
// With the torque bounds held along every interval (s'' constant per interval, the evaluator's
// reading) a feasible answer is slower than the optimum, by O(h) on saturated arcs. Measured:
// ipopt N = 1000 (rows at ends and midpoint, graded grid) 3.7e-4 above (uniform grid: 4.8e-4),
// ipopt-time N = 200 (tightened rows)
// 1.1e-3 above. (Before the final check the two were 6.5e-6 below and 3e-6 above, infeasible by
// 3.2e-3 and 7.8e-3.) Feasible answers cannot be faster than the optimum: checked from above.
constexpr double kTimeOptimalTol = 2e-3;
constexpr double kFasterThanOptimumTol = 1e-6;

TEST(IpoptTwoLink, TimeOptimalMotionTimeAgreesWithBangBang) {
  const PathProblem problem = loadProblem("two-link-line");
  double reference = 0.0;
  std::string source;
  try {
    const Solution bb = make("bangbang")->solve(problem, 0.0);
    ASSERT_EQ(bb.status, Status::kSolved) << bb.message;
    reference = evaluate(problem, bb, 0.0).motion_time;
    source = "bangbang";
  } catch (const InputError&) {
    // bangbang not built: a fine Hermite-Simpson solve (4th order in smooth parts) instead.
    reference = make("ipopt-time", {{"N", "400"}})->solve(problem, 0.0).motion_time;
    source = "ipopt-time N=400";
  }
  for (const std::string name : {"ipopt", "ipopt-time"}) {
    const Solution s = make(name)->solve(problem, 0.0);
    ASSERT_EQ(s.status, Status::kSolved) << s.message;
    const Metrics m = evaluate(problem, s, 0.0);
    EXPECT_NEAR(m.motion_time / reference, 1.0, kTimeOptimalTol) << name << " vs " << source;
    EXPECT_NEAR(s.motion_time / reference, 1.0, kTimeOptimalTol) << name << " (claimed) vs " << source;
    EXPECT_GE(m.motion_time / reference, 1.0 - kFasterThanOptimumTol) << name << " vs " << source;
    EXPECT_LE(m.max_torque_violation, ipopt_detail::kFeasibilityTol) << name;
  }
}

// Velocity limits hold between the grid nodes, not only at them: on two-link-velocity the s-domain
// transcription once returned numerical_failure (the profile 4.4e-6 over the cap between nodes,
// where b is linear and the cap (v / q')^2 is not). Its motion time must stay within the grid's
// own error of toppra's (exact on the velocity-capped MVC up to its grid), not be bought by a
// first-order-conservative cap: measured 6.5e-5 above at N = 1000 (a cap held at each interval's
// minimum gave 1.06e-3).
TEST(IpoptVelocity, LimitsHoldBetweenTheNodes) {
  const PathProblem problem = loadProblem("two-link-velocity");
  for (double eps2 : {0.0, 1e-3}) {
    const Solution s = make("ipopt")->solve(problem, eps2);
    ASSERT_EQ(s.status, Status::kSolved) << s.message;
    const Metrics m = evaluate(problem, s, eps2);
    EXPECT_LE(m.max_velocity_violation, ipopt_detail::kFeasibilityTol) << eps2;
    EXPECT_LE(m.max_torque_violation, ipopt_detail::kFeasibilityTol) << eps2;
    if (eps2 == 0.0) {
      try {
        const Solution t = make("toppra")->solve(problem, 0.0);
        ASSERT_EQ(t.status, Status::kSolved) << t.message;
        EXPECT_NEAR(m.motion_time / evaluate(problem, t, 0.0).motion_time, 1.0, 3e-4);
      } catch (const InputError&) {
        // toppra not built: the feasibility checks above stand alone.
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Convergence: both variants approach the same optimum; the error shrinks at the claimed order.
//   ipopt:      order 2 on its default graded grid (b has an s^{3/2} term at rest, which the
//               grid's sqrt(s) spacing there absorbs; uniform: 1.5); measured 2.00 on the
//               evaluated cost over N = 125 -> 1000 (uniform: 1.36-1.6).
//   ipopt-time: order 4 (Hermite-Simpson) where the optimum is smooth (eps2 >= 1e-3 here: no
//               torque bound active), measured 4.0-4.4; with active bounds the kinks of s'' limit
//               it, measured >= 1.3 over N = 12 -> 100 (irregular, errors change sign).
// The reference is ipopt-time with N = 400 (its own change from N = 400 to 800 is <= 3e-7).
// Only eps2 >= 1e-3, where no torque bound is active: there the final check changes nothing and
// the transcriptions' own orders show. With active bounds the feasible answers are first order
// (tightened rows, TimeOptimalMotionTimeAgreesWithBangBang; random problems below).
constexpr double kPathOrderMin = 1.8;
constexpr double kTimeSmoothOrderMin = 3.5;
constexpr double kTimeKinkedOrderMin = 1.0;
// Finest pair (ipopt N = 1000, ipopt-time N = 100): measured 5.9e-7 apart (uniform grid: 8.3e-6).
constexpr double kAgreementTol = 3e-6;

TEST(IpoptTwoLink, VariantsConvergeToEachOtherAtTheClaimedOrders) {
  TEBENCH_RELEASE_PASS_ONLY();
  const PathProblem problem = loadProblem("two-link-line");
  const std::vector<double> eps2 = {1e-3, 1e-2, 1e-1};
  const auto ref = make("ipopt-time", {{"N", "400"}, {"tol", "1e-10"}})->solveSweep(problem, eps2);
  const std::vector<int> path_n = {125, 250, 500, 1000}, time_n = {12, 25, 50, 100};
  std::vector<std::vector<Solution>> path, time;
  for (int n : path_n) path.push_back(make("ipopt", {{"N", std::to_string(n)}})->solveSweep(problem, eps2));
  for (int n : time_n) time.push_back(make("ipopt-time", {{"N", std::to_string(n)}})->solveSweep(problem, eps2));
  const double doublings = std::log2(static_cast<double>(path_n.back()) / path_n.front());
  for (size_t i = 0; i < eps2.size(); ++i) {
    ASSERT_EQ(ref[i].status, Status::kSolved) << ref[i].message;
    const double J = ref[i].cost;
    std::vector<double> pe, te, gap;
    for (size_t k = 0; k < path_n.size(); ++k) {
      ASSERT_EQ(path[k][i].status, Status::kSolved) << path[k][i].message;
      ASSERT_EQ(time[k][i].status, Status::kSolved) << time[k][i].message;
      pe.push_back(std::abs(evaluate(problem, path[k][i], eps2[i]).cost / J - 1.0));
      te.push_back(std::abs(time[k][i].cost / J - 1.0));
      gap.push_back(std::abs(path[k][i].cost / time[k][i].cost - 1.0));
    }
    const double p_path = std::log2(pe.front() / pe.back()) / doublings;
    const double p_time = std::log2(te.front() / te.back()) / doublings;
    std::printf("eps2 = %-8g ipopt errors %.2e %.2e %.2e %.2e (order %.2f)  ipopt-time errors %.2e %.2e "
                "%.2e %.2e (order %.2f)  gap %.2e -> %.2e\n",
                eps2[i], pe[0], pe[1], pe[2], pe[3], p_path, te[0], te[1], te[2], te[3], p_time,
                gap.front(), gap.back());
    EXPECT_GE(p_path, kPathOrderMin) << "eps2 = " << eps2[i];
    for (size_t k = 1; k < pe.size(); ++k) EXPECT_LT(pe[k], pe[k - 1]) << "eps2 = " << eps2[i] << ", step " << k;
    EXPECT_GE(p_time, eps2[i] >= 1e-3 ? kTimeSmoothOrderMin : kTimeKinkedOrderMin) << "eps2 = " << eps2[i];
    EXPECT_LT(gap.back(), gap.front()) << "eps2 = " << eps2[i];
    EXPECT_LE(gap.back(), kAgreementTol) << "eps2 = " << eps2[i];
  }
}

// ---------------------------------------------------------------------------------------------
// The graded grid (option grid, default graded) against the uniform one, both against the stored
// references (problems/catalogue/<name>.reference.json, error bars <= 5e-8), evaluated cost. Where
// the rest ends are unsaturated (two-link-line at eps2 >= 1e-3, point-mass at eps2 = 0.1) b has a
// d^{3/2} term at the ends: uniform converges at order 1.5, graded at 2 (docs/method-ipopt.md,
// "The graded grid"). Measured over N = 125, 250, 500 (graded; uniform):
//   two-link-line eps2 = 1e-3 and 0.1: errors 2.15e-5 5.38e-6 1.35e-6 (order 2.00);
//                                      1.25e-4 4.07e-5 1.35e-5 (1.61);
//   point-mass eps2 = 0.1:             1.72e-5 4.29e-6 1.07e-6 (2.00); 9.54e-5 3.29e-5 1.14e-5 (1.53);
// the order from the three costs alone (no reference), log2((J_125 - J_250) / (J_250 - J_500)):
// 2.00 graded. At eps2 = 0 (saturated: first order, the tightened rows) graded is also ahead on
// two-link-line: 2.99e-3 1.49e-3 7.43e-4 (1.00) against 3.86e-3 1.94e-3 9.66e-4 (1.00).
constexpr double kGradedOrderMin = 1.8;
constexpr double kUniformOrderMin = 1.2;

TEST(IpoptGrid, GradedGridIsSecondOrderAndUniformStillWorks) {
  TEBENCH_RELEASE_PASS_ONLY();
  struct Case {
    std::string problem;
    double eps2;
    bool smooth_rest;  // unsaturated rest ends: the orders above; else first order
  };
  const std::vector<Case> cases = {
      {"two-link-line", 1e-3, true}, {"two-link-line", 1e-1, true}, {"point-mass", 0.1, true}, {"two-link-line", 0.0, false}};
  const std::vector<int> Ns = {125, 250, 500};
  for (const Case& c : cases) {
    const PathProblem problem = loadProblem(c.problem);
    const ReferenceSet refs = loadReferences(referenceFileFor(problemFileOf(c.problem)));
    const ReferenceValue* r = refs.find(c.eps2);
    ASSERT_NE(r, nullptr) << c.problem << " eps2 = " << c.eps2;
    const double J_ref = c.eps2 == 0.0 ? r->motion_time : r->cost;
    std::vector<double> err[2], J[2];
    for (int g = 0; g < 2; ++g) {
      for (int n : Ns) {
        const Solution s = make("ipopt", {{"N", std::to_string(n)}, {"grid", g ? "graded" : "uniform"}})->solve(problem, c.eps2);
        ASSERT_EQ(s.status, Status::kSolved) << c.problem << " " << s.message;
        EXPECT_EQ(s.details.text.at("grid"), g ? "graded" : "uniform");
        const Metrics m = evaluate(problem, s, c.eps2);
        ASSERT_TRUE(m.valid) << m.error;
        EXPECT_LE(m.max_torque_violation, ipopt_detail::kFeasibilityTol);
        J[g].push_back(c.eps2 == 0.0 ? m.motion_time : m.cost);
        err[g].push_back(J[g].back() / J_ref - 1.0);
        // A feasible profile, exactly evaluated, is never better than the optimum.
        EXPECT_GT(err[g].back(), -1e-7) << c.problem << " eps2 = " << c.eps2 << " N = " << n;
      }
    }
    const double doublings = std::log2(static_cast<double>(Ns.back()) / Ns.front());
    const double p_graded = std::log2(err[1].front() / err[1].back()) / doublings;
    const double p_uniform = std::log2(err[0].front() / err[0].back()) / doublings;
    const double p_three = std::log2((J[1][0] - J[1][1]) / (J[1][1] - J[1][2]));
    std::printf("%s eps2 = %g: graded errors %.2e %.2e %.2e (order %.2f, from the costs alone %.2f); uniform %.2e "
                "%.2e %.2e (order %.2f)\n",
                c.problem.c_str(), c.eps2, err[1][0], err[1][1], err[1][2], p_graded, p_three, err[0][0], err[0][1],
                err[0][2], p_uniform);
    for (size_t k = 0; k < Ns.size(); ++k)
      EXPECT_LT(err[1][k], err[0][k]) << c.problem << " eps2 = " << c.eps2 << ": graded behind uniform at N = " << Ns[k];
    if (c.smooth_rest) {
      EXPECT_GE(p_graded, kGradedOrderMin) << c.problem << " eps2 = " << c.eps2;
      EXPECT_GE(p_three, kGradedOrderMin) << c.problem << " eps2 = " << c.eps2;
      EXPECT_GE(p_uniform, kUniformOrderMin) << c.problem << " eps2 = " << c.eps2;
    } else {
      EXPECT_GE(p_graded, 0.9) << c.problem << " eps2 = " << c.eps2;
      EXPECT_GE(p_uniform, 0.9) << c.problem << " eps2 = " << c.eps2;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// The trade-off along the default sweep: T non-decreasing, energy non-increasing in eps2 (exact
// for exact optima of one discrete problem: J_e(x_e) <= J_e(x_f) and J_f(x_f) <= J_f(x_e)).
// Tolerances: the discrete numbers up to Ipopt's tol (1e-8, relative to J ~ 1); the
// evaluator's energy differs from the transcription's quadrature by <~1e-4 relative.
constexpr double kSweepTimeTol = 1e-7;
constexpr double kSweepEnergyTol = 1e-6;

class Sweep : public ::testing::TestWithParam<std::string> {};

TEST_P(Sweep, TimeRisesAndEnergyFallsWithEps2) {
  TEBENCH_RELEASE_PASS_ONLY();
  const PathProblem problem = loadProblem("two-link-line");
  const std::vector<double>& eps2 = problem.defaultEps2();
  ASSERT_GE(eps2.size(), 5u);
  const auto sols = make(GetParam())->solveSweep(problem, eps2);
  double prevT = 0.0, prevE = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < eps2.size(); ++i) {
    const Solution& s = sols[i];
    ASSERT_TRUE(hasProfile(s.status)) << s.message;
    EXPECT_TRUE(std::isfinite(s.solve_time_s));
    const Metrics m = evaluate(problem, s, eps2[i]);
    ASSERT_TRUE(m.valid) << m.error;
    EXPECT_GE(s.motion_time, prevT * (1.0 - kSweepTimeTol)) << GetParam() << " eps2 = " << eps2[i];
    EXPECT_NEAR(m.motion_time / s.motion_time, 1.0, GetParam() == "ipopt" ? 1e-12 : 1e-4);
    prevT = s.motion_time;
    if (eps2[i] > 0.0) {
      const double E = (s.cost - s.motion_time) / eps2[i];  // the transcription's own energy
      EXPECT_LE(E, prevE * (1.0 + kSweepEnergyTol) + 1e-8 / eps2[i]) << GetParam() << " eps2 = " << eps2[i];
      prevE = E;
    } else {
      prevE = m.energy * (1.0 + 1e-3);  // at eps2 = 0 the transcription does not price energy
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Ipopt, Sweep, ::testing::Values("ipopt", "ipopt-time"),
                         [](const auto& p) { return p.param == "ipopt" ? "path" : "time"; });

TEST(IpoptSweep, WarmStartSavesIterationsAndChangesNothing) {
  const PathProblem problem = loadProblem("two-link-line");
  const std::vector<double>& eps2 = problem.defaultEps2();
  const auto warm = make("ipopt", {{"N", "500"}})->solveSweep(problem, eps2);
  const auto cold = make("ipopt", {{"N", "500"}, {"warm_start", "false"}})->solveSweep(problem, eps2);
  int iw = 0, ic = 0;
  for (size_t i = 0; i < eps2.size(); ++i) {
    ASSERT_EQ(warm[i].status, Status::kSolved);
    ASSERT_EQ(cold[i].status, Status::kSolved);
    iw += warm[i].iterations;
    ic += cold[i].iterations;
    // One convex problem, one optimum, up to Ipopt's termination: tol = 1e-8 bounds the scaled
    // KKT error, and the objective gap is about (number of torque rows) x (final barrier
    // parameter); measured 9.6e-7 at eps2 = 1e-6.
    EXPECT_NEAR(warm[i].cost / cold[i].cost, 1.0, 3e-6) << "eps2 = " << eps2[i];
    EXPECT_EQ(warm[i].details.numbers.at("warm_started"), i == 0 ? 0.0 : 1.0);
  }
  std::printf("sweep iterations: warm %d, cold %d\n", iw, ic);
  EXPECT_LT(iw, ic);
}

// ---------------------------------------------------------------------------------------------
// Row screening and the coarse start (docs/method-ipopt.md, "Speed at accuracy"). Screening is
// exact by convexity (a subset's optimum that satisfies every other row is the optimum of all
// rows), so with and without it the answers agree up to Ipopt's termination (tol = 1e-10: the
// objective within ~rows x tol / 10). The cases: no bound active (two-link-line, eps2 = 1e-3: no
// row left), bounds active on arcs (eps2 = 1e-5), gravity (two-link-vertical, eps2 = 1e-3).
// Measured agreement: <= 1.1e-12 relative in cost.
constexpr double kScreeningCostTol = 1e-8;

TEST(IpoptScreening, SameOptimumWithFewerRows) {
  struct Case {
    std::string problem;
    double eps2;
  };
  for (const Case& c : std::vector<Case>{{"two-link-line", 1e-3}, {"two-link-line", 1e-5}, {"two-link-vertical", 1e-3}}) {
    const PathProblem problem = loadProblem(c.problem);
    const Solution full =
        make("ipopt", {{"N", "200"}, {"row_screening", "false"}, {"coarse_start", "false"}})->solve(problem, c.eps2);
    const Solution screened = make("ipopt", {{"N", "200"}, {"coarse_start", "false"}})->solve(problem, c.eps2);
    ASSERT_EQ(full.status, Status::kSolved) << full.message;
    ASSERT_EQ(screened.status, Status::kSolved) << screened.message;
    EXPECT_EQ(full.details.nlp.constraints, 200 * 2 * 3);
    EXPECT_LT(screened.details.nlp.constraints, full.details.nlp.constraints) << c.problem << " eps2 = " << c.eps2;
    EXPECT_NEAR(screened.cost / full.cost, 1.0, kScreeningCostTol) << c.problem << " eps2 = " << c.eps2;
    const Metrics m = evaluate(problem, screened, c.eps2);
    ASSERT_TRUE(m.valid) << m.error;
    EXPECT_LE(m.max_torque_violation, ipopt_detail::kFeasibilityTol);
    std::printf("%s eps2 = %g: rows %d of %d, cost ratio - 1 = %.2e, iterations %d (all rows: %d)\n",
                c.problem.c_str(), c.eps2, screened.details.nlp.constraints, full.details.nlp.constraints,
                screened.cost / full.cost - 1.0, screened.iterations, full.iterations);
  }
  // No bound is active on two-link-line at eps2 = 1e-3: Ipopt needs no torque row at all.
  const Solution s = make("ipopt", {{"N", "200"}})->solve(loadProblem("two-link-line"), 1e-3);
  EXPECT_EQ(s.details.nlp.constraints, 0);
  // At eps2 = 0 time alone is unbounded without rows: all of them, as before.
  const Solution t = make("ipopt", {{"N", "200"}})->solve(loadProblem("two-link-line"), 0.0);
  EXPECT_EQ(t.details.nlp.constraints, 200 * 2 * 3);
}

// Issue 17's ipopt goal at its accuracy: two-link-line, eps2 = 1e-3, N = 600 on the graded grid,
// cost within 1e-6 of the stored reference (measured 9.35e-7), with the coarse start cutting
// the fine solve's iterations (measured 5 after 6 on the coarse grid, against 17 cold) and not
// changing the answer (measured 1e-12 apart). Iteration counts, not time: deterministic.
TEST(IpoptCoarseStart, GoalAccuracyInAThirdOfTheFineIterations) {
  const PathProblem problem = loadProblem("two-link-line");
  const ReferenceSet refs = loadReferences(referenceFileFor(problemFileOf("two-link-line")));
  const ReferenceValue* r = refs.find(1e-3);
  ASSERT_NE(r, nullptr);
  const Solution warm = make("ipopt", {{"N", "600"}})->solve(problem, 1e-3);
  const Solution cold = make("ipopt", {{"N", "600"}, {"coarse_start", "false"}})->solve(problem, 1e-3);
  ASSERT_EQ(warm.status, Status::kSolved) << warm.message;
  ASSERT_EQ(cold.status, Status::kSolved) << cold.message;
  ASSERT_TRUE(warm.details.numbers.count("start_iterations"));
  EXPECT_FALSE(cold.details.numbers.count("start_iterations"));
  const int start = static_cast<int>(warm.details.numbers.at("start_iterations"));
  const int fine = warm.iterations - start;
  EXPECT_GT(start, 0);
  EXPECT_LE(3 * fine, cold.iterations) << "fine " << fine << " after " << start << ", cold " << cold.iterations;
  EXPECT_NEAR(warm.cost / cold.cost, 1.0, kScreeningCostTol);
  const Metrics m = evaluate(problem, warm, 1e-3);
  ASSERT_TRUE(m.valid) << m.error;
  EXPECT_LE(m.max_torque_violation, ipopt_detail::kFeasibilityTol);
  EXPECT_LT(std::abs(m.cost / r->cost - 1.0), 1e-6);
  std::printf("N = 600: error %.3e, iterations %d + %d (cold %d)\n", m.cost / r->cost - 1.0, start, fine,
              cold.iterations);
}

// ---------------------------------------------------------------------------------------------
// Details, statuses, options, lock.

TEST(IpoptDetails, SizesIterationsAndMultipliers) {
  const PathProblem problem = loadProblem("two-link-line");
  const Solution s = make("ipopt", {{"N", "200"}})->solve(problem, 0.0);
  ASSERT_EQ(s.status, Status::kSolved) << s.message;
  const auto& d = s.details;
  EXPECT_EQ(d.text.at("ipopt_status"), "Solve_Succeeded");
  EXPECT_EQ(d.nlp.variables, 199);
  EXPECT_EQ(d.nlp.constraints, 200 * 2 * 3);  // ends and midpoint, 2 joints
  EXPECT_GT(d.numbers.at("nlp_jacobian_nonzeros"), 0);
  EXPECT_EQ(d.numbers.at("ipopt_iterations"), s.iterations);
  EXPECT_GT(s.iterations, 0);
  const MultiplierSeries* mu1 = d.multiplier("mu1_upper");
  const MultiplierSeries* mu2 = d.multiplier("mu2_lower");
  ASSERT_TRUE(mu1 && mu2);
  EXPECT_EQ(mu1->axis, MultiplierSeries::Axis::kPath);
  EXPECT_EQ(mu1->side, MultiplierSeries::Side::kUpper);
  EXPECT_EQ(mu2->side, MultiplierSeries::Side::kLower);
  EXPECT_EQ(mu1->joint, -1);
  ASSERT_EQ(mu1->value.size(), 200u);
  ASSERT_EQ(mu1->x.size(), 200u);
  ASSERT_EQ(mu2->value.size(), 200u);
  // Time-optimal: a bound is active everywhere, and mu >= 0 by construction.
  double mu_max = 0.0;
  for (size_t k = 0; k < 200; ++k) {
    EXPECT_GE(mu1->value[k], 0.0);
    EXPECT_GE(mu2->value[k], 0.0);
    mu_max = std::max(mu_max, mu1->value[k] + mu2->value[k]);
  }
  EXPECT_GT(mu_max, 0.0);
  const Solution t = make("ipopt-time", {{"N", "20"}})->solve(problem, 0.01);
  ASSERT_EQ(t.status, Status::kSolved) << t.message;
  EXPECT_EQ(t.details.nlp.variables, 3 * 41 + 1);
  EXPECT_EQ(t.details.nlp.constraints, 4 * 20 + 41 * 2);
  ASSERT_NE(t.details.multiplier("mu1_upper"), nullptr);
  EXPECT_EQ(t.details.multiplier("mu1_upper")->value.size(), 41u);
}

TEST(IpoptStatus, LimitsMapToStatuses) {
  const PathProblem problem = loadProblem("two-link-line");
  for (const std::string name : {"ipopt", "ipopt-time"}) {
    const Solution s = make(name, {{"max_iter", "2"}})->solve(problem, 1e-3);
    EXPECT_EQ(s.status, Status::kIterationLimit) << name << ": " << s.message;
    EXPECT_EQ(s.details.text.at("ipopt_status"), "Maximum_Iterations_Exceeded");
    EXPECT_NE(s.message.find("Maximum_Iterations_Exceeded"), std::string::npos);
    EXPECT_TRUE(s.s.empty());
  }
  const Solution t = make("ipopt", {{"N", "20000"}, {"time_limit_s", "0.001"}})->solve(problem, 1e-3);
  EXPECT_EQ(t.status, Status::kTimeLimit) << t.message;
  EXPECT_EQ(t.details.text.at("ipopt_status"), "Maximum_CpuTime_Exceeded");
}

TEST(IpoptOptions, RejectsBadOptionsAndEps2) {
  for (const std::string name : {"ipopt", "ipopt-time"}) {
    for (const std::string ls : {"ma97", "ma27", "pardiso"}) {
      try {
        make(name, {{"linear_solver", ls}});
        ADD_FAILURE() << name << " accepted linear_solver=" << ls;
      } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("mumps"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find(ls), std::string::npos) << e.what();
      }
    }
    EXPECT_NO_THROW(make(name, {{"linear_solver", "mumps"}}));
    EXPECT_THROW(make(name, {{"N", "1"}}), InputError);
    EXPECT_THROW(make(name, {{"tol", "-1"}}), InputError);
    EXPECT_THROW(make(name, {{"max_iter", "x"}}), InputError);
    EXPECT_THROW(make(name, {{"print_level", "13"}}), InputError);
    EXPECT_THROW(make(name, {{"derivative_test", "third-order"}}), InputError);
    EXPECT_THROW(make(name, {{"no_such_option", "1"}}), InputError);
    const PathProblem problem = loadProblem("point-mass");
    EXPECT_THROW(make(name)->solve(problem, -1e-3), InputError);
    EXPECT_THROW(make(name)->solve(problem, std::nan("")), InputError);
  }
  EXPECT_THROW(make("ipopt", {{"torque_at", "nodes"}}), InputError);
  EXPECT_THROW(make("ipopt-time", {{"torque_at", "ends"}}), InputError);  // not an ipopt-time option
}

TEST(IpoptLock, ConcurrentSolvesAreSerialisedAndSucceed) {
  const PathProblem problem = loadProblem("two-link-line");
  Solution a, b;
  std::thread ta([&] { a = make("ipopt", {{"N", "300"}})->solve(problem, 1e-3); });
  std::thread tb([&] { b = make("ipopt-time", {{"N", "40"}})->solve(problem, 1e-3); });
  ta.join();
  tb.join();
  EXPECT_EQ(a.status, Status::kSolved) << a.message;
  EXPECT_EQ(b.status, Status::kSolved) << b.message;
}

}  // namespace
}  // namespace tebench

namespace tebench {
namespace {

// ---------------------------------------------------------------------------------------------
// Issue 12: feasible or flagged, over seeded random problems of the kinds users bring.

// Largest relative torque excess along a profile, recomputed from the robot model itself
// (tau = M(q) q'' + C(q, q') q' + g(q) with q' = dq s', q'' = dq s'' + ddq s'^2), independently of
// PathProblem's reduction and of the methods' checks: b = s'^2 linear between the profile's
// samples (the evaluator's reading), 32 points per interval.
double independentViolation(const PathProblem& p, const Solution& sol) {
  const int n = p.dof();
  PathDerivatives d;
  d.q = d.dq = d.ddq = d.dddq = VectorXd::Zero(n);
  MatrixXd M(n, n);
  VectorXd h(n), g(n);
  double worst = 0.0;
  // b and s'' between the samples as the profile declares them (b linear for `ipopt`, the
  // smooth-arc cubic for `ipopt-time`); the torques from the robot model.
  const std::vector<ProfileInterval> reading = readProfile(sol);
  for (const ProfileInterval& q : reading) {
    for (int j = 0; j <= 32; ++j) {
      const double x = q.h * j / 32.0, s = q.sAt(x), b = q.b(x), a = 0.5 * q.db(x);
      p.path().evaluate(s, d);
      const VectorXd qd = d.dq * std::sqrt(std::max(b, 0.0)), qdd = d.dq * a + d.ddq * b;
      p.robot().inertia(d.q, M);
      p.robot().velocityProduct(d.q, qd, h);
      p.robot().gravity(d.q, g);
      const VectorXd tau = M * qdd + h + g;
      for (int i = 0; i < n; ++i) {
        const double hi = p.limits().tau_max[i], lo = p.limits().tau_min[i];
        if (tau[i] > hi) worst = std::max(worst, (tau[i] - hi) / std::abs(hi));
        if (tau[i] < lo) worst = std::max(worst, (lo - tau[i]) / std::abs(lo));
      }
    }
  }
  return worst;
}

std::string twoLinkRobot(double gravity) {
  return R"("robot": {"type": "planar2r", "link_lengths": [1.0, 1.0], "com_distances": [0.5, 0.5],
             "masses": [1.0, 1.0], "inertias": [0.08, 0.08], "gravity": )" +
         std::to_string(gravity) + "}";
}

// One random problem of family f (0: point mass on a reversing spline, 1: two-link joint
// spline, 2: two-link tip line), with gravity or without; nullptr when the draw is not a valid
// problem (a line leaving the workspace, say).
std::unique_ptr<PathProblem> randomProblem(int family, bool gravity, std::mt19937& rng) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  char buf[1024];
  if (family == 0) {
    const double w1 = 0.5 + U(rng), w2 = w1 * (0.2 + 0.6 * U(rng)), tau = 5.0 + 10.0 * U(rng);
    std::snprintf(buf, sizeof buf,
                  R"({"name": "rand-pm", "robot": {"type": "point_mass", "mass": %.6f, "gravity_force": %.6f},
                      "path": {"type": "joint_spline", "waypoints": [[0], [%.6f], [%.6f]]},
                      "limits": {"torque_max": [%.6f]}})",
                  1.0 + 2.0 * U(rng), gravity ? 0.3 * tau * U(rng) : 0.0, w1, w2, tau);
  } else if (family == 1) {
    std::string wps;
    double q1 = 2.0 * U(rng) - 1.0, q2 = 0.3 + 2.0 * U(rng);
    for (int k = 0; k < 4; ++k) {
      if (k) wps += ", ";
      wps += "[" + std::to_string(q1) + ", " + std::to_string(q2) + "]";
      q1 += 0.3 + 0.7 * U(rng);
      q2 = 0.3 + 2.0 * U(rng);
    }
    std::snprintf(buf, sizeof buf,
                  R"({"name": "rand-js", %s, "path": {"type": "joint_spline", "waypoints": [%s]},
                      "limits": {"torque_max": [%.6f, %.6f]}})",
                  twoLinkRobot(gravity ? 9.81 : 0.0).c_str(), wps.c_str(), 30.0 + 30.0 * U(rng),
                  12.0 + 15.0 * U(rng));
  } else {
    auto point = [&](double& x, double& y) {
      const double r = 0.6 + 1.2 * U(rng), th = 3.0 * U(rng) - 1.0;
      x = r * std::cos(th), y = r * std::sin(th);
    };
    double x0, y0, x1, y1;
    point(x0, y0);
    point(x1, y1);
    std::snprintf(buf, sizeof buf,
                  R"({"name": "rand-line", %s, "path": {"type": "planar2r_line", "start": [%.6f, %.6f],
                      "end": [%.6f, %.6f], "elbow": "up"}, "limits": {"torque_max": [%.6f, %.6f]}})",
                  twoLinkRobot(gravity ? 9.81 : 0.0).c_str(), x0, y0, x1, y1, 30.0 + 30.0 * U(rng),
                  12.0 + 15.0 * U(rng));
  }
  try {
    return std::make_unique<PathProblem>(parseProblem(buf, "random"));
  } catch (const std::exception&) {
    return nullptr;
  }
}

// Every `solved` answer of `ipopt` (default options) is feasible to 1e-6 as measured from the
// robot model, and its cost agrees with a finer solve (ipopt, N = 2000) within 2e-3: the
// feasible answers are first order in cost on saturated arcs (docs/method-ipopt.md: 3.7e-4 at
// N = 1000 on two-link-line), so N = 1000 and N = 2000 differ by about half that.
TEST(IpoptRandom, SolvedAnswersAreFeasibleAndAccurate) {
  TEBENCH_RELEASE_PASS_ONLY();
  const unsigned seed0 = 12000;
  const std::vector<double> eps2 = {0.0, 1e-3};
  int solved = 0, cases = 0;
  for (int family = 0; family < 3; ++family)
    for (int gravity = 0; gravity < 2; ++gravity)
      for (unsigned c = 0; c < 2; ++c) {
        const unsigned seed = seed0 + 100 * family + 10 * gravity + c;
        std::mt19937 rng(seed);
        auto p = randomProblem(family, gravity != 0, rng);
        for (int retry = 0; !p && retry < 20; ++retry) p = randomProblem(family, gravity != 0, rng);
        ASSERT_TRUE(p) << "seed " << seed << ": no valid problem drawn";
        const auto sols = make("ipopt")->solveSweep(*p, eps2);
        const auto ref = make("ipopt", {{"N", "2000"}})->solveSweep(*p, eps2);
        for (size_t k = 0; k < eps2.size(); ++k) {
          ++cases;
          SCOPED_TRACE("seed " + std::to_string(seed) + ", family " + std::to_string(family) +
                       ", gravity " + std::to_string(gravity) + ", eps2 = " + std::to_string(eps2[k]));
          if (sols[k].status != Status::kSolved) {
            EXPECT_FALSE(sols[k].message.empty());
            EXPECT_TRUE(sols[k].s.empty()) << "a flagged answer carries no profile";
            continue;
          }
          ++solved;
          EXPECT_LE(independentViolation(*p, sols[k]), ipopt_detail::kFeasibilityTol)
              << sols[k].message << "; the method's own check at 32 points per interval: "
              << ipopt_detail::checkLimits(*p, sols[k].s, sols[k].sdot, 32).torque;
          EXPECT_LE(evaluate(*p, sols[k], eps2[k]).max_torque_violation, ipopt_detail::kFeasibilityTol);
          if (ref[k].status == Status::kSolved) {
            const double c0 = evaluate(*p, sols[k], eps2[k]).cost, c1 = evaluate(*p, ref[k], eps2[k]).cost;
            EXPECT_NEAR(c0, c1, 2e-3 * c1);
          }
        }
      }
  std::printf("ipopt: %d of %d random cases solved feasibly\n", solved, cases);
  EXPECT_GE(solved, cases / 2) << "most random cases should be solved";
}

// `ipopt-time` (N = 100 to keep the test short): every `solved` answer feasible to 1e-6 from the
// robot model and within 1e-3 of the `ipopt` cost at N = 4000 (both transcriptions converge to
// the same optimum; 1e-3 covers the first-order loss of the tightened rows).
TEST(IpoptRandom, TimeDomainSolvedAnswersAreFeasible) {
  TEBENCH_RELEASE_PASS_ONLY();
  const unsigned seed0 = 12500;
  int solved = 0, cases = 0;
  for (int family = 0; family < 3; ++family)
    for (int gravity = 0; gravity < 2; ++gravity) {
      const unsigned seed = seed0 + 10 * family + gravity;
      std::mt19937 rng(seed);
      auto p = randomProblem(family, gravity != 0, rng);
      for (int retry = 0; !p && retry < 20; ++retry) p = randomProblem(family, gravity != 0, rng);
      ASSERT_TRUE(p) << "seed " << seed << ": no valid problem drawn";
      const Solution sol = make("ipopt-time", {{"N", "100"}})->solve(*p, 1e-2);
      ++cases;
      SCOPED_TRACE("seed " + std::to_string(seed) + ", family " + std::to_string(family));
      if (!hasProfile(sol.status)) {
        EXPECT_TRUE(sol.s.empty()) << "a flagged answer carries no profile";
        continue;
      }
      ++solved;
      EXPECT_LE(independentViolation(*p, sol), ipopt_detail::kFeasibilityTol) << sol.message;
      const Solution ref = make("ipopt", {{"N", "4000"}})->solve(*p, 1e-2);
      if (ref.status == Status::kSolved) {
        EXPECT_NEAR(evaluate(*p, sol, 1e-2).cost, evaluate(*p, ref, 1e-2).cost, 1e-3 * ref.cost);
      }
    }
  std::printf("ipopt-time: %d of %d random cases solved feasibly\n", solved, cases);
}

// The final check is what makes the answers honest: with the midpoint rows alone the optimum of
// the transcription exceeds the bounds by O(h) at the interval ends (3.2e-3 on two-link-line at
// eps2 = 0); the tightening rounds bring it within the tolerance, or the answer is flagged.
TEST(IpoptFinalCheck, MidpointRowsAreTightenedUntilFeasible) {
  const PathProblem p = loadProblem("two-link-line");
  const Solution sol = make("ipopt", {{"torque_at", "midpoint"}})->solve(p, 0.0);
  ASSERT_TRUE(hasProfile(sol.status)) << sol.message;
  EXPECT_GE(sol.details.numbers.at("tightening_rounds"), 1.0);
  EXPECT_LE(evaluate(p, sol, 0.0).max_torque_violation, ipopt_detail::kFeasibilityTol);
  EXPECT_LE(independentViolation(p, sol), ipopt_detail::kFeasibilityTol);
}

}  // namespace
// At N = 30 (the random regression's setting) the segments that straddle the switches of s'' are
// refined and the profile is the smooth-arc reading of the collocation: feasible, and the time
// within 2e-3 of bangbang's (it was 1.2 % above the optimum before on random seed 0).
TEST(IpoptTimeMesh, CoarseMeshIsRefinedAtTheSwitches) {
  const PathProblem problem = loadProblem("two-link-line");
  const Solution sol = make("ipopt-time", {{"N", "30"}})->solve(problem, 0.0);
  ASSERT_TRUE(hasProfile(sol.status)) << sol.message;
  EXPECT_EQ(sol.profile_kind, Solution::ProfileKind::kSmoothArcs);
  EXPECT_GE(sol.details.numbers.at("refinement_rounds"), 1.0);
  EXPECT_GT(sol.details.numbers.at("grid_segments"), 30.0);
  const Metrics m = evaluate(problem, sol, 0.0);
  ASSERT_TRUE(m.valid) << m.error;
  EXPECT_LE(m.max_torque_violation, ipopt_detail::kFeasibilityTol);
  EXPECT_LE(independentViolation(problem, sol), ipopt_detail::kFeasibilityTol);
  const Solution bb = make("bangbang", {})->solve(problem, 0.0);
  ASSERT_EQ(bb.status, Status::kSolved) << bb.message;
  const double t_ref = evaluate(problem, bb, 0.0).motion_time;
  std::printf("two-link-line eps2 = 0, N = 30: T = %.8f against bangbang %.8f (%.2e), %g segments, %g refinements\n",
              m.motion_time, t_ref, (m.motion_time - t_ref) / t_ref, sol.details.numbers.at("grid_segments"),
              sol.details.numbers.at("refinement_rounds"));
  EXPECT_LE(m.motion_time, t_ref * (1.0 + 2e-3));
  EXPECT_GE(m.motion_time, t_ref * (1.0 - 1e-6));  // feasible: never below the optimum
}

// A joint spline through CSV waypoints: m', c', g' jump at the knots, and Ipopt cycled with the
// dual infeasibility stalled at 6.5e-3 (3000 iterations, 95 s, iteration_limit). The acceptable
// termination ends such a stall; the answer is feasible and near the stored reference.
TEST(IpoptTimeKnots, CsvSplineStallEndsAcceptable) {
  TEBENCH_RELEASE_PASS_ONLY();
  const PathProblem problem = loadProblem("planar3r-csv-spline");
  const Solution sol = make("ipopt-time", {})->solve(problem, 1e-3);
  ASSERT_TRUE(hasProfile(sol.status)) << sol.message;
  const Metrics m = evaluate(problem, sol, 1e-3);
  ASSERT_TRUE(m.valid) << m.error;
  EXPECT_LE(m.max_torque_violation, ipopt_detail::kFeasibilityTol);
  const double ref = 2.5856603035500374;  // problems/catalogue/planar3r-csv-spline.reference.json
  std::printf("planar3r-csv-spline eps2 = 1e-3: %s, J = %.8f (reference %.8f, %.2e), %d iterations\n",
              toString(sol.status), m.cost, ref, (m.cost - ref) / ref, sol.iterations);
  EXPECT_NEAR(m.cost, ref, 1e-5 * ref);
  EXPECT_LT(sol.iterations, 1000);
}

}  // namespace tebench
