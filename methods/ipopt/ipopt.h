// Direct transcriptions of the time-energy problem solved by Ipopt (see docs/method-ipopt.md).
//   ipopt       b = s'^2 on a grid in s (the convex form of formulation.md)
//   ipopt-time  states (s, s'), control s'', free final time, Hermite-Simpson collocation
// Ipopt 3.11 with MUMPS is not thread-safe: every solve in the process takes one global lock.
#pragma once

#include "methods/common/method.h"

namespace tebench {

MethodInfo ipoptMethodInfo();
MethodInfo ipoptTimeMethodInfo();

}  // namespace tebench
