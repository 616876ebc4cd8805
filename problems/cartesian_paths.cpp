#include "problems/cartesian_paths.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace tebench {

ToolLine::ToolLine(const Eigen::Vector3d& start, const Eigen::Vector3d& end) : start_(start) {
  const Eigen::Vector3d d = end - start;
  length_ = d.norm();
  if (!(length_ > 0.0)) throw std::invalid_argument("tool line: start and end coincide");
  u_ = d / length_;
}

void ToolLine::evaluate(double s, CurvePoint& out) const {
  out.x = start_ + s * u_;
  out.dx = u_;
  out.ddx.setZero();
  out.dddx.setZero();
}

ToolArc::ToolArc(const Eigen::Vector3d& centre, const Eigen::Vector3d& start, const Eigen::Vector3d& normal,
                 double angle)
    : centre_(centre), angle_(std::abs(angle)) {
  const Eigen::Vector3d d = start - centre;
  r_ = d.norm();
  if (!(r_ > 0.0)) throw std::invalid_argument("tool arc: start and centre coincide (radius 0)");
  if (!(normal.norm() > 0.0)) throw std::invalid_argument("tool arc: the normal is zero");
  const Eigen::Vector3d n = normal.normalized();
  if (std::abs(n.dot(d)) > 1e-9 * r_)
    throw std::invalid_argument("tool arc: start - centre is not perpendicular to the normal");
  if (!(angle_ > 0.0) || angle_ > 2.0 * M_PI + 1e-12)
    throw std::invalid_argument("tool arc: |angle| must be in (0, 2 pi]");
  e1_ = (d - n.dot(d) * n) / r_;
  e2_ = (angle > 0.0 ? 1.0 : -1.0) * n.cross(e1_);
}

void ToolArc::evaluate(double s, CurvePoint& out) const {
  const double phi = s / r_, c = std::cos(phi), sn = std::sin(phi);
  out.x = centre_ + r_ * (c * e1_ + sn * e2_);
  out.dx = -sn * e1_ + c * e2_;
  out.ddx = -(c * e1_ + sn * e2_) / r_;
  out.dddx = (sn * e1_ - c * e2_) / (r_ * r_);
}

namespace {

// TaskLU's factorisation and solve for a size N known at compile time. GCC -O3 leaves these
// nested loops rolled (the solve took ~520 instructions at N = 6); the pragmas unroll them fully
// (~230), the same operations in the same order.
template <int N>
void luFactor(double (&a)[6][6], int (&t)[6]) {
#pragma GCC unroll 6
  for (int k = 0; k < N; ++k) {
    // The first largest |a| in column k on or below the diagonal (maxCoeff's choice).
    int p = k;
    double big = std::abs(a[k][k]);
#pragma GCC unroll 6
    for (int r = k + 1; r < N; ++r)
      if (std::abs(a[k][r]) > big) {
        big = std::abs(a[k][r]);
        p = r;
      }
    t[k] = p;
    if (big != 0.0) {
      if (p != k)
        for (int c = 0; c < N; ++c) std::swap(a[c][k], a[c][p]);
      const double d = a[k][k];
#pragma GCC unroll 6
      for (int r = k + 1; r < N; ++r) a[k][r] /= d;
    }
    // The rank-one update of the trailing block, a(r, c) -= a(k, c) a(r, k).
#pragma GCC unroll 6
    for (int c = k + 1; c < N; ++c) {
      const double u = a[c][k];
#pragma GCC unroll 6
      for (int r = k + 1; r < N; ++r) a[c][r] -= u * a[k][r];
    }
  }
}
template <int N>
void luSolve(const double (&a)[6][6], const int (&t)[6], double* x) {
  for (int k = 0; k < N; ++k) std::swap(x[k], x[t[k]]);
#pragma GCC unroll 6
  for (int c = 0; c < N; ++c)  // L (unit diagonal), by columns
    if (x[c] != 0.0)
#pragma GCC unroll 6
      for (int r = c + 1; r < N; ++r) x[r] -= x[c] * a[c][r];
#pragma GCC unroll 6
  for (int c = N - 1; c >= 0; --c)  // U, by columns from the last
    if (x[c] != 0.0) {
      x[c] /= a[c][c];
#pragma GCC unroll 6
      for (int r = 0; r < c; ++r) x[r] -= x[c] * a[c][r];
    }
}

}  // namespace

