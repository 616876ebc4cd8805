// Every registered method x every catalogue problem at representative eps^2 (0, 1e-3, 0.1), with
// default options: one solve per iteration, the solve's iterations and the evaluator's cost and
// motion time as counters. Not-applicable and failed cases are skipped with their message.
// See docs/benchmarks.md for low-variance runs and comparing two runs.
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "harness/evaluator.h"
#include "harness/provenance.h"
#include "harness/registry.h"
#include "harness/sweep.h"
#include "problems/problem_file.h"

namespace {

// Representative eps^2: time-optimal, the paper's small-eps regime, and a strongly smoothed one.
const std::vector<double> kEps2 = {0.0, 1e-3, 0.1};

struct Case {
  std::shared_ptr<const tebench::PathProblem> problem;  // shared by the benchmarks of a problem
  const tebench::MethodInfo* info;
  double eps2;
};

void solveCase(benchmark::State& state, const Case& c) {
  std::unique_ptr<tebench::Method> method;
  try {
    method = c.info->make({});
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  tebench::Solution sol;
  for (auto _ : state) {
    sol = method->solve(*c.problem, c.eps2);
    benchmark::DoNotOptimize(sol.status);
  }
  if (sol.status == tebench::Status::kNotApplicable) {
    state.SkipWithError(("not applicable: " + sol.message).c_str());
    return;
  }
  if (!tebench::hasProfile(sol.status)) {
    state.SkipWithError((std::string(tebench::toString(sol.status)) + ": " + sol.message).c_str());
    return;
  }
  const tebench::Metrics m = tebench::evaluate(*c.problem, sol, c.eps2);
  if (!m.valid) {
    state.SkipWithError(("evaluator rejected the profile: " + m.error).c_str());
    return;
  }
  state.counters["iterations"] = sol.iterations;
  state.counters["cost"] = m.cost;
  state.counters["motion_time"] = m.motion_time;
  state.counters["max_torque_violation"] = m.max_torque_violation;
}

}  // namespace

int main(int argc, char** argv) {
  const nlohmann::json prov = tebench::collectProvenance();
  benchmark::AddCustomContext("tebench_commit",
                              prov["git_commit"].is_string() ? prov["git_commit"].get<std::string>() : "unknown");
  benchmark::AddCustomContext("tebench_dirty", prov["git_dirty"].dump());
  benchmark::AddCustomContext("compiler", prov["compiler"].get<std::string>());
  benchmark::AddCustomContext("cxx_flags", prov["cxx_flags"].get<std::string>());
  for (const auto& [k, v] : prov["versions"].items()) benchmark::AddCustomContext(k, v.get<std::string>());
  std::string methods;
  for (const auto& m : tebench::methodRegistry()) methods += (methods.empty() ? "" : ",") + m.name;
  benchmark::AddCustomContext("methods", methods.empty() ? "none" : methods);

  static std::vector<Case> cases;  // outlives the registered benchmarks
  for (const auto& name : tebench::catalogueNames()) {
    auto problem = std::make_shared<const tebench::PathProblem>(tebench::loadProblem(name));
    for (const auto& info : tebench::methodRegistry())
      for (double e : kEps2) cases.push_back({problem, &info, e});
  }
  for (const auto& c : cases) {
    const std::string label = c.problem->name() + "/" + c.info->name + "/eps2=" + tebench::exactNumber(c.eps2);
    benchmark::RegisterBenchmark(label.c_str(), [&c](benchmark::State& s) { solveCase(s, c); })
        ->Unit(benchmark::kMillisecond)
        ->MeasureProcessCPUTime()
        ->UseRealTime();
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
