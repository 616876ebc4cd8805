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
  bool feasible() const { return lo <= hi; }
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
  // Rest-to-rest: s'(0) = s'(s_f) = 0. (Kept as named values so that a method can say so.)
  double startSpeed() const { return 0.0; }
  double endSpeed() const { return 0.0; }

  // m, c, g and their s-derivatives at s. Allocates nothing when ws and out are sized dof().
  void evaluate(double s, PathPoint& out, PathWorkspace& ws) const;
  PathPoint evaluate(double s) const;  // convenience, allocates

  // Torque at (s, s'' = a, s'^2 = b).
  static VectorXd torque(const PathPoint& p, double a, double b) { return p.m * a + p.c * b + p.g; }

  // Bounds on s'' at (p.s, b). Infeasible (lo > hi) above the maximum-velocity curve.
  AccelBounds accelBounds(const PathPoint& p, double b) const;
  // Largest b = s'^2 for which some s'' satisfies every limit at p (the maximum-velocity curve,
  // squared); +inf when no limit bounds it. Exact: the feasible set of (s'', b) at fixed s is a
  // polygon, and its top vertex is the crossing of one upper and one lower torque bound, a
  // zero-inertia joint's own bound on b, or a velocity limit.
  double mvcSquared(const PathPoint& p) const;
  double mvc(double s) const;  // s'_max(s), allocates

  // Where some m_i(s) changes sign, located to ~1e-12 s_f by bisection on a scan of `samples`.
  std::vector<double> zeroInertiaPoints(int samples = 2000) const;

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
