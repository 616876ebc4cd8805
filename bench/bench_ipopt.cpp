// Runtime of the Ipopt transcriptions (methods/ipopt) on two-link-line at eps2 = 1e-3, for grid
// sizes N in {100, 250, 500, 1000, 2000, 4000}: `ipopt` (N intervals in s) and `ipopt-time`
// (N Hermite-Simpson segments). Counters: Ipopt iterations, NLP size, claimed and evaluated
// cost, torque-limit excess. After the runs it prints, from the medians over the repetitions,
// the growth exponent of the time in N (least squares over all N) and whether `ipopt` at
// N = 1000 takes < 50 ms (goal). Setup (problem loading, option parsing) is outside the timed
// loop; each timed solve builds its NLP and runs Ipopt from the cold initial point. The machine
// is shared: run it when the machine is quiet (check `uptime`).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "harness/evaluator.h"
#include "methods/ipopt/ipopt.h"
#include "problems/problem_file.h"

namespace {

using namespace tebench;

constexpr double kEps2 = 1e-3;
const std::vector<int> kSizes = {100, 250, 500, 1000, 2000, 4000};
const std::vector<std::string> kVariants = {"ipopt", "ipopt-time"};
constexpr double kGoalSeconds = 0.050;  // ipopt at N = 1000 (issue 3)

const PathProblem& problem() {
  static const PathProblem p = loadProblem("two-link-line");
  return p;
}

void runIpopt(benchmark::State& state, const std::string& variant, int N) {
  const MethodInfo info = variant == "ipopt" ? ipoptMethodInfo() : ipoptTimeMethodInfo();
  std::unique_ptr<Method> method = info.make({{"N", std::to_string(N)}});
  const PathProblem& p = problem();
  Solution sol;
  for (auto _ : state) {
    sol = method->solve(p, kEps2);
    benchmark::ClobberMemory();
  }
  if (sol.status != Status::kSolved) {
    state.SkipWithError(sol.message.c_str());
    return;
  }
  const Metrics m = evaluate(p, sol, kEps2);
  if (!m.valid) {
    state.SkipWithError(m.error.c_str());
    return;
  }
  state.counters["iterations"] = sol.iterations;
  state.counters["variables"] = sol.details.nlp.variables;
  state.counters["constraints"] = sol.details.nlp.constraints;
  state.counters["cost"] = sol.cost;
  state.counters["eval_cost"] = m.cost;
  state.counters["violation"] = m.max_torque_violation;
}

class SummaryReporter : public benchmark::ConsoleReporter {
 public:
  std::map<std::string, std::pair<std::string, int>> keys;  // benchmark name -> (variant, N)
  std::map<std::pair<std::string, int>, double> median_s, median_cpu_s, iterations;
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      if (r.error_occurred) continue;
      auto it = keys.find(r.run_name.function_name);
      if (it == keys.end()) continue;
      if (r.run_type != Run::RT_Aggregate || r.aggregate_name != "median") continue;
      median_s[it->second] = r.GetAdjustedRealTime() / benchmark::GetTimeUnitMultiplier(r.time_unit);
      median_cpu_s[it->second] = r.GetAdjustedCPUTime() / benchmark::GetTimeUnitMultiplier(r.time_unit);
      auto c = r.counters.find("iterations");
      if (c != r.counters.end()) iterations[it->second] = c->second;
    }
  }
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  SummaryReporter reporter;
  for (const std::string& v : kVariants) {
    for (int N : kSizes) {
      const std::string name = v + "/two-link-line/N=" + std::to_string(N);
      reporter.keys[name] = {v, N};
      benchmark::RegisterBenchmark(name.c_str(), [v, N](benchmark::State& s) { runIpopt(s, v, N); })
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime()
          ->MinTime(0.2)
          ->Repetitions(5)
          ->ReportAggregatesOnly(false);
    }
  }
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();

  std::printf("\nsummary (medians of the repetitions, eps2 = %g)\n", kEps2);
  for (const std::string& v : kVariants) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int n = 0;
    for (int N : kSizes) {
      auto it = reporter.median_s.find({v, N});
      if (it == reporter.median_s.end()) continue;
      std::printf("  %-10s N = %5d: %9.2f ms (CPU %9.2f ms), %3.0f iterations\n", v.c_str(), N,
                  1e3 * it->second, 1e3 * reporter.median_cpu_s[{v, N}], reporter.iterations[{v, N}]);
      const double x = std::log(static_cast<double>(N)), y = std::log(it->second);
      sx += x, sy += y, sxx += x * x, sxy += x * y, ++n;
    }
    if (n >= 2)
      std::printf("  %-10s growth exponent (least squares, time ~ N^p): p = %.2f\n", v.c_str(),
                  (n * sxy - sx * sy) / (n * sxx - sx * sx));
  }
  auto it = reporter.median_s.find({"ipopt", 1000});
  if (it != reporter.median_s.end())
    std::printf("  ipopt N = 1000: %.1f ms (CPU %.1f ms), goal < %.0f ms: %s\n", 1e3 * it->second,
                1e3 * reporter.median_cpu_s[{"ipopt", 1000}], 1e3 * kGoalSeconds,
                it->second < kGoalSeconds ? "met" : "NOT met");
  return 0;
}
