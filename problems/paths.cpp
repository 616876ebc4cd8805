#include "problems/paths.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace tebench {

std::string jointSpaceUnit(const std::vector<std::string>& joint_units) {
  if (joint_units.empty()) return "rad";
  for (const auto& u : joint_units)
    if (u != joint_units.front()) return "rad+m (mixed)";
  return joint_units.front();
}

JointLinePath::JointLinePath(VectorXd start, VectorXd end, std::string unit)
    : start_(std::move(start)), unit_(std::move(unit)) {
  if (start_.size() != end.size() || start_.size() == 0)
    throw std::invalid_argument("joint line: start and end must have the same, non-zero size");
  const VectorXd d = end - start_;
  length_ = d.norm();
  if (!(length_ > 0.0)) throw std::invalid_argument("joint line: start and end coincide");
  direction_ = d / length_;
}

void JointLinePath::evaluate(double s, PathDerivatives& out) const {
  out.q = start_ + s * direction_;
  out.dq = direction_;
  out.ddq.setZero();
  out.dddq.setZero();
}

JointSplinePath::JointSplinePath(const std::vector<VectorXd>& waypoints, const SplineEnds& ends, std::string unit)
    : waypoints_(waypoints), unit_(std::move(unit)) {
  if (waypoints_.size() < 2) throw std::invalid_argument("joint spline: needs at least 2 waypoints");
  const Eigen::Index n = waypoints_.front().size();
  if (n == 0) throw std::invalid_argument("joint spline: waypoints are empty");
  for (const VectorXd* t : {&ends.start_tangent, &ends.end_tangent})
    if (t->size() != 0 && t->size() != n)
      throw std::invalid_argument("joint spline: an end tangent needs " + std::to_string(n) + " entries");
  knots_.push_back(0.0);
  for (size_t k = 1; k < waypoints_.size(); ++k) {
    if (waypoints_[k].size() != n)
      throw std::invalid_argument("joint spline: waypoint " + std::to_string(k) + " has a different size");
    const double h = (waypoints_[k] - waypoints_[k - 1]).norm();
    if (!(h > 0.0))
      throw std::invalid_argument("joint spline: waypoints " + std::to_string(k - 1) + " and " +
                                  std::to_string(k) + " coincide");
    knots_.push_back(knots_.back() + h);
  }
  // Second derivatives z_k at the knots, from continuity of q' at the interior knots,
  //   h_{k-1} z_{k-1} + 2 (h_{k-1} + h_k) z_k + h_k z_{k+1} = 6 (slope_k - slope_{k-1}),
  // and one condition per end: natural z = 0, or clamped q' = d, which reads
  //   2 h_0 z_0 + h_0 z_1 = 6 (slope_0 - d_0),   h_{K-1} z_{K-1} + 2 h_{K-1} z_K = 6 (d_K - slope_{K-1}).
  // The system is tridiagonal and strictly diagonally dominant: the Thomas algorithm is stable.
  const size_t K = waypoints_.size() - 1;
  std::vector<double> lo(K + 1, 0.0), di(K + 1, 1.0), up(K + 1, 0.0);
  std::vector<VectorXd> rhs(K + 1, VectorXd::Zero(n));
  auto slope = [&](size_t k) -> VectorXd { return (waypoints_[k + 1] - waypoints_[k]) / (knots_[k + 1] - knots_[k]); };
  for (size_t k = 1; k < K; ++k) {
    const double h0 = knots_[k] - knots_[k - 1], h1 = knots_[k + 1] - knots_[k];
    lo[k] = h0;
    di[k] = 2.0 * (h0 + h1);
    up[k] = h1;
    rhs[k] = 6.0 * (slope(k) - slope(k - 1));
  }
  if (ends.start_tangent.size() != 0) {
    const double h = knots_[1] - knots_[0];
    di[0] = 2.0 * h;
    up[0] = h;
    rhs[0] = 6.0 * (slope(0) - ends.start_tangent);
  }
  if (ends.end_tangent.size() != 0) {
    const double h = knots_[K] - knots_[K - 1];
    lo[K] = h;
    di[K] = 2.0 * h;
    rhs[K] = 6.0 * (ends.end_tangent - slope(K - 1));
  }
  for (size_t k = 1; k <= K; ++k) {  // forward elimination
    const double f = lo[k] / di[k - 1];
    di[k] -= f * up[k - 1];
    rhs[k] -= f * rhs[k - 1];
  }
  second_.assign(K + 1, VectorXd::Zero(n));
  second_[K] = rhs[K] / di[K];
  for (size_t k = K; k-- > 0;) second_[k] = (rhs[k] - up[k] * second_[k + 1]) / di[k];
}

