#include "harness/registry.h"

#include <deque>
#include <stdexcept>

#include "methods/registered_methods.h"

namespace tebench {

namespace {

std::deque<MethodInfo>& extraMethods() {  // a deque: references stay valid as it grows
  static std::deque<MethodInfo> extra;
  return extra;
}

const MethodInfo* lookup(const std::string& name) {
  for (const auto& m : methodRegistry())
    if (m.name == name) return &m;
  for (const auto& m : extraMethods())
    if (m.name == name) return &m;
  return nullptr;
}

}  // namespace

const std::vector<MethodInfo>& methodRegistry() {
  static const std::vector<MethodInfo> registry = builtInMethods();
  return registry;
}

void registerExtraMethod(MethodInfo info) {
  if (lookup(info.name) != nullptr) throw std::invalid_argument("method '" + info.name + "' is registered twice");
  extraMethods().push_back(std::move(info));
}

bool knownMethod(const std::string& name) { return lookup(name) != nullptr; }

const MethodInfo& findMethod(const std::string& name) {
  if (const MethodInfo* m = lookup(name)) return *m;
  std::string known;
  for (const auto& m : methodRegistry()) known += (known.empty() ? "" : ", ") + m.name;
  throw InputError("unknown method '" + name + "' (known: " + known + ")");
}

}  // namespace tebench
