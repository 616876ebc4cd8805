// Time of one closed-loop tracking simulation (harness/tracking.h): the two-link arm of
// two-link-line following a 1 s rest-to-rest motion along its path (b = B sin(pi s / s_f), B set
// for T = 1 s), controller at 1 kHz with zero-order hold, no tail. Goal: <= 50 ms per case
// (issue 13). Variants: the three controllers, and PD with the DC motors.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>

#include "harness/evaluator.h"
#include "harness/tracking.h"
#include "problems/problem_file.h"

namespace {

using namespace tebench;

Solution sineProfile(double sf, double B, int N) {
  Solution sol;
  sol.status = Status::kSolved;
  for (int k = 0; k <= N; ++k) {
    const double s = sf * k / N;
    sol.s.push_back(s);
    sol.sdot.push_back(k == 0 || k == N ? 0.0 : std::sqrt(B * std::sin(std::numbers::pi * s / sf)));
  }
  return sol;
}

void BM_Track(benchmark::State& state) {
  static const PathProblem problem = loadProblem("two-link-line");
  // T scales as 1 / sqrt(B).
  const double T1 = evaluate(problem, sineProfile(problem.length(), 1.0, 400), 0.0).motion_time;
  const Solution sol = sineProfile(problem.length(), T1 * T1, 400);
  TrackingOptions o;
  o.controller = static_cast<Controller>(state.range(0));
  if (state.range(1)) o.motors = {MotorParams{}};
  o.tail_s = 0.0;
  double peak = 0.0, T = 0.0;
  for (auto _ : state) {
    const TrackingResult r = simulateTracking(problem, sol, o);
    if (!r.valid) {
      state.SkipWithError(r.error.c_str());
      return;
    }
    peak = r.metrics.peak_tip_error_mm;
    T = r.reference_time;
  }
  state.counters["peak_tip_error_mm"] = peak;
  state.counters["motion_time_s"] = T;
  state.SetLabel(std::string(toString(o.controller)) + (state.range(1) ? "+motors" : ""));
}
BENCHMARK(BM_Track)->Args({0, 0})->Args({1, 0})->Args({2, 0})->Args({0, 1})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
