// The `nlopt` method: options, initial profile, NLopt runs with constraint exchange, statuses.
#include "methods/nlopt/nlopt_method.h"

#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <memory>
#include <sstream>

#include "methods/common/limit_check.h"
#include "methods/nlopt/transcription.h"

namespace tebench {

namespace {

using nlopt_detail::LinearRows;
using nlopt_detail::SplinePoint;
using nlopt_detail::SplineTranscription;

// Gauss-Legendre nodes per knot interval. The integrand is smooth on each interval (the end
// singularities are removed by the substitution); with 8 nodes a closed-form profile's cost is
// exact to <= 2e-11 relative for K >= 4 (tests/nlopt_test.cpp, NloptQuadrature).
constexpr int kQuadrature = 8;
// The fine feasibility check: at least this many sub-intervals per sample interval (and at least
// the option check_intervals in all). Its points are also the returned profile's samples.
constexpr int kCheckSubdivision = 16;
// A profile is feasible when no check point exceeds a limit by more than kFeasibilityTol
// (methods/common/limit_check.h), relative to the limit (the evaluator's measure). Exchange rounds
// add the local maxima of the violation above kExchangeFraction of it, so that the final profile
// keeps a margin below the tolerance.
constexpr double kExchangeFraction = 0.5;
constexpr double kMaxMarginStep = 1e-3;
// Rounds of the final check that add rows where the dense reading of the returned profile exceeds
// the limits between the check points, before what remains is flagged.
constexpr int kFinalCheckRounds = 3;
// NLopt's tolerance on the rows (in row units, i.e. relative to tau_max - tau_min): NLopt returns
// the best point it saw that satisfies the rows to this; with 0 an optimum with active rows at
// +1e-16 never counts and NLopt hands back its start.
constexpr double kRowTolerance = 1e-10;
// Closest distance, in check intervals, between a new exchanged row and the existing ones.
constexpr double kNearRow = 2.0;
// The initial profile: this fraction of min(b_mvc, rest-acceleration ramp) at the Greville
// abscissae, halved until every check point is feasible (at most kMaxHalvings times).
constexpr double kInitialFraction = 0.5;
constexpr int kMaxHalvings = 60;
// Lower bound on the scaled coefficients: keeps b > 0 inside (positive B-spline coefficients
// give a positive spline), far below any optimum's coefficients (O(1) after scaling).
constexpr double kCoefficientFloor = 1e-10;
// Restarts of NLopt from the point where it stopped, while a restart lowers the cost by more than
// kRestartGain relative: a relative-change stop (ftol, xtol) can end a run on a short step.
constexpr int kMaxRestarts = 5;
constexpr double kRestartGain = 1e-9;

nlopt_algorithm algorithmOf(const std::string& name) {
  if (name == "mma") return NLOPT_LD_MMA;
  if (name == "cobyla") return NLOPT_LN_COBYLA;
  return NLOPT_LD_SLSQP;
}

struct ObjectiveData {
  const SplineTranscription* tr = nullptr;
  int evaluations = 0;
  std::string error;
};

double objectiveCallback(unsigned n, const double* y, double* grad, void* data) {
  auto* d = static_cast<ObjectiveData*>(data);
  (void)n;
  ++d->evaluations;
  try {
    return d->tr->objective(y, grad);
  } catch (const std::exception& e) {
    d->error = e.what();
  }
  return std::numeric_limits<double>::quiet_NaN();
}

void rowsCallback(unsigned m, double* result, unsigned n, const double* y, double* grad, void* data) {
  const auto* rows = static_cast<const LinearRows*>(data);
  for (unsigned i = 0; i < m; ++i) {
    const double* a = rows->A.data() + static_cast<size_t>(i) * n;
    double v = rows->r[i] + rows->margin;
    for (unsigned j = 0; j < n; ++j) v += a[j] * y[j];
    result[i] = v;
  }
  if (grad) std::copy(rows->A.begin(), rows->A.end(), grad);
}

// max_i (A y + r)_i: the largest row value without the margin (> 0: a row is violated).
double maxRow(const LinearRows& rows, const std::vector<double>& y) {
  double worst = -std::numeric_limits<double>::infinity();
  const size_t n = y.size();
  for (int i = 0; i < rows.rows(); ++i) {
    const double* a = rows.A.data() + static_cast<size_t>(i) * n;
    double v = rows.r[static_cast<size_t>(i)];
    for (size_t j = 0; j < n; ++j) v += a[j] * y[j];
    worst = std::max(worst, v);
  }
  return worst;
}

struct RunResult {
  nlopt_result code = NLOPT_FAILURE;
  double value = std::numeric_limits<double>::quiet_NaN();
  int evaluations = 0;
  std::string error;
};

// One NLopt run from y (updated in place).
RunResult runNlopt(const SplineTranscription& tr, const LinearRows& rows, const NloptOptions& o, double time_left,
                   std::vector<double>& y) {
  RunResult res;
  const unsigned K = static_cast<unsigned>(tr.numVariables());
  nlopt_opt opt = nlopt_create(algorithmOf(o.algorithm), K);
  if (!opt) {
    res.code = NLOPT_OUT_OF_MEMORY;
    return res;
  }
  ObjectiveData data;
  data.tr = &tr;
  const std::vector<double> lower(K, kCoefficientFloor), ctol(static_cast<size_t>(rows.rows()), kRowTolerance);
  nlopt_set_lower_bounds(opt, lower.data());
  nlopt_set_min_objective(opt, objectiveCallback, &data);
  nlopt_add_inequality_mconstraint(opt, static_cast<unsigned>(rows.rows()), rowsCallback,
                                   const_cast<LinearRows*>(&rows), ctol.data());
  nlopt_set_ftol_rel(opt, o.tol);
  nlopt_set_xtol_rel(opt, o.tol);
  nlopt_set_maxeval(opt, o.max_eval);
  nlopt_set_maxtime(opt, std::max(time_left, 1e-3));
  double f = 0.0;
  res.code = nlopt_optimize(opt, y.data(), &f);
  nlopt_destroy(opt);
  res.value = f;
  res.evaluations = data.evaluations;
  res.error = data.error;
  return res;
}

std::string resultName(nlopt_result r) {
  const char* s = nlopt_result_to_string(r);
  return s ? s : std::to_string(static_cast<int>(r));
}

// Largest torque and velocity violation over the check points; the local maxima of the torque
// or velocity violation above `threshold` go into `worst` (index, violation).
void check(const SplineTranscription& tr, const std::vector<SplinePoint>& pts, const double* y, double threshold,
           double* torque, double* velocity, std::vector<std::pair<int, double>>* worst) {
  *torque = 0.0;
  *velocity = 0.0;
  std::vector<double> v(pts.size());
  for (size_t k = 0; k < pts.size(); ++k) {
    double vt, vv;
    tr.violation(pts[k], y, &vt, &vv);
    *torque = std::max(*torque, vt);
    *velocity = std::max(*velocity, vv);
    v[k] = std::max(vt, vv);
  }
  if (!worst) return;
  for (size_t k = 0; k < pts.size(); ++k) {
    if (!(v[k] > threshold)) continue;
    const bool left = k == 0 || v[k] >= v[k - 1];
    const bool right = k + 1 == pts.size() || v[k] > v[k + 1];
    if (left && right) worst->push_back({static_cast<int>(k), v[k]});
  }
}

class NloptSolver {
 public:
  NloptSolver(const PathProblem& problem, const NloptOptions& o)
      : problem_(problem), o_(o), tr_(problem, o.coefficients, kQuadrature) {
    const double sf = problem.length();
    const int M = o.sampleCount();
    for (int r = 0; r < M; ++r) samples_.push_back(tr_.pointAt(r == M - 1 ? sf : sf * r / (M - 1)));
    const int F = std::max(kCheckSubdivision * (M - 1), o.check_intervals);
    for (int r = 0; r < M; ++r) initial_row_at_.push_back(static_cast<double>(r) * F / (M - 1));
    check_.reserve(static_cast<size_t>(F) + 1);
    for (int k = 0; k <= F; ++k) check_.push_back(tr_.pointAt(k == F ? sf : sf * k / F));
  }

