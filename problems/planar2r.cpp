#include "problems/planar2r.h"

#include <cmath>
#include <limits>

namespace tebench {

// Standard Lagrangian result (e.g. Spong, Hutchinson & Vidyasagar, "Robot Modeling and Control",
// sec. 7.4), with k = m2 l1 lc2:
//   M11 = I1 + I2 + m1 lc1^2 + m2 (l1^2 + lc2^2) + 2 k cos q2
//   M12 = I2 + m2 lc2^2 + k cos q2,   M22 = I2 + m2 lc2^2
//   h   = k sin q2 [ -(2 v1 v2 + v2^2),  v1^2 ]
//   g   = gravity [ (m1 lc1 + m2 l1) cos q1 + m2 lc2 cos(q1+q2),  m2 lc2 cos(q1+q2) ]
// tests/problems_test.cpp checks these against an independent kinetic-energy construction.
void Planar2R::inertia(const VectorXd& q, MatrixXd& M) const {
  const double k = p_.m2 * p_.l1 * p_.lc2;
  const double c2 = std::cos(q[1]);
  const double m22 = p_.I2 + p_.m2 * p_.lc2 * p_.lc2;
  M(0, 0) = p_.I1 + m22 + p_.m1 * p_.lc1 * p_.lc1 + p_.m2 * p_.l1 * p_.l1 + 2.0 * k * c2;
  M(0, 1) = M(1, 0) = m22 + k * c2;
  M(1, 1) = m22;
}

void Planar2R::velocityProduct(const VectorXd& q, const VectorXd& v, VectorXd& h) const {
  const double ks = p_.m2 * p_.l1 * p_.lc2 * std::sin(q[1]);
  h[0] = -ks * (2.0 * v[0] * v[1] + v[1] * v[1]);
  h[1] = ks * v[0] * v[0];
}

void Planar2R::gravity(const VectorXd& q, VectorXd& g) const {
  const double c1 = std::cos(q[0]);
  const double c12 = std::cos(q[0] + q[1]);
  g[0] = p_.gravity * ((p_.m1 * p_.lc1 + p_.m2 * p_.l1) * c1 + p_.m2 * p_.lc2 * c12);
  g[1] = p_.gravity * p_.m2 * p_.lc2 * c12;
}

void Planar2R::derivativesAlong(const VectorXd& q, const VectorXd& v, const VectorXd& dq,
                                MatrixXd& dM, VectorXd& dh, VectorXd& dg) const {
  const double k = p_.m2 * p_.l1 * p_.lc2;
  const double s2 = std::sin(q[1]);
  const double c2 = std::cos(q[1]);
  dM(0, 0) = -2.0 * k * s2 * dq[1];
  dM(0, 1) = dM(1, 0) = -k * s2 * dq[1];
  dM(1, 1) = 0.0;
  const double kc = k * c2 * dq[1];
  dh[0] = -kc * (2.0 * v[0] * v[1] + v[1] * v[1]);
  dh[1] = kc * v[0] * v[0];
  const double s1 = std::sin(q[0]);
  const double s12 = std::sin(q[0] + q[1]);
  const double d12 = dq[0] + dq[1];
  dg[0] = -p_.gravity * ((p_.m1 * p_.lc1 + p_.m2 * p_.l1) * s1 * dq[0] + p_.m2 * p_.lc2 * s12 * d12);
  dg[1] = -p_.gravity * p_.m2 * p_.lc2 * s12 * d12;
}

// Along the path (q, d = q', dd = q'', ddd = q'''), with c2, s2 = cos q2, sin q2, k = m2 l1 lc2,
// M = [a + 2k c2, m22 + k c2; m22 + k c2, m22] and h(v) = k s2 H(v), H(v) = [-(2 v1 v2 + v2^2), v1^2]:
//   m  = M d,               c  = M dd + k s2 H(d)
//   m' = M' d + M dd,       c' = M' dd + M ddd + k c2 d2 H(d) + k s2 DH(d)[dd]
// with M' = -k s2 d2 [2, 1; 1, 0] and DH(d)[dd] = [-2 (dd1 d2 + d1 dd2 + d2 dd2), 2 d1 dd1], the
// derivative of H at d along dd. g and g' as in gravity() and derivativesAlong(); zero without
// gravity. tests/problems_test.cpp checks both against the generic matrix route.
namespace {
struct Planar2RTerms {
  double a, m22, k;  // constant part of M11, M22, m2 l1 lc2
  explicit Planar2RTerms(const Planar2RParams& p)
      : a(p.I1 + p.I2 + p.m1 * p.lc1 * p.lc1 + p.m2 * (p.l1 * p.l1 + p.lc2 * p.lc2)),
        m22(p.I2 + p.m2 * p.lc2 * p.lc2),
        k(p.m2 * p.l1 * p.lc2) {}
};

// cos and sin of q2, and of q1 (path's only): the path's (PathDerivatives::has_trig: from its
// inverse kinematics, the same to rounding) or taken of q (c1, s1 unset: gravity() takes its own).
struct Planar2RTrig {
  double c1 = 0.0, s1 = 0.0, c2, s2;
  explicit Planar2RTrig(const PathDerivatives& d) {
    if (d.has_trig) {
      c1 = d.cos_q[0], s1 = d.sin_q[0], c2 = d.cos_q[1], s2 = d.sin_q[1];
    } else {
      c2 = std::cos(d.q[1]), s2 = std::sin(d.q[1]);
    }
  }
};

// g as gravity() gives it, from the path's cos and sin (cos(q1 + q2) by the addition formula).
void trigGravity(const Planar2RParams& p, const Planar2RTrig& t, VectorXd& g) {
  const double c12 = t.c1 * t.c2 - t.s1 * t.s2;
  g[0] = p.gravity * ((p.m1 * p.lc1 + p.m2 * p.l1) * t.c1 + p.m2 * p.lc2 * c12);
  g[1] = p.gravity * p.m2 * p.lc2 * c12;
}

// M and k sin q2, k cos q2 at one q2, and m, c from them: shared by pathValues and
// pathCoefficients so that both give the same numbers bit for bit.
struct Planar2RAt {
  double M11, M12, M22, ks, kc;
  Planar2RAt(const Planar2RTerms& t, double c2, double s2) {
    M11 = t.a + 2.0 * t.k * c2, M12 = t.m22 + t.k * c2, M22 = t.m22;
    ks = t.k * s2, kc = t.k * c2;
  }
  void values(const PathDerivatives& d, PathCoefficients& out) const {
    const double d1 = d.dq[0], d2 = d.dq[1], dd1 = d.ddq[0], dd2 = d.ddq[1];
    out.m[0] = M11 * d1 + M12 * d2;
    out.m[1] = M12 * d1 + M22 * d2;
    out.c[0] = M11 * dd1 + M12 * dd2 - ks * (2.0 * d1 * d2 + d2 * d2);
    out.c[1] = M12 * dd1 + M22 * dd2 + ks * d1 * d1;
  }
};
}  // namespace

void Planar2R::pathValues(const PathDerivatives& d, PathCoefficients& out, RobotWorkspace& /*ws*/) const {
  const Planar2RTrig trig(d);
  Planar2RAt(Planar2RTerms(p_), trig.c2, trig.s2).values(d, out);
  if (p_.gravity != 0.0) {
    if (d.has_trig) {
      trigGravity(p_, trig, out.g);
    } else {
      gravity(d.q, out.g);
    }
  } else {
    out.g.setZero();
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  out.dm.setConstant(nan);
  out.dc.setConstant(nan);
  out.dg.setConstant(nan);
}

void Planar2R::pathCoefficients(const PathDerivatives& d, PathCoefficients& out, RobotWorkspace& /*ws*/) const {
  const Planar2RTrig trig(d);
  const Planar2RAt at(Planar2RTerms(p_), trig.c2, trig.s2);
  at.values(d, out);
  const double d1 = d.dq[0], d2 = d.dq[1], dd1 = d.ddq[0], dd2 = d.ddq[1], ddd1 = d.dddq[0], ddd2 = d.dddq[1];
  const double H1 = -(2.0 * d1 * d2 + d2 * d2), H2 = d1 * d1;
  const double DH1 = -2.0 * (dd1 * d2 + d1 * dd2 + d2 * dd2), DH2 = 2.0 * d1 * dd1;
  const double w = -at.ks * d2;  // M' = w [2, 1; 1, 0]
  out.dm[0] = w * (2.0 * d1 + d2) + at.M11 * dd1 + at.M12 * dd2;
  out.dm[1] = w * d1 + at.M12 * dd1 + at.M22 * dd2;
  out.dc[0] = w * (2.0 * dd1 + dd2) + at.M11 * ddd1 + at.M12 * ddd2 + at.kc * d2 * H1 + at.ks * DH1;
  out.dc[1] = w * dd1 + at.M12 * ddd1 + at.M22 * ddd2 + at.kc * d2 * H2 + at.ks * DH2;
  if (p_.gravity != 0.0) {
    if (d.has_trig) {
      trigGravity(p_, trig, out.g);
    } else {
      gravity(d.q, out.g);
    }
    const double s1 = d.has_trig ? trig.s1 : std::sin(d.q[0]);
    const double s12 = d.has_trig ? trig.s1 * trig.c2 + trig.c1 * trig.s2 : std::sin(d.q[0] + d.q[1]);
    const double gs1 = p_.gravity * (p_.m1 * p_.lc1 + p_.m2 * p_.l1) * s1;
    const double gs12 = p_.gravity * p_.m2 * p_.lc2 * s12 * (d1 + d2);
    out.dg[0] = -(gs1 * d1 + gs12);
    out.dg[1] = -gs12;
  } else {
    out.g.setZero();
    out.dg.setZero();
  }
}

}  // namespace tebench

namespace tebench {

// Tip p = l1 e(th1) + l2 e(th2), th1 = q1, th2 = q1 + q2, e(t) = (cos t, sin t, 0).
void Planar2R::toolPose(const VectorXd& q, Eigen::Vector3d& p, Eigen::Matrix3d& R) const {
  const double t2 = q[0] + q[1];
  p << p_.l1 * std::cos(q[0]) + p_.l2 * std::cos(t2), p_.l1 * std::sin(q[0]) + p_.l2 * std::sin(t2), 0.0;
  R = Eigen::AngleAxisd(t2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

void Planar2R::jacobian(const VectorXd& q, Jacobian& J) const {
  const double s1 = std::sin(q[0]), c1 = std::cos(q[0]);
  const double s12 = std::sin(q[0] + q[1]), c12 = std::cos(q[0] + q[1]);
  J.setZero(6, 2);
  J(0, 0) = -p_.l1 * s1 - p_.l2 * s12;
  J(0, 1) = -p_.l2 * s12;
  J(1, 0) = p_.l1 * c1 + p_.l2 * c12;
  J(1, 1) = p_.l2 * c12;
  J(5, 0) = J(5, 1) = 1.0;
}

// With L_k e(th_k) written as a rotating vector r_k = L_k (cos th_k, sin th_k) and
// r_k^perp = L_k (-sin th_k, cos th_k), differentiating in s gives
//   r'   = th' r^perp
//   r''  = th'' r^perp - th'^2 r
//   r''' = (th''' - th'^3) r^perp - 3 th' th'' r.
void Planar2R::toolJet(const PathDerivatives& d, ToolJet& out) const {
  const double th[2] = {d.q[0], d.q[0] + d.q[1]};
  const double t1[2] = {d.dq[0], d.dq[0] + d.dq[1]};
  const double t2[2] = {d.ddq[0], d.ddq[0] + d.ddq[1]};
  const double t3[2] = {d.dddq[0], d.dddq[0] + d.dddq[1]};
  const double L[2] = {p_.l1, p_.l2};
  out.p.setZero();
  out.dp.setZero();
  out.ddp.setZero();
  out.dddp.setZero();
  for (int k = 0; k < 2; ++k) {
    const Eigen::Vector3d r(L[k] * std::cos(th[k]), L[k] * std::sin(th[k]), 0.0);
    const Eigen::Vector3d rp(-r.y(), r.x(), 0.0);
    out.p += r;
    out.dp += t1[k] * rp;
    out.ddp += t2[k] * rp - t1[k] * t1[k] * r;
    out.dddp += (t3[k] - t1[k] * t1[k] * t1[k]) * rp - 3.0 * t1[k] * t2[k] * r;
  }
  out.R = Eigen::AngleAxisd(th[1], Eigen::Vector3d::UnitZ()).toRotationMatrix();
  out.w << 0.0, 0.0, t1[1];
  out.dw << 0.0, 0.0, t2[1];
  out.ddw << 0.0, 0.0, t3[1];
}

}  // namespace tebench
