// The `ipopt` and `ipopt-time` methods: options, sweeps with warm starts, solution assembly.
#include "methods/ipopt/ipopt.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

#include "methods/ipopt/nlp.h"

namespace tebench {

namespace {

using ipopt_detail::IpoptRun;
using ipopt_detail::IpoptSettings;
using ipopt_detail::PathNlp;
using ipopt_detail::PrimalDual;
using ipopt_detail::TimeNlp;

// Defaults. N: measured so that the default reproduction (point-mass and two-link-line, eps2 in
// [0, 1]) is within ~1e-4 relative of the fine-grid limit in cost (docs/method-ipopt.md).
constexpr int kDefaultIntervals = 1000;
constexpr int kDefaultSegments = 200;
// Ipopt stops when the scaled KKT error is below tol, with a final barrier parameter ~tol/10; the
// objective is then ~(number of inequality rows) x tol/10 above the optimum: 1e-8 left 5.7e-6
// relative on two-link-line (N = 1000, eps2 = 0), 1e-10 leaves < 1e-7 for one more iteration.
constexpr double kDefaultTol = 1e-10;
constexpr int kDefaultMaxIter = 3000;
constexpr double kDefaultTimeLimit = 600.0;
constexpr int kMaxTimeSegments = 20000;

struct Settings {
  IpoptSettings ipopt;
  int grid = 0;
  bool final_check = true;
  ipopt_detail::TorquePoints torque_points = ipopt_detail::TorquePoints::kEndsMidpoint;
  ipopt_detail::PathGrid path_grid = ipopt_detail::PathGrid::kGraded;
  std::string grid_name;  // `ipopt`: the grid option's value, reported as details.text.grid
};

Settings readSettings(const OptionMap& options, const std::string& method, int default_grid,
                      bool default_warm) {
  OptionReader r(options, method);
  Settings s;
  // ipopt-time's NLP grows fast with N (N = 20000: 37 s and 270 MB on the point mass; 1e6 took
  // 3.9 GB and ignored the time limit inside MUMPS), so its N is capped lower.
  s.grid = r.getInt("N", default_grid, 2, method == "ipopt-time" ? kMaxTimeSegments : 1000000);
  s.ipopt.tol = r.getDouble("tol", kDefaultTol, 1e-14, 1.0);
  s.ipopt.max_iter = r.getInt("max_iter", kDefaultMaxIter, 0, 1000000);
  s.ipopt.time_limit_s = r.getDouble("time_limit_s", kDefaultTimeLimit, 1e-3, 1e7);
  s.ipopt.print_level = r.getInt("print_level", 0, 0, 12);
  s.ipopt.warm_start = r.getBool("warm_start", default_warm);
  s.final_check = r.getBool("final_check", true);
  s.ipopt.derivative_test =
      r.getString("derivative_test", "none", {"none", "first-order", "second-order"});
  if (method == "ipopt") {
    const std::string at = r.getString("torque_at", "ends-midpoint", {"ends-midpoint", "midpoint", "ends"});
    s.torque_points = at == "ends"       ? ipopt_detail::TorquePoints::kEnds
                      : at == "midpoint" ? ipopt_detail::TorquePoints::kMidpoint
                                         : ipopt_detail::TorquePoints::kEndsMidpoint;
    s.grid_name = r.getString("grid", "graded", {"graded", "uniform"});
    s.path_grid = s.grid_name == "uniform" ? ipopt_detail::PathGrid::kUniform : ipopt_detail::PathGrid::kGraded;
  }
  const std::string ls = r.getString("linear_solver", "mumps");
  if (ls != "mumps")
    throw InputError("method '" + method + "': option linear_solver=" + ls +
                     ": only mumps is available in this Ipopt build (the HSL solvers ma27, ma57, "
                     "ma86 and ma97 and pardiso are not; ma97 would end the process)");
  r.finish();
  return s;
}

std::vector<OptionDoc> optionDocs(int default_grid, const char* grid_help, bool default_warm,
                                  const char* warm_help) {
  return {
      {"N", std::to_string(default_grid), grid_help},
      {"tol", "1e-10", "Ipopt's convergence tolerance (tol)"},
      {"max_iter", std::to_string(kDefaultMaxIter), "Ipopt's iteration limit (max_iter)"},
      {"time_limit_s", "600", "CPU-time limit per solve in seconds (Ipopt's max_cpu_time)"},
      {"print_level", "0", "Ipopt's print level, 0 (quiet) to 12"},
      {"warm_start", default_warm ? "true" : "false", warm_help},
      {"derivative_test", "none",
       "run Ipopt's derivative checker (none, first-order, second-order); the error count goes "
       "into details.numbers.derivative_checker_errors"},
      {"linear_solver", "mumps", "Ipopt's linear solver; only mumps is available"},
      {"final_check", "true",
       "measure the profile's torques and speeds between the rows and tighten the violated rows "
       "until they hold to 1e-6 (else a failure status); false returns the transcription's own "
       "optimum, as `acceptable` with the measured violation when it exceeds 1e-6"},
  };
}

void checkEps2(const std::string& method, double eps2) {
  if (!(eps2 >= 0.0) || !std::isfinite(eps2)) {
    std::ostringstream os;
    os << "method '" << method << "': eps2 = " << eps2 << " must be finite and >= 0";
    throw InputError(os.str());
  }
}

template <class NlpT>
void fillCommon(const std::string& method, NlpT& nlp, const IpoptRun& run, double eps2, Solution& sol) {
  sol.status = run.status;
  sol.iterations = run.iterations;
  auto& d = sol.details;
  d.text["ipopt_status"] = run.status_name;
  d.numbers["ipopt_status_code"] = run.status_code;
  d.numbers["ipopt_iterations"] = run.iterations;
  d.nlp = {nlp.numVariables(), nlp.numConstraints()};
  d.numbers["nlp_jacobian_nonzeros"] = nlp.jacobianStructure().size();
  d.numbers["nlp_hessian_nonzeros"] = nlp.hessianStructure().size();
  if (run.derivative_errors != -1 || !run.checker_output.empty()) {
    d.numbers["derivative_checker_errors"] = run.derivative_errors;
    d.text["derivative_checker"] = run.checker_output;
  }
  std::ostringstream os;
  os << method << ": Ipopt " << run.status_name << " after " << run.iterations
     << " iterations (eps2 = " << eps2 << ")";
  sol.message = os.str();
  if (run.solution.x.empty()) return;
  d.numbers["objective"] = run.objective;
  if (hasProfile(run.status)) {
    nlp.profile(run.solution.x.data(), sol);
    sol.motion_time = nlp.motionTime(run.solution.x.data());
    sol.cost = run.objective;
    nlp.multipliers(run.solution.x.data(), run.solution.lambda.data(), d);
  }
}

// The final check of a profile-carrying answer (nlp.h: checkLimits): records the measured
// violation; returns true when it is within the target.
bool limitsHold(const PathProblem& problem, Solution& sol) {
  if (!hasProfile(sol.status)) return true;
  const ipopt_detail::LimitCheck c =
      ipopt_detail::checkLimits(problem, sol.s, sol.sdot, ipopt_detail::kCheckSubdivisions);
  sol.details.numbers["checked_torque_violation"] = c.torque;
  sol.details.numbers["checked_velocity_violation"] = c.velocity;
  return c.worst() <= ipopt_detail::kCheckTarget;
}

// Turns an answer that failed the final check into a flagged one without a profile.
void flagViolation(const std::string& method, const PathProblem& problem, Solution& sol,
                   const std::string& why) {
  const ipopt_detail::LimitCheck c =
      ipopt_detail::checkLimits(problem, sol.s, sol.sdot, ipopt_detail::kCheckSubdivisions);
  std::ostringstream os;
  os << method << ": the optimum of the transcription exceeds the limits by " << c.worst()
     << " (relative; torque " << c.torque << " on joint " << c.torque_joint + 1 << " at s = " << c.torque_s
     << ", velocity " << c.velocity << ") " << why << "; tolerance " << ipopt_detail::kFeasibilityTol
     << " (" << sol.message << ")";
  sol.status = Status::kNumericalFailure;
  sol.message = os.str();
  sol.s.clear();
  sol.sdot.clear();
  sol.motion_time = sol.cost = std::numeric_limits<double>::quiet_NaN();
}

// Solves nlp for each eps2 in turn, warm-starting from the previous optimum when enabled. The
// NLP's set-up time is charged to the first solve. After each solve the final check measures the
// profile; while it exceeds the target, `tighten` moves the violated torque rows inward by the
// measured excess and Ipopt re-solves from the last iterate (kMaxTightenings rounds at most),
// then an answer still above the tolerance is flagged.
template <class NlpT, class Tighten>
std::vector<Solution> sweepNlp(const std::string& method, NlpT& nlp, const PathProblem& problem, double setup_s,
                               const Settings& st, const char* grid_key, const std::vector<double>& eps2,
                               Tighten tighten, PrimalDual warm = {}, PrimalDual* last = nullptr,
                               const SolutionObserver& done = {}) {
  std::vector<Solution> out;
  for (double e : eps2) {
    Stopwatch w;
    nlp.clearMargins();
    nlp.setEps2(e);
    const bool warm_started = !warm.empty();
    IpoptRun run = ipopt_detail::runIpopt(nlp, st.ipopt, warm);
    Solution sol;
    fillCommon(method, nlp, run, e, sol);
    int iterations = std::max(run.iterations, 0), rounds = 0;
    bool holds = limitsHold(problem, sol);
    while (st.final_check && !holds && rounds < ipopt_detail::kMaxTightenings) {
      tighten(nlp, run, sol);
      ++rounds;
      IpoptRun again = ipopt_detail::runIpopt(nlp, st.ipopt, run.solution);
      iterations += std::max(again.iterations, 0);
      run = std::move(again);
      sol = Solution();
      fillCommon(method, nlp, run, e, sol);
      holds = limitsHold(problem, sol);
    }
    sol.iterations = iterations;
    sol.details.numbers["ipopt_iterations"] = iterations;
    sol.details.numbers["tightening_rounds"] = rounds;
    if (rounds > 0) sol.message += " (total over " + std::to_string(rounds + 1) + " solves, rows tightened)";
    if (!holds) {
      if (st.final_check) {
        flagViolation(method, problem, sol, "after " + std::to_string(rounds) + " tightening rounds");
      } else {
        std::ostringstream os;
        os << sol.message << "; final check off: limits exceeded by "
           << std::max(sol.details.numbers["checked_torque_violation"],
                       sol.details.numbers["checked_velocity_violation"])
           << " (relative) between the rows";
        sol.status = Status::kAcceptable;
        sol.message = os.str();
      }
    }
    sol.details.numbers[grid_key] = st.grid;
    if (!st.grid_name.empty()) sol.details.text["grid"] = st.grid_name;
    sol.details.numbers["warm_started"] = warm_started ? 1.0 : 0.0;
    if (last && hasProfile(sol.status)) *last = run.solution;
    if (st.ipopt.warm_start && hasProfile(run.status)) warm = run.solution;
    sol.solve_time_s = w.seconds() + setup_s;
    setup_s = 0.0;
    out.push_back(std::move(sol));
    if (done) done(out.size() - 1, out.back());
  }
  return out;
}

class IpoptPathMethod final : public Method {
 public:
  explicit IpoptPathMethod(Settings s) : s_(std::move(s)) {}
  std::string name() const override { return "ipopt"; }
  Solution solve(const PathProblem& problem, double eps2) override {
    return solveSweep(problem, {eps2}).front();
  }
  std::vector<Solution> solveSweep(const PathProblem& problem, const std::vector<double>& eps2) override {
    for (double e : eps2) checkEps2(name(), e);
    if (eps2.empty()) return {};
    Stopwatch setup;
    PathNlp nlp(problem, s_.grid, s_.torque_points, s_.path_grid);
    // The profile's samples are the grid nodes: profile interval k is NLP interval k.
    auto tighten = [&problem](PathNlp& n, const IpoptRun&, const Solution& sol) {
      std::vector<double> hi, lo;
      ipopt_detail::checkLimits(problem, sol.s, sol.sdot, ipopt_detail::kCheckSubdivisions, &hi, &lo);
      n.tighten(hi, lo);
    };
    return sweepNlp(name(), nlp, problem, setup.seconds(), s_, "grid_intervals", eps2, tighten, {}, nullptr,
                    observer());
  }

