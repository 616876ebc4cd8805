#include "harness/registry.h"

// Each method family's library defines TEBENCH_HAVE_<NAME> for its users (see its CMakeLists).
#ifdef TEBENCH_HAVE_BANGBANG
#include "methods/bangbang/bangbang.h"
#endif
#ifdef TEBENCH_HAVE_IPOPT
#include "methods/ipopt/ipopt.h"
#endif
#ifdef TEBENCH_HAVE_PMP
#include "methods/pmp/pmp.h"
#endif
#ifdef TEBENCH_HAVE_DP
#include "methods/dp/dp.h"
#endif

namespace tebench {

const std::vector<MethodInfo>& methodRegistry() {
  static const std::vector<MethodInfo> registry = [] {
    std::vector<MethodInfo> r;
#ifdef TEBENCH_HAVE_BANGBANG
    r.push_back(bangbangMethodInfo());
#endif
#ifdef TEBENCH_HAVE_IPOPT
    r.push_back(ipoptMethodInfo());
    r.push_back(ipoptTimeMethodInfo());
#endif
#ifdef TEBENCH_HAVE_PMP
    r.push_back(pmpMethodInfo());
#endif
#ifdef TEBENCH_HAVE_DP
    r.push_back(dpMethodInfo());
#endif
    return r;
  }();
  return registry;
}

const MethodInfo& findMethod(const std::string& name) {
  std::string known;
  for (const auto& m : methodRegistry()) {
    if (m.name == name) return m;
    known += (known.empty() ? "" : ", ") + m.name;
  }
  throw InputError("unknown method '" + name + "' (known: " + known + ")");
}

}  // namespace tebench
