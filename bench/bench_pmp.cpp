// Pontryagin shooting on two-link-line: one warm-started solve per eps2 (lambda1(0) from a
// previous continuation), the whole continuation sweep from a cold start, and, when the dp method
// is built, dynamic programming at the same eps2 for the paper's "far cheaper than DP" claim. Also
// the PUMA 560 warm solves of bench_goals (pmp/warm/puma560-*), each set up only when selected, for
// profiling one problem alone.
//
//   build-<you>/bench/bench_pmp --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "harness/evaluator.h"
#include "harness/registry.h"
#include "methods/pmp/pmp.h"
#include "problems/problem_file.h"

namespace tebench {
namespace {

const std::vector<double> kEps2 = {1e-1, 1e-2, 1e-3, 1e-4, 5.8e-5, 1e-5};

const PathProblem& twoLink() {
  static const PathProblem p = loadProblem("two-link-line");
  return p;
}

bool ok(const Solution& s) { return s.status == Status::kSolved || s.status == Status::kAcceptable; }

double number(const Solution& s, const std::string& key) {
  auto it = s.details.numbers.find(key);
  return it == s.details.numbers.end() ? std::nan("") : it->second;
}

// Note: DoNotOptimize(some_double) of Google Benchmark 1.7.1 ("+r,m" constraint) corrupted the
// double under GCC 12 here; the loops below pass the status (an enum) instead.

// The converged sweep (setup, outside every timed loop).
const std::vector<Solution>& reference() {
  static const std::vector<Solution> sols = solvePmpSweep(twoLink(), kEps2);
  return sols;
}

void setCounters(benchmark::State& state, const Solution& s, double eps2) {
  state.counters["eps2"] = eps2;
  state.counters["iterations"] = s.iterations;
  state.counters["integrations"] = number(s, "integrations");
  state.counters["cost"] = s.cost;
  state.counters["motion_time"] = s.motion_time;
  state.counters["miss"] = number(s, "miss");
  state.counters["H_drift"] = number(s, "H_drift");
}

// One solve at eps2 warm-started from the converged lambda1(0): the per-eps2 cost of the method
// once a continuation has been run (bracketing + Brent + the recording integration).
void BM_PmpWarmSolve(benchmark::State& state, size_t k) {
  const Solution& ref = reference()[k];
  if (!ok(ref)) {
    state.SkipWithError(("reference sweep failed: " + ref.message).c_str());
    return;
  }
  PmpOptions o;
  o.lambda1_guess = number(ref, "lambda1_0");
  Solution s;
  for (auto _ : state) {
    s = solvePmp(twoLink(), kEps2[k], o);
    benchmark::DoNotOptimize(s.status);
  }
  if (!ok(s)) {
    state.SkipWithError(s.message.c_str());
    return;
  }
  setCounters(state, s, kEps2[k]);
  state.counters["cost_error_vs_sweep"] = std::abs(s.cost - ref.cost) / ref.cost;
}

// The PUMA 560 warm solve of issue 17 (bench_goals' pmp/puma560-*/eps2:1e-3/warm rows) on its own:
// one solve at eps2 = 1e-3 from the converged lambda1(0), computed before the timed loop of this
// benchmark only, so that a profile of `--benchmark_filter=pmp/warm/puma560-joint-spline` holds
// nothing but that problem's warm solves.
void BM_PmpWarmPuma(benchmark::State& state, const std::string& name) {
  const PathProblem p = loadProblem(name);
  const double eps2 = 1e-3;
  const Solution ref = solvePmp(p, eps2);
  if (!ok(ref)) {
    state.SkipWithError(("cold solve failed: " + ref.message).c_str());
    return;
  }
  PmpOptions o;
  o.lambda1_guess = number(ref, "lambda1_0");
  Solution s;
  for (auto _ : state) {
    s = solvePmp(p, eps2, o);
    benchmark::DoNotOptimize(s.status);
  }
  if (!ok(s)) {
    state.SkipWithError(s.message.c_str());
    return;
  }
  setCounters(state, s, eps2);
  state.counters["cost_error_vs_cold"] = std::abs(s.cost - ref.cost) / ref.cost;
}

// One solve at eps2 from a cold start (continuation from continuation_start_eps2 when below it).
void BM_PmpColdSolve(benchmark::State& state, size_t k) {
  Solution s;
  for (auto _ : state) {
    s = solvePmp(twoLink(), kEps2[k]);
    benchmark::DoNotOptimize(s.status);
  }
  if (!ok(s)) {
    state.SkipWithError(s.message.c_str());
    return;
  }
  setCounters(state, s, kEps2[k]);
  state.counters["continuation_steps"] = number(s, "continuation_steps");
}

// The whole sweep over kEps2 from a cold start, continuation included.
void BM_PmpSweep(benchmark::State& state) {
  std::vector<Solution> s;
  for (auto _ : state) {
    s = solvePmpSweep(twoLink(), kEps2);
    benchmark::DoNotOptimize(s.data());
  }
  double integrations = 0.0;
  for (size_t k = 0; k < s.size(); ++k) {
    if (!ok(s[k])) {
      state.SkipWithError(("eps2 = " + std::to_string(kEps2[k]) + ": " + s[k].message).c_str());
      return;
    }
    integrations += number(s[k], "integrations");
  }
  state.counters["values"] = static_cast<double>(s.size());
  state.counters["integrations"] = integrations;
  state.counters["smallest_eps2"] = kEps2.back();
}

// Continuation down a decade at a time until it stops: how far it gets and why.
void BM_PmpSmallestEps2(benchmark::State& state) {
  std::vector<double> eps2;
  for (int e = -1; e >= -20; --e) eps2.push_back(std::pow(10.0, e));
  std::vector<Solution> s;
  for (auto _ : state) {
    s = solvePmpSweep(twoLink(), eps2);
    benchmark::DoNotOptimize(s.data());
  }
  double smallest = std::nan("");
  std::string why = "reached the end of the list";
  for (size_t k = 0; k < s.size(); ++k) {
    if (ok(s[k])) {
      smallest = eps2[k];
    } else {
      why = s[k].message;
      break;
    }
  }
  state.counters["smallest_eps2"] = smallest;
  state.SetLabel("stops: " + why.substr(0, 200));
}

// Dynamic programming at the same eps2 with its default grid, for the ratio to the shooting.
void BM_DpReference(benchmark::State& state, const MethodInfo* dp, size_t k) {
  std::unique_ptr<Method> m = dp->make({});
  Solution s;
  for (auto _ : state) {
    s = m->solve(twoLink(), kEps2[k]);
    benchmark::DoNotOptimize(s.status);
  }
  if (!ok(s)) {
    state.SkipWithError(s.message.c_str());
    return;
  }
  state.counters["eps2"] = kEps2[k];
  state.counters["cost"] = evaluate(twoLink(), s, kEps2[k]).cost;
  state.counters["cost_rel_to_pmp"] = (evaluate(twoLink(), s, kEps2[k]).cost - reference()[k].cost) /
                                      reference()[k].cost;
}

int registerAll() {
  for (size_t k = 0; k < kEps2.size(); ++k) {
    const std::string e = std::to_string(kEps2[k]);
    benchmark::RegisterBenchmark(("pmp/warm/eps2=" + e).c_str(), BM_PmpWarmSolve, k)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("pmp/cold/eps2=" + e).c_str(), BM_PmpColdSolve, k)
        ->Unit(benchmark::kMillisecond);
  }
  for (const std::string name : {"puma560-joint-spline", "puma560-joint-spline-motors", "puma560-tool-line",
                                 "puma560-tool-arc"})
    benchmark::RegisterBenchmark(("pmp/warm/" + name).c_str(), BM_PmpWarmPuma, name)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("pmp/sweep", BM_PmpSweep)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("pmp/smallest_eps2", BM_PmpSmallestEps2)
      ->Unit(benchmark::kMillisecond)
      ->Iterations(1);
  try {
    const MethodInfo* dp = &findMethod("dp");
    for (size_t k : {size_t{2}, size_t{4}})
      benchmark::RegisterBenchmark(("dp/eps2=" + std::to_string(kEps2[k])).c_str(), BM_DpReference, dp, k)
          ->Unit(benchmark::kMillisecond)
          ->Iterations(1);
  } catch (const InputError&) {
    std::cerr << "dp method not built: no DP reference timings\n";
  }
  return 0;
}

const int kRegistered = registerAll();

}  // namespace
}  // namespace tebench

BENCHMARK_MAIN();