  // The feasible scaled start; false when no halving of it is feasible.
  bool initialGuess(std::vector<double>& y) {
    const int K = tr_.numVariables(), n = problem_.dof();
    const double sf = problem_.length();
    // Rest acceleration that every joint admits at b = 0 (accelBounds over the check points).
    double a0 = std::numeric_limits<double>::infinity();
    PathPoint p(n);
    PathWorkspace ws(n);
    std::vector<double> target(static_cast<size_t>(K));
    for (const SplinePoint& c : check_) {
      problem_.evaluateValues(c.s, p, ws);
      const AccelBounds ab = problem_.accelBounds(p, 0.0);
      a0 = std::min(a0, std::min(ab.hi, -ab.lo));
    }
    if (!(a0 > 0.0) || !std::isfinite(a0)) a0 = 1.0;  // gravity: the halving makes it feasible
    double top = 0.0;
    for (int j = 0; j < K; ++j) {
      const double s = tr_.spline().greville(j);
      problem_.evaluateValues(s, p, ws);
      const double ramp = 2.0 * a0 * std::min(s, sf - s);
      target[j] = kInitialFraction * std::min(ramp, problem_.mvcSquared(p));
      top = std::max(top, target[j]);
    }
    if (!(top > 0.0)) return false;
    tr_.setBRef(top);
    y.resize(static_cast<size_t>(K));
    for (int j = 0; j < K; ++j) y[j] = std::max(target[j] / top, kCoefficientFloor);
    for (int h = 0; h <= kMaxHalvings; ++h) {
      double vt, vv;
      check(tr_, check_, y.data(), 0.0, &vt, &vv, nullptr);
      if (vt == 0.0 && vv == 0.0) {
        // Rescale so that the start's coefficients are O(1) (the NLP's variable scale).
        const double peak = *std::max_element(y.begin(), y.end());
        tr_.setBRef(tr_.bRef() * peak);
        for (double& v : y) v = std::max(v / peak, kCoefficientFloor);
        // The rows hold b_ref: built once it is final.
        for (const SplinePoint& sp : samples_) tr_.appendRows(sp, initial_rows_);
        resetRows();
        return true;
      }
      for (double& v : y) v = std::max(0.5 * v, kCoefficientFloor);
    }
    return false;
  }

