// Reliability (issue 15): the probe's findings on mutated problem and sweep files, option values
// and special files, each kept fixed. Bad input is an InputError naming the file, field and value
// (exit code 2 on the command line), never a crash or a hang; a time limit holds inside a CVODE
// integration.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "harness/registry.h"
#include "harness/results.h"
#include "harness/sweep.h"
#include "methods/common/cvode_integrator.h"
#include "methods/common/options.h"
#include "problems/input_file.h"
#include "problems/paths.h"
#include "problems/planar2r.h"
#include "problems/problem_file.h"
#include "tests/testing/command.h"
#include "tests/testing/problem_text.h"

namespace tebench {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kPointMass = R"({
  "name": "pm",
  "robot": {"type": "point_mass", "mass": 2.0, "gravity_force": 0.0},
  "path": {"type": "joint_line", "start": [0.0], "end": [1.5]},
  "limits": {"torque_max": [10.0]},
  "eps2": [0, 0.001]
})";

const std::string kTipLine = R"({
  "name": "tl",
  "robot": {"type": "planar2r", "link_lengths": [1.0, 1.0], "com_distances": [0.5, 0.5],
            "masses": [1.0, 1.0], "inertias": [0.08, 0.08]},
  "path": {"type": "planar2r_line", "start": [1.6, 0.4], "end": [0.4, 1.6], "elbow": "up"},
  "limits": {"torque_max": [40.0, 20.0]}
})";

using testing::errorOf;
using testing::replaced;

void expectError(const std::string& label, const std::string& text, const std::vector<std::string>& words) {
  const std::string msg = errorOf(text);
  EXPECT_FALSE(msg.empty()) << label << ": accepted";
  for (const auto& w : words)
    EXPECT_NE(msg.find(w), std::string::npos) << label << ": '" << msg << "' lacks '" << w << "'";
}

using CliRun = testing::CommandOutput;

CliRun runCli(const std::string& args, const std::string& env = "") {
  return testing::runShell(env + " '" + std::string(TEBENCH_BINARY_DIR) + "/harness/tebench' " + args);
}

class Robustness : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ =
        fs::temp_directory_path() / ("tebench_robust_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  fs::path dir_;
};

// The line of `out` that starts with `start` ("" if none).
std::string lineOf(const std::string& out, const std::string& start) {
  const auto at = out.find("\n" + start);
  if (at == std::string::npos) return "";
  return out.substr(at + 1, out.find('\n', at + 1) - at - 1);
}

std::string nested(int depth) {
  return std::string(static_cast<size_t>(depth), '[') + std::string(static_cast<size_t>(depth), ']');
}

// 1: a deeply nested value used to overflow the stack while the message printed it (exit 139).
TEST_F(Robustness, DeepNestingIsRefusedNotACrash) {
  const std::string deep = "{\"name\": \"x\", \"robot\": " + nested(200000) + "}";
  expectError("deep problem", deep, {"bad.json", "field 'robot[0][0]", "nested deeper than 64"});
  const std::string f = write("deep.json", deep);
  CliRun r = runCli("check '" + f + "'");
  EXPECT_EQ(r.code, 2) << r.text.substr(0, 500);
  EXPECT_LT(r.text.size(), 1000u);
  // A sweep file, and `list` with such a file in the catalogue.
  const std::string sw = write("sw.json", "{\"name\": \"s\", \"problems\": " + nested(100000) + "}");
  r = runCli("run '" + sw + "' --output '" + (dir_ / "out").string() + "'");
  EXPECT_EQ(r.code, 2) << r.text.substr(0, 500);
  EXPECT_NE(r.text.find("nested deeper"), std::string::npos) << r.text.substr(0, 500);
  fs::create_directories(dir_ / "cat");
  std::ofstream(dir_ / "cat" / "deep.json") << deep;
  std::ofstream(dir_ / "cat" / "pm.json") << kPointMass;
  r = runCli("list", "TEBENCH_CATALOGUE='" + (dir_ / "cat").string() + "'");
  EXPECT_EQ(r.code, 0) << r.text.substr(0, 500);
  EXPECT_NE(lineOf(r.text, "  deep ").find("INVALID"), std::string::npos) << r.text.substr(0, 800);
  EXPECT_NE(lineOf(r.text, "  pm ").find("point_mass"), std::string::npos) << r.text.substr(0, 800);
  // The limit is 64 levels: 64 pass the parser (and fail later as a wrong type), 65 do not.
  EXPECT_EQ(errorOf("{\"name\": \"x\", \"robot\": " + nested(63) + "}").find("nested"), std::string::npos);
  EXPECT_NE(errorOf("{\"name\": \"x\", \"robot\": " + nested(64) + "}").find("nested"), std::string::npos);
}

