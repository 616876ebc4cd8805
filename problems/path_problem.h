// The path-coordinate reduction: the single place where the robot's dynamics enter.
//
// Along q(s):  tau = m(s) s'' + c(s) s'^2 + g(s),  with
//   m = M(q) q',   c = M(q) q'' + C(q, q') q',   g = g(q).
// Every method and the evaluator work with (m, c, g) and their s-derivatives, never with M, C, g.
#pragma once

#include <Eigen/Dense>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "problems/paths.h"
#include "problems/robot_model.h"

namespace tebench {

// Per-joint limits. tau_min < 0 < tau_max is not required, but tau_min < tau_max is.
struct Limits {
  VectorXd tau_min, tau_max;
  VectorXd velocity_max;  // |q'_i s'| <= velocity_max_i; empty when there is no velocity limit
};

// The reduction at one value of s: q(s), q'(s) and the coefficients m, c, g of
// tau = m s'' + c s'^2 + g with their s-derivatives (PathCoefficients).
struct PathPoint : PathCoefficients {
  double s = 0.0;
  VectorXd q, dq;  // q(s), q'(s)
  explicit PathPoint(int n = 0);
};

// Scratch space for PathProblem::evaluate; one per thread. The robot model's own scratch is made
// on the first evaluate (one allocation), so a workspace can be declared by size alone.
struct PathWorkspace {
  PathDerivatives path;
  std::unique_ptr<RobotWorkspace> robot;
  explicit PathWorkspace(int n = 0);
};

// Admissible accelerations s'' at a state (s, b = s'^2).
struct AccelBounds {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  int lo_joint = -1, hi_joint = -1;  // joint whose torque limit gives the bound (-1: none)
  // The torque limit (tau_min or tau_max of lo_joint / hi_joint) that gives each bound.
  double lo_limit = std::numeric_limits<double>::quiet_NaN();
  double hi_limit = std::numeric_limits<double>::quiet_NaN();
  bool feasible() const { return lo <= hi; }
};

// The torque-limit part of the maximum-velocity curve at one s: its value, the constraints that
// meet there and the slope of the curve (what a switching-point search needs).
struct MvcPoint {
  double b = std::numeric_limits<double>::infinity();  // lowest torque cap on b = s'^2
  double db = 0.0;  // d b / ds of that cap (the MVC's slope where the active pair does not change)
  // s'' at the vertex (both active bounds agree there); NaN at a zero-inertia joint's cap.
  double a = std::numeric_limits<double>::quiet_NaN();
  // The active pair: the upper bound on s'' of up_joint meets the lower bound of lo_joint.
  // lo_joint = -1: up_joint has zero inertia and caps b by itself (c b + g = up_limit).
  // Both -1: no torque limit bounds b here.
  int up_joint = -1, lo_joint = -1;
  double up_limit = 0.0, lo_limit = 0.0;  // the torque limits of those bounds
  bool finite() const { return b < std::numeric_limits<double>::infinity(); }
};

// A zero-inertia point (Pham 2014): m_i(s*) = 0 changes sign, so joint i bounds b instead of s''.
// On the limit tau_lim with c_i b* + g_i = tau_lim, b* = (tau_lim - g_i) / c_i is joint i's cap
// on b at s*. A profile that passes through (s*, b*) along joint i's limit satisfies
// m_i s'' + c_i b + g_i = tau_lim with b' = 2 s''; its first order in (s - s*) gives the singular
// acceleration a* = -(c_i' b* + g_i') / (m_i' + 2 c_i), the slope of b being 2 a* there.
struct ZeroInertiaPoint {
  double s = 0.0;
  int joint = -1;
  double limit = 0.0;  // tau_max_i when c_i(s*) > 0, tau_min_i when c_i(s*) < 0 (the one capping b)
  double b = std::numeric_limits<double>::quiet_NaN();  // b*; NaN when c_i(s*) = 0
  double a = std::numeric_limits<double>::quiet_NaN();  // a*; NaN when b* is or m_i' + 2 c_i = 0
};

class PathProblem {
 public:
  // Tolerance under which |m_i(s)| counts as zero: joint i then bounds s'^2 instead of s''.
  // Relative to the largest |m_j| at the same point.
  static constexpr double kZeroInertiaRelTol = 1e-12;

  // Throws std::invalid_argument when the pieces do not fit together (sizes, limits).
  PathProblem(std::string name, std::unique_ptr<RobotModel> robot, std::unique_ptr<Path> path,
              Limits limits, std::vector<double> default_eps2 = {});

  const std::string& name() const { return name_; }
  int dof() const { return n_; }
  double length() const { return path_->length(); }
  const RobotModel& robot() const { return *robot_; }
  const Path& path() const { return *path_; }
  const Limits& limits() const { return limits_; }
  const std::vector<double>& defaultEps2() const { return default_eps2_; }

