// Work-precision: error against the stored reference versus solve time, per method family (a
// sweep entry whose `resolutions` expanded into variants; docs/sweep-format.md), and the time each
// family needs to reach a given accuracy. The figures are drawn by report_figures.cpp, the report
// section by writeWorkPrecision. Internal to the harness.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "harness/report_figures.h"
#include "harness/report_run.h"

namespace tebench {

// The accuracies of the time-to-accuracy table (relative error of the cost).
inline const std::vector<double> kAccuracyTargets = {1e-3, 1e-6, 1e-9};
// The eps2 of the diagrams: 0 (time-optimal), the one nearest this (saturated arcs on the
// catalogue arms), and the largest (smooth).
inline constexpr double kSaturatedEps2 = 1e-4;

// "method_family" of a record, or its "method" label for records without one.
std::string familyOf(const nlohmann::json& record);
// The families of the records in order of first appearance.
std::vector<std::string> families(const std::vector<nlohmann::json>& records);
// True when some family of the records has more than one variant (a sweep with resolutions).
bool hasResolutions(const std::vector<nlohmann::json>& records);

struct WorkPoint {
  double solve_time_s = 0.0;
  double error = 0.0;  // |ref_error|
  std::string label;
};
// The feasible (recordFeasible) solved/acceptable cases of (problem, family, eps2) with a finite
// ref_error and solve time, in the order of the records.
std::vector<WorkPoint> workPoints(const std::vector<nlohmann::json>& records, const std::string& problem,
                                  const std::string& family, double eps2);

struct TimeToAccuracy {
  double median_time = 0.0;  // NaN when never reached
  int reached = 0;           // eps2 values at which some variant reached the target
  int eps2_count = 0;        // eps2 values of the problem with a reference
};
// For each eps2 with a reference bar (eps2 -> the reference's relative cost error): the least solve
// time among the family's feasible variants whose |ref_error| + bar <= target (certified against
// the reference); the median over the eps2 where the target is reached.
TimeToAccuracy timeToAccuracy(const std::vector<nlohmann::json>& records, const std::string& problem,
                              const std::string& family, const std::map<double, double>& reference_bar,
                              double target);

// The eps2 drawn in the diagrams of a problem (from its sorted list; distinct values).
std::vector<double> workPrecisionEps2(const std::vector<double>& eps2);

// The stored references a run used (references.json of the run folder): problem -> eps2 -> bar.
std::map<std::string, std::map<double, double>> referenceBars(const Run& run);

// The time-to-accuracy table of a run, as the report prints it: {problem: {family: [one entry per
// kAccuracyTargets: {"target", "median_time" (null when never reached), "reached", "eps2_count"}]}}.
nlohmann::json timeToAccuracyTable(const Run& run);

// `tebench report RUN --baseline OLD`: writes RUN/baseline.json, the time-to-accuracy table of the
// earlier run OLD with OLD's provenance (commit, date, elapsed time, command), so that the report
// can show this run's times against it while staying self-contained (OLD's folder is not read
// again). InputError when OLD has no readable results.json.
void writeBaseline(const std::string& run_dir, const std::string& baseline_dir);
// Removes RUN/baseline.json (`--no-baseline`); true when there was one.
bool removeBaseline(const std::string& run_dir);

// Report sections: the stored references used (with their notes), and, for a run with
// resolutions, the work-precision figures and time-to-accuracy tables (with the ratios against
// the baseline run when the folder has a baseline.json).
void writeReferences(std::ostream& md, const Run& run);
void writeWorkPrecision(std::ostream& md, const Run& run, const FigureSet& figs, const std::filesystem::path& figdir);

}  // namespace tebench
