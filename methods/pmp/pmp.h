// Pontryagin indirect shooting on lambda1(0) (Shiller 1996, sections 3-4): the state-costate
// system (s, s', lambda1, lambda2) is integrated forward with CVODE, the control is the
// minimiser of H clipped to the torque bounds, lambda2(0) follows from H = 0 at rest, and the one
// unknown lambda1(0) is found by a bracketed 1-D root search on the terminal miss, with
// continuation in eps2 from large to small. See docs/method-pmp.md.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "methods/common/method.h"

namespace tebench {

struct PmpOptions {
  // CVODE tolerances. The shooting can only be as accurate as the integration: the miss, H drift
  // and cost all follow rtol. 1e-11 rather than 1e-10 at about the same number of right-hand-side
  // evaluations (Adams raises its order): at 1e-10 the miss scattered by ~1e-8 m between
  // neighbouring lambda1(0) on the PUMA 560 joint spline (no convergence to miss_tol, 14
  // integrations for a warm solve instead of 2), and the states' errors read as torque excesses
  // of up to 1.1e-6 next to arc junctions (docs/method-pmp.md, "Options").
  double rtol = 1e-11;
  double atol = 1e-12;
  std::string integrator = "adams";  // "adams" (non-stiff, fixed-point) or "bdf" (Newton, dense)
  // Converged when |s(t*) - s_f| <= miss_tol * s_f, t* being the time s' returns to 0.
  double miss_tol = 1e-9;
  // When lambda1(0) is resolved to machine precision but the miss is still above miss_tol (the
  // sensitivity wall at small eps), a miss below this is reported as Status::kAcceptable.
  double acceptable_miss_tol = 1e-6;
  int max_iter = 200;          // shooting integrations per eps2 (bracketing + Brent)
  long max_steps = 500000;     // CVODE internal steps per integration
  double time_limit_s = 30.0;  // wall clock per requested eps2, continuation steps included
  // Continuation: each eps2 continues from the last one solved, stepping down by
  // continuation_factor (halving the step in log eps2 on failure). When that fails (or nothing is
  // solved yet) it is solved cold: by default (NaN) at the target itself, then from 10, 100, 1000
  // times the target downwards; when set, a cold solve below continuation_start_eps2 starts
  // there instead.
  double continuation_start_eps2 = std::numeric_limits<double>::quiet_NaN();
  double continuation_factor = 10.0;
  int samples = 2000;  // uniform time samples of the recorded trajectory (CVODE steps and 2 x 20 points graded
                       // towards the rest ends are added)
  // Starting guess for lambda1(0) at the first (largest) eps2; NaN: cold start / continuation.
  double lambda1_guess = std::numeric_limits<double>::quiet_NaN();
  // The final check (methods/common/limit_check.h): the sampled arcs read as the evaluator reads
  // them; an excess over a limit above the feasibility tolerance 1e-6 makes the answer
  // `acceptable` (not solved; the profile is kept) with the excess, joint and s in the message.
  // false: the excess is only recorded (status acceptable, message "final check off").
  bool final_check = true;

  // "" when usable, else the reason naming the value.
  std::string validate() const;
};

// Solves for one eps2 > 0 (eps2 = 0 is Status::kNotApplicable). Throws InputError for invalid
// options or a negative / non-finite eps2; every algorithmic outcome is a Status.
Solution solvePmp(const PathProblem& problem, double eps2, const PmpOptions& options = {});

// Solves every eps2 (results in the order given), processing them from the largest down and
// warm-starting each lambda1(0) from the previous ones. When a step fails, the smaller values
// are returned with a status that names the eps2 where the continuation stopped and why.
// `done` is told each solution as it becomes final (in the order solved: eps2 decreasing).
std::vector<Solution> solvePmpSweep(const PathProblem& problem, const std::vector<double>& eps2,
                                    const PmpOptions& options = {}, const SolutionObserver& done = {});

MethodInfo pmpMethodInfo();

}  // namespace tebench
