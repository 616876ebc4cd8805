// Google Benchmark: full time-optimal solves of the bang-bang integrator on the catalogue problems
// at several integrator tolerances. Counters: the motion time and its relative error against the
// tightest-tolerance solve (rtol = 1e-13), arcs and CVODE steps.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "methods/bangbang/bangbang.h"
#include "problems/problem_file.h"

namespace {

using tebench::BangBangOptions;
using tebench::PathProblem;
using tebench::Solution;

constexpr double kReferenceRtol = 1e-13;

BangBangOptions withTolerance(double rtol) {
  BangBangOptions o;
  o.rtol = rtol;
  o.atol = 1e-2 * rtol;
  return o;
}

// One full solve per iteration; the problem and the reference motion time are set up outside.
void solveAt(benchmark::State& state, const PathProblem& problem, const BangBangOptions& opt,
             double reference) {
  Solution sol;
  for (auto _ : state) {
    sol = tebench::solveBangBang(problem, 0.0, opt);
    benchmark::ClobberMemory();  // (DoNotOptimize on a double corrupts it with GCC 12 + benchmark 1.7.1)
  }
  if (sol.status != tebench::Status::kSolved) {
    state.SkipWithError(("solve failed: " + sol.message).c_str());
    return;
  }
  state.counters["motion_time"] = sol.motion_time;
  state.counters["rel_error"] = std::abs(sol.motion_time / reference - 1.0);
  state.counters["arcs"] = sol.iterations;
  state.counters["cvode_steps"] = sol.details.numbers.at("cvode_steps");
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  static std::vector<std::unique_ptr<PathProblem>> problems;
  for (const std::string name : {"point-mass", "two-link-line"}) {
    problems.push_back(std::make_unique<PathProblem>(tebench::loadProblem(name)));
    const PathProblem* pb = problems.back().get();
    const Solution ref = tebench::solveBangBang(*pb, 0.0, withTolerance(kReferenceRtol));
    const double reference = ref.status == tebench::Status::kSolved ? ref.motion_time : NAN;
    std::vector<std::pair<std::string, BangBangOptions>> cases;
    for (double rtol : {1e-6, 1e-8, 1e-10, 1e-11, 1e-12}) {
      char label[32];
      std::snprintf(label, sizeof label, "rtol=%g", rtol);
      cases.emplace_back(label, withTolerance(rtol));
    }
    cases.emplace_back("default", BangBangOptions{});
    for (const auto& [label, opt] : cases) {
      benchmark::RegisterBenchmark(("bangbang/" + name + "/" + label).c_str(),
                                   [pb, opt = opt, reference](benchmark::State& st) { solveAt(st, *pb, opt, reference); })
          ->Unit(benchmark::kMicrosecond);
    }
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