// 1, 7: a rejected value is echoed in at most ~200 characters.
TEST(RobustnessEcho, LongValuesAreCut) {
  const std::string big(1 << 20, 'x');
  const std::string msg = errorOf(replaced(kPointMass, "\"mass\": 2.0", "\"mass\": \"" + big + "\""));
  EXPECT_NE(msg.find("robot.mass"), std::string::npos) << msg.substr(0, 300);
  EXPECT_NE(msg.find("(1048576 characters)"), std::string::npos) << msg.substr(0, 300);
  EXPECT_LT(msg.size(), 500u);
  EXPECT_LT(shortJson(json::array({big, big})).size(), 260u);
  EXPECT_EQ(shortJson(json(2.5)), "2.5");
}

// 5: duplicate keys (last wins in nlohmann) are refused in problem and sweep files.
TEST_F(Robustness, DuplicateKeysAreRefused) {
  expectError("problem", replaced(kPointMass, "\"mass\": 2.0", "\"mass\": 2.0, \"mass\": 3.0"),
              {"bad.json", "robot.mass", "twice"});
  expectError("top level", replaced(kPointMass, "\"name\": \"pm\"", "\"name\": \"pm\", \"name\": \"pm\""),
              {"field 'name'", "twice"});
  const std::string sw = write("dup.json", R"({"name": "s", "name": "t", "problems": ["point-mass"]})");
  try {
    loadSweep(sw);
    ADD_FAILURE() << "duplicate key accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(sw + ": field 'name'"), std::string::npos) << e.what();
  }
}

// 6: a number beyond double range was an internal error (exit 4).
TEST_F(Robustness, NumberBeyondDoubleRangeNamesTheField) {
  const std::string t = replaced(kTipLine, "[40.0, 20.0]", "[40.0, 1e999]");
  expectError("1e999", t, {"bad.json", "limits.torque_max[1]", "1e999"});
  const CliRun r = runCli("check '" + write("big.json", t) + "'");
  EXPECT_EQ(r.code, 2) << r.text;
  EXPECT_NE(r.text.find("limits.torque_max[1]"), std::string::npos) << r.text;
}

// 5: eps2 strings are numbers in JSON's notation only.
TEST(RobustnessNumbers, StrictNumberStrings) {
  double x = -1.0;
  for (const char* good : {"0", "1e-3", "-2.5E+2", "0.001"}) EXPECT_TRUE(parseStrictNumber(good, &x)) << good;
  EXPECT_TRUE(parseStrictNumber("1e-3", &x));
  EXPECT_EQ(x, 1e-3);
  for (const char* bad : {"0x10", "1e-400", "1e999", "inf", "nan", " 1", "1 ", "", "+1", ".5", "1e-310", "01"})
    EXPECT_FALSE(parseStrictNumber(bad, &x)) << bad;
}

