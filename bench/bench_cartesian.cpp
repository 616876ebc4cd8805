// Cost of one evaluation of a Cartesian tool path (problems/cartesian_paths.h): the inverse
// kinematics from the two continuation nodes around s (quintic Hermite start, Newton to rounding)
// and the derivatives by linear solves with the drift terms, on the catalogue's PUMA 560 tool line and
// arc (6 joints, position and fixed orientation). What pmp and every grid method pay per s on
// these problems, before the dynamics.
//   evaluate:            q, q', q'', q''' (PathProblem::evaluate, with the coefficients' s-derivatives)
//   evaluateSecondOrder: q, q', q''      (PathProblem::evaluateValues)
// The s run over 1000 points spread over the path (not on the nodes), so every call solves.
//
//   build/bench/bench_cartesian --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "problems/problem_file.h"

namespace {

using namespace tebench;

const char* const kProblems[] = {"puma560-tool-line", "puma560-tool-arc"};

const PathProblem& problem(const std::string& name) {
  static std::map<std::string, std::unique_ptr<PathProblem>> cache;
  auto& p = cache[name];
  if (!p) p = std::make_unique<PathProblem>(loadProblem(name));
  return *p;
}

void run(benchmark::State& state, bool third) {
  const std::string name = kProblems[state.range(0)];
  const Path& path = problem(name).path();
  state.SetLabel(name);
  constexpr int kPoints = 1000;
  std::vector<double> s(kPoints);
  // An irrational fraction of the node spacing apart: no s falls on a node.
  for (int i = 0; i < kPoints; ++i) s[static_cast<size_t>(i)] = path.length() * (i + 0.5 * M_SQRT1_2) / kPoints;
  PathDerivatives d(path.dof());
  size_t i = 0;
  for (auto _ : state) {
    if (third)
      path.evaluate(s[i], d);
    else
      path.evaluateSecondOrder(s[i], d);
    benchmark::DoNotOptimize(d.q.data());
    benchmark::DoNotOptimize(d.ddq.data());
    benchmark::ClobberMemory();
    i = (i + 1) % kPoints;
  }
}

void BM_Evaluate(benchmark::State& state) { run(state, true); }
void BM_EvaluateSecondOrder(benchmark::State& state) { run(state, false); }

}  // namespace

BENCHMARK(BM_Evaluate)->DenseRange(0, 1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EvaluateSecondOrder)->DenseRange(0, 1)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
