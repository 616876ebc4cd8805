#include "harness/evaluator.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace tebench {
namespace {

// Relative tolerance on the profile's end points.
constexpr double kEndTolerance = 1e-9;

// b = s'^2 at s by linear interpolation of b between the profile's samples.
class ProfileB {
 public:
  explicit ProfileB(const Solution& sol) : s_(sol.s), b_(sol.sdot.size()) {
    for (size_t i = 0; i < b_.size(); ++i) b_[i] = sol.sdot[i] * sol.sdot[i];
  }
  double operator()(double s) const {
    if (s <= s_.front()) return b_.front();
    if (s >= s_.back()) return b_.back();
    const size_t k = static_cast<size_t>(std::upper_bound(s_.begin(), s_.end(), s) - s_.begin());
    const double w = (s - s_[k - 1]) / (s_[k] - s_[k - 1]);
    return (1.0 - w) * b_[k - 1] + w * b_[k];
  }

 private:
  const std::vector<double>& s_;
  std::vector<double> b_;
};

struct Grid {
  std::vector<double> s, b, a, dt;  // a and dt per interval
};

Grid resample(const PathProblem& problem, const Solution& sol, int N, std::string* error) {
  Grid g;
  const ProfileB prof(sol);
  const double h = problem.length() / N;
  // Uniform nodes plus the profile's own samples: s'' may jump at a sample, and an evaluation
  // interval straddling one would replace the profile by a chord (an O(h) error in time).
  const double merge_tol = kEndTolerance * problem.length();
  for (int k = 0, j = 0; k <= N; ++k) {
    const double su = (k == N) ? problem.length() : k * h;
    for (; j < static_cast<int>(sol.s.size()) && sol.s[j] < su - merge_tol; ++j)
      if (sol.s[j] > (g.s.empty() ? -1.0 : g.s.back() + merge_tol)) g.s.push_back(sol.s[j]);
    g.s.push_back(su);
  }
  N = static_cast<int>(g.s.size()) - 1;
  g.b.resize(g.s.size());
  for (int k = 0; k <= N; ++k) g.b[k] = std::max(prof(g.s[k]), 0.0);
  g.a.resize(static_cast<size_t>(N));
  g.dt.resize(static_cast<size_t>(N));
  for (int k = 0; k < N; ++k) {
    const double hk = g.s[k + 1] - g.s[k];
    const double den = std::sqrt(g.b[k]) + std::sqrt(g.b[k + 1]);
    if (!(den > 0.0)) {
      std::ostringstream os;
      os << "the profile stops (s' = 0) on [" << g.s[k] << ", " << g.s[k + 1] << "] inside the path";
      *error = os.str();
      return g;
    }
    g.a[k] = (g.b[k + 1] - g.b[k]) / (2.0 * hk);
    g.dt[k] = 2.0 * hk / den;
  }
  return g;
}

}  // namespace

std::string checkProfile(const PathProblem& problem, const Solution& sol) {
  std::ostringstream os;
  if (sol.s.size() != sol.sdot.size()) {
    os << "profile has " << sol.s.size() << " s values but " << sol.sdot.size() << " s' values";
    return os.str();
  }
  if (sol.s.size() < 2) return "profile has fewer than 2 samples";
  const double sf = problem.length();
  if (std::abs(sol.s.front()) > kEndTolerance * sf || std::abs(sol.s.back() - sf) > kEndTolerance * sf) {
    os << "profile spans [" << sol.s.front() << ", " << sol.s.back() << "], not [0, " << sf << "]";
    return os.str();
  }
  for (size_t i = 0; i < sol.s.size(); ++i) {
    if (!std::isfinite(sol.s[i]) || !std::isfinite(sol.sdot[i]) || sol.sdot[i] < 0.0) {
      os << "profile sample " << i << " is not finite with s' >= 0 (s = " << sol.s[i]
         << ", s' = " << sol.sdot[i] << ")";
      return os.str();
    }
    if (i > 0 && !(sol.s[i] > sol.s[i - 1])) {
      os << "profile s is not strictly increasing at sample " << i << " (s = " << sol.s[i] << ")";
      return os.str();
    }
  }
  return "";
}