TEST_F(Robustness, SweepValuesAreCheckedStrictly) {
  auto sweepError = [&](const json& j) -> std::string {
    try {
      loadSweep(write("s.json", j.dump()));
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  const json base = {{"name", "s"}, {"problems", {"point-mass"}}, {"methods", {"bangbang"}}};
  EXPECT_EQ(sweepError(base), "");
  for (const char* e : {"0x10", "1e-400"}) {
    json j = base;
    j["eps2"] = {e};
    EXPECT_NE(sweepError(j).find("eps2[0]: '" + std::string(e) + "' is not a number"), std::string::npos)
        << sweepError(j);
  }
  for (double t : {1e308, 1e7, 0.001}) {
    json j = base;
    j["time_limit_s"] = t;
    EXPECT_NE(sweepError(j).find("time_limit_s"), std::string::npos) << t;
  }
  json j = base;
  j["time_limit_s"] = 1e6;
  EXPECT_EQ(sweepError(j), "");
  j = base;
  j["name"] = std::string(300, 'a');
  EXPECT_NE(sweepError(j).find("use 1 to 100"), std::string::npos);
  j = base;
  j["methods"] = {{{"method", "bangbang"}, {"label", std::string(300, 'b')}}};
  EXPECT_NE(sweepError(j).find("label"), std::string::npos);
  j = base;
  j["eps2"] = {1e300};
  EXPECT_NE(sweepError(j).find("above the accepted 1e+06"), std::string::npos) << sweepError(j);
}

// The committed sweeps and the catalogue still load under the stricter rules.
TEST(RobustnessSweeps, CommittedSweepsAndCatalogueLoad) {
  for (const auto& e : fs::directory_iterator(fs::path(TEBENCH_TEST_DATA_DIR) / ".." / ".." / "harness" / "sweeps")) {
    EXPECT_NO_THROW(loadSweep(e.path().string())) << e.path();
  }
  for (const auto& name : catalogueNames()) EXPECT_NO_THROW(loadProblem(name)) << name;
}

// 5, 4: validation gaps and absurd magnitudes get an InputError at load (docs/problem-format.md).
TEST(RobustnessValidation, AbsurdProblemsAreRefusedAtLoad) {
  const std::string g = kPointMass;
  expectError("gravity beyond the limits", replaced(g, "\"gravity_force\": 0.0", "\"gravity_force\": 1000"),
              {"cannot leave s = 0", "static torque g = 1000"});
  expectError("positive torque_min",
              replaced(g, "\"torque_max\": [10.0]", "\"torque_max\": [10.0], \"torque_min\": [1.0]"),
              {"cannot stop at s_f"});
  // With gravity a positive torque_min can be fine: the motor always pushes against it.
  EXPECT_EQ(errorOf(replaced(replaced(g, "\"gravity_force\": 0.0", "\"gravity_force\": 5"), "\"torque_max\": [10.0]",
                             "\"torque_max\": [10.0], \"torque_min\": [1.0]")),
            "");
  expectError("mass 1e-308", replaced(g, "\"mass\": 2.0", "\"mass\": 1e-308"), {"robot.mass", "1e-308", ">= 1e-09"});
  expectError("huge coordinate", replaced(g, "\"end\": [1.5]", "\"end\": [1e300]"), {"path.end[0]", "1e+300", "1e+09"});
  expectError("tiny torque range", replaced(kTipLine, "[40.0, 20.0]", "[40.0, 1e-250]"),
              {"limits.torque_min[1]", "below the accepted 1e-09"});
  expectError("torque ranges 4e9 apart", replaced(kTipLine, "[40.0, 20.0]", "[40.0, 1e-8]"),
              {"limits.torque_max[1]", "differ by more than the accepted factor 1e+06"});
  EXPECT_EQ(errorOf(replaced(kTipLine, "[40.0, 20.0]", "[40.0, 4e-5]")), "");
  expectError("velocity 1e-12", replaced(kTipLine, "[40.0, 20.0]}", "[40.0, 20.0], \"velocity_max\": [1e-12, 1]}"),
              {"limits.velocity_max[0]", "1e-12"});
  expectError("eps2 1e300", replaced(g, "[0, 0.001]", "[0, 1e300]"), {"eps2[1]", "1e+300", "1e+09"});
  expectError("eps2 1e7", replaced(g, "[0, 0.001]", "[0, 1e7]"), {"eps2[1]", "1e+07", "above the accepted 1e+06"});
  expectError("1e-15 m tip line", replaced(kTipLine, "\"end\": [0.4, 1.6]", "\"end\": [1.6, 0.4000000000000011]"),
              {"field 'path'", "below the accepted 1e-06", "degenerate"});
  expectError("1e-7 joint line", replaced(g, "\"end\": [1.5]", "\"end\": [1e-7]"), {"field 'path'", "s_f = 1e-07"});
  expectError("long name", replaced(g, "\"name\": \"pm\"", "\"name\": \"" + std::string(300, 'n') + "\""),
              {"field 'name'", "1 to 100 characters"});
  // The accepted eps2 bound follows the torque scale: 1e8 / 10^2 for the point mass.
  const PathProblem pm = parseProblem(g, "pm.json");
  EXPECT_DOUBLE_EQ(maxEps2(pm), 1e6);
  EXPECT_NO_THROW(checkEps2Range(pm, 1e6, "x"));
  EXPECT_THROW(checkEps2Range(pm, 1.01e6, "x"), InputError);
}

// 7: special files are refused before reading: /dev/zero used to be read until bad_alloc, a FIFO
// blocked forever.
TEST_F(Robustness, SpecialAndHugeFilesAreRefusedBeforeReading) {
  const auto t0 = std::chrono::steady_clock::now();
  CliRun r = runCli("check /dev/zero");
  EXPECT_EQ(r.code, 2) << r.text;
  EXPECT_NE(r.text.find("not a regular file"), std::string::npos) << r.text;
  const std::string fifo = (dir_ / "fifo.json").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  r = runCli("check '" + fifo + "'");
  EXPECT_EQ(r.code, 2) << r.text;
  EXPECT_NE(r.text.find("not a regular file"), std::string::npos) << r.text;
  r = runCli("check '" + dir_.string() + "'");
  EXPECT_EQ(r.code, 2) << r.text;
  EXPECT_NE(r.text.find("is a folder"), std::string::npos) << r.text;
  // A sparse file above the limit: refused by its size, not read.
  const fs::path huge = dir_ / "huge.json";
  std::ofstream(huge) << "{";
  fs::resize_file(huge, kMaxInputFileBytes + 1);
  r = runCli("check '" + huge.string() + "'");
  EXPECT_EQ(r.code, 2) << r.text;
  EXPECT_NE(r.text.find("more than the limit of 67108864 bytes"), std::string::npos) << r.text;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 10.0);
}

// 6: a symlink loop in the catalogue aborted `list` (exit 4); results.json being a folder too.
TEST_F(Robustness, SymlinkLoopAndFolderInPlaceOfAFile) {
  fs::create_directories(dir_ / "cat");
  std::ofstream(dir_ / "cat" / "pm.json") << kPointMass;
  fs::create_symlink("loop.json", dir_ / "cat" / "loop.json");
  CliRun r = runCli("list", "TEBENCH_CATALOGUE='" + (dir_ / "cat").string() + "'");
  EXPECT_EQ(r.code, 0) << r.text;
  EXPECT_NE(lineOf(r.text, "  loop ").find("INVALID"), std::string::npos) << r.text;
  EXPECT_NE(lineOf(r.text, "  pm ").find("point_mass"), std::string::npos) << r.text;
  r = runCli("solve --problem loop --method bangbang --eps2 0", "TEBENCH_CATALOGUE='" + (dir_ / "cat").string() + "'");
  EXPECT_EQ(r.code, 2) << r.text;
  EXPECT_NE(r.text.find("loop.json"), std::string::npos) << r.text;

  fs::create_directories(dir_ / "run" / "results.json");
  EXPECT_THROW(readResults((dir_ / "run").string()), InputError);
  r = runCli("compare '" + (dir_ / "run").string() + "' '" + (dir_ / "run").string() + "'");
  EXPECT_EQ(r.code, 2) << r.text;
  EXPECT_NE(r.text.find("results.json: the results file is a folder"), std::string::npos) << r.text;
  // A run whose results.json is a folder: the old records are ignored, the write is refused.
  fs::create_directories(dir_ / "out" / "s" / "results.json");
  const std::string sw =
      write("s.json", R"({"name": "s", "problems": ["point-mass"], "methods": ["bangbang"], "eps2": [0]})");
  r = runCli("run '" + sw + "' --output '" + (dir_ / "out").string() + "' --no-figures");
  EXPECT_EQ(r.code, 2) << r.text;
  EXPECT_NE(r.text.find("results.json: cannot replace: it is a folder"), std::string::npos) << r.text;
}

// 6, 5: command-line mistakes exit 2 with CLI11's message (they exited 105, 106, 109, 114).
TEST_F(Robustness, CommandLineMistakesExitTwo) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"solve --problem point-mass --method dp --bogus", "not expected"},
      {"solve --problem point-mass", "--method is required"},
      {"solve --problem point-mass --method dp --eps2", "--eps2"},
      {"check a b", "not expected"},
      {"run x.json --jobs 0", "not in range"},
      {"solve --problem point-mass --method dp --eval-intervals 1e999", "--eval-intervals"},
      {"solve --problem point-mass --method dp -o stages=1 -o stages=abc --eps2 0", "stages is given twice"},
      {"solve --problem point-mass --method dp -o stages=1,stages=2 --eps2 0", "stages is given twice"},
      {"solve --problem point-mass --method dp -o '' --eps2 0", "option ''"},
      {"solve --problem point-mass --method dp -o stages=5, --eps2 0", "ends with ','"},
      {"solve --problem point-mass --method dp --eps2 0x10", "'0x10'"},
      {"solve --problem point-mass --method dp --eps2 1e-400", "'1e-400'"},
      {"solve --problem point-mass --method dp --eps2 1e300", "above the accepted"},
      {"solve --problem point-mass --method ipopt -o time_limit_s=1e300 --eps2 0", "time_limit_s=1e300"},
      {"check \"$(printf '\\377\\376.json')\"", "not valid UTF-8"},
  };
  for (const auto& [args, word] : cases) {
    const CliRun r = runCli(args);
    EXPECT_EQ(r.code, 2) << args << ": " << r.text;
    EXPECT_NE(r.text.find(word), std::string::npos) << args << ": " << r.text;
  }
  EXPECT_EQ(runCli("--help").code, 0);
  EXPECT_EQ(runCli("solve --help").code, 0);
  EXPECT_THROW(parseOptionList(""), InputError);
  EXPECT_THROW(parseOptionList("a=1,a=2"), InputError);
  EXPECT_THROW(parseOptionList("a=1,,b=2"), InputError);
  EXPECT_EQ(parseOptionList("a=1,b=").at("b"), "");
}

