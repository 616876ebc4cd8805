// The figures of a run (gnuplot scripts, their data and, when gnuplot is installed, the PNGs):
// phase plane, torques with the bound multipliers, trade-off, solver and performance profile.
// See docs/harness.md. Internal to the harness.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "harness/report_run.h"

namespace tebench {

struct FigureSet {
  std::map<std::string, std::vector<Figure>> by_problem;
  std::vector<Figure> global;
  // Per problem: the work-precision diagrams (runs with resolutions only; work_precision.h).
  std::map<std::string, std::vector<Figure>> work_precision;
  std::vector<std::string> notes;  // gnuplot errors and warnings
  bool gnuplot = false;            // the PNGs were rendered
};

// Rewrites figdir whole. ranked: per problem, the methods best first (rankMethods).
FigureSet writeFigures(const Run& run, const std::map<std::string, std::vector<std::string>>& ranked,
                       const std::filesystem::path& figdir);

}  // namespace tebench
