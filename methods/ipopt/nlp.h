// Internal to methods/ipopt (and its tests): the two transcriptions as plain NLPs, free of Ipopt
// headers, and the driver that hands an NLP to Ipopt.
//
//   minimise f(x)  subject to  x_l <= x <= x_u,  g_l <= g(x) <= g_u
//
// Jacobian and Hessian are sparse triplets; the Hessian is the lower triangle of
// obj_factor * f'' + sum_r lambda_r g_r'' (Ipopt's convention; duplicate entries are summed).
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <string>
#include <vector>

#include "methods/common/limit_check.h"
#include "methods/common/solution.h"
#include "problems/path_problem.h"

namespace tebench::ipopt_detail {

using Eigen::MatrixXd;
using Eigen::VectorXd;

struct Triplets {
  std::vector<int> row, col;
  int size() const { return static_cast<int>(row.size()); }
};

class Nlp {
 public:
  virtual ~Nlp() = default;
  virtual int numVariables() const = 0;
  virtual int numConstraints() const = 0;
  virtual void bounds(double* x_l, double* x_u, double* g_l, double* g_u) const = 0;
  virtual void initialPoint(double* x) const = 0;
  // Each returns false when x is outside the domain (Ipopt then shortens the step).
  virtual bool objective(const double* x, double* f) = 0;
  virtual bool gradient(const double* x, double* grad) = 0;
  virtual bool constraints(const double* x, double* g) = 0;
  virtual const Triplets& jacobianStructure() const = 0;
  virtual bool jacobian(const double* x, double* values) = 0;
  virtual const Triplets& hessianStructure() const = 0;
  virtual bool hessian(const double* x, double obj_factor, const double* lambda, double* values) = 0;
  // True when every constraint is linear (Ipopt then evaluates the Jacobian once).
  virtual bool constraintsLinear() const { return false; }
};

// A conservative acceleration guess (half the smallest |s''| bound at rest along the path) used
// by both initial points; positive.
double safeAcceleration(const PathProblem& problem, int samples);

// The final check of both methods: a profile (s, s') read as the evaluator reads it (b = s'^2
// linear in s between samples, constant s'' per interval), torques and joint speeds taken at
// `sub` + 1 equally spaced points of every interval (ends included) from the robot model, by the
// shared check (methods/common/limit_check.h). Violations relative to each limit's magnitude, as
// the evaluator reports them.
using tebench::LimitCheck;
// With over_hi / over_lo: per interval k and joint i (index k n + i), the largest torque excess
// over tau_max_i, resp. under tau_min_i, in torque units (<= 0 where the bound holds).
LimitCheck checkLimits(const PathProblem& problem, const std::vector<double>& s,
                       const std::vector<double>& sdot, int sub, std::vector<double>* over_hi = nullptr,
                       std::vector<double>* over_lo = nullptr);
// The same for a solution's profile read as its profile_kind declares (`ipopt-time`: smooth arcs).
LimitCheck checkLimits(const PathProblem& problem, const Solution& sol, int sub, std::vector<double>* over_hi = nullptr,
                       std::vector<double>* over_lo = nullptr);
// How often the final check tightens the torque rows and re-solves before the answer is flagged,
// and by how much more than the measured excess each round tightens (a hedge against the shift
// of the optimum that the tightening itself causes).
constexpr int kMaxTightenings = 6;
constexpr double kTightenFactor = 1.2;
// Largest relative violation a `solved` answer may have (the evaluator's feasibility tolerance).
using tebench::kFeasibilityTol;
// Points per interval of the final check, at least: the checks aim at half the tolerance, leaving
// the other half for peaks between the check points (excess O((h / sub)^2) there). 8 missed a
// peak of 3.6e-6 on a random joint spline with gravity (seed 12110 in ipopt_test) that 32 found.
// Both checks also sample at least as densely as the shared default (CheckDensity::pieces over
// the path, twice the evaluator's): 32 per interval on ipopt-time's ~100 smooth-arc intervals
// missed a peak the evaluator read at 1.76e-6 (random regression seed 694, spatial3r-spline).
constexpr int kCheckSubdivisions = 32;
using tebench::kCheckTarget;

// ---------------------------------------------------------------------------------------------
// `ipopt`: nodes s_0 .. s_N (pathGrid), h_k = s_{k+1} - s_k. Variables b_1 .. b_{N-1} (b_0 = b_N = 0
// are constants); a_k = (b_{k+1} - b_k) / (2 h_k) is substituted, so b_{k+1} - b_k = 2 a_k h_k holds
// exactly. Interval k: dt_k = 2 h_k / (sqrt(b_k) + sqrt(b_{k+1})) (exact for constant a_k). The torque is
// taken at E points per interval, tau_{k,e} = m(s_e) a_k + c(s_e) b_e + g(s_e), b_e linear in b:
//   midpoint (E = 1): s_e = s_{k+1/2}, b_e = (b_k + b_{k+1})/2, weight 1;
//   ends (E = 2):     s_e = s_k, s_{k+1}, b_e = b_k, b_{k+1}, weights 1/2 (trapezoid);
//   ends and midpoint (E = 3): the three points above, weights 0, 1, 0 (the midpoint's cost).
// Cost sum_k dt_k (1 + eps2 sum_e w_e |tau_{k,e}|^2); rows tau_min <= tau_{k,e} <= tau_max
// (row (E k + e) n + i); velocity limits as bounds on b. Convex: dt_k is convex in b and
// |tau|^2 / (sqrt(b_k) + sqrt(b_{k+1})) is quadratic-over-concave.
enum class TorquePoints { kMidpoint, kEnds, kEndsMidpoint };

// The nodes s_0 = 0 < s_1 < ... < s_N = s_f of the `ipopt` grid. kUniform: s_k = k s_f / N.
// kGraded: spacing h(s) proportional to sqrt(d / (d + l)), d = min(s, s_f - s) the distance to the
// nearer rest end and l = kGradedLength s_f: h ~ sqrt(d) near the ends (there b = s'^2 has a
// d^{3/2} term, and this spacing equidistributes its interpolation error), nearly uniform in the
// middle (docs/method-ipopt.md, "The graded grid"). Symmetric, strictly increasing, exact ends.
// l = 0.1 s_f: of 0.1, 0.25 and 0.5 the one ahead of uniform on the most catalogue cases.
enum class PathGrid { kUniform, kGraded };
constexpr double kGradedLength = 0.1;
std::vector<double> pathGrid(double sf, int intervals, PathGrid grid);

class PathNlp final : public Nlp {
 public:
  PathNlp(const PathProblem& problem, int intervals, TorquePoints points = TorquePoints::kMidpoint,
          PathGrid grid = PathGrid::kUniform);
  // On the given nodes (strictly increasing from 0 to the path length, at least 2 intervals).
  PathNlp(const PathProblem& problem, std::vector<double> nodes, TorquePoints points);
  void setEps2(double eps2) { eps2_ = eps2; }
  double eps2() const { return eps2_; }

