// The time-optimal (eps2 = 0) phase-plane integrator: maximum acceleration from the start,
// maximum deceleration into the end, joined through switching points on the maximum-velocity
// curve. See docs/method-bangbang.md.
#pragma once

#include <string>

#include "methods/common/method.h"

namespace tebench {

struct BangBangOptions {
  // CVODE relative tolerance on (s, s'). The default makes the two-link-line motion time
  // accurate to ~2e-12 relative (docs/method-bangbang.md, convergence table). It is set by the
  // profile's feasibility, not its time: each step's local error in b, read between samples
  // ~1e-4 s_f apart as b' = 2 s'', is an s'' error; at rtol 1e-10 it put 8 % of the random
  // regression's answers 1e-6 to 7e-6 over a torque limit, at 1e-12 none of 1000.
  double rtol = 1e-12;
  // CVODE absolute tolerance on s - s0 [m or rad] and s' [per second].
  double atol = 1e-14;
  // Uniform samples of the returned profile; every integration step and junction (switching and
  // crossing points) is added exactly. Read with b linear between samples (the evaluator), the
  // profile's torque is off by (h/2)|ds''/ds| at the samples, O(h): on two-link-line the measured
  // violation is 1.6e-3, 8.0e-4, 4.0e-4 relative at 2001, 4001, 8001 samples and the measured time
  // -1.6e-7, -5.4e-8, -3.7e-8 relative. 4001 keeps the violation well under the 1e-2 that
  // excludes a case from the best cost (harness/results.h) at ~4000 samples per profile.
  // (Measured since, with the smooth-arc reading: 2001 keeps every catalogue problem and the
  // random regression's 1000 seeds feasible at about 0.6 of the solve time, docs/method-bangbang.md.)
  int profile_points = 4001;
  // Intervals of the scan for switching points on the maximum-velocity curve.
  int scan_points = 1000;
  // Bang-bang arcs integrated (forward, backward, rejected candidates) before giving up.
  int max_arcs = 1000;
  // Wall-clock limit for one solve.
  double time_limit_s = 60.0;
  // The final check (methods/common/limit_check.h): the written profile read as the evaluator
  // reads it; an answer whose torque or speed exceeds a limit by more than the feasibility
  // tolerance 1e-6 (relative) is flagged: status numerical_failure, no profile, the excess, joint
  // and s in the message. false: the excess is only reported (status acceptable, profile kept),
  // for studies of the integration itself.
  bool final_check = true;

  // "" when valid, else the reason.
  std::string validate() const;
};

// Solves the time-optimal problem (eps2 must be 0; eps2 > 0 gives Status::kNotApplicable).
// Throws InputError for invalid options or eps2 < 0.
Solution solveBangBang(const PathProblem& problem, double eps2, const BangBangOptions& options = {});

MethodInfo bangbangMethodInfo();

}  // namespace tebench
