// The methods `tebench` knows, by name: the method families of this build (the list
// TEBENCH_METHODS in methods/CMakeLists.txt) and any hidden extra methods a test binary registers.
#pragma once

#include <string>
#include <vector>

#include "methods/common/method.h"

namespace tebench {

// The built-in methods: what `tebench list` shows and the sweep keyword "all" runs.
const std::vector<MethodInfo>& methodRegistry();
// Adds a hidden method: found by findMethod and knownMethod, never listed nor part of "all".
// Only test binaries call it (tests/testing/test_methods.h), before any lookup; not thread-safe.
// Throws std::invalid_argument when the name is taken.
void registerExtraMethod(MethodInfo info);
bool knownMethod(const std::string& name);
// Throws InputError naming the unknown method and listing the known ones.
const MethodInfo& findMethod(const std::string& name);

}  // namespace tebench
