#include "methods/common/limit_check.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

namespace tebench {

LimitCheck checkLimits(const PathProblem& problem, const std::vector<ProfileInterval>& reading,
                       const CheckDensity& density, std::vector<double>* over_hi, std::vector<double>* over_lo,
                       std::vector<IntervalPeak>* peaks, PathValueCache* cache, std::vector<double>* over_v) {
  LimitCheck out;
  if (peaks) peaks->clear();
  if (over_v) over_v->assign(reading.size(), 0.0);
  const int n = problem.dof();
  const size_t cells = reading.size() * static_cast<size_t>(n);
  if (over_hi) over_hi->assign(cells, 0.0);
  if (over_lo) over_lo->assign(cells, 0.0);
  const Limits& lim = problem.limits();
  const bool vel = lim.velocity_max.size() != 0;
  const double sf = problem.length();
  PathPoint p(n), scratch(n);
  PathWorkspace ws(n);
  VectorXd tau(n);
  // A sample inside an interval is measured at one (s'', s'^2): its torque comes from one
  // inverse-dynamics pass (PathProblem::evaluateTorque; on a serial chain one RNEA pass instead of
  // the three of m, c and g), equal to m s'' + c s'^2 + g up to rounding. The interval ends are
  // shared by two intervals (two s'') and take m, c, g; so do all samples when a recording cache
  // keeps them for other profiles, and any sample the cache holds (bangbang's profile output
  // evaluated a quarter and three quarters of each of its intervals, which are samples here). On a
  // model without a one-pass route (RobotModel::pathTorque's default: m s'' + c s'^2 + g of
  // pathValues) both routes give the same numbers bit for bit, so a cache changes nothing; on a
  // serial chain a sample found in a cache differs from its one-pass torque by rounding.
  const bool one_pass = !(cache && cache->recording());
  double evaluated_s = std::numeric_limits<double>::quiet_NaN();  // where vm, vc, vg, vdq were last read
  const double *vm = nullptr, *vc = nullptr, *vg = nullptr, *vdq = nullptr;  // m, c, g, q' there: in p or the cache
  size_t cursor = 0;  // in cache
  if (cache) cache->merge();
  // The path's breakpoints (spline knots): the torque has a kink there, so its peak can sit exactly
  // on one, between any equally spaced points; each is measured too.
  std::vector<double> knots = problem.path().breakpoints();
  std::sort(knots.begin(), knots.end());
  size_t next_knot = 0;
  // Per interval, reused from one to the next (resized, never cleared: every entry read is written
  // first): the sample positions x (distance from s0) and whether each is a knot; per sample j and
  // joint i (index j n + i) s and the excesses.
  std::vector<double> xs, ss, hi, lo, ve;
  std::vector<char> at_knot;
  // The measurement needs tau = m s'' + c s'^2 + g and q' only: evaluateValues (no s-derivatives of
  // the dynamics, the same m, c, g) at the interval ends, once each (an interval's first sample is
  // its neighbour's last), evaluateTorque inside (above).
  // The largest of three neighbouring samples underestimates a smooth peak between them by up to
  // |f''| dx^2 / 8; that was 2.8 times the sampled excess on random regression seed 253 (dp: 4.7e-7
  // measured, 1.29e-6 by the evaluator's other points), and a peak between an interval's first two
  // samples was missed on seed 497 (toppra: 2e-11 measured, 6.9e-6 by the evaluator). So each
  // series' largest sample in an interval is raised to the vertex of the parabola through it and
  // its two neighbours (at an interval end: the end's three samples) when that vertex lies among
  // them: exact for a quadratic peak, no extra evaluations. Not across a knot: the torque has a
  // kink there, where the peak is the (measured) knot itself.
  auto vertex = [](double x0, double f0, double x1, double f1, double x2, double f2) {
    const double d0 = (f1 - f0) / (x1 - x0), d1 = (f2 - f1) / (x2 - x1);
    const double c = (d1 - d0) / (x2 - x0);  // half the second derivative (< 0 at a peak)
    if (!(c < 0.0)) return -std::numeric_limits<double>::infinity();
    const double slope1 = d0 + c * (x1 - x0);  // f'(x1) of the parabola
    const double xv = x1 - slope1 / (2.0 * c);
    if (!(xv >= x0 && xv <= x2)) return -std::numeric_limits<double>::infinity();
    return f1 - slope1 * slope1 / (4.0 * c);
  };
  const size_t nn = static_cast<size_t>(n);
  // torqueViolation's cases written out, calling it only where a limit is exceeded (the same value).
  auto violation = [&](int i, double t) {
    return t > lim.tau_max[i] || t < lim.tau_min[i] ? problem.torqueViolation(i, t) : 0.0;
  };
  for (size_t k = 0; k < reading.size(); ++k) {
    const ProfileInterval& q = reading[k];
    if (!(q.h > 0.0)) continue;
    const int m = std::max({1, density.per_interval,
                            static_cast<int>(std::ceil(density.pieces * q.h / sf - 1e-9))});
    // The equally spaced samples merged with the knots inside the interval, in increasing x; a
    // knot at a sample's x comes after it (the order of sorted (x, is_knot) pairs).
    xs.clear();
    at_knot.clear();
    while (next_knot < knots.size() && knots[next_knot] <= q.s0) ++next_knot;
    size_t kn = next_knot;
    const bool knot_inside = kn < knots.size() && knots[kn] < q.s1;
    for (int j = 0; j <= m; ++j) {
      const double x = (j == m) ? q.h : q.h * j / m;
      if (knot_inside)
        for (; kn < knots.size() && knots[kn] < q.s1 && knots[kn] - q.s0 < x; ++kn) {
          xs.push_back(knots[kn] - q.s0);
          at_knot.push_back(1);
        }
      xs.push_back(x);
      at_knot.push_back(0);
    }
    for (; kn < knots.size() && knots[kn] < q.s1; ++kn) {
      xs.push_back(knots[kn] - q.s0);
      at_knot.push_back(1);
    }
    const size_t ns = xs.size();
    ss.resize(ns);
    hi.resize(ns * nn);
    lo.resize(ns * nn);
    if (vel) ve.resize(ns * nn);
    for (size_t j = 0; j < ns; ++j) {
      const double x = xs[j];
      const double sj = q.sAt(x);
      const double b = x == 0.0 ? q.b0 : (x == q.h ? q.b1 : q.b(x));
      const double a = 0.5 * q.db(x), bp = std::max(b, 0.0), v = vel ? std::sqrt(bp) : 0.0;
      ss[j] = sj;
      // A sample the cache holds is measured from its m, c, g, whichever route it would take.
      const double* known = cache && !(sj == evaluated_s) ? cache->find(sj, &cursor) : nullptr;
      if (one_pass && !known && x != 0.0 && x != q.h) {
        problem.evaluateTorque(sj, a, bp, tau, scratch, ws);
        for (size_t i = 0; i < nn; ++i) {
          const int ii = static_cast<int>(i);
          hi[j * nn + i] = tau[ii] - lim.tau_max[ii];
          lo[j * nn + i] = lim.tau_min[ii] - tau[ii];
          if (vel) ve[j * nn + i] = std::abs(ws.path.dq[ii]) * v - lim.velocity_max[ii];
        }
        continue;
      }
      if (!(sj == evaluated_s)) {
        if (known) {  // (stays valid: a recording cache adds to its pending values only)
          vm = known, vc = known + n, vg = known + 2 * n, vdq = known + 3 * n;
        } else {
          problem.evaluateValues(sj, p, ws);
          if (cache && cache->recording()) cache->add(sj, p);
          vm = p.m.data(), vc = p.c.data(), vg = p.g.data(), vdq = p.dq.data();
        }
      }
      evaluated_s = sj;
      for (size_t i = 0; i < nn; ++i) {
        const int ii = static_cast<int>(i);
        const double t = vm[ii] * a + vc[ii] * bp + vg[ii];  // PathProblem::torque, joint by joint
        hi[j * nn + i] = t - lim.tau_max[ii];
        lo[j * nn + i] = lim.tau_min[ii] - t;
        if (vel) ve[j * nn + i] = std::abs(vdq[ii]) * v - lim.velocity_max[ii];
      }
    }
    IntervalPeak peak{k, q.s0, 0.0};
    // The peak of series f (stride nn from f[i]) in this interval given its largest sample jm (the
    // first of equal ones): that sample raised to the parabola's vertex (above).
    auto top = [&](const std::vector<double>& f, size_t i, size_t jm) {
      const double v = f[jm * nn + i];
      if (ns < 3) return v;
      const size_t c = std::clamp<size_t>(jm, 1, ns - 2);  // the middle of the three
      if (at_knot[c]) return v;
      return std::max(v, vertex(xs[c - 1], f[(c - 1) * nn + i], xs[c], f[c * nn + i], xs[c + 1], f[(c + 1) * nn + i]));
    };
    // The index of series f's largest sample (the first of equal ones).
    auto largest = [&](const std::vector<double>& f, size_t i) {
      size_t jm = 0;
      for (size_t j = 1; j < ns; ++j)
        if (f[j * nn + i] > f[jm * nn + i]) jm = j;
      return jm;
    };
    for (size_t i = 0; i < nn; ++i) {
      const int ii = static_cast<int>(i);
      size_t j_hi = 0, j_lo = 0;  // hi's and lo's largest samples, in one pass
      for (size_t j = 1; j < ns; ++j) {
        if (hi[j * nn + i] > hi[j_hi * nn + i]) j_hi = j;
        if (lo[j * nn + i] > lo[j_lo * nn + i]) j_lo = j;
      }
      const double e_hi = top(hi, i, j_hi), e_lo = top(lo, i, j_lo);
      const double s_hi = ss[j_hi], s_lo = ss[j_lo];
      const size_t cell = k * nn + i;
      if (over_hi) (*over_hi)[cell] = e_hi;
      if (over_lo) (*over_lo)[cell] = e_lo;
      // relative to the limit, as PathProblem::torqueViolation
      const double r_hi = violation(ii, lim.tau_max[ii] + e_hi);
      const double r_lo = violation(ii, lim.tau_min[ii] - e_lo);
      const double e = std::max(r_hi, r_lo), se = r_hi >= r_lo ? s_hi : s_lo;
      if (e > out.torque) out.torque = e, out.torque_s = se, out.torque_joint = ii;
      if (e > peak.excess) peak.s = se, peak.excess = e;
      if (vel) {
        const size_t j_ve = largest(ve, i);
        const double sv = ss[j_ve];
        const double ev = std::max(0.0, top(ve, i, j_ve)) / lim.velocity_max[ii];
        if (ev > out.velocity) out.velocity = ev, out.velocity_s = sv, out.velocity_joint = ii;
        if (over_v) (*over_v)[k] = std::max((*over_v)[k], ev);
        if (ev > peak.excess) peak.s = sv, peak.excess = ev;
      }
    }
    if (peaks && peak.excess > 0.0) peaks->push_back(peak);
  }
  return out;
}

void PathValueCache::add(double s, const PathPoint& p) {
  if (!pending_s_.empty() && !(s > pending_s_.back())) pending_sorted_ = false;
  pending_s_.push_back(s);
  for (const VectorXd* x : {&p.m, &p.c, &p.g, &p.dq}) pending_v_.insert(pending_v_.end(), x->data(), x->data() + n_);
}

void PathValueCache::add(double s, const double* values) {
  if (!pending_s_.empty() && !(s > pending_s_.back())) pending_sorted_ = false;
  pending_s_.push_back(s);
  pending_v_.insert(pending_v_.end(), values, values + 4 * n_);
}

void PathValueCache::clear(int dof) {
  n_ = static_cast<size_t>(dof);
  s_.clear();
  v_.clear();
  pending_s_.clear();
  pending_v_.clear();
  pending_sorted_ = true;
  recording_ = true;
}

void PathValueCache::reserve(size_t entries) {
  pending_s_.reserve(entries);
  pending_v_.reserve(4 * n_ * entries);
}

const double* PathValueCache::find(double s, size_t* cursor) const {
  size_t& k = *cursor;
  while (k < s_.size() && s_[k] < s) ++k;
  return k < s_.size() && s_[k] == s ? v_.data() + 4 * n_ * k : nullptr;
}

void PathValueCache::merge() {
  if (pending_s_.empty()) return;
  if (s_.empty() && pending_sorted_) {  // added in increasing s: taken over as they are
    s_.swap(pending_s_);
    v_.swap(pending_v_);
    pending_s_.clear();
    pending_v_.clear();
    return;
  }
  std::vector<size_t> order(pending_s_.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return pending_s_[a] < pending_s_[b]; });
  const size_t w = 4 * n_;
  std::vector<double> s, v;
  s.reserve(s_.size() + order.size());
  v.reserve(v_.size() + pending_v_.size());
  auto take = [&](double x, const double* values) {
    if (!s.empty() && s.back() == x) return;  // a repeated s: the first values stay
    s.push_back(x);
    v.insert(v.end(), values, values + w);
  };
  size_t a = 0, b = 0;
  while (a < s_.size() || b < order.size()) {
    if (b == order.size() || (a < s_.size() && !(pending_s_[order[b]] < s_[a]))) {
      take(s_[a], v_.data() + w * a);
      ++a;
    } else {
      take(pending_s_[order[b]], pending_v_.data() + w * order[b]);
      ++b;
    }
  }
  s_ = std::move(s);
  v_ = std::move(v);
  pending_s_.clear();
  pending_v_.clear();
  pending_sorted_ = true;
}

