// Stored references and work-precision: the sweep's resolution expansion, Richardson
// extrapolation, the time-to-accuracy table on synthetic records, the reference file format, a
// cheap regeneration against the point-mass closed forms and on two-link-line, and the committed
// reference files (format, problem hash, agreement with a fresh cheap solve within the bars).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "harness/reference.h"
#include "harness/report_figures.h"
#include "harness/report_run.h"
#include "harness/results.h"
#include "harness/sweep.h"
#include "harness/work_precision.h"
#include "problems/input_error.h"
#include "problems/problem_file.h"
#include "tests/testing/closed_forms.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using tebench::InputError;

// point-mass.json: m = 2 kg, D = 1.5 m, |tau| <= 10 N.
constexpr double kMass = 2.0, kDistance = 1.5, kForce = 10.0;

std::string expectInputError(const std::string& text) {
  try {
    tebench::parseSweep(text, "wp.json");
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError for " << text;
  return "";
}

TEST(SweepResolutions, ExpandIntoLabelledVariantsInOrder) {
  const tebench::Sweep sw = tebench::parseSweep(
      R"({"name": "wp", "problems": ["point-mass"], "methods": [
          {"method": "ipopt", "options": {"tol": 1e-9}, "resolutions": {"N": [400, 100, 200]}},
          {"method": "pmp", "label": "shoot", "resolutions": {"rtol": [1e-6, "1e-8"]}},
          "dp"]})",
      "wp.json");
  ASSERT_EQ(sw.methods.size(), 6u);
  const std::vector<std::string> labels = {"ipopt N=400", "ipopt N=100", "ipopt N=200",
                                           "shoot rtol=1e-06", "shoot rtol=1e-8", "dp"};
  for (size_t k = 0; k < labels.size(); ++k) EXPECT_EQ(sw.methods[k].label, labels[k]);
  EXPECT_EQ(sw.methods[1].family, "ipopt");
  EXPECT_EQ(sw.methods[1].resolution, "N=100");
  EXPECT_EQ(sw.methods[1].options.at("N"), "100");
  EXPECT_EQ(sw.methods[1].options.at("tol"), "1e-09");  // the entry's options stay
  EXPECT_EQ(sw.methods[3].family, "shoot");
  EXPECT_EQ(sw.methods[3].method, "pmp");
  EXPECT_EQ(sw.methods[5].family, "dp");
  EXPECT_EQ(sw.methods[5].resolution, "");
}

TEST(SweepResolutions, BadListsNameTheField) {
  const std::string head = R"({"name": "wp", "problems": ["point-mass"], "methods": [)";
  EXPECT_NE(expectInputError(head + R"({"method": "ipopt", "resolutions": {"N": [100], "tol": [1e-8]}}]})")
                .find("methods[0].resolutions"),
            std::string::npos);
  EXPECT_NE(expectInputError(head + R"({"method": "ipopt", "resolutions": {"N": []}}]})").find("non-empty"),
            std::string::npos);
  EXPECT_NE(expectInputError(head + R"({"method": "ipopt", "options": {"N": 5}, "resolutions": {"N": [10]}}]})")
                .find("also set in options"),
            std::string::npos);
  EXPECT_NE(expectInputError(head + R"({"method": "ipopt", "resolutions": {"N": [10, 10]}}]})").find("twice"),
            std::string::npos);
  // The method's own option reader rejects a bad value, named by its place in the list.
  const std::string bad = expectInputError(head + R"({"method": "ipopt", "resolutions": {"N": [100, "abc"]}}]})");
  EXPECT_NE(bad.find("methods[0].resolutions.N[1]"), std::string::npos) << bad;
  // A variant label that collides with another entry's.
  EXPECT_NE(expectInputError(head + R"({"method": "ipopt", "resolutions": {"N": [10]}},
                                        {"method": "ipopt", "label": "ipopt N=10"}]})")
                .find("used twice"),
            std::string::npos);
}

