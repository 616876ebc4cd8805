// Runtime of TOPP-RA (methods/toppra) on two-link-line at eps2 = 0, N = 100, 1000, 10000, for
// both schemes: the full call (grid evaluation of m, c, g + backward + forward pass + the final
// check), with the time per grid point, the part without the grid evaluation (solve_only_fraction),
// the final check's share (check_fraction) and its tightening rounds as counters, and the floor a
// checked call cannot go below (path_values_two_link_line: the check's 8001 samples at N = 1000,
// evaluated alone). After the runs it prints the medians per grid point and compares with
// the original C++ library on this machine (issue 14: N = 1000 in ~1.0 ms full, 0.5 ms solve only,
// i.e. 1.0 us and 0.5 us per grid point). Problem loading is outside the timed loop; the evaluator
// runs once after it. The machine is shared: check `uptime` and run with
// --benchmark_enable_random_interleaving=true.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "harness/evaluator.h"
#include "methods/bangbang/bangbang.h"
#include "methods/toppra/toppra.h"
#include "problems/problem_file.h"

namespace {

using namespace tebench;

const std::vector<int> kSizes = {100, 1000, 10000};

const PathProblem& problem() {
  static const PathProblem p = loadProblem("two-link-line");
  return p;
}

double referenceTime() {
  static const double T = [] {
    BangBangOptions o;
    o.rtol = 1e-12;
    o.atol = 1e-14;
    return solveBangBang(problem(), 0.0, o).motion_time;
  }();
  return T;
}

void runToppra(benchmark::State& state, int N, ToppraOptions::Scheme scheme) {
  ToppraOptions o;
  o.N = N;
  o.scheme = scheme;
  const PathProblem& p = problem();
  Solution sol;
  double solve_only = 0.0, total = 0.0, check = 0.0;
  for (auto _ : state) {
    sol = solveToppra(p, 0.0, o);
    solve_only += sol.solve_time_s - sol.details.numbers.at("setup_time_s");
    check += sol.details.numbers.at("final_check_time_s");
    total += sol.solve_time_s;
    benchmark::ClobberMemory();
  }
  if (sol.status != Status::kSolved) {
    state.SkipWithError(sol.message.c_str());
    return;
  }
  const Metrics m = evaluate(p, sol, 0.0);
  if (!m.valid) {
    state.SkipWithError(m.error.c_str());
    return;
  }
  state.counters["grid_points"] = N + 1;
  // Both passes, without the evaluation of m, c, g at the grid points (setup_time_s).
  state.counters["solve_only_fraction"] = solve_only / total;
  // The final check's share (all its rounds; included in solve_only), and its tightening rounds.
  state.counters["check_fraction"] = check / total;
  state.counters["tightening_rounds"] = sol.details.numbers.at("tightening_rounds");
  state.counters["rel_time_error"] = sol.motion_time / referenceTime() - 1.0;
  state.counters["violation"] = m.max_torque_violation;
}

// The floor of a checked call: the path values (PathProblem::evaluateValues: inverse kinematics and
// m, c, g) at the final check's samples, 8001 at N = 1000 (8 steps per interval; the grid points
// among them are the passes' own, evaluated once). No call with the check can be faster than this.
void runPathValues(benchmark::State& state, int samples) {
  const PathProblem& p = problem();
  PathPoint pt(p.dof());
  PathWorkspace ws(p.dof());
  const double sf = p.length();
  double sum = 0.0;
  for (auto _ : state) {
    for (int k = 0; k <= samples; ++k) {
      p.evaluateValues(sf * k / samples, pt, ws);
      sum += pt.m[0];
    }
    benchmark::DoNotOptimize(sum);
  }
  state.counters["evaluations"] = samples + 1;
}

class SummaryReporter : public benchmark::ConsoleReporter {
 public:
  std::map<std::string, std::pair<std::string, int>> keys;  // benchmark name -> (scheme, N)
  // (scheme, N) -> real s, CPU s of the full call, solve-only fraction of the call's wall clock
  std::map<std::pair<std::string, int>, std::tuple<double, double, double>> median;
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      if (r.run_type != Run::RT_Aggregate || r.aggregate_name != "median" || r.error_occurred) continue;
      auto it = keys.find(r.run_name.function_name);
      if (it == keys.end()) continue;
      const auto so = r.counters.find("solve_only_fraction");
      const double unit = benchmark::GetTimeUnitMultiplier(r.time_unit);
      median[it->second] = {r.GetAdjustedRealTime() / unit, r.GetAdjustedCPUTime() / unit,
                            so == r.counters.end() ? NAN : so->second.value};
    }
  }
};

}  // namespace

int main(int argc, char** argv) {
  SummaryReporter reporter;
  for (auto scheme : {ToppraOptions::Scheme::kInterpolation, ToppraOptions::Scheme::kCollocation}) {
    const std::string sname = scheme == ToppraOptions::Scheme::kInterpolation ? "interpolation" : "collocation";
    for (int N : kSizes) {
      const std::string name = "toppra_two_link_line/" + sname + "/N=" + std::to_string(N);
      reporter.keys[name] = {sname, N};
      benchmark::RegisterBenchmark(name.c_str(), [N, scheme](benchmark::State& st) { runToppra(st, N, scheme); })
          ->Unit(benchmark::kMicrosecond)
          ->UseRealTime()
          ->Repetitions(5)
          ->ReportAggregatesOnly(true);
    }
  }
  reporter.keys["path_values_two_link_line/8001"] = {"path values", 8000};
  benchmark::RegisterBenchmark("path_values_two_link_line/8001", [](benchmark::State& st) { runPathValues(st, 8000); })
      ->Unit(benchmark::kMicrosecond)
      ->UseRealTime()
      ->Repetitions(5)
      ->ReportAggregatesOnly(true);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();

  std::printf("\nSummary (medians of 5 repetitions; per grid point = time / (N + 1); CPU time is the fair measure on a "
              "loaded machine; solve only = both passes without evaluating m, c, g). Original library at N = 1000: "
              "1.0 us per grid point full call, 0.5 us solve only:\n");
  for (const auto& [key, v] : reporter.median) {
    const auto [real, cpu, frac] = v;
    const double pts = key.second + 1.0;
    if (key.first == "path values") {
      std::printf("  floor of a checked call at N = 1000: %d path-value evaluations %.3f ms real, %.3f ms CPU\n",
                  key.second + 1, 1e3 * real, 1e3 * cpu);
      continue;
    }
    std::printf("  %-13s N = %5d: full call %8.3f ms real, %8.3f ms CPU = %.3f us CPU per point (%s); solve only "
                "%.3f us CPU per point\n",
                key.first.c_str(), key.second, 1e3 * real, 1e3 * cpu, 1e6 * cpu / pts, 1e6 * cpu / pts <= 1.0 ? "met" : "NOT met",
                1e6 * cpu * frac / pts);
  }
  return 0;
}
