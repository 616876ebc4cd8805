// Rigid-body dynamics of an n-joint arm:  M(q) q'' + h(q, v) + g(q) = tau,
// with h(q, v) = C(q, v) v the Coriolis/centrifugal vector, quadratic in the velocity v.
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <string>

namespace tebench {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// An immutable robot model. Every output is written into caller-owned storage that already has
// the right size (dof x dof or dof), so evaluating it allocates nothing.
class RobotModel {
 public:
  virtual ~RobotModel() = default;

  virtual int dof() const = 0;
  virtual std::string type() const = 0;

  // M(q), symmetric positive definite.
  virtual void inertia(const VectorXd& q, MatrixXd& M) const = 0;
  // h(q, v) = C(q, v) v.
  virtual void velocityProduct(const VectorXd& q, const VectorXd& v, VectorXd& h) const = 0;
  // g(q).
  virtual void gravity(const VectorXd& q, VectorXd& g) const = 0;
  // Directional derivatives with respect to q along dq (v held fixed):
  //   dM = sum_k dM/dq_k dq_k,   dh = (dh/dq)(q, v) dq,   dg = (dg/dq) dq.
  // The reduction along a path needs them for m'(s), c'(s), g'(s).
  virtual void derivativesAlong(const VectorXd& q, const VectorXd& v, const VectorXd& dq,
                                MatrixXd& dM, VectorXd& dh, VectorXd& dg) const = 0;
};

}  // namespace tebench
