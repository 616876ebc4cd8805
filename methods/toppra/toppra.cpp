#include "methods/toppra/toppra.h"

#include "methods/common/limit_check.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <new>
#include <sstream>
#include <tuple>
#include <utility>
#include <vector>

namespace tebench {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// A controllable set whose bounds cross by less than this (relative to the size of x there) is
// rounding of a set that is a single point (e.g. where two limits meet the strip of K_{i+1} at one
// vertex): it is taken as the point between them.
constexpr double kCollapseRelTol = 1e-12;
// Rounding of a torque m u + c x + g relative to the limit range, on top of the tolerance, in the
// final check of the grid-point torques.
constexpr double kExcessRounding = 1e-12;
// An extra grid point (breakpoint, zero-inertia point) closer than this fraction of the uniform
// spacing to a uniform point replaces it instead of adding a sliver interval.
constexpr double kSnapFraction = 0.05;
// Largest grid accepted: m, c, g of every point are stored (3 n doubles a point).
constexpr int kMaxIntervals = 50'000'000;
// Tightening rounds of the final check at most, and by how much more than the measured excess
// each round moves an interval's limits inward (as ipopt's final check: a hedge against the shift
// of the optimum that the tightening itself causes).
constexpr int kMaxTightenings = 4;
constexpr double kTightenFactor = 1.2;

// One constraint of the step's 2-variable LP, solved for u = s'':
//   upper bound on u:  alpha u <= beta + gamma x   (alpha > 0)
//   lower bound on u:  alpha u >= beta + gamma x   (alpha > 0)
struct UBound {
  double alpha, beta, gamma;
};

// The data of the grid, computed once per solve.
struct Grid {
  int n = 0, N = 0;
  std::vector<double> s;       // N + 1 points, s_0 = 0, s_N = s_f
  std::vector<double> m, c, g; // (N + 1) * n
  std::vector<double> xv;      // velocity cap on x = s'^2 at each point (kInf: none)
  std::vector<double> range;   // tau_max - tau_min per joint
  // Per interval i and joint j (index i n + j): how far the tightening rounds moved the upper and
  // lower torque limit of the interval inward (torque units, >= 0; zero on the first pass).
  std::vector<double> tighten_hi, tighten_lo;
};

// The constraints of one step in (u, x): every bound on u goes to up / lo, bounds on x alone
// narrow [xlo, xhi].
struct Constraints {
  std::vector<UBound> up, lo;
  double xlo = 0.0, xhi = kInf;
};

// Adds L <= m u + c x <= U.
void addRow(double m, double c, double L, double U, Constraints& C) {
  if (m > 0.0) {
    C.up.push_back({m, U, -c});
    C.lo.push_back({m, L, -c});
  } else if (m < 0.0) {
    C.up.push_back({-m, -L, c});
    C.lo.push_back({-m, -U, c});
  } else if (c > 0.0) {  // c x in [L, U]: a bound on x only (m_j = 0 exactly)
    C.xlo = std::max(C.xlo, L / c);
    C.xhi = std::min(C.xhi, U / c);
  } else if (c < 0.0) {
    C.xlo = std::max(C.xlo, U / c);
    C.xhi = std::min(C.xhi, L / c);
  } else if (L > 0.0 || U < 0.0) {
    C.xlo = kInf;
    C.xhi = -kInf;
  }
}

// The constraints of the step from point i with the torque limits widened by slack * range:
// the torque at s_i (collocation); with `interpolation` (i < N) also the torque at s_{i+1} with the
// same u, where x_{i+1} = x + 2 Delta u makes it (m_{i+1} + 2 Delta c_{i+1}) u + c_{i+1} x + g_{i+1}.
void assemble(const Grid& G, const Limits& lim, int i, double slack, bool interpolation, Constraints& C) {
  C.up.clear();
  C.lo.clear();
  C.xlo = 0.0;
  C.xhi = G.xv[static_cast<size_t>(i)];
  const size_t o = static_cast<size_t>(i) * static_cast<size_t>(G.n);
  const bool tightened = i < G.N && !G.tighten_hi.empty();
  auto lower = [&](int j) { return lim.tau_min[j] - slack * G.range[j] + (tightened ? G.tighten_lo[o + j] : 0.0); };
  auto upper = [&](int j) { return lim.tau_max[j] + slack * G.range[j] - (tightened ? G.tighten_hi[o + j] : 0.0); };
  for (int j = 0; j < G.n; ++j) {
    const double lo = lower(j), hi = upper(j);
    addRow(G.m[o + j], G.c[o + j], lo - G.g[o + j], hi - G.g[o + j], C);
  }
  if (!interpolation || i >= G.N) return;
  const size_t o1 = o + static_cast<size_t>(G.n);
  const double two_delta = 2.0 * (G.s[static_cast<size_t>(i) + 1] - G.s[static_cast<size_t>(i)]);
  for (int j = 0; j < G.n; ++j) {
    const double lo = lower(j), hi = upper(j);
    addRow(G.m[o1 + j] + two_delta * G.c[o1 + j], G.c[o1 + j], lo - G.g[o1 + j], hi - G.g[o1 + j], C);
  }
}

// The projection on x of the polygon {(u, x) : every bound in C}: u can be chosen iff every lower
// bound is below every upper bound, and each such pair is one linear inequality in x (Fourier-
// Motzkin elimination of u, exact; (n + 1)^2 pairs with the strip of K_{i+1}). No division by
// alpha: a joint with m_j ~ 0 gives the pair inequality of its own x bound, continuously.
std::pair<double, double> projectX(const Constraints& C) {
  double xlo = C.xlo, xhi = C.xhi;
  for (const UBound& a : C.up) {
    for (const UBound& b : C.lo) {
      // b.alpha (a.beta + a.gamma x) >= a.alpha (b.beta + b.gamma x):  A x >= B
      const double A = b.alpha * a.gamma - a.alpha * b.gamma;
      const double B = a.alpha * b.beta - b.alpha * a.beta;
      if (A > 0.0) {
        xlo = std::max(xlo, B / A);
      } else if (A < 0.0) {
        xhi = std::min(xhi, B / A);
      } else if (B > 0.0) {
        return {kInf, -kInf};
      }
    }
  }
  return {xlo, xhi};
}

// Largest (first) and smallest (second) u allowed by C at a given x.
std::pair<double, double> uRange(const Constraints& C, double x) {
  double hi = kInf, lo = -kInf;
  for (const UBound& a : C.up) hi = std::min(hi, (a.beta + a.gamma * x) / a.alpha);
  for (const UBound& b : C.lo) lo = std::max(lo, (b.beta + b.gamma * x) / b.alpha);
  return {hi, lo};
}

std::string describeGrid(const ToppraOptions& o) {
  return "N = " + std::to_string(o.N) +
         (o.grid == ToppraOptions::Grid::kUniform ? ", uniform grid" : ", grid with breakpoints") +
         (o.scheme == ToppraOptions::Scheme::kCollocation ? ", collocation" : ", interpolation");
}

// The s grid: N uniform intervals, plus (kBreakpoints) the path's breakpoints and zero-inertia
// points. An extra point within kSnapFraction h of an interior uniform point that has not moved yet
// replaces it; one within 1e-6 of that distance of an end or of a moved point is that point up to
// rounding and is dropped; any other is added.
std::vector<double> makeGrid(const PathProblem& problem, const ToppraOptions& o, int* extra_points) {
  const double sf = problem.length(), h = sf / o.N;
  std::vector<double> s(static_cast<size_t>(o.N) + 1);
  for (int k = 0; k <= o.N; ++k) s[static_cast<size_t>(k)] = (k == o.N) ? sf : k * h;
  *extra_points = 0;
  if (o.grid == ToppraOptions::Grid::kUniform) return s;
  std::vector<double> extra = problem.path().breakpoints();
  for (double z : problem.zeroInertiaPoints()) extra.push_back(z);
  std::vector<char> moved(s.size(), 0);
  std::vector<double> added;
  for (double e : extra) {
    if (!(e > 0.0 && e < sf)) continue;
    const long k = std::lround(e / h);
    if (k > 0 && k < o.N && std::abs(e - s[static_cast<size_t>(k)]) <= kSnapFraction * h && !moved[static_cast<size_t>(k)]) {
      s[static_cast<size_t>(k)] = e;
      moved[static_cast<size_t>(k)] = 1;
    } else if (std::abs(e - static_cast<double>(k) * h) > kSnapFraction * h * 1e-6) {
      added.push_back(e);
    }
    ++*extra_points;
  }
  s.insert(s.end(), added.begin(), added.end());
  std::sort(s.begin(), s.end());
  s.erase(std::unique(s.begin(), s.end()), s.end());
  return s;
}

Solution solveImpl(const PathProblem& problem, const ToppraOptions& opt) {
  const Stopwatch clock;
  const int n = problem.dof();
  const Limits& lim = problem.limits();
  Grid G;
  G.n = n;
  int extra_points = 0;
  G.s = makeGrid(problem, opt, &extra_points);
  G.N = static_cast<int>(G.s.size()) - 1;
  const size_t points = G.s.size(), un = static_cast<size_t>(n);
  G.m.resize(points * un);
  G.c.resize(points * un);
  G.g.resize(points * un);
  G.xv.assign(points, kInf);
  G.range.resize(un);
  for (int j = 0; j < n; ++j) G.range[j] = lim.tau_max[j] - lim.tau_min[j];
  const bool vlim = lim.velocity_max.size() != 0;
  // The final check samples the grid points among others (the ends of every interval): it reads
  // their values from grid_values instead of evaluating them again (and records nothing else:
  // keeping its inner samples for the next tightening round was slower, ~0.6 MB per call).
  PathValueCache grid_values(n);
  grid_values.reserve(points);
  grid_values.setRecording(false);
  // Velocity limits |q'_j| s' <= v_j: x <= (v_j / q'_j)^2, exact (a bound on x alone needs no slack:
  // the controllable sets and the forward pass apply it by clamping x).
  {
    PathPoint p(n);
    PathWorkspace ws(n);
    for (size_t i = 0; i < points; ++i) {
      problem.evaluateValues(G.s[i], p, ws);
      grid_values.add(G.s[i], p);
      for (int j = 0; j < n; ++j) {
        G.m[i * un + j] = p.m[j];
        G.c[i * un + j] = p.c[j];
        G.g[i * un + j] = p.g[j];
        if (vlim && p.dq[j] != 0.0) {
          const double v = lim.velocity_max[j] / p.dq[j];
          G.xv[i] = std::min(G.xv[i], v * v);
        }
      }
    }
  }
  const double setup_time = clock.seconds();
  const std::string head = "toppra (" + describeGrid(opt) + ") on " + problem.name() + ": ";
  // One backward and forward pass with the limits (and tightenings) in G.
  auto pass = [&]() -> Solution {
    // Backward pass: K_N = {0} (rest at s_f) within the feasible x at s_N, then
    // K_i = {x in X_i : some u at i has x + 2 Delta_i u in K_{i+1}}.
    const int N = G.N;
    std::vector<double> klo(points), khi(points);
    Constraints C;
    C.up.reserve(2 * un + 1);
    C.lo.reserve(2 * un + 1);
    const bool interp = opt.scheme == ToppraOptions::Scheme::kInterpolation;
    int collapsed = 0, relaxed_sets = 0;
    auto infeasibleAt = [&](int i, const std::string& why) {
      std::ostringstream os;
      os << head << "the controllable set is empty at s = " << G.s[static_cast<size_t>(i)] << " (grid point " << i
         << " of " << N << "): " << why;
      Solution sol = failedSolution(Status::kInfeasible, os.str());
      sol.details.numbers["empty_set_s"] = G.s[static_cast<size_t>(i)];
      sol.solve_time_s = clock.seconds();
      return sol;
    };
    assemble(G, lim, N, opt.tolerance, false, C);  // (the u at s_N is never used: only rest must be possible)
    {
      const auto [lo, hi] = projectX(C);
      if (!(lo <= 0.0 && 0.0 <= hi)) return infeasibleAt(N, "the arm cannot be at rest at s_f within the limits");
      klo[static_cast<size_t>(N)] = 0.0;
      khi[static_cast<size_t>(N)] = 0.0;
    }
    for (int i = N - 1; i >= 0; --i) {
      const size_t ui = static_cast<size_t>(i);
      const double two_delta = 2.0 * (G.s[ui + 1] - G.s[ui]);
      // First with the exact limits; a set that is empty only by rounding is recomputed with the
      // limits widened by the tolerance (the step is then allowed that much violation).
      double lo = kInf, hi = -kInf;
      for (const double slack : {0.0, opt.tolerance}) {
        assemble(G, lim, i, slack, interp, C);
        C.up.push_back({two_delta, khi[ui + 1], -1.0});  // x + 2 Delta u <= hi_{i+1}
        C.lo.push_back({two_delta, klo[ui + 1], -1.0});  // x + 2 Delta u >= lo_{i+1}
        std::tie(lo, hi) = projectX(C);
        if (!(lo <= hi)) {
          const double scale = std::max({std::abs(lo), std::abs(hi), khi[ui + 1]});
          if (std::isfinite(lo) && std::isfinite(hi) && lo - hi <= kCollapseRelTol * scale) {
            lo = hi = 0.5 * (lo + hi);
            ++collapsed;
          }
        }
        if (lo <= hi) {
          if (slack > 0.0) ++relaxed_sets;
          break;
        }
      }
      if (!(lo <= hi))
        return infeasibleAt(i, "no s'' at this point satisfies the limits and keeps the motion able to stop at s_f");
      if (!std::isfinite(hi)) {
        Solution sol = failedSolution(Status::kNumericalFailure,
                                      head + "the limits do not bound s' at s = " + std::to_string(G.s[ui]));
        sol.solve_time_s = clock.seconds();
        return sol;
      }
      klo[ui] = lo;
      khi[ui] = hi;
    }
    const double backward_time = clock.seconds() - setup_time;
    if (!(klo[0] <= 0.0)) {
      std::ostringstream os;
      os << head << "rest at s = 0 is not controllable: the smallest s'^2 from which s_f can be reached is " << klo[0];
      Solution sol = failedSolution(Status::kInfeasible, os.str());
      sol.details.numbers["empty_set_s"] = 0.0;
      sol.solve_time_s = clock.seconds();
      return sol;
    }

    // Forward pass: from x_0 = 0 the largest u admissible at i that lands in K_{i+1}.
    std::vector<double> x(points, 0.0), u(static_cast<size_t>(N), 0.0);
    double T = 0.0;
    int repairs = 0, relaxed_steps = 0;
    for (int i = 0; i < N; ++i) {
      const size_t ui = static_cast<size_t>(i);
      const double two_delta = 2.0 * (G.s[ui + 1] - G.s[ui]);
      const double shi = (khi[ui + 1] - x[ui]) / two_delta, slo = (klo[ui + 1] - x[ui]) / two_delta;
      double uhi = kInf, ulo = -kInf;
      // The exact limits first. Where rounding (or a relaxed set) leaves no u, typically a step from
      // the top of K_i whose only u is a vertex, the limits widened by the tolerance, then by twice
      // it (which contains the u the backward pass relied on with a margin); the u taken is then the
      // middle of the crossed exact bounds, clamped into the widened range, so that the step uses
      // the slack only as far as the crossing needs, not the largest u the slack would allow.
      double uhi0 = kInf, ulo0 = -kInf;
      for (const double slack : {0.0, opt.tolerance, 2.0 * opt.tolerance}) {
        assemble(G, lim, i, slack, interp, C);
        std::tie(uhi, ulo) = uRange(C, x[ui]);
        uhi = std::min(uhi, shi);
        ulo = std::max(ulo, slo);
        if (slack == 0.0) {
          uhi0 = uhi;
          ulo0 = ulo;
        }
        if (ulo <= uhi) {
          if (slack > 0.0) {
            ++relaxed_steps;
            uhi = std::clamp(0.5 * (uhi0 + ulo0), ulo, uhi);
          }
          break;
        }
      }
      if (!(ulo <= uhi)) {
        // Rounding in the sets: stay inside K_{i+1} and let the check below judge the torque.
        ++repairs;
        uhi = std::clamp(uhi, slo, shi);
      }
      if (!std::isfinite(uhi)) {
        Solution sol = failedSolution(Status::kNumericalFailure,
                                      head + "the limits do not bound s'' at s = " + std::to_string(G.s[ui]));
        sol.solve_time_s = clock.seconds();
        return sol;
      }
      double xn = std::clamp(x[ui] + two_delta * uhi, klo[ui + 1], khi[ui + 1]);
      xn = std::max(xn, 0.0);
      x[ui + 1] = xn;
      u[ui] = (xn - x[ui]) / two_delta;
      const double rs = std::sqrt(x[ui]) + std::sqrt(xn);
      if (!(rs > 0.0)) {
        std::ostringstream os;
        os << head << "the motion stops over the interval [" << G.s[ui] << ", " << G.s[ui + 1]
           << "] (s' = 0 at both ends): the grid is too coarse to leave rest";
        Solution sol = failedSolution(Status::kInfeasible, os.str());
        sol.solve_time_s = clock.seconds();
        return sol;
      }
      T += two_delta / rs;
    }
    // Largest torque excess at the grid points, relative to the limit range (the method's claim;
    // the evaluator measures the profile independently).
    double excess = 0.0;
    auto check = [&](size_t point, double uu, double xx) {
      const size_t o = point * un;
      for (int j = 0; j < n; ++j) {
        const double tau = G.m[o + j] * uu + G.c[o + j] * xx + G.g[o + j];
        excess = std::max({excess, (tau - lim.tau_max[j]) / G.range[j], (lim.tau_min[j] - tau) / G.range[j]});
      }
    };
    for (size_t i = 0; i < static_cast<size_t>(N); ++i) {
      check(i, u[i], x[i]);
      if (interp) check(i + 1, u[i], x[i + 1]);
    }
    Solution sol;
    auto& num = sol.details.numbers;
    num["grid_points"] = static_cast<double>(points);
    num["extra_grid_points"] = extra_points;
    num["collapsed_sets"] = collapsed;
    num["relaxed_sets"] = relaxed_sets;
    num["relaxed_steps"] = relaxed_steps;
    num["forward_repairs"] = repairs;
    num["max_grid_torque_excess"] = excess;
    num["setup_time_s"] = setup_time;
    num["backward_time_s"] = backward_time;
    sol.s = G.s;
    sol.sdot.resize(points);
    for (size_t i = 0; i < points; ++i) sol.sdot[i] = std::sqrt(x[i]);
    sol.sdot[0] = 0.0;
    sol.sdot[points - 1] = 0.0;
    std::vector<double> kmax(points), kmin(points);
    for (size_t i = 0; i < points; ++i) {
      kmax[i] = std::sqrt(std::max(khi[i], 0.0));
      kmin[i] = std::sqrt(std::max(klo[i], 0.0));
    }
    sol.details.series["controllable_sdot_max"] = std::move(kmax);
    sol.details.series["controllable_sdot_min"] = std::move(kmin);
    sol.details.series["sddot"] = std::move(u);
    sol.motion_time = T;
    sol.cost = T;
    sol.iterations = 1;
    if (excess > 2.0 * opt.tolerance + kExcessRounding) {
      std::ostringstream os;
      os << head << "the forward pass could not stay within the limits (relative torque excess " << excess
         << " at the grid points, tolerance " << 2.0 * opt.tolerance << ")";
      sol.status = Status::kNumericalFailure;
      sol.message = os.str();
    } else {
      sol.status = Status::kSolved;
      sol.message = "toppra (" + describeGrid(opt) + "): time-optimal on the grid";
    }
    return sol;
  };

  // The final check reads the profile as the evaluator does (b linear between the grid points).
  // Inside an interval the torque can exceed the limits that hold at both its ends (by O(1/N^2),
  // more across a kink of the path); while it does, the violated interval's limits are moved
  // inward by kTightenFactor times the measured excess and both passes run again. So can a joint
  // speed, where |q'_j| peaks between the grid points (the cap (v_j / q'_j)^2 holds at them only):
  // the caps at both ends of such an interval drop to the profile's x there divided by
  // (1 + kTightenFactor e)^2, e the relative excess, which lowers the linear b of the whole
  // interval by that factor (s' by 1 + kTightenFactor e).
  Solution sol = pass();
  double check_time = 0.0;
  int rounds = 0;
  LimitCheck last;  // the check of the profile in sol
  for (; hasProfile(sol.status); ++rounds) {
    const double t0 = clock.seconds();
    std::vector<double> over_hi, over_lo, over_v;
    last = checkLimits(problem, readProfile(sol), CheckDensity{}, &over_hi, &over_lo, nullptr, &grid_values,
                       vlim ? &over_v : nullptr);
    check_time += clock.seconds() - t0;
    if (last.worst() <= kCheckTarget || rounds == kMaxTightenings || !opt.final_check) break;
    if (G.tighten_hi.empty()) {
      G.tighten_hi.assign(over_hi.size(), 0.0);
      G.tighten_lo.assign(over_lo.size(), 0.0);
    }
    for (size_t k = 0; k < over_hi.size(); ++k) {
      G.tighten_hi[k] += kTightenFactor * std::max(over_hi[k], 0.0);
      G.tighten_lo[k] += kTightenFactor * std::max(over_lo[k], 0.0);
    }
    for (size_t k = 0; k < over_v.size(); ++k) {
      if (!(over_v[k] > 0.0)) continue;
      const double f = 1.0 + kTightenFactor * over_v[k];
      for (size_t i : {k, k + 1}) G.xv[i] = std::min(G.xv[i], sol.sdot[i] * sol.sdot[i] / (f * f));
    }
    Solution next = pass();
    if (!hasProfile(next.status)) break;  // the tightened limits hold no motion: flag the last one
    sol = std::move(next);
  }
  sol.details.numbers["tightening_rounds"] = rounds;
  if (rounds > 0 && hasProfile(sol.status))
    sol.message += " (limits of violated intervals tightened in " + std::to_string(rounds) + " rounds)";
  const double t0 = clock.seconds();
  if (hasProfile(sol.status) && last.worst() <= kFeasibilityTol) {
    // the loop's last check passed (finalCheck would measure the same profile again)
    sol.details.numbers["checked_torque_violation"] = last.torque;
    sol.details.numbers["checked_velocity_violation"] = last.velocity;
  } else if (opt.final_check) {
    finalCheck("toppra (" + describeGrid(opt) + ")", problem, sol,
               "between the grid points after " + std::to_string(rounds) + " tightening rounds");
  } else {
    reportExcess(problem, sol);
  }
  sol.details.numbers["final_check_time_s"] = check_time + clock.seconds() - t0;
  sol.solve_time_s = clock.seconds();
  return sol;
}

class ToppraMethod : public Method {
 public:
  explicit ToppraMethod(ToppraOptions o) : options_(o) {}
  std::string name() const override { return "toppra"; }
  Solution solve(const PathProblem& problem, double eps2) override { return solveToppra(problem, eps2, options_); }