TEST(Richardson, RecoversTheLimitAndOrderOfASecondOrderSequence) {
  std::vector<double> v;
  for (double n : {250.0, 500.0, 1000.0, 2000.0}) v.push_back(3.0 + 7.0 / (n * n) - 40.0 / (n * n * n));
  const tebench::Extrapolation x = tebench::richardson(v);
  ASSERT_TRUE(x.ok);
  EXPECT_NEAR(x.order, 2.0, 0.01);
  // The leading term removed: what remains (the third-order term, and the measured order being
  // 1.99 rather than 2) is under 1% of the finest value's error, 1.75e-6.
  EXPECT_GT(std::abs(v.back() - 3.0), 1.7e-6);
  EXPECT_LT(std::abs(x.value - 3.0), 1e-2 * std::abs(v.back() - 3.0));
}

TEST(Richardson, RefusesASequenceOutsideItsAsymptoticRange) {
  EXPECT_FALSE(tebench::richardson({1.0, 1.1, 1.05}).ok);   // sign change
  EXPECT_FALSE(tebench::richardson({1.0, 1.1, 1.19}).ok);   // not shrinking
  EXPECT_FALSE(tebench::richardson({1.0, 1.1}).ok);         // too short
  // ipopt's sequence on two-link-line at eps2 = 0 (N = 250 ... 2000): the order drifts from 1.92
  // to 1.15 between the last levels, so no extrapolation is trusted.
  const tebench::Extrapolation drift =
      tebench::richardson({0.4395281800829106, 0.4395428209243195, 0.439546697979385, 0.439548447854774});
  EXPECT_FALSE(drift.ok);
  EXPECT_NEAR(drift.previous_order, 1.92, 0.01);
  EXPECT_NEAR(drift.order, 1.15, 0.01);
  const tebench::Extrapolation same = tebench::richardson({1.0, 1.0, 1.0});
  EXPECT_TRUE(same.ok);
  EXPECT_EQ(same.value, 1.0);
}

json rec(const std::string& family, const std::string& label, double eps2, double err, double time,
         double violation = 0.0, const std::string& status = "solved") {
  return {{"problem", "p"},  {"method", label},        {"method_family", family},        {"eps2", eps2},
          {"status", status}, {"ref_error", err},      {"solve_time_s", time},         {"max_torque_violation", violation},
          {"max_velocity_violation", 0.0}};
}

TEST(TimeToAccuracy, MedianOfTheCheapestCertifiedVariantPerEps2) {
  std::vector<json> recs = {
      // eps2 = 0: N=100 reaches 1e-3 at 0.1 s, N=400 reaches 1e-6 at 0.4 s.
      rec("ipopt", "ipopt N=100", 0.0, 5e-4, 0.1), rec("ipopt", "ipopt N=400", 0.0, -5e-7, 0.4),
      // eps2 = 1: N=100 is infeasible (not counted) although accurate; N=400 reaches 1e-3 only.
      rec("ipopt", "ipopt N=100", 1.0, 1e-8, 0.2, 1e-3), rec("ipopt", "ipopt N=400", 1.0, 2e-4, 0.5),
      // eps2 = 2: the cheap variant failed; only N=400 solved, at 1e-7.
      rec("ipopt", "ipopt N=100", 2.0, 0.0, 0.05, 0.0, "numerical_failure"), rec("ipopt", "ipopt N=400", 2.0, 1e-7, 0.3),
      // another family: never better than 1e-2.
      rec("dp", "dp stages=10", 0.0, 2e-2, 0.01)};
  const std::map<double, double> bars = {{0.0, 1e-10}, {1.0, 1e-10}, {2.0, 1e-10}};
  const tebench::TimeToAccuracy a3 = tebench::timeToAccuracy(recs, "p", "ipopt", bars, 1e-3);
  EXPECT_EQ(a3.reached, 3);
  EXPECT_EQ(a3.eps2_count, 3);
  EXPECT_DOUBLE_EQ(a3.median_time, 0.3);  // median of 0.1, 0.5, 0.3
  const tebench::TimeToAccuracy a6 = tebench::timeToAccuracy(recs, "p", "ipopt", bars, 1e-6);
  EXPECT_EQ(a6.reached, 2);
  EXPECT_DOUBLE_EQ(a6.median_time, 0.35);  // 0.4 and 0.3
  const tebench::TimeToAccuracy a9 = tebench::timeToAccuracy(recs, "p", "ipopt", bars, 1e-9);
  EXPECT_EQ(a9.reached, 0);
  EXPECT_TRUE(std::isnan(a9.median_time));
  EXPECT_EQ(tebench::timeToAccuracy(recs, "p", "dp", bars, 1e-3).reached, 0);
  // A reference whose bar exceeds the target certifies nothing at that eps2.
  const std::map<double, double> loose = {{0.0, 1e-5}, {1.0, 1e-10}, {2.0, 1e-10}};
  EXPECT_EQ(tebench::timeToAccuracy(recs, "p", "ipopt", loose, 1e-6).reached, 1);
  // A record's own "feasible" wins over its violations.
  recs[2]["feasible"] = true;
  EXPECT_EQ(tebench::timeToAccuracy(recs, "p", "ipopt", bars, 1e-6).reached, 3);
}

