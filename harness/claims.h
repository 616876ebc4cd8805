// The paper's claims as data (harness/claims/*.json, docs/harness.md): each claim states what was
// published, where, and which problems (or method families) it concerns; the report checks each
// against the run, only on the problems it concerns. Internal to the harness.
#pragma once

#include <iosfwd>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "harness/report_run.h"

namespace tebench {

struct Claim {
  std::string id, kind, statement, source;
  std::vector<std::string> problems;  // the problems it concerns; empty with all_problems
  bool all_problems = false;
  nlohmann::json params;  // the claim's own values (published numbers, eps2, verdict thresholds)
  bool concerns(const std::string& problem) const;
};

struct ClaimSet {
  std::string paper, reference, file;
  std::vector<Claim> claims;
};

// The claims file: $TEBENCH_CLAIMS, else the one compiled in (harness/claims/shiller1996.json).
std::string claimsFile();
// Reads and checks a claims file; throws InputError naming the file, the field and the value.
ClaimSet loadClaims(const std::string& file);

// The section "The paper's claims and this run" of report.md. ranked: per problem, the methods
// best first (rankMethods); each per-problem claim is checked on the best-ranked method.
void writeClaims(std::ostream& md, const Run& run, const ClaimSet& claims,
                 const std::map<std::string, std::vector<std::string>>& ranked);

}  // namespace tebench
