// Sharded sweeps and their merge (`tebench run --shard K/N`, `tebench merge`, docs/cluster.md),
// and the runner's guards against silent data loss: case keys that include the method label,
// duplicate eps2, file names that collide after sanitising, two runs on one folder.
//
// Most tests run tebench-testing with the hidden closed-form method (fast, see
// tests/testing/test_methods.h); the quick-sweep tests run the real methods of the build, as 3
// shards one after another and with GNU parallel, and compare the merged run with an unsharded
// one through `tebench compare`.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>

#include "harness/results.h"
#include "harness/runner.h"
#include "problems/input_error.h"
#include "tests/testing/command.h"
#include "tests/testing/test_size.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::string kTebench = TEBENCH_TESTING_BINARY;
const std::string kData = TEBENCH_TEST_DATA_DIR;
const std::string kQuickSweep = kData + "/../../harness/sweeps/quick.json";
const std::string kPointMass = kData + "/../../problems/catalogue/point-mass.json";

using Output = tebench::testing::CommandOutput;

Output sh(const std::string& cmd) { return tebench::testing::runShell(cmd); }

Output tebench(const std::string& args) { return sh("'" + kTebench + "' " + args); }

std::string slurp(const fs::path& f) {
  std::ifstream in(f);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

using CaseId = std::tuple<std::string, std::string, double>;
CaseId idOf(const json& r) { return {r["problem"], r["method"], r["eps2"].get<double>()}; }

class ShardTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(fs::exists(kTebench)) << kTebench << " missing: build the tebench-testing target first";
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("tebench_shard_test_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const json& j) {
    const fs::path f = dir_ / name;
    std::ofstream(f) << j.dump(2);
    return f.string();
  }
  // Four entries of the closed-form method on point-mass, three eps2 each: 12 cases, 4 jobs.
  static json pointMassSweep() {
    json methods = json::array();
    for (int samples : {200, 300, 400, 500})
      methods.push_back({{"method", "test-pointmass"},
                         {"label", "pm" + std::to_string(samples)},
                         {"options", {{"samples", samples}}}});
    return json{{"name", "pm"},           {"problems", {"point-mass"}}, {"methods", methods},
                {"eps2", {0, 1e-3, 0.1}}, {"time_limit_s", 20},         {"evaluator", {{"intervals", 400}}},
                {"profile_points", 20}};
  }
  // Runs a sweep's shards 1..n one after another into out/; returns the shard folders, quoted.
  std::string runShards(const std::string& sweep, const fs::path& out, int n, const std::string& extra = "") {
    std::string folders;
    for (int k = 1; k <= n; ++k) {
      const Output o = tebench("run '" + sweep + "' --shard " + std::to_string(k) + "/" + std::to_string(n) +
                               " --output '" + out.string() + "' --no-figures " + extra);
      EXPECT_EQ(o.code, 0) << o.text;
      const std::string name = json::parse(slurp(sweep))["name"];
      folders += " '" + (out / (name + ".shard-" + std::to_string(k) + "-of-" + std::to_string(n))).string() + "'";
    }
    return folders;
  }
  fs::path dir_;
};

TEST(ShardSpec, ParsesKOfNAndRejectsEverythingElse) {
  const tebench::ShardSpec s = tebench::parseShard("2/3");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 3);
  EXPECT_EQ(tebench::parseShard("1/1").count, 1);
  EXPECT_EQ(tebench::runFolderName("quick", s), "quick.shard-2-of-3");
  EXPECT_EQ(tebench::runFolderName("quick", {}), "quick");
  for (const char* bad : {"", "3", "0/3", "4/3", "1/0", "-1/3", "1/-3", "a/b", "1/3x", " 1/3", "1/3/4", "+1/3",
                          "1/100001", "99999999999/3"}) {
    try {
      tebench::parseShard(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const tebench::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("--shard '" + std::string(bad) + "'"), std::string::npos) << e.what();
    }
  }
}

