// Cartesian tool paths: a curve of the tool point, turned into a joint path q(s) by inverse
// kinematics for any robot with Kinematics (problems/kinematics.h). s is the tool point's arc
// length [m].
//
// The task is as many rows of the geometric Jacobian as the robot has joints:
//   planar robots:  (x, y) for 2 joints, (x, y, angle about z) held fixed for 3 joints;
//   spatial robots: (x, y, z) for 3 joints, position and orientation held fixed for 6 joints.
// The fixed orientation is the tool's orientation at the seed configuration. With J_T the task
// rows of J and T(s) the task trajectory (x(s) and, if fixed, a constant orientation):
//   J_T q'   = T'
//   J_T q''  = T''  - drift2,  drift2 = the task rows of the tool's second s-derivative with q'' = 0
//   J_T q''' = T''' - drift3,  drift3 = the same for the third derivative with q''' = 0
// (the derivatives of the angular rate w are taken for the orientation rows; T' = T'' = T''' = 0
// there), three solves with one LU of J_T. drift2 = J' q' comes from J alone, the joints being a
// serial chain base to tip (problems/kinematics.h): with J_i = (v_i, z_i) (z_i = 0 for a prismatic
// joint), w_<i = sum_{j<i} z_j q'_j the rate of the body joint i sits on and V_i = sum_{j>=i} v_j q'_j
// the tool point's velocity relative to that body, v_i' = w_<i x v_i + z_i x V_i and
// z_i' = w_<i x z_i, so (swapping the double sum, w_<=i = w_<i + z_i q'_i)
//   drift2 = sum_i q'_i (w_<i x v_i + z_i x V_i,  w_<i x z_i)
//          = sum_i ((w_<i + w_<=i) x v_i q'_i,  w_<i x z_i q'_i)       (one pass, 2n cross products);
// drift3 needs q'' and comes from a Kinematics::toolJet with q''' = 0.
//
// q(s) itself: damped Newton (Levenberg-Marquardt) from the seed onto T(0), then continuation along
// s over nodes spaced at most kNodeSpacing (1 mm) apart: a third-order Taylor predictor from the
// previous node and undamped Newton; a step whose Newton correction is large is halved, so q(s)
// stays on the branch the seed chose. evaluate(s) starts from the quintic Hermite interpolant of q,
// q', q'' at the two nodes around s (error <= h^6 max|q^(6)| / 46080: on the PUMA 560 tool paths
// the first Newton step is then at most 2.2e-15 and 97 % of them are below 1e-15, where the
// third-order Taylor predictor from the nearest node left steps up to 5e-12) and polishes with
// Newton until the step is below 1e-14 (1 + |q|): deterministic, a function of s alone, accurate to
// rounding (after a step d the error is O(|J_T^-1| |d2T/dq2| d^2), ~1e-29 here). Each Newton step
// costs one Kinematics::poseAndJacobian and one LU. The derivatives reuse the Jacobian and the LU
// of the last step when that step was below 1e-15 (1 + |q|), i.e. J at a q a few ulps from the
// returned one: q', q'' change by ~|J_T^-1| |dJ/dq| |d| |q'|, the size of the solves' own
// rounding; otherwise J is taken again at the returned q. (With the Hermite start, one Newton step
// and the reused Jacobian are the rule.) At every node the smallest singular value of J_T must
// stay at or above min_singular_value, and q within the joint limits when given; otherwise the
// constructor throws naming the s where it fails.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "problems/kinematics.h"
#include "problems/paths.h"

namespace tebench {

// The tool point x(s) and its first three derivatives.
struct CurvePoint {
  Eigen::Vector3d x, dx, ddx, dddx;
};

// A curve of the tool point parameterised by arc length s in [0, length()] [m].
class ToolCurve {
 public:
  virtual ~ToolCurve() = default;
  virtual std::string type() const = 0;  // the problem file's path.type
  virtual std::string describe() const = 0;
  virtual double length() const = 0;
  virtual void evaluate(double s, CurvePoint& out) const = 0;
};

// x(s) = start + s (end - start)/|end - start|.
class ToolLine final : public ToolCurve {
 public:
  ToolLine(const Eigen::Vector3d& start, const Eigen::Vector3d& end);  // throws if they coincide
  std::string type() const override { return "tool_line"; }
  std::string describe() const override { return "a straight line"; }
  double length() const override { return length_; }
  void evaluate(double s, CurvePoint& out) const override;

 private:
  Eigen::Vector3d start_, u_;
  double length_;
};

// A circular arc about `centre` in the plane normal to `normal`, from `start` through `angle`
// radians (positive: right-handed about the normal): with r = |start - centre|,
// e1 = (start - centre)/r, e2 = sign(angle) normal x e1 and phi = s/r,
//   x(s) = centre + r (cos phi e1 + sin phi e2),   s in [0, r |angle|].
class ToolArc final : public ToolCurve {
 public:
  // Throws std::invalid_argument when r = 0, start is off the plane, |angle| is 0 or above 2 pi.
  ToolArc(const Eigen::Vector3d& centre, const Eigen::Vector3d& start, const Eigen::Vector3d& normal, double angle);
  std::string type() const override { return "tool_arc"; }
  std::string describe() const override { return "a circular arc"; }
  double length() const override { return r_ * angle_; }
  void evaluate(double s, CurvePoint& out) const override;

