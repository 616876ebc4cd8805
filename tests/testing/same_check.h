// Two measurements of the shared final check (methods/common/limit_check.h) agree bit for bit:
// the largest excesses, where they are and on which joint.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "methods/common/limit_check.h"

namespace tebench::testing {

inline void expectSameCheck(const LimitCheck& a, const LimitCheck& b, const std::string& what = "") {
  EXPECT_EQ(a.torque, b.torque) << what;
  EXPECT_EQ(a.torque_s, b.torque_s) << what;
  EXPECT_EQ(a.torque_joint, b.torque_joint) << what;
  EXPECT_EQ(a.velocity, b.velocity) << what;
  EXPECT_EQ(a.velocity_s, b.velocity_s) << what;
  EXPECT_EQ(a.velocity_joint, b.velocity_joint) << what;
}

}  // namespace tebench::testing
