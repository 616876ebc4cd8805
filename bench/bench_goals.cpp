// The speed goals of issue 17 ("speed at accuracy"), each measured at a stated accuracy against
// the stored reference of its problem (problems/catalogue/<name>.reference.json) and compared
// with its target, in one run: a table after the benchmarks says, goal by goal, the median time,
// the target, their ratio, the accuracy reached and whether the goal is met. The external peer
// is the original TOPP-RA C++ library, measured once on this machine kind on two-link-line (not
// a Debian package, so not rebuilt here): 0.97 ms per full call at N = 1000 (error 4.8e-4),
// 12.3 ms at N = 10000 (4.9e-5), >= 1.35 s for 1e-6 (docs/benchmarks.md, "Goals").
//
//   build/bench/bench_goals --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//
// Times are wall clock of one solve (dp: of its threads together, as a user waits for it). The
// goal table uses the median over the repetitions when there are several.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "harness/evaluator.h"
#include "harness/reference.h"
#include "harness/registry.h"
#include "problems/problem_file.h"

namespace {

using tebench::OptionMap;
using tebench::PathProblem;
using tebench::Solution;

constexpr double kToppraN1000_s = 0.97e-3;  // TOPP-RA full call at N = 1000, two-link-line

struct Goal {
  std::string text;    // what is asked, in words
  double target_s;     // the time goal (for a speed-up goal: the speed-up asked)
  double accuracy;     // the largest relative error allowed against the reference (NaN: none)
  bool speedup = false;
};

// Per benchmark: the goal it measures and what the run found.
struct Outcome {
  Goal goal;
  std::vector<double> times;  // seconds per solve, one per repetition
  double error = NAN;         // relative error against the reference (cost or, at eps2 = 0, time)
  double violation = NAN;
  std::string note;
};
std::map<std::string, Outcome>& outcomes() {
  static std::map<std::string, Outcome> o;
  return o;
}

const PathProblem& problem(const std::string& name) {
  static std::map<std::string, std::unique_ptr<PathProblem>> cache;
  auto& p = cache[name];
  if (!p) p = std::make_unique<PathProblem>(tebench::loadProblem(name));
  return *p;
}

// |J / J_ref - 1| at eps2 > 0, |T / T_ref - 1| at eps2 = 0 (where J = T), from the shared evaluator.
double errorAgainstReference(const std::string& name, double eps2, const Solution& sol, double* violation) {
  const PathProblem& p = problem(name);
  const auto refs = tebench::loadReferences(tebench::referenceFileFor(tebench::problemFileOf(name)));
  const tebench::ReferenceValue* r = refs.find(eps2);
  const tebench::Metrics m = tebench::evaluate(p, sol, eps2);
  if (violation) *violation = m.valid ? std::max(m.max_torque_violation, m.max_velocity_violation) : NAN;
  if (!r || !m.valid) return NAN;
  return eps2 == 0.0 ? std::abs(m.motion_time / r->motion_time - 1.0) : std::abs(m.cost / r->cost - 1.0);
}

// One timed solve of `method` with `options` on (name, eps2); `prepare` may replace the options
// before timing (pmp's warm start needs the converged lambda1(0)).
void solveGoal(benchmark::State& state, const std::string& key, const std::string& method, OptionMap options,
               const std::string& name, double eps2) {
  const PathProblem& p = problem(name);
  std::unique_ptr<tebench::Method> m;
  try {
    m = tebench::findMethod(method).make(options);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  Solution sol;
  for (auto _ : state) {
    sol = m->solve(p, eps2);
    benchmark::DoNotOptimize(sol.status);
  }
  Outcome& o = outcomes()[key];
  if (!tebench::hasProfile(sol.status)) {
    o.note = std::string(tebench::toString(sol.status)) + ": " + sol.message;
    state.SkipWithError(o.note.c_str());
    return;
  }
  o.error = errorAgainstReference(name, eps2, sol, &o.violation);
  state.counters["error"] = o.error;
  state.counters["violation"] = o.violation;
}

// pmp's converged lambda1(0) at eps2 (its warm start for one more solve at the same eps2, the
// per-eps2 cost of a continuation whose previous value is close).
std::string pmpLambda(const std::string& name, double eps2) {
  const Solution s = tebench::findMethod("pmp").make({})->solve(problem(name), eps2);
  const auto it = s.details.numbers.find("lambda1_0");
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", it == s.details.numbers.end() ? NAN : it->second);
  return buf;
}

class GoalReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const auto& r : runs) {
      // One time per repetition, or the median aggregate when only aggregates are reported.
      const bool median = r.run_type == Run::RT_Aggregate && r.aggregate_name == "median";
      if (r.error_occurred || (r.run_type != Run::RT_Iteration && !median)) continue;
      auto it = outcomes().find(r.run_name.function_name);
      if (it != outcomes().end())
        it->second.times.push_back(r.GetAdjustedRealTime() / benchmark::GetTimeUnitMultiplier(r.time_unit));
    }
  }
};

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void printGoals() {
  std::printf("\nGoals (issue 17), medians of this run; error: relative, against the stored reference\n");
  std::printf("%-44s %12s %12s %8s %10s %10s  %s\n", "benchmark", "median", "target", "ratio", "error", "violation",
              "met?");
  auto at = [](const std::string& k) -> const Outcome* {
    auto it = outcomes().find(k);
    return it == outcomes().end() || it->second.times.empty() ? nullptr : &it->second;
  };
  for (const auto& [key, o] : outcomes()) {
    if (o.goal.speedup || !std::isfinite(o.goal.target_s)) continue;
    const double t = median(o.times);
    if (!std::isfinite(t)) {
      std::printf("%-44s %12s %12.4g %8s %10s %10s  no (%s)\n", key.c_str(), "-", o.goal.target_s, "-", "-", "-",
                  o.note.empty() ? "not run" : o.note.c_str());
      continue;
    }
    const bool accurate = std::isnan(o.goal.accuracy) || (std::isfinite(o.error) && o.error <= o.goal.accuracy);
    const bool feasible = !(o.violation > 1e-6);
    const bool met = t <= o.goal.target_s && accurate && feasible;
    std::printf("%-44s %10.4g s %10.4g s %8.2f %10.2g %10.2g  %s  (%s)\n", key.c_str(), t, o.goal.target_s,
                t / o.goal.target_s, o.error, o.violation, met ? "yes" : "NO", o.goal.text.c_str());
  }
  // Time to accuracy of ipopt per grid: the fastest feasible row within its accuracy.
  for (const std::string grid : {"graded", "uniform"}) {
    const std::string prefix = "ipopt/two-link-line/eps2:1e-3/grid:" + grid + "/";
    std::string best;
    double best_t = INFINITY;
    for (const auto& [key, o] : outcomes()) {
      if (key.rfind(prefix, 0) != 0 || o.times.empty()) continue;
      const double t = median(o.times);
      if (std::isfinite(o.error) && o.error <= o.goal.accuracy && !(o.violation > 1e-6) && t < best_t) {
        best_t = t;
        best = key;
      }
    }
    if (best.empty()) std::printf("ipopt time to 1e-6, %s grid: no row reached it\n", grid.c_str());
    else std::printf("ipopt time to 1e-6, %s grid: %.4g s (%s)\n", grid.c_str(), best_t, best.c_str());
  }
  // Speed-up goals: the ratio of a 1-thread to a 2-thread median of the same solve.
  for (const auto& [key, o] : outcomes()) {
    if (!o.goal.speedup) continue;
    const Outcome* one = at(key + "/threads:1");
    const Outcome* two = at(key + "/threads:2");
    if (!one || !two) {
      std::printf("%-44s speed-up not measured\n", key.c_str());
      continue;
    }
    const double s = median(one->times) / median(two->times);
    std::printf("%-44s speed-up %.2f on 2 threads, target %.2f: %s  (%s)\n", key.c_str(), s, o.goal.target_s,
                s >= o.goal.target_s ? "yes" : "NO", o.goal.text.c_str());
  }
}

