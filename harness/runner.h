// `tebench run`: works through a sweep in worker processes (see docs/harness.md).
#pragma once

#include <iosfwd>
#include <string>

#include "harness/sweep.h"

namespace tebench {

struct RunOptions {
  std::string output_root = "results";  // results go to <output_root>/<sweep name>/
  int jobs = 0;                         // worker processes at once; 0: the number of cores
  bool force = false;                   // re-run cases even when their inputs are unchanged
  bool figures = true;                  // render figures (needs gnuplot) and write report.md
  std::string command_line;             // recorded in provenance.json
  std::string sweep_file;               // for messages
};

// Checks that <output_root>/<name> can be created and written; throws InputError naming the
// option and the folder. Writes nothing.
void checkOutputWritable(const std::string& output_root, const std::string& name);

// Runs the sweep. Returns 0 when every case has a record (whatever its status). Throws
// InputError on bad input before anything is written.
int runSweep(const Sweep& sweep, const RunOptions& options, std::ostream& out);

}  // namespace tebench