  // b and s'' = b'/2 at the check points, read by the evaluator as cubic Hermite arcs: exact on
  // every interval inside a knot interval (the spline is a cubic there), O(h^4) across a knot; b'
  // is continuous (C^2 spline), so there are no breaks.
  void writeProfile(const std::vector<double>& y, Solution& sol) const {
    sol.s.resize(check_.size());
    sol.sdot.resize(check_.size());
    sol.sddot.resize(check_.size());
    sol.profile_kind = Solution::ProfileKind::kSmoothArcs;
    for (size_t k = 0; k < check_.size(); ++k) {
      sol.s[k] = check_[k].s;
      const bool end = k == 0 || k + 1 == check_.size();
      sol.sdot[k] = end ? 0.0 : std::sqrt(std::max(tr_.b(check_[k], y.data()), 0.0));
      sol.sddot[k] = 0.5 * tr_.db(check_[k], y.data());
    }
  }

  Solution solve(double eps2, std::vector<double>& y, double setup_s) {
    Stopwatch w;
    tr_.setEps2(eps2);
    Solution sol;
    RunResult run;
    int rounds = 0, evaluations = 0, runs = 0;
    double vt = 0.0, vv = 0.0;
    std::vector<std::pair<int, double>> worst;
    bool stopped = false;  // NLopt ended with an error or a limit
    // Adds a row at position k (in check intervals) unless a row lies within kNearRow; returns the
    // violation v in that case (closed by a margin instead, see below), else 0.
    auto addRowAt = [&](double k, const SplinePoint& at, double v) {
      const bool close =
          std::any_of(row_at_.begin(), row_at_.end(), [k](double r) { return std::abs(r - k) <= kNearRow; });
      if (close) return v;
      tr_.appendRows(at, rows_);
      row_at_.push_back(k);
      return 0.0;
    };
    auto optimise = [&]() {
      for (;;) {
        const double left = o_.time_limit_s - w.seconds() - setup_s;
        if (left <= 0.0) {
          run.code = NLOPT_MAXTIME_REACHED;
          stopped = true;
          break;
        }
        // SLSQP (and MMA) may stop on a small relative change of f or x far from the optimum (a
        // short line-search step): restart from where it stopped while that still gains.
        double previous = std::numeric_limits<double>::infinity();
        bool stop = false;
        for (int restart = 0; restart <= kMaxRestarts; ++restart) {
          run = runNlopt(tr_, rows_, o_, o_.time_limit_s - w.seconds() - setup_s, y);
          evaluations += run.evaluations;
          ++runs;
          stop = !run.error.empty() || (run.code < 0 && run.code != NLOPT_ROUNDOFF_LIMITED) ||
                 run.code == NLOPT_MAXEVAL_REACHED || run.code == NLOPT_MAXTIME_REACHED;
          if (stop || !(previous - run.value > kRestartGain * std::abs(run.value))) break;
          previous = run.value;
        }
        if (stop) {
          stopped = true;
          break;
        }
        worst.clear();
        check(tr_, check_, y.data(), kExchangeFraction * kFeasibilityTol, &vt, &vv, &worst);
        if (worst.empty() || rounds >= o_.exchange_rounds) break;
        // The solver's own feasibility tolerance: rows it left violated get a margin (twice the excess).
        const double excess = maxRow(rows_, y);
        if (excess > 0.0) rows_.margin += 2.0 * excess;
        // A violated check point becomes a row unless a row lies within kNearRow check intervals
        // (nearly parallel rows make the QP subproblems ill-conditioned). There the
        // bulge between the rows is closed by a margin on every row instead: + the violation
        // (relative to |limit|) in row units (over the range tau_max - tau_min), i.e. the torque
        // bounds tighten by about twice the violation for symmetric limits.
        double near = 0.0;
        for (const auto& [k, v] : worst)
          near = std::max(near, addRowAt(static_cast<double>(k), check_[static_cast<size_t>(k)], v));
        // (A violation beyond kMaxMarginStep is no bulge between rows but a solver failure: no margin.)
        if (near <= kMaxMarginStep) rows_.margin += near;
        ++rounds;
      }
    };
    optimise();
    // The final check: the returned samples read as the evaluator reads them (Hermite arcs in b
    // between the check points), on a denser grid (methods/common/limit_check.h). The path's
    // dynamics vary between the check points, so the torque can exceed a limit there; each peak
    // above kExchangeFraction of the tolerance becomes a row (or a margin, next to a row) and
    // NLopt re-solves, kFinalCheckRounds times at most. What remains is flagged below.
    int final_rounds = 0;
    // (They count as exchange rounds: exchange_rounds = 0 keeps the rows at the samples only.)
    for (; !stopped && final_rounds < std::min(kFinalCheckRounds, o_.exchange_rounds - rounds); ++final_rounds) {
      Solution probe;
      writeProfile(y, probe);
      std::vector<IntervalPeak> peaks;
      const LimitCheck c = checkLimits(problem_, readProfile(probe), CheckDensity{}, nullptr, nullptr, &peaks);
      if (c.worst() <= kExchangeFraction * kFeasibilityTol) break;
      const double sf = problem_.length(), F = static_cast<double>(check_.size() - 1);
      double near = 0.0;
      for (const IntervalPeak& pk : peaks)
        if (pk.excess > kExchangeFraction * kFeasibilityTol)
          near = std::max(near, addRowAt(pk.s / sf * F, tr_.pointAt(pk.s), pk.excess));
      if (near <= kMaxMarginStep) rows_.margin += near;
      optimise();
    }
    check(tr_, check_, y.data(), 0.0, &vt, &vv, nullptr);

    auto& d = sol.details;
    d.numbers["coefficients"] = o_.coefficients;
    d.numbers["samples"] = o_.sampleCount();
    d.numbers["constraint_rows"] = rows_.rows();
    d.nlp.variables = tr_.numVariables();
    d.nlp.constraints = rows_.rows();
    d.numbers["exchange_rounds"] = rounds;
    d.numbers["final_check_rounds"] = final_rounds;
    d.numbers["objective_evaluations"] = evaluations;
    d.numbers["nlopt_runs"] = runs;
    d.numbers["row_margin"] = rows_.margin;
    d.numbers["nlopt_result_code"] = static_cast<double>(run.code);
    d.numbers["checked_torque_violation"] = vt;
    d.numbers["checked_velocity_violation"] = vv;
    d.numbers["check_points"] = static_cast<double>(check_.size());
    d.text["nlopt_result"] = resultName(run.code);
    d.text["algorithm"] = o_.algorithm;
    sol.iterations = evaluations;

    std::ostringstream msg;
    msg << "nlopt: " << o_.algorithm << " " << resultName(run.code) << " after " << evaluations
        << " evaluations, " << rounds << " exchange rounds, " << rows_.rows() << " rows (eps2 = " << eps2
        << "); check: torque violation " << vt << ", velocity violation " << vv;
    if (!run.error.empty()) msg << "; error in the cost: " << run.error;

    const bool feasible = vt <= kFeasibilityTol && vv <= kFeasibilityTol;
    const bool finite = std::all_of(y.begin(), y.end(), [](double v) { return std::isfinite(v); });
    if (!run.error.empty()) {
      sol.status = Status::kError;
    } else if (run.code == NLOPT_MAXEVAL_REACHED) {
      sol.status = Status::kIterationLimit;
    } else if (run.code == NLOPT_MAXTIME_REACHED) {
      sol.status = Status::kTimeLimit;
    } else if (!finite || (run.code < 0 && run.code != NLOPT_ROUNDOFF_LIMITED)) {
      sol.status = Status::kNumericalFailure;
    } else if (!feasible) {
      // Converged on the rows, but the check between them finds a violation: not a solution.
      sol.status = Status::kInfeasible;
      msg << " > " << kFeasibilityTol << " between the constraint samples";
    } else {
      sol.status = run.code == NLOPT_ROUNDOFF_LIMITED ? Status::kAcceptable : Status::kSolved;
    }
    sol.message = msg.str();
    if (finite) {
      writeProfile(y, sol);
      sol.motion_time = tr_.motionTime(y.data());
      sol.cost = tr_.objective(y.data(), nullptr);
    }
    // The final check: the returned samples as the evaluator reads them (Hermite arcs between the
    // check points), denser than the check points (methods/common/limit_check.h).
    finalCheck("nlopt", problem_, sol, "between the check points");
    // An infeasible profile is kept for inspection (the harness measures only solved ones).
    if (!hasProfile(sol.status) && sol.status != Status::kInfeasible) {
      sol.s.clear();
      sol.sdot.clear();
      sol.sddot.clear();
    }
    sol.solve_time_s = w.seconds() + setup_s;
    return sol;
  }

