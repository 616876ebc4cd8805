// Reading and writing a run's results (results.json, results.csv), atomically.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace tebench {

// The CSV columns, in order: the columns of harness/metrics_table.h marked csv.
const std::vector<std::string>& csvColumns();

// Sets "feasible" of every record for the tolerance (setFeasible, harness/record.h).
void markFeasible(std::vector<nlohmann::json>& records, double feasibility_tolerance);
// The record is solved/acceptable, has a cost and is feasible (its "feasible" is true): the cases
// every ranking counts.
bool isFeasibleSuccess(const nlohmann::json& record);

// Sets "best_cost" of every record to the lowest cost among the feasible solved/acceptable records
// of the same (problem, eps2) (isFeasibleSuccess; reads "feasible", see markFeasible), and "gap"
// (cost / best_cost - 1) of every solved/acceptable record with a cost, infeasible ones included:
// their gap may be negative (a cost below the best feasible one), and no ranking counts them.
void computeGaps(std::vector<nlohmann::json>& records);

// Writes text to file through a temporary file in the same folder and a rename, so readers see
// either the old or the new content. Throws InputError naming the file on failure.
void writeFileAtomic(const std::string& file, const std::string& text);

// results.json (an array, one record per line) and results.csv into dir.
void writeResults(const std::string& dir, const std::vector<nlohmann::json>& records);
// The records of dir/results.json (or of a results.json file). Throws InputError.
std::vector<nlohmann::json> readResults(const std::string& dir_or_file);

// "problem / method / eps2" for messages, and a file-name-safe form of it, distinct for distinct
// cases (the sanitised text, with a hash of the exact triple appended unless problem and method
// are plain names without "__").
std::string caseName(const nlohmann::json& record);
std::string caseSlug(const nlohmann::json& record);
// A file-name-safe form of a name, distinct for distinct names: a name of [A-Za-z0-9._-] stays as
// it is; any other (and one ending like "-h<8 hex digits>") has the other characters replaced by
// '_' and "-h" plus 8 hex digits of its hash appended ("pm x" -> "pm_x-h1c0a...", "pm_x" stays).
std::string fileSafe(std::string text);
bool isSuccess(const std::string& status);  // solved or acceptable

}  // namespace tebench