  int numVariables() const override { return N_ - 1; }
  // The rows handed to Ipopt: the enabled subset of the E N n torque rows (all by default).
  int numConstraints() const override { return static_cast<int>(rows_.size()); }
  void bounds(double* x_l, double* x_u, double* g_l, double* g_u) const override;
  void initialPoint(double* x) const override;
  bool objective(const double* x, double* f) override;
  bool gradient(const double* x, double* grad) override;
  bool constraints(const double* x, double* g) override;
  const Triplets& jacobianStructure() const override { return jac_; }
  bool jacobian(const double* x, double* values) override;
  const Triplets& hessianStructure() const override { return hess_; }
  bool hessian(const double* x, double obj_factor, const double* lambda, double* values) override;
  bool constraintsLinear() const override { return true; }

  int intervals() const { return N_; }
  const std::vector<double>& nodes() const { return s_; }

  // Row screening (docs/method-ipopt.md, "Speed at accuracy"). Ipopt sees only the enabled torque
  // rows; constraint index j of the NLP is the j-th enabled row of the full set (row (E k + e) n + i).
  // The multipliers outside (PrimalDual::lambda of a run, multipliers()) are indexed by the full
  // set; compress/expand convert. Convexity makes the screening exact: when every disabled row
  // holds at the optimum with the enabled ones, that optimum is the one with all rows.
  int fullRows() const { return E_ * N_ * n_; }
  void enableAllRows();
  // Enables exactly the rows whose value at x lies within `margin` (relative to the row's limit
  // range tau_max - tau_min) of a bound or beyond it, plus `keep` (full indices) if given.
  void enableNearRows(const double* x, double margin, const std::vector<int>* keep = nullptr);
  // Per interval k and joint i (index k n + i): whether a row of that joint on interval k is near
  // a bound at x (as above).
  std::vector<char> nearIntervals(const double* x, double margin) const;
  int dof() const { return n_; }
  int pointsPerInterval() const { return E_; }
  // Enables the disabled rows near a bound at x (as above); returns how many.
  int enableViolatedRows(const double* x, double margin);
  std::vector<double> compress(const std::vector<double>& full_lambda) const;
  std::vector<double> expand(const std::vector<double>& lambda) const;
  // Moves the torque rows of interval k and joint i inward by kTightenFactor times the excess
  // measured on that interval (index k n + i, as checkLimits reports it on this profile), on top
  // of earlier tightenings; clearMargins() restores the limits.
  void tighten(const std::vector<double>& over_hi, const std::vector<double>& over_lo);
  void clearMargins();
  double motionTime(const double* x) const;
  // s, s' and the profile kind: b linear in s per interval (s'' is constant there).
  void profile(const double* x, Solution& sol) const;
  // The paper's mu from the torque-row multipliers (`lambda` indexed by the full row set), and
  // the rows' multipliers per joint (summed over the interval's points), all per interval.
  void multipliers(const double* x, const double* lambda, Details& details) const;

