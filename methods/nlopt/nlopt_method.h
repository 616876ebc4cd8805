// The `nlopt` method: a low-dimensional direct method. b(s) = s'^2 is a cubic B-spline with K free
// coefficients (zero at both rest ends, so s' ~ sqrt(s) there), the cost integral (1 + eps2 |tau|^2) dt
// by quadrature in s, torque and velocity limits as linear rows at M sample points plus the points
// a fine check finds violated (exchange rounds), solved by NLopt (SLSQP with exact gradients by
// default; MMA or COBYLA). See docs/method-nlopt.md. NLopt's headers stay in nlopt_method.cpp.
#pragma once

#include <string>

#include "methods/common/method.h"

namespace tebench {

struct NloptOptions {
  int coefficients = 40;       // K: free spline coefficients (K - 1 knot intervals)
  // r: initial constraint samples per knot interval; M = r (K - 1) + 1 samples, uniform in s,
  // both ends included. With r >= 3 the samples determine b' (a quadratic per interval): fewer
  // samples than that leave directions the rows do not see, and the sampled problem is then
  // unbounded at eps2 = 0 (docs/method-nlopt.md).
  int samples_per_interval = 4;
  std::string algorithm = "slsqp";  // slsqp (NLOPT_LD_SLSQP), mma (NLOPT_LD_MMA), cobyla (NLOPT_LN_COBYLA)
  double tol = 1e-10;          // NLopt's ftol_rel and xtol_rel
  int max_eval = 20000;        // NLopt's maxeval, per NLopt run
  int exchange_rounds = 10;    // rounds adding the violated points of the fine check; 0: samples only
  // Fine check of the limits on the spline itself (the exchange reads it) and the returned
  // profile's samples: max(check_intervals, 16 (M - 1)) uniform intervals.
  int check_intervals = 8000;
  double time_limit_s = 600;   // wall clock of one solve (status time_limit)
  bool warm_start = true;      // in an eps2 sweep, start from the previous optimum and its rows

  int sampleCount() const { return samples_per_interval * (coefficients - 1) + 1; }

  // "" when the options are usable, else the reason (naming the offending value).
  std::string validate() const;
};

// Solves for each eps2 (>= 0, else InputError) in order; algorithmic outcomes are statuses.
// `done` is told each solution as it becomes final.
std::vector<Solution> solveNloptSweep(const PathProblem& problem, const std::vector<double>& eps2,
                                      const NloptOptions& options, const SolutionObserver& done = {});

MethodInfo nloptMethodInfo();

}  // namespace tebench