void add(const std::string& key, const Goal& goal, const std::string& method, const OptionMap& options,
         const std::string& name, double eps2, benchmark::TimeUnit unit = benchmark::kMillisecond) {
  outcomes()[key].goal = goal;
  benchmark::RegisterBenchmark(key.c_str(), [key, method, options, name, eps2](benchmark::State& s) {
    solveGoal(s, key, method, options, name, eps2);
  })->Unit(unit)->UseRealTime();
}

}  // namespace

int main(int argc, char** argv) {
  const double half_topp = 0.5 * kToppraN1000_s;
  // bangbang at three tolerances (the default is 1e-12): the goal is met if one of them is fast
  // enough, accurate enough and feasible.
  for (const std::string name : {"two-link-line", "two-link-zero-inertia"})
    for (const auto& [rtol, atol] : std::vector<std::pair<std::string, std::string>>{
             {"1e-6", "1e-8"}, {"1e-8", "1e-10"}, {"1e-10", "1e-12"}})
      add("bangbang/" + name + "/rtol:" + rtol, {"<= 0.5x TOPP-RA's N = 1000 call, error <= 1e-6", half_topp, 1e-6},
          "bangbang", {{"rtol", rtol}, {"atol", atol}}, name, 0.0, benchmark::kMicrosecond);
  // ipopt on its default graded grid (second order: 1e-6 from N ~ 550) and on the uniform one
  // (order 1.5: N ~ 2700); the time to 1e-6 is the fastest row of each grid that meets the accuracy.
  // The "before" row: N = 600 with every torque row in every solve and Ipopt's cold start (the
  // defaults before row screening and the coarse start), for the ratio in the same run.
  const Goal ipopt_goal = {"cost within 1e-6 of the reference in <= 20 ms", 20e-3, 1e-6};
  for (const auto& [grid, ns] : std::vector<std::pair<std::string, std::vector<int>>>{
           {"graded", {250, 500, 600, 1000}}, {"uniform", {1000, 3000}}})
    for (int n : ns)
      add("ipopt/two-link-line/eps2:1e-3/grid:" + grid + "/N:" + std::to_string(n), ipopt_goal, "ipopt",
          {{"N", std::to_string(n)}, {"grid", grid}}, "two-link-line", 1e-3);
  add("ipopt/two-link-line/eps2:1e-3/before:all-rows,cold/N:600", ipopt_goal, "ipopt",
      {{"N", "600"}, {"row_screening", "false"}, {"coarse_start", "false"}}, "two-link-line", 1e-3);
  add("pmp/two-link-line/eps2:1e-3/warm", {"<= 3 ms per warm eps2, cost error <= 1e-8", 3e-3, 1e-8}, "pmp",
      {{"lambda1_guess", pmpLambda("two-link-line", 1e-3)}}, "two-link-line", 1e-3);
  // The PUMA 560 in joint space (DH, and with motor inertia) and along tool paths (each evaluation
  // of a tool path solves the inverse kinematics).
  for (const std::string name : {"puma560-joint-spline", "puma560-joint-spline-motors", "puma560-tool-line",
                                 "puma560-tool-arc"})
    add("pmp/" + name + "/eps2:1e-3/warm", {"<= 10 ms per warm eps2 on the PUMA 560", 10e-3, NAN}, "pmp",
        {{"lambda1_guess", pmpLambda(name, 1e-3)}}, name, 1e-3);
  add("dp/two-link-line/1000x1000/single-pass", {"1000 x 1000 single pass <= 40 ms", 40e-3, NAN}, "dp",
      {{"stages", "1000"}, {"velocity_points", "1000"}, {"cap_pass", "false"}}, "two-link-line", 1e-3);
  for (int g : {400, 1000}) {
    const std::string base = "dp/two-link-line/" + std::to_string(g) + "x" + std::to_string(g);
    outcomes()[base].goal = {">= 1.7x on 2 threads from 400 x 400 upward", 1.7, NAN, true};
    for (int t : {1, 2})
      add(base + "/threads:" + std::to_string(t), {"(for the speed-up)", INFINITY, NAN}, "dp",
          {{"stages", std::to_string(g)}, {"velocity_points", std::to_string(g)}, {"threads", std::to_string(t)}},
          "two-link-line", 1e-3);
  }
  // TOPP-RA per grid point: the original's 0.97 ms / 1000 points, here at N = 1000.
  add("toppra/two-link-line/N:1000", {"no slower per grid point than the original (0.97 ms at N = 1000)",
                                      kToppraN1000_s, NAN},
      "toppra", {{"N", "1000"}}, "two-link-line", 0.0, benchmark::kMicrosecond);

  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  GoalReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  printGoals();
  benchmark::Shutdown();
  return 0;
}
