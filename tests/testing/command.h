#pragma once
// Running the command line from tests: one shell command, stderr merged into stdout.
#include <string>

namespace tebench::testing {

struct CommandOutput {
  int code = -1;     // exit status; 128 + signal number when killed; -1 when it could not start
  std::string text;  // stdout and stderr
};

CommandOutput runShell(const std::string& command);

}  // namespace tebench::testing
