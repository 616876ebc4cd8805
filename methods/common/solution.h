// The one result type every method returns.
#pragma once

#include <cstddef>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace tebench {

// Outcome of a solve. Algorithmic outcomes are values, never exceptions.
enum class Status {
  kSolved,            // converged to the method's tolerance
  kAcceptable,        // converged to a looser, "acceptable" tolerance (Ipopt's notion)
  kNotApplicable,     // the method does not address this problem/eps2 (e.g. bang-bang at eps2 > 0)
  kIterationLimit,
  kTimeLimit,
  kInfeasible,        // no feasible motion (e.g. a grid too coarse to hold one)
  kNumericalFailure,
  kError,             // anything else, including an exception caught at the method boundary
};

// "solved", "acceptable", "not_applicable", "iteration_limit", "time_limit", "infeasible",
// "numerical_failure", "error".
const char* toString(Status s);
// True when the solution carries a profile that the evaluator should measure.
inline bool hasProfile(Status s) { return s == Status::kSolved || s == Status::kAcceptable; }

// A bound multiplier as a series (the paper's mu): which bound it belongs to and on which axis
// its samples lie. The harness draws these (the report's torque figure); methods fill them.
struct MultiplierSeries {
  enum class Side {
    kUpper,  // the upper bound (tau <= tau_max, or s'' at its maximum)
    kLower,  // the lower bound
    kBoth,   // one series for both sides (at most one is active at a time; the sign tells which)
  };
  enum class Axis { kTime, kPath };  // x holds t [s] or s
  std::string name;  // label in figures and profile files, e.g. "mu1_upper"
  // The joint whose torque bound this is; -1: the bound on the path acceleration s'' into which
  // every joint's torque bound maps (the scalar control bound of the paper's formulation).
  int joint = -1;
  Side side = Side::kBoth;
  Axis axis = Axis::kTime;
  std::vector<double> x, value;  // same length
};

// A switching point of a bang-bang profile (NaN where the method does not know the coordinate).
struct SwitchPoint {
  double s = std::numeric_limits<double>::quiet_NaN();
  double sdot = std::numeric_limits<double>::quiet_NaN();
  double t = std::numeric_limits<double>::quiet_NaN();
  // The method's name for it: bangbang's "tangent", "discontinuous", "zero-inertia"; pmp's arc
  // entered there, "upper", "interior", "lower".
  std::string kind;
};

// The size of a transcription's nonlinear program (-1: not a transcription).
struct NlpSize {
  int variables = -1;
  int constraints = -1;
};

// What only one method knows (Drake's per-solver details). The few things the harness depends on
// are typed (multipliers, switching points, NLP size; iteration counts are Solution::iterations);
// the free maps hold the rest: lambda1(0) for shooting, Ipopt's status, DP grid sizes, costate
// series...
struct Details {
  std::vector<MultiplierSeries> multipliers;
  std::vector<SwitchPoint> switches;
  NlpSize nlp;
  std::map<std::string, double> numbers;
  std::map<std::string, std::string> text;
  std::map<std::string, std::vector<double>> series;

  // The multiplier series of that name, or nullptr.
  const MultiplierSeries* multiplier(const std::string& name) const {
    for (const auto& m : multipliers)
      if (m.name == name) return &m;
    return nullptr;
  }
};

struct Solution {
  Status status = Status::kError;
  std::string message;  // human-readable reason, always set on failure

  // Phase-plane profile s'(s): s strictly increasing from 0 to s_f, s' >= 0.
  std::vector<double> s, sdot;
  // How the evaluator reads b = s'^2 between samples (docs/harness.md, "Reading a profile").
  enum class ProfileKind {
    // b exactly linear in s on each interval, i.e. constant s'' = (b_k+1 - b_k) / (2 ds): the
    // s-domain transcriptions and DP. sddot is not used.
    kPiecewiseConstantAccel,
    // Smooth arcs with s'' known at every sample (integrators, collocation): b is read as the
    // cubic Hermite interpolant with b' = 2 s'' at both ends of each interval. s'' may jump only
    // at a sample (switching point, constraint switch): sddot[k] is s'' just right of sample k
    // (on [s_k, s_k+1]; at the last sample its left value) and each sample where s'' jumps is
    // listed in sddot_breaks with its left value. Arcs are never interpolated across a sample.
    kSmoothArcs,
  };
  struct SddotBreak {
    size_t index;       // sample k, 0 < k < size - 1, in increasing order
    double sddot_left;  // s'' just left of s_k (sddot[k] is the right value)
  };
  ProfileKind profile_kind = ProfileKind::kPiecewiseConstantAccel;
  std::vector<double> sddot;
  std::vector<SddotBreak> sddot_breaks;

  // The method's own claims; the evaluator measures the profile independently.
  double motion_time = std::numeric_limits<double>::quiet_NaN();
  double cost = std::numeric_limits<double>::quiet_NaN();
  int iterations = -1;  // -1: not reported
  double solve_time_s = std::numeric_limits<double>::quiet_NaN();  // wall clock of the solve

  Details details;
};

}  // namespace tebench