void CartesianPath::TaskLU::compute(const TaskMatrix& A) {
  n_ = static_cast<int>(A.rows());
  for (int c = 0; c < n_; ++c)
    for (int r = 0; r < n_; ++r) a_[c][r] = A(r, c);
  factor();
}

void CartesianPath::TaskLU::factor() {
  switch (n_) {
    case 1: luFactor<1>(a_, t_); break;
    case 2: luFactor<2>(a_, t_); break;
    case 3: luFactor<3>(a_, t_); break;
    case 4: luFactor<4>(a_, t_); break;
    case 5: luFactor<5>(a_, t_); break;
    case 6: luFactor<6>(a_, t_); break;
    default: throw std::invalid_argument("TaskLU: size " + std::to_string(n_) + " outside 1..6");
  }
}

void CartesianPath::TaskLU::compute(const Jacobian& J, const std::vector<int>& rows) {
  n_ = static_cast<int>(rows.size());
  for (int c = 0; c < n_; ++c)
    for (int r = 0; r < n_; ++r) a_[c][r] = J(rows[static_cast<size_t>(r)], c);
  factor();
}

void CartesianPath::TaskLU::solve(const TaskVector& b, TaskVector& x) const {
  x = b;
  double* v = x.data();
  switch (n_) {
    case 1: luSolve<1>(a_, t_, v); break;
    case 2: luSolve<2>(a_, t_, v); break;
    case 3: luSolve<3>(a_, t_, v); break;
    case 4: luSolve<4>(a_, t_, v); break;
    case 5: luSolve<5>(a_, t_, v); break;
    case 6: luSolve<6>(a_, t_, v); break;
    default: break;  // compute() accepted no other size
  }
}

struct CartesianPath::Scratch {
  Eigen::Vector3d p;
  Eigen::Matrix3d R;
  Jacobian J;
  ToolJet jet;
  CurvePoint c;
  TaskMatrix JT;
  TaskLU lu;  // newton's last factorisation of J_T
  TaskVector e, rhs, step;
  void size(int n) {
    if (J.cols() != n) J.setZero(6, n);
  }
};

namespace {

std::string vecText(const VectorXd& v) {
  std::ostringstream os;
  os << "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) os << (i ? ", " : "") << v[i];
  os << "]";
  return os.str();
}

double sigmaMin(const CartesianPath::TaskMatrix& JT) {
  Eigen::JacobiSVD<CartesianPath::TaskMatrix> svd(JT);
  return svd.singularValues().minCoeff();
}

}  // namespace