  // Lower bound on interior b, relative to the b scale of the initial point: keeps sqrt(b) and
  // its derivatives finite (Ipopt keeps iterates strictly inside bounds, bound_relax_factor = 0).
  static constexpr double kBFloorRel = 1e-12;

 private:
  double b(const double* x, int k) const { return (k == 0 || k == N_) ? 0.0 : x[k - 1]; }
  int var(int k) const { return (k == 0 || k == N_) ? -1 : k - 1; }
  // Q = sum_e w_e |tau_e|^2 of interval k and its derivatives with respect to b_k, b_{k+1}.
  void torqueTerms(int k, double b0, double b1, double& Q, double& dQ0, double& dQ1) const;
  // Full row r = (E k + e) n + i: its value A0 b_k + A1 b_{k+1} and bounds (margins included).
  double rowValue(const double* x, int r) const;
  void rowBounds(int r, double& lo, double& hi) const;
  bool nearBound(const double* x, int r, double margin) const;
  // Rebuilds rows_ and the Jacobian triplets from row_on_.
  void buildRows();

  int N_, n_, E_;
  double sf_, eps2_ = 0.0, b_floor_ = 0.0;
  std::vector<double> s_, h_, b_max_, b_init_;  // nodes, interval lengths h_k = s_{k+1} - s_k
  // Per point e, column k: tau_{k,e} = A0_[e] b_k + A1_[e] b_{k+1} + G_[e]; M_[e] = m(s_e).
  std::vector<MatrixXd> A0_, A1_, G_, M_;
  std::vector<double> w_;
  // Hessian of Q with respect to (b_k, b_{k+1}), constant per interval.
  std::vector<double> Q00_, Q01_, Q11_;
  VectorXd tau_min_, tau_max_;
  std::vector<double> margin_hi_, margin_lo_;  // per interval and joint (k n + i)
  std::vector<char> row_on_;                   // per full row
  std::vector<int> rows_;                      // the enabled full rows, increasing
  Triplets jac_, hess_;
  std::vector<double> jac_values_;
};

// ---------------------------------------------------------------------------------------------
// `ipopt-time`: N segments, segment k of length h_k = f_k T (fractions f_k summing to 1; uniform:
// f_k = 1/N; the mesh refinement splits segments); collocation points j = 0 .. 2N (even: nodes, odd:
// segment midpoints), variables (s_j, v_j, u_j) at index 3j (v = s', u = s'') and T last.
// Hermite-Simpson (separated form) per segment with nodes 0, 1 and midpoint m:
//   s_m = (s_0 + s_1)/2 + h (v_0 - v_1)/8,   v_m = (v_0 + v_1)/2 + h (u_0 - u_1)/8,
//   s_1 - s_0 = h (v_0 + 4 v_m + v_1)/6,     v_1 - v_0 = h (u_0 + 4 u_m + u_1)/6,
// torque rows tau(s_j, v_j, u_j) = m(s_j) u_j + c(s_j) v_j^2 + g(s_j) at every point, and the
// Simpson cost T + eps2 T sum_j W_j |tau_j|^2, W_j the point's Simpson weight sum_k f_k (1, 4, 1)/6
// over its segments (uniform: (1, 4, 2, 4, ..., 4, 1) / (6N)).
// The Hessian needs m'', c'', g'': central differences of the exact m', c', g'.
class TimeNlp final : public Nlp {
 public:
  TimeNlp(const PathProblem& problem, int segments);
  // Segment k lasting fractions[k] / sum(fractions) of T.
  TimeNlp(const PathProblem& problem, std::vector<double> fractions);
  void setEps2(double eps2) { eps2_ = eps2; }

