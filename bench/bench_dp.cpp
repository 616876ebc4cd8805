// Runtime of the phase-plane DP (methods/dp) on two-link-line at eps2 = 1e-3, for N_s = N_v = N
// in {100, 200, 400, 800, 1000}, with 1 and 2 threads, in the default configuration (with the
// capped second pass) and as the classical single pass (cap_pass=false). After the runs it prints, from the medians
// over the repetitions: the growth exponent of the time in N (least squares over 100..800), the
// 1 -> 2 thread speed-up per N (goal >= 1.7), and whether 1000 x 1000 with 2 threads takes
// < 0.5 s (goal). Setup (problem loading) is outside the timed loop; the evaluator runs once
// after it. Counters: envelope_ms, recursion_ms and check_ms split the solve (grid and envelope,
// the passes with the extraction, the final check). The machine is shared: run it when the
// machine is quiet (check `uptime`; a perfectly parallel loop should scale ~2x; the kernel
// schedules by autogroup, so while another session is busy 2 threads get no more CPU than 1,
// docs/method-dp.md), and with --benchmark_enable_random_interleaving=true so that a burst of
// load does not fall on one configuration only.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "harness/evaluator.h"
#include "methods/dp/dp.h"
#include "problems/problem_file.h"

namespace {

using namespace tebench;

constexpr double kEps2 = 1e-3;
const std::vector<int> kSizes = {100, 200, 400, 800, 1000};
const std::vector<int> kThreads = {1, 2};

const PathProblem& problem() {
  static const PathProblem p = loadProblem("two-link-line");
  return p;
}

void runDp(benchmark::State& state, int N, int threads, bool cap_pass) {
  DpOptions o;
  o.cap_pass = cap_pass;
  o.stages = N;
  o.velocity_points = N;
  o.threads = threads;
  const PathProblem& p = problem();
  Solution sol;
  for (auto _ : state) {
    sol = solveDp(p, kEps2, o);
    // (not DoNotOptimize(sol.cost): benchmark 1.7.1's "+m,r" constraint corrupted the double)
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
  state.counters["cost"] = sol.cost;
  state.counters["eval_cost"] = m.cost;
  state.counters["cost_gap"] = std::abs(sol.cost - m.cost);
  state.counters["violation"] = m.max_torque_violation;
  state.counters["transitions"] = sol.details.numbers.at("transitions");
  state.counters["band"] = sol.details.numbers.at("mean_band_width");
  state.counters["threads_used"] = sol.details.numbers.at("threads");
  state.counters["envelope_ms"] = 1e3 * sol.details.numbers.at("envelope_time_s");
  state.counters["recursion_ms"] = 1e3 * sol.details.numbers.at("recursion_time_s");
  state.counters["check_ms"] = 1e3 * sol.details.numbers.at("final_check_time_s");
}

// Console output as usual, plus the medians collected for the summary.
class SummaryReporter : public benchmark::ConsoleReporter {
 public:
  std::map<std::string, std::tuple<bool, int, int>> keys;  // benchmark name -> (cap_pass, N, threads)
  std::map<std::tuple<bool, int, int>, double> median_s;
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      if (r.run_type != Run::RT_Aggregate || r.aggregate_name != "median" || r.error_occurred) continue;
      auto it = keys.find(r.run_name.function_name);
      if (it == keys.end()) continue;
      // real time per iteration, in seconds
      median_s[it->second] = r.GetAdjustedRealTime() / benchmark::GetTimeUnitMultiplier(r.time_unit);
    }
  }
};

}  // namespace

int main(int argc, char** argv) {
  SummaryReporter reporter;
  for (bool cap : {true, false}) {
    for (int N : kSizes) {
      for (int t : kThreads) {
        const std::string name = std::string("dp_two_link_line_eps2_1e-3/") + (cap ? "default" : "single_pass") +
                                 "/N=" + std::to_string(N) + "/threads=" + std::to_string(t);
        reporter.keys[name] = {cap, N, t};
        benchmark::RegisterBenchmark(name.c_str(), [N, t, cap](benchmark::State& st) { runDp(st, N, t, cap); })
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime()
            ->Repetitions(5)
            ->ReportAggregatesOnly(true);
      }
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();

  std::printf("\nSummary (medians of 5 repetitions, real time):\n");
  for (bool cap : {true, false}) {
    const char* mode = cap ? "default (capped second pass)" : "single pass (cap_pass=false)";
    for (int t : kThreads) {
      double sx = 0, sy = 0, sxx = 0, sxy = 0;
      int n = 0;
      for (int N : kSizes) {
        auto it = reporter.median_s.find({cap, N, t});
        if (N > 800 || it == reporter.median_s.end()) continue;
        const double x = std::log(N), y = std::log(it->second);
        sx += x, sy += y, sxx += x * x, sxy += x * y, ++n;
      }
      if (n >= 2)
        std::printf("  %s, threads = %d: growth exponent over N = 100..800: time ~ N^%.2f\n", mode, t,
                    (n * sxy - sx * sy) / (n * sxx - sx * sx));
    }
    for (int N : kSizes) {
      auto a = reporter.median_s.find({cap, N, 1}), b = reporter.median_s.find({cap, N, 2});
      if (a == reporter.median_s.end() || b == reporter.median_s.end()) continue;
      std::printf("  %s, N = %4d: 1 thread %8.2f ms, 2 threads %8.2f ms, speed-up %.2fx (goal >= 1.7)\n", mode, N,
                  1e3 * a->second, 1e3 * b->second, a->second / b->second);
    }
    auto big = reporter.median_s.find({cap, 1000, 2});
    if (big != reporter.median_s.end())
      std::printf("  %s, 1000 x 1000 with 2 threads: %.3f s, goal < 0.5 s: %s\n", mode, big->second,
                  big->second < 0.5 ? "met" : "NOT met");
  }
  return 0;
}
