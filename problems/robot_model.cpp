#include "problems/robot_model.h"

#include <limits>

namespace tebench {

PathCoefficients::PathCoefficients(int n)
    : m(VectorXd::Zero(n)), c(VectorXd::Zero(n)), g(VectorXd::Zero(n)), dm(VectorXd::Zero(n)),
      dc(VectorXd::Zero(n)), dg(VectorXd::Zero(n)) {}

namespace {
// Scratch of the matrix route.
struct MatrixRouteWorkspace final : RobotWorkspace {
  MatrixXd M, dM;
  VectorXd h, dh, hp, hm, tmp;
  explicit MatrixRouteWorkspace(int n)
      : M(MatrixXd::Zero(n, n)), dM(MatrixXd::Zero(n, n)), h(VectorXd::Zero(n)), dh(VectorXd::Zero(n)),
        hp(VectorXd::Zero(n)), hm(VectorXd::Zero(n)), tmp(VectorXd::Zero(n)) {}
};
}  // namespace

std::unique_ptr<RobotWorkspace> RobotModel::makeWorkspace() const {
  return std::make_unique<MatrixRouteWorkspace>(dof());
}

void RobotModel::pathTorque(const PathDerivatives& d, double a, double b, PathCoefficients& scratch, VectorXd& tau,
                            RobotWorkspace& ws) const {
  pathValues(d, scratch, ws);
  tau = scratch.m * a + scratch.c * b + scratch.g;
}

void RobotModel::pathValues(const PathDerivatives& d, PathCoefficients& out, RobotWorkspace& base) const {
  auto& ws = static_cast<MatrixRouteWorkspace&>(base);
  inertia(d.q, ws.M);
  velocityProduct(d.q, d.dq, ws.h);
  gravity(d.q, out.g);
  out.m.noalias() = ws.M * d.dq;
  out.c.noalias() = ws.M * d.ddq;
  out.c += ws.h;
  // Not computed here: NaN, so that a caller that needs them cannot read stale ones.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  out.dm.setConstant(nan);
  out.dc.setConstant(nan);
  out.dg.setConstant(nan);
}

void RobotModel::pathCoefficients(const PathDerivatives& d, PathCoefficients& out, RobotWorkspace& base) const {
  auto& ws = static_cast<MatrixRouteWorkspace&>(base);
  RobotModel::pathValues(d, out, base);  // M and h stay in ws for the derivatives
  // s-derivatives. With D = d/ds along the path and dM = (dM/dq) q':
  //   m' = dM q' + M q''
  //   c' = dM q'' + M q''' + (dh/dq) q' + 2 B(q', q'')
  //   g' = (dg/dq) q'
  // where h(q, v) is quadratic in v, so its velocity derivative along w is the polarisation
  //   2 B(v, w) = (h(q, v + w) - h(q, v - w)) / 2, exact (no finite difference).
  derivativesAlong(d.q, d.dq, d.dq, ws.dM, ws.dh, out.dg);
  out.dm.noalias() = ws.dM * d.dq;
  out.dm.noalias() += ws.M * d.ddq;
  out.dc.noalias() = ws.dM * d.ddq;
  out.dc.noalias() += ws.M * d.dddq;
  out.dc += ws.dh;
  ws.tmp = d.dq + d.ddq;
  velocityProduct(d.q, ws.tmp, ws.hp);
  ws.tmp = d.dq - d.ddq;
  velocityProduct(d.q, ws.tmp, ws.hm);
  out.dc += 0.5 * (ws.hp - ws.hm);
}

}  // namespace tebench
