// The comparison harness: sweep-file validation, `tebench run` (worker processes, crash and
// timeout handling, atomic resumable results), the CSV/JSON keys, `tebench compare`, and a
// reduced sweep compared with committed expectations (tests/data/).
//
// The end-to-end tests run tebench-testing (tebench with the hidden test method registered, see
// tests/testing/test_methods.h; building harness_test builds it), so they do not depend on which
// real methods this build has.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <sstream>
#include <string>

#include "harness/metrics_table.h"
#include "harness/record.h"
#include "harness/registry.h"
#include "harness/results.h"
#include "harness/runner.h"
#include "harness/sweep.h"
#include "problems/input_error.h"
#include "problems/problem_file.h"
#include "tests/testing/test_methods.h"
#include "tests/testing/command.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::string kTebench = TEBENCH_TESTING_BINARY;
const std::string kData = TEBENCH_TEST_DATA_DIR;

using Output = tebench::testing::CommandOutput;

Output runTebench(const std::string& args, const std::string& env = "") {
  return tebench::testing::runShell(env + " '" + kTebench + "' " + args);
}

std::string slurp(const fs::path& f) {
  std::ifstream in(f);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class HarnessTest : public ::testing::Test {
 protected:
  void SetUp() override {
    tebench::registerTestMethods();  // for the sweeps parsed in this process
    ASSERT_TRUE(fs::exists(kTebench)) << kTebench << " missing: build the tebench-testing target first";
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("tebench_harness_test_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string writeSweep(const std::string& name, const json& sweep) {
    const fs::path f = dir_ / (name + ".json");
    std::ofstream(f) << sweep.dump(2);
    return f.string();
  }
  // A small valid sweep of the hidden method on point-mass.
  static json smallSweep() {
    return json{{"name", "small"},
                {"problems", {"point-mass"}},
                {"methods", {{{"method", "test-pointmass"}, {"options", {{"samples", 400}}}}}},
                {"eps2", {0, 1e-3, 0.1}},
                {"time_limit_s", 20},
                {"evaluator", {{"intervals", 800}}},
                {"profile_points", 50}};
  }
  // Expects parseSweep to throw an InputError whose message names the file and the field.
  void expectSweepError(const json& sweep, const std::string& field, const std::string& also = "") {
    const std::string f = writeSweep("bad", sweep);
    try {
      tebench::loadSweep(f);
      FAIL() << "no error for " << sweep.dump();
    } catch (const tebench::InputError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(f), std::string::npos) << msg;
      EXPECT_NE(msg.find(field), std::string::npos) << "field " << field << " not named in: " << msg;
      if (!also.empty()) {
        EXPECT_NE(msg.find(also), std::string::npos) << msg;
      }
    }
  }
  fs::path dir_;
};

TEST_F(HarnessTest, SweepErrorsNameFileAndField) {
  json s = smallSweep();
  s["problems"] = {"point-mass", "no-such-problem"};
  expectSweepError(s, "problems[1]", "no-such-problem");

  s = smallSweep();
  s["methods"] = {"test-pointmass", "no-such-method"};
  expectSweepError(s, "methods[1]", "no-such-method");

  s = smallSweep();
  s["methods"][0]["options"]["no_such_option"] = 3;
  expectSweepError(s, "methods[0]", "no_such_option");

  s = smallSweep();
  s["methods"][0]["options"]["samples"] = "many";
  expectSweepError(s, "methods[0]", "many");

  s = smallSweep();
  s["eps2"] = {0, -1e-3};
  expectSweepError(s, "eps2[1]", "-0.001");

  s = smallSweep();
  s["problems"] = {{{"problem", "point-mass"}, {"eps2", {"abc"}}}};
  expectSweepError(s, "problems[0].eps2[0]", "abc");

  s = smallSweep();
  s["time_limit_s"] = -1;
  expectSweepError(s, "time_limit_s");

  for (const json& bad : {json(-1e-3), json(0), json("5.8e-5")}) {
    s = smallSweep();
    s["torque_figure_eps2"] = bad;
    expectSweepError(s, "torque_figure_eps2", bad.dump());
  }

  s = smallSweep();
  s["evaluator"] = {{"intervalls", 10}};
  expectSweepError(s, "evaluator.intervalls");

  s = smallSweep();
  s["name"] = "../escape";
  expectSweepError(s, "name");

  for (const json& bad : {json(-1e-6), json(1.5), json("1e-6"), json(nullptr)}) {
    s = smallSweep();
    s["feasibility_tolerance"] = bad;
    expectSweepError(s, "feasibility_tolerance", bad.dump());
  }
}

// The sweep's feasibility tolerance: default 1e-6, read from the file, recorded in provenance and
// applied to every record of the run.
TEST_F(HarnessTest, FeasibilityToleranceIsReadAndEveryRecordIsJudged) {
  json s = smallSweep();
  EXPECT_EQ(tebench::loadSweep(writeSweep("plain", s)).feasibility_tolerance, 1e-6);
  s["feasibility_tolerance"] = 2.5e-4;
  const std::string file = writeSweep("small", s);
  EXPECT_EQ(tebench::loadSweep(file).feasibility_tolerance, 2.5e-4);
  s["feasibility_tolerance"] = 0;
  EXPECT_EQ(tebench::loadSweep(writeSweep("zero", s)).feasibility_tolerance, 0.0);

  const fs::path out = dir_ / "out";
  ASSERT_EQ(runTebench("run '" + file + "' --output '" + out.string() + "' --no-figures").code, 0);
  EXPECT_EQ(json::parse(slurp(out / "small" / "provenance.json"))["feasibility_tolerance"].get<double>(), 2.5e-4);
  const auto recs = tebench::readResults((out / "small").string());
  ASSERT_FALSE(recs.empty());
  for (const auto& r : recs) {
    ASSERT_TRUE(r.contains("feasible")) << r.dump();
    if (r["max_torque_violation"].is_number()) {
      ASSERT_TRUE(r["feasible"].is_boolean()) << r.dump();
      EXPECT_EQ(r["feasible"].get<bool>(), r["max_torque_violation"].get<double>() <= 2.5e-4 &&
                                               r["max_velocity_violation"].get<double>() <= 2.5e-4)
          << r.dump();
    } else {
      EXPECT_TRUE(r["feasible"].is_null()) << r.dump();
    }
  }
  // `tebench solve` takes the tolerance too, and refuses one outside [0, 1].
  Output o = runTebench("solve --problem point-mass --method test-pointmass --eps2 0 --json --feasibility-tolerance 0.5");
  ASSERT_EQ(o.code, 0) << o.text;
  const json line = json::parse(o.text.substr(0, o.text.find('\n')));
  EXPECT_TRUE(line["feasible"].is_boolean() && line["feasible"].get<bool>()) << o.text;
  o = runTebench("solve --problem point-mass --method test-pointmass --eps2 0 --feasibility-tolerance -1");
  EXPECT_NE(o.code, 0) << o.text;
  EXPECT_NE(o.text.find("--feasibility-tolerance"), std::string::npos) << o.text;
  // The CSV has the column, with the JSON's values.
  std::ifstream csv(out / "small" / "results.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_NE(("," + header + ",").find(",feasible,"), std::string::npos) << header;
}

// "feasible" on a record: both violations (relative to |limit|) at most the tolerance; null
// without a profile.
TEST(HarnessFeasible, RecordFlagFollowsBothViolations) {
  tebench::Solution sol;
  sol.status = tebench::Status::kSolved;
  tebench::Metrics m;
  m.valid = true;
  m.max_torque_violation = 2e-6;
  m.max_velocity_violation = 0.0;
  json r = tebench::caseRecord("p", "m", 0.0, sol, m);
  ASSERT_TRUE(r["feasible"].is_boolean());
  EXPECT_FALSE(r["feasible"].get<bool>());  // 2e-6 > the default 1e-6
  r = tebench::caseRecord("p", "m", 0.0, sol, m, 1e-5);
  EXPECT_TRUE(r["feasible"].get<bool>());
  m.max_velocity_violation = 3e-5;  // now the joint velocity breaks the 1e-5
  r = tebench::caseRecord("p", "m", 0.0, sol, m, 1e-5);
  EXPECT_FALSE(r["feasible"].get<bool>());
  m.max_torque_violation = 0.0;
  m.max_velocity_violation = 1e-6;  // at the tolerance: feasible
  EXPECT_TRUE(tebench::caseRecord("p", "m", 0.0, sol, m)["feasible"].get<bool>());
  sol.status = tebench::Status::kNotApplicable;
  EXPECT_TRUE(tebench::caseRecord("p", "m", 0.0, sol, tebench::Metrics{})["feasible"].is_null());
}

// The cheapest answer breaks a limit by 1e-3 (relative): it is not the best, the feasible one is;
// the report lists it as solved but infeasible, never gives it a gap as a ranking, and the
// performance profile and the gap figure do not credit it.
TEST_F(HarnessTest, CheapestInfeasibleIsNotBestAndIsListedInTheReport) {
  auto rec = [](const std::string& method, double cost, double viol) {
    return json{{"problem", "p"},
                {"method", method},
                {"method_name", method},
                {"eps2", 0.0},
                {"status", "solved"},
                {"cost", cost},
                {"motion_time", cost},
                {"solve_time_s", 0.01},
                {"max_torque_violation", viol},
                {"max_velocity_violation", 0.0},
                {"profile_file", nullptr}};
  };
  std::vector<json> recs = {rec("cheap", 1.0, 1e-3), rec("honest", 1.01, 0.0), rec("coarse", 1.05, 5e-7)};
  tebench::markFeasible(recs, tebench::kDefaultFeasibilityTolerance);
  tebench::computeGaps(recs);
  EXPECT_FALSE(recs[0]["feasible"].get<bool>());
  EXPECT_TRUE(recs[1]["feasible"].get<bool>());
  EXPECT_TRUE(recs[2]["feasible"].get<bool>());
  for (const auto& r : recs) EXPECT_DOUBLE_EQ(r["best_cost"].get<double>(), 1.01) << r.dump();
  EXPECT_DOUBLE_EQ(recs[1]["gap"].get<double>(), 0.0);
  EXPECT_NEAR(recs[0]["gap"].get<double>(), 1.0 / 1.01 - 1.0, 1e-12);  // negative: shown, not ranked
  EXPECT_NEAR(recs[2]["gap"].get<double>(), 1.05 / 1.01 - 1.0, 1e-12);

  const fs::path run = dir_ / "synthetic";
  fs::create_directories(run);
  tebench::writeResults(run.string(), recs);
  std::ofstream(run / "provenance.json") << json{{"sweep_name", "synthetic"}, {"feasibility_tolerance", 1e-6}}.dump();
  const Output o = runTebench("report '" + run.string() + "'");
  ASSERT_EQ(o.code, 0) << o.text;
  const std::string report = slurp(run / "report.md");
  const size_t section = report.find("## Solved but infeasible");
  ASSERT_NE(section, std::string::npos) << report;
  const std::string listed = report.substr(section, report.find("\n## ", section + 1) - section);
  EXPECT_NE(listed.find("| p | cheap | 0 | solved | 0.001 | 0 | 1 | 1.01 | 0.0099 |"), std::string::npos) << listed;
  EXPECT_EQ(listed.find("honest"), std::string::npos) << listed;
  EXPECT_EQ(listed.find("coarse"), std::string::npos) << listed;
  // The problem table: best feasible cost 1.01, the cheap case marked with its violation.
  EXPECT_NE(report.find("| 0 | 1.01 |"), std::string::npos) << report;
  EXPECT_NE(report.find("**infeasible** (violation 0.001)"), std::string::npos) << report;
  // The gap figure draws the infeasible case apart (red crosses), not as cheap's point.
  EXPECT_FALSE(fs::exists(run / "figures" / "data" / "solver_p_gap_cheap.dat"));
  EXPECT_TRUE(fs::exists(run / "figures" / "data" / "solver_p_gap_honest.dat"));
  EXPECT_TRUE(fs::exists(run / "figures" / "data" / "solver_p_gap_infeasible.dat"));
  // The performance profile credits honest (gap 0) alone: coarse's 4e-2 is above its accuracy 1e-3.
  const std::string honest = slurp(run / "figures" / "data" / "perf_profile_honest.dat");
  const std::string cheap = slurp(run / "figures" / "data" / "perf_profile_cheap.dat");
  EXPECT_NE(honest.find("\n1 1\n"), std::string::npos) << honest;
  EXPECT_NE(cheap.find(" 0\n"), std::string::npos) << cheap;
  EXPECT_EQ(cheap.find(" 1\n"), std::string::npos) << cheap;
}

TEST_F(HarnessTest, BadInputExitsNonZeroAndWritesNothing) {
  json s = smallSweep();
  s["methods"][0]["options"]["samples"] = "-x";
  const std::string f = writeSweep("bad", s);
  const fs::path out = dir_ / "out";
  Output o = runTebench("run '" + f + "' --output '" + out.string() + "'");
  EXPECT_EQ(o.code, 2) << o.text;
  EXPECT_NE(o.text.find("methods[0]"), std::string::npos) << o.text;
  EXPECT_FALSE(fs::exists(out)) << "a rejected sweep wrote " << out;

  // Unwritable results folder: a file where the folder should be.
  std::ofstream(dir_ / "blocker") << "not a folder";
  const std::string good = writeSweep("good", smallSweep());
  o = runTebench("run '" + good + "' --output '" + (dir_ / "blocker").string() + "'");
  EXPECT_EQ(o.code, 2) << o.text;
  EXPECT_NE(o.text.find("--output"), std::string::npos) << o.text;
  EXPECT_EQ(slurp(dir_ / "blocker"), "not a folder");
  EXPECT_THROW(tebench::checkOutputWritable((dir_ / "blocker").string(), "small"), tebench::InputError);
}

TEST_F(HarnessTest, RunWritesEveryKeyAndResumeDoesNoWork) {
  const std::string f = writeSweep("small", smallSweep());
  const fs::path out = dir_ / "out";
  Output o = runTebench("run '" + f + "' --output '" + out.string() + "' --jobs 2");
  ASSERT_EQ(o.code, 0) << o.text;
  const fs::path run = out / "small";
  const auto recs = tebench::readResults(run.string());
  ASSERT_EQ(recs.size(), 3u);
  for (const auto& r : recs) {
    EXPECT_EQ(r["status"], "solved") << r.dump();
    for (const auto& c : tebench::resultColumns())
      EXPECT_TRUE(r.contains(c.name)) << c.name << " missing in " << r.dump();
    EXPECT_EQ(r["eval_intervals"], 800);
    EXPECT_NE(r["options"].get<std::string>().find("samples=400"), std::string::npos);
    // Two workers: a method with a threads option runs single-threaded.
    EXPECT_NE(r["options"].get<std::string>().find("threads=1"), std::string::npos) << r["options"];
    EXPECT_NE(r["settings"].get<std::string>().find("crash_at=-1"), std::string::npos) << r["settings"];
    // The only method is the best one: gap 0 exactly.
    EXPECT_EQ(r["gap"].get<double>(), 0.0);
    const json prof = json::parse(slurp(run / r["profile_file"].get<std::string>()));
    EXPECT_EQ(prof["s"].size(), 51u);
    EXPECT_LE(prof["series"]["t"].size(), 51u);
  }
  // CSV: a header with every column, one row per case.
  std::ifstream csv(run / "results.csv");
  std::string header, line;
  std::getline(csv, header);
  std::string expected_header;
  for (const auto& c : tebench::csvColumns()) expected_header += (expected_header.empty() ? "" : ",") + c;
  EXPECT_EQ(header, expected_header);
  int rows = 0;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 3);
  const json prov = json::parse(slurp(run / "provenance.json"));
  for (const char* k : {"git_commit", "git_dirty", "compiler", "cxx_flags", "versions", "cpu", "cores", "sweep", "date",
                        "command_line"})
    EXPECT_TRUE(prov.contains(k)) << k;
  EXPECT_TRUE(prov["versions"].contains("eigen"));
  EXPECT_TRUE(prov["versions"].contains("ipopt"));
  // The executable's hash, read in pieces by the run, is the whole file's.
  EXPECT_EQ(prov["binary_hash"], tebench::fnv1aHex(tebench::readFile(kTebench)));

  // The report and, when gnuplot is installed, the figures.
  const std::string report = slurp(run / "report.md");
  for (const char* section : {"## The paper's claims and this run", "## point-mass", "## Failures", "## Provenance"})
    EXPECT_NE(report.find(section), std::string::npos) << section;
  if (std::system("command -v gnuplot >/dev/null 2>&1") == 0) {
    for (const char* fig : {"phase_point-mass.png", "torques_point-mass.png", "tradeoff_point-mass.png",
                            "solver_point-mass.png", "perf_profile.png"}) {
      EXPECT_TRUE(fs::exists(run / "figures" / fig)) << fig;
      EXPECT_NE(report.find(std::string("figures/") + fig), std::string::npos) << fig;
    }
  }

  // Second run: nothing to do, results unchanged.
  const std::string before = slurp(run / "results.json");
  o = runTebench("run '" + f + "' --output '" + out.string() + "' --no-figures");
  ASSERT_EQ(o.code, 0) << o.text;
  EXPECT_NE(o.text.find("3 already done with the same inputs, 0 to run"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("done: 0 case(s) run"), std::string::npos) << o.text;
  EXPECT_EQ(slurp(run / "results.json"), before);

  // A changed input (the evaluator grid) re-runs every case.
  json s = smallSweep();
  s["evaluator"]["intervals"] = 900;
  o = runTebench("run '" + writeSweep("small", s) + "' --output '" + out.string() + "' --no-figures");
  ASSERT_EQ(o.code, 0) << o.text;
  EXPECT_NE(o.text.find("0 already done with the same inputs, 3 to run"), std::string::npos) << o.text;
  // No temporary file is left behind.
  for (const auto& e : fs::directory_iterator(run))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
}

TEST_F(HarnessTest, CrashingAndHangingWorkersAreRecordedAndTheSweepGoesOn) {
  json s = smallSweep();
  s["name"] = "faults";
  s["eps2"] = {0, 1e-3, 0.1};
  // Long enough for a worker to start and solve under sanitizers on a loaded machine; the hanging
  // case costs 3 x this (its job) + this (alone).
  s["time_limit_s"] = 2;
  s["methods"] = {{{"method", "test-pointmass"}, {"label", "crashes"}, {"options", {{"crash_at", 1e-3}}}},
                  {{"method", "test-pointmass"}, {"label", "hangs"}, {"options", {{"hang_at", 0.1}}}}};
  const fs::path out = dir_ / "out";
  Output o = runTebench("run '" + writeSweep("faults", s) + "' --output '" + out.string() + "' --no-figures");
  ASSERT_EQ(o.code, 0) << o.text;
  const auto recs = tebench::readResults((out / "faults").string());
  ASSERT_EQ(recs.size(), 6u) << o.text;
  int solved = 0;
  for (const auto& r : recs) {
    const double e = r["eps2"].get<double>();
    if (r["method"] == "crashes" && e == 1e-3) {
      EXPECT_EQ(r["status"], "crashed") << r.dump();
      EXPECT_NE(r["message"].get<std::string>().find("signal"), std::string::npos) << r.dump();
    } else if (r["method"] == "hangs" && e == 0.1) {
      EXPECT_EQ(r["status"], "timeout") << r.dump();
      EXPECT_NE(r["message"].get<std::string>().find("time limit"), std::string::npos) << r.dump();
    } else {
      EXPECT_EQ(r["status"], "solved") << r.dump();
      ++solved;
    }
  }
  EXPECT_EQ(solved, 4);
}

TEST_F(HarnessTest, CompareFailsOnRegressionAndMissingCase) {
  const fs::path out = dir_ / "out";
  ASSERT_EQ(
      runTebench("run '" + writeSweep("small", smallSweep()) + "' --output '" + out.string() + "' --no-figures").code,
      0);
  const fs::path a = out / "small";
  Output o = runTebench("compare '" + a.string() + "' '" + a.string() + "'");
  EXPECT_EQ(o.code, 0) << o.text;
  EXPECT_NE(o.text.find("0 regression(s)"), std::string::npos) << o.text;

  auto recs = tebench::readResults(a.string());
  // A 1% higher cost in one case: a regression.
  fs::create_directories(dir_ / "worse");
  auto worse = recs;
  worse[1]["cost"] = worse[1]["cost"].get<double>() * 1.01;
  tebench::writeResults((dir_ / "worse").string(), worse);
  o = runTebench("compare '" + a.string() + "' '" + (dir_ / "worse").string() + "'");
  EXPECT_EQ(o.code, 1) << o.text;
  EXPECT_NE(o.text.find("REGRESSION"), std::string::npos) << o.text;
  // A case lost.
  fs::create_directories(dir_ / "fewer");
  auto fewer = recs;
  fewer.pop_back();
  tebench::writeResults((dir_ / "fewer").string(), fewer);
  o = runTebench("compare '" + a.string() + "' '" + (dir_ / "fewer").string() + "'");
  EXPECT_EQ(o.code, 1) << o.text;
  EXPECT_NE(o.text.find("missing"), std::string::npos) << o.text;
  // A slower solve is reported as a ratio, never a failure.
  fs::create_directories(dir_ / "slower");
  auto slower = recs;
  for (auto& r : slower) r["solve_time_s"] = r["solve_time_s"].get<double>() * 10.0;
  tebench::writeResults((dir_ / "slower").string(), slower);
  o = runTebench("compare '" + a.string() + "' '" + (dir_ / "slower").string() + "'");
  EXPECT_EQ(o.code, 0) << o.text;
  EXPECT_NE(o.text.find("solve time ratio"), std::string::npos) << o.text;
  // A failed case that used to be solved.
  fs::create_directories(dir_ / "failed");
  auto failed = recs;
  failed[0]["status"] = "numerical_failure";
  tebench::writeResults((dir_ / "failed").string(), failed);
  EXPECT_EQ(runTebench("compare '" + a.string() + "' '" + (dir_ / "failed").string() + "'").code, 1);
  // A case feasible in A that breaks a limit in B by 5e-5 (below the violation's own compare
  // tolerance, above the feasibility tolerance): one regression, on one line.
  ASSERT_TRUE(recs[0]["feasible"].is_boolean() && recs[0]["feasible"].get<bool>()) << recs[0].dump();
  fs::create_directories(dir_ / "infeasible");
  auto infeasible = recs;
  infeasible[0]["max_torque_violation"] = recs[0]["max_torque_violation"].get<double>() + 5e-5;
  tebench::setFeasible(infeasible[0], tebench::kDefaultFeasibilityTolerance);
  tebench::writeResults((dir_ / "infeasible").string(), infeasible);
  o = runTebench("compare '" + a.string() + "' '" + (dir_ / "infeasible").string() + "'");
  EXPECT_EQ(o.code, 1) << o.text;
  EXPECT_NE(o.text.find("1 regression(s)"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("REGRESSION " + tebench::caseName(recs[0]) + ": feasible true -> false"), std::string::npos)
      << o.text;
  // And back: an improvement, counted in the summary, not failing, its line behind --verbose.
  o = runTebench("compare '" + (dir_ / "infeasible").string() + "' '" + a.string() + "'");
  EXPECT_EQ(o.code, 0) << o.text;
  EXPECT_NE(o.text.find("0 regression(s), 1 other change(s)"), std::string::npos) << o.text;
  EXPECT_EQ(o.text.find("feasible false -> true"), std::string::npos) << o.text;
  o = runTebench("compare --verbose '" + (dir_ / "infeasible").string() + "' '" + a.string() + "'");
  EXPECT_EQ(o.code, 0) << o.text;
  EXPECT_NE(o.text.find("feasible false -> true"), std::string::npos) << o.text;
}

// The summary table: one row per method with its counts, whether its settings differ between the
// runs (and how), and the solve-time ratio's median and quartiles.
TEST_F(HarnessTest, CompareSummarisesPerMethodWithSettingsAndTimeRatios) {
  const fs::path out = dir_ / "out";
  ASSERT_EQ(
      runTebench("run '" + writeSweep("small", smallSweep()) + "' --output '" + out.string() + "' --no-figures").code,
      0);
  const fs::path a = out / "small";
  auto recs = tebench::readResults(a.string());
  ASSERT_GE(recs.size(), 2u);
  const std::string method = recs[0]["method"].get<std::string>();
  auto other = recs;
  for (auto& r : other)
    if (r["method"] == method) {
      r["settings"] = r["settings"].get<std::string>() + ";N=123";
      r["solve_time_s"] = r["solve_time_s"].get<double>() * 4.0;
    }
  fs::create_directories(dir_ / "other");
  tebench::writeResults((dir_ / "other").string(), other);
  const Output o = runTebench("compare '" + a.string() + "' '" + (dir_ / "other").string() + "'");
  EXPECT_EQ(o.code, 0) << o.text;  // settings and times are reported, never failing
  EXPECT_NE(o.text.find("settings of " + method + ": A {"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find(";N=123"), std::string::npos) << o.text;
  // The method's row: DIFFER and a median ratio of 4 (every case 4x slower).
  const size_t row = o.text.find("\n" + method + " ");
  ASSERT_NE(row, std::string::npos) << o.text;
  const std::string line = o.text.substr(row + 1, o.text.find('\n', row + 1) - row - 1);
  EXPECT_NE(line.find("DIFFER"), std::string::npos) << line;
  EXPECT_NE(line.find(" 4 [4, 4]"), std::string::npos) << line;
  EXPECT_NE(o.text.find("\nall "), std::string::npos) << o.text;
}

// The reduced sweep (tests/data/harness_reduced_sweep.json: the hidden closed-form method and the
// fast real methods, small grids) against the committed expectations, strictly about missing
// methods: the test build has every method, and a method that disappeared from it (or from the
// registry) must fail here rather than be skipped. Regenerate the expectations with
// scripts/update-test-expectations.sh after an intended change.
// The torque figure's time-energy panel shows the sweep's torque_figure_eps2 (its nearest eps2)
// when set; the report's caption names it.
TEST_F(HarnessTest, TorqueFigureEps2IsTheSweepsChoice) {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) GTEST_SKIP() << "gnuplot is not installed";
  json s = smallSweep();
  s["torque_figure_eps2"] = 0.09;
  const fs::path out = dir_ / "out";
  ASSERT_EQ(runTebench("run '" + writeSweep("small", s) + "' --output '" + out.string() + "'").code, 0);
  const std::string report = slurp(out / "small" / "report.md");
  const size_t cap = report.find("*Joint torques of point-mass over time");
  ASSERT_NE(cap, std::string::npos) << report;
  const std::string caption = report.substr(cap, report.find('\n', cap) - cap);
  EXPECT_NE(caption.find("and ε² = 0.1 ("), std::string::npos) << caption;
}

TEST_F(HarnessTest, ReducedSweepMatchesCommittedExpectations) {
  const fs::path out = dir_ / "out";
  Output o = runTebench("run '" + kData + "/harness_reduced_sweep.json' --output '" + out.string() + "' --no-figures");
  ASSERT_EQ(o.code, 0) << o.text;
  EXPECT_EQ(o.text.find("skipped method"), std::string::npos) << "the test build lacks a method:\n" << o.text;
  o = runTebench("compare '" + kData + "/harness_reduced_expected.json' '" + (out / "reduced").string() + "'");
  EXPECT_EQ(o.code, 0) << o.text;
  EXPECT_EQ(o.text.find("missing"), std::string::npos) << o.text;
}

// The hash behind every stored problem hash and result key: pinned, because a change would make
// every stored reference (tests/reference_test.cpp) and resumable run stale. Its offset basis is
// one digit short of FNV-1a's published one (sweep.h), so the published test vectors do not apply.
// The piecewise form equals the whole-string one.
TEST(HarnessHash, Fnv1aIsPinnedAndPiecewiseIsWhole) {
  EXPECT_EQ(tebench::fnv1aHex(""), "14650fb0739d0383");
  EXPECT_EQ(tebench::fnv1aHex("a"), "44bd8ad473cd9906");
  std::string data;
  for (int i = 0; i < 5000; ++i) data += static_cast<char>((i * 7919) % 256);
  for (const size_t cut : {size_t{0}, size_t{1}, size_t{2500}, data.size()}) {
    unsigned long long h = tebench::fnv1aUpdate(tebench::kFnv1aBasis, data.data(), cut);
    h = tebench::fnv1aUpdate(h, data.data() + cut, data.size() - cut);
    EXPECT_EQ(tebench::fnv1aHex(h), tebench::fnv1aHex(data)) << "cut at " << cut;
  }
}

TEST(HarnessGaps, GapIsRelativeToTheBestFeasibleCost) {
  std::vector<json> recs = {{{"problem", "p"},
                             {"method", "a"},
                             {"eps2", 0.0},
                             {"status", "solved"},
                             {"cost", 2.0},
                             {"max_torque_violation", 0.0}},
                            {{"problem", "p"},
                             {"method", "b"},
                             {"eps2", 0.0},
                             {"status", "solved"},
                             {"cost", 2.2},
                             {"max_torque_violation", 0.0}},
                            // Cheaper but infeasible: not the best.
                            {{"problem", "p"},
                             {"method", "c"},
                             {"eps2", 0.0},
                             {"status", "solved"},
                             {"cost", 1.0},
                             {"max_torque_violation", 0.5}},
                            {{"problem", "p"},
                             {"method", "d"},
                             {"eps2", 0.0},
                             {"status", "infeasible"},
                             {"cost", nullptr},
                             {"max_torque_violation", nullptr}},
                            {{"problem", "p"},
                             {"method", "a"},
                             {"eps2", 1.0},
                             {"status", "solved"},
                             {"cost", 5.0},
                             {"max_torque_violation", 0.0}}};
  tebench::markFeasible(recs, tebench::kDefaultFeasibilityTolerance);
  tebench::computeGaps(recs);
  EXPECT_DOUBLE_EQ(recs[0]["gap"].get<double>(), 0.0);
  EXPECT_NEAR(recs[1]["gap"].get<double>(), 0.1, 1e-12);
  EXPECT_NEAR(recs[2]["gap"].get<double>(), -0.5, 1e-12);
  EXPECT_TRUE(recs[3]["gap"].is_null());
  EXPECT_DOUBLE_EQ(recs[4]["gap"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(recs[4]["best_cost"].get<double>(), 5.0);
}

TEST(HarnessSweep, DefaultSweepCoversEveryRegisteredMethodAndThePaperEps2) {
  if (tebench::methodRegistry().empty()) GTEST_SKIP() << "no method registered in this build";
  const tebench::Sweep s = tebench::loadSweep(kData + "/../../harness/sweeps/default.json");
  EXPECT_EQ(s.name, "default");
  std::set<std::string> methods;
  for (const auto& m : s.methods) methods.insert(m.method);
  for (const auto& m : tebench::methodRegistry()) EXPECT_TRUE(methods.count(m.name)) << m.name;
  // The paper's reproduction problems carry the paper's eps2 list; every catalogue problem is in
  // the sweep, each with at least the time-optimal case and one smoothed case.
  std::set<std::string> problems;
  for (const auto& p : s.problems) {
    problems.insert(p.name);
    const bool reference = p.name == "two-link-line" || p.name == "point-mass";
    const std::vector<double> needed =
        reference ? std::vector<double>{0.0, 1e-6, 1e-5, 5.8e-5, 1e-4, 1e-3, 5e-3, 1e-2, 1e-1, 1.0}
                  : std::vector<double>{0.0, 1e-3};
    for (double e : needed)
      EXPECT_NE(std::find(p.eps2.begin(), p.eps2.end(), e), p.eps2.end()) << p.name << " lacks eps2 " << e;
  }
  EXPECT_TRUE(problems.count("two-link-line"));
  EXPECT_TRUE(problems.count("point-mass"));
  for (const auto& name : tebench::catalogueNames())
    EXPECT_TRUE(problems.count(name)) << name << " not in the default sweep";
}

}  // namespace

// The column reference docs/results-format.md holds the table generated from
// harness/metrics_table.cpp between its markers; a column added to the table without its
// documentation fails here (the message prints the block to paste).
TEST(HarnessColumns, ColumnReferenceDocMatchesTheTable) {
  const std::string doc = slurp(kData + "/../../docs/results-format.md");
  const std::string begin = "<!-- columns: begin -->\n", end = "<!-- columns: end -->";
  const size_t a = doc.find(begin), b = doc.find(end);
  ASSERT_NE(a, std::string::npos) << "docs/results-format.md lacks " << begin;
  ASSERT_NE(b, std::string::npos) << "docs/results-format.md lacks " << end;
  ASSERT_LT(a, b);
  const std::string expected = tebench::columnReferenceMarkdown();
  EXPECT_EQ(doc.substr(a + begin.size(), b - a - begin.size()), expected) << "expected block:\n" << expected;
}

// The committed reference run's CSV header is the table's (names and order), so that a column
// renamed or moved in the table shows up as a failing test, not as a silent format change.
TEST(HarnessColumns, CommittedCsvHeaderIsTheTables) {
  std::ifstream csv(kData + "/../../results/default/results.csv");
  ASSERT_TRUE(csv.good());
  std::string header, expected;
  std::getline(csv, header);
  for (const auto& c : tebench::csvColumns()) expected += (expected.empty() ? "" : ",") + c;
  EXPECT_EQ(header, expected);
}

// Every key a case record carries is a column of the table, and every column with a value is
// written: no key is listed outside harness/metrics_table.cpp.
TEST(HarnessColumns, CaseRecordKeysAreTableColumns) {
  tebench::Solution sol;
  sol.status = tebench::Status::kNotApplicable;
  sol.iterations = 7;
  sol.solve_time_s = 0.25;
  const json r = tebench::caseRecord("p", "m", 1e-3, sol, tebench::Metrics{});
  for (const auto& [k, v] : r.items()) EXPECT_NE(tebench::findColumn(k), nullptr) << k;
  for (const auto& c : tebench::resultColumns())
    if (c.value != nullptr) {
      EXPECT_TRUE(r.contains(c.name)) << c.name;
    }
  EXPECT_EQ(r["iterations"], 7);
  EXPECT_TRUE(r["iterations"].is_number_integer());
  EXPECT_EQ(r["solve_time_s"], 0.25);
  EXPECT_TRUE(r["cost"].is_null());
  EXPECT_THROW(tebench::column("no_such_column"), std::logic_error);
}

// The paper's claims are data (harness/claims/*.json): a claim is checked only on the problems it
// names, its published values come from the file, and a bad file is an InputError naming the field.
TEST_F(HarnessTest, ClaimsApplyOnlyToTheProblemsTheyConcern) {
  const fs::path out = dir_ / "out";
  ASSERT_EQ(
      runTebench("run '" + writeSweep("small", smallSweep()) + "' --output '" + out.string() + "' --no-figures").code,
      0);
  const fs::path run = out / "small";
  // The shipped claims concern the paper's arm (two-link-line) only: a run without it gets no
  // verdict on the paper, neither per problem nor the family comparison, nor in tracking.
  Output o = runTebench("report '" + run.string() + "'");
  ASSERT_EQ(o.code, 0) << o.text;
  std::string report = slurp(run / "report.md");
  EXPECT_EQ(report.find("point-mass: motion time rises with ε²"), std::string::npos) << report;
  EXPECT_EQ(report.find("UCLA"), std::string::npos) << report;
  EXPECT_EQ(report.find("PMP shooting is far cheaper"), std::string::npos) << report;
  EXPECT_NE(report.find("so this report gives no verdict on the paper"), std::string::npos) << report;

  json claims = {{"paper", "Test (2000)"},
                 {"reference", "a test claims file"},
                 {"claims",
                  {{{"id", "mine"},
                    {"kind", "published_time_ratio"},
                    {"statement", "published ratio on the point mass"},
                    {"source", "test table 1"},
                    {"problems", {"point-mass"}},
                    {"eps2", 0.1},
                    {"published_time_optimal_s", 1.0},
                    {"published_time_energy_s", 2.5}},
                   {{"id", "other"},
                    {"kind", "published_time_ratio"},
                    {"statement", "a claim about another problem"},
                    {"source", "test table 2"},
                    {"problems", {"two-link-line"}},
                    {"eps2", 0.1},
                    {"published_time_optimal_s", 1.0},
                    {"published_time_energy_s", 2.0}}}}};
  const fs::path cf = dir_ / "claims.json";
  std::ofstream(cf) << claims.dump();
  o = runTebench("report '" + run.string() + "'", "TEBENCH_CLAIMS='" + cf.string() + "'");
  ASSERT_EQ(o.code, 0) << o.text;
  report = slurp(run / "report.md");
  EXPECT_NE(report.find("| Test (2000) claims |"), std::string::npos) << report;
  EXPECT_NE(report.find("published ratio on the point mass: T = 1 s → 2.5 s at ε² = 0.1"), std::string::npos)
      << report;
  EXPECT_EQ(report.find("a claim about another problem"), std::string::npos) << report;

  claims["claims"][0].erase("published_time_energy_s");
  std::ofstream(cf) << claims.dump();
  o = runTebench("report '" + run.string() + "'", "TEBENCH_CLAIMS='" + cf.string() + "'");
  EXPECT_EQ(o.code, 2) << o.text;
  EXPECT_NE(o.text.find(cf.string()), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("claims[0].published_time_energy_s"), std::string::npos) << o.text;
}