// 2: a time limit holds inside one CVODE step (root location ran for ever on pmp with
// torque_max[1] = 1e-250; the check between steps never came).
class Drift final : public OdeSystem {
 public:
  int rhs(double, const double*, double* f) override {
    f[0] = 1.0;
    return 0;
  }
  int roots(double, const double*, double* g) override {
    g[0] = 1.0;
    return 0;
  }
};

TEST(RobustnessTimeLimit, DeadlineStopsACvodeStep) {
  Drift sys;
  CvodeConfig c;
  c.roots = 1;
  CvodeIntegrator cv(sys, c);
  ASSERT_TRUE(cv.ok()) << cv.message();
  int calls = 0;
  cv.setDeadline([&] { return ++calls > 5; });
  cv.state()[0] = 0.0;
  ASSERT_TRUE(cv.reinit(0.0));
  double t = 0.0;
  CvodeIntegrator::Step st = CvodeIntegrator::Step::kStep;
  for (int k = 0; k < 100 && st == CvodeIntegrator::Step::kStep; ++k) st = cv.step(1e10, &t);
  EXPECT_EQ(st, CvodeIntegrator::Step::kFailure);
  EXPECT_TRUE(cv.timedOut());
  EXPECT_NE(cv.message().find("time limit"), std::string::npos) << cv.message();
  EXPECT_EQ(calls, 6);
  cv.setDeadline(nullptr);
  ASSERT_TRUE(cv.reinit(0.0));
  EXPECT_FALSE(cv.timedOut());
  EXPECT_EQ(cv.step(1e10, &t), CvodeIntegrator::Step::kStep);
}

