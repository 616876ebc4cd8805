#include "problems/path_problem.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace tebench {

PathPoint::PathPoint(int n) : PathCoefficients(n), q(VectorXd::Zero(n)), dq(VectorXd::Zero(n)) {}

PathWorkspace::PathWorkspace(int n) : path(n) {}

PathProblem::PathProblem(std::string name, std::unique_ptr<RobotModel> robot,
                         std::unique_ptr<Path> path, Limits limits, std::vector<double> default_eps2)
    : name_(std::move(name)), robot_(std::move(robot)), path_(std::move(path)),
      limits_(std::move(limits)), default_eps2_(std::move(default_eps2)) {
  if (!robot_ || !path_) throw std::invalid_argument("problem needs a robot and a path");
  n_ = robot_->dof();
  if (path_->dof() != n_) {
    std::ostringstream os;
    os << "path has " << path_->dof() << " joints but the robot has " << n_;
    throw std::invalid_argument(os.str());
  }
  if (limits_.tau_max.size() != n_ || limits_.tau_min.size() != n_)
    throw std::invalid_argument("torque limits must have one entry per joint (" + std::to_string(n_) + ")");
  for (int i = 0; i < n_; ++i) {
    if (!(limits_.tau_min[i] < limits_.tau_max[i])) {
      std::ostringstream os;
      os << "joint " << i + 1 << ": torque_min " << limits_.tau_min[i] << " is not below torque_max "
         << limits_.tau_max[i];
      throw std::invalid_argument(os.str());
    }
  }
  if (limits_.velocity_max.size() != 0) {
    if (limits_.velocity_max.size() != n_)
      throw std::invalid_argument("velocity limits must have one entry per joint");
    for (int i = 0; i < n_; ++i)
      if (!(limits_.velocity_max[i] > 0.0))
        throw std::invalid_argument("joint " + std::to_string(i + 1) + ": velocity limit must be positive");
  }
  if (!(path_->length() > 0.0)) throw std::invalid_argument("path length must be positive");
}

void PathProblem::evaluate(double s, PathPoint& out, PathWorkspace& ws) const {
  PathDerivatives& d = ws.path;
  path_->evaluate(s, d);
  out.s = s;
  out.q = d.q;
  out.dq = d.dq;
  if (!ws.robot) ws.robot = robot_->makeWorkspace();
  robot_->pathCoefficients(d, out, *ws.robot);
}

void PathProblem::evaluateValues(double s, PathPoint& out, PathWorkspace& ws) const {
  PathDerivatives& d = ws.path;
  path_->evaluateSecondOrder(s, d);
  out.s = s;
  out.q = d.q;
  out.dq = d.dq;
  if (!ws.robot) ws.robot = robot_->makeWorkspace();
  robot_->pathValues(d, out, *ws.robot);
}

void PathProblem::evaluateTorque(double s, double a, double b, VectorXd& tau, PathPoint& scratch,
                                 PathWorkspace& ws) const {
  path_->evaluateSecondOrder(s, ws.path);
  if (!ws.robot) ws.robot = robot_->makeWorkspace();
  robot_->pathTorque(ws.path, a, b, scratch, tau, *ws.robot);
}

PathPoint PathProblem::evaluate(double s) const {
  PathPoint p(n_);
  PathWorkspace ws(n_);
  evaluate(s, p, ws);
  return p;
}

bool PathProblem::isZeroInertia(const PathPoint& p, int i) {
  return std::abs(p.m[i]) <= kZeroInertiaRelTol * p.m.cwiseAbs().maxCoeff();
}

double PathProblem::torqueLimitScale(int joint, bool upper) const {
  const double lo = limits_.tau_min[joint], hi = limits_.tau_max[joint];
  const double floor = kTorqueScaleFloorRel * std::max(std::abs(lo), std::abs(hi));
  return std::max(std::abs(upper ? hi : lo), floor);
}

double PathProblem::torqueViolation(int joint, double tau) const {
  if (tau > limits_.tau_max[joint]) return (tau - limits_.tau_max[joint]) / torqueLimitScale(joint, true);
  if (tau < limits_.tau_min[joint]) return (limits_.tau_min[joint] - tau) / torqueLimitScale(joint, false);
  return 0.0;
}

