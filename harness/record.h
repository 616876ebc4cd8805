// One case's result as a JSON record: the keys every output (solve --json, results.json,
// results.csv) shares.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "harness/evaluator.h"
#include "harness/sweep.h"
#include "methods/common/solution.h"

namespace tebench {

// Keys: problem, method, eps2, status, message, every column of harness/metrics_table.h with a
// value (the evaluator's metrics and the method's claims) and details (numbers and text; series
// are omitted). Metrics are null when the solution has no profile.
// "feasible" is set for `feasibility_tolerance` (the sweep runner resets it for the sweep's).
nlohmann::json caseRecord(const std::string& problem, const std::string& method, double eps2, const Solution& solution,
                          const Metrics& metrics, double feasibility_tolerance = kDefaultFeasibilityTolerance);

// The profile for figures, small: the evaluator's resampled trajectory on `points` uniform
// intervals in s (keys s, sdot, t, tau = one array per joint), the method's detail series and its
// typed multipliers (name, joint, side, axis "t" or "s", x, value) and switching points, each
// series decimated to at most points + 1 values by a uniform stride that keeps the last value.
nlohmann::json profileRecord(const PathProblem& problem, const Solution& solution, int points);

// The record's "feasible" value for that tolerance: true when both violations are numbers at most
// the tolerance, false when either exceeds it, null when the record has no torque violation (no
// profile). A record without max_velocity_violation (no joint velocity limits) is judged by its
// torque violation alone.
nlohmann::json feasibleFlag(const nlohmann::json& record, double tolerance);
// Sets record["feasible"] = feasibleFlag(record, tolerance).
void setFeasible(nlohmann::json& record, double tolerance);

// A number or null when it is not finite (JSON has no NaN).
nlohmann::json numberOrNull(double x);

}  // namespace tebench
