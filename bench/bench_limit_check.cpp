// Cost of the measurements every case of a sweep pays after its solve (issue 17): the methods'
// shared final check (methods/common/limit_check.h, checkLimits at the default CheckDensity), the
// shared evaluator at the default sweep's 4000 intervals (harness/evaluator.h, with its error
// estimate at 8000), and the per-point dynamics they call (PathProblem::evaluate with the
// s-derivatives, evaluateValues without).
//
//   build/bench/bench_limit_check --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//
// The profiles are solved once per (problem, method) before timing: bangbang (default rtol, as in
// the default sweep; at rtol 1e-6, issue 17's setting, its final check now rejects the profile),
// dp (500 velocity points, as in the default sweep) and toppra (N = 1000) on two-link-line, and dp
// on puma560-tool-arc (a Cartesian path: inverse kinematics at every evaluation). Times are the process CPU time (the machine is
// shared: its wall clock mostly measures the other users). Counters: the check's worst excess and
// the evaluator's cost, so that two runs can be seen to measure the same thing.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <string>
#include <utility>

#include "harness/evaluator.h"
#include "harness/registry.h"
#include "methods/common/limit_check.h"
#include "problems/problem_file.h"

namespace {

using namespace tebench;

const PathProblem& problem(const std::string& name) {
  static std::map<std::string, std::unique_ptr<PathProblem>> cache;
  auto& p = cache[name];
  if (!p) p = std::make_unique<PathProblem>(loadProblem(name));
  return *p;
}

struct Case {
  const char* problem;
  const char* method;
  OptionMap options;
};
const Case kCases[] = {
    {"two-link-line", "bangbang", {}},
    {"two-link-line", "dp", {{"velocity_points", "500"}, {"threads", "1"}}},
    {"two-link-line", "toppra", {{"N", "1000"}}},
    {"puma560-tool-arc", "dp", {{"velocity_points", "500"}, {"threads", "1"}}},
};

// The solved profile of case k at eps2 = 0, made once.
const Solution& solution(size_t k) {
  static std::map<size_t, Solution> cache;
  auto it = cache.find(k);
  if (it != cache.end()) return it->second;
  const Case& c = kCases[k];
  Solution sol = findMethod(c.method).make(c.options)->solve(problem(c.problem), 0.0);
  return cache.emplace(k, std::move(sol)).first->second;
}

std::string label(size_t k) {
  std::string l = std::string(kCases[k].problem) + "/" + kCases[k].method;
  for (const auto& [key, value] : kCases[k].options) l += " " + key + "=" + value;
  return l;
}

bool usable(benchmark::State& state, const Solution& sol) {
  if (hasProfile(sol.status)) return true;
  state.SkipWithError(("no profile: " + sol.message).c_str());
  return false;
}

void BM_FinalCheck(benchmark::State& state) {
  const size_t k = static_cast<size_t>(state.range(0));
  const PathProblem& p = problem(kCases[k].problem);
  const Solution& sol = solution(k);
  if (!usable(state, sol)) return;
  const auto reading = readProfile(sol);
  LimitCheck c;
  for (auto _ : state) c = checkLimits(p, reading, CheckDensity{});
  state.counters["worst_excess"] = c.worst();
  state.counters["intervals"] = static_cast<double>(reading.size());
  state.SetLabel(label(k));
}

// The check's own work per sample (the reading, the excesses, the parabola vertices): every path
// value read from a cache that an untimed first call filled.
void BM_FinalCheckBookkeeping(benchmark::State& state) {
  const size_t k = static_cast<size_t>(state.range(0));
  const PathProblem& p = problem(kCases[k].problem);
  const Solution& sol = solution(k);
  if (!usable(state, sol)) return;
  const auto reading = readProfile(sol);
  PathValueCache cache(p.dof());
  LimitCheck c = checkLimits(p, reading, CheckDensity{}, nullptr, nullptr, nullptr, &cache);
  cache.setRecording(false);
  for (auto _ : state) c = checkLimits(p, reading, CheckDensity{}, nullptr, nullptr, nullptr, &cache);
  state.counters["worst_excess"] = c.worst();
  state.counters["samples"] = static_cast<double>(cache.size());
  state.SetLabel(label(k));
}

void BM_Evaluator(benchmark::State& state) {
  const size_t k = static_cast<size_t>(state.range(0));
  const PathProblem& p = problem(kCases[k].problem);
  const Solution& sol = solution(k);
  if (!usable(state, sol)) return;
  EvalOptions eo;
  eo.intervals = 4000;
  Metrics m;
  for (auto _ : state) m = evaluate(p, sol, 0.0, eo);
  state.counters["cost"] = m.cost;
  state.SetLabel(label(k));
}

// One point of the dynamics: with the s-derivatives (range 1 = 1) or values only (0).
void BM_PathPoint(benchmark::State& state) {
  const size_t k = static_cast<size_t>(state.range(0));
  const PathProblem& p = problem(kCases[k].problem);
  const bool derivatives = state.range(1) != 0;
  PathPoint pt(p.dof());
  PathWorkspace ws(p.dof());
  double s = 0.0, sum = 0.0;
  const double step = 0.618033988749895 * p.length();
  for (auto _ : state) {
    s += step;
    if (s > p.length()) s -= p.length();
    if (derivatives)
      p.evaluate(s, pt, ws);
    else
      p.evaluateValues(s, pt, ws);
    sum += pt.m[0];
  }
  benchmark::DoNotOptimize(sum);
  state.SetLabel(std::string(kCases[k].problem) + (derivatives ? " evaluate" : " evaluateValues"));
}

BENCHMARK(BM_FinalCheck)->DenseRange(0, 3)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK(BM_FinalCheckBookkeeping)->DenseRange(0, 3)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK(BM_Evaluator)->DenseRange(0, 3)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK(BM_PathPoint)
    ->Args({0, 1})
    ->Args({0, 0})
    ->Args({3, 1})
    ->Args({3, 0})
    ->Unit(benchmark::kMicrosecond)
    ->MeasureProcessCPUTime();

}  // namespace

BENCHMARK_MAIN();