CartesianPath::CartesianPath(const Kinematics& kinematics, std::unique_ptr<ToolCurve> curve, const VectorXd& seed,
                             CartesianPathOptions options)
    : kin_(kinematics), curve_(std::move(curve)), n_(kinematics.dof()) {
  if (!curve_) throw std::invalid_argument("Cartesian path: no curve");
  const bool planar = kin_.planar();
  const std::vector<int> pos = planar ? std::vector<int>{0, 1} : std::vector<int>{0, 1, 2};
  const std::vector<int> rot = planar ? std::vector<int>{5} : std::vector<int>{3, 4, 5};
  const int np = static_cast<int>(pos.size()), nr = static_cast<int>(rot.size());
  position_rows_ = np;
  rows_ = pos;
  if (n_ == np) {
    fixed_orientation_ = false;
  } else if (n_ == np + nr) {
    fixed_orientation_ = true;
    rows_.insert(rows_.end(), rot.begin(), rot.end());
  } else {
    std::ostringstream os;
    os << "a Cartesian path needs as many joints as task coordinates: " << np << " (" << (planar ? "planar" : "spatial")
       << " position) or " << np + nr << " (position and fixed orientation); the robot has " << n_;
    throw std::invalid_argument(os.str());
  }
  if (static_cast<int>(rows_.size()) > kin_.taskDimension())
    throw std::invalid_argument("the robot controls only " + std::to_string(kin_.taskDimension()) +
                                " task coordinates, the path needs " + std::to_string(rows_.size()));
  if (seed.size() != n_) throw std::invalid_argument("the seed needs " + std::to_string(n_) + " joint values");
  const bool limits = options.joint_min.size() != 0 || options.joint_max.size() != 0;
  if (limits && (options.joint_min.size() != n_ || options.joint_max.size() != n_))
    throw std::invalid_argument("joint limits need " + std::to_string(n_) + " entries each (min and max)");
  if (!(options.min_singular_value >= 0.0)) throw std::invalid_argument("min_singular_value must be >= 0");

  Scratch w;
  w.size(n_);
  {
    Eigen::Vector3d p;
    kin_.toolPose(seed, p, R_target_);
  }
  const double L = curve_->length();
  const int N = std::max(16, static_cast<int>(std::ceil(L / kNodeSpacing)));
  h_ = L / N;

  // The start: Levenberg-Marquardt from the seed, then undamped Newton to rounding.
  VectorXd q = seed;
  curve_->evaluate(0.0, w.c);
  residual(w.c.x, q, w, w.e);
  double err = w.e.norm(), lambda = 1e-3;
  for (int it = 0; it < 500 && err > 1e-12; ++it) {
    taskJacobian(q, w, w.JT);
    const TaskMatrix A = w.JT.transpose() * w.JT + lambda * lambda * TaskMatrix::Identity(n_, n_);
    const TaskVector dq = A.ldlt().solve(w.JT.transpose() * w.e);
    const VectorXd trial = q + VectorXd(dq);
    residual(w.c.x, trial, w, w.rhs);
    if (w.rhs.norm() < err) {
      q = trial;
      err = w.rhs.norm();
      lambda = std::max(lambda / 3.0, 1e-12);
    } else {
      lambda *= 4.0;
      if (lambda > 1e8) break;
    }
  }
  newton(w.c.x, q, 20, w);
  residual(w.c.x, q, w, w.e);
  if (!(w.e.norm() <= 1e-10)) {
    std::ostringstream os;
    os << "inverse kinematics from the seed " << vecText(seed) << " does not reach the start of the path (residual "
       << w.e.norm() << ")";
    throw std::invalid_argument(os.str());
  }

  sigma_min_ = std::numeric_limits<double>::infinity();
  sigma_min_s_ = 0.0;
  // Check the node at s, then store it with its derivatives.
  auto accept = [&](double s, const VectorXd& qs) {
    taskJacobian(qs, w, w.JT);
    const double sigma = sigmaMin(w.JT);
    if (sigma < sigma_min_) {
      sigma_min_ = sigma;
      sigma_min_s_ = s;
    }
    if (!(sigma >= options.min_singular_value)) {
      std::ostringstream os;
      os << "the path comes within the singularity margin at s = " << s << " m: the smallest singular value of the "
         << "task Jacobian is " << sigma << " < min_singular_value " << options.min_singular_value
         << " (q = " << vecText(qs) << ")";
      throw std::invalid_argument(os.str());
    }
    if (limits)
      for (int i = 0; i < n_; ++i)
        if (!(qs[i] >= options.joint_min[i] && qs[i] <= options.joint_max[i])) {
          std::ostringstream os;
          os << "the path leaves the joint limits at s = " << s << " m: q[" << i << "] = " << qs[i] << " outside ["
             << options.joint_min[i] << ", " << options.joint_max[i] << "]";
          throw std::invalid_argument(os.str());
        }
    PathDerivatives d(n_);
    d.q = qs;
    derivatives(s, d, w);
    return d;
  };
  nodes_.reserve(static_cast<size_t>(N) + 1);
  nodes_.push_back(accept(0.0, q));
  // Continuation: node k to k+1 in as many equal sub-steps as it takes for every predictor to
  // land within kMaxCorrection of its Newton solution.
  constexpr double kMaxCorrection = 1e-3;  // [rad or m]
  for (int k = 0; k < N; ++k) {
    const double s1 = (k + 1) * h_;
    bool done = false;
    for (int parts = 1; parts <= 1 << 12 && !done; parts *= 2) {
      PathDerivatives d = nodes_.back();
      double s = k * h_;
      bool ok = true;
      for (int j = 1; j <= parts && ok; ++j) {
        const double sn = (j == parts) ? s1 : k * h_ + h_ * j / parts;
        VectorXd qn(n_);
        predict(d, sn - s, qn);
        const VectorXd guess = qn;
        curve_->evaluate(sn, w.c);
        const double last = newton(w.c.x, qn, 30, w);
        ok = last <= 1e-12 && (qn - guess).lpNorm<Eigen::Infinity>() <= kMaxCorrection;
        if (ok && j < parts) {
          d.q = qn;
          derivatives(sn, d, w);
          s = sn;
        } else if (ok) {
          q = qn;
        }
      }
      done = ok;
    }
    if (!done) {
      std::ostringstream os;
      os << "inverse kinematics cannot follow the path beyond s = " << k * h_ << " m (near a singularity or the "
         << "edge of the workspace; q = " << vecText(nodes_.back().q) << ")";
      throw std::invalid_argument(os.str());
    }
    nodes_.push_back(accept(s1, q));
  }
}

