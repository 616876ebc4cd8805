// Rigid-body dynamics of an n-joint arm:  M(q) q'' + h(q, v) + g(q) = tau,
// with h(q, v) = C(q, v) v the Coriolis/centrifugal vector, quadratic in the velocity v.
//
// Two entry points. The matrix route (inertia, velocityProduct, gravity, derivativesAlong) is what
// closed-form models such as planar2r write. The path route, pathCoefficients, is what every
// method and the evaluator use (through PathProblem): the coefficients of
//   tau = m(s) s'' + c(s) s'^2 + g(s)
// along q(s) and their s-derivatives. Its default goes through the matrix route; a recursive
// (Newton-Euler) model overrides it and never forms M:
//   m = ID(q, 0, q') - g,   c = ID(q, q', q'') - g,   g = ID(q, 0, 0).
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <string>

#include "problems/paths.h"

namespace tebench {

using Eigen::MatrixXd;
using Eigen::VectorXd;

class Kinematics;

// The coefficients of tau = m s'' + c s'^2 + g at one s, and their derivatives d/ds.
struct PathCoefficients {
  VectorXd m, c, g;     // coefficients of s'', s'^2 and 1 in tau
  VectorXd dm, dc, dg;  // their derivatives with respect to s
  explicit PathCoefficients(int n = 0);
};

// Scratch space a model needs to evaluate pathCoefficients without allocating; one per thread.
// Models derive their own from it (Pinocchio's Model/Data split).
class RobotWorkspace {
 public:
  virtual ~RobotWorkspace() = default;
};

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
  // The default pathCoefficients needs them for m'(s), c'(s), g'(s).
  virtual void derivativesAlong(const VectorXd& q, const VectorXd& v, const VectorXd& dq,
                                MatrixXd& dM, VectorXd& dh, VectorXd& dg) const = 0;

  // Scratch for pathCoefficients, sized for this model (allocates; call once per thread).
  virtual std::unique_ptr<RobotWorkspace> makeWorkspace() const;
  // m, c, g and their s-derivatives along the path point d = (q, q', q'', q''') into out (sized
  // dof()). ws must come from makeWorkspace() of this model. Allocates nothing.
  virtual void pathCoefficients(const PathDerivatives& d, PathCoefficients& out, RobotWorkspace& ws) const;
  // m, c, g alone, the same numbers as pathCoefficients writes (out.dm, dc, dg set to NaN), from
  // q, q', q'' of d (q''' is not read): all that a torque at given (s'', s'^2) needs, at a fraction
  // of the cost (no derivative terms). The default takes the first half of the matrix route; a
  // model with a workspace of its own (makeWorkspace) overrides both.
  virtual void pathValues(const PathDerivatives& d, PathCoefficients& out, RobotWorkspace& ws) const;
  // The torque m s'' + c s'^2 + g at the path point d (q, q', q'' read) for one s'' = a and
  // s'^2 = b >= 0, into tau (sized dof()): the inverse dynamics at (q, q' s', q' s'' + q'' s'^2).
  // Equal to PathProblem::torque of pathValues' m, c, g up to rounding. The default is exactly
  // that (pathValues into scratch, then m a + c b + g); a model with a one-pass inverse dynamics
  // overrides it (SerialChain: one RNEA pass instead of the three of m, c and g).
  virtual void pathTorque(const PathDerivatives& d, double a, double b, PathCoefficients& scratch, VectorXd& tau,
                          RobotWorkspace& ws) const;

  // The unit of joint i's coordinate: "rad" for a revolute joint (the default), "m" for a
  // prismatic one. Joint-space paths derive the unit of s from it.
  virtual std::string jointUnit(int /*i*/) const { return "rad"; }

  // The tool frame's kinematics, or nullptr for a robot that has none (a point mass). Cartesian
  // paths are built on it.
  virtual const Kinematics* kinematics() const { return nullptr; }
};

}  // namespace tebench