TEST(ShardSpec, AssignmentIsDeterministicCompleteAndBalanced) {
  std::vector<std::string> names;
  std::vector<size_t> cases;
  for (int p = 0; p < 8; ++p)
    for (const char* m : {"bangbang", "dp", "ipopt", "ipopt-time", "nlopt", "pmp", "toppra"}) {
      names.push_back("problem" + std::to_string(p) + "\n" + m);
      cases.push_back(static_cast<size_t>(2 + (p % 3)));  // 2 to 4 eps2 per problem
    }
  for (int n : {1, 2, 3, 7, 56, 60}) {
    const std::vector<int> a = tebench::shardAssignment(names, cases, n);
    EXPECT_EQ(a, tebench::shardAssignment(names, cases, n)) << "not deterministic for " << n;
    ASSERT_EQ(a.size(), names.size());
    std::vector<size_t> load(static_cast<size_t>(n), 0);
    for (size_t i = 0; i < a.size(); ++i) {
      ASSERT_GE(a[i], 1);
      ASSERT_LE(a[i], n);
      load[static_cast<size_t>(a[i] - 1)] += cases[i];
    }
    // Greedy on the least loaded shard: loads differ by at most the largest job (4 cases), and
    // with fewer jobs than shards the extra shards are empty.
    const auto [lo, hi] = std::minmax_element(load.begin(), load.end());
    if (n <= static_cast<int>(names.size())) {
      EXPECT_LE(*hi - *lo, 4u) << n << " shards";
    }
    // Mixed: with 7 shards over 7 methods, no shard holds a single method's jobs only.
    if (n == 7) {
      std::map<int, std::set<std::string>> methods;
      for (size_t i = 0; i < a.size(); ++i) methods[a[i]].insert(names[i].substr(names[i].find('\n') + 1));
      for (const auto& [k, ms] : methods) EXPECT_GT(ms.size(), 1u) << "shard " << k;
    }
  }
  // The order of the jobs in the sweep does not move a job to another shard (hash order).
  std::vector<std::string> rev(names.rbegin(), names.rend());
  std::vector<size_t> rev_cases(cases.rbegin(), cases.rend());
  const std::vector<int> a = tebench::shardAssignment(names, cases, 3), b = tebench::shardAssignment(rev, rev_cases, 3);
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[a.size() - 1 - i]) << names[i];
}

TEST(ShardFileNames, NamesThatCollideWhenSanitisedStayApart) {
  using tebench::fileSafe;
  EXPECT_EQ(fileSafe("two-link-line"), "two-link-line");  // plain names keep the committed file names
  EXPECT_EQ(fileSafe("pm_x"), "pm_x");
  const std::string h = fileSafe("pm x");
  EXPECT_NE(h, fileSafe("pm_x"));
  EXPECT_EQ(h.rfind("pm_x-h", 0), 0u) << h;
  EXPECT_EQ(h.size(), std::string("pm_x-h").size() + 8);
  EXPECT_NE(fileSafe("pm x"), fileSafe("pm/x"));
  EXPECT_NE(fileSafe(h), h);  // a plain name of the hashed form is hashed too
  EXPECT_NE(fileSafe(""), "");
  const auto slug = [](const std::string& p, const std::string& m) {
    return tebench::caseSlug(json{{"problem", p}, {"method", m}, {"eps2", 1e-3}});
  };
  EXPECT_EQ(slug("point-mass", "dp"), "point-mass__dp__0.001");
  EXPECT_NE(slug("pm x", "dp"), slug("pm_x", "dp"));
  EXPECT_NE(slug("a__b", "c"), slug("a", "b__c"));
  EXPECT_NE(slug("p", "dp N=200"), slug("p", "dp N_200"));
}

