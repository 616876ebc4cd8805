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
      os << "joint " << i << ": torque_min " << limits_.tau_min[i] << " is not below torque_max "
         << limits_.tau_max[i];
      throw std::invalid_argument(os.str());
    }
  }
  if (limits_.velocity_max.size() != 0) {
    if (limits_.velocity_max.size() != n_)
      throw std::invalid_argument("velocity limits must have one entry per joint");
    for (int i = 0; i < n_; ++i)
      if (!(limits_.velocity_max[i] > 0.0))
        throw std::invalid_argument("joint " + std::to_string(i) + ": velocity limit must be positive");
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

PathPoint PathProblem::evaluate(double s) const {
  PathPoint p(n_);
  PathWorkspace ws(n_);
  evaluate(s, p, ws);
  return p;
}

namespace {
bool isZeroInertia(const PathPoint& p, int i) {
  return std::abs(p.m[i]) <= PathProblem::kZeroInertiaRelTol * p.m.cwiseAbs().maxCoeff();
}
}  // namespace

AccelBounds PathProblem::accelBounds(const PathPoint& p, double b) const {
  AccelBounds r;
  for (int i = 0; i < n_; ++i) {
    const double rest = p.c[i] * b + p.g[i];
    if (isZeroInertia(p, i)) {
      if (rest > limits_.tau_max[i] || rest < limits_.tau_min[i]) {
        r.lo = std::numeric_limits<double>::infinity();
        r.hi = -std::numeric_limits<double>::infinity();
        r.lo_joint = r.hi_joint = i;
        return r;
      }
      continue;
    }
    double lo = (limits_.tau_min[i] - rest) / p.m[i];
    double hi = (limits_.tau_max[i] - rest) / p.m[i];
    if (p.m[i] < 0.0) std::swap(lo, hi);
    if (lo > r.lo) { r.lo = lo; r.lo_joint = i; }
    if (hi < r.hi) { r.hi = hi; r.hi_joint = i; }
  }
  if (limits_.velocity_max.size() != 0) {
    for (int i = 0; i < n_; ++i) {
      const double v = std::abs(p.dq[i]) * std::sqrt(std::max(b, 0.0));
      if (v > limits_.velocity_max[i]) {
        r.lo = std::numeric_limits<double>::infinity();
        r.hi = -std::numeric_limits<double>::infinity();
        r.lo_joint = r.hi_joint = i;
        return r;
      }
    }
  }
  return r;
}

double PathProblem::mvcSquared(const PathPoint& p) const {
  double best = std::numeric_limits<double>::infinity();
  // Write each bound as alpha + beta b with the s'' coefficient normalised to 1:
  //   upper_i(b) = (tau_hi_i - g_i)/m_i - (c_i/m_i) b,  lower_j(b) likewise.
  // upper_i(b) >= lower_j(b) is affine in b; where it tightens with b it caps b.
  for (int i = 0; i < n_; ++i) {
    if (isZeroInertia(p, i)) {
      // c_i b + g_i in [tau_min_i, tau_max_i]
      if (p.c[i] > 0.0) best = std::min(best, (limits_.tau_max[i] - p.g[i]) / p.c[i]);
      if (p.c[i] < 0.0) best = std::min(best, (limits_.tau_min[i] - p.g[i]) / p.c[i]);
      continue;
    }
    const double up_i = (p.m[i] > 0.0 ? limits_.tau_max[i] : limits_.tau_min[i]);
    for (int j = 0; j < n_; ++j) {
      if (j == i || isZeroInertia(p, j)) continue;
      const double lo_j = (p.m[j] > 0.0 ? limits_.tau_min[j] : limits_.tau_max[j]);
      const double alpha = (up_i - p.g[i]) / p.m[i] - (lo_j - p.g[j]) / p.m[j];
      const double beta = -p.c[i] / p.m[i] + p.c[j] / p.m[j];
      if (beta < 0.0) best = std::min(best, -alpha / beta);
    }
  }
  if (limits_.velocity_max.size() != 0)
    for (int i = 0; i < n_; ++i)
      if (p.dq[i] != 0.0) best = std::min(best, std::pow(limits_.velocity_max[i] / p.dq[i], 2));
  return std::max(best, 0.0);
}

double PathProblem::mvc(double s) const { return std::sqrt(mvcSquared(evaluate(s))); }

std::vector<double> PathProblem::zeroInertiaPoints(int samples) const {
  std::vector<double> out;
  PathPoint p(n_);
  PathWorkspace ws(n_);
  const double sf = length();
  auto m_at = [&](double s, int i) { evaluate(s, p, ws); return p.m[i]; };
  for (int i = 0; i < n_; ++i) {
    double s0 = 0.0, m0 = m_at(0.0, i);
    for (int k = 1; k <= samples; ++k) {
      const double s1 = sf * k / samples, m1 = m_at(s1, i);
      if ((m0 < 0.0 && m1 > 0.0) || (m0 > 0.0 && m1 < 0.0)) {
        double a = s0, b = s1, ma = m0;
        while (b - a > 1e-12 * sf) {
          const double mid = 0.5 * (a + b), mm = m_at(mid, i);
          if ((mm < 0.0) == (ma < 0.0)) { a = mid; ma = mm; } else { b = mid; }
        }
        out.push_back(0.5 * (a + b));
      }
      s0 = s1;
      m0 = m1;
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

void PathProblem::checkHoldable(int samples) const {
  PathPoint p(n_);
  PathWorkspace ws(n_);
  for (int k = 0; k <= samples; ++k) {
    const double s = length() * k / samples;
    evaluate(s, p, ws);
    const AccelBounds ab = accelBounds(p, 0.0);
    if (!ab.feasible()) {
      std::ostringstream os;
      const int j = ab.lo_joint;
      os << "the torque limits cannot hold the arm at rest at s = " << s << " (joint " << j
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
    evaluate(s, p, ws);
    const AccelBounds ab = accelBounds(p, 0.0);
    const bool ok = ab.feasible() && (sign > 0 ? ab.hi > 0.0 : ab.lo < 0.0);
    if (ok) return true;
    std::ostringstream os;
    const int j = sign > 0 ? ab.hi_joint : ab.lo_joint;
    os << (sign > 0 ? "the arm cannot leave s = 0 forward from rest" : "the arm cannot stop at s_f from rest")
       << ": at s = " << s << " the torque limits allow s'' in [" << ab.lo << ", " << ab.hi << "] at s' = 0";
    if (j >= 0)
      os << " (joint " << j << ": static torque g = " << p.g[j] << ", limits [" << limits_.tau_min[j] << ", "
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
