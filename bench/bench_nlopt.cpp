// Runtime of the `nlopt` method (methods/nlopt) on two-link-line for K in {10, 20, 40} spline
// coefficients (r = 4 samples per knot interval, the default), at eps2 = 0 (time-optimal: limits
// active nearly everywhere, several exchange rounds) and eps2 = 1e-2 (few active limits), each a
// cold single solve (set-up included: path evaluated at the 8001 check points and the quadrature
// nodes). Counters: claimed and evaluated cost, its gap to `ipopt` at N = 4000 (computed once
// before the runs), the evaluator's torque excess, the method's own check, NLopt objective
// evaluations and runs, exchange rounds, final rows. The machine is shared: run it when the
// machine is quiet (check `uptime`).
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "harness/evaluator.h"
#include "harness/registry.h"
#include "methods/nlopt/nlopt_method.h"
#include "problems/problem_file.h"

namespace {

using namespace tebench;

const std::vector<int> kCoefficients = {10, 20, 40};
const std::vector<double> kEps2 = {0.0, 1e-2};

const PathProblem& problem() {
  static const PathProblem p = loadProblem("two-link-line");
  return p;
}

// Evaluated cost of ipopt at N = 4000 (~1e-6 of the limit, docs/method-ipopt.md).
double reference(double eps2) {
  static std::map<double, double> cache;
  auto it = cache.find(eps2);
  if (it != cache.end()) return it->second;
  const Solution s = findMethod("ipopt").make({{"N", "4000"}})->solve(problem(), eps2);
  const double c = hasProfile(s.status) ? evaluate(problem(), s, eps2).cost : NAN;
  cache[eps2] = c;
  return c;
}

void runNlopt(benchmark::State& state, int K, double eps2) {
  NloptOptions o;
  o.coefficients = K;
  const PathProblem& p = problem();
  const double ref = reference(eps2);
  std::vector<Solution> sol;
  for (auto _ : state) {
    sol = solveNloptSweep(p, {eps2}, o);
    benchmark::ClobberMemory();
  }
  const Solution& s = sol.front();
  if (!hasProfile(s.status)) {
    state.SkipWithError(s.message.c_str());
    return;
  }
  const Metrics m = evaluate(p, s, eps2);
  state.counters["cost"] = s.cost;
  state.counters["eval_cost"] = m.cost;
  state.counters["rel_gap_to_ipopt4000"] = (m.cost - ref) / ref;
  state.counters["violation"] = m.max_torque_violation;
  state.counters["own_check"] = s.details.numbers.at("checked_torque_violation");
  state.counters["evaluations"] = s.details.numbers.at("objective_evaluations");
  state.counters["runs"] = s.details.numbers.at("nlopt_runs");
  state.counters["rounds"] = s.details.numbers.at("exchange_rounds");
  state.counters["rows"] = s.details.numbers.at("constraint_rows");
}

}  // namespace

int main(int argc, char** argv) {
  for (double e : kEps2) {
    for (int K : kCoefficients) {
      const std::string name = "nlopt_two_link_line/eps2=" + std::string(e == 0.0 ? "0" : "1e-2") +
                               "/K=" + std::to_string(K);
      benchmark::RegisterBenchmark(name.c_str(), [K, e](benchmark::State& st) { runNlopt(st, K, e); })
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime()
          ->Repetitions(3)
          ->ReportAggregatesOnly(true);
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
