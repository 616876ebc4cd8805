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
  bool row_screening = true;  // `ipopt` only
  bool coarse_start = true;   // `ipopt` only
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
    s.row_screening = r.getBool("row_screening", true);
    s.coarse_start = r.getBool("coarse_start", true);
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
      ipopt_detail::checkLimits(problem, sol, ipopt_detail::kCheckSubdivisions);
  sol.details.numbers["checked_torque_violation"] = c.torque;
  sol.details.numbers["checked_velocity_violation"] = c.velocity;
  return c.worst() <= ipopt_detail::kCheckTarget;
}

// Turns an answer that failed the final check into a flagged one without a profile.
void flagViolation(const std::string& method, const PathProblem& problem, Solution& sol,
                   const std::string& why) {
  const ipopt_detail::LimitCheck c =
      ipopt_detail::checkLimits(problem, sol, ipopt_detail::kCheckSubdivisions);
  std::ostringstream os;
  // The joint and s of each excess only where there is one (as finalCheck names them).
  os << method << ": the optimum of the transcription exceeds the limits by " << c.worst() << " (relative; torque "
     << c.torque;
  if (c.torque_joint >= 0) os << " on joint " << c.torque_joint + 1 << " at s = " << c.torque_s;
  os << ", velocity " << c.velocity;
  if (c.velocity_joint >= 0) os << " on joint " << c.velocity_joint + 1 << " at s = " << c.velocity_s;
  os << ") " << why << "; tolerance " << ipopt_detail::kFeasibilityTol << " (" << sol.message << ")";
  sol.status = Status::kNumericalFailure;
  sol.message = os.str();
  sol.s.clear();
  sol.sdot.clear();
  sol.sddot.clear();
  sol.sddot_breaks.clear();
  sol.motion_time = sol.cost = std::numeric_limits<double>::quiet_NaN();
}

