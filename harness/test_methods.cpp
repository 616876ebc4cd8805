#include "harness/test_methods.h"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <thread>

#include "harness/registry.h"
#include "tests/closed_forms.h"

namespace tebench {

bool testMethodsEnabled() {
  const char* v = std::getenv("TEBENCH_TEST_METHODS");
  return v != nullptr && std::string(v) == "1";
}

namespace {

// Relative size under which c(s) and g(s) count as zero for the closed form to apply.
constexpr double kZeroRelTol = 1e-12;

class TestPointMass final : public Method {
 public:
  TestPointMass(int samples, double crash_at, double hang_at)
      : samples_(samples), crash_at_(crash_at), hang_at_(hang_at) {}
  std::string name() const override { return "test-pointmass"; }

  Solution solve(const PathProblem& problem, double eps2) override {
    if (eps2 == crash_at_) std::abort();
    if (eps2 == hang_at_) {
      for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));
    }
    Stopwatch watch;
    if (problem.dof() != 1) return failedSolution(Status::kNotApplicable, "test-pointmass: needs 1 joint");
    const PathPoint p0 = problem.evaluate(0.0);
    const PathPoint p1 = problem.evaluate(problem.length());
    const double m = p0.m[0];
    const double F = problem.limits().tau_max[0];
    const double scale = std::abs(m) + F;
    if (std::abs(p1.m[0] - m) > kZeroRelTol * scale || std::abs(p0.c[0]) > kZeroRelTol * scale ||
        std::abs(p0.g[0]) > kZeroRelTol * scale || m <= 0.0 ||
        std::abs(problem.limits().tau_min[0] + F) > kZeroRelTol * scale)
      return failedSolution(Status::kNotApplicable,
                            "test-pointmass: needs constant m > 0, c = g = 0, symmetric limits");
    const double D = problem.length();
    double T = 0.0, t1 = 0.0, w = 0.0, tau0 = F;
    if (eps2 == 0.0) {
      T = closed_form::pointMassTimeOptimal(m, D, F);
      t1 = T / 2.0;
    } else {
      const auto opt = closed_form::pointMassTimeEnergy(m, D, F, eps2);
      T = opt.motion_time;
      if (opt.saturated) {
        t1 = opt.saturated_time;
        w = T / 2.0 - t1;
      } else {
        w = T / 2.0;
        tau0 = 6.0 * m * D / (T * T);
      }
    }
    // tau(t): tau0 on [0, t1], linear to -tau0 over [t1, t1 + 2w], -tau0 after. Integrated exactly
    // (piecewise polynomial) at `samples` instants.
    auto accel = [&](double t) {
      if (t <= t1) return tau0 / m;
      if (t >= t1 + 2.0 * w) return -tau0 / m;
      return tau0 / m * (1.0 - (t - t1) / w);
    };
    Solution sol;
    sol.s.resize(samples_ + 1);
    sol.sdot.resize(samples_ + 1);
    sol.details.series["t"].resize(samples_ + 1);
    sol.details.series["tau"].resize(samples_ + 1);
    double s = 0.0, v = 0.0;
    const double dt = T / samples_;
    // Exact on a piece where the acceleration is linear.
    auto advance = [&](double ta, double tb) {
      const double h = tb - ta;
      if (h <= 0.0) return;
      const double a0 = accel(ta + 1e-12 * h), a1 = accel(tb - 1e-12 * h);
      s += v * h + h * h / 6.0 * (2.0 * a0 + a1);
      v += 0.5 * h * (a0 + a1);
    };
    for (int k = 0; k <= samples_; ++k) {
      const double t = k * dt;
      if (k > 0) {
        // Split the step at the kinks of tau(t).
        double ta = t - dt;
        for (double kink : {t1, t1 + 2.0 * w}) {
          if (kink > ta && kink < t) {
            advance(ta, kink);
            ta = kink;
          }
        }
        advance(ta, t);
      }
      sol.s[k] = s;
      sol.sdot[k] = std::max(v, 0.0);
      sol.details.series["t"][k] = t;
      sol.details.series["tau"][k] = m * accel(t);
    }
    sol.s.back() = D;
    sol.sdot.front() = 0.0;
    sol.sdot.back() = 0.0;
    for (int k = 1; k < samples_; ++k) {
      if (!(sol.s[k] > sol.s[k - 1]) || !(sol.s[k] < D))
        return failedSolution(Status::kNumericalFailure, "test-pointmass: sampled s not increasing");
    }
    sol.status = Status::kSolved;
    sol.motion_time = T;
    sol.cost = T + eps2 * (eps2 == 0.0 ? F * F * T : closed_form::pointMassTimeEnergy(m, D, F, eps2).energy);
    sol.iterations = 1;
    sol.details.numbers["saturated_time"] = t1;
    sol.solve_time_s = watch.seconds();
    return sol;
  }

 private:
  int samples_;
  double crash_at_, hang_at_;
};

}  // namespace

MethodInfo testPointMassMethodInfo() {
  MethodInfo info;
  info.name = "test-pointmass";
  info.family = "closed-form";
  info.summary = "hidden test method: point-mass closed form";
  info.options = {{"samples", "2000", "time samples of the profile"},
                  {"crash_at", "-1", "abort() when eps2 equals this (tests)"},
                  {"hang_at", "-1", "never return when eps2 equals this (tests)"},
                  {"threads", "1", "ignored (tests the harness's threads=1 rule)"}};
  info.make = [](const OptionMap& o) -> std::unique_ptr<Method> {
    OptionReader r(o, "test-pointmass");
    const int samples = r.getInt("samples", 2000, 10, 1000000);
    const double crash_at = r.getDouble("crash_at", -1.0, -1.0, 1e300);
    const double hang_at = r.getDouble("hang_at", -1.0, -1.0, 1e300);
    r.getInt("threads", 1, 1, 64);
    r.finish();
    return std::make_unique<TestPointMass>(samples, crash_at, hang_at);
  };
  return info;
}

const MethodInfo& lookupMethod(const std::string& name) {
  if (testMethodsEnabled()) {
    static const MethodInfo test_pm = testPointMassMethodInfo();
    if (name == test_pm.name) return test_pm;
  }
  return findMethod(name);
}

}  // namespace tebench
