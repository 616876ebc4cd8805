// The time-optimal (eps2 = 0) phase-plane integrator: maximum acceleration from the start,
// maximum deceleration into the end, joined through switching points on the maximum-velocity
// curve. See docs/method-bangbang.md.
#pragma once

#include <string>

#include "methods/common/method.h"

namespace tebench {

struct BangBangOptions {
  // CVODE relative tolerance on (s, s'). The default makes the two-link-line motion time
  // accurate to ~2e-10 relative (docs/method-bangbang.md, convergence table).
  double rtol = 1e-10;
  // CVODE absolute tolerance on s [m or rad] and s' [per second].
  double atol = 1e-12;
  // Uniform samples of the returned profile; every integration step and junction (switching and
  // crossing points) is added exactly.
  // The evaluator's default grid has 4000 intervals: 4001 samples put a sample on each of its nodes.
  int profile_points = 4001;
  // Intervals of the scan for switching points on the maximum-velocity curve.
  int scan_points = 1000;
  // Bang-bang arcs integrated (forward, backward, rejected candidates) before giving up.
  int max_arcs = 1000;
  // Wall-clock limit for one solve.
  double time_limit_s = 60.0;

  // "" when valid, else the reason.
  std::string validate() const;
};

// Solves the time-optimal problem (eps2 must be 0; eps2 > 0 gives Status::kNotApplicable).
// Throws InputError for invalid options or eps2 < 0.
Solution solveBangBang(const PathProblem& problem, double eps2, const BangBangOptions& options = {});

MethodInfo bangbangMethodInfo();

}  // namespace tebench
