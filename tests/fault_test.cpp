// Fault tests (issue 15, item 11): kill -9 of a worker and of the parent at random moments (seeded)
// during the quick sweep, SIGINT (Ctrl-C, to the whole process group) and SIGTERM (to the parent
// only, as a batch system's cancel does), then resume. After every fault: the files parse, every
// profile a record names exists, results.csv has a row per record of results.json (or one fewer
// after a kill -9 between the two renames), no worker outlives its parent, and the resumed run
// compares equal to an uninterrupted one (`tebench compare`: no regression, no change, no case
// missing); no case that had finished is lost by the resume.
//
// The Release pass runs harness/sweeps/quick.json (every method on two-link-line); the sanitizer
// build, ~10x slower, the same sweep with the fast methods only (tests/testing/test_size.h).
// TEBENCH_FAULT_SEEDS=N runs N seeded kills instead of the default 3 (2 under the sanitizers).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "harness/results.h"
#include "problems/input_error.h"
#include "tests/testing/command.h"
#include "tests/testing/processes.h"
#include "tests/testing/test_size.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::string kTebench = std::string(TEBENCH_BINARY_DIR) + "/harness/tebench";
const std::string kQuick = std::string(TEBENCH_TEST_DATA_DIR) + "/../../harness/sweeps/quick.json";