 private:
  ToppraOptions options_;
};

}  // namespace

std::string ToppraOptions::validate() const {
  std::ostringstream os;
  if (N < 1 || N > kMaxIntervals) os << "N = " << N << " must lie in [1, " << kMaxIntervals << "]";
  else if (!(tolerance >= 0.0 && tolerance <= 1e-3)) os << "tolerance = " << tolerance << " must lie in [0, 1e-3]";
  return os.str();
}

Solution solveToppra(const PathProblem& problem, double eps2, const ToppraOptions& options) {
  const std::string why = options.validate();
  if (!why.empty()) throw InputError("method 'toppra': " + why);
  if (!(eps2 >= 0.0) || !std::isfinite(eps2)) {
    std::ostringstream os;
    os << "method 'toppra': eps2 = " << eps2 << " must be finite and >= 0";
    throw InputError(os.str());
  }
  // The declaration handles every problem attribute (any joints, velocity limits, zero-inertia
  // points, gravity, ...) and eps2 = 0 only, so only eps2 > 0 can make it not applicable; at
  // eps2 = 0 the problem's attributes (a 2000-point scan, longer than a solve) are not computed.
  if (eps2 > 0.0) {
    const std::string na = explainNotApplicable(toppraMethodInfo(), problem, eps2);
    if (!na.empty()) return failedSolution(Status::kNotApplicable, na);
  }
  try {
    return solveImpl(problem, options);
  } catch (const std::bad_alloc&) {
    return failedSolution(Status::kError, "toppra (" + describeGrid(options) + ") on " + problem.name() +
                                              ": out of memory for the grid");
  }
}

