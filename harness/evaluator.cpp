#include "harness/evaluator.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "methods/common/profile_reading.h"

namespace tebench {
namespace {

// Relative tolerance on the profile's end points.
constexpr double kEndTolerance = 1e-9;
// A piece whose smaller end value of b is below this fraction of its larger one is halved
// (towards that end) before quadrature: 1/sqrt(b) is then analytic on a disc around the piece at
// least 2/3 as wide as the piece, and the Gauss-Legendre rules below converge like 4.4^-2K.
constexpr double kGradeRatio = 0.4;
// Halvings of one piece at most (a b that comes within 2^-kMaxGradeDepth of a piece's length of
// zero without reaching it is measured with the last, coarser piece).
constexpr int kMaxGradeDepth = 60;

// Gauss-Legendre nodes and weights on [0, 1].
template <int K>
struct GaussLegendre {
  double x[K], w[K];
  GaussLegendre() {
    for (int i = 0; i < K; ++i) {
      // Newton on P_K from the Chebyshev-like guess; P_K and P_K' by the three-term recurrence.
      double z = std::cos(std::numbers::pi * (i + 0.75) / (K + 0.5)), dp = 0.0;
      for (int it = 0; it < 100; ++it) {
        double p0 = 1.0, p1 = z;
        for (int j = 2; j <= K; ++j) {
          const double p2 = ((2.0 * j - 1.0) * z * p1 - (j - 1.0) * p0) / j;
          p0 = p1;
          p1 = p2;
        }
        dp = K * (z * p1 - p0) / (z * z - 1.0);
        const double dz = p1 / dp;
        z -= dz;
        if (std::abs(dz) < 1e-16) break;
      }
      x[i] = 0.5 * (1.0 - z);
      w[i] = 1.0 / ((1.0 - z * z) * dp * dp);  // 2 / ((1 - z^2) P'^2), halved for [0, 1]
    }
  }
};
// Time: ds / sqrt(b), b only (cheap). Torques and energy: needs the dynamics at every node.
constexpr int kTimeNodes = 10;
constexpr int kTorqueNodes = 5;
const GaussLegendre<kTimeNodes>& timeRule() {
  static const GaussLegendre<kTimeNodes> r;
  return r;
}
const GaussLegendre<kTorqueNodes>& torqueRule() {
  static const GaussLegendre<kTorqueNodes> r;
  return r;
}

// The profile read as b(s), one interval at a time: the reader the methods' final check shares
// (methods/common/profile_reading.h).
using Reading = ProfileInterval;

// One point of the reconstruction where torques are taken.
struct Node {
  double s, b, a;
};

// Walks the reconstruction piece by piece, in increasing s. Each method interval is split into
// ceil(N h / s_f) equal pieces, and pieces next to a small b are halved further (kGradeRatio).
// For each piece the visitor gets its ends (s'' one-sided, from inside the piece), the time and
// the torque-quadrature nodes with their weights in time.
class Walker {
 public:
  Walker(const PathProblem& problem, const Solution& sol, int N) : sf_(problem.length()), N_(N), read_(readProfile(sol)) {}

  // Returns "" or why the profile cannot be read.
  template <class Visit>
  std::string walk(Visit&& visit) {
    for (const Reading& q : read_) {
      if (q.b0 <= 0.0 && q.b1 <= 0.0 && q.linear) {
        std::ostringstream os;
        os << "the profile stops (s' = 0) on [" << q.s0 << ", " << q.s0 + q.h << "] inside the path";
        return os.str();
      }
      if (!q.linear && ((q.b0 <= 0.0 && !(q.d0 > 0.0)) || (q.b1 <= 0.0 && !(q.d1 < 0.0)))) {
        std::ostringstream os;
        const bool left = q.b0 <= 0.0 && !(q.d0 > 0.0);
        os << "the profile is at rest at s = " << (left ? q.s0 : q.s0 + q.h) << " with s'' = "
           << 0.5 * (left ? q.d0 : q.d1) << (left ? " on its right" : " on its left")
           << ": it never leaves or reaches that point";
        return os.str();
      }
      int m = std::max(1, static_cast<int>(std::ceil(N_ * q.h / sf_ - 1e-9)));
      if (q.b0 <= 0.0 && q.b1 <= 0.0) m = std::max(m, 2);
      for (int j = 0; j < m; ++j) {
        const double xa = q.h * j / m, xb = (j + 1 == m) ? q.h : q.h * (j + 1) / m;
        const std::string e = piece(q, xa, xb, 0, visit);
        if (!e.empty()) return e;
      }
    }
    return "";
  }

