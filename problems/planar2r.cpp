#include "problems/planar2r.h"

#include <cmath>

namespace tebench {

// Standard Lagrangian result (e.g. Spong, Hutchinson & Vidyasagar, "Robot Modeling and Control",
// sec. 7.4), with k = m2 l1 lc2:
//   M11 = I1 + I2 + m1 lc1^2 + m2 (l1^2 + lc2^2) + 2 k cos q2
//   M12 = I2 + m2 lc2^2 + k cos q2,   M22 = I2 + m2 lc2^2
//   h   = k sin q2 [ -(2 v1 v2 + v2^2),  v1^2 ]
//   g   = gravity [ (m1 lc1 + m2 l1) cos q1 + m2 lc2 cos(q1+q2),  m2 lc2 cos(q1+q2) ]
// tests/problems_test.cc checks these against an independent kinetic-energy construction.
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

}  // namespace tebench