MethodInfo toppraMethodInfo() {
  MethodInfo info;
  info.name = "toppra";
  info.kind = MethodKind::kReachabilityAnalysis;
  // The time-optimal problem only; velocity limits, zero-inertia points, gravity, any joints.
  info.capabilities.eps2_positive = false;
  info.summary =
      "time-optimal parameterisation by reachability analysis (TOPP-RA, Pham & Pham 2018): controllable sets "
      "backward, greedy forward pass, constant s'' per interval, each step an exact 2-variable LP";
  const ToppraOptions d;
  std::ostringstream tol;
  tol << d.tolerance;
  info.options = {
      {"N", std::to_string(d.N), "intervals of the uniform s grid (first-order error in 1/N)"},
      {"grid", "uniform", "uniform, or breakpoints: add the path's breakpoints and zero-inertia points to the grid"},
      {"scheme", "interpolation",
       "interpolation: torque limits at both ends of each interval with its s'' (feasible where the evaluator "
       "checks); collocation: at the start point only (the limits are exceeded by O(1/N) at the far end)"},
      {"tolerance", tol.str(),
       "relative torque slack (of tau_max - tau_min), used only where rounding leaves a step without s''; "
       "twice it is the largest violation allowed at the grid points"},
      {"final_check", "true",
       "read the profile as the evaluator does; tighten the limits of intervals that exceed them inside and "
       "re-run (4 rounds at most), then flag what remains (numerical_failure); false: one pass, an excess is "
       "reported with status acceptable"},
  };
  info.make = [](const OptionMap& options) -> std::unique_ptr<Method> {
    OptionReader r(options, "toppra");
    ToppraOptions o;
    o.N = r.getInt("N", o.N, 1, kMaxIntervals);
    o.grid = r.getString("grid", "uniform", {"uniform", "breakpoints"}) == "uniform" ? ToppraOptions::Grid::kUniform
                                                                                    : ToppraOptions::Grid::kBreakpoints;
    o.scheme = r.getString("scheme", "interpolation", {"collocation", "interpolation"}) == "collocation"
                   ? ToppraOptions::Scheme::kCollocation
                   : ToppraOptions::Scheme::kInterpolation;
    o.tolerance = r.getDouble("tolerance", o.tolerance, 0.0, 1e-3);
    o.final_check = r.getBool("final_check", o.final_check);
    r.finish();
    const std::string why = o.validate();
    if (!why.empty()) throw InputError("method 'toppra': " + why);
    return std::make_unique<ToppraMethod>(o);
  };
  return info;
}

}  // namespace tebench