std::string CartesianPath::parameterMeaning() const {
  return "s = arc length of the tool point along " + curve_->describe() +
         (fixed_orientation_ ? " (tool orientation held at the seed's)" : " (position only)");
}

void CartesianPath::residual(const Eigen::Vector3d& x, const VectorXd& q, Scratch& w, TaskVector& e) const {
  kin_.toolPose(q, w.p, w.R);
  poseResidual(x, w, e);
}

void CartesianPath::poseResidual(const Eigen::Vector3d& x, Scratch& w, TaskVector& e) const {
  e.resize(static_cast<Eigen::Index>(rows_.size()));
  for (int i = 0; i < position_rows_; ++i) e[i] = x[rows_[static_cast<size_t>(i)]] - w.p[rows_[static_cast<size_t>(i)]];
  if (fixed_orientation_) {
    // The rotation vector of R_target R^T (base frame): to first order J_w dq.
    const Eigen::Vector3d rv = rotationVector(R_target_ * w.R.transpose());
    for (size_t i = static_cast<size_t>(position_rows_); i < rows_.size(); ++i)
      e[static_cast<Eigen::Index>(i)] = rv[rows_[i] - 3];
  }
}

Eigen::Vector3d CartesianPath::rotationVector(const Eigen::Matrix3d& M) {
  // With v = sin(theta) times the axis (the skew part of M), theta / sin(theta) =
  // 1 + |v|^2 / 6 + 3 |v|^4 / 40 + ...: below |v| = 1e-4 the truncation is under 1e-17 relative,
  // AngleAxis's value to rounding without its square root and atan2 (Newton's residuals near the
  // path are ~1e-12 rad).
  Eigen::Vector3d v(0.5 * (M(2, 1) - M(1, 2)), 0.5 * (M(0, 2) - M(2, 0)), 0.5 * (M(1, 0) - M(0, 1)));
  const double v2 = v.squaredNorm();
  if (v2 < 1e-8 && M.trace() > 1.0) return v * (1.0 + v2 / 6.0);
  const Eigen::AngleAxisd aa(M);
  return aa.angle() * aa.axis();
}

void CartesianPath::taskJacobian(const VectorXd& q, Scratch& w, TaskMatrix& JT) const {
  kin_.jacobian(q, w.J);
  taskRows(w, JT);
}

void CartesianPath::taskRows(Scratch& w, TaskMatrix& JT) const {
  JT.resize(static_cast<Eigen::Index>(rows_.size()), n_);
  for (size_t i = 0; i < rows_.size(); ++i) JT.row(static_cast<Eigen::Index>(i)) = w.J.row(rows_[i]);
}

double CartesianPath::newton(const Eigen::Vector3d& x, VectorXd& q, int max_iterations, Scratch& w) const {
  double last = std::numeric_limits<double>::infinity();
  for (int it = 0; it < max_iterations; ++it) {
    kin_.poseAndJacobian(q, w.p, w.R, w.J);
    poseResidual(x, w, w.e);
    w.lu.compute(w.J, rows_);
    w.lu.solve(w.e, w.step);
    if (!w.step.allFinite()) return std::numeric_limits<double>::infinity();
    q += w.step;
    last = w.step.lpNorm<Eigen::Infinity>();
    if (last <= kNewtonStep * (1.0 + q.lpNorm<Eigen::Infinity>())) break;
  }
  return last;
}