AccelBounds PathProblem::accelBounds(const PathPoint& p, double b) const {
  AccelBounds r;
  for (int i = 0; i < n_; ++i) {
    const double rest = p.c[i] * b + p.g[i];
    if (isZeroInertia(p, i)) {
      if (rest > limits_.tau_max[i] || rest < limits_.tau_min[i]) {
        r.lo = std::numeric_limits<double>::infinity();
        r.hi = -std::numeric_limits<double>::infinity();
        r.lo_joint = r.hi_joint = i;
        r.lo_limit = r.hi_limit = std::numeric_limits<double>::quiet_NaN();
        return r;
      }
      continue;
    }
    double lo = (limits_.tau_min[i] - rest) / p.m[i];
    double hi = (limits_.tau_max[i] - rest) / p.m[i];
    const bool flip = p.m[i] < 0.0;
    if (flip) std::swap(lo, hi);
    if (lo > r.lo) { r.lo = lo; r.lo_joint = i; r.lo_limit = flip ? limits_.tau_max[i] : limits_.tau_min[i]; }
    if (hi < r.hi) { r.hi = hi; r.hi_joint = i; r.hi_limit = flip ? limits_.tau_min[i] : limits_.tau_max[i]; }
  }
  if (limits_.velocity_max.size() != 0) {
    for (int i = 0; i < n_; ++i) {
      const double v = std::abs(p.dq[i]) * std::sqrt(std::max(b, 0.0));
      if (v > limits_.velocity_max[i]) {
        r.lo = std::numeric_limits<double>::infinity();
        r.hi = -std::numeric_limits<double>::infinity();
        r.lo_joint = r.hi_joint = i;
        r.lo_limit = r.hi_limit = std::numeric_limits<double>::quiet_NaN();
        return r;
      }
    }
  }
  return r;
}

void PathProblem::jointAccelBounds(const PathPoint& p, double b, VectorXd& lo, VectorXd& hi) const {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n_; ++i) {
    const double rest = p.c[i] * b + p.g[i];
    if (isZeroInertia(p, i)) {
      const bool ok = rest <= limits_.tau_max[i] && rest >= limits_.tau_min[i];
      lo[i] = ok ? -kInf : kInf;
      hi[i] = ok ? kInf : -kInf;
      continue;
    }
    const double a = (limits_.tau_max[i] - rest) / p.m[i], c = (limits_.tau_min[i] - rest) / p.m[i];
    hi[i] = p.m[i] > 0.0 ? a : c;
    lo[i] = p.m[i] > 0.0 ? c : a;
  }
}

