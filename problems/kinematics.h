// Forward kinematics of a robot's tool frame, the interface Cartesian paths are built on.
//
// A Cartesian path x(s) (tool point, and for 6 joints its orientation) becomes a joint path by
// inverse kinematics, and its derivatives by the differentiated kinematics:
//   x'   = J q'
//   x''  = J q''  + x''(q, q', 0, 0)          (the drift: x'' with q'' = 0)
//   x''' = J q''' + x'''(q, q', q'', 0)
// so one Jacobian and the jet of the forward kinematics along a joint path (toolJet) give q', q''
// and q''' from x', x'', x''' by linear solves, with no finite differences.
#pragma once

#include <Eigen/Dense>

#include "problems/paths.h"

namespace tebench {

// The tool frame along a joint path at one s: its position p and the derivatives of p with
// respect to s, its rotation R, and the angular rate w (R' = [w]x R, w in the base frame) with
// its derivatives.
struct ToolJet {
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), dp = Eigen::Vector3d::Zero(), ddp = Eigen::Vector3d::Zero(),
                  dddp = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d w = Eigen::Vector3d::Zero(), dw = Eigen::Vector3d::Zero(), ddw = Eigen::Vector3d::Zero();
};

using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic>;

class Kinematics {
 public:
  virtual ~Kinematics() = default;
  virtual int dof() const = 0;
  // Number of task coordinates the tool can control: 2 for a planar arm (x, y), 3 for a spatial
  // position, 6 for position and orientation. Cartesian paths constrain this many.
  virtual int taskDimension() const = 0;
  // True when the tool moves in the base xy plane (every joint axis along z): p_z = 0 and the
  // rotation is about z. Cartesian paths then use the rows (x, y) of the Jacobian for position
  // and row 5 (angular z) for orientation; otherwise rows 0..2 and 3..5.
  virtual bool planar() const { return false; }
  // Tool position and orientation in the base frame at q (planar arms: z = 0, rotation about z).
  virtual void toolPose(const VectorXd& q, Eigen::Vector3d& p, Eigen::Matrix3d& R) const = 0;
  // Geometric Jacobian at q: rows 0..2 the tool point's linear velocity, rows 3..5 the angular
  // velocity, both in the base frame, per unit joint rate. J is sized 6 x dof(). The joints form a
  // serial chain, column i joint i counted from the base, each joint carrying the ones after it
  // (CartesianPath differentiates J along a path from J alone on that basis).
  virtual void jacobian(const VectorXd& q, Jacobian& J) const = 0;
  // The tool frame's jet along the joint path d = (q, q', q'', q''').
  virtual void toolJet(const PathDerivatives& d, ToolJet& out) const = 0;

  // Shortcuts for inverse kinematics. A robot may override them to share work; the defaults call
  // the functions above, and an override must give the same numbers bit for bit.
  // toolPose and jacobian at one q.
  virtual void poseAndJacobian(const VectorXd& q, Eigen::Vector3d& p, Eigen::Matrix3d& R, Jacobian& J) const {
    toolPose(q, p, R);
    jacobian(q, J);
  }
  // toolJet without the third-order parts: p, p', p'', R, w, w' as toolJet gives them (they do not
  // depend on q'''); p''' and w'' are left unspecified.
  virtual void toolJetSecondOrder(const PathDerivatives& d, ToolJet& out) const { toolJet(d, out); }
};

}  // namespace tebench