 private:
  Settings s_;
};

// Both transcriptions address every eps2 >= 0. The path-coordinate one bounds s'^2 directly
// (velocity limits, zero-inertia joints); the time-domain one does not transcribe velocity limits.
Capabilities ipoptCapabilities() {
  Capabilities c;
  c.time_limit_option = "time_limit_s";
  return c;
}

Capabilities ipoptTimeCapabilities() {
  Capabilities c = ipoptCapabilities();
  c.velocity_limits = false;
  return c;
}

// Intervals of the s-domain solve that starts `ipopt-time` (a tenth of its N = 1000 default
// run time; the collocation only needs a starting point near the optimum).
constexpr int kStartIntervals = 400;

// The starting point of `ipopt-time` at eps2: the s-domain optimum (midpoint rows, no final
// check) mapped to time. On each interval of that solution s'' = a is constant, so
// t(s), s(t), s'(t) are exact: s = s_k + v_k tau + a tau^2 / 2, s' = v_k + a tau, s'' = a.
// Empty (the NLP's own accelerate/decelerate guess is used) when the s-domain solve fails.
PrimalDual pathStart(const PathProblem& problem, const TimeNlp& tnlp, double eps2) {
  PrimalDual start;
  PathNlp pnlp(problem, kStartIntervals, ipopt_detail::TorquePoints::kMidpoint);
  pnlp.setEps2(eps2);
  IpoptSettings st;
  st.tol = 1e-8;
  st.mu_strategy = "monotone";
  st.mumps_pivot_order = 6;
  const IpoptRun run = ipopt_detail::runIpopt(pnlp, st, {});
  if (!hasProfile(run.status)) return start;
  Solution path_solution;
  pnlp.profile(run.solution.x.data(), path_solution);
  const std::vector<double>& s = path_solution.s;
  const std::vector<double>& v = path_solution.sdot;
  const size_t K = s.size() - 1;
  std::vector<double> t(K + 1, 0.0), a(K);
  for (size_t k = 0; k < K; ++k) {
    const double ds = s[k + 1] - s[k];
    a[k] = (v[k + 1] * v[k + 1] - v[k] * v[k]) / (2.0 * ds);
    t[k + 1] = t[k] + 2.0 * ds / (v[k] + v[k + 1]);
  }
  const double T = t[K];
  const int P = 2 * tnlp.segments() + 1;
  start.x.assign(static_cast<size_t>(3 * P + 1), 0.0);
  size_t k = 0;
  for (int j = 0; j < P; ++j) {
    const double tj = T * j / (P - 1);
    while (k + 1 < K && t[k + 1] <= tj) ++k;
    const double tau = std::clamp(tj - t[k], 0.0, t[k + 1] - t[k]);
    start.x[3 * j] = std::clamp(s[k] + v[k] * tau + 0.5 * a[k] * tau * tau, 0.0, problem.length());
    start.x[3 * j + 1] = std::max(v[k] + a[k] * tau, 0.0);
    start.x[3 * j + 2] = a[k];
  }
  start.x[0] = start.x[1] = 0.0;
  start.x[3 * (P - 1)] = problem.length();
  start.x[3 * (P - 1) + 1] = 0.0;
  start.x[3 * P] = T;
  start.z_l.assign(start.x.size(), 0.0);
  start.z_u.assign(start.x.size(), 0.0);
  start.lambda.assign(static_cast<size_t>(tnlp.numConstraints()), 0.0);
  return start;
}

class IpoptTimeMethod final : public Method {
 public:
  explicit IpoptTimeMethod(Settings s) : s_(std::move(s)) {}
  std::string name() const override { return "ipopt-time"; }
  Solution solve(const PathProblem& problem, double eps2) override {
    return solveSweep(problem, {eps2}).front();
  }
  std::vector<Solution> solveSweep(const PathProblem& problem, const std::vector<double>& eps2) override {
    for (double e : eps2) checkEps2(name(), e);
    if (eps2.empty()) return {};
    const ProblemAttributes attributes = attributesOf(problem);
    std::vector<Solution> out(eps2.size());
    std::vector<double> applicable;
    for (size_t k = 0; k < eps2.size(); ++k) {
      const std::string na = explainNotApplicable(name(), ipoptTimeCapabilities(), attributes, eps2[k]);
      if (na.empty()) applicable.push_back(eps2[k]);
      else out[k] = failedSolution(Status::kNotApplicable, na);
    }
    if (applicable.empty()) return out;
    Stopwatch setup;
    TimeNlp nlp(problem, s_.grid);
    auto tighten = [&problem](TimeNlp& n, const IpoptRun& run, const Solution&) {
      std::vector<double> s, sdot, hi, lo;
      std::vector<int> from;
      n.profile(run.solution.x.data(), s, sdot, &from);
      ipopt_detail::checkLimits(problem, s, sdot, ipopt_detail::kCheckSubdivisions, &hi, &lo);
      n.tighten(from, hi, lo);
    };
    PrimalDual previous;
    double setup_s = setup.seconds();
    for (size_t k = 0; k < eps2.size(); ++k) {
      if (out[k].status == Status::kNotApplicable) continue;
      const double e = eps2[k];
      // Start from the s-domain optimum at the same eps2 mapped to time, unless warm starts are
      // on and a previous optimum exists.
      Stopwatch w;
      PrimalDual start = (s_.ipopt.warm_start && !previous.empty()) ? previous : pathStart(problem, nlp, e);
      Settings one = s_;
      one.ipopt.warm_start = false;
      const bool warm = s_.ipopt.warm_start && !previous.empty();
      Solution sol = sweepNlp(name(), nlp, problem, setup_s + w.seconds(), one, "grid_segments", {e}, tighten,
                              start, &previous).front();
      sol.details.numbers["warm_started"] = warm ? 1.0 : 0.0;
      sol.details.numbers["started_from_path_solution"] = (!warm && !start.empty()) ? 1.0 : 0.0;
      setup_s = 0.0;
      out[k] = std::move(sol);
      notify(k, out[k]);
    }
    return out;
  }