bool finalCheck(const std::string& method, const PathProblem& problem, Solution& sol, const std::string& context,
                const CheckDensity& density, bool keep_profile, PathValueCache* cache) {
  if (!hasProfile(sol.status)) return true;
  std::ostringstream os;
  const std::string shape = profileShapeError(sol);
  bool ok = shape.empty();
  if (ok) {
    const LimitCheck c = checkLimits(problem, readProfile(sol), density, nullptr, nullptr, nullptr, cache);
    auto& num = sol.details.numbers;
    num["checked_torque_violation"] = c.torque;
    num["checked_velocity_violation"] = c.velocity;
    num["checked_torque_s"] = c.torque_s;
    num["checked_torque_joint"] = c.torque_joint + 1;
    ok = c.worst() <= kFeasibilityTol;
    if (!ok) {
      os << method << ": the profile exceeds the limits by " << c.worst() << " (relative; torque " << c.torque;
      if (c.torque_joint >= 0) os << " on joint " << c.torque_joint + 1 << " at s = " << c.torque_s;
      os << ", velocity " << c.velocity;
      if (c.velocity_joint >= 0) os << " on joint " << c.velocity_joint + 1 << " at s = " << c.velocity_s;
      os << ")";
    }
  } else {
    os << method << ": the final check cannot read the profile: " << shape;
  }
  if (ok) return true;
  if (!context.empty()) os << " " << context;
  os << "; tolerance " << kFeasibilityTol;
  if (!sol.message.empty()) os << " (" << sol.message << ")";
  if (keep_profile && shape.empty()) {
    sol.status = Status::kAcceptable;
    sol.message = os.str();
    return false;
  }
  sol.status = Status::kNumericalFailure;
  sol.message = os.str();
  sol.s.clear();
  sol.sdot.clear();
  sol.sddot.clear();
  sol.sddot_breaks.clear();
  sol.motion_time = sol.cost = std::numeric_limits<double>::quiet_NaN();
  return false;
}

bool reportExcess(const PathProblem& problem, Solution& sol, const CheckDensity& density) {
  if (!hasProfile(sol.status) || !profileShapeError(sol).empty()) return true;
  const LimitCheck c = checkLimits(problem, readProfile(sol), density);
  sol.details.numbers["checked_torque_violation"] = c.torque;
  sol.details.numbers["checked_velocity_violation"] = c.velocity;
  sol.details.numbers["checked_torque_s"] = c.torque_s;
  sol.details.numbers["checked_torque_joint"] = c.torque_joint + 1;
  if (c.worst() <= kFeasibilityTol) return true;
  std::ostringstream os;
  os << sol.message << (sol.message.empty() ? "" : "; ") << "final check off: limits exceeded by " << c.worst()
     << " (relative)";
  sol.status = Status::kAcceptable;
  sol.message = os.str();
  return false;
}

}  // namespace tebench
