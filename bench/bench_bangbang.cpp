// Google Benchmark: full time-optimal solves of the bang-bang integrator on the catalogue problems
// at several integrator tolerances (and, at rtol 1e-10, output sizes). Counters: the motion time
// and its relative error against the tightest-tolerance solve (rtol = 1e-13), arcs, CVODE steps
// and, on the two-link problems, the path evaluations of one solve (final check included), a
// load-independent measure of its work.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "methods/bangbang/bangbang.h"
#include "problems/planar2r.h"
#include "problems/problem_file.h"

namespace {

using tebench::BangBangOptions;
using tebench::PathProblem;
using tebench::Solution;

constexpr double kReferenceRtol = 1e-13;

// A path that counts its evaluations (any order) and forwards them to another.
class CountingPath final : public tebench::Path {
 public:
  CountingPath(const tebench::Path& p, long* count) : p_(p), count_(count) {}
  int dof() const override { return p_.dof(); }
  std::string type() const override { return p_.type(); }
  double length() const override { return p_.length(); }
  std::string parameterUnit() const override { return p_.parameterUnit(); }
  std::string parameterMeaning() const override { return p_.parameterMeaning(); }
  void evaluate(double s, tebench::PathDerivatives& out) const override {
    ++*count_;
    p_.evaluate(s, out);
  }
  void evaluateSecondOrder(double s, tebench::PathDerivatives& out) const override {
    ++*count_;
    p_.evaluateSecondOrder(s, out);
  }
  std::vector<double> breakpoints() const override { return p_.breakpoints(); }

 private:
  const tebench::Path& p_;
  long* count_;
};

// The path evaluations of one solve of a two-link problem (the same robot, its path counted);
// -1 for other robots.
double pathEvaluations(const PathProblem& pb, const BangBangOptions& opt) {
  const auto* arm = dynamic_cast<const tebench::Planar2R*>(&pb.robot());
  if (!arm) return -1.0;
  long count = 0;
  const PathProblem counted(pb.name(), std::make_unique<tebench::Planar2R>(arm->params()),
                            std::make_unique<CountingPath>(pb.path(), &count), pb.limits());
  tebench::solveBangBang(counted, 0.0, opt);
  return static_cast<double>(count);
}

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
  state.counters["profile_points"] = static_cast<double>(sol.s.size());
  state.counters["path_evaluations"] = pathEvaluations(problem, opt);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  static std::vector<std::unique_ptr<PathProblem>> problems;
  for (const std::string name : {"point-mass", "two-link-line", "two-link-zero-inertia"}) {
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
    // Fewer uniform output samples (the check's samples then fall on the profile's own test points)
    for (int points : {2001, 1001}) {
      BangBangOptions o = withTolerance(1e-10);
      o.profile_points = points;
      cases.emplace_back("rtol=1e-10/points=" + std::to_string(points), o);
    }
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
