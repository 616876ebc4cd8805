// Figures (gnuplot, headless PNG) and report.md of a run folder (see docs/harness.md).
#pragma once

#include <iosfwd>
#include <string>

namespace tebench {

// Reads <dir>/results.json, provenance.json and profiles/, writes figures/*.png (when gnuplot is
// available) and report.md. Returns a note for the user ("" when everything was written), e.g.
// that gnuplot is missing and the figures were skipped.
std::string writeFiguresAndReport(const std::string& dir, std::ostream& log);

}  // namespace tebench