  // m, c, g and their s-derivatives at s. Allocates nothing when ws and out are sized dof().
  void evaluate(double s, PathPoint& out, PathWorkspace& ws) const;
  PathPoint evaluate(double s) const;  // convenience, allocates
  // q, q', m, c, g at s, the same numbers as evaluate() (out.dm, dc, dg are NaN; ws.path holds
  // q, q', q'' afterwards): for torques at given (s'', s'^2), the evaluator's and the final
  // check's measurements, at about half the cost (no derivatives of the dynamics, no q''').
  void evaluateValues(double s, PathPoint& out, PathWorkspace& ws) const;
  // The torque at (s, s'' = a, s'^2 = b >= 0) into tau, and q, q', q'' in ws.path: the same as
  // torque() of evaluateValues' m, c, g up to rounding (RobotModel::pathTorque), for one (a, b)
  // at one s at less cost. scratch (sized dof()) is used by models without a one-pass route.
  void evaluateTorque(double s, double a, double b, VectorXd& tau, PathPoint& scratch, PathWorkspace& ws) const;

  // Torque at (s, s'' = a, s'^2 = b).
  static VectorXd torque(const PathPoint& p, double a, double b) { return p.m * a + p.c * b + p.g; }
  // The same into caller storage; allocates nothing when tau is sized dof().
  static void torque(const PathPoint& p, double a, double b, VectorXd& tau) { tau = p.m * a + p.c * b + p.g; }

  // Relative torque-limit violation of joint i at torque tau: 0 within [tau_min_i, tau_max_i],
  // else the excess over the violated limit divided by torqueLimitScale of that limit. The one
  // definition the evaluator and the methods use (docs/formulation.md).
  double torqueViolation(int joint, double tau) const;
  // The scale of a torque limit: max(|limit|, kTorqueScaleFloorRel * max(|tau_min_i|, |tau_max_i|)),
  // so that a limit at or near zero (a joint that can only push) still gives finite numbers.
  double torqueLimitScale(int joint, bool upper) const;
  // A limit below this fraction of the joint's largest limit magnitude is measured against that
  // fraction instead. Small enough that every limit of the catalogue is measured against itself.
  static constexpr double kTorqueScaleFloorRel = 1e-3;

  // Whether |m_i| at p counts as zero (kZeroInertiaRelTol).
  static bool isZeroInertia(const PathPoint& p, int i);

  // Bounds on s'' at (p.s, b). Infeasible (lo > hi) above the maximum-velocity curve.
  // A zero-inertia joint bounds no s'': it only makes the set empty when c_i b + g_i is outside
  // its limits (one-sided in b).
  AccelBounds accelBounds(const PathPoint& p, double b) const;
  // The same bounds joint by joint into lo, hi (sized dof(); no allocation): joint i alone
  // admits lo_i <= s'' <= hi_i. A zero-inertia joint gives (-inf, +inf) when c_i b + g_i is within
  // its limits and the empty (+inf, -inf) otherwise. Velocity limits are not included.
  void jointAccelBounds(const PathPoint& p, double b, VectorXd& lo, VectorXd& hi) const;
  // Largest b = s'^2 for which some s'' satisfies every limit at p (the maximum-velocity curve,
  // squared); +inf when no limit bounds it. Exact: the feasible set of (s'', b) at fixed s is a
  // polygon, and its top vertex is the crossing of one upper and one lower torque bound, a
  // zero-inertia joint's own bound on b, or a velocity limit.
  double mvcSquared(const PathPoint& p) const;
  double mvc(double s) const;  // s'_max(s), allocates
  // The torque-limit vertex of the feasible polygon at p: the lowest cap on b over the pairs
  // (upper bound of i, lower bound of j) and the zero-inertia joints' own caps, which pair gives
  // it, the curve's slope d b/ds from the s-derivatives of that pair, and s'' there. Velocity
  // limits are left out (velocityCapSquared). mvcSquared(p) = max(min(b, velocity cap), 0).
  MvcPoint mvcPoint(const PathPoint& p) const;
  // The velocity cap b_max = min_i (v_max_i / |q'_i|)^2 from the joint-velocity limits; +inf when
  // the problem has none or no joint moves at p.
  double velocityCapSquared(const PathPoint& p) const;

  // Where some m_i(s) changes sign, located to rel_tol s_f by bisection on a scan of `samples`
  // uniform intervals; sorted by s.
  std::vector<double> zeroInertiaPoints(int samples = 2000, double rel_tol = 1e-12) const;
  // The same points with their joint, limit, b* and singular acceleration a* (ZeroInertiaPoint),
  // sorted by s.
  std::vector<ZeroInertiaPoint> zeroInertiaSingularities(int samples = 2000, double rel_tol = 1e-12) const;

  // Checks that the arm can be held at rest everywhere on the path (b = 0 admits some s''),
  // scanning `samples` points; throws std::invalid_argument naming s, the joint and the torque.
  void checkHoldable(int samples = 1000) const;
  // Checks that a rest-to-rest motion can start and end: at b = 0 the admissible s'' must contain
  // a positive value at s = 0 (leave forward) and a negative one at s = s_f (arrive and stop).
  // With s''_max(0) = 0 the motion could only creep off exponentially slowly (infinite time).
  // A joint with zero inertia at an end does not bound s'' there (accelBounds); if its static
  // torque sits on a limit, the check is repeated just inside the path, where it does bound s''.
  // Throws std::invalid_argument naming the end, s, the interval and the joint that bounds it.
  void checkRestToRest() const;

 private:
  std::string name_;
  std::unique_ptr<RobotModel> robot_;
  std::unique_ptr<Path> path_;
  Limits limits_;
  std::vector<double> default_eps2_;
  int n_;
};

}  // namespace tebench