  int numVariables() const override { return 3 * P_ + 1; }
  int numConstraints() const override { return 4 * N_ + P_ * n_; }
  void bounds(double* x_l, double* x_u, double* g_l, double* g_u) const override;
  void initialPoint(double* x) const override;
  bool objective(const double* x, double* f) override;
  bool gradient(const double* x, double* grad) override;
  bool constraints(const double* x, double* g) override;
  const Triplets& jacobianStructure() const override { return jac_; }
  bool jacobian(const double* x, double* values) override;
  const Triplets& hessianStructure() const override { return hess_; }
  bool hessian(const double* x, double obj_factor, const double* lambda, double* values) override;

  int segments() const { return N_; }
  const std::vector<double>& fractions() const { return f_; }
  // Time of collocation point j (2k: node k, 2k + 1: midpoint of segment k) as a fraction of T.
  double pointTime(int j) const { return time_[static_cast<size_t>(j)]; }
  double motionTime(const double* x) const { return x[Tidx()]; }
  // The profile (s_j, v_j), dropping points that do not advance in s; `from` (if given) receives
  // the collocation point of each sample.
  void profile(const double* x, std::vector<double>& s, std::vector<double>& sdot,
               std::vector<int>* from = nullptr, std::vector<double>* sddot = nullptr) const;
  // As PathNlp::tighten, for the excess measured on the profile's interval q (index q n + i):
  // applied to the rows of every collocation point from from[q] to from[q + 1].
  void tighten(const std::vector<int>& from, const std::vector<double>& over_hi,
               const std::vector<double>& over_lo);
  void clearMargins();
  // The same profile into a Solution, declared as constant s'' per interval (b linear in s).
  void profile(const double* x, Solution& sol) const;
  void multipliers(const double* x, const double* lambda, Details& details);

  // Step of the central differences for m'', c'', g'', relative to s_f: cbrt(machine eps) balances
  // truncation (h^2) and rounding (eps / h) errors, ~1e-11 relative.
  static constexpr double kSecondDerivativeStepRel = 6e-6;

 private:
  int Tidx() const { return 3 * P_; }
  // Fills m, c, g and first derivatives at every point's s (and second derivatives if asked).
  bool update(const double* x, bool second);