std::vector<double> JointSplinePath::breakpoints() const {
  return std::vector<double>(knots_.begin() + 1, knots_.end() - 1);
}

void JointSplinePath::evaluate(double s, PathDerivatives& out) const {
  const size_t K = knots_.size() - 1;
  size_t k = static_cast<size_t>(std::upper_bound(knots_.begin(), knots_.end(), s) - knots_.begin());
  k = std::clamp<size_t>(k, 1, K) - 1;  // segment [knots_[k], knots_[k+1]]
  const double h = knots_[k + 1] - knots_[k];
  const double a = (knots_[k + 1] - s) / h, b = (s - knots_[k]) / h;
  const VectorXd& y0 = waypoints_[k];
  const VectorXd& y1 = waypoints_[k + 1];
  const VectorXd& z0 = second_[k];
  const VectorXd& z1 = second_[k + 1];
  out.q = a * y0 + b * y1 + ((a * a * a - a) * z0 + (b * b * b - b) * z1) * (h * h / 6.0);
  out.dq = (y1 - y0) / h + ((1.0 - 3.0 * a * a) * z0 + (3.0 * b * b - 1.0) * z1) * (h / 6.0);
  out.ddq = a * z0 + b * z1;
  out.dddq = (z1 - z0) / h;
}

Planar2RLinePath::Planar2RLinePath(double l1, double l2, Eigen::Vector2d p0, Eigen::Vector2d p1,
                                   int elbow, double min_sin_q2)
    : l1_(l1), l2_(l2), p0_(p0), elbow_(elbow) {
  if (!(l1 > 0.0) || !(l2 > 0.0)) throw std::invalid_argument("link lengths must be positive");
  if (elbow != 1 && elbow != -1) throw std::invalid_argument("elbow must be +1 or -1");
  const Eigen::Vector2d d = p1 - p0;
  length_ = d.norm();
  if (!(length_ > 0.0)) throw std::invalid_argument("start and end points coincide");
  u_ = d / length_;
  // |sin q2| along the line: cos q2 = (r^2 - l1^2 - l2^2) / (2 l1 l2) with r^2(s) quadratic in s,
  // so the extremes of r lie at the ends or at the point closest to the base.
  const double s_closest = std::clamp(-p0.dot(u_), 0.0, length_);
  for (double s : {0.0, length_, s_closest}) {
    const Eigen::Vector2d p = p0 + s * u_;
    const double c2 = (p.squaredNorm() - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
    const double sin2 = 1.0 - c2 * c2;  // sin^2 q2, negative outside the workspace
    if (!(sin2 >= min_sin_q2 * min_sin_q2)) {
      std::ostringstream os;
      os << "the tip line passes " << (std::abs(c2) > 1.0 ? "outside the workspace" : "through a kinematic singularity")
         << " at (" << p.x() << ", " << p.y() << ") m (|p| = " << p.norm() << ", reach is ["
         << std::abs(l1 - l2) << ", " << l1 + l2 << "] m, cos q2 = " << c2 << ")";
      throw std::invalid_argument(os.str());
    }
  }
}

// q1 = atan2(y, x) - atan2(wy, wx) with one atan2: the angle psi of p conj(w) is q1 up to a turn,
// psi in (-pi, pi]. The difference of the two atan2 lies in (-2 pi, 2 pi); with the elbow up
// (wy >= 0, atan2(wy, wx) in [0, pi)) it is psi - 2 pi exactly when atan2(y, x) < 0 and psi >= 0,
// with the elbow down (by the mirror image) psi + 2 pi when atan2(y, x) > 0 and psi < 0. The signs
// decide the turn except when psi is near 0 with the arm near a singularity (atan2(wy, wx) near
// 0 or pi); there, |psi| < kAmbiguous, the two atan2 are taken as written.
double Planar2RLinePath::q1Of(double x, double y, double wx, double wy) const {
  constexpr double kAmbiguous = 1e-9, kTurn = 2.0 * std::numbers::pi;
  const double psi = std::atan2(wx * y - wy * x, wx * x + wy * y);
  if (std::abs(psi) < kAmbiguous) return std::atan2(y, x) - std::atan2(wy, wx);
  if (elbow_ > 0) return std::signbit(y) && psi >= 0.0 ? psi - kTurn : psi;
  return !std::signbit(y) && psi < 0.0 ? psi + kTurn : psi;
}

void Planar2RLinePath::evaluate(double s, PathDerivatives& out) const { evaluateAt(s, out, true); }

void Planar2RLinePath::evaluateSecondOrder(double s, PathDerivatives& out) const { evaluateAt(s, out, false); }

void Planar2RLinePath::evaluateAt(double s, PathDerivatives& out, bool third) const {
  const Eigen::Vector2d p = p0_ + s * u_;
  const double c2 = std::clamp((p.squaredNorm() - l1_ * l1_ - l2_ * l2_) / (2.0 * l1_ * l2_), -1.0, 1.0);
  const double q2 = elbow_ * std::acos(c2);
  // sin q2 and cos q2 from c2 itself ((1 - c2)(1 + c2) keeps its precision near |c2| = 1).
  const double cos_q2 = c2, sin_q2 = elbow_ * std::sqrt((1.0 - c2) * (1.0 + c2));
  const double wx = l1_ + l2_ * cos_q2, wy = l2_ * sin_q2;  // w = l1 + l2 e^{i q2}
  out.q << q1Of(p.x(), p.y(), wx, wy), q2;
  // Forward kinematics z = sum_k L_k e^{i th_k}, th_1 = q1, th_2 = q1 + q2. Differentiating in s
  //   z'   = sum L_k (i th_k') e_k
  //   z''  = sum L_k (i th_k'' - th_k'^2) e_k
  //   z''' = sum L_k (i th_k''' - 3 th_k' th_k'' - i th_k'^3) e_k
  // and the line gives z' = u, z'' = z''' = 0. At each order the unknown th^(j) enters through
  // the same 2x2 real system  sum_k L_k i e_k th_k^(j) = rhs_j, solved below.
  // The link vectors e_k = L_k e^{i th_k} without further trigonometry: z = p = e^{i q1} w with
  // w = l1 + l2 e^{i q2}, so e_1 = l1 p / w and e_2 = p - e_1.
  using C = std::complex<double>;
  const C I(0.0, 1.0);
  const C z(p.x(), p.y());
  const C w(wx, wy);
  const C e1 = (l1_ / std::norm(w)) * (z * std::conj(w)), e2 = z - e1;
  const C a1 = I * e1, a2 = I * e2;  // columns of the Jacobian in complex form
  // cos and sin of q1 from link 1's vector e1 = l1 e^{i q1}, of q2 from the law of cosines above.
  out.cos_q.resize(2);  // a no-op when sized (a caller may have sized q, q', q'', q''' only)
  out.sin_q.resize(2);
  out.cos_q << e1.real() / l1_, cos_q2;
  out.sin_q << e1.imag() / l1_, sin_q2;
  out.has_trig = true;
  const double det = a1.real() * a2.imag() - a2.real() * a1.imag();  // = l1 l2 sin q2
  auto solve = [&](C rhs, double& t1, double& t2) {
    t1 = (rhs.real() * a2.imag() - a2.real() * rhs.imag()) / det;
    t2 = (a1.real() * rhs.imag() - rhs.real() * a1.imag()) / det;
  };
  double d1, d2, dd1, dd2;
  solve(C(u_.x(), u_.y()), d1, d2);
  solve(d1 * d1 * e1 + d2 * d2 * e2, dd1, dd2);
  out.dq << d1, d2 - d1;
  out.ddq << dd1, dd2 - dd1;
  if (!third) return;
  double ddd1, ddd2;
  solve((3.0 * d1 * dd1 + I * d1 * d1 * d1) * e1 + (3.0 * d2 * dd2 + I * d2 * d2 * d2) * e2, ddd1, ddd2);
  out.dddq << ddd1, ddd2 - ddd1;
}

}  // namespace tebench
