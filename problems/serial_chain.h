// Any serial chain of revolute and prismatic joints, with rigid-body dynamics by the recursive
// Newton-Euler algorithm (RNEA), O(n) per call.
//
// Frames. Body i (moved by joint i) carries the joint frame J_i. With J_0 the base frame,
//   J_i = J_{i-1} * pre_i * motion_i(q_i),
// where pre_i is fixed and motion_i is a rotation by q_i about `axis` (revolute) or a translation
// by q_i along it (prismatic). Body i's mass, centre of mass and inertia about the centre of mass
// are expressed in J_i. The tool frame is J_n * tool. Denavit-Hartenberg rows and URDF joints are
// converted into this form (chainFromDH here, chainFromUrdf in problems/urdf_chain.h).
//
// Dynamics. tau = ID(q, v, a) is the RNEA with the base accelerating at -gravity, plus the
// reflected motor inertia G^2 Jm a_i on joint i (so M gains G^2 Jm on its diagonal). The path
// coefficients are three RNEA calls, never forming M:
//   g = ID(q, 0, 0),  m = ID(q, 0, q') - g,  c = ID(q, q', q'') - g,
// and their exact s-derivatives come from the same recursion run on dual numbers
// x + x' e (e^2 = 0) with q -> q + q' e, q' -> q' + q'' e, q'' -> q'' + q''' e. The tool jet
// (up to p''' and w'') differentiates the forward kinematics joint by joint in the base frame, as
// the RNEA's forward pass does for velocities and accelerations, with one order more.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "problems/kinematics.h"
#include "problems/robot_model.h"

namespace tebench {

struct SerialJoint {
  enum class Type { kRevolute, kPrismatic };
  Type type = Type::kRevolute;
  std::string name;
  Eigen::Matrix3d pre_R = Eigen::Matrix3d::Identity();  // J_{i-1} -> J_i at q_i = 0
  Eigen::Vector3d pre_p = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();       // unit, in J_i
  double mass = 0.0;                                     // [kg]
  Eigen::Vector3d com = Eigen::Vector3d::Zero();         // centre of mass in J_i [m]
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();     // about the centre of mass, J_i axes [kg m^2]
  double motor_inertia = 0.0;                            // reflected G^2 Jm on the joint side [kg m^2]
};

struct SerialChainSpec {
  std::vector<SerialJoint> joints;
  Eigen::Vector3d gravity{0.0, 0.0, -9.81};  // in the base frame [m/s^2]
  Eigen::Matrix3d tool_R = Eigen::Matrix3d::Identity();  // J_n -> tool frame
  Eigen::Vector3d tool_p = Eigen::Vector3d::Zero();
  // Task coordinates a Cartesian path may constrain; 0 picks min(dof, 3), or 6 for dof >= 6.
  int task_dimension = 0;
};

// One Denavit-Hartenberg row and the inertial data of the link it ends in, in that link's DH
// frame. Standard DH (Craig's "distal"): T_i = Rz(theta) Tz(d) Tx(a) Rx(alpha). Modified DH
// (Craig's "proximal"): T_i = Rx(alpha) Tx(a) Rz(theta) Tz(d), with a, alpha those of the
// previous link. theta (revolute) or d (prismatic) is offset + q_i.
struct DHRow {
  double a = 0.0, alpha = 0.0, d = 0.0, theta = 0.0;
  bool prismatic = false;
  std::string name;
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  double motor_inertia = 0.0;  // G^2 Jm
};

// Converts DH rows into a chain. `tool` is given in the last link's DH frame.
SerialChainSpec chainFromDH(const std::vector<DHRow>& rows, bool modified, const Eigen::Vector3d& gravity,
                            const Eigen::Matrix3d& tool_R = Eigen::Matrix3d::Identity(),
                            const Eigen::Vector3d& tool_p = Eigen::Vector3d::Zero());

class SerialChain final : public RobotModel, public Kinematics {
 public:
  // Throws std::invalid_argument for an empty chain, a zero axis, a negative mass or motor inertia,
  // an inertia tensor that is not symmetric positive semidefinite, or a chain whose M(0) is not
  // positive definite.
  explicit SerialChain(SerialChainSpec spec, std::string type_name = "serial_chain");

  int dof() const override { return n_; }
  std::string type() const override { return type_name_; }
  const SerialChainSpec& spec() const { return spec_; }

  // tau = ID(q, v, a), including gravity and reflected motor inertia.
  void inverseDynamics(const VectorXd& q, const VectorXd& v, const VectorXd& a, VectorXd& tau) const;

  // The matrix route: M by n RNEA calls (column j = ID(q, 0, e_j) - g), h = ID(q, v, 0) - g,
  // and their q-derivatives by the dual-number RNEA.
  void inertia(const VectorXd& q, MatrixXd& M) const override;
  void velocityProduct(const VectorXd& q, const VectorXd& v, VectorXd& h) const override;
  void gravity(const VectorXd& q, VectorXd& g) const override;
  void derivativesAlong(const VectorXd& q, const VectorXd& v, const VectorXd& dq, MatrixXd& dM, VectorXd& dh,
                        VectorXd& dg) const override;

  std::unique_ptr<RobotWorkspace> makeWorkspace() const override;
  void pathCoefficients(const PathDerivatives& d, PathCoefficients& out, RobotWorkspace& ws) const override;
  // The same three RNEA passes in plain doubles: the value parts of the dual-number passes, bit for
  // bit (a dual product's value is the product of the values).
  void pathValues(const PathDerivatives& d, PathCoefficients& out, RobotWorkspace& ws) const override;
  void pathTorque(const PathDerivatives& d, double a, double b, PathCoefficients& scratch, VectorXd& tau,
                  RobotWorkspace& ws) const override;

  const Kinematics* kinematics() const override { return this; }
  int taskDimension() const override;
  // True when every revolute axis is parallel to the base z axis and every prismatic axis
  // perpendicular to it (checked at q = 0; rotations about z keep it so for every q): the tool then
  // moves in a plane z = const and its orientation turns about z only.
  bool planar() const override { return planar_; }
  std::string jointUnit(int i) const override;
  void toolPose(const VectorXd& q, Eigen::Vector3d& p, Eigen::Matrix3d& R) const override;
  void jacobian(const VectorXd& q, Jacobian& J) const override;
  void toolJet(const PathDerivatives& d, ToolJet& out) const override;
  // jacobian's forward pass already yields the tool pose: one pass for both.
  void poseAndJacobian(const VectorXd& q, Eigen::Vector3d& p, Eigen::Matrix3d& R, Jacobian& J) const override;
  // toolJet without its third-order terms: its p, p', p'', R, w, w' bit for bit (the same
  // operations; nothing of lower order reads p''' or w'').
  void toolJetSecondOrder(const PathDerivatives& d, ToolJet& out) const override;

 private:
  SerialChainSpec spec_;
  std::string type_name_;
  int n_;
  bool planar_ = false;
};

}  // namespace tebench