  struct Piece {
    Node left, right;  // s'' from inside the piece
    double dt;
    // Where the piece lies in its reading, for inverting its time law (stateAt): x in [xa, xa + L]
    // of reading *q, its variable u in [0, 1] mapped as in piece() (rest: 0 none, 1 left, 2 right).
    const Reading* q;
    double xa, xb, L;
    int rest;
    int nodes;
    Node node[kTorqueNodes];
    double wt[kTorqueNodes];  // time weight of each node
  };

 private:
  template <class Visit>
  std::string piece(const Reading& q, double xa, double xb, int depth, Visit& visit) {
    const double ba = xa == 0.0 ? q.b0 : q.b(xa), bb = xb == q.h ? q.b1 : q.b(xb);
    const bool zero_a = xa == 0.0 && q.b0 <= 0.0, zero_b = xb == q.h && q.b1 <= 0.0;
    if (!zero_a && !zero_b && std::min(ba, bb) < kGradeRatio * std::max(ba, bb) && depth < kMaxGradeDepth) {
      const double xm = 0.5 * (xa + xb);
      std::string e = piece(q, xa, xm, depth + 1, visit);
      if (e.empty()) e = piece(q, xm, xb, depth + 1, visit);
      return e;
    }
    // Variable u in [0, 1]: x = xa + L phi(u). At a rest end b ~ |x - x_end| and 1/sqrt(b) is
    // singular; x = x_end + L u^2 makes ds / sqrt(b) = 2 L u du / sqrt(b) smooth (it tends to
    // 2 sqrt(L / |b'|) as u -> 0), so Gauss-Legendre in u converges as on a regular piece.
    const double L = xb - xa;
    auto map = [&](double u, double* x, double* jac) {
      if (zero_a) { *x = xa + L * u * u; *jac = 2.0 * L * u; }
      else if (zero_b) { const double v = 1.0 - u; *x = xb - L * v * v; *jac = 2.0 * L * v; }
      else { *x = xa + L * u; *jac = L; }
    };
    auto stop = [&](double x, double b) {
      std::ostringstream os;
      os << "the profile read between its samples reaches s' = 0 (b = " << b << ") at s = " << q.s0 + x
         << " inside the path";
      return os.str();
    };
    Piece p;
    p.q = &q;
    p.xa = xa;
    p.xb = xb;
    p.L = L;
    p.rest = zero_a ? 1 : (zero_b ? 2 : 0);
    p.left = Node{q.sAt(xa), std::max(ba, 0.0), 0.5 * q.db(xa)};
    p.right = Node{q.sAt(xb), std::max(bb, 0.0), 0.5 * q.db(xb)};
    if (q.linear) {
      p.dt = 2.0 * L / (std::sqrt(std::max(ba, 0.0)) + std::sqrt(std::max(bb, 0.0)));  // exact
    } else {
      const auto& R = timeRule();
      p.dt = 0.0;
      for (int i = 0; i < kTimeNodes; ++i) {
        double x, jac;
        map(R.x[i], &x, &jac);
        const double b = q.b(x);
        if (!(b > 0.0)) return stop(x, b);
        p.dt += R.w[i] * jac / std::sqrt(b);
      }
    }
    const auto& G = torqueRule();
    p.nodes = kTorqueNodes;
    double wsum = 0.0;
    for (int i = 0; i < kTorqueNodes; ++i) {
      double x, jac;
      map(G.x[i], &x, &jac);
      const double b = q.b(x);
      if (!(b > 0.0)) return stop(x, b);
      p.node[i] = Node{q.s0 + x, b, 0.5 * q.db(x)};
      p.wt[i] = G.w[i] * jac / std::sqrt(b);
      wsum += p.wt[i];
    }
    // The torque rule's own time (wsum) differs from dt by its quadrature error; scaling its
    // weights to dt makes a constant torque integrate exactly.
    for (int i = 0; i < kTorqueNodes; ++i) p.wt[i] *= p.dt / wsum;
    visit(p);
    return "";
  }