std::string slurp(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// `tebench run SWEEP --output OUT --no-figures -j 2 EXTRA...` as a child process (its own process
// group when asked, as a shell job is); output to LOG.
pid_t startRun(const std::string& sweep, const fs::path& out, const fs::path& log, bool own_group,
               const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args = {kTebench, "run", sweep, "--output", out.string(), "--no-figures", "-j", "2"};
  args.insert(args.end(), extra.begin(), extra.end());
  std::fflush(nullptr);  // else the child's freopen writes the test's buffered output a second time
  const pid_t pid = ::fork();
  if (pid != 0) return pid;
  if (own_group) ::setpgid(0, 0);
  std::freopen(log.c_str(), "a", stdout);
  ::dup2(::fileno(stdout), STDERR_FILENO);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  ::execv(kTebench.c_str(), argv.data());
  ::_exit(127);
}

int waitExit(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

// The number of cases a run's log announces: "... N cases (...".
int casesOf(const std::string& log) {
  const size_t at = log.find(" cases (");
  if (at == std::string::npos) return 0;
  size_t from = at;
  while (from > 0 && std::isdigit(static_cast<unsigned char>(log[from - 1]))) --from;
  return from == at ? 0 : std::stoi(log.substr(from, at - from));
}

class FaultTest : public ::testing::Test {
 protected:
  // The sweep and its uninterrupted run, shared by the tests of the suite.
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("tebench_fault_test_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    json sw = json::parse(slurp(kQuick));
    if (tebench::testing::kSanitizerBuild) sw["methods"] = {"bangbang", "pmp", "toppra"};
    sweep_ = (root_ / "quick.json").string();
    std::ofstream(sweep_) << sw.dump(2);
    const auto t0 = std::chrono::steady_clock::now();
    const pid_t pid = startRun(sweep_, root_ / "reference", root_ / "reference.log", false);
    reference_code_ = waitExit(pid);
    reference_seconds_ = seconds(t0);
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }

  void SetUp() override {
    ASSERT_TRUE(fs::exists(kTebench)) << kTebench << " missing: build the tebench target first";
    ASSERT_EQ(reference_code_, 0) << slurp(root_ / "reference.log");
  }

  static fs::path reference() { return root_ / "reference" / "quick"; }

  // Everything a reader may rely on at any moment, even right after a kill -9.
  static void expectValidFiles(const fs::path& run, const std::string& when) {
    SCOPED_TRACE(when);
    std::vector<json> recs;
    ASSERT_NO_THROW(recs = tebench::readResults(run.string())) << slurp(run / "results.json");
    for (const json& r : recs) {
      if (!r["profile_file"].is_string()) continue;
      const fs::path prof = run / r["profile_file"].get<std::string>();
      EXPECT_TRUE(json::accept(slurp(prof))) << prof;
    }
    const std::string csv = slurp(run / "results.csv");
    const size_t rows = static_cast<size_t>(std::count(csv.begin(), csv.end(), '\n')) - 1;
    EXPECT_TRUE(rows == recs.size() || rows + 1 == recs.size()) << rows << " rows, " << recs.size() << " records";
    if (fs::exists(run / "provenance.json")) {
      EXPECT_TRUE(json::accept(slurp(run / "provenance.json")));
    }
  }

  // The finished cases of `before` are all in `after`, unchanged (a crashed record is re-run by
  // --retry-failed and may change).
  static void expectKept(const std::vector<json>& before, const fs::path& run) {
    std::map<std::string, json> now;
    for (const json& r : tebench::readResults(run.string())) now[r["key"]] = r;
    for (const json& r : before) {
      if (r["status"] == "crashed" || r["status"] == "timeout") continue;
      ASSERT_TRUE(now.count(r["key"])) << "lost by the resume: " << r.dump();
      for (const char* k : {"status", "cost", "motion_time", "energy", "solve_time_s", "profile_file"})
        EXPECT_EQ(now[r["key"]][k], r[k]) << k << " of " << tebench::caseName(r);
    }
  }

  // The resumed run is the uninterrupted one.
  static void expectSameAsReference(const fs::path& run) {
    EXPECT_EQ(tebench::readResults(run.string()).size(), tebench::readResults(reference().string()).size());
    const auto o =
        tebench::testing::runShell("'" + kTebench + "' compare '" + reference().string() + "' '" + run.string() + "'");
    EXPECT_EQ(o.code, 0) << o.text;
    EXPECT_NE(o.text.find(" 0 regression(s), 0 other change(s)"), std::string::npos) << o.text;
    EXPECT_EQ(o.text.find("only in"), std::string::npos) << o.text;
  }

  // Resumes (retrying a case a killed worker left crashed) and checks the result.
  static void resumeAndCompare(const fs::path& out, const std::string& tag) {
    const fs::path run = out / "quick";
    const std::vector<json> before =
        fs::exists(run / "results.json") ? tebench::readResults(run.string()) : std::vector<json>{};
    const int code = waitExit(startRun(sweep_, out, root_ / (tag + ".resume.log"), false, {"--retry-failed"}));
    ASSERT_EQ(code, 0) << slurp(root_ / (tag + ".resume.log"));
    expectValidFiles(run, tag + " resumed");
    EXPECT_EQ(json::parse(slurp(run / "provenance.json"))["complete"], true);
    expectKept(before, run);
    expectSameAsReference(run);
  }

  static fs::path root_;
  static std::string sweep_;
  static int reference_code_;
  static double reference_seconds_;
};

fs::path FaultTest::root_;
std::string FaultTest::sweep_;
int FaultTest::reference_code_ = -1;
double FaultTest::reference_seconds_ = 0.0;

int seedCount() {
  if (const char* n = std::getenv("TEBENCH_FAULT_SEEDS")) return std::max(1, std::atoi(n));
  return tebench::testing::bySize(3, 2);
}

// Odd seeds kill a worker, even seeds the parent, at a moment drawn from the seed.
TEST_F(FaultTest, KillNineOfAWorkerOrTheParentThenResume) {
  for (int seed = 1; seed <= seedCount(); ++seed) {
    const bool parent = seed % 2 == 0;
    const std::string tag = "seed" + std::to_string(seed) + (parent ? "-parent" : "-worker");
    SCOPED_TRACE(tag + " (rerun: TEBENCH_FAULT_SEEDS=" + std::to_string(seed) + ")");
    std::mt19937 rng(static_cast<unsigned>(seed));
    const double delay = std::uniform_real_distribution<double>(0.05, 0.8)(rng) * reference_seconds_;
    const fs::path out = root_ / tag, run = out / "quick";
    const pid_t pid = startRun(sweep_, out, root_ / (tag + ".log"), false);
    std::this_thread::sleep_for(std::chrono::duration<double>(delay));
    // The victim: a worker of the run (waiting briefly for one between two jobs), or the run.
    std::vector<pid_t> workers;
    for (int i = 0; i < 400 && workers.empty() && tebench::testing::processState(pid) != 'Z'; ++i) {
      workers = tebench::testing::childrenOf(pid);
      if (workers.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    if (parent) {
      ::kill(pid, SIGKILL);  // our child, by its pid
      EXPECT_EQ(waitExit(pid), 128 + SIGKILL);
      // Its workers die with it (PR_SET_PDEATHSIG): none computes on as an orphan.
      for (pid_t w : workers) {
        const auto t0 = std::chrono::steady_clock::now();
        while (tebench::testing::processState(w) != 0 && tebench::testing::processState(w) != 'Z' && seconds(t0) < 5.0)
          std::this_thread::sleep_for(std::chrono::milliseconds(5));
        const char st = tebench::testing::processState(w);
        EXPECT_TRUE(st == 0 || st == 'Z') << "worker " << w << " outlived its parent";
      }
      if (fs::exists(run / "results.json")) expectValidFiles(run, tag + " after the kill");
    } else {
      if (!workers.empty()) ::kill(workers[std::uniform_int_distribution<size_t>(0, workers.size() - 1)(rng)], SIGKILL);
      const int code = waitExit(pid);
      ASSERT_EQ(code, 0) << slurp(root_ / (tag + ".log"));
      expectValidFiles(run, tag + " after the run");
    }
    resumeAndCompare(out, tag);
    std::cout << "[ fault    ] " << tag << ": killed at " << delay << " s of " << reference_seconds_ << " s, "
              << (parent ? "" : std::to_string(workers.size()) + " worker(s) running, ")
              << "resumed run equal to the uninterrupted one\n";
  }
}

// Ctrl-C (SIGINT to the process group: the run and its workers), then SIGTERM to the run alone:
// each stops cleanly (exit 128 + signal, valid files, provenance not complete, no case recorded
// crashed for a worker killed by the same signal, no process left), and the resume completes it.
TEST_F(FaultTest, SigintAndSigtermStopCleanlyThenResume) {
  const fs::path out = root_ / "interrupt", run = out / "quick";
  std::mt19937 rng(7);
  for (const int sig : {SIGINT, SIGTERM}) {
    const std::string tag = sig == SIGINT ? "sigint" : "sigterm";
    SCOPED_TRACE(tag);
    // The moment is drawn as a number of finished cases, k of the run's total (at least 3 left):
    // the signal must find the run under way, its handlers installed and its folder written. A
    // delay drawn from the reference run's time found the run finished in the sanitizer build,
    // whose start-up and load-dependent pace make the time after the first case a poor guide.
    const int total = casesOf(slurp(root_ / "reference.log"));
    ASSERT_GT(total, 0) << slurp(root_ / "reference.log");
    const int k = std::uniform_int_distribution<int>(1, std::max(1, total - 3))(rng);
    const std::string mark = "[" + std::to_string(k) + "/";
    const pid_t pid = startRun(sweep_, out, root_ / (tag + ".log"), true);
    const auto started = std::chrono::steady_clock::now();
    while (slurp(root_ / (tag + ".log")).find(mark) == std::string::npos && seconds(started) < 60.0)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    const double delay = seconds(started);
    const std::vector<pid_t> workers = tebench::testing::childrenOf(pid);
    ASSERT_EQ(::kill(sig == SIGINT ? -pid : pid, sig), 0);  // the group we made, or our child
    const auto t0 = std::chrono::steady_clock::now();
    const int code = waitExit(pid);
    const std::string log = slurp(root_ / (tag + ".log"));
    if (code == 0) {  // finished before the signal came: nothing to check
      std::cout << "[ fault    ] " << tag << ": the run had finished\n";
      continue;
    }
    EXPECT_EQ(code, 128 + sig) << log;
    EXPECT_LT(seconds(t0), 5.0) << "the run did not stop promptly";
    EXPECT_NE(log.find("tebench run: interrupted by signal " + std::to_string(sig)), std::string::npos) << log;
    EXPECT_NE(log.find("run the same command again to resume"), std::string::npos) << log;
    EXPECT_TRUE(tebench::testing::processesWithArgument(out.string()).empty()) << "the run is left";
    for (pid_t w : workers) {
      const char st = tebench::testing::processState(w);
      EXPECT_TRUE(st == 0 || st == 'Z') << "worker " << w << " outlived the run";
    }
    expectValidFiles(run, tag);
    const json prov = json::parse(slurp(run / "provenance.json"));
    EXPECT_EQ(prov["complete"], false);
    EXPECT_NE(prov["notes"].dump().find("interrupted by signal " + std::to_string(sig)), std::string::npos)
        << prov["notes"];
    for (const json& r : tebench::readResults(run.string()))
      EXPECT_NE(r["status"], "crashed") << "a worker stopped by the signal was recorded crashed: " << r.dump();
    std::cout << "[ fault    ] " << tag << " after case " << k << " of " << total << " (" << delay << " s): stopped with "
              << tebench::readResults(run.string()).size() << " case(s) kept\n";
  }
  resumeAndCompare(out, "interrupt");
}

}  // namespace
