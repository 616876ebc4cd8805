// `tebench merge RUN... --output DIR`: one run folder from the shards of a sweep (`tebench run
// --shard K/N`), as if the sweep had run at once (docs/cluster.md).
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace tebench {

struct MergeOptions {
  std::string output_root = "results";  // the merged run goes to <output_root>/<sweep name>/
  bool figures = true;                  // render figures and write report.md
  std::string command_line;             // recorded in provenance.json
};

// Checks that the shard folders come from the same sweep file content, the same problem files and
// the same build (binary hash), and that together they hold every case of the sweep exactly once;
// else throws InputError naming the folder and the field, or listing the missing and duplicated
// cases. Then writes results, profiles, references, provenance (with the shards under
// "merged_from"), figures and report.md. Returns 0.
int runMerge(const std::vector<std::string>& runs, const MergeOptions& options, std::ostream& out);

}  // namespace tebench
