// Test-only methods for exercising the harness without depending on any real method. They live
// in the tebench_testing library, which only tests and benchmarks link: the production tebench
// binary does not contain them. registerTestMethods() adds them to the registry as hidden extra
// methods (harness/registry.h): findMethod finds them; `tebench list` and the sweep keyword "all"
// never show them. The test binary tebench-testing (tebench_testing_main.cpp) is tebench with them
// registered; the harness tests run it.
//
//   test-pointmass  the closed-form optimum of a rest-to-rest 1-DOF problem with constant m > 0,
//                   c = g = 0 and symmetric torque limits (tests/testing/closed_forms.h, sampled
//                   in time); not_applicable otherwise (declared capabilities). Options:
//                   samples=2000, and for the crash/timeout tests crash_at=E (abort() when
//                   eps2 == E), hang_at=E (sleep forever).
#pragma once

#include "methods/common/method.h"

namespace tebench {

MethodInfo testPointMassMethodInfo();
// Registers the test methods once (later calls do nothing).
void registerTestMethods();

}  // namespace tebench