TEST_F(ShardTest, ShardsAreResumableAndMergeToTheUnshardedRun) {
  const std::string sweep = write("pm.json", pointMassSweep());
  const fs::path out = dir_ / "out";
  Output o = tebench("run '" + sweep + "' --output '" + (dir_ / "whole").string() + "' --no-figures -j 2");
  ASSERT_EQ(o.code, 0) << o.text;
  const std::string shards = runShards(sweep, out, 3, "-j 2");
  // Each shard is a run folder of its own: provenance with the shard and the sweep's case list.
  std::map<CaseId, int> shard_of;
  std::map<std::string, std::set<int>> shards_of_job;
  for (int k = 1; k <= 3; ++k) {
    const fs::path f = out / ("pm.shard-" + std::to_string(k) + "-of-3");
    const json prov = json::parse(slurp(f / "provenance.json"));
    EXPECT_EQ(prov["shard"]["index"], k);
    EXPECT_EQ(prov["shard"]["count"], 3);
    EXPECT_EQ(prov["shard"]["sweep_cases"].size(), 12u);
    EXPECT_EQ(prov["complete"], true);
    for (const json& r : tebench::readResults(f.string())) {
      EXPECT_TRUE(shard_of.emplace(idOf(r), k).second) << "case in two shards: " << r.dump();
      shards_of_job[r["method"]].insert(k);
      EXPECT_TRUE(fs::exists(f / r["profile_file"].get<std::string>())) << r.dump();
    }
  }
  EXPECT_EQ(shard_of.size(), 12u);
  for (const auto& [job, ks] : shards_of_job) EXPECT_EQ(ks.size(), 1u) << "job " << job << " split over shards";
  // Resumable like any run; the same shard again does nothing.
  o = tebench("run '" + sweep + "' --shard 2/3 --output '" + out.string() + "' --no-figures -j 2");
  ASSERT_EQ(o.code, 0) << o.text;
  EXPECT_NE(o.text.find("shard 2 of 3 (12 cases in all)"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("already done with the same inputs, 0 to run"), std::string::npos) << o.text;

  o = tebench("merge" + shards + " --output '" + out.string() + "'");
  ASSERT_EQ(o.code, 0) << o.text;
  const fs::path merged = out / "pm";
  const auto whole = tebench::readResults((dir_ / "whole" / "pm").string());
  const auto recs = tebench::readResults(merged.string());
  ASSERT_EQ(recs.size(), 12u);
  // As if run at once: the same cases in the same order with the same keys and values (the
  // closed form is exact: equal to the last bit), gaps over every method, and a profile each.
  for (size_t i = 0; i < recs.size(); ++i) {
    EXPECT_EQ(idOf(recs[i]), idOf(whole[i]));
    for (const char* k : {"key", "status", "cost", "motion_time", "energy", "gap", "best_cost", "feasible"})
      EXPECT_EQ(recs[i][k], whole[i][k]) << k << " of " << recs[i].dump();
    const json prof = json::parse(slurp(merged / recs[i]["profile_file"].get<std::string>()));
    EXPECT_EQ(prof["method"], recs[i]["method"]);
  }
  EXPECT_TRUE(fs::exists(merged / "profiles" / "mvc__point-mass.json"));
  EXPECT_TRUE(fs::exists(merged / "report.md"));
  const json prov = json::parse(slurp(merged / "provenance.json"));
  EXPECT_FALSE(prov.contains("shard"));
  EXPECT_EQ(prov["complete"], true);
  EXPECT_EQ(prov["cases_planned"], 12);
  ASSERT_EQ(prov["merged_from"].size(), 3u);
  std::set<int> indices;
  for (const json& s : prov["merged_from"]) indices.insert(s["index"].get<int>());
  EXPECT_EQ(indices, (std::set<int>{1, 2, 3}));
  EXPECT_NE(slurp(merged / "report.md").find("merged from 3 shard"), std::string::npos);
  o = tebench("compare '" + (dir_ / "whole" / "pm").string() + "' '" + merged.string() + "' --strict");
  EXPECT_EQ(o.code, 0) << o.text;
  EXPECT_NE(o.text.find("compared 12 case(s): 0 regression(s), 0 other change(s)"), std::string::npos) << o.text;
  // The keys are the unsharded run's: resuming the merged folder without --shard has nothing to do.
  o = tebench("run '" + sweep + "' --output '" + out.string() + "' --no-figures -j 2");
  ASSERT_EQ(o.code, 0) << o.text;
  EXPECT_NE(o.text.find("12 already done with the same inputs, 0 to run"), std::string::npos) << o.text;
  // More shards than jobs: the extra shard is a complete, empty run folder, and merge accepts it.
  json one = pointMassSweep();
  one["name"] = "one";
  one["methods"] = {one["methods"][0]};
  const std::string two = runShards(write("one.json", one), dir_ / "two", 2);
  o = tebench("merge" + two + " --output '" + (dir_ / "two").string() + "' --no-figures");
  ASSERT_EQ(o.code, 0) << o.text;
  EXPECT_EQ(tebench::readResults((dir_ / "two" / "one.shard-1-of-2").string()).size() +
                tebench::readResults((dir_ / "two" / "one.shard-2-of-2").string()).size(),
            3u);
  EXPECT_EQ(tebench::readResults((dir_ / "two" / "one").string()).size(), 3u);
}

TEST_F(ShardTest, MergeRefusesShardsThatDoNotMakeOneRun) {
  const std::string sweep = write("pm.json", pointMassSweep());
  const fs::path out = dir_ / "out";
  runShards(sweep, out, 2);
  const fs::path s1 = out / "pm.shard-1-of-2", s2 = out / "pm.shard-2-of-2";
  const std::string q1 = " '" + s1.string() + "'", q2 = " '" + s2.string() + "'";
  const fs::path dst = dir_ / "merged";
  const auto merge = [&](const std::string& folders) {
    return tebench("merge" + folders + " --output '" + dst.string() + "' --no-figures");
  };
  const auto expectError = [&](const Output& o, const std::vector<std::string>& parts) {
    EXPECT_EQ(o.code, 2) << o.text;
    for (const auto& p : parts) EXPECT_NE(o.text.find(p), std::string::npos) << "'" << p << "' not in: " << o.text;
    EXPECT_FALSE(fs::exists(dst)) << "merge wrote a folder despite the error: " << o.text;
  };
  // A missing shard: its cases are listed.
  Output o = merge(q1);
  expectError(o, {"missing", "(shard 2 of 2, not given)"});
  const size_t shard2_cases = tebench::readResults(s2.string()).size();
  EXPECT_NE(o.text.find(std::to_string(shard2_cases) + " case(s) missing"), std::string::npos) << o.text;
  // A shard given twice.
  expectError(merge(q1 + q1 + q2), {"shard 1 of 2 is given twice"});
  // A copy of a shard that holds a case of the other shard: listed as duplicated.
  const fs::path dup = dir_ / "dup" / s1.filename();
  fs::create_directories(dup.parent_path());
  fs::copy(s1, dup, fs::copy_options::recursive);
  auto recs = tebench::readResults(dup.string());
  const json stolen = tebench::readResults(s2.string()).front();
  recs.push_back(stolen);
  tebench::writeResults(dup.string(), recs);
  o = merge(" '" + dup.string() + "'" + q2);
  expectError(o, {"1 case(s) duplicated", stolen["method"].get<std::string>(), dup.string(), s2.string()});
  // Mutated copies of shard 2: each field names the folder's provenance and the field.
  const auto mutated = [&](const std::string& tag, const std::function<void(json&)>& change) {
    const fs::path f = dir_ / tag / s2.filename();
    fs::create_directories(f.parent_path());
    fs::copy(s2, f, fs::copy_options::recursive);
    json prov = json::parse(slurp(f / "provenance.json"));
    change(prov);
    std::ofstream(f / "provenance.json") << prov.dump(2);
    return " '" + f.string() + "'";
  };
  const std::string prov2 = "provenance.json";
  expectError(merge(q1 + mutated("build", [](json& p) { p["binary_hash"] = "0123456789abcdef"; })),
              {"build/" + s2.filename().string() + "/" + prov2, "binary_hash", "different builds"});
  expectError(merge(q1 + mutated("sweep", [](json& p) { p["sweep"] = p["sweep"].get<std::string>() + " "; })),
              {"sweep/" + s2.filename().string() + "/" + prov2, ": sweep:", "different sweep file content"});
  expectError(merge(q1 + mutated("problem", [](json& p) { p["shard"]["problem_hashes"]["point-mass"] = "x"; })),
              {"shard.problem_hashes.point-mass", "different file content"});
  expectError(merge(q1 + mutated("count", [](json& p) { p["shard"]["count"] = 3; })), {"shard.count"});
  expectError(merge(q1 + mutated("running", [](json& p) { p["complete"] = false; })),
              {"running/" + s2.filename().string() + "/" + prov2, "complete", "has not finished", "--shard 2/2"});
  expectError(merge(q1 + mutated("plain", [](json& p) { p.erase("shard"); })), {"shard: missing", "not a shard"});
  expectError(merge(q1 + " '" + (dir_ / "nowhere").string() + "'"), {"nowhere", "not a run folder"});
  // Nothing above was written; the good pair merges.
  o = merge(q1 + q2);
  EXPECT_EQ(o.code, 0) << o.text;
  EXPECT_EQ(tebench::readResults((dst / "pm").string()).size(), 12u);
}

TEST_F(ShardTest, EntriesWithCoincidingOptionsAreTwoCases) {
  // With two workers the harness adds threads=1 to the first entry: both then run with the same
  // effective options, and only the label tells them apart.
  json s = pointMassSweep();
  s["methods"] = {{{"method", "test-pointmass"}},
                  {{"method", "test-pointmass"}, {"label", "twin"}, {"options", {{"threads", 1}}}}};
  const fs::path out = dir_ / "out";
  const Output o = tebench("run '" + write("pm.json", s) + "' --output '" + out.string() + "' --no-figures -j 2");
  ASSERT_EQ(o.code, 0) << o.text;
  const auto recs = tebench::readResults((out / "pm").string());
  ASSERT_EQ(recs.size(), 6u) << o.text;
  std::set<std::string> keys, profiles;
  std::map<std::string, int> per_label;
  for (const auto& r : recs) {
    EXPECT_EQ(r["options"].get<std::string>().find("threads=1"), 0u) << r.dump();
    keys.insert(r["key"]);
    profiles.insert(r["profile_file"]);
    ++per_label[r["method"]];
  }
  EXPECT_EQ(keys.size(), 6u);
  EXPECT_EQ(profiles.size(), 6u);
  EXPECT_EQ(per_label, (std::map<std::string, int>{{"test-pointmass", 3}, {"twin", 3}}));
}

TEST_F(ShardTest, DuplicateEps2InAProblemFileIsNotASecondCase) {
  json prob = json::parse(slurp(kPointMass));
  prob["eps2"] = {0, 0.1, 0.1, 1e-3, 0};
  json s = pointMassSweep();
  s.erase("eps2");  // the problem's own list
  s["problems"] = {write("dup-eps2.json", prob)};
  const fs::path out = dir_ / "out";
  const Output o = tebench("run '" + write("pm.json", s) + "' --output '" + out.string() + "' --no-figures");
  // Rejected (the problem file's validation) or run once per value with a note: never two
  // records for one case, never a lost one.
  if (o.code == 2) {
    EXPECT_NE(o.text.find("eps2"), std::string::npos) << o.text;
    return;
  }
  ASSERT_EQ(o.code, 0) << o.text;
  EXPECT_NE(o.text.find("note: problem 'point-mass': eps2 0.1 is listed more than once"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("note: problem 'point-mass': eps2 0 is listed more than once"), std::string::npos) << o.text;
  const auto recs = tebench::readResults((out / "pm").string());
  std::map<CaseId, int> n;
  for (const auto& r : recs) ++n[idOf(r)];
  EXPECT_EQ(n.size(), 12u);  // 4 methods x 3 distinct eps2
  for (const auto& [id, count] : n) EXPECT_EQ(count, 1) << std::get<1>(id) << " " << std::get<2>(id);
  const json prov = json::parse(slurp(out / "pm" / "provenance.json"));
  EXPECT_EQ(prov["notes"].size(), 2u);
}

TEST_F(ShardTest, NamesThatCollideWhenSanitisedGetTheirOwnFiles) {
  json a = json::parse(slurp(kPointMass)), b = a;
  a["name"] = "pm x";
  b["name"] = "pm_x";
  b["path"]["end"] = {3.0};  // another problem: another profile and maximum-velocity curve
  json s = pointMassSweep();
  s["problems"] = {write("a.json", a), write("b.json", b)};
  s["methods"] = {{{"method", "test-pointmass"}, {"label", "m x"}}, {{"method", "test-pointmass"}, {"label", "m_x"}}};
  s["eps2"] = {0};
  const fs::path out = dir_ / "out", run = out / "pm";
  Output o = tebench("run '" + write("pm.json", s) + "' --output '" + out.string() + "' --no-figures");
  ASSERT_EQ(o.code, 0) << o.text;
  const auto recs = tebench::readResults(run.string());
  ASSERT_EQ(recs.size(), 4u);
  std::set<std::string> files;
  for (const auto& r : recs) {
    files.insert(r["profile_file"]);
    const json prof = json::parse(slurp(run / r["profile_file"].get<std::string>()));
    EXPECT_EQ(prof["problem"], r["problem"]) << r["profile_file"];
    EXPECT_EQ(prof["method"], r["method"]) << r["profile_file"];
  }
  EXPECT_EQ(files.size(), 4u);
  std::set<std::string> mvc;
  for (const char* p : {"pm x", "pm_x"}) {
    const fs::path f = run / "profiles" / ("mvc__" + tebench::fileSafe(p) + ".json");
    ASSERT_TRUE(fs::exists(f)) << f;
    EXPECT_EQ(json::parse(slurp(f))["problem"], p);
    mvc.insert(f.filename().string());
  }
  EXPECT_EQ(mvc.size(), 2u);
  // The report's figures: one phase figure per problem.
  if (std::system("command -v gnuplot >/dev/null 2>&1") == 0) {
    o = tebench("report '" + run.string() + "'");
    ASSERT_EQ(o.code, 0) << o.text;
    for (const char* p : {"pm x", "pm_x"}) {
      const std::string fig = "phase_" + tebench::fileSafe(p) + ".png";
      EXPECT_TRUE(fs::exists(run / "figures" / fig)) << fig;
      EXPECT_NE(slurp(run / "report.md").find("figures/" + fig), std::string::npos) << fig;
    }
  }
}

TEST_F(ShardTest, SecondRunOnTheSameFolderIsRefused) {
  // The first run's only case hangs until the harness kills it after time_limit_s: the window in
  // which a second run starts.
  json s = pointMassSweep();
  s["methods"] = {{{"method", "test-pointmass"}, {"options", {{"hang_at", 0.1}}}}};
  s["eps2"] = {0.1};
  // The window. 2.5 s was too short in the sanitizer build on a loaded machine (the second
  // process reached the lock after the first had finished); the second run needs well under 1 s
  // in Release, ~3 s there.
  s["time_limit_s"] = 10.0;
  const std::string sweep = write("pm.json", s);
  const fs::path out = dir_ / "out", lock = out / "pm" / ".tebench.lock";
  const pid_t first = ::fork();
  ASSERT_GE(first, 0);
  if (first == 0) {
    const std::string o = out.string();
    std::freopen("/dev/null", "w", stdout);
    ::execl(kTebench.c_str(), kTebench.c_str(), "run", sweep.c_str(), "--output", o.c_str(), "--no-figures",
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  const std::string holder = "pid " + std::to_string(first) + " ";
  for (int i = 0; i < 3000 && slurp(lock).find(holder) == std::string::npos; ++i)  // up to 30 s
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_NE(slurp(lock).find(holder), std::string::npos) << "the first run did not take the lock";
  const Output second = tebench("run '" + sweep + "' --output '" + out.string() + "' --no-figures");
  int status = 0;
  ::waitpid(first, &status, 0);
  EXPECT_EQ(second.code, 2) << second.text;
  EXPECT_NE(second.text.find("in use by another tebench process (" + holder), std::string::npos) << second.text;
  EXPECT_NE(second.text.find((out / "pm").string()), std::string::npos) << second.text;
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
  // The first run's result is whole; the lock file stays and blocks nobody once its holder ended.
  const auto recs = tebench::readResults((out / "pm").string());
  ASSERT_EQ(recs.size(), 1u);
  EXPECT_EQ(recs[0]["status"], "timeout");
  EXPECT_TRUE(fs::exists(lock));
  const Output third = tebench("run '" + sweep + "' --output '" + out.string() + "' --no-figures");
  EXPECT_EQ(third.code, 0) << third.text;
  EXPECT_NE(third.text.find("1 already done"), std::string::npos) << third.text;
}

// The quick sweep with every real method of the build: sharded and merged, it is the unsharded run.
class QuickSweepShardTest : public ShardTest {
 protected:
  void compareWithUnsharded(const fs::path& merged) {
    const Output whole =
        tebench("run '" + kQuickSweep + "' --output '" + (dir_ / "whole").string() + "' --no-figures -j 2");
    ASSERT_EQ(whole.code, 0) << whole.text;
    const std::string a = (dir_ / "whole" / "quick").string(), b = merged.string();
    for (const auto& [x, y] : {std::make_pair(a, b), std::make_pair(b, a)}) {
      const Output o = tebench("compare '" + x + "' '" + y + "'");
      EXPECT_EQ(o.code, 0) << o.text;
      EXPECT_NE(o.text.find(" 0 regression(s)"), std::string::npos) << o.text;
      EXPECT_EQ(o.text.find("only in"), std::string::npos) << o.text;
    }
    EXPECT_EQ(tebench::readResults(a).size(), tebench::readResults(b).size());
  }
};

TEST_F(QuickSweepShardTest, ThreeShardsMergeToTheUnshardedRun) {
  const fs::path out = dir_ / "shards";
  const std::string shards = runShards(kQuickSweep, out, 3, "-j 2");
  const Output o = tebench("merge" + shards + " --output '" + out.string() + "' --no-figures");
  ASSERT_EQ(o.code, 0) << o.text;
  compareWithUnsharded(out / "quick");
}

TEST_F(QuickSweepShardTest, GnuParallelShardsMergeToTheUnshardedRun) {
  // The same tebench code as ThreeShardsMergeToTheUnshardedRun, started by GNU parallel instead:
  // nothing of ours that the sanitizers could check is new here (113 s of a loaded machine there).
  if (tebench::testing::kSanitizerBuild) GTEST_SKIP() << "runs the code of ThreeShardsMergeToTheUnshardedRun: Release pass only";
  if (std::system("command -v parallel >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "GNU parallel is not installed (Debian package `parallel`, installed by scripts/install-deps.sh)";
  const fs::path out = dir_ / "shards";
  // -S ':' is the local machine through the same --sshlogin path as a list of remote hosts.
  Output o = sh("parallel --will-cite --halt now,fail=1 -S : -j 3 '" + kTebench + "' run '" + kQuickSweep +
                "' --shard {}/3 --output '" + out.string() + "' --no-figures -j 2 ::: 1 2 3");
  ASSERT_EQ(o.code, 0) << o.text;
  o = tebench("merge '" + out.string() + "'/quick.shard-*-of-3 --output '" + out.string() + "' --no-figures");
  ASSERT_EQ(o.code, 0) << o.text;
  EXPECT_NE(o.text.find("3 shard(s)"), std::string::npos) << o.text;
  compareWithUnsharded(out / "quick");
}

}  // namespace
