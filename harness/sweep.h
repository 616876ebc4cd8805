// Sweep files: which problems, methods (with options), eps^2 values, time limit and evaluator
// grid `tebench run` works through. The format is documented in docs/sweep-format.md.
#pragma once

#include <string>
#include <vector>

#include "methods/common/options.h"

namespace tebench {

// The default feasibility tolerance: the largest max_torque_violation and max_velocity_violation
// (each relative to |limit|, as PathProblem::torqueViolation defines it) of a feasible case.
inline constexpr double kDefaultFeasibilityTolerance = 1e-6;

struct SweepProblem {
  std::string spec;          // as written: catalogue name or file (resolved relative to the sweep file)
  std::string name;          // the problem's own name
  std::string content_hash;  // hash of the problem file's content (resume key)
  std::vector<double> eps2;  // the sweep's list, the entry's own, or the problem's defaults
};

struct SweepMethod {
  std::string label;                   // unique in the sweep; the method's name unless given
  // The entry's label before a `resolutions` list expanded it into variants (the label itself
  // otherwise), and the variant's resolution ("N=200"; "" for an entry without resolutions).
  std::string family;
  std::string resolution;
  std::string method;                  // registry name
  OptionMap options;                   // as written
  OptionMap defaults;                  // the method's documented defaults (tebench list)
  // The method's declared options for its own threads and time limit ("" none; Capabilities).
  std::string threads_option;
  std::string time_limit_option;
};

struct Sweep {
  std::string file;  // where it came from ("" for text)
  std::string text;  // the file's content (recorded in provenance.json)
  std::string name;  // results go to <output>/<name>/
  std::string description;
  std::vector<SweepProblem> problems;
  std::vector<SweepMethod> methods;
  double time_limit_s = 60.0;        // per case
  int eval_intervals = 4000;         // evaluator grid
  int profile_points = 300;          // decimated profiles for figures (0: none)
  // A case whose max torque or joint velocity violation (relative to |limit|) exceeds this is
  // infeasible for every ranking (record key "feasible"; docs/sweep-format.md).
  double feasibility_tolerance = kDefaultFeasibilityTolerance;
  // A controller (pd, pd-ct, pd-ff): every solved, feasible case is also tracked in simulation
  // (harness/tracking.h, docs/tracking.md; `tebench solve --track`). "" none.
  std::string tracking;
  // Key "trajectories": every solved, feasible case's uniform-time trajectory (harness/trajectory.h)
  // is written beside its profile, at this rate [Hz] in this format ("csv" or "json";
  // docs/sweep-format.md). Rate 0: none.
  double trajectory_rate_hz = 0.0;
  std::string trajectory_format;
  std::vector<std::string> skipped;  // optional methods that are not registered, with reason
};

// Parses and validates a sweep completely (every problem loads, every method exists and accepts
// its options, every eps^2 is finite and >= 0). Throws InputError "<file>: <field>: <reason>".
Sweep parseSweep(const std::string& json_text, const std::string& source);
Sweep loadSweep(const std::string& file);

// FNV-1a 64-bit hash as 16 hex digits (stable across platforms and runs). Its offset basis,
// kFnv1aBasis, is one digit short of the published 14695981039346656037: kept, since every stored
// problem hash and result key was made with it.
std::string fnv1aHex(const std::string& data);
// The same hash fed in pieces: h = fnv1aUpdate(kFnv1aBasis, ...) over the pieces in order, then
// fnv1aHex(h) (what binaryHash() does to hash the executable without holding it in memory).
inline constexpr unsigned long long kFnv1aBasis = 1469598103934665603ULL;
unsigned long long fnv1aUpdate(unsigned long long h, const char* p, size_t n);
std::string fnv1aHex(unsigned long long h);
// Reads a whole file; throws InputError naming it.
std::string readFile(const std::string& file);
// Exact decimal form of a double (round-trips through strtod).
std::string exactNumber(double x);

}  // namespace tebench