MvcPoint PathProblem::mvcPoint(const PathPoint& p) const {
  // Each bound as alpha + beta b with the s'' coefficient normalised to 1:
  //   upper_i(b) = (U_i - g_i)/m_i - (c_i/m_i) b,  lower_j(b) = (L_j - g_j)/m_j - (c_j/m_j) b,
  // U_i, L_j the limits that bound s'' from above / below. upper_i(b) >= lower_j(b) is affine in b;
  // where it tightens with b (beta < 0) it caps b at -alpha/beta. The lowest cap is the vertex.
  double best = std::numeric_limits<double>::infinity();
  int up = -1, lo = -1;
  double up_lim = 0.0, lo_lim = 0.0;
  for (int i = 0; i < n_; ++i) {
    if (isZeroInertia(p, i)) {
      // c_i b + g_i in [tau_min_i, tau_max_i]: a cap on b where c_i pushes towards a limit.
      if (p.c[i] == 0.0) continue;
      const double lim = p.c[i] > 0.0 ? limits_.tau_max[i] : limits_.tau_min[i];
      const double b = (lim - p.g[i]) / p.c[i];
      if (b < best) { best = b; up = i; lo = -1; up_lim = lim; }
      continue;
    }
    const double U = p.m[i] > 0.0 ? limits_.tau_max[i] : limits_.tau_min[i];
    for (int j = 0; j < n_; ++j) {
      if (j == i || isZeroInertia(p, j)) continue;
      const double Lj = p.m[j] > 0.0 ? limits_.tau_min[j] : limits_.tau_max[j];
      const double alpha = (U - p.g[i]) / p.m[i] - (Lj - p.g[j]) / p.m[j];
      const double beta = -p.c[i] / p.m[i] + p.c[j] / p.m[j];
      if (!(beta < 0.0)) continue;
      const double b = -alpha / beta;
      if (b < best) { best = b; up = i; lo = j; up_lim = U; lo_lim = Lj; }
    }
  }
  MvcPoint r;
  if (up < 0) return r;
  r.b = best;
  r.up_joint = up;
  r.lo_joint = lo;
  r.up_limit = up_lim;
  r.lo_limit = lo_lim;
  const int i = up;
  if (lo < 0) {
    // b = (lim - g_i) / c_i
    r.db = (-p.dg[i] * p.c[i] - (up_lim - p.g[i]) * p.dc[i]) / (p.c[i] * p.c[i]);
    return r;
  }
  const int j = lo;
  // b = -alpha / beta with alpha = A_i - A_j, beta = -C_i + C_j (A = (lim - g)/m, C = c/m).
  const double Ai = (up_lim - p.g[i]) / p.m[i], Aj = (lo_lim - p.g[j]) / p.m[j];
  const double alpha = Ai - Aj;
  const double beta = -p.c[i] / p.m[i] + p.c[j] / p.m[j];
  const double dAi = (-p.dg[i] * p.m[i] - (up_lim - p.g[i]) * p.dm[i]) / (p.m[i] * p.m[i]);
  const double dAj = (-p.dg[j] * p.m[j] - (lo_lim - p.g[j]) * p.dm[j]) / (p.m[j] * p.m[j]);
  const double dCi = (p.dc[i] * p.m[i] - p.c[i] * p.dm[i]) / (p.m[i] * p.m[i]);
  const double dCj = (p.dc[j] * p.m[j] - p.c[j] * p.dm[j]) / (p.m[j] * p.m[j]);
  const double dalpha = dAi - dAj, dbeta = -dCi + dCj;
  r.db = -(dalpha * beta - alpha * dbeta) / (beta * beta);
  r.a = (up_lim - p.g[i] - p.c[i] * best) / p.m[i];
  return r;
}

double PathProblem::velocityCapSquared(const PathPoint& p) const {
  double best = std::numeric_limits<double>::infinity();
  if (limits_.velocity_max.size() != 0)
    for (int i = 0; i < n_; ++i)
      if (p.dq[i] != 0.0) best = std::min(best, std::pow(limits_.velocity_max[i] / p.dq[i], 2));
  return best;
}

double PathProblem::mvcSquared(const PathPoint& p) const {
  return std::max(std::min(mvcPoint(p).b, velocityCapSquared(p)), 0.0);
}

double PathProblem::mvc(double s) const { return std::sqrt(mvcSquared(evaluate(s))); }

