// `tebench compare RUN_A RUN_B`: case-by-case comparison of two runs (see docs/harness.md).
#pragma once

#include <iosfwd>
#include <string>

namespace tebench {

struct CompareOptions {
  // Relative tolerances, |b - a| <= rtol * max(|a|, tiny). The defaults allow for a different
  // machine (BLAS, compiler) re-running converged methods (tolerances ~1e-8) and for the
  // evaluator's own resampling error, which is identical for identical profiles.
  double cost_rtol = 1e-4;
  double time_rtol = 1e-4;
  double energy_rtol = 1e-3;  // energy is the small term of the cost at small eps2: looser
  // Absolute increase of the relative torque violation that counts as a regression.
  double violation_atol = 1e-4;
  // Fail on any change beyond tolerance, improvements included (for committed expectations).
  bool strict = false;
  // Cases of RUN_A whose method does not appear in RUN_B at all are reported, not failed (a
  // build without that method).
  bool allow_missing_methods = false;
};

// Returns 0 when RUN_B has every case of RUN_A with no regression, 1 otherwise. RUN_A/RUN_B are
// run folders or results.json files. Throws InputError when a run cannot be read.
int runCompare(const std::string& run_a, const std::string& run_b, const CompareOptions& options, std::ostream& out);

}  // namespace tebench