  // Back to the initial rows (after a failed solve in a sweep).
  void resetRows() {
    rows_ = initial_rows_;
    row_at_ = initial_row_at_;
  }

 private:
  const PathProblem& problem_;
  NloptOptions o_;
  SplineTranscription tr_;
  std::vector<SplinePoint> samples_;  // the M initial samples
  LinearRows rows_, initial_rows_;
  std::vector<double> row_at_, initial_row_at_;  // positions of the rows' points in check intervals
  std::vector<SplinePoint> check_;
};

void checkEps2(double eps2) {
  if (!(eps2 >= 0.0) || !std::isfinite(eps2)) {
    std::ostringstream os;
    os << "method 'nlopt': eps2 = " << eps2 << " must be finite and >= 0";
    throw InputError(os.str());
  }
}

class NloptMethod final : public Method {
 public:
  explicit NloptMethod(NloptOptions o) : o_(std::move(o)) {}
  std::string name() const override { return "nlopt"; }
  Solution solve(const PathProblem& problem, double eps2) override { return solveSweep(problem, {eps2}).front(); }
  std::vector<Solution> solveSweep(const PathProblem& problem, const std::vector<double>& eps2) override {
    return solveNloptSweep(problem, eps2, o_, observer());
  }

 private:
  NloptOptions o_;
};

}  // namespace

std::string NloptOptions::validate() const {
  std::ostringstream os;
  if (coefficients < 3) os << "coefficients = " << coefficients << " must be >= 3";
  else if (samples_per_interval < 1) os << "samples_per_interval = " << samples_per_interval << " must be >= 1";
  else if (algorithm != "slsqp" && algorithm != "mma" && algorithm != "cobyla")
    os << "algorithm = '" << algorithm << "' must be slsqp, mma or cobyla";
  else if (!(tol > 0.0)) os << "tol = " << tol << " must be > 0";
  else if (max_eval < 1) os << "max_eval = " << max_eval << " must be >= 1";
  else if (exchange_rounds < 0) os << "exchange_rounds = " << exchange_rounds << " must be >= 0";
  else if (check_intervals < 2) os << "check_intervals = " << check_intervals << " must be >= 2";
  else if (!(time_limit_s > 0.0)) os << "time_limit_s = " << time_limit_s << " must be > 0";
  return os.str();
}

std::vector<Solution> solveNloptSweep(const PathProblem& problem, const std::vector<double>& eps2,
                                      const NloptOptions& options, const SolutionObserver& done) {
  const std::string why = options.validate();
  if (!why.empty()) throw InputError("method 'nlopt': " + why);
  for (double e : eps2) checkEps2(e);
  std::vector<Solution> out;
  if (eps2.empty()) return out;
  try {
    Stopwatch setup;
    NloptSolver solver(problem, options);
    std::vector<double> start;
    if (!solver.initialGuess(start)) {
      for (size_t k = 0; k < eps2.size(); ++k)
        out.push_back(failedSolution(Status::kInfeasible,
                                     "nlopt: no feasible initial profile (no scaled-down profile meets the limits)"));
      return out;
    }
    double setup_s = setup.seconds();
    std::vector<double> y = start;
    bool warm = false;  // y is a previous optimum
    for (double e : eps2) {
      if (!options.warm_start) {
        y = start;
        solver.resetRows();
        warm = false;
      }
      out.push_back(solver.solve(e, y, setup_s));
      setup_s = 0.0;
      out.back().details.numbers["warm_started"] = warm ? 1.0 : 0.0;
      warm = hasProfile(out.back().status);
      if (done) done(out.size() - 1, out.back());
      if (!warm) {
        y = start;
        solver.resetRows();
      }
    }
  } catch (const std::bad_alloc&) {
    while (out.size() < eps2.size()) out.push_back(failedSolution(Status::kError, "nlopt: out of memory"));
  } catch (const std::exception& e) {
    while (out.size() < eps2.size()) out.push_back(failedSolution(Status::kError, std::string("nlopt: ") + e.what()));
  }
  return out;
}

MethodInfo nloptMethodInfo() {
  MethodInfo info;
  info.name = "nlopt";
  info.kind = MethodKind::kDirectTranscription;
  // A direct method on b = s'^2: velocity limits are rows on b, zero-inertia joints are rows like
  // any other, gravity and varying inertia enter the rows; every eps2 >= 0.
  info.capabilities.time_limit_option = "time_limit_s";
  info.summary =
      "Low-dimensional direct method: s'^2 as a cubic B-spline with K coefficients, limits at M "
      "samples plus exchanged check points, NLopt SLSQP with exact gradients (MMA, COBYLA)";
  const NloptOptions d;
  info.options = {
      {"coefficients", std::to_string(d.coefficients), "K: free B-spline coefficients of s'^2 (K - 1 knot intervals)"},
      {"samples_per_interval", std::to_string(d.samples_per_interval),
       "r: constraint samples per knot interval, M = r (K - 1) + 1 uniform in s (ends included)"},
      {"algorithm", d.algorithm, "slsqp (NLOPT_LD_SLSQP), mma (NLOPT_LD_MMA) or cobyla (NLOPT_LN_COBYLA)"},
      {"tol", "1e-10", "NLopt's ftol_rel and xtol_rel"},
      {"max_eval", std::to_string(d.max_eval), "NLopt's maxeval per run (status iteration_limit)"},
      {"exchange_rounds", std::to_string(d.exchange_rounds),
       "rounds that add the violated points of the fine check as rows and re-solve; 0: the M samples only"},
      {"check_intervals", std::to_string(d.check_intervals),
       "intervals of the fine feasibility check (at least 16 per sample interval); also the returned profile's samples"},
      {"time_limit_s", "600", "wall-clock limit of one solve (status time_limit)"},
      {"warm_start", "true", "in an eps2 sweep, start from the previous optimum (and keep its rows)"},
  };
  info.make = [](const OptionMap& options) -> std::unique_ptr<Method> {
    OptionReader r(options, "nlopt");
    NloptOptions o;
    o.coefficients = r.getInt("coefficients", o.coefficients, 3, 100000);
    o.samples_per_interval = r.getInt("samples_per_interval", o.samples_per_interval, 1, 100000);
    o.algorithm = r.getString("algorithm", o.algorithm, {"slsqp", "mma", "cobyla"});
    o.tol = r.getDouble("tol", o.tol, 1e-16, 1.0);
    o.max_eval = r.getInt("max_eval", o.max_eval, 1, 100000000);
    o.exchange_rounds = r.getInt("exchange_rounds", o.exchange_rounds, 0, 1000);
    o.check_intervals = r.getInt("check_intervals", o.check_intervals, 2, 10000000);
    o.time_limit_s = r.getDouble("time_limit_s", o.time_limit_s, 1e-6, 1e9);
    o.warm_start = r.getBool("warm_start", o.warm_start);
    r.finish();
    const std::string why = o.validate();
    if (!why.empty()) throw InputError("method 'nlopt': " + why);
    return std::make_unique<NloptMethod>(o);
  };
  return info;
}

}  // namespace tebench