 private:
  Eigen::Vector3d centre_, e1_, e2_;
  double r_, angle_;  // angle_ = |angle|
};

struct CartesianPathOptions {
  // Smallest singular value of the task Jacobian J_T allowed along the path (units of J_T:
  // metres per radian for position rows of revolute joints, 1 for orientation rows).
  double min_singular_value = 1e-3;
  // Joint limits checked at the nodes; empty for none, else dof() entries each.
  VectorXd joint_min, joint_max;
};

class CartesianPath final : public Path {
 public:
  // `kinematics` must outlive the path (the robot that owns it does, inside a PathProblem).
  // Throws std::invalid_argument when the task does not fit the robot, inverse kinematics fails
  // from the seed, or the path comes within the singularity margin or leaves the joint limits
  // (the message names s).
  CartesianPath(const Kinematics& kinematics, std::unique_ptr<ToolCurve> curve, const VectorXd& seed,
                CartesianPathOptions options = {});
  int dof() const override { return n_; }
  std::string type() const override { return curve_->type(); }
  double length() const override { return curve_->length(); }
  std::string parameterUnit() const override { return "m"; }
  std::string parameterMeaning() const override;
  void evaluate(double s, PathDerivatives& out) const override;
  // The same q, q', q'' without q''' (one tool jet and two solves instead of two and three).
  void evaluateSecondOrder(double s, PathDerivatives& out) const override;

  // Largest distance between continuation nodes [m]; at least 16 nodes are used.
  static constexpr double kNodeSpacing = 1e-3;

  bool fixedOrientation() const { return fixed_orientation_; }
  // The smallest singular value of J_T over the nodes and the s where it occurs.
  double smallestSingularValue() const { return sigma_min_; }
  double smallestSingularValueAt() const { return sigma_min_s_; }

  // The rotation vector (angle times unit axis) of a rotation matrix M: AngleAxis's to rounding,
  // in closed form for angles below 1e-4 rad.
  static Eigen::Vector3d rotationVector(const Eigen::Matrix3d& M);

  // Up to 6 task rows, stored without allocating.
  using TaskVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;
  using TaskMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;

  // LU with partial pivoting of a square TaskMatrix: Eigen's PartialPivLU (3.4: unblocked_lu below
  // 16 x 16, the row transpositions applied to b, then the unit-lower and the upper triangular
  // solves column by column, each skipping a zero entry) written out for these sizes. The same
  // pivots and the same operations in the same order, so the same factors and solutions bit for
  // bit (tests/problems_test.cpp checks against Eigen), at a fraction of the cost: Eigen's dynamic
  // route spent ~1300 instructions per factorisation and ~340 per solve here (a quarter of a
  // tool-path evaluation).
  class TaskLU {
   public:
    void compute(const TaskMatrix& A);
    // The same for A = the rows `rows` of J (square: as many rows as J has columns).
    void compute(const Jacobian& J, const std::vector<int>& rows);
    // x = A^-1 b (x may be b).
    void solve(const TaskVector& b, TaskVector& x) const;

   private:
    void factor();  // a_ holds A
    int n_ = 0;
    double a_[6][6] = {};  // a_[column][row]: L below the diagonal (unit diagonal), U on and above
    int t_[6] = {};        // row k was swapped with row t_[k] at step k
  };

 private:
  struct Scratch;
  // Newton stops after a step below kNewtonStep (1 + |q|) (max norms). evaluate reuses the LU of
  // the last step for the derivatives when that step was below kReuseStep (1 + |q|): a few ulps of
  // q, the size of the steps Newton keeps taking at its rounding floor.
  static constexpr double kNewtonStep = 1e-14, kReuseStep = 1e-15;
  // Task residual T(s) - T(q) into e; poseResidual from the tool pose already in w.p, w.R.
  void residual(const Eigen::Vector3d& x, const VectorXd& q, Scratch& w, TaskVector& e) const;
  void poseResidual(const Eigen::Vector3d& x, Scratch& w, TaskVector& e) const;
  // J_T at q; taskRows picks the task rows of the Jacobian already in w.J.
  void taskJacobian(const VectorXd& q, Scratch& w, TaskMatrix& JT) const;
  void taskRows(Scratch& w, TaskMatrix& JT) const;
  // Undamped Newton from q (one pose-and-Jacobian pass and one LU per step); returns the size (max
  // norm) of the last step and leaves the last step's LU of J_T in w.
  double newton(const Eigen::Vector3d& x, VectorXd& q, int max_iterations, Scratch& w) const;
  // q', q'', q''' (q''' only with `third`) at out.q (already on the path at s), with the LU of J_T
  // at out.q, or with newton's last LU in w when `reuse_lu`.
  void derivatives(double s, PathDerivatives& out, Scratch& w, bool third = true, bool reuse_lu = false) const;
  // evaluate (third) or evaluateSecondOrder.
  void evaluateAt(double s, PathDerivatives& out, bool third) const;
  // q at s from the derivatives d at s0 (third-order Taylor).
  static void predict(const PathDerivatives& d, double ds, VectorXd& q);
  // q at s from the quintic Hermite interpolant of q, q', q'' at the two nodes around s.
  void interpolate(double s, VectorXd& q) const;
  // The drift of the second derivative, the tool's (p'', w') with q'' = 0, from the Jacobian J at q
  // and q' (J' q' by the serial-chain rule; see the header comment).
  void drift2(const Jacobian& J, const VectorXd& dq, Eigen::Vector3d& ddp, Eigen::Vector3d& dw) const;

  const Kinematics& kin_;
  std::unique_ptr<ToolCurve> curve_;
  int n_;
  std::vector<int> rows_;  // task rows of the 6 x n Jacobian
  int position_rows_;      // the first position_rows_ of rows_ are position, the rest orientation
  bool fixed_orientation_;
  Eigen::Matrix3d R_target_;
  std::vector<PathDerivatives> nodes_;  // q and derivatives at s = k h
  double h_;
  double sigma_min_, sigma_min_s_;
};

}  // namespace tebench
