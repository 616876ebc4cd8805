// Time of one PathCoefficients evaluation (m, c, g and their s-derivatives at one s) for a serial
// chain of n = 1, 2, 3, 6, 7 revolute joints, by the two routes of RobotModel:
//   rnea:   SerialChain::pathCoefficients, three dual-number Newton-Euler passes, O(n);
//   matrix: RobotModel::pathCoefficients, the default through M, h, g and derivativesAlong,
//           which for this model costs 2n RNEA passes for M and dM plus O(n^2) products;
//   values: SerialChain::pathValues, m, c, g alone by the same three passes in doubles (what the
//           evaluator, the final check and the grid methods read).
// After the runs it prints CPU ns per call and the growth exponent of each route in n (least
// squares over n = 2..7).
// The chain is a PUMA-like arm: alternating twists, unit-ish links, random inertial data (seeded).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "problems/serial_chain.h"

namespace {

using namespace tebench;

const std::vector<int> kDofs = {1, 2, 3, 6, 7};

SerialChain makeChain(int n) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(0.05, 0.5);
  std::vector<DHRow> rows(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    DHRow& r = rows[static_cast<size_t>(i)];
    r.a = u(rng);
    r.d = u(rng);
    r.alpha = i % 2 ? -M_PI / 2 : M_PI / 2;
    r.mass = 1.0 + 10.0 * u(rng);
    r.com = Eigen::Vector3d(-u(rng), u(rng) - 0.25, u(rng) - 0.25);
    r.inertia = Eigen::Vector3d(u(rng), u(rng), u(rng)).asDiagonal();
  }
  return SerialChain(chainFromDH(rows, false, Eigen::Vector3d(0, 0, -9.81)));
}

std::map<std::pair<std::string, int>, double> g_times;  // (route, n) -> CPU ns per call, fastest run

enum class Route { kRnea, kMatrix, kValues };

void run(benchmark::State& state, Route route) {
  const int n = static_cast<int>(state.range(0));
  const SerialChain chain = makeChain(n);
  PathDerivatives d(n);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < n; ++i) {
    d.q[i] = u(rng);
    d.dq[i] = u(rng);
    d.ddq[i] = u(rng);
    d.dddq[i] = u(rng);
  }
  PathCoefficients out(n);
  auto ws = route == Route::kMatrix ? chain.RobotModel::makeWorkspace() : chain.makeWorkspace();
  for (auto _ : state) {
    if (route == Route::kRnea)
      chain.pathCoefficients(d, out, *ws);
    else if (route == Route::kMatrix)
      chain.RobotModel::pathCoefficients(d, out, *ws);
    else
      chain.pathValues(d, out, *ws);
    benchmark::DoNotOptimize(out.c.data());
    benchmark::DoNotOptimize(out.dc.data());
    benchmark::ClobberMemory();
  }
  state.counters["dof"] = n;
}

void BM_Rnea(benchmark::State& state) { run(state, Route::kRnea); }
void BM_Matrix(benchmark::State& state) { run(state, Route::kMatrix); }
void BM_Values(benchmark::State& state) { run(state, Route::kValues); }

void addAll() {
  for (int n : kDofs) {
    benchmark::RegisterBenchmark(("pathCoefficients/rnea/dof:" + std::to_string(n)).c_str(), BM_Rnea)->Arg(n);
    benchmark::RegisterBenchmark(("pathCoefficients/matrix/dof:" + std::to_string(n)).c_str(), BM_Matrix)->Arg(n);
    benchmark::RegisterBenchmark(("pathValues/values/dof:" + std::to_string(n)).c_str(), BM_Values)->Arg(n);
  }
}

// Collects ns per call from the console reporter's runs.
class Collector : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.run_type != Run::RT_Iteration || r.error_occurred) continue;
      const std::string name = r.benchmark_name();
      const std::string route = name.find("/rnea/") != std::string::npos     ? "rnea"
                                : name.find("/values/") != std::string::npos ? "values"
                                                                             : "matrix";
      const int n = std::stoi(name.substr(name.find("dof:") + 4));
      // CPU time (single-threaded code): less disturbed than wall time on the shared machine.
      const double ns = r.GetAdjustedCPUTime();  // in the run's time unit (ns by default)
      auto key = std::make_pair(route, n);
      if (!g_times.count(key) || ns < g_times[key]) g_times[key] = ns;
    }
    ConsoleReporter::ReportRuns(runs);
  }
};

// Slope of log t against log n over n >= 2 (n = 1 is dominated by fixed costs).
double exponent(const std::string& route) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int k = 0;
  for (int n : kDofs) {
    if (n < 2 || !g_times.count({route, n})) continue;
    const double x = std::log(n), y = std::log(g_times[{route, n}]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
    ++k;
  }
  return k < 2 ? NAN : (k * sxy - sx * sy) / (k * sxx - sx * sx);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  addAll();
  Collector reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  std::printf("\nCPU ns per call (fastest run):\n  dof    rnea   matrix  matrix/rnea   values  values/rnea\n");
  for (int n : kDofs)
    if (g_times.count({"rnea", n}) && g_times.count({"matrix", n}) && g_times.count({"values", n}))
      std::printf("  %3d %7.0f %8.0f %12.2f %8.0f %12.2f\n", n, g_times[{"rnea", n}], g_times[{"matrix", n}],
                  g_times[{"matrix", n}] / g_times[{"rnea", n}], g_times[{"values", n}],
                  g_times[{"values", n}] / g_times[{"rnea", n}]);
  std::printf("growth exponent in n (n = 2..7): rnea %.2f, matrix %.2f, values %.2f\n", exponent("rnea"),
              exponent("matrix"), exponent("values"));
  benchmark::Shutdown();
  return 0;
}
