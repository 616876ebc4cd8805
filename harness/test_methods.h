// Hidden, test-only methods for exercising the harness without depending on any real method:
// visible only when the environment variable TEBENCH_TEST_METHODS=1 is set (the harness tests set
// it; `tebench list` and the sweep keyword "all" never show them).
//
//   test-pointmass  the closed-form optimum of a rest-to-rest 1-DOF problem with constant m(s),
//                   c = g = 0 and symmetric torque limits (tests/closed_forms.h, sampled in time);
//                   not_applicable otherwise. Options: samples=2000, and for the crash/timeout
//                   tests crash_at=E (abort() when eps2 == E), hang_at=E (sleep forever).
#pragma once

#include <string>

#include "methods/common/method.h"

namespace tebench {

bool testMethodsEnabled();
MethodInfo testPointMassMethodInfo();
// The registry's findMethod, plus the hidden methods when they are enabled.
const MethodInfo& lookupMethod(const std::string& name);

}  // namespace tebench
