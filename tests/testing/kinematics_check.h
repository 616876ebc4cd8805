// The inverse-kinematics shortcuts of a Kinematics give the functions they stand for bit for bit at
// one path point: poseAndJacobian = (toolPose, jacobian), toolJetSecondOrder = toolJet without
// p''' and w'', and toolJet's p and R are toolPose's.
#pragma once

#include <gtest/gtest.h>

#include "problems/kinematics.h"

namespace tebench::testing {

inline void expectKinematicsShortcutsExact(const Kinematics& k, const PathDerivatives& d) {
  ToolJet full, second;
  k.toolJet(d, full);
  k.toolJetSecondOrder(d, second);
  EXPECT_EQ(second.p, full.p);
  EXPECT_EQ(second.dp, full.dp);
  EXPECT_EQ(second.ddp, full.ddp);
  EXPECT_EQ(second.R, full.R);
  EXPECT_EQ(second.w, full.w);
  EXPECT_EQ(second.dw, full.dw);
  const auto n = d.q.size();
  Eigen::Vector3d p, p2;
  Eigen::Matrix3d R, R2;
  Jacobian J(6, n), J2(6, n);
  k.toolPose(d.q, p, R);
  k.jacobian(d.q, J);
  k.poseAndJacobian(d.q, p2, R2, J2);
  EXPECT_EQ(p2, p);
  EXPECT_EQ(R2, R);
  EXPECT_EQ(J2, J);
  EXPECT_EQ(full.p, p);
  EXPECT_EQ(full.R, R);
}

}  // namespace tebench::testing
