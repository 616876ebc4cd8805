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
  // cos q_i and sin q_i, when the path has them from its own construction (has_trig; a closed-form
  // inverse kinematics finds them before the angles): a robot model may read them instead of
  // taking cos and sin of q again (the same to rounding). A path that does not write them leaves
  // has_trig false; one that does sizes them and sets it on every evaluation. Code that changes q
  // of an evaluated point by hand clears has_trig.
  VectorXd cos_q, sin_q;
  bool has_trig = false;
  explicit PathDerivatives(int n = 0)
      : q(VectorXd::Zero(n)), dq(VectorXd::Zero(n)), ddq(VectorXd::Zero(n)), dddq(VectorXd::Zero(n)),
        cos_q(VectorXd::Zero(n)), sin_q(VectorXd::Zero(n)) {}
};

class Path {
 public:
  virtual ~Path() = default;
  virtual int dof() const = 0;
  virtual std::string type() const = 0;
  virtual double length() const = 0;  // s_f
  // The unit of s: "m" for a tool arc length, "rad" for a joint-space chord length of revolute
  // joints (a chord through revolute and prismatic joints mixes both and says so).
  virtual std::string parameterUnit() const = 0;
  // One line saying what s is, e.g. "s = arc length of the tool point".
  virtual std::string parameterMeaning() const = 0;
  // Writes q(s), q'(s), q''(s), q'''(s) into out (already sized dof()).
  virtual void evaluate(double s, PathDerivatives& out) const = 0;
  // q(s), q'(s), q''(s) only (out.dddq unspecified): what the values m, c, g of the dynamics need
  // (PathProblem::evaluateValues). The same numbers as evaluate(); paths whose third derivative
  // costs extra (Cartesian paths: one more tool jet and solve) override it to skip that.
  virtual void evaluateSecondOrder(double s, PathDerivatives& out) const { evaluate(s, out); }
  // Values of s where some derivative up to q''' jumps (spline knots); methods may place grid
  // nodes there. Empty for smooth paths.
  virtual std::vector<double> breakpoints() const { return {}; }
};

// The unit of a joint-space chord length for joints with the given units ("rad" or "m" each):
// "rad" or "m" when they agree, otherwise "rad+m (mixed)".
std::string jointSpaceUnit(const std::vector<std::string>& joint_units);

// q(s) = q0 + s (q1 - q0)/|q1 - q0|: s is arc length in joint space, in `unit`
// (jointSpaceUnit of the robot's joints).
class JointLinePath final : public Path {
 public:
  // Throws std::invalid_argument if start == end.
  JointLinePath(VectorXd start, VectorXd end, std::string unit = "rad");
  int dof() const override { return static_cast<int>(start_.size()); }
  std::string type() const override { return "joint_line"; }
  double length() const override { return length_; }
  std::string parameterUnit() const override { return unit_; }
  std::string parameterMeaning() const override { return "s = joint-space arc length |q(s) - q(0)|"; }
  void evaluate(double s, PathDerivatives& out) const override;

 private:
  VectorXd start_, direction_;
  double length_;
  std::string unit_;
};

// End conditions of a joint spline: an empty vector is a natural end (q'' = 0), a vector of dof()
// numbers clamps q' (= dq/ds, s being the chord length) at that end.
struct SplineEnds {
  VectorXd start_tangent, end_tangent;
};

// C2 cubic spline through joint-space waypoints, parameterised by cumulative chord length
// (s at waypoint k is the sum of |w_j - w_{j-1}| for j <= k), natural or clamped at each end.
class JointSplinePath final : public Path {
 public:
  // >= 2 waypoints, consecutive ones distinct; throws std::invalid_argument otherwise.
  explicit JointSplinePath(const std::vector<VectorXd>& waypoints, const SplineEnds& ends = {},
                           std::string unit = "rad");
  int dof() const override { return static_cast<int>(waypoints_.front().size()); }
  std::string type() const override { return "joint_spline"; }
  double length() const override { return knots_.back(); }
  std::string parameterUnit() const override { return unit_; }
  std::string parameterMeaning() const override {
    return "s = cumulative joint-space chord length of the waypoints";
  }
  void evaluate(double s, PathDerivatives& out) const override;
  std::vector<double> breakpoints() const override;  // the interior waypoints (q''' jumps there)

 private:
  std::vector<VectorXd> waypoints_;
  std::vector<double> knots_;
  std::vector<VectorXd> second_;  // q'' at the knots
  std::string unit_;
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
  std::string parameterUnit() const override { return "m"; }
  std::string parameterMeaning() const override { return "s = arc length of the arm's tip"; }
  void evaluate(double s, PathDerivatives& out) const override;
  void evaluateSecondOrder(double s, PathDerivatives& out) const override;  // no q'''

 private:
  void evaluateAt(double s, PathDerivatives& out, bool third) const;
  // q1 from the tip (x, y) and w = l1 + l2 e^{i q2}, the value of the two-atan2 formula above.
  double q1Of(double x, double y, double wx, double wy) const;
  double l1_, l2_;
  Eigen::Vector2d p0_, u_;
  double length_;
  int elbow_;
};

}  // namespace tebench
