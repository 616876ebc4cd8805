// The methods `tebench` knows, by name.
#pragma once

#include <string>
#include <vector>

#include "methods/common/method.h"

namespace tebench {

const std::vector<MethodInfo>& methodRegistry();
// Throws InputError naming the unknown method and listing the known ones.
const MethodInfo& findMethod(const std::string& name);

}  // namespace tebench
