// Seeded random path-following problems for the randomised regression (Ruckig-style): random
// two- and three-joint arms within physically sensible ranges, random tip lines and joint splines
// (some reversing: q_i' = 0 inside the path), random asymmetric torque limits around the gravity
// torques that can hold the arm and start and stop it, with and without gravity and velocity limits.
//
// Every case is a problem file (docs/problem-format.md) generated from its seed alone: the same
// seed gives the same text on every platform (own uniform draws from std::mt19937_64, whose
// output sequence the standard fixes; no std::*_distribution, whose algorithms it does not).
// A failing case is replayed with `tebench solve --problem FILE` on the printed JSON.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "problems/path_problem.h"

namespace tebench::testing {

// The families the generator draws from (one per seed, chosen by the seed).
enum class CaseKind {
  kPlanar2RLine,     // planar2r, a straight tip line inside the workspace, |sin q2| >= 0.15
  kPlanar2RSpline,   // planar2r, a natural joint spline through 2-4 random waypoints
  kReversingSpline,  // planar2r, a spline through 3 waypoints where one joint goes out and back
  kPlanar3RSpline,   // serial_dh planar three-joint arm (alpha = 0), joint spline
  kSpatial3RSpline,  // serial_dh random spatial three-joint arm, joint spline
  // The six- and seven-joint family (spatialCase below), built from the catalogue's robot files:
  kPuma560ToolLine,  // PUMA 560 (DH or URDF), a tool line with the orientation held
  kPuma560ToolArc,   // PUMA 560 (DH or URDF), a tool arc with the orientation held
  kPuma560Spline,    // PUMA 560 (DH or URDF), a joint spline inside the joint limits
  kPandaSpline,      // Franka Panda (URDF, 7 joints), a joint spline inside the joint limits
};
const char* toString(CaseKind k);

struct RandomCase {
  std::uint64_t seed = 0;
  CaseKind kind = CaseKind::kPlanar2RLine;
  bool gravity = false;
  bool velocity_limits = false;
  std::vector<double> eps2;  // 0 and one or two positive values scaled to the torque limits
  std::string description;   // one line: seed, kind, gravity, velocity limits (spatial: model, motors)
  std::string json;          // the problem file; "eps2" holds the values above
  // Parses `json` (the loader's checks run: holdable, can start and stop).
  PathProblem problem() const;
};

// The case of one seed. Deterministic; draws are retried (within the seed's own random stream)
// until the path is valid and the limits pass the loader's checks.
RandomCase randomCase(std::uint64_t seed);

// The spatial family: six- and seven-joint arms from the catalogue's robot files (PUMA 560 as a
// DH table, puma560-tool-line-motors.json, or its URDF; the Panda's URDF), one kind per seed
// (seed % 4): tool lines and arcs drawn from a random configuration inside the joint limits
// (kept only if the loader's inverse kinematics follows them inside the limits and away from
// the singular set; sometimes with min_singular_value 1e-4, so near-singular stretches occur),
// joint splines through 2-4 waypoints, a reversing one (a joint at rest inside the path) or
// 8-14 waypoints sampled from a smooth curve as a planner's CSV would give them, all inside the
// joint limits. Gravity on 85 % of the cases, reflected motor inertia on half (the catalogue's for
// the PUMA, random for the Panda), torque limits either the published ones scaled per joint
// (asymmetric) or drawn around the gravity torques as randomCase does, and velocity limits on
// 40 %. Its own random stream: spatialCase(n) has nothing in common with randomCase(n). The URDF
// file names in `json` are absolute (catalogueDir()/../robots), so the text is the same on one
// machine, not across checkouts.
RandomCase spatialCase(std::uint64_t seed);

}  // namespace tebench::testing
