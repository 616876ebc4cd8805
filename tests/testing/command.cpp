#include "tests/testing/command.h"

#include <sys/wait.h>

#include <cstdio>

namespace tebench::testing {

CommandOutput runShell(const std::string& command) {
  CommandOutput o;
  FILE* f = ::popen((command + " 2>&1").c_str(), "r");
  if (f == nullptr) return o;
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) o.text.append(buf, n);
  const int st = ::pclose(f);
  o.code = WIFEXITED(st) ? WEXITSTATUS(st) : WIFSIGNALED(st) ? 128 + WTERMSIG(st) : -1;
  return o;
}

}  // namespace tebench::testing
