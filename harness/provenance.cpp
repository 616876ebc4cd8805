#include "harness/provenance.h"

#include <Eigen/Core>
#include <array>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <thread>
#include <vector>

#include "harness/sweep.h"

#ifndef TEBENCH_COMPILER
#define TEBENCH_COMPILER "unknown"
#endif
#ifndef TEBENCH_CXX_FLAGS
#define TEBENCH_CXX_FLAGS "unknown"
#endif
#ifndef TEBENCH_SOURCE_DIR
#define TEBENCH_SOURCE_DIR "."
#endif
#ifndef TEBENCH_IPOPT_VERSION
#define TEBENCH_IPOPT_VERSION "unknown"
#endif
#ifndef TEBENCH_NLOPT_VERSION
#define TEBENCH_NLOPT_VERSION "unknown"
#endif
#ifndef TEBENCH_SUNDIALS_VERSION
#define TEBENCH_SUNDIALS_VERSION "unknown"
#endif
#ifndef TEBENCH_VERSION
#define TEBENCH_VERSION "unknown"
#endif
#ifndef TEBENCH_BUILD_TYPE
#define TEBENCH_BUILD_TYPE "unknown"
#endif

namespace tebench {

std::string commandOutput(const std::string& command) {
  std::string out;
  FILE* p = ::popen((command + " 2>/dev/null").c_str(), "r");
  if (p == nullptr) return "";
  std::array<char, 4096> buf{};
  size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
  if (::pclose(p) != 0) return "";
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

std::string selfExecutable() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("tebench") : p.string();
}

const std::string& binaryHash() {
  // Read in 1 MiB pieces: the sanitizer build's executable is ~100 MB.
  static const std::string h = [] {
    std::ifstream in(selfExecutable(), std::ios::binary);
    if (!in) return std::string("unknown");
    std::vector<char> buf(1 << 20);
    unsigned long long x = kFnv1aBasis;
    while (in) {
      in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
      x = fnv1aUpdate(x, buf.data(), static_cast<size_t>(in.gcount()));
    }
    return in.bad() ? std::string("unknown") : fnv1aHex(x);
  }();
  return h;
}

nlohmann::json collectProvenance() {
  nlohmann::json p;
  const std::string src = TEBENCH_SOURCE_DIR;
  const std::string commit = commandOutput("git -C '" + src + "' rev-parse HEAD");
  p["git_commit"] = commit.empty() ? nlohmann::json() : nlohmann::json(commit);
  if (!commit.empty()) {
    // Dirty: tracked files changed outside results/ (untracked files do not count, and neither do
    // the committed reference results that this very run may be rewriting).
    const std::string st =
        commandOutput("git -C '" + src + "' status --porcelain --untracked-files=no -- . ':(exclude)results'");
    p["git_dirty"] = !st.empty();
  } else {
    p["git_dirty"] = nullptr;
  }
  p["tebench_version"] = TEBENCH_VERSION;
  p["binary_hash"] = binaryHash();
  p["compiler"] = TEBENCH_COMPILER;
  std::string flags = TEBENCH_CXX_FLAGS;
  flags.erase(0, flags.find_first_not_of(' '));
  p["cxx_flags"] = flags;
  p["build_type"] = TEBENCH_BUILD_TYPE;
  p["versions"] = {{"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
                                 std::to_string(EIGEN_MINOR_VERSION)},
                   {"ipopt", TEBENCH_IPOPT_VERSION},
                   {"nlopt", TEBENCH_NLOPT_VERSION},
                   {"sundials", TEBENCH_SUNDIALS_VERSION},
                   {"nlohmann_json", std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." +
                                         std::to_string(NLOHMANN_JSON_VERSION_MINOR) + "." +
                                         std::to_string(NLOHMANN_JSON_VERSION_PATCH)},
                   {"gnuplot", commandOutput("gnuplot --version")}};
  std::string cpu;
  std::ifstream info("/proc/cpuinfo");
  for (std::string line; std::getline(info, line);) {
    if (line.rfind("model name", 0) == 0) {
      cpu = line.substr(line.find(':') + 1);
      cpu.erase(0, cpu.find_first_not_of(' '));
      break;
    }
  }
  p["cpu"] = cpu.empty() ? nlohmann::json() : nlohmann::json(cpu);
  p["cores"] = std::thread::hardware_concurrency();
  const std::string os = commandOutput("uname -srm");
  p["os"] = os;
  std::time_t now = std::time(nullptr);
  char date[64];
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  p["date"] = date;
  return p;
}

nlohmann::json loadAverage() {
  std::ifstream f("/proc/loadavg");
  double one_minute = 0.0;
  if (f >> one_minute) return one_minute;
  return nullptr;
}

}  // namespace tebench
