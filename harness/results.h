// Reading and writing a run's results (results.json, results.csv), atomically.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace tebench {

// Cases whose max_torque_violation (relative to the limit) exceeds this do not count as the best
// cost of their (problem, eps2). Transcriptions enforce the torque bounds at their nodes only, and
// the evaluator, resampling between the nodes, measures relative violations of a few 1e-3 on the
// reference run's default grids (ipopt 3e-3, pmp 1.6e-3 on two-link-line): those are the
// discretisation's and must not hand the "best" to a coarser feasible grid. A profile that
// violates a limit by more than 1% would otherwise look cheaper than every honest one.
inline constexpr double kBestCostMaxViolation = 1e-2;

// The CSV columns, in order: the columns of harness/metrics_table.h marked csv.
const std::vector<std::string>& csvColumns();

// Sets "gap" (cost / best - 1, null without a cost) and "best_cost" of every record from the
// best feasible cost among solved/acceptable records of the same (problem, eps2).
void computeGaps(std::vector<nlohmann::json>& records);

// Writes text to file through a temporary file in the same folder and a rename, so readers see
// either the old or the new content. Throws InputError naming the file on failure.
void writeFileAtomic(const std::string& file, const std::string& text);

// results.json (an array, one record per line) and results.csv into dir.
void writeResults(const std::string& dir, const std::vector<nlohmann::json>& records);
// The records of dir/results.json (or of a results.json file). Throws InputError.
std::vector<nlohmann::json> readResults(const std::string& dir_or_file);

// "problem / method / eps2" for messages, and a file-name-safe form of it.
std::string caseName(const nlohmann::json& record);
std::string caseSlug(const nlohmann::json& record);
std::string fileSafe(std::string text);     // characters other than [A-Za-z0-9._-] become '_'
bool isSuccess(const std::string& status);  // solved or acceptable

}  // namespace tebench
