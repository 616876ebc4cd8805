// Geometric paths q(s), s in [0, s_f], with derivatives up to the third.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

namespace tebench {

using Eigen::VectorXd;

// q(s) and its first three derivatives with respect to s.
struct PathDerivatives {
  VectorXd q, dq, ddq, dddq;
  explicit PathDerivatives(int n = 0)
      : q(VectorXd::Zero(n)), dq(VectorXd::Zero(n)), ddq(VectorXd::Zero(n)), dddq(VectorXd::Zero(n)) {}
};

class Path {
 public:
  virtual ~Path() = default;
  virtual int dof() const = 0;
  virtual std::string type() const = 0;
  virtual double length() const = 0;  // s_f
  // Writes q(s), q'(s), q''(s), q'''(s) into out (already sized dof()).
  virtual void evaluate(double s, PathDerivatives& out) const = 0;
  // Values of s where some derivative up to q''' jumps (spline knots); methods may place grid
  // nodes there. Empty for smooth paths.
  virtual std::vector<double> breakpoints() const { return {}; }
};

// q(s) = q0 + s (q1 - q0)/|q1 - q0|: s is arc length in joint space.
class JointLinePath final : public Path {
 public:
  JointLinePath(VectorXd start, VectorXd end);  // throws std::invalid_argument if start == end
  int dof() const override { return static_cast<int>(start_.size()); }
  std::string type() const override { return "joint_line"; }
  double length() const override { return length_; }
  void evaluate(double s, PathDerivatives& out) const override;

 private:
  VectorXd start_, direction_;
  double length_;
};

// Natural cubic spline through joint-space waypoints, parameterised by cumulative chord length
// (s at waypoint k is the sum of |w_j - w_{j-1}| for j <= k).
class JointSplinePath final : public Path {
 public:
  explicit JointSplinePath(const std::vector<VectorXd>& waypoints);  // >= 2 distinct waypoints
  int dof() const override { return static_cast<int>(waypoints_.front().size()); }
  std::string type() const override { return "joint_spline"; }
  double length() const override { return knots_.back(); }
  void evaluate(double s, PathDerivatives& out) const override;
  std::vector<double> breakpoints() const override;

 private:
  std::vector<VectorXd> waypoints_;
  std::vector<double> knots_;
  std::vector<VectorXd> second_;  // q'' at the knots
};

// A straight line of the planar two-link arm's tip from p0 to p1 in its workspace, s = tip arc
// length, with the closed-form inverse kinematics
//   q2 = elbow * acos((x^2 + y^2 - l1^2 - l2^2) / (2 l1 l2)),
//   q1 = atan2(y, x) - atan2(l2 sin q2, l1 + l2 cos q2),
// elbow = +1 puts q2 in (0, pi). Derivatives follow from differentiating the forward kinematics
// z = l1 e^{i q1} + l2 e^{i (q1 + q2)} (complex form) three times along the line.
class Planar2RLinePath final : public Path {
 public:
  // Throws std::invalid_argument when the segment leaves the workspace or comes within
  // min_sin_q2 of a kinematic singularity (|sin q2| = 0: arm stretched or folded).
  Planar2RLinePath(double l1, double l2, Eigen::Vector2d p0, Eigen::Vector2d p1, int elbow,
                   double min_sin_q2 = 1e-3);
  int dof() const override { return 2; }
  std::string type() const override { return "planar2r_line"; }
  double length() const override { return length_; }
  void evaluate(double s, PathDerivatives& out) const override;

 private:
  double l1_, l2_;
  Eigen::Vector2d p0_, u_;
  double length_;
  int elbow_;
};

}  // namespace tebench
