// The two-link planar arm (revolute joints), closed-form dynamics and kinematics.
#pragma once

#include "problems/kinematics.h"
#include "problems/robot_model.h"

namespace tebench {

struct Planar2RParams {
  double l1 = 1.0;    // link lengths [m]
  double l2 = 1.0;
  double lc1 = 0.5;   // distance from joint i to the centre of mass of link i [m]
  double lc2 = 0.5;
  double m1 = 1.0;    // link masses [kg]
  double m2 = 1.0;
  double I1 = 0.08;   // inertia of link i about its centre of mass [kg m^2]
  double I2 = 0.08;
  double gravity = 0.0;  // acceleration of gravity along -y [m/s^2]; 0 for a horizontal plane
};

// q1 is measured from the x axis, q2 is the elbow angle relative to link 1. The tool point is
// the tip of link 2, the tool frame is rotated by q1 + q2 about z.
class Planar2R final : public RobotModel, public Kinematics {
 public:
  explicit Planar2R(const Planar2RParams& p) : p_(p) {}
  int dof() const override { return 2; }
  std::string type() const override { return "planar2r"; }
  const Planar2RParams& params() const { return p_; }

  void inertia(const VectorXd& q, MatrixXd& M) const override;
  void velocityProduct(const VectorXd& q, const VectorXd& v, VectorXd& h) const override;
  void gravity(const VectorXd& q, VectorXd& g) const override;
  void derivativesAlong(const VectorXd& q, const VectorXd& v, const VectorXd& dq, MatrixXd& dM,
                        VectorXd& dh, VectorXd& dg) const override;
  // m, c, g (and their s-derivatives) in closed form from one sin and cos of q2 (and, with
  // gravity, of q1 and q1 + q2): the generic matrix route's numbers to rounding, without its
  // workspace (ws is not read).
  void pathCoefficients(const PathDerivatives& d, PathCoefficients& out, RobotWorkspace& ws) const override;
  void pathValues(const PathDerivatives& d, PathCoefficients& out, RobotWorkspace& ws) const override;
  const Kinematics* kinematics() const override { return this; }

  // Kinematics: the tip (x, y) in the plane.
  int taskDimension() const override { return 2; }
  bool planar() const override { return true; }
  void toolPose(const VectorXd& q, Eigen::Vector3d& p, Eigen::Matrix3d& R) const override;
  void jacobian(const VectorXd& q, Jacobian& J) const override;
  void toolJet(const PathDerivatives& d, ToolJet& out) const override;

 private:
  Planar2RParams p_;
};

}  // namespace tebench