void CartesianPath::derivatives(double s, PathDerivatives& out, Scratch& w, bool third, bool reuse_lu) const {
  curve_->evaluate(s, w.c);
  if (!reuse_lu) {
    kin_.jacobian(out.q, w.J);
    w.lu.compute(w.J, rows_);
  }
  const TaskLU& lu = w.lu;
  const auto m = static_cast<Eigen::Index>(rows_.size());
  // Position rows of the target derivatives; orientation rows of a fixed orientation are 0.
  auto target = [&](const Eigen::Vector3d& dx, TaskVector& r) {
    r.setZero(m);
    for (int i = 0; i < position_rows_; ++i) r[i] = dx[rows_[static_cast<size_t>(i)]];
  };
  // The task rows of a jet's (position, angular) derivative pair, subtracted from r.
  auto minusDrift = [&](const Eigen::Vector3d& dp, const Eigen::Vector3d& dw, TaskVector& r) {
    for (Eigen::Index i = 0; i < m; ++i) {
      const int row = rows_[static_cast<size_t>(i)];
      r[i] -= row < 3 ? dp[row] : dw[row - 3];
    }
  };
  target(w.c.dx, w.rhs);
  lu.solve(w.rhs, w.step);
  out.dq = w.step;
  Eigen::Vector3d ddp, dw;
  drift2(w.J, out.dq, ddp, dw);
  target(w.c.ddx, w.rhs);
  minusDrift(ddp, dw, w.rhs);
  lu.solve(w.rhs, w.step);
  out.ddq = w.step;
  if (!third) return;
  out.dddq.setZero();
  kin_.toolJet(out, w.jet);  // with q''' = 0: the drift of the third derivative
  target(w.c.dddx, w.rhs);
  minusDrift(w.jet.dddp, w.jet.ddw, w.rhs);
  lu.solve(w.rhs, w.step);
  out.dddq = w.step;
}

void CartesianPath::drift2(const Jacobian& J, const VectorXd& dq, Eigen::Vector3d& ddp, Eigen::Vector3d& dw) const {
  // One pass base to tip with w = w_<i: sum_i q'_i z_i x V_i = sum_j (w_<=j) x v_j q'_j (the sums
  // swapped), so p'' = sum_i (w_<i + w_<=i) x v_i q'_i and w' = sum_i w_<i x z_i q'_i.
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
  ddp.setZero();
  dw.setZero();
  for (int i = 0; i < n_; ++i) {
    const Eigen::Vector3d v = J.col(i).head<3>() * dq[i], z = J.col(i).tail<3>() * dq[i];
    dw += w.cross(z);
    ddp += (2.0 * w + z).cross(v);
    w += z;
  }
}

void CartesianPath::predict(const PathDerivatives& d, double ds, VectorXd& q) {
  q = d.q + ds * (d.dq + (ds / 2.0) * (d.ddq + (ds / 3.0) * d.dddq));
}

void CartesianPath::interpolate(double s, VectorXd& q) const {
  const auto last = static_cast<long>(nodes_.size()) - 2;
  const auto k = static_cast<size_t>(std::clamp(static_cast<long>(std::floor(s / h_)), 0L, last));
  const PathDerivatives &a = nodes_[k], &b = nodes_[k + 1];
  const double t = (s - static_cast<double>(k) * h_) / h_, t2 = t * t, t3 = t2 * t;
  // Quintic Hermite basis on [0, 1]: values, h-scaled first and h^2-scaled second derivatives.
  const double v1 = t3 * (10.0 + t * (-15.0 + 6.0 * t));
  const double d0 = t + t3 * (-6.0 + t * (8.0 - 3.0 * t)), d1 = t3 * (-4.0 + t * (7.0 - 3.0 * t));
  const double c0 = 0.5 * t2 * (1.0 + t * (-3.0 + t * (3.0 - t))), c1 = 0.5 * t3 * (1.0 + t * (-2.0 + t));
  q = a.q + v1 * (b.q - a.q) + h_ * (d0 * a.dq + d1 * b.dq) + (h_ * h_) * (c0 * a.ddq + c1 * b.ddq);
}

void CartesianPath::evaluate(double s, PathDerivatives& out) const { evaluateAt(s, out, true); }

void CartesianPath::evaluateSecondOrder(double s, PathDerivatives& out) const { evaluateAt(s, out, false); }

void CartesianPath::evaluateAt(double s, PathDerivatives& out, bool third) const {
  thread_local Scratch w;
  w.size(n_);
  interpolate(s, out.q);
  curve_->evaluate(s, w.c);
  const double step = newton(w.c.x, out.q, 10, w);
  // Newton's last LU is of J_T at the q before its last step: reused when that step was at the
  // iteration's rounding floor (kReuseStep), else J_T is taken again at the final q.
  derivatives(s, out, w, third, step <= kReuseStep * (1.0 + out.q.lpNorm<Eigen::Infinity>()));
}

}  // namespace tebench