// Solves nlp for each eps2 in turn, warm-starting from the previous optimum when enabled. The
// NLP's set-up time is charged to the first solve. After each solve the final check measures the
// profile; while it exceeds the target, `tighten` moves the violated torque rows inward by the
// measured excess and Ipopt re-solves from the last iterate (kMaxTightenings rounds at most),
// then an answer still above the tolerance is flagged.
// `run(nlp, settings, start)` solves nlp (ipopt_detail::runIpopt, or `ipopt`'s screened solve);
// `prepare(nlp, warm, extra)` is called before each eps2's first solve and returns its starting
// point (`warm`, or one it computed with `extra` Ipopt iterations).
template <class NlpT, class Tighten, class Run, class Prepare>
std::vector<Solution> sweepNlp(const std::string& method, NlpT& nlp, const PathProblem& problem, double setup_s,
                               const Settings& st, const char* grid_key, const std::vector<double>& eps2,
                               Tighten tighten, Run run_nlp, Prepare prepare, PrimalDual warm = {},
                               PrimalDual* last = nullptr, const SolutionObserver& done = {},
                               IpoptRun* first = nullptr) {
  std::vector<Solution> out;
  for (double e : eps2) {
    Stopwatch w;
    nlp.clearMargins();
    nlp.setEps2(e);
    const bool warm_started = !warm.empty();
    int start_iterations = 0;
    // `first`: the first eps2's solve, already done by the caller on this nlp.
    IpoptRun run = first ? std::move(*first) : run_nlp(nlp, st.ipopt, prepare(nlp, warm, start_iterations));
    first = nullptr;
    Solution sol;
    fillCommon(method, nlp, run, e, sol);
    int iterations = std::max(run.iterations, 0) + start_iterations, rounds = 0;
    bool holds = limitsHold(problem, sol);
    while (st.final_check && !holds && rounds < ipopt_detail::kMaxTightenings) {
      tighten(nlp, run, sol);
      ++rounds;
      // The same NLP with moved bounds: the last primal-dual point is a close start (ipopt-time
      // warm-starts only the primal point across eps2, IpoptSettings::warm_start_duals).
      IpoptSettings again_st = st.ipopt;
      again_st.warm_start_duals = true;
      IpoptRun again = run_nlp(nlp, again_st, run.solution);
      iterations += std::max(again.iterations, 0);
      run = std::move(again);
      sol = Solution();
      fillCommon(method, nlp, run, e, sol);
      holds = limitsHold(problem, sol);
    }
    sol.iterations = iterations;
    sol.details.numbers["ipopt_iterations"] = iterations;
    if (start_iterations > 0) sol.details.numbers["start_iterations"] = start_iterations;
    sol.details.numbers["tightening_rounds"] = rounds;
    if (rounds > 0) sol.message += " (total over " + std::to_string(rounds + 1) + " solves, rows tightened)";
    // The rounds aim at kCheckTarget (half the tolerance); an answer they leave between the target
    // and the tolerance is feasible as the evaluator judges it (the check samples twice as densely)
    // and is kept: flagging it turned puma560-tool-line at eps2 = 0 (7.4e-7 after 6 rounds) into a
    // failure.
    const double checked = std::max(sol.details.numbers["checked_torque_violation"],
                                    sol.details.numbers["checked_velocity_violation"]);
    if (!holds && !(st.final_check && checked <= ipopt_detail::kFeasibilityTol)) {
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

// Row screening of `ipopt` (docs/method-ipopt.md, "Speed at accuracy"): Ipopt sees only the torque
// rows within kScreenMargin of a bound (relative to the limit range) at the starting point; after
// each solve the disabled rows near a bound at the optimum are enabled and Ipopt re-solves from
// it, until none is left (the optimum is then that of all rows), at most kMaxScreenRounds rounds
// before all rows are enabled.
constexpr double kScreenMargin = 0.05;
constexpr int kMaxScreenRounds = 4;

// One solve of the path NLP with screening; `start` and the result carry multipliers of the full
// row set. A failed solve on a subset is repeated with all rows from `start`.
IpoptRun screenedRun(PathNlp& nlp, const IpoptSettings& st, const PrimalDual& start) {
  auto toIpopt = [&nlp](const PrimalDual& full) {
    PrimalDual w = full;
    if (!w.empty()) w.lambda = nlp.compress(full.lambda);
    return w;
  };
  int iterations = 0;
  PrimalDual from = start;
  IpoptSettings s = st;
  for (int round = 1;; ++round) {
    const bool all = nlp.numConstraints() == nlp.fullRows();
    IpoptRun run = ipopt_detail::runIpopt(nlp, s, toIpopt(from));
    iterations += std::max(run.iterations, 0);
    run.iterations = iterations;
    if (!run.solution.x.empty()) run.solution.lambda = nlp.expand(run.solution.lambda);
    if (all) return run;
    if (!hasProfile(run.status)) {
      nlp.enableAllRows();
      from = start;
      s = st;
      continue;
    }
    if (nlp.enableViolatedRows(run.solution.x.data(), kScreenMargin) == 0) return run;
    if (round >= kMaxScreenRounds) nlp.enableAllRows();
    // The same NLP with more rows: its last primal-dual point is a close start.
    from = run.solution;
    s.warm_start_duals = true;
  }
}

// The rows Ipopt starts with: all at eps2 = 0 (time alone is unbounded without them, and a bound
// is active at every s there) or with screening off; else those near a bound at the starting
// point (`start`, or the NLP's own initial point).
void selectRows(PathNlp& n, const PrimalDual& start, bool screening, const std::vector<int>* keep = nullptr) {
  if (!screening || n.eps2() == 0.0) {
    n.enableAllRows();
    return;
  }
  std::vector<double> x(static_cast<size_t>(n.numVariables()));
  if (start.empty()) n.initialPoint(x.data());
  else x = start.x;
  n.enableNearRows(x.data(), kScreenMargin, keep);
}

// The coarse start of a cold `ipopt` solve at eps2 > 0 (docs/method-ipopt.md, "Speed at accuracy"):
// the same transcription on kCoarseIntervals intervals of the same kind of grid, solved to
// kCoarseTol, its b = s'^2 interpolated linearly in s onto the fine nodes (inside their bounds),
// multipliers zero. Ipopt then starts there with a small barrier parameter (warm_start_init_point)
// and needs a third of a cold start's iterations (two-link-line, N = 600: 5 against 17). Empty
// when the coarse solve fails (the fine one then starts cold); `iterations` gets its count.
// `keep` receives the fine rows to enable besides those near a bound at the start: the rows of
// every joint whose coarse rows are near a bound on the fine interval's coarse interval or its
// neighbours (the arcs where a bound is active, widened by a coarse interval for the shift of
// their ends under refinement).
constexpr int kCoarseIntervals = 40;
constexpr int kCoarseMinRatio = 4;  // only from N = 160: below, the coarse solve costs about as much
constexpr double kCoarseTol = 1e-4;  // the start needs ~1e-3 in b; 1e-6 took one more coarse iteration

PrimalDual coarseStart(const PathProblem& problem, const PathNlp& fine, const Settings& st, int& iterations,
                       std::vector<int>& keep) {
  PathNlp coarse(problem, ipopt_detail::pathGrid(problem.length(), kCoarseIntervals, st.path_grid), st.torque_points);
  coarse.setEps2(fine.eps2());
  selectRows(coarse, {}, st.row_screening);
  IpoptSettings cs = st.ipopt;
  cs.tol = std::max(cs.tol, kCoarseTol);
  const IpoptRun run = screenedRun(coarse, cs, {});
  iterations = std::max(run.iterations, 0);
  PrimalDual start;
  if (!hasProfile(run.status)) return start;
  const int nv = fine.numVariables();
  std::vector<double> xl(static_cast<size_t>(nv)), xu(xl.size()), gl(static_cast<size_t>(fine.numConstraints())),
      gu(gl.size());
  fine.bounds(xl.data(), xu.data(), gl.data(), gu.data());
  const std::vector<double>& sc = coarse.nodes();
  const std::vector<double>& sf = fine.nodes();
  auto bc = [&run, &sc](size_t k) { return k == 0 || k + 1 == sc.size() ? 0.0 : run.solution.x[k - 1]; };
  start.x.resize(static_cast<size_t>(nv));
  size_t j = 0;
  for (int k = 1; k <= nv; ++k) {
    const double s = sf[static_cast<size_t>(k)];
    while (j + 2 < sc.size() && sc[j + 1] < s) ++j;
    const double th = std::clamp((s - sc[j]) / (sc[j + 1] - sc[j]), 0.0, 1.0);
    const double b = (1.0 - th) * bc(j) + th * bc(j + 1);
    const size_t v = static_cast<size_t>(k - 1);
    start.x[v] = std::clamp(b, xl[v], xu[v]);
  }
  start.z_l.assign(start.x.size(), 0.0);
  start.z_u.assign(start.x.size(), 0.0);
  start.lambda.assign(static_cast<size_t>(fine.fullRows()), 0.0);
  keep.clear();
  const std::vector<char> near = coarse.nearIntervals(run.solution.x.data(), kScreenMargin);
  const int n = fine.dof(), E = fine.pointsPerInterval(), Nc = coarse.intervals();
  j = 0;
  for (int k = 0; k < fine.intervals(); ++k) {
    const double mid = 0.5 * (sf[static_cast<size_t>(k)] + sf[static_cast<size_t>(k) + 1]);
    while (j + 2 < sc.size() && sc[j + 1] < mid) ++j;
    for (int i = 0; i < n; ++i) {
      bool on = false;
      for (int c = std::max(static_cast<int>(j) - 1, 0); c <= std::min(static_cast<int>(j) + 1, Nc - 1); ++c)
        on = on || near[static_cast<size_t>(c * n + i)];
      if (on)
        for (int e = 0; e < E; ++e) keep.push_back((E * k + e) * n + i);
    }
  }
  return start;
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
    const Settings& st = s_;
    auto prepare = [&problem, &st](PathNlp& n, const PrimalDual& warm, int& extra) {
      PrimalDual start = warm;
      std::vector<int> keep;
      if (start.empty() && st.coarse_start && n.eps2() > 0.0 && n.intervals() >= kCoarseMinRatio * kCoarseIntervals)
        start = coarseStart(problem, n, st, extra, keep);
      selectRows(n, start, st.row_screening, &keep);
      return start;
    };
    return sweepNlp(name(), nlp, problem, setup.seconds(), s_, "grid_intervals", eps2, tighten, screenedRun, prepare,
                    {}, nullptr, observer());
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

// Intervals of the s-domain solve that starts `ipopt-time`: the collocation only needs a starting
// point near the optimum. 400 gave the same answers on random seeds 0-29 at N = 30 and cost ~40 %
// more CPU per answer.
constexpr int kStartIntervals = 100;

// The s-domain optimum that starts `ipopt-time` at eps2 (midpoint rows, no final check): its
// samples s_k, s'_k, the constant s'' = a_k of each interval and the sample times t_k (exact for
// constant s''). Empty when the s-domain solve fails.
struct PathStart {
  std::vector<double> s, v, a, t;
  bool empty() const { return s.empty(); }
};

PathStart pathStartProfile(const PathProblem& problem, double eps2) {
  PathStart p;
  PathNlp pnlp(problem, kStartIntervals, ipopt_detail::TorquePoints::kMidpoint);
  pnlp.setEps2(eps2);
  IpoptSettings st;
  st.tol = 1e-8;
  st.mu_strategy = "monotone";
  st.mumps_pivot_order = 6;
  const IpoptRun run = ipopt_detail::runIpopt(pnlp, st, {});
  if (!hasProfile(run.status)) return p;
  Solution path_solution;
  pnlp.profile(run.solution.x.data(), path_solution);
  p.s = path_solution.s;
  p.v = path_solution.sdot;
  const size_t K = p.s.size() - 1;
  p.t.assign(K + 1, 0.0);
  p.a.assign(K, 0.0);
  for (size_t k = 0; k < K; ++k) {
    const double ds = p.s[k + 1] - p.s[k];
    p.a[k] = (p.v[k + 1] * p.v[k + 1] - p.v[k] * p.v[k]) / (2.0 * ds);
    p.t[k + 1] = p.t[k] + 2.0 * ds / (p.v[k] + p.v[k + 1]);
  }
  return p;
}

// That profile mapped to the collocation times t_j of `tnlp` (T the s-domain motion time): on
// each interval s = s_k + v_k tau + a tau^2 / 2, s' = v_k + a tau, s'' = a, tau = t - t_k.
PrimalDual pathStart(const PathProblem& problem, const TimeNlp& tnlp, const PathStart& p) {
  PrimalDual start;
  if (p.empty()) return start;
  const std::vector<double>&s = p.s, &v = p.v, &a = p.a, &t = p.t;
  const size_t K = s.size() - 1;
  const double T = t[K];
  const int P = 2 * tnlp.segments() + 1;
  start.x.assign(static_cast<size_t>(3 * P + 1), 0.0);
  size_t k = 0;
  for (int j = 0; j < P; ++j) {
    const double tj = T * tnlp.pointTime(j);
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

// Where the profile, read as the evaluator reads it, is at rest inside the path ("" if nowhere):
// an interior sample with s' = 0, a rest end that the reading never leaves (s'' of the wrong
// sign there), or b <= 0 between samples (the cubic reading undershooting), sampled at the final
// check's points. The evaluator cannot time such a profile; the collocation only produces one
// when an interior point's s' sits at its bound 0.
std::string restInside(const Solution& sol) {
  const std::vector<ProfileInterval> r = readProfile(sol);
  std::ostringstream os;
  for (size_t k = 0; k < r.size(); ++k) {
    const ProfileInterval& q = r[k];
    const bool first = k == 0, last = k + 1 == r.size();
    if ((!first && !(q.b0 > 0.0)) || (first && !(q.d0 > 0.0))) {
      os << "s' = 0 at s = " << q.s0 << (first ? " with s'' <= 0 on its right" : "");
      return os.str();
    }
    if (last && !(q.d1 < 0.0) && !(q.b1 > 0.0)) {
      os << "s' = 0 at s = " << q.s1 << " with s'' >= 0 on its left";
      return os.str();
    }
    for (int j = 1; j < ipopt_detail::kCheckSubdivisions; ++j) {
      const double x = q.h * j / ipopt_detail::kCheckSubdivisions;
      if (!(q.b(x) > 0.0)) {
        os << "b = s'^2 = " << q.b(x) << " at s = " << q.s0 + x << " between samples";
        return os.str();
      }
    }
  }
  return "";
}

// Mesh refinement of `ipopt-time` (docs/method-ipopt.md, "Mesh refinement"): after a solve, every
// segment under a profile interval whose measured excess is above kRefineExcess (relative) is
// split in two, and the NLP is re-solved on the finer mesh from the solution interpolated onto
// it, at most kMaxRefinements times. What the refinement leaves is removed by the row tightening.
// The large excesses sit on the segments that straddle a switch of s'' (the collocation's
// polynomial cannot follow the jump; up to ~50 % at N = 30); the smooth arcs' O(h^4) excess stays
// below 1e-3 and is cheaper to tighten than to refine. Each round halves the straddling segments,
// so a switch's excess falls by about half a round; 6 rounds (3 before): random regression seed
// 1378 (planar3r-spline, N = 30) still had excesses above 1e-3 on 70 segments after 3 rounds, and
// the tightening that removed them (6 more solves) cost 2.6 % above the optimum; after 6 rounds
// (91 segments) 3 tightening rounds leave 0.05 %, in a quarter of the solve time.
constexpr double kRefineExcess = 1e-3;
constexpr int kMaxRefinements = 6;

// The segments to split: those under a profile interval (points from[q] .. from[q + 1]) whose
// excess exceeds kRefineExcess. Empty when none.
std::vector<bool> segmentsToSplit(const PathProblem& problem, const TimeNlp& nlp, const std::vector<double>& x) {
  Solution sol;
  nlp.profile(x.data(), sol);
  std::vector<double> s, sdot;
  std::vector<int> from;
  nlp.profile(x.data(), s, sdot, &from);
  std::vector<IntervalPeak> peaks;
  checkLimits(problem, readProfile(sol), CheckDensity{ipopt_detail::kCheckSubdivisions, 0}, nullptr, nullptr, &peaks);
  std::vector<bool> split(static_cast<size_t>(nlp.segments()), false);
  bool any = false;
  for (const IntervalPeak& p : peaks) {
    if (!(p.excess > kRefineExcess) || p.interval + 1 >= from.size()) continue;
    const int k0 = from[p.interval] / 2, k1 = std::max(k0, (from[p.interval + 1] - 1) / 2);
    for (int k = k0; k <= k1 && k < nlp.segments(); ++k) split[static_cast<size_t>(k)] = any = true;
  }
  if (!any) split.clear();
  return split;
}

// The fractions with every marked segment halved, and x (on `nlp`) interpolated onto the new
// mesh as the primal part of `start` (the caller sizes the multipliers): a split segment's old
// midpoint becomes a node, its new midpoints (at 1/4 and 3/4) take the segment's collocation
// polynomials (s and s' cubic Hermite, s'' quadratic).
std::vector<double> refine(const TimeNlp& nlp, const std::vector<bool>& split, const std::vector<double>& x,
                           PrimalDual& start) {
  std::vector<double> fr;
  std::vector<double> nx;
  auto push = [&nx](double s, double v, double u) { nx.push_back(s), nx.push_back(v), nx.push_back(u); };
  const double T = nlp.motionTime(x.data());
  push(x[0], x[1], x[2]);
  for (int k = 0; k < nlp.segments(); ++k) {
    const double* a = x.data() + 3 * (2 * k);
    const double *m = a + 3, *c = a + 6;
    const double f = nlp.fractions()[static_cast<size_t>(k)];
    if (!split[static_cast<size_t>(k)]) {
      fr.push_back(f);
      push(m[0], m[1], m[2]);
      push(c[0], c[1], c[2]);
      continue;
    }
    const double h = f * T;
    auto herm = [h](double y0, double d0, double y1, double d1, double th) {
      const double u = 1.0 - th;
      return u * u * (1.0 + 2.0 * th) * y0 + th * u * u * h * d0 + th * th * (3.0 - 2.0 * th) * y1 - th * th * u * h * d1;
    };
    auto quad = [](double u0, double um, double u1, double th) {
      return u0 * (1.0 - th) * (1.0 - 2.0 * th) + um * 4.0 * th * (1.0 - th) + u1 * th * (2.0 * th - 1.0);
    };
    for (double th : {0.25, 0.75}) {
      push(herm(a[0], a[1], c[0], c[1], th), std::max(herm(a[1], a[2], c[1], c[2], th), 0.0), quad(a[2], m[2], c[2], th));
      if (th == 0.25) push(m[0], m[1], m[2]);
    }
    push(c[0], c[1], c[2]);
    fr.push_back(0.5 * f);
    fr.push_back(0.5 * f);
  }
  nx.push_back(T);
  start.x = std::move(nx);
  start.z_l.assign(start.x.size(), 0.0);
  start.z_u.assign(start.x.size(), 0.0);
  return fr;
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
    std::vector<double> fractions(static_cast<size_t>(s_.grid), 1.0 / s_.grid);
    // The solution's samples are the collocation points `from` (points that do not advance in s
    // dropped): profile interval q spans points from[q] .. from[q + 1].
    auto tighten = [&problem](TimeNlp& n, const IpoptRun& run, const Solution& sol) {
      std::vector<double> s, sdot, hi, lo;
      std::vector<int> from;
      n.profile(run.solution.x.data(), s, sdot, &from);
      ipopt_detail::checkLimits(problem, sol, ipopt_detail::kCheckSubdivisions, &hi, &lo);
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
      const bool warm = s_.ipopt.warm_start && !previous.empty();
      if (!warm) fractions.assign(static_cast<size_t>(s_.grid), 1.0 / s_.grid);
      auto nlp = std::make_unique<TimeNlp>(problem, fractions);
      nlp->setEps2(e);
      PrimalDual start = warm ? previous : pathStart(problem, *nlp, pathStartProfile(problem, e));
      Settings one = s_;
      one.ipopt.warm_start = false;
      // Mesh refinement (none with final_check = false: the transcription's own optimum on the
      // uniform mesh).
      IpoptRun run = ipopt_detail::runIpopt(*nlp, one.ipopt, start);
      int refinements = 0, refine_iterations = 0;
      while (s_.final_check && refinements < kMaxRefinements && hasProfile(run.status)) {
        const std::vector<bool> split = segmentsToSplit(problem, *nlp, run.solution.x);
        if (split.empty()) break;
        PrimalDual next;
        fractions = refine(*nlp, split, run.solution.x, next);
        refine_iterations += std::max(run.iterations, 0);
        ++refinements;
        nlp = std::make_unique<TimeNlp>(problem, fractions);
        nlp->setEps2(e);
        next.lambda.assign(static_cast<size_t>(nlp->numConstraints()), 0.0);
        run = ipopt_detail::runIpopt(*nlp, one.ipopt, next);
      }
      auto run_nlp = [](TimeNlp& n, const IpoptSettings& st, const PrimalDual& from) {
        return ipopt_detail::runIpopt(n, st, from);
      };
      Solution sol = sweepNlp(name(), *nlp, problem, setup_s + w.seconds(), one, "grid_segments", {e}, tighten,
                              run_nlp, [](TimeNlp&, const PrimalDual& from, int&) { return from; }, start, &previous, {},
                              &run)
                         .front();
      sol.iterations += refine_iterations;
      sol.details.numbers["ipopt_iterations"] = sol.iterations;
      sol.details.numbers["refinement_rounds"] = refinements;
      sol.details.numbers["grid_segments"] = nlp->segments();
      sol.details.numbers["warm_started"] = warm ? 1.0 : 0.0;
      sol.details.numbers["started_from_path_solution"] = (!warm && !start.empty()) ? 1.0 : 0.0;
      if (hasProfile(sol.status)) {
        const std::string stop = restInside(sol);
        if (!stop.empty()) {
          sol.status = Status::kNumericalFailure;
          sol.message = name() + ": the optimum of the transcription stops inside the path (" + stop +
                        "): no profile the evaluator can time (" + sol.message + ")";
          sol.s.clear(), sol.sdot.clear(), sol.sddot.clear();
          sol.motion_time = sol.cost = std::numeric_limits<double>::quiet_NaN();
        }
      }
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
  info.options.push_back({"row_screening", "true",
                          "hand Ipopt only the torque rows near a bound (at the start, then at each "
                          "optimum until every other row holds with a margin): the same optimum, a "
                          "smaller KKT system; false: all rows in every solve"});
  info.options.push_back({"coarse_start", "true",
                          "start a cold solve at eps2 > 0 (N >= 160) from the solution on 40 intervals, "
                          "interpolated, with a small barrier parameter; false: Ipopt's cold start"});
  info.make = [](const OptionMap& o) -> std::unique_ptr<Method> {
    Settings s = readSettings(o, "ipopt", kDefaultIntervals, true);
    s.ipopt.mu_strategy = "monotone";  // see IpoptSettings::mu_strategy
    s.ipopt.mumps_pivot_order = 6;      // QAMD, see IpoptSettings::mumps_pivot_order
    s.ipopt.mumps_mem_percent = 100;    // see IpoptSettings::mumps_mem_percent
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
    // On joint splines m', c', g' jump at the knots and the NLP is not smooth where a point sits on
    // one: Ipopt then cycles with the dual infeasibility stalled (planar3r-csv-spline, eps2 = 1e-3:
    // 6.5e-3, objective changing by 2e-6 relative, 3000 iterations). Such a stall ends as
    // `acceptable` after 15 iterates that are feasible to 1e-8 with the objective still to 1e-5;
    // the final check then measures the profile as for any answer.
    s.ipopt.acceptable_tol = 1e-2;
    s.ipopt.acceptable_constr_viol_tol = 1e-8;
    s.ipopt.acceptable_compl_inf_tol = 1e-6;
    s.ipopt.acceptable_obj_change_tol = 1e-5;
    return std::make_unique<IpoptTimeMethod>(std::move(s));
  };
  return info;
}

}  // namespace tebench
