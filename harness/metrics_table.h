// The one table of result columns: every key of a case record (results.json) and every column of
// results.csv, with its unit, meaning, better direction, the tolerance `tebench compare` applies
// and how its value is obtained. The records, the CSV/JSON writers, `compare`, the report, the
// column reference docs/results-format.md and the tests all read this table.
//
// Adding a metric: one entry in kColumns (metrics_table.cpp) plus its computation (a field of
// Metrics filled by the evaluator, or of Solution). See docs/architecture.md.
#pragma once

#include <string>
#include <vector>

#include "harness/evaluator.h"
#include "methods/common/solution.h"

namespace tebench {

// Who sets a column's value.
enum class ColumnOrigin {
  kCase,       // identifies the case or its inputs (problem, method, eps2, options, key, ...)
  kEvaluator,  // measured by the shared evaluator on the method's profile (harness/evaluator.h)
  kMethod,     // reported by the method itself (its claims, iterations, solve time, details)
  kHarness,    // computed by the harness (feasible; over all records of a run: gap, best_cost)
  kTracking,   // the closed-loop simulation of the profile (harness/tracking.h); null unless requested
};

enum class Better { kLower, kHigher, kNeither };

// How `tebench compare` treats a column of two cases solved in both runs.
struct CompareRule {
  // kFlag: a true/false column (no tolerance); a change away from the better value is worse.
  enum class Kind { kNone, kRelative, kAbsolute, kFlag };
  Kind kind = Kind::kNone;
  double tolerance = 0.0;  // |b - a| <= tolerance (absolute) or tolerance * |a| (relative)
  // A change in the worse direction beyond the tolerance is a regression (exit 1). Otherwise, and
  // for Better::kNeither, a change is reported and fails only with --strict.
  bool worse_fails = false;
  // A change in the better direction beyond the tolerance is reported (and fails with --strict).
  bool report_better = true;
  const char* option = "";  // the `tebench compare` option that overrides the tolerance, e.g. "--cost-rtol"
};

struct ResultColumn {
  const char* name;
  const char* unit;  // "" for dimensionless or text
  const char* meaning;
  ColumnOrigin origin;
  Better better = Better::kNeither;
  CompareRule compare{};
  bool csv = true;       // a column of results.csv (else results.json only)
  bool integer = false;  // written as an integer; -1 when not reported
  // For kEvaluator and kMethod number columns: the value of a case (NaN: not available, written
  // as null). nullptr for columns set elsewhere (case identity, harness, details).
  double (*value)(const Metrics&, const Solution&) = nullptr;
};

// Every column, in results.csv order (the JSON-only columns last).
const std::vector<ResultColumn>& resultColumns();
// The column of that name, or nullptr.
const ResultColumn* findColumn(const std::string& name);
// The column of that name; throws std::logic_error naming it when the table has none (a caller
// reading a key that no record has is a programming error).
const ResultColumn& column(const std::string& name);

// "lower", "higher", "–"; "relative 1e-4", "absolute 1e-4", "–"; for the column reference.
std::string toString(Better b);
std::string describe(const CompareRule& rule);
// The Markdown table of docs/results-format.md (between its markers), generated from the table.
std::string columnReferenceMarkdown();

}  // namespace tebench