std::vector<ZeroInertiaPoint> PathProblem::zeroInertiaSingularities(int samples, double rel_tol) const {
  std::vector<ZeroInertiaPoint> out;
  PathPoint p(n_);
  PathWorkspace ws(n_);
  const double sf = length();
  auto m_at = [&](double s, int i) { evaluateValues(s, p, ws); return p.m[i]; };
  // The scan's samples, evaluated once for all joints (index k n + i).
  const size_t nn = static_cast<size_t>(n_);
  std::vector<double> scan((static_cast<size_t>(samples) + 1) * nn);
  for (int k = 0; k <= samples; ++k) {
    evaluateValues(sf * k / samples, p, ws);
    for (size_t i = 0; i < nn; ++i) scan[static_cast<size_t>(k) * nn + i] = p.m[static_cast<int>(i)];
  }
  for (int i = 0; i < n_; ++i) {
    double s0 = 0.0, m0 = scan[static_cast<size_t>(i)];
    for (int k = 1; k <= samples; ++k) {
      const double s1 = sf * k / samples, m1 = scan[static_cast<size_t>(k) * nn + static_cast<size_t>(i)];
      if ((m0 < 0.0 && m1 > 0.0) || (m0 > 0.0 && m1 < 0.0)) {
        double a = s0, b = s1;
        for (int it = 0; it < 200 && b - a > rel_tol * sf; ++it) {
          const double mid = 0.5 * (a + b);
          if ((m_at(mid, i) < 0.0) == (m0 < 0.0)) a = mid; else b = mid;
        }
        ZeroInertiaPoint z;
        z.s = 0.5 * (a + b);
        z.joint = i;
        evaluate(z.s, p, ws);
        if (p.c[i] != 0.0) {
          z.limit = p.c[i] > 0.0 ? limits_.tau_max[i] : limits_.tau_min[i];
          z.b = (z.limit - p.g[i]) / p.c[i];
          const double den = p.dm[i] + 2.0 * p.c[i];
          if (den != 0.0) z.a = -(p.dc[i] * z.b + p.dg[i]) / den;
        }
        out.push_back(z);
      }
      s0 = s1;
      m0 = m1;
    }
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const ZeroInertiaPoint& x, const ZeroInertiaPoint& y) { return x.s < y.s; });
  return out;
}

std::vector<double> PathProblem::zeroInertiaPoints(int samples, double rel_tol) const {
  std::vector<double> out;
  for (const ZeroInertiaPoint& z : zeroInertiaSingularities(samples, rel_tol)) out.push_back(z.s);
  return out;
}

void PathProblem::checkHoldable(int samples) const {
  PathPoint p(n_);
  PathWorkspace ws(n_);
  for (int k = 0; k <= samples; ++k) {
    const double s = length() * k / samples;
    evaluateValues(s, p, ws);
    const AccelBounds ab = accelBounds(p, 0.0);
    if (!ab.feasible()) {
      std::ostringstream os;
      const int j = ab.lo_joint;
      os << "the torque limits cannot hold the arm at rest at s = " << s << " (joint " << j + 1
         << ": static torque g = " << p.g[j] << ", limits [" << limits_.tau_min[j] << ", "
         << limits_.tau_max[j] << "])";
      throw std::invalid_argument(os.str());
    }
  }
}

void PathProblem::checkRestToRest() const {
  PathPoint p(n_);
  PathWorkspace ws(n_);
  const double sf = length();
  // One end: sign +1 needs some s'' > 0 at b = 0 (start), -1 some s'' < 0 (stop).
  auto check = [&](double s, int sign) {
    evaluateValues(s, p, ws);
    const AccelBounds ab = accelBounds(p, 0.0);
    const bool ok = ab.feasible() && (sign > 0 ? ab.hi > 0.0 : ab.lo < 0.0);
    if (ok) return true;
    std::ostringstream os;
    const int j = sign > 0 ? ab.hi_joint : ab.lo_joint;
    os << (sign > 0 ? "the arm cannot leave s = 0 forward from rest" : "the arm cannot stop at s_f from rest")
       << ": at s = " << s << " the torque limits allow s'' in [" << ab.lo << ", " << ab.hi << "] at s' = 0";
    if (j >= 0)
      os << " (joint " << j + 1 << ": static torque g = " << p.g[j] << ", limits [" << limits_.tau_min[j] << ", "
         << limits_.tau_max[j] << "], m = " << p.m[j] << ")";
    os << ", so no rest-to-rest motion exists";
    throw std::invalid_argument(os.str());
  };
  // A zero-inertia joint whose static torque is on a limit: s'' is then bounded only off the end.
  auto onLimitWithoutInertia = [&]() {
    for (int i = 0; i < n_; ++i)
      if (isZeroInertia(p, i) && (p.g[i] >= limits_.tau_max[i] || p.g[i] <= limits_.tau_min[i])) return true;
    return false;
  };
  constexpr double kInside = 1e-6;  // relative to s_f: just inside the path, still "at" the end
  check(0.0, +1);
  if (onLimitWithoutInertia()) check(kInside * sf, +1);
  check(sf, -1);
  if (onLimitWithoutInertia()) check((1.0 - kInside) * sf, -1);
}

}  // namespace tebench
