#include "harness/report.h"

namespace tebench {
std::string writeFiguresAndReport(const std::string&, std::ostream&) { return "report: not yet"; }
}  // namespace tebench