 private:
  Settings s_;
};

}  // namespace

MethodInfo ipoptMethodInfo() {
  MethodInfo info;
  info.name = "ipopt";
  info.kind = MethodKind::kDirectTranscription;
  info.capabilities = ipoptCapabilities();
  info.summary =
      "Convex path-coordinate transcription (b = s'^2 on a grid in s graded towards the rest ends, "
      "exact dt per interval, torque at interval ends and midpoints) solved by Ipopt/MUMPS; sweeps "
      "warm-start";
  info.options = optionDocs(kDefaultIntervals, "number of intervals of the grid in s", true,
                            "in an eps2 sweep, start each solve from the previous optimum (primal "
                            "and dual, small initial barrier parameter)");
  info.options.push_back({"torque_at", "ends-midpoint",
                          "where the torque bound is imposed on each interval: ends-midpoint (three "
                          "rows per joint, midpoint cost), midpoint (one row: the ends exceed the "
                          "bound by O(h) and the final check flags it) or ends (two rows, "
                          "trapezoidal cost)"});
  info.options.push_back({"grid", "graded",
                          "the nodes in s: graded (spacing ~ sqrt of the distance to the nearer rest end "
                          "there, where s' ~ sqrt(s): second order in cost) or uniform (order 1.5)"});
  info.make = [](const OptionMap& o) -> std::unique_ptr<Method> {
    Settings s = readSettings(o, "ipopt", kDefaultIntervals, true);
    s.ipopt.mu_strategy = "monotone";  // see IpoptSettings::mu_strategy
    s.ipopt.mumps_pivot_order = 6;      // QAMD, see IpoptSettings::mumps_pivot_order
    s.ipopt.bound_push = 1e-6;          // the small b at the rest ends, see IpoptSettings::bound_push
    return std::make_unique<IpoptPathMethod>(std::move(s));
  };
  return info;
}

MethodInfo ipoptTimeMethodInfo() {
  MethodInfo info;
  info.name = "ipopt-time";
  info.kind = MethodKind::kDirectTranscription;
  info.capabilities = ipoptTimeCapabilities();
  info.summary =
      "Time-domain direct collocation (states s, s', control s'', free final time, "
      "Hermite-Simpson on N segments) solved by Ipopt/MUMPS; non-convex";
  info.options = optionDocs(kDefaultSegments, "number of Hermite-Simpson segments in time (at most 20000)", false,
                            "in an eps2 sweep, start each solve from the previous optimum's primal "
                            "point (off by default: it costs iterations on this non-convex NLP)");
  info.make = [](const OptionMap& o) -> std::unique_ptr<Method> {
    Settings s = readSettings(o, "ipopt-time", kDefaultSegments, false);
    s.ipopt.warm_start_duals = false;  // dual warm starts doubled the sweep's iterations
    return std::make_unique<IpoptTimeMethod>(std::move(s));
  };
  return info;
}

}  // namespace tebench
