// The method families this build has, in the order of TEBENCH_METHODS (methods/CMakeLists.txt).
// The definition is generated from that list; harness/registry.h is the lookup by name.
#pragma once

#include <vector>

#include "methods/common/method.h"

namespace tebench {

std::vector<MethodInfo> builtInMethods();

}  // namespace tebench
