// The work behind `tebench solve`, `check` and `list`, kept out of main.cpp so that only one
// translation unit includes CLI11.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "harness/sweep.h"
#include "methods/common/method.h"
#include "methods/common/options.h"

namespace tebench {

struct SolveRequest {
  std::string problem;            // catalogue name or file
  // Registry name, a comma-separated list of them, or "all" (every listed method). With several
  // methods, each option goes to the methods that declare it; one that none declares is refused.
  std::string method;
  std::vector<std::string> eps2;  // as typed; each must parse to a finite number >= 0
  OptionMap options;              // method options
  int eval_intervals = 4000;
  // Sets each record's "feasible" (max torque and joint velocity violation, relative to |limit|).
  double feasibility_tolerance = kDefaultFeasibilityTolerance;
  bool json = false;
  // > 0: each JSON record also carries "profile" (see profileRecord) on this many intervals.
  int profile_points = 0;
  // A controller name (pd, pd-ct, pd-ff; harness/tracking.h): every solved, feasible case is also
  // tracked in simulation with the default tracking options, filling the tracking_* columns; the
  // profile (profile_points > 0) then carries the tracked series under "tracking". "" none.
  std::string track;
  // Non-empty: write each solved case's trajectory there (harness/trajectory.h; .csv or .json),
  // sampled at trajectory_rate Hz. With several methods or eps2, the file of each case gets
  // "_<method>" and "_eps2_<value>" before its extension.
  std::string trajectory;
  double trajectory_rate = 1000.0;
};

// The trajectory file of one case (file itself when neither suffix applies).
std::string trajectoryFileFor(const std::string& file, const std::string& method, double eps2, bool with_method,
                              bool with_eps2);

// Parses eps2 values; throws InputError naming the bad value.
std::vector<double> parseEps2List(const std::vector<std::string>& values, const std::string& field);

// Runs every (method, eps2) of the request and prints JSON lines or a table. Returns the exit
// code: 0 when every case is solved, acceptable or not applicable, 3 when some case failed.
// Throws InputError on bad input (before any output).
int runSolve(const SolveRequest& req, std::ostream& out);
int runList(std::ostream& out);
// The method names of SolveRequest::method, in order; throws InputError for an unknown or
// repeated name or an empty list.
std::vector<std::string> expandMethodList(const std::string& list);
// "tebench <version> (git <commit>[, with local changes]), <build type> build, <compiler>".
std::string versionString();
// Validates a problem file and prints a summary of it; throws InputError.
int runCheck(const std::string& file, std::ostream& out);

}  // namespace tebench