TEST(WorkPrecision, DiagramEps2AreTimeOptimalSaturatedAndSmooth) {
  EXPECT_EQ(tebench::workPrecisionEps2({0, 1e-6, 1e-5, 5.8e-5, 1e-4, 1e-3, 1}), (std::vector<double>{0, 1e-4, 1}));
  EXPECT_EQ(tebench::workPrecisionEps2({0.01, 1}), (std::vector<double>{0.01, 1}));
  EXPECT_TRUE(tebench::hasResolutions({rec("a", "a x=1", 0, 0, 0), rec("a", "a x=2", 0, 0, 0)}));
  EXPECT_FALSE(tebench::hasResolutions({rec("a", "a", 0, 0, 0), rec("b", "b", 0, 0, 0)}));
}

tebench::ReferenceSet sampleSet() {
  tebench::ReferenceSet s;
  s.problem = "p";
  s.problem_hash = "0123456789abcdef";
  s.command = "tebench reference p";
  tebench::ReferenceValue v;
  v.eps2 = 1e-3;
  v.motion_time = 1.2;
  v.cost = 1.5;
  v.time_error = 1e-9;
  v.cost_error = 2e-9;
  v.note = "made by hand";
  v.estimates.push_back({"pmp rtol=1e-12", "solved", 1.2, 1.5, 1e-12, 0.01});
  s.values.push_back(v);
  return s;
}