TEST(RobustnessTimeLimit, PmpReturnsWithinItsTimeLimitOnAbsurdTorqueLimits) {
  // Built in code: the problem-file checks now refuse this torque range at load.
  Planar2RParams arm;
  Limits lim;
  lim.tau_max = Eigen::Vector2d(40.0, 1e-250);
  lim.tau_min = -lim.tau_max;
  PathProblem pb("tiny-torque", std::make_unique<Planar2R>(arm),
                 std::make_unique<Planar2RLinePath>(1.0, 1.0, Eigen::Vector2d(1.6, 0.4), Eigen::Vector2d(0.4, 1.6), 1),
                 lim);
  const auto t0 = std::chrono::steady_clock::now();
  const Solution s = findMethod("pmp").make({{"time_limit_s", "1"}})->solve(pb, 1e-3);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(wall, 5.0);
  EXPECT_EQ(s.status, Status::kTimeLimit) << s.message;
}

// 4: the best-cost reference is a feasible case: a cheaper velocity violator is not it.
TEST(RobustnessGaps, VelocityViolatorIsNotTheReference) {
  std::vector<json> recs = {{{"problem", "p"},
                             {"method", "a"},
                             {"eps2", 0.0},
                             {"status", "solved"},
                             {"cost", 2.0},
                             {"max_torque_violation", 0.0},
                             {"max_velocity_violation", 0.0}},
                            {{"problem", "p"},
                             {"method", "b"},
                             {"eps2", 0.0},
                             {"status", "solved"},
                             {"cost", 1e-3},
                             {"max_torque_violation", 0.0},
                             {"max_velocity_violation", 2472.0}}};
  markFeasible(recs, 1e-6);
  computeGaps(recs);
  EXPECT_EQ(recs[1]["feasible"], false);
  EXPECT_DOUBLE_EQ(recs[0]["best_cost"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(recs[0]["gap"].get<double>(), 0.0);
  EXPECT_LT(recs[1]["gap"].get<double>(), 0.0);
}

}  // namespace
}  // namespace tebench
