// Randomised regression (Ruckig-style): every registered method on seeded random problems
// (tests/testing/random_problems.h), at eps2 = 0 and a positive value. Each answer must be
//   - an honest non-solved status (not_applicable, infeasible, iteration_limit, ...) with a
//     message, or
//   - solved/acceptable AND feasible as measured by the shared evaluator (torque and velocity
//     violation <= kFeasibilityTol relative to each limit) AND within the method's documented
//     accuracy of the best feasible cost any method found for that case.
// Anything else fails with the seed, the case and its problem file (replay it with
// `tebench solve --problem FILE --method M --eps2 E`), unless it matches kKnownIssues: then it is
// printed and counted as a known failure. Per-method statistics are printed at the end.
//
// Size: TEBENCH_RANDOM_CASES (default 1000, 10 in the sanitizer build) cases, seeds from
// TEBENCH_RANDOM_FIRST_SEED (default 0), split over kBlocks value-parameterised tests so that
// ctest runs the blocks in parallel. TEBENCH_RANDOM_SEED=N runs only seed N (in block 0).
// See docs/testing.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <iomanip>
#include <map>
#include <mutex>
#include <sstream>

#include <nlohmann/json.hpp>

#include "harness/evaluator.h"
#include "harness/registry.h"
#include "tests/testing/random_problems.h"
#include "tests/testing/test_size.h"

// The sanitizer build runs ~12x slower (~14 CPU-s per case): 10 cases there (each kind twice), enough to run every
// method on every kind of case under ASan/UBSan inside CI's time budget.
constexpr long kDefaultCases = tebench::testing::bySize(1000L, 10L);

