// The methods' final check: a returned profile read exactly as the evaluator reads it
// (methods/common/profile_reading.h), its torques and joint speeds measured densely in every
// interval, excesses relative to each limit as the evaluator reports them
// (PathProblem::torqueViolation; (|q'_i| - v_max,i) / v_max,i). A method calls finalCheck() on a
// profile-carrying answer: it records the measured excess in the details and turns an answer
// above the target into a flagged one (docs/harness.md, "Reading a profile").
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include "methods/common/profile_reading.h"
#include "methods/common/solution.h"
#include "problems/path_problem.h"

namespace tebench {

// The harness's feasibility tolerance (harness/sweep.h, kDefaultFeasibilityTolerance): the
// largest relative excess a `solved` answer may have.
inline constexpr double kFeasibilityTol = 1e-6;
// What a tightening loop (ipopt, toppra) aims at: half the tolerance, leaving the other half for
// peaks between the check points (the evaluator samples other points of the same reading).
inline constexpr double kCheckTarget = 0.5 * kFeasibilityTol;

struct LimitCheck {
  double torque = 0.0, velocity = 0.0;  // largest relative excesses (0: within the limits)
  double torque_s = 0.0, velocity_s = 0.0;  // where they are
  int torque_joint = -1, velocity_joint = -1;  // which joint (0-based; -1: none exceeded)
  double worst() const { return std::max(torque, velocity); }
};

// Where the check samples: every interval [s_k, s_k+1] of the reading is cut into
// max(per_interval, ceil(pieces (s_k+1 - s_k) / s_f)) equal steps and measured at all their ends
// (both interval ends included, s'' from inside the interval), and at the path's breakpoints. Each
// joint's largest sample in an interval is raised to the vertex of the parabola through it and its
// neighbours (limit_check.cpp): samples alone miss a smooth peak between them.
// The defaults sample twice as densely as the evaluator's pieces (EvalOptions::intervals = 4000):
// with the evaluator's 4000, a tightened toppra profile passed at 0.5e-6 that the evaluator's
// Gauss nodes measured at 1.15e-6 (random regression seed 13).
struct CheckDensity {
  int per_interval = 4;
  int pieces = 8000;
};

// The worst point of one interval that exceeds a limit: where, and the larger relative excess
// (torque or velocity) there.
struct IntervalPeak {
  size_t interval;
  double s, excess;
};
// The values PathProblem::evaluateValues gives at points s (m, c, g, q'), kept for checkLimits:
// a method that checks several profiles on the same grid (toppra's tightening rounds), or that has
// evaluated the dynamics at the grid points itself (add), evaluates each point once. A sample is
// looked up by exact equality of s, so the check measures what it measures without the cache: bit
// for bit, except a sample inside an interval on a serial chain, which without the cache is
// measured by one inverse-dynamics pass, equal to m s'' + c s'^2 + g to rounding; any other sample
// is evaluated and added.
class PathValueCache {
 public:
  explicit PathValueCache(int dof) : n_(static_cast<size_t>(dof)) {}
  // The values p at s (p from evaluateValues(s, p, ...)); any order, a repeated s is ignored.
  void add(double s, const PathPoint& p);
  // The same from m, c, g, q' stored one after the other (4 n values from `values`).
  void add(double s, const double* values);
  // Room for this many add()s without reallocating.
  void reserve(size_t entries);
  // Empty, for dof joints, its storage kept (for reuse from one solve to the next).
  void clear(int dof);
  // Whether checkLimits adds the points it evaluates (default true; a method that checks once
  // switches it off).
  void setRecording(bool on) { recording_ = on; }
  bool recording() const { return recording_; }
  size_t size() const { return s_.size() + pending_s_.size(); }
  // The values at s as m, c, g, q' (n each), or nullptr. Queries in increasing s are fastest:
  // *cursor (start at 0) moves forward; a query behind it is a miss.
  const double* find(double s, size_t* cursor) const;
  // Sorts the added values in (find sees only merged ones).
  void merge();

 private:
  size_t n_;
  std::vector<double> s_, v_;                  // sorted s; 4 n values each
  std::vector<double> pending_s_, pending_v_;  // added since the last merge
  bool pending_sorted_ = true;                 // pending_s_ strictly increasing
  bool recording_ = true;
};

// With over_hi / over_lo: per interval k and joint i (index k n + i), the largest torque excess
// over tau_max_i, resp. under tau_min_i, in torque units (<= 0 where the bound holds). With
// peaks: one entry per interval that exceeds a limit, in increasing s. With cache: the path values
// at the samples are read from it where present, and those evaluated are added while it records (the result is the
// same as without). With over_v: per interval k, the largest relative joint-speed excess
// (|q'_i| s' - v_max,i) / v_max,i over the joints, 0 where the speed limits hold (or there are none).
LimitCheck checkLimits(const PathProblem& problem, const std::vector<ProfileInterval>& reading,
                       const CheckDensity& density, std::vector<double>* over_hi = nullptr,
                       std::vector<double>* over_lo = nullptr, std::vector<IntervalPeak>* peaks = nullptr,
                       PathValueCache* cache = nullptr, std::vector<double>* over_v = nullptr);

// The final check of a solution with a profile (hasProfile(status)); others are left alone.
// Records checked_torque_violation and checked_velocity_violation (and where: checked_torque_s,
// checked_torque_joint, 1-based) in details.numbers. When the larger excess is above
// kFeasibilityTol (the check samples at least as densely as the evaluator) the answer is
// flagged as ipopt does: status kNumericalFailure, the profile and
// the claimed time and cost dropped, and a message naming the excess, the joint (from 1) and s,
// then `context` and the original message. A profile that cannot be read is flagged likewise.
// With keep_profile (pmp: its small excess between samples is its output's, not the optimum's)
// the flagged answer is `acceptable` instead, with the same message, and keeps its profile.
// Returns true when the answer passed (or carried no profile). With cache: checkLimits reads the
// path values there (the same result, fewer evaluations where the method has evaluated them).
bool finalCheck(const std::string& method, const PathProblem& problem, Solution& solution,
                const std::string& context = "", const CheckDensity& density = {}, bool keep_profile = false,
                PathValueCache* cache = nullptr);

// The final check switched off: the same measurement recorded in details.numbers; an excess above
// kFeasibilityTol makes a `solved` answer `acceptable`, its message saying by how much. The
// profile is kept. Returns true when within the tolerance (or no profile).
bool reportExcess(const PathProblem& problem, Solution& solution, const CheckDensity& density = {});

}  // namespace tebench
