// The Markdown tables of report.md: methods at a glance, one table per problem (with its
// figures), the failures and the provenance. Internal to the harness.
#pragma once

#include <filesystem>
#include <iosfwd>

#include "harness/report_figures.h"
#include "harness/report_run.h"

namespace tebench {

void writeMethodsSummary(std::ostream& md, const Run& run);
void writeProblemTables(std::ostream& md, const Run& run, const FigureSet& figs, const std::filesystem::path& figdir);
void writeFailures(std::ostream& md, const Run& run, const FigureSet& figs);
void writeProvenance(std::ostream& md, const Run& run);

}  // namespace tebench
