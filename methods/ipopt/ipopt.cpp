// The `ipopt` and `ipopt-time` methods: options, sweeps with warm starts, solution assembly.
#include "methods/ipopt/ipopt.h"

#include <cmath>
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

struct Settings {
  IpoptSettings ipopt;
  int grid = 0;
  ipopt_detail::TorquePoints torque_points = ipopt_detail::TorquePoints::kMidpoint;
};

Settings readSettings(const OptionMap& options, const std::string& method, int default_grid,
                      bool default_warm) {
  OptionReader r(options, method);
  Settings s;
  s.grid = r.getInt("N", default_grid, 2, 1000000);
  s.ipopt.tol = r.getDouble("tol", kDefaultTol, 1e-14, 1.0);
  s.ipopt.max_iter = r.getInt("max_iter", kDefaultMaxIter, 0, 1000000);
  s.ipopt.time_limit_s = r.getDouble("time_limit_s", kDefaultTimeLimit, 1e-3, 1e7);
  s.ipopt.print_level = r.getInt("print_level", 0, 0, 12);
  s.ipopt.warm_start = r.getBool("warm_start", default_warm);
  s.ipopt.derivative_test =
      r.getString("derivative_test", "none", {"none", "first-order", "second-order"});
  if (method == "ipopt")
    s.torque_points = r.getString("torque_at", "midpoint", {"midpoint", "ends"}) == "ends"
                          ? ipopt_detail::TorquePoints::kEnds
                          : ipopt_detail::TorquePoints::kMidpoint;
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
  d.numbers["nlp_variables"] = nlp.numVariables();
  d.numbers["nlp_constraints"] = nlp.numConstraints();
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

// Solves nlp for each eps2 in turn, warm-starting from the previous optimum when enabled. The
// NLP's set-up time is charged to the first solve.
template <class NlpT>
std::vector<Solution> sweepNlp(const std::string& method, NlpT& nlp, double setup_s, const Settings& st,
                               const char* grid_key, const std::vector<double>& eps2) {
  std::vector<Solution> out;
  PrimalDual warm;
  for (double e : eps2) {
    Stopwatch w;
    nlp.setEps2(e);
    const IpoptRun run = ipopt_detail::runIpopt(nlp, st.ipopt, warm);
    Solution sol;
    fillCommon(method, nlp, run, e, sol);
    sol.details.numbers[grid_key] = st.grid;
    sol.details.numbers["warm_started"] = warm.empty() ? 0.0 : 1.0;
    if (st.ipopt.warm_start && hasProfile(run.status)) warm = run.solution;
    sol.solve_time_s = w.seconds() + setup_s;
    setup_s = 0.0;
    out.push_back(std::move(sol));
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
    PathNlp nlp(problem, s_.grid, s_.torque_points);
    return sweepNlp(name(), nlp, setup.seconds(), s_, "grid_intervals", eps2);
  }

 private:
  Settings s_;
};

class IpoptTimeMethod final : public Method {
 public:
  explicit IpoptTimeMethod(Settings s) : s_(std::move(s)) {}
  std::string name() const override { return "ipopt-time"; }
  Solution solve(const PathProblem& problem, double eps2) override {
    return solveSweep(problem, {eps2}).front();
  }
  std::vector<Solution> solveSweep(const PathProblem& problem, const std::vector<double>& eps2) override {
    for (double e : eps2) checkEps2(name(), e);
    std::vector<Solution> out;
    if (problem.limits().velocity_max.size() != 0) {
      for (size_t i = 0; i < eps2.size(); ++i)
        out.push_back(failedSolution(Status::kNotApplicable,
                                     "ipopt-time: velocity limits are not transcribed (use ipopt)"));
      return out;
    }
    if (eps2.empty()) return {};
    Stopwatch setup;
    TimeNlp nlp(problem, s_.grid);
    return sweepNlp(name(), nlp, setup.seconds(), s_, "grid_segments", eps2);
  }

 private:
  Settings s_;
};

}  // namespace

MethodInfo ipoptMethodInfo() {
  MethodInfo info;
  info.name = "ipopt";
  info.summary =
      "Convex path-coordinate transcription (b = s'^2 on a uniform grid in s, exact dt per "
      "interval, torque at interval midpoints or ends) solved by Ipopt/MUMPS; sweeps warm-start";
  info.options = optionDocs(kDefaultIntervals, "number of intervals of the grid in s", true,
                            "in an eps2 sweep, start each solve from the previous optimum (primal "
                            "and dual, small initial barrier parameter)");
  info.options.push_back({"torque_at", "midpoint",
                          "where the torque is taken on each interval: midpoint (one row per "
                          "joint, second order in cost) or ends (two rows, bounds hold at every "
                          "node, first order in cost on saturated arcs)"});
  info.make = [](const OptionMap& o) -> std::unique_ptr<Method> {
    Settings s = readSettings(o, "ipopt", kDefaultIntervals, true);
    s.ipopt.mu_strategy = "monotone";  // see IpoptSettings::mu_strategy
    s.ipopt.mumps_pivot_order = 6;      // QAMD, see IpoptSettings::mumps_pivot_order
    return std::make_unique<IpoptPathMethod>(std::move(s));
  };
  return info;
}

MethodInfo ipoptTimeMethodInfo() {
  MethodInfo info;
  info.name = "ipopt-time";
  info.summary =
      "Time-domain direct collocation (states s, s', control s'', free final time, "
      "Hermite-Simpson on N segments) solved by Ipopt/MUMPS; non-convex";
  info.options = optionDocs(kDefaultSegments, "number of Hermite-Simpson segments in time", false,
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