  const PathProblem& problem_;
  int N_, n_, P_;
  double sf_, eps2_ = 0.0, a_safe_;
  std::vector<double> f_, W_, time_;  // segment fractions, points' Simpson weights and times (/T)
  VectorXd tau_min_, tau_max_;
  std::vector<double> margin_hi_, margin_lo_;  // per point and joint (j n + i)
  Triplets jac_, hess_;
  // Cache of the point data for the last x.
  std::vector<double> x_cache_;
  bool cache_valid_ = false, cache_second_ = false;
  MatrixXd M_, C_, G_, dM_, dC_, dG_, d2M_, d2C_, d2G_;  // n x P
  PathPoint p_, pp_, pm_;
  PathWorkspace ws_;
  VectorXd tau_, ts_, tv_;
};

// ---------------------------------------------------------------------------------------------
// The Ipopt driver.
struct IpoptSettings {
  double tol = 1e-10;
  int max_iter = 3000;
  double time_limit_s = 600.0;
  int print_level = 0;
  std::string derivative_test = "none";  // none | first-order | second-order
  bool warm_start = true;                // used by solveSweep
  // With a warm start: also start from the previous multipliers, with a small barrier parameter
  // (Ipopt's warm_start_init_point); otherwise only the primal point is reused.
  bool warm_start_duals = true;
  // Ipopt's barrier-parameter update. On the convex `ipopt` NLP "monotone" needs ~15% more
  // iterations than "adaptive" but each is cheaper (-20% time at N = 1000); on the non-convex
  // `ipopt-time` NLP "adaptive" needs half the iterations.
  std::string mu_strategy = "adaptive";
  // MUMPS fill-reducing ordering (ICNTL(7)): 7 = MUMPS's automatic choice; 6 = QAMD was 20%
  // faster on the banded `ipopt` KKT (N = 1000 and 4000) and 30% slower on `ipopt-time`.
  int mumps_pivot_order = 7;
  // Ipopt's mumps_mem_percent: MUMPS's working space beyond its estimate, in percent (Ipopt
  // doubles it and refactorises when MUMPS asks for more). Ipopt's default 1000 makes every
  // factorisation allocate and touch ~10x what it needs: on `ipopt`'s small screened KKT systems
  // 100 was ~25 % faster per solve (two-link-line, N = 600, eps2 = 1e-3: 31 against 41 ms, load ~6).
  int mumps_mem_percent = 1000;
  // Ipopt's bound_push and bound_frac: how far a cold initial point is moved inside its bounds
  // (absolutely, for bounds near 0). Ipopt's default 1e-2 lifts the small b near the rest ends of
  // the graded `ipopt` grid (b ~ 2 a d, d down to ~5 s_f / N^2) to 1e-2: the start then violates
  // the torque rows by ~300 (two-link-line, N = 600) and takes 2 more iterations; `ipopt` uses 1e-6.
  double bound_push = 1e-2;
  // Ipopt's "acceptable" termination (its defaults here): after acceptable_iter consecutive
  // iterates with the scaled KKT error below acceptable_tol, constraint violation below
  // acceptable_constr_viol_tol, complementarity below acceptable_compl_inf_tol and relative
  // objective change below acceptable_obj_change_tol, stop with Solved_To_Acceptable_Level.
  double acceptable_tol = 1e-6;
  double acceptable_constr_viol_tol = 1e-2;
  double acceptable_compl_inf_tol = 1e-2;
  double acceptable_obj_change_tol = 1e20;
  int acceptable_iter = 15;
};

struct PrimalDual {
  std::vector<double> x, z_l, z_u, lambda;
  bool empty() const { return x.empty(); }
};

struct IpoptRun {
  Status status = Status::kError;
  std::string status_name;  // Ipopt's ApplicationReturnStatus name
  int status_code = 0;
  int iterations = -1;
  double objective = 0.0;
  PrimalDual solution;
  int derivative_errors = -1;  // errors the derivative checker reported (-1: not run)
  std::string checker_output;  // the checker's report, when it ran
};

// Solves under the process-wide Ipopt lock. `warm` (if not empty) is the starting iterate.
IpoptRun runIpopt(Nlp& nlp, const IpoptSettings& settings, const PrimalDual& warm);

}  // namespace tebench::ipopt_detail