namespace tebench {
namespace {

using testing::RandomCase;
using testing::CaseKind;

// A claimed solution is feasible when the evaluator's largest torque and velocity excess is at
// most this fraction of the limit (issue 12's feasibility tolerance: round-off in the evaluator's
// resampling is ~1e-12, so anything above 1e-6 is a real violation of the constraint).
constexpr double kFeasibilityTol = 1e-6;

constexpr int kBlocks = 10;

// The spatial family: a six- or seven-joint case costs ~2 CPU-s in Release (every method, two
// eps2; seeds 0-7 took 15.3 s of user time), so 8 cases (two of each kind) in two blocks; 2 in the
// sanitizer build (~12x slower: a tool line and a tool arc).
constexpr long kSpatialDefaultCases = tebench::testing::bySize(8L, 2L);
constexpr int kSpatialBlocks = 2;

long envInt(const char* name, long fallback) {
  const char* v = std::getenv(name);
  if (!v || !*v) return fallback;
  char* end = nullptr;
  const long x = std::strtol(v, &end, 10);
  if (*end != '\0' || x < 0) {
    ADD_FAILURE() << name << "=" << v << ": expected a non-negative integer";
    return fallback;
  }
  return x;
}

// Cheap settings for each method and the accuracy it promises at them: |cost - best| / best.
struct MethodSetup {
  OptionMap options;
  double cost_rtol;
};

const std::map<std::string, MethodSetup>& setups() {
  static const std::map<std::string, MethodSetup> s = {
      // Default CVODE tolerances (rtol 1e-12): motion time to ~1e-11 (docs/method-bangbang.md);
      // the reference may be an s-domain transcription with its own O(h^2) error, hence 1e-4.
      {"bangbang", {{{"time_limit_s", "5"}}, 1e-4}},
      // N = 100 intervals on the default graded grid. Since the final feasibility check (rows
      // tightened until the profile holds the limits to 1e-6) the cost is first order on saturated
      // arcs: 3.7e-4 above the optimum at N = 1000 on two-link-line (docs/method-ipopt.md), so
      // ~4e-3 at N = 100. Measured (cost - best) / best: <= 1.15e-2 over the 120 answers of the
      // 60-case run (seeds 0-59; uniform grid: 1.30e-2), and on the worst seeds known, 15, 70, 398
      // (the row tightening moves bounds inward by more than needed on a coarse grid; open,
      // issue 12): 1.15e-2, 1.39e-2, 2.68e-2 (uniform grid: 1.26e-2, 2.15e-2, 4.49e-2, for which
      // 0.1 was allowed): 5e-2, about twice the worst seen.
      {"ipopt", {{{"N", "100"}, {"time_limit_s", "5"}}, 5e-2}},
      // 30 Hermite-Simpson segments, refined where a segment straddles a switch of s'' (at most 6
      // halvings, docs/method-ipopt.md, "Mesh refinement"; with 3, seed 1378 ended 1.4e-2 above
      // ipopt's N = 100 answer and 2.6e-2 above the optimum), the rows tightened for what is left:
      // the residual is first order in the refined segments' length. Measured on seeds 0-99 (107
      // feasible answers of 118 applicable): none above 1e-2 of the best other method (before the
      // smooth-arc profile and the refinement: 32 answers 1-3.3 % above it); against ipopt at
      // N = 2000 the median error 3.0e-6, the largest 2.7e-3: 1e-2, ~3.7x the worst seen.
      {"ipopt-time", {{{"N", "30"}, {"time_limit_s", "5"}}, 1e-2}},
      // Shooting to a 1e-9 miss: integration accuracy (docs/method-pmp.md); reference error as
      // for bangbang.
      {"pmp", {{{"time_limit_s", "5"}}, 1e-4}},
      // Coarse grid: 100 stages x 300 velocity points, first order in both (docs/method-dp.md):
      // a few per cent; 10 % is the documented coarse-grid envelope.
      {"dp", {{{"stages", "100"}, {"velocity_points", "300"}, {"threads", "1"}, {"time_limit_s", "5"}}, 0.1}},
      // N = 1000: first order, |dT/T| <= 1.7 / N measured on random splines (docs/method-toppra.md),
      // but 5.24e-3 above bangbang on seed 398 (planar3r-spline, gravity): the grid's own error, not
      // the final check's tightening (1.9348052 with the check off, 1.9348054 with it; 7.0e-4 at
      // N = 8000, first order): 1e-2.
      {"toppra", {{{"N", "1000"}}, 1e-2}},
      // K = 12 coefficients (cheap): the convergence study of docs/method-nlopt.md gives ~7e-3 at
      // K = 10 at eps2 = 0 on two-link-line; on random spline paths (several knots for 11 spline
      // intervals) measured up to 4.5e-2 at eps2 = 0 (seed 24), and 0.107 on seed 214
      // (spatial3r-spline, gravity): the basis's error, the profile held feasible between the
      // samples by the exchange rounds (K = 16: 0.025, K = 24: 0.010 above toppra's 2.338;
      // toppra at N = 8000: 2.332): 0.15.
      {"nlopt", {{{"coefficients", "12"}, {"time_limit_s", "5"}}, 0.15}},
  };
  return s;
}

// How sharp the joint path is: L max_s |q''|_inf / max_s |q'|_inf, L the path length, i.e. the
// path length over the narrowest feature's width |q'| / |q''|; q'' from differences of q' at 2001
// points (an estimate: it classifies cases, it does not check anything). Smooth joint splines are
// at 1-10; a tool path that passes near the singular set (a wrist flip) reaches hundreds or
// thousands, where uniform s-grids of 100-1000 points resolve the feature with a few points.
double pathSharpness(const PathProblem& p) {
  constexpr int kSamples = 2000;
  const double h = p.length() / kSamples;
  double d1 = 0.0, d2 = 0.0;
  Eigen::VectorXd prev = p.evaluate(0.0).dq;
  for (int k = 1; k <= kSamples; ++k) {
    const Eigen::VectorXd dq = p.evaluate(k == kSamples ? p.length() : k * h).dq;
    d1 = std::max(d1, dq.lpNorm<Eigen::Infinity>());
    d2 = std::max(d2, (dq - prev).lpNorm<Eigen::Infinity>() / h);
    prev = dq;
  }
  return d1 > 0.0 ? p.length() * d2 / d1 : 0.0;
}
// Above this a case counts as sharp (the "sharp" tag).
constexpr double kSharpPath = 50.0;

// What is known about a case when classifying a failure.
struct CaseTags {
  CaseKind kind;
  bool gravity, velocity_limits, zero_inertia;
  double eps2;
  double sharpness;  // pathSharpness() of the case
};

// Failure kinds.
constexpr const char* kViolation = "claimed solved but infeasible";
constexpr const char* kInaccurate = "solved but outside its accuracy";
constexpr const char* kUnmeasurable = "solved but the profile cannot be evaluated";
constexpr const char* kNoMessage = "non-solved status without a message";
constexpr const char* kThrew = "threw an exception";

// Known failures, each with its issue. The integrator removes entries as the fixes land; an entry
// that no longer matches anything is harmless but should be removed (the summary prints how
// often each one fired).
struct KnownIssue {
  std::string method;
  std::string failure;  // one of the failure kinds above
  std::string when;     // human-readable condition
  std::function<bool(const CaseTags&)> applies;
  int issue;  // 0: no issue filed; the reason is in `when` and docs/testing.md
  // The largest excess this known issue covers, from the measured envelope; anything larger is a
  // new failure. For kViolation the violation relative to the limit, for kInaccurate the cost's
  // (cost - best) / best. Infinity: not yet bounded.
  double cap = INFINITY;
};

const std::vector<KnownIssue>& knownIssues() {
  const auto sharp = [](const CaseTags& t) { return t.sharpness > kSharpPath; };
  static const std::vector<KnownIssue> k = {
      // None at present (issue 12). Every method checks its profile as the evaluator reads it and
      // flags what exceeds the tolerance (methods/common/limit_check.h): no kViolation entries
      // (ipopt's and ipopt-time's fired 0 times in the 1000-case run before their removal).
      // (pmp: no entry. Its profile is the converged run scaled by s_f / s_end, so it ends at
      // (s_f, 0) exactly, with s' > 0 at every sample before: it cannot stop short of s_f. The
      // former entry for that fired 0 times in a 200-case run.)
      // (ipopt-time: a profile at rest inside the path is flagged numerical_failure by the method,
      // and its answers within 1e-2 since the mesh refinement: no kInaccurate or kUnmeasurable
      // entries.)
      //
      // Sharp paths (the spatial family's tool paths that pass near the singular set: pathSharpness
      // above kSharpPath, 8 of the 150 tool paths of seeds 0-299): the grid methods at the cheap
      // grids put a few points across a feature of width ~L / sharpness, and their cost converges
      // with the grid (toppra on spatial seed 21 without its velocity limits: 2.5e-2, 7.0e-3,
      // 1.9e-3, 4.9e-4 above bangbang at N = 1000, 4000, 16000, 64000, second order; with them
      // 2.4e-2, 6.9e-3, 1.8e-3 up to N = 16000) but far above the smooth-path accuracy of
      // setups(). Not a wrong answer: each is feasible and converges; a grid graded by the path's
      // sharpness would fix it (not filed). Caps: about twice the largest seen on spatial seeds
      // 0-299 (docs/testing.md).
      {"dp", kInaccurate, "sharp path (near-singular tool path), coarse uniform grid", sharp, 0, 0.4},
      {"ipopt", kInaccurate, "sharp path (near-singular tool path), coarse grid", sharp, 0, 0.12},
      {"toppra", kInaccurate, "sharp path (near-singular tool path), uniform grid", sharp, 0, 0.1},
  };
  return k;
}

// `excess`: the violation (kViolation) or the relative cost error (kInaccurate) of the answer.
const KnownIssue* findKnown(const std::string& method, const std::string& failure, const CaseTags& t,
                            double excess) {
  for (const auto& k : knownIssues())
    if (k.method == method && k.failure == failure && k.applies(t) &&
        !((failure == kViolation || failure == kInaccurate) && !(excess <= k.cap)))
      return &k;
  return nullptr;
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  const auto mid = v.begin() + static_cast<long>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

struct MethodStats {
  long answers = 0, feasible = 0, honest = 0, claimed_infeasible = 0, inaccurate = 0, other_failures = 0;
  long known = 0, unknown = 0;
  std::map<std::string, long> statuses;
  std::vector<double> rel_error, solve_time;
  double max_violation = 0.0;  // largest evaluator violation of a claimed solution
  double total_time_s = 0.0;  // wall time of every solveSweep call (what the method costs this test)
};

struct Stats {
  std::mutex mu;
  long cases = 0;
  double wall_s = 0.0;
  std::map<std::string, long> case_tags;  // how many cases of each kind and property
  std::map<std::string, MethodStats> methods;
  std::map<const KnownIssue*, long> known_hits;
  std::map<const KnownIssue*, double> known_max_excess;  // largest violation or cost error each one covered

  void print(std::ostream& os, const std::string& title) {
    std::lock_guard<std::mutex> lock(mu);
    os << "\n=== random regression: " << title << ": " << cases << " cases, " << std::fixed << std::setprecision(1)
       << wall_s << " s ===\ncases:";
    for (const auto& [tag, count] : case_tags) os << " " << tag << "=" << count;
    os << "\n";
    os << std::left << std::setw(11) << "method" << std::right << std::setw(8) << "answers" << std::setw(10) << "feasible"
       << std::setw(9) << "honest" << std::setw(12) << "infeas.claim" << std::setw(11) << "inaccurate"
       << std::setw(8) << "other" << std::setw(8) << "known" << std::setw(9) << "unknown" << std::setw(13)
       << "med.rel.err" << std::setw(12) << "med.time_s" << std::setw(12) << "total_s" << std::setw(11) << "max.viol" << "\n";
    for (auto& [name, m] : methods) {
      const double n = std::max<double>(1.0, static_cast<double>(m.answers));
      auto pct = [&](long x) {
        std::ostringstream p;
        p << std::fixed << std::setprecision(1) << 100.0 * static_cast<double>(x) / n << "%";
        return p.str();
      };
      os << std::left << std::setw(11) << name << std::right << std::setw(8) << m.answers << std::setw(10)
         << pct(m.feasible) << std::setw(9) << pct(m.honest) << std::setw(12) << pct(m.claimed_infeasible)
         << std::setw(11) << pct(m.inaccurate) << std::setw(8) << pct(m.other_failures) << std::setw(8) << m.known
         << std::setw(9) << m.unknown << std::setw(13) << std::scientific << std::setprecision(2) << median(m.rel_error)
         << std::setw(12) << median(m.solve_time) << std::fixed << std::setprecision(1) << std::setw(12)
         << m.total_time_s << std::setw(11) << std::scientific << std::setprecision(1) << m.max_violation
         << std::fixed << "\n";
      os << "    statuses:";
      for (const auto& [st, count] : m.statuses) os << " " << st << "=" << count;
      os << "\n";
    }
    if (!known_hits.empty()) {
      os << "known failures (kKnownIssues):\n";
      for (const auto& [k, count] : known_hits) {
        os << "  " << count << "x " << k->method << ": " << k->failure << " - " << k->when;
        if (k->issue > 0) os << " (issue " << k->issue << ")";
        if (known_max_excess.count(k))
          os << std::scientific << std::setprecision(2)
             << (k->failure == kViolation ? ", largest violation " : ", largest relative cost error ")
             << known_max_excess[k] << " (cap " << k->cap << ")" << std::fixed;
        os << "\n";
      }
    }
  }
};

Stats& globalStats() {
  static Stats s;
  return s;
}

struct Answer {
  std::string method;
  Solution sol;
  Metrics metrics;
  bool feasible = false;
  double violation = NAN;  // the evaluator's max torque/velocity violation
  std::string failure;  // empty: fine
  std::string detail;
};

// Which generator a case comes from, for the replay hint.
enum class Family { kPlanar, kSpatial };

std::string replayText(const RandomCase& c, Family family, const std::string& method, double eps2) {
  std::ostringstream os;
  os << "  " << c.description << "\n  replay: save the JSON below as case.json, then\n"
     << "    tebench solve --problem case.json --method " << method << " --eps2 " << eps2 << "\n";
  if (family == Family::kPlanar)
    os << "  (regression test: TEBENCH_RANDOM_SEED=" << c.seed << " build/tests/random_regression_test)\n";
  else
    os << "  (regression test: TEBENCH_SPATIAL_SEED=" << c.seed
       << " build/tests/random_regression_test --gtest_filter='*Spatial*')\n";
  os << c.json << "\n";
  return os.str();
}

// Runs every method on one case, checks the answers, and adds them to `stats`.
void runCase(const RandomCase& c, Family family, Stats& stats, int& printed_known) {
  const std::uint64_t seed = c.seed;
  const PathProblem problem = c.problem();
  const bool zero_inertia = !problem.zeroInertiaPoints(400).empty();
  const double sharpness = pathSharpness(problem);

  std::map<std::string, std::vector<Solution>> sols;
  std::map<std::string, double> wall_s;
  for (const auto& info : methodRegistry()) {
    const auto it = setups().find(info.name);
    if (it == setups().end()) {
      ADD_FAILURE() << "method " << info.name << " has no setup in tests/random_regression_test.cpp";
      continue;
    }
    std::vector<Solution> out;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      out = info.make(it->second.options)->solveSweep(problem, c.eps2);
    } catch (const std::exception& e) {
      out.assign(c.eps2.size(), failedSolution(Status::kError, std::string("exception: ") + e.what()));
      out[0].details.text["threw"] = "1";
    }
    wall_s[info.name] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(out.size(), c.eps2.size()) << info.name;
    out.resize(c.eps2.size(), failedSolution(Status::kError, "missing from the sweep"));
    sols[info.name] = std::move(out);
  }

  for (size_t k = 0; k < c.eps2.size(); ++k) {
    const double eps2 = c.eps2[k];
    std::vector<Answer> answers;
    for (auto& [name, v] : sols) {
      Answer a;
      a.method = name;
      a.sol = v[k];
      if (a.sol.details.text.count("threw")) {
        a.failure = kThrew;
        a.detail = a.sol.message;
      } else if (hasProfile(a.sol.status)) {
        // The evaluator's error estimate (a second reading at twice the resolution) is not used
        // here and would cost two thirds of the evaluation time.
        EvalOptions eval;
        eval.estimate_error = false;
        a.metrics = evaluate(problem, a.sol, eps2, eval);
        if (!a.metrics.valid) {
          a.failure = kUnmeasurable;
          a.detail = a.metrics.error;
        } else {
          const double viol = std::max(a.metrics.max_torque_violation, a.metrics.max_velocity_violation);
          a.violation = viol;
          // A method's final check may keep a flagged profile as `acceptable` (pmp), naming the
          // excess it measured: honest, not a claim of feasibility.
          const auto& num = a.sol.details.numbers;
          const bool declared = a.sol.status == Status::kAcceptable &&
                                a.sol.message.find("exceeds the limits by") != std::string::npos &&
                                num.count("checked_torque_violation") &&
                                std::max(num.at("checked_torque_violation"), num.at("checked_velocity_violation")) >
                                    kFeasibilityTol;
          if (declared) {
            // counted as honest below (no failure, not feasible)
          } else if (!(viol <= kFeasibilityTol)) {
            a.failure = kViolation;
            std::ostringstream os;
            os << "torque violation " << a.metrics.max_torque_violation << ", velocity violation "
               << a.metrics.max_velocity_violation << " (tolerance " << kFeasibilityTol << ")";
            a.detail = os.str();
          } else {
            a.feasible = true;
          }
        }
      } else if (a.sol.message.empty()) {
        a.failure = kNoMessage;
      }
      answers.push_back(std::move(a));
    }
    double best = INFINITY;
    std::string best_method;
    for (const auto& a : answers)
      if (a.feasible && a.metrics.cost < best) {
        best = a.metrics.cost;
        best_method = a.method;
      }
    const CaseTags tags{c.kind, c.gravity, c.velocity_limits, zero_inertia, eps2, sharpness};
    std::lock_guard<std::mutex> lock(stats.mu);
    for (auto& a : answers) {
      MethodStats& ms = stats.methods[a.method];
      ++ms.answers;
      ++ms.statuses[toString(a.sol.status)];
      if (std::isfinite(a.violation)) ms.max_violation = std::max(ms.max_violation, a.violation);
      // Time of the answers that carry a profile (a not_applicable answer takes microseconds).
      if (hasProfile(a.sol.status) && std::isfinite(a.sol.solve_time_s)) ms.solve_time.push_back(a.sol.solve_time_s);
      // Error statistics against the best feasible answer of another method (also for the
      // infeasible profiles, whose cost may lie below it).
      double other = INFINITY;
      for (const auto& b : answers)
        if (b.feasible && b.method != a.method && b.metrics.cost < other) other = b.metrics.cost;
      if (a.metrics.valid && std::isfinite(other)) ms.rel_error.push_back(std::abs(a.metrics.cost - other) / other);
      double rel = NAN;
      if (a.feasible) {
        rel = (a.metrics.cost - best) / best;
        if (rel > setups().at(a.method).cost_rtol) {
          a.failure = kInaccurate;
          std::ostringstream os;
          os << "cost " << std::setprecision(10) << a.metrics.cost << " is " << std::setprecision(3) << rel
             << " above the best feasible cost " << std::setprecision(10) << best << " (" << best_method
             << "); tolerance " << setups().at(a.method).cost_rtol;
          a.detail = os.str();
          ++ms.inaccurate;
        } else {
          ++ms.feasible;
        }
      } else if (a.failure.empty()) {
        ++ms.honest;
      } else if (a.failure == kViolation) {
        ++ms.claimed_infeasible;
      } else {
        ++ms.other_failures;
      }
      if (a.failure.empty()) continue;
      std::ostringstream what;
      what << a.method << " at eps2 = " << eps2 << ": " << a.failure << ": " << a.detail << " [status "
           << toString(a.sol.status) << ": " << a.sol.message << "]";
      const double excess = a.failure == kInaccurate ? rel : a.violation;
      if (const KnownIssue* known = findKnown(a.method, a.failure, tags, excess)) {
        ++ms.known;
        ++stats.known_hits[known];
        if (std::isfinite(excess) && (a.failure == kViolation || a.failure == kInaccurate))
          stats.known_max_excess[known] = std::max(stats.known_max_excess[known], excess);
        if (printed_known < 5) {
          ++printed_known;
          std::cout << "known failure (" << (known->issue > 0 ? "issue " + std::to_string(known->issue) : "no issue")
                    << "), " << (family == Family::kPlanar ? "seed " : "spatial seed ") << seed << ": " << what.str()
                    << "\n";
        }
      } else {
        ++ms.unknown;
        ADD_FAILURE() << what.str() << "\n" << replayText(c, family, a.method, eps2);
      }
    }
  }
  std::lock_guard<std::mutex> lock(stats.mu);
  for (const auto& [name, w] : wall_s) stats.methods[name].total_time_s += w;
  ++stats.cases;
  ++stats.case_tags[testing::toString(c.kind)];
  if (c.gravity) ++stats.case_tags["gravity"];
  if (c.velocity_limits) ++stats.case_tags["velocity_limits"];
  if (zero_inertia) ++stats.case_tags["zero_inertia"];
  if (sharpness > kSharpPath) ++stats.case_tags["sharp"];
}

// Runs the cases of `seeds` from one family, prints their statistics and adds them to the
// whole-run statistics (printed when the program ends).
void runSeeds(const std::vector<std::uint64_t>& seeds, Family family, const std::string& title) {
  Stats local;
  int printed_known = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (const auto seed : seeds) {
    SCOPED_TRACE((family == Family::kPlanar ? "seed " : "spatial seed ") + std::to_string(seed));
    runCase(family == Family::kPlanar ? testing::randomCase(seed) : testing::spatialCase(seed), family, local,
            printed_known);
  }
  local.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  local.print(std::cout, title);
  // Merge into the whole-run statistics, printed when the program ends.
  Stats& g = globalStats();
  std::lock_guard<std::mutex> lock(g.mu);
  g.cases += local.cases;
  for (const auto& [tag, n] : local.case_tags) g.case_tags[tag] += n;
  g.wall_s += local.wall_s;
  for (auto& [name, m] : local.methods) {
    MethodStats& t = g.methods[name];
    t.answers += m.answers;
    t.feasible += m.feasible;
    t.honest += m.honest;
    t.claimed_infeasible += m.claimed_infeasible;
    t.inaccurate += m.inaccurate;
    t.other_failures += m.other_failures;
    t.total_time_s += m.total_time_s;
    t.max_violation = std::max(t.max_violation, m.max_violation);
    t.known += m.known;
    t.unknown += m.unknown;
    for (const auto& [st, n] : m.statuses) t.statuses[st] += n;
    t.rel_error.insert(t.rel_error.end(), m.rel_error.begin(), m.rel_error.end());
    t.solve_time.insert(t.solve_time.end(), m.solve_time.begin(), m.solve_time.end());
  }
  for (const auto& [k, n] : local.known_hits) g.known_hits[k] += n;
  for (const auto& [k, v] : local.known_max_excess) g.known_max_excess[k] = std::max(g.known_max_excess[k], v);
}

// The seeds of block `block` of `blocks`: the value of the variable `only_var` alone (in block 0)
// when it is set, else first .. first + total - 1 split evenly.
std::vector<std::uint64_t> blockSeeds(int block, int blocks, long total, long first, const char* only_var) {
  std::vector<std::uint64_t> seeds;
  if (std::getenv(only_var)) {
    if (block == 0) seeds.push_back(static_cast<std::uint64_t>(envInt(only_var, 0)));
  } else {
    const long per = (total + blocks - 1) / blocks;
    for (long i = block * per; i < std::min(total, (block + 1) * per); ++i)
      seeds.push_back(static_cast<std::uint64_t>(first + i));
  }
  return seeds;
}

class RandomRegression : public ::testing::TestWithParam<int> {};

TEST_P(RandomRegression, EveryMethodFeasibleAndAccurateOrHonest) {
  const int block = GetParam();
  const std::vector<std::uint64_t> seeds =
      blockSeeds(block, kBlocks, envInt("TEBENCH_RANDOM_CASES", kDefaultCases), envInt("TEBENCH_RANDOM_FIRST_SEED", 0),
                 "TEBENCH_RANDOM_SEED");
  runSeeds(seeds, Family::kPlanar, "block " + std::to_string(block));
}

INSTANTIATE_TEST_SUITE_P(SeedBlocks, RandomRegression, ::testing::Range(0, kBlocks));

// The spatial family (testing::spatialCase: PUMA 560 from its DH table and its URDF, the Panda's
// URDF; tool lines, tool arcs and joint splines; motors, gravity, velocity limits) under the same
// contract. Its size: TEBENCH_SPATIAL_CASES (default kSpatialDefaultCases) cases from
// TEBENCH_SPATIAL_FIRST_SEED (default 0), or TEBENCH_SPATIAL_SEED=N alone.
class RandomSpatial : public ::testing::TestWithParam<int> {};

TEST_P(RandomSpatial, EveryMethodFeasibleAndAccurateOrHonest) {
  const int block = GetParam();
  const std::vector<std::uint64_t> seeds =
      blockSeeds(block, kSpatialBlocks, envInt("TEBENCH_SPATIAL_CASES", kSpatialDefaultCases),
                 envInt("TEBENCH_SPATIAL_FIRST_SEED", 0), "TEBENCH_SPATIAL_SEED");
  runSeeds(seeds, Family::kSpatial, "spatial block " + std::to_string(block));
}

INSTANTIATE_TEST_SUITE_P(SeedBlocks, RandomSpatial, ::testing::Range(0, kSpatialBlocks));

// Cases on which a method used to return `solved` with a profile over the limits (measured by this
// test before the final check, methods/common/limit_check.h, with the setups above): seed, the
// method, and the largest violation the evaluator measured then. Now each answer is feasible as the
// evaluator measures it, or not solved with a reason naming the excess.
TEST(RandomProblems, FormerlyInfeasibleClaimsAreFeasibleOrFlagged) {
  struct Former {
    std::uint64_t seed;
    const char* method;
    double violation_before;
  };
  const std::vector<Former> cases = {
      {0, "dp", 5.5e-4},     {2, "dp", 6.4e-3},     {3, "dp", 7.8e-4},      {0, "toppra", 1.6e-5},
      {2, "toppra", 6.8e-6}, {3, "toppra", 8.3e-6}, {0, "bangbang", 1.5e-6}, {3, "bangbang", 3.7e-5},
      {2, "nlopt", 9.8e-5},  {3, "nlopt", 5.3e-5},  {7, "nlopt", 9.5e-5},   {6, "pmp", 7.8e-6},
  };
  int feasible = 0, flagged = 0;
  for (const Former& f : cases) {
    const RandomCase c = testing::randomCase(f.seed);
    const PathProblem problem = c.problem();
    const MethodInfo* info = nullptr;
    for (const auto& m : methodRegistry())
      if (m.name == f.method) info = &m;
    ASSERT_NE(info, nullptr) << f.method;
    const std::vector<Solution> sols = info->make(setups().at(f.method).options)->solveSweep(problem, c.eps2);
    ASSERT_EQ(sols.size(), c.eps2.size());
    for (size_t k = 0; k < sols.size(); ++k) {
      const Solution& sol = sols[k];
      SCOPED_TRACE(std::string(f.method) + ", seed " + std::to_string(f.seed) +
                   ", eps2 = " + std::to_string(c.eps2[k]) + ": " + sol.message);
      std::printf("  seed %d %-8s eps2 = %-9.3g (violation before %.1e): %s\n", static_cast<int>(f.seed), f.method,
                  c.eps2[k], f.violation_before, toString(sol.status));
      if (hasProfile(sol.status)) {
        EvalOptions eval;
        eval.estimate_error = false;
        const Metrics m = evaluate(problem, sol, c.eps2[k], eval);
        ASSERT_TRUE(m.valid) << m.error;
        const double viol = std::max(m.max_torque_violation, m.max_velocity_violation);
        if (sol.status == Status::kAcceptable && sol.message.find("exceeds the limits by") != std::string::npos) {
          EXPECT_GT(viol, kFeasibilityTol);  // pmp's flag keeps the profile: the excess it names is real
          ++flagged;
        } else {
          EXPECT_LE(viol, kFeasibilityTol);
          ++feasible;
        }
      } else if (sol.status != Status::kNotApplicable) {
        // The final check's flag names the excess, the joint and where (nlopt's own check at its
        // check points answers `infeasible` and names the violation).
        if (sol.status == Status::kInfeasible && std::string(f.method) == "nlopt") {
          EXPECT_NE(sol.message.find("between the constraint samples"), std::string::npos);
        } else {
          EXPECT_EQ(sol.status, Status::kNumericalFailure);
          EXPECT_NE(sol.message.find("exceeds the limits by"), std::string::npos);
          EXPECT_NE(sol.message.find(" at s = "), std::string::npos);
        }
        EXPECT_GT(sol.details.numbers.at("checked_torque_violation") +
                      sol.details.numbers.at("checked_velocity_violation"),
                  kFeasibilityTol);
        ++flagged;
      }
    }
  }
  std::printf("formerly infeasible claims: %d answers now feasible, %d flagged\n", feasible, flagged);
}

// Joint speeds between the grid points: dp and toppra capped b = s'^2 by the velocity limits at
// their grid points only, and their final check flagged the joint speeds that |q'| peaking between
// them pushed over the limit: numerical_failure on spatial seeds 2 and 3 at the setups() grids (on
// the command line's default grids: dp 1.1e-3 and 2.9e-4 over, toppra 2.9e-6 on seed 2), and on
// 19 of the 80 dp answers and 6 of the 40 toppra answers of planar seeds 0-39 (now 2 and 0), 160
// of 600 and 56 of 300 on spatial seeds 0-299 (now 16 and 1). Their tightening rounds now lower
// the cap at both ends of such an interval: each answer is solved, feasible as the evaluator
// measures it, and within the method's accuracy of bangbang's.
TEST(RandomProblems, JointSpeedsBetweenGridPointsAreTightened) {
  for (const std::uint64_t seed : {2u, 3u}) {
    const RandomCase c = testing::spatialCase(seed);
    ASSERT_TRUE(c.velocity_limits) << c.description;
    const PathProblem problem = c.problem();
    std::map<std::string, double> cost;
    for (const char* method : {"bangbang", "dp", "toppra"}) {
      const MethodInfo* info = nullptr;
      for (const auto& m : methodRegistry())
        if (m.name == method) info = &m;
      ASSERT_NE(info, nullptr) << method;
      const Solution sol = info->make(setups().at(method).options)->solve(problem, 0.0);
      SCOPED_TRACE(std::string(method) + ", " + c.description + ": " + sol.message);
      ASSERT_EQ(sol.status, Status::kSolved);
      EvalOptions eval;
      eval.estimate_error = false;
      const Metrics m = evaluate(problem, sol, 0.0, eval);
      ASSERT_TRUE(m.valid) << m.error;
      EXPECT_LE(std::max(m.max_torque_violation, m.max_velocity_violation), kFeasibilityTol);
      if (std::string(method) != "bangbang") {
        EXPECT_GE(sol.details.numbers.at("tightening_rounds"), 1.0);
      }
      cost[method] = m.cost;
    }
    for (const char* method : {"dp", "toppra"})
      EXPECT_LE((cost[method] - cost["bangbang"]) / cost["bangbang"], setups().at(method).cost_rtol) << method;
  }
}

// The generator itself: deterministic, and every case loads and is what it says.
TEST(RandomProblems, SameSeedSameCaseAndEveryCaseLoads) {
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    const RandomCase a = testing::randomCase(seed), b = testing::randomCase(seed);
    EXPECT_EQ(a.json, b.json) << seed;
    const PathProblem p = a.problem();
    EXPECT_EQ(p.dof(), a.kind == CaseKind::kPlanar3RSpline || a.kind == CaseKind::kSpatial3RSpline ? 3 : 2);
    EXPECT_EQ(p.limits().velocity_max.size() != 0, a.velocity_limits) << a.description;
    EXPECT_NO_THROW(p.checkHoldable());
    EXPECT_NO_THROW(p.checkRestToRest());
    ASSERT_EQ(a.eps2.size(), 2u);
    EXPECT_EQ(a.eps2[0], 0.0);
    EXPECT_GT(a.eps2[1], 0.0);
  }
  EXPECT_NE(testing::randomCase(1).json, testing::randomCase(6).json);
}

// The spatial generator: deterministic, every case loads, has the arm's joint count, stays inside
// its joint limits, and the family's variety is there (both PUMA models, motors, each kind).
TEST(RandomProblems, SpatialCasesLoadAndStayInsideTheJointLimits) {
  std::map<std::string, int> seen;
  for (std::uint64_t seed = 0; seed < testing::bySize<std::uint64_t>(24, 4); ++seed) {
    const RandomCase a = testing::spatialCase(seed);
    EXPECT_EQ(a.json, testing::spatialCase(seed).json) << seed;
    const PathProblem p = a.problem();
    const bool panda = a.kind == CaseKind::kPandaSpline;
    EXPECT_EQ(p.dof(), panda ? 7 : 6) << a.description;
    EXPECT_EQ(p.limits().velocity_max.size() != 0, a.velocity_limits) << a.description;
    EXPECT_NO_THROW(p.checkHoldable());
    EXPECT_NO_THROW(p.checkRestToRest());
    ASSERT_EQ(a.eps2.size(), 2u);
    EXPECT_GT(a.eps2[1], 0.0);
    const nlohmann::json doc = nlohmann::json::parse(a.json);
    if (!panda) {
      // The PUMA's joint limits (Wang & Chen 1991, as in the catalogue's tool paths).
      const std::vector<double> lo = {-2.792527, -0.785398, -3.926991, -1.919862, -1.745329, -4.642576};
      const std::vector<double> hi = {2.792527, 3.926991, 0.785398, 2.96706, 1.745329, 4.642576};
      for (int k = 0; k <= 100; ++k) {
        const Eigen::VectorXd q = p.evaluate(p.length() * k / 100).q;
        for (int i = 0; i < 6; ++i) {
          EXPECT_GE(q[i], lo[static_cast<size_t>(i)]) << a.description;
          EXPECT_LE(q[i], hi[static_cast<size_t>(i)]) << a.description;
        }
      }
    }
    ++seen[testing::toString(a.kind)];
    ++seen[doc["robot"]["type"].get<std::string>()];
    if (a.description.find(", motors") != std::string::npos) ++seen["motors"];
    if (a.gravity) ++seen["gravity"];
  }
  for (const char* tag : {"puma560-tool-line", "puma560-tool-arc", "puma560-spline", "panda-spline", "serial_dh",
                          "urdf", "motors", "gravity"})
    EXPECT_GT(seen[tag], 0) << tag;
}

// Reversing splines do reverse: some q_i' changes sign inside the path.
TEST(RandomProblems, ReversingSplinesHaveAJointAtRestInside) {
  int checked = 0;
  for (std::uint64_t seed = 2; seed < 200; seed += 5) {
    const RandomCase c = testing::randomCase(seed);
    ASSERT_EQ(c.kind, CaseKind::kReversingSpline);
    const PathProblem p = c.problem();
    const Eigen::VectorXd d0 = p.evaluate(0.0).dq;
    bool reverses = false;
    for (int k = 1; k <= 400 && !reverses; ++k) {
      const Eigen::VectorXd d = p.evaluate(p.length() * k / 400).dq;
      for (int i = 0; i < p.dof(); ++i) reverses |= d[i] * d0[i] < 0.0;
    }
    EXPECT_TRUE(reverses) << c.description;
    ++checked;
  }
  EXPECT_GT(checked, 30);
}

class PrintTotals : public ::testing::Environment {
 public:
  void TearDown() override {
    if (globalStats().cases > 0) globalStats().print(std::cout, "all blocks run in this process");
  }
};
const auto* const kPrintTotals = ::testing::AddGlobalTestEnvironment(new PrintTotals);

}  // namespace
}  // namespace tebench