  double sf_;
  int N_;
  std::vector<Reading> read_;
};

// The state at time tau in [0, dt] after the start of a piece, by the piece's own time law: for a
// linear reading s'' is constant and s(t) a parabola (exact); for a Hermite reading t(u) is the
// same 10-point Gauss-Legendre rule as the piece's dt, applied on [0, u] in the piece's variable u
// (smooth there, also at a rest end), inverted by safeguarded Newton (dt/du is the integrand).
PhaseState stateAt(const Walker::Piece& pc, double t0, double tau) {
  const Reading& q = *pc.q;
  if (tau >= pc.dt) return PhaseState{t0 + pc.dt, pc.right.s, std::sqrt(pc.right.b), pc.right.a};
  if (tau <= 0.0) return PhaseState{t0, pc.left.s, std::sqrt(pc.left.b), pc.left.a};
  if (q.linear) {
    const double a = pc.left.a, v0 = std::sqrt(pc.left.b);
    const double x = std::min(pc.xa + v0 * tau + 0.5 * a * tau * tau, pc.xb);
    return PhaseState{t0 + tau, q.sAt(x), std::max(v0 + a * tau, 0.0), a};
  }
  auto map = [&](double u, double* jac) {
    if (pc.rest == 1) { *jac = 2.0 * pc.L * u; return pc.xa + pc.L * u * u; }
    if (pc.rest == 2) { const double v = 1.0 - u; *jac = 2.0 * pc.L * v; return pc.xb - pc.L * v * v; }
    *jac = pc.L;
    return pc.xa + pc.L * u;
  };
  auto rate = [&](double u) {  // dt/du
    double jac;
    const double b = q.b(map(u, &jac));
    return b > 0.0 ? jac / std::sqrt(b) : std::numeric_limits<double>::quiet_NaN();
  };
  const auto& R = timeRule();
  auto timeTo = [&](double u) {
    if (u <= 0.0) return 0.0;
    double t = 0.0;
    for (int i = 0; i < kTimeNodes; ++i) t += R.w[i] * rate(u * R.x[i]);
    return u * t;
  };
  double lo = 0.0, hi = 1.0, u = pc.dt > 0.0 ? tau / pc.dt : 0.0;
  for (int it = 0; it < 100 && hi - lo > 1e-15; ++it) {
    const double f = timeTo(u) - tau;
    if (std::abs(f) <= 1e-15 * pc.dt) break;
    (f > 0.0 ? hi : lo) = u;
    const double next = u - f / rate(u);
    u = (std::isfinite(next) && next > lo && next < hi) ? next : 0.5 * (lo + hi);
  }
  double jac;
  const double x = u >= 1.0 ? pc.xb : std::min(map(u, &jac), pc.xb);
  return PhaseState{t0 + tau, q.sAt(x), std::sqrt(std::max(q.b(x), 0.0)), 0.5 * q.db(x)};
}

// tau = m s'' + c s'^2 + g into preallocated storage.
void torqueInto(const PathPoint& p, double a, double b, VectorXd& tau) { PathProblem::torque(p, a, b, tau); }

// Everything evaluate() reports except the error estimate, on sub-sampling N.
Metrics measure(const PathProblem& problem, const Solution& sol, double eps2, int N) {
  Metrics m;
  const int n = problem.dof();
  const Limits& lim = problem.limits();
  PathPoint p(n), pe(n);
  PathWorkspace ws(n);
  VectorXd tau(n), node_tau(n), prev_tau(n);
  const bool vlim = lim.velocity_max.size() != 0;

  double T = 0.0, energy = 0.0, peak = 0.0, viol = 0.0, vviol = 0.0;
  double tds = 0.0, peak_td = 0.0, tv = 0.0;
  auto check = [&](const PathPoint& pt, double a, double b) {
    torqueInto(pt, a, b, tau);
    for (int i = 0; i < n; ++i) {
      peak = std::max(peak, std::abs(tau[i]));
      viol = std::max(viol, problem.torqueViolation(i, tau[i]));
      if (vlim)
        vviol = std::max(vviol, std::max(0.0, std::abs(pt.dq[i]) * std::sqrt(b) - lim.velocity_max[i]) /
                                    lim.velocity_max[i]);
    }
  };
  // Node torques for the smoothness metrics: s'' at a node is the mean of its two sides.
  bool have_prev = false;
  double prev_a_right = 0.0, prev_s = 0.0, prev_b = 0.0, prev_dt = 0.0;
  auto nodeDifference = [&](double dt_before) {
    const double d2 = (node_tau - prev_tau).squaredNorm();
    tds += d2 / dt_before;
    peak_td = std::max(peak_td, std::sqrt(d2) / dt_before);
    tv += (node_tau - prev_tau).cwiseAbs().sum();
  };
  Walker walker(problem, sol, N);
  const std::string err = walker.walk([&](const Walker::Piece& pc) {
    // Left end: pe holds the dynamics at the previous piece's right end (the same s).
    if (!have_prev || pc.left.s != prev_s) problem.evaluateValues(pc.left.s, pe, ws);
    check(pe, pc.left.a, pc.left.b);
    if (have_prev) {
      // The node between the previous piece and this one.
      torqueInto(pe, 0.5 * (prev_a_right + pc.left.a), pc.left.b, node_tau);
      if (prev_dt > 0.0) nodeDifference(prev_dt);
      prev_tau = node_tau;
    } else {
      torqueInto(pe, pc.left.a, pc.left.b, prev_tau);
    }
    T += pc.dt;
    for (int i = 0; i < pc.nodes; ++i) {
      problem.evaluateValues(pc.node[i].s, p, ws);
      check(p, pc.node[i].a, pc.node[i].b);
      energy += pc.wt[i] * tau.squaredNorm();
    }
    problem.evaluateValues(pc.right.s, pe, ws);
    check(pe, pc.right.a, pc.right.b);
    have_prev = true;
    prev_a_right = pc.right.a;
    prev_s = pc.right.s;
    prev_b = pc.right.b;
    prev_dt = pc.dt;
  });
  if (!err.empty()) {
    m.error = err;
    return m;
  }
  // The last node: one-sided.
  torqueInto(pe, prev_a_right, prev_b, node_tau);
  nodeDifference(prev_dt);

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
  if (sol.profile_kind == Solution::ProfileKind::kSmoothArcs) {
    if (sol.sddot.size() != sol.s.size()) {
      os << "smooth-arc profile has " << sol.s.size() << " samples but " << sol.sddot.size() << " s'' values";
      return os.str();
    }
    for (size_t i = 0; i < sol.sddot.size(); ++i) {
      if (!std::isfinite(sol.sddot[i])) {
        os << "profile s'' at sample " << i << " (s = " << sol.s[i] << ") is not finite: " << sol.sddot[i];
        return os.str();
      }
    }
    for (size_t j = 0; j < sol.sddot_breaks.size(); ++j) {
      const Solution::SddotBreak& br = sol.sddot_breaks[j];
      if (br.index == 0 || br.index + 1 >= sol.s.size() || (j > 0 && !(br.index > sol.sddot_breaks[j - 1].index))) {
        os << "profile s'' break " << j << " has sample index " << br.index
           << ": expected increasing interior indices (1 to " << sol.s.size() - 2 << ")";
        return os.str();
      }
      if (!std::isfinite(br.sddot_left)) {
        os << "profile s'' break at sample " << br.index << " has a left value that is not finite: " << br.sddot_left;
        return os.str();
      }
    }
  }
  return "";
}

Metrics evaluate(const PathProblem& problem, const Solution& sol, double eps2, const EvalOptions& opt) {
  Metrics m;
  m.error = checkProfile(problem, sol);
  if (!m.error.empty()) return m;
  const int N = std::max(opt.intervals, 2);
  m = measure(problem, sol, eps2, N);
  if (!m.valid || !opt.estimate_error) return m;
  // The finer sub-sampling also halves the pieces of profiles sampled more densely than N.
  const Metrics fine = measure(problem, sol, eps2, 2 * N);
  m.eval_error_estimate = fine.valid ? std::max(std::abs(fine.motion_time - m.motion_time) / m.motion_time,
                                                std::abs(fine.cost - m.cost) / m.cost)
                                     : Metrics::kNaN;
  return m;
}

Trajectory sampleTrajectory(const PathProblem& problem, const Solution& sol, const EvalOptions& opt) {
  Trajectory tr;
  if (!checkProfile(problem, sol).empty()) return tr;
  const int n = problem.dof();
  PathPoint p(n);
  PathWorkspace ws(n);
  VectorXd tau(n);
  double t = 0.0, prev_a_right = 0.0;
  auto push = [&](const Node& nd, double a) {
    problem.evaluateValues(nd.s, p, ws);
    torqueInto(p, a, nd.b, tau);
    tr.t.push_back(t);
    tr.s.push_back(nd.s);
    tr.sdot.push_back(std::sqrt(nd.b));
    tr.sddot.push_back(a);
    tr.tau.emplace_back(tau.data(), tau.data() + n);
  };
  Node last{};
  Walker walker(problem, sol, std::max(opt.intervals, 2));
  const std::string err = walker.walk([&](const Walker::Piece& pc) {
    push(pc.left, tr.s.empty() ? pc.left.a : 0.5 * (prev_a_right + pc.left.a));
    t += pc.dt;
    prev_a_right = pc.right.a;
    last = pc.right;
  });
  if (!err.empty()) return Trajectory{};
  push(last, last.a);
  return tr;
}

std::vector<PhaseState> sampleAtTimes(const PathProblem& problem, const Solution& sol, const std::vector<double>& times,
                                      const EvalOptions& opt) {
  std::vector<PhaseState> out;
  if (!checkProfile(problem, sol).empty()) return out;
  out.reserve(times.size());
  double t0 = 0.0;
  Walker::Piece last{};
  Walker walker(problem, sol, std::max(opt.intervals, 2));
  const std::string err = walker.walk([&](const Walker::Piece& pc) {
    while (out.size() < times.size() && times[out.size()] <= t0 + pc.dt) {
      const size_t k = out.size();
      out.push_back(stateAt(pc, t0, times[k] - t0));
      out.back().t = times[k];
    }
    t0 += pc.dt;
    last = pc;
  });
  if (!err.empty()) return {};
  while (out.size() < times.size()) {
    out.push_back(PhaseState{times[out.size()], last.right.s, std::sqrt(last.right.b), last.right.a});
  }
  return out;
}

double readMotionTime(const PathProblem& problem, const Solution& sol, const EvalOptions& opt) {
  if (!checkProfile(problem, sol).empty()) return Metrics::kNaN;
  double T = 0.0;
  Walker walker(problem, sol, std::max(opt.intervals, 2));
  const std::string err = walker.walk([&](const Walker::Piece& pc) { T += pc.dt; });
  return err.empty() ? T : Metrics::kNaN;
}

}  // namespace tebench
