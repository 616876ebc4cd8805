// What a run was made with: provenance.json (see docs/harness.md).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace tebench {

// git commit and dirty flag of the source tree, compiler and flags, library versions, CPU model
// and core count, date (UTC), and whatever the caller adds (sweep, command line).
nlohmann::json collectProvenance();
// The 1-minute load average (/proc/loadavg; null where there is none): how busy the machine was,
// which the solve times of a run depend on.
nlohmann::json loadAverage();
// Hash of the running executable's content (/proc/self/exe): part of every case's resume key.
const std::string& binaryHash();
// Path of the running executable.
std::string selfExecutable();
// Output of a shell command (stdout, trailing newline removed); "" when it fails.
std::string commandOutput(const std::string& command);

}  // namespace tebench
