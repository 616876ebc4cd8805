// The final check of both transcriptions: the returned profile as the evaluator reads it, by the
// shared reader and check (methods/common/limit_check.h).
#include "methods/common/limit_check.h"

#include "methods/ipopt/nlp.h"

namespace tebench::ipopt_detail {

LimitCheck checkLimits(const PathProblem& problem, const std::vector<double>& s, const std::vector<double>& sdot,
                       int sub, std::vector<double>* over_hi, std::vector<double>* over_lo) {
  return tebench::checkLimits(problem, readLinearProfile(s, sdot), CheckDensity{sub, CheckDensity{}.pieces}, over_hi,
                              over_lo);
}

LimitCheck checkLimits(const PathProblem& problem, const Solution& sol, int sub, std::vector<double>* over_hi,
                       std::vector<double>* over_lo) {
  return tebench::checkLimits(problem, readProfile(sol), CheckDensity{sub, CheckDensity{}.pieces}, over_hi, over_lo);
}

}  // namespace tebench::ipopt_detail
