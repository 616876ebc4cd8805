// One case's result as a JSON record: the keys every output (solve --json, results.json,
// results.csv) shares.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "harness/evaluator.h"
#include "methods/common/solution.h"

namespace tebench {

// Keys: problem, method, eps2, status, message, every column of harness/metrics_table.h with a
// value (the evaluator's metrics and the method's claims) and details (numbers and text; series
// are omitted). Metrics are null when the solution has no profile.
nlohmann::json caseRecord(const std::string& problem, const std::string& method, double eps2, const Solution& solution,
                          const Metrics& metrics);

// The profile for figures, small: the evaluator's resampled trajectory on `points` uniform
// intervals in s (keys s, sdot, t, tau = one array per joint), the method's detail series and its
// typed multipliers (name, joint, side, axis "t" or "s", x, value) and switching points, each
// series decimated to at most points + 1 values by a uniform stride that keeps the last value.
nlohmann::json profileRecord(const PathProblem& problem, const Solution& solution, int points);

// A number or null when it is not finite (JSON has no NaN).
nlohmann::json numberOrNull(double x);

}  // namespace tebench