std::string parseError(const json& j) {
  try {
    tebench::parseReferences(j, "r.json");
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError for " << j.dump();
  return "";
}

// A run folder with the given records (problem "p", sampleSet()'s reference at eps2 = 1e-3).
fs::path writeRunFolder(const std::string& name, const std::vector<json>& recs, const json& provenance) {
  const fs::path dir = fs::temp_directory_path() / ("tebench_baseline_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  tebench::writeFileAtomic((dir / "results.json").string(), json(recs).dump());
  tebench::writeFileAtomic((dir / "references.json").string(), json::array({tebench::toJson(sampleSet())}).dump());
  tebench::writeFileAtomic((dir / "provenance.json").string(), provenance.dump());
  return dir;
}

TEST(WorkPrecision, BaselineRatiosAreThisRunsTimeOverTheBaselines) {
  const double e = 1e-3;  // sampleSet()'s eps2, bar 2e-9
  // Baseline: ipopt reaches 1e-3 at 0.4 s and 1e-6 at 0.8 s; dp and nlopt 1e-3 only (0.2 s, 0.1 s);
  // ipopt-time is in the baseline only.
  const fs::path old_dir = writeRunFolder(
      "old",
      {rec("ipopt", "ipopt N=100", e, 5e-4, 0.4), rec("ipopt", "ipopt N=400", e, 5e-7, 0.8),
       rec("dp", "dp stages=10", e, 5e-4, 0.2), rec("nlopt", "nlopt c=10", e, 5e-4, 0.1),
       rec("ipopt-time", "ipopt-time N=10", e, 5e-4, 0.1)},
      {{"git_commit", "0123456789abcdef0123"}, {"date", "2026-12-16T18:43:38Z"}, {"elapsed_s", 110.5}, {"workers", 2}});
  // This run: ipopt twice as fast; dp's cheap variant is infeasible, its finer one reaches 1e-6 (new)
  // and 1e-3 at 1.5x the time; nlopt no longer reaches 1e-3; toppra is new.
  const fs::path new_dir = writeRunFolder(
      "new",
      {rec("ipopt", "ipopt N=100", e, 5e-4, 0.2), rec("ipopt", "ipopt N=400", e, 5e-7, 0.4),
       rec("dp", "dp stages=10", e, 5e-4, 0.05, 1e-3), rec("dp", "dp stages=20", e, 5e-7, 0.3),
       rec("nlopt", "nlopt c=10", e, 2e-2, 0.1), rec("toppra", "toppra N=10", e, 5e-4, 0.01)},
      {{"git_commit", "fedcba9876543210fedc"}});
  tebench::writeBaseline(new_dir.string(), old_dir.string());
  const json base = tebench::readJson(new_dir / "baseline.json");
  ASSERT_TRUE(base.is_object());
  EXPECT_EQ(base["git_commit"], "0123456789abcdef0123");
  EXPECT_EQ(base["elapsed_s"], 110.5);
  EXPECT_EQ(base["time_to_accuracy"]["p"]["ipopt"][1]["median_time"], 0.8);
  EXPECT_TRUE(base["time_to_accuracy"]["p"]["ipopt"][2]["median_time"].is_null());
  // The baseline's folder is not needed any more: the report reads baseline.json only.
  fs::remove_all(old_dir);
  const tebench::Run run = tebench::loadRun(new_dir.string());
  std::ostringstream md;
  tebench::writeWorkPrecision(md, run, tebench::FigureSet{}, new_dir / "figures");
  const std::string text = md.str();
  EXPECT_NE(text.find("commit `0123456789ab`"), std::string::npos) << text;
  EXPECT_NE(text.find("| ipopt | 0.5× (0.2 / 0.4 s) | 0.5× (0.4 / 0.8 s) | – |"), std::string::npos) << text;
  EXPECT_NE(text.find("| dp | 1.5× (0.3 / 0.2 s) | reached (the baseline never did) | – |"), std::string::npos) << text;
  EXPECT_NE(text.find("| nlopt | **not reached** (the baseline: 0.1 s) | – | – |"), std::string::npos) << text;
  EXPECT_NE(text.find("| toppra | – (not in the baseline) | – | – |"), std::string::npos) << text;
  EXPECT_EQ(text.find("| ipopt-time |"), std::string::npos) << "a family of the baseline only is not a row of this run";
  // --no-baseline removes it, and the report has no comparison then.
  EXPECT_TRUE(tebench::removeBaseline(new_dir.string()));
  EXPECT_FALSE(tebench::removeBaseline(new_dir.string()));
  std::ostringstream plain;
  tebench::writeWorkPrecision(plain, tebench::loadRun(new_dir.string()), tebench::FigureSet{}, new_dir / "figures");
  EXPECT_EQ(plain.str().find("baseline"), std::string::npos) << plain.str();
  fs::remove_all(new_dir);
}

TEST(WorkPrecision, BaselineWithoutResultsOrResolutionsIsAnInputErrorNamingIt) {
  const fs::path dir = writeRunFolder("target", {rec("ipopt", "ipopt N=100", 1e-3, 5e-4, 0.2)}, json::object());
  const fs::path missing = dir / "no-such-run";
  try {
    tebench::writeBaseline(dir.string(), missing.string());
    ADD_FAILURE() << "no InputError for a missing baseline";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no-such-run"), std::string::npos) << e.what();
  }
  const fs::path single = writeRunFolder("single", {rec("ipopt", "ipopt", 1e-3, 5e-4, 0.2)}, json::object());
  try {
    tebench::writeBaseline(dir.string(), single.string());
    ADD_FAILURE() << "no InputError for a baseline without resolutions";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("several resolutions"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "baseline.json"));
  fs::remove_all(dir);
  fs::remove_all(single);
}

TEST(ReferenceFormat, RoundTripsAndRejectsBadFilesNamingTheField) {
  const json j = tebench::toJson(sampleSet());
  const tebench::ReferenceSet back = tebench::parseReferences(j, "r.json");
  ASSERT_EQ(back.values.size(), 1u);
  EXPECT_EQ(back.values[0].cost, 1.5);
  EXPECT_EQ(back.values[0].cost_error, 2e-9);
  EXPECT_EQ(back.values[0].estimates[0].source, "pmp rtol=1e-12");
  ASSERT_NE(back.find(1e-3), nullptr);
  EXPECT_EQ(back.find(1e-4), nullptr);

  json bad = j;
  bad["format"] = "other";
  EXPECT_NE(parseError(bad).find("r.json: format"), std::string::npos);
  bad = j;
  bad["references"][0]["cost_error"] = -1.0;
  EXPECT_NE(parseError(bad).find("references[0].cost_error"), std::string::npos);
  bad = j;
  bad["references"][0].erase("note");
  EXPECT_NE(parseError(bad).find("references[0].note"), std::string::npos);
  bad = j;
  bad["references"][0]["cost"] = 1.0;  // below T
  EXPECT_NE(parseError(bad).find("references[0]"), std::string::npos);
  bad = j;
  bad["references"].push_back(j["references"][0]);
  EXPECT_NE(parseError(bad).find("listed twice"), std::string::npos);
  bad = j;
  bad["extra"] = 1;
  EXPECT_NE(parseError(bad).find("extra"), std::string::npos);
}

TEST(ReferenceErrors, SignedAgainstTheReferenceOfTheSameEps2) {
  std::map<std::string, tebench::ReferenceSet> refs = {{"p", sampleSet()}};
  std::vector<json> recs = {{{"problem", "p"}, {"eps2", 1e-3}, {"status", "solved"}, {"cost", 1.5 * (1 - 1e-6)},
                             {"motion_time", 1.2 * (1 + 2e-6)}},
                            {{"problem", "p"}, {"eps2", 1e-4}, {"status", "solved"}, {"cost", 1.0}, {"motion_time", 1.0}},
                            {{"problem", "p"}, {"eps2", 1e-3}, {"status", "infeasible"}, {"cost", nullptr}}};
  tebench::computeReferenceErrors(recs, refs);
  EXPECT_NEAR(recs[0]["ref_error"].get<double>(), -1e-6, 1e-15);
  EXPECT_NEAR(recs[0]["ref_time_error"].get<double>(), 2e-6, 1e-15);
  EXPECT_TRUE(recs[1]["ref_error"].is_null());
  EXPECT_TRUE(recs[2]["ref_error"].is_null());
}

// Cheap settings for the tests: the same construction at loose tolerances and small grids.
tebench::ReferenceOptions cheap(std::vector<double> eps2) {
  tebench::ReferenceOptions o;
  o.eps2 = std::move(eps2);
  o.tight_rtol = 1e-10;
  o.check_rtol = 1e-8;
  o.ipopt_grids = {100, 200, 400};
  o.eval_intervals = 4000;
  return o;
}

TEST(ReferenceGeneration, PointMassMatchesTheClosedFormsWithinItsBars) {
  const tebench::PathProblem p = tebench::loadProblem("point-mass");
  std::ostringstream log;
  const tebench::ReferenceSet set = tebench::computeReferences(p, "hash", cheap({0.0, 1e-3, 1.0}), log);
  ASSERT_EQ(set.values.size(), 3u) << log.str();
  for (const auto& v : set.values) {
    const auto cf = tebench::closed_form::pointMassTimeEnergy(kMass, kDistance, kForce, v.eps2);
    SCOPED_TRACE("eps2 = " + std::to_string(v.eps2) + ": " + v.note);
    // The bar covers the truth (a few 1e-16 of rounding aside) and is small at these settings.
    EXPECT_LE(std::abs(v.cost / cf.cost - 1.0), v.cost_error + 1e-13);
    EXPECT_LE(std::abs(v.motion_time / cf.motion_time - 1.0), v.time_error + 1e-13);
    EXPECT_LT(v.cost_error, 1e-6);
    EXPECT_GE(v.estimates.size(), 3u);  // integrator (twice) and the ipopt sequence
  }
}

// runReference --update replaces only the eps2 it computes, keeps the others, records both
// commands, and refuses a file made for another problem file (naming the field).
TEST(ReferenceGeneration, UpdateReplacesOnlyTheComputedEps2) {
  const fs::path dir = fs::temp_directory_path() / ("tebench-ref-update-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string out = (dir / "pm.reference.json").string();
  std::ostringstream log;
  ASSERT_EQ(tebench::runReference("point-mass", out, cheap({0.0, 1e-3}), log), 0) << log.str();
  const tebench::ReferenceSet first = tebench::loadReferences(out);
  ASSERT_EQ(first.values.size(), 2u);
  tebench::ReferenceOptions up = cheap({1e-3, 1.0});
  up.ipopt_grids = {200, 400, 800};
  up.update = true;
  ASSERT_EQ(tebench::runReference("point-mass", out, up, log), 0) << log.str();
  const tebench::ReferenceSet both = tebench::loadReferences(out);
  ASSERT_EQ(both.values.size(), 3u);
  EXPECT_EQ(both.values[0].eps2, 0.0);
  EXPECT_EQ(both.values[0].note, first.values[0].note);  // untouched
  EXPECT_EQ(both.values[2].eps2, 1.0);
  bool n800 = false;  // eps2 = 1e-3 now comes from the second run, with its grids
  for (const auto& e : both.values[1].estimates) n800 = n800 || e.source == "ipopt N=800";
  EXPECT_TRUE(n800) << both.values[1].note;
  EXPECT_NE(both.command.find("; tebench reference point-mass --eps2 0.001,1 "), std::string::npos) << both.command;
  EXPECT_NE(both.command.find("--ipopt-grids 200,400,800 --eval-intervals 4000 --update"), std::string::npos)
      << both.command;
  // Another problem's file: refused, the file unchanged.
  try {
    tebench::runReference("two-link-line", out, up, log);
    ADD_FAILURE() << "--update accepted a file made for another problem";
  } catch (const tebench::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("problem_hash"), std::string::npos) << e.what();
  }
  EXPECT_EQ(tebench::loadReferences(out).values.size(), 3u);
  fs::remove_all(dir);
}

TEST(ReferenceGeneration, TwoLinkLineCheapAgreesWithTheStoredReference) {
  const std::string file = tebench::referenceFileFor(tebench::problemFileOf("two-link-line"));
  ASSERT_TRUE(fs::exists(file)) << file << ": run bash scripts/make-references.sh two-link-line";
  const tebench::ReferenceSet stored = tebench::loadReferences(file);
  const tebench::PathProblem p = tebench::loadProblem("two-link-line");
  std::ostringstream log;
  const tebench::ReferenceSet fresh = tebench::computeReferences(p, "hash", cheap({5.8e-5}), log);
  ASSERT_EQ(fresh.values.size(), 1u) << log.str();
  const tebench::ReferenceValue* s = stored.find(5.8e-5);
  ASSERT_NE(s, nullptr);
  const tebench::ReferenceValue& f = fresh.values[0];
  EXPECT_LE(std::abs(f.cost / s->cost - 1.0), s->cost_error + f.cost_error) << f.note << "\n" << s->note;
  EXPECT_LE(std::abs(f.motion_time / s->motion_time - 1.0), s->time_error + f.time_error);
}

TEST(StoredReferences, EveryFileIsValidCurrentAndCoversTheDefaultList) {
  int files = 0;
  for (const std::string& name : tebench::catalogueNames()) {
    const std::string problem_file = tebench::problemFileOf(name);
    const std::string file = tebench::referenceFileFor(problem_file);
    if (!fs::exists(file)) continue;
    ++files;
    SCOPED_TRACE(file);
    const tebench::ReferenceSet r = tebench::loadReferences(file);
    const tebench::PathProblem p = tebench::loadProblem(name);
    EXPECT_EQ(r.problem, p.name());
    EXPECT_EQ(r.problem_hash, tebench::fnv1aHex(tebench::readFile(problem_file)))
        << "the problem changed since its reference was made: " << r.command;
    for (double e : p.defaultEps2()) {
      const tebench::ReferenceValue* v = r.find(e);
      ASSERT_NE(v, nullptr) << "no reference at eps2 = " << e;
      // A reference worth the name: far below the accuracies the methods are compared at.
      EXPECT_LT(v->cost_error, 1e-5) << "eps2 = " << e << ": " << v->note;
      EXPECT_FALSE(v->note.empty());
    }
  }
  // point-mass and two-link-line at least are committed.
  EXPECT_GE(files, 2);
}

TEST(StoredReferences, PointMassFileAgreesWithTheClosedForms) {
  const tebench::ReferenceSet r =
      tebench::loadReferences(tebench::referenceFileFor(tebench::problemFileOf("point-mass")));
  ASSERT_FALSE(r.values.empty());
  for (const auto& v : r.values) {
    const auto cf = tebench::closed_form::pointMassTimeEnergy(kMass, kDistance, kForce, v.eps2);
    EXPECT_LE(std::abs(v.cost / cf.cost - 1.0), v.cost_error + 1e-13) << "eps2 = " << v.eps2 << ": " << v.note;
    EXPECT_LE(std::abs(v.motion_time / cf.motion_time - 1.0), v.time_error + 1e-13) << "eps2 = " << v.eps2;
  }
}

// The stored two-link-line reference at eps2 = 0 against a fresh bangbang at its default
// tolerance (rtol 1e-10, correct to ~1e-10 in T): they agree within the bar plus that accuracy.
TEST(StoredReferences, TwoLinkLineTimeOptimalAgreesWithAFreshBangbang) {
  const tebench::ReferenceSet r =
      tebench::loadReferences(tebench::referenceFileFor(tebench::problemFileOf("two-link-line")));
  const tebench::ReferenceValue* v = r.find(0.0);
  ASSERT_NE(v, nullptr);
  tebench::ReferenceOptions o = cheap({0.0});
  o.ipopt_grids = {};  // the integrator alone
  std::ostringstream log;
  const tebench::PathProblem p = tebench::loadProblem("two-link-line");
  const tebench::ReferenceSet fresh = tebench::computeReferences(p, "hash", o, log);
  ASSERT_EQ(fresh.values.size(), 1u) << log.str();
  EXPECT_LE(std::abs(fresh.values[0].motion_time / v->motion_time - 1.0), v->time_error + 1e-9) << v->note;
}

}  // namespace
