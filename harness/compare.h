// `tebench compare RUN_A RUN_B`: case-by-case comparison of two runs (see docs/harness.md).
#pragma once

#include <iosfwd>
#include <map>
#include <string>

namespace tebench {

struct CompareOptions {
  // Tolerances by column name, overriding the defaults of harness/metrics_table.cpp (each column
  // with a compare rule; `tebench compare` sets them from the rule's option, e.g. --cost-rtol).
  std::map<std::string, double> tolerance;
  // Fail on any change beyond tolerance, improvements included (for committed expectations).
  bool strict = false;
  // Cases of RUN_A whose method does not appear in RUN_B at all are reported, not failed (a
  // build without that method).
  bool allow_missing_methods = false;
  // Every case line (regressions and changes); otherwise the summary table, the settings that
  // differ and at most 20 regressions.
  bool verbose = false;
};

// Returns 0 when RUN_B has every case of RUN_A with no regression, 1 otherwise. RUN_A/RUN_B are
// run folders or results.json files. Throws InputError when a run cannot be read.
int runCompare(const std::string& run_a, const std::string& run_b, const CompareOptions& options, std::ostream& out);

}  // namespace tebench