Metrics evaluate(const PathProblem& problem, const Solution& sol, double eps2, const EvalOptions& opt) {
  Metrics m;
  m.error = checkProfile(problem, sol);
  if (!m.error.empty()) return m;
  const Grid g = resample(problem, sol, std::max(opt.intervals, 2), &m.error);
  if (!m.error.empty()) return m;
  const int N = static_cast<int>(g.a.size());

  const int n = problem.dof();
  const Limits& lim = problem.limits();
  PathPoint p(n);
  PathWorkspace ws(n);
  VectorXd tau(n);
  // 3-point Gauss-Legendre on [0, 1]
  const double gx[3] = {0.5 - 0.5 * std::sqrt(0.6), 0.5, 0.5 + 0.5 * std::sqrt(0.6)};
  const double gw[3] = {5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0};

  double T = 0.0, energy = 0.0, peak = 0.0, viol = 0.0, vviol = 0.0;
  auto check = [&](double a, double b) {
    tau = PathProblem::torque(p, a, b);
    for (int i = 0; i < n; ++i) {
      peak = std::max(peak, std::abs(tau[i]));
      viol = std::max(viol, problem.torqueViolation(i, tau[i]));
      if (lim.velocity_max.size() != 0)
        vviol = std::max(vviol, std::max(0.0, std::abs(p.dq[i]) * std::sqrt(b) - lim.velocity_max[i]) / lim.velocity_max[i]);
    }
  };
  for (int k = 0; k < N; ++k) {
    const double a = g.a[k], dt = g.dt[k], v0 = std::sqrt(g.b[k]);
    T += dt;
    for (int q = 0; q < 3; ++q) {
      const double t = gx[q] * dt;
      const double s = g.s[k] + v0 * t + 0.5 * a * t * t;
      const double v = v0 + a * t;
      problem.evaluate(s, p, ws);
      check(a, v * v);
      energy += gw[q] * dt * tau.squaredNorm();
    }
    // interval ends, with this interval's s''
    problem.evaluate(g.s[k], p, ws);
    check(a, g.b[k]);
    problem.evaluate(g.s[k + 1], p, ws);
    check(a, g.b[k + 1]);
  }

  // Smoothness from node torques.
  double tds = 0.0, peak_td = 0.0, tv = 0.0;
  VectorXd prev(n);
  for (int k = 0; k <= N; ++k) {
    const double a = (k == 0) ? g.a[0] : (k == N) ? g.a[N - 1] : 0.5 * (g.a[k - 1] + g.a[k]);
    problem.evaluate(g.s[k], p, ws);
    tau = PathProblem::torque(p, a, g.b[k]);
    if (k > 0) {
      const VectorXd d = tau - prev;
      const double dt = g.dt[k - 1];
      tds += d.squaredNorm() / dt;
      peak_td = std::max(peak_td, d.norm() / dt);
      tv += d.cwiseAbs().sum();
    }
    prev = tau;
  }

  m.valid = true;
  m.motion_time = T;
  m.energy = energy;
  m.cost = T + eps2 * energy;
  m.peak_torque = peak;
  m.rms_torque = std::sqrt(energy / T);
  m.max_torque_violation = viol;
  m.max_velocity_violation = vviol;
  m.start_speed = sol.sdot.front();
  m.end_speed = sol.sdot.back();
  m.tau_dot_sq_integral = tds;
  m.peak_tau_dot = peak_td;
  m.torque_total_variation = tv;
  return m;
}

Trajectory sampleTrajectory(const PathProblem& problem, const Solution& sol, const EvalOptions& opt) {
  Trajectory tr;
  std::string error;
  const Grid g = resample(problem, sol, std::max(opt.intervals, 2), &error);
  if (!error.empty()) return tr;
  const int N = static_cast<int>(g.a.size());
  const int n = problem.dof();
  PathPoint p(n);
  PathWorkspace ws(n);
  double t = 0.0;
  for (int k = 0; k <= N; ++k) {
    const double a = (k == 0) ? g.a[0] : (k == N) ? g.a[N - 1] : 0.5 * (g.a[k - 1] + g.a[k]);
    problem.evaluate(g.s[k], p, ws);
    const VectorXd tau = PathProblem::torque(p, a, g.b[k]);
    tr.t.push_back(t);
    tr.s.push_back(g.s[k]);
    tr.sdot.push_back(std::sqrt(g.b[k]));
    tr.sddot.push_back(a);
    tr.tau.emplace_back(tau.data(), tau.data() + n);
    if (k < N) t += g.dt[k];
  }
  return tr;
}

}  // namespace tebench
