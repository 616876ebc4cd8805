// The tebench command line (list, check, solve, run, report, compare) as a function: tebench's
// main() calls it; a test binary registers extra methods first (tests/testing/).
#pragma once

namespace tebench {

// Parses argv and runs the subcommand; returns the process exit code (docs in README.md).
int tebenchMain(int argc, char** argv);

}  // namespace tebench
