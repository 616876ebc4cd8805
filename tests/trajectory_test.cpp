// Trajectory export (harness/trajectory.h): the exported q(t), differentiated numerically, gives
// back the exported q', q'' and, through the robot model's own M, h, g (not the path
// coefficients), the exported torques; the time law agrees with a closed form and with the
// evaluator; the tool point follows the path; the files carry units and read back exactly; the
// command line refuses options without effect; a sweep with "trajectories" writes one file per
// solved, feasible case.
#include "harness/trajectory.h"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <unistd.h>

#include "harness/evaluator.h"
#include "harness/results.h"
#include "harness/sweep.h"
#include "problems/input_error.h"
#include "problems/kinematics.h"
#include "problems/problem_file.h"
#include "tests/testing/command.h"

namespace fs = std::filesystem;
using tebench::JointTrajectory;
using tebench::PathProblem;
using tebench::Solution;

namespace {

// b = s'^2 = B sin(pi s / s_f) as a smooth-arc profile (b' = 2 s'' given exactly at the samples).
// Rest at both ends with s'' = +-B pi / (2 s_f) there, and
//   T = (s_f / pi) B^(-1/2) int_0^pi sin(x)^(-1/2) dx = (s_f / pi) B^(-1/2) sqrt(pi) Gamma(1/4) / Gamma(3/4).
Solution sineProfile(double sf, double B, int samples, bool smooth) {
  Solution sol;
  sol.status = tebench::Status::kSolved;
  sol.profile_kind = smooth ? Solution::ProfileKind::kSmoothArcs : Solution::ProfileKind::kPiecewiseConstantAccel;
  for (int k = 0; k < samples; ++k) {
    const double s = sf * k / (samples - 1), x = std::numbers::pi * k / (samples - 1);
    sol.s.push_back(s);
    sol.sdot.push_back(k == 0 || k + 1 == samples ? 0.0 : std::sqrt(B * std::sin(x)));
    sol.sddot.push_back(0.5 * B * std::numbers::pi / sf * std::cos(x));
  }
  if (!smooth) sol.sddot.clear();
  return sol;
}

double sineMotionTime(double sf, double B) {
  return sf / std::numbers::pi / std::sqrt(B) * std::sqrt(std::numbers::pi) * std::tgamma(0.25) / std::tgamma(0.75);
}

// The exported file read back: column names (without units), units and rows.
struct Table {
  std::vector<std::string> names, units;
  std::vector<std::vector<double>> rows;
  size_t col(const std::string& n) const {
    for (size_t i = 0; i < names.size(); ++i)
      if (names[i] == n) return i;
    ADD_FAILURE() << "no column " << n;
    return 0;
  }
  double at(size_t r, const std::string& n) const { return rows[r][col(n)]; }
};

Table readCsv(const fs::path& file) {
  Table t;
  std::ifstream in(file);
  std::string line;
  bool header = false;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream ls(line);
    std::string cell;
    if (!header) {
      while (std::getline(ls, cell, ',')) {
        const size_t open = cell.find(" [");
        t.names.push_back(cell.substr(0, open));
        t.units.push_back(open == std::string::npos ? "" : cell.substr(open + 2, cell.size() - open - 3));
      }
      header = true;
      continue;
    }
    std::vector<double> row;
    while (std::getline(ls, cell, ',')) row.push_back(std::stod(cell));
    t.rows.push_back(row);
  }
  return t;
}

fs::path tempFile(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("tebench_trajectory_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

struct Errors {
  double qdot = 0, qddot = 0, tau = 0, sdot = 0;
};

// Central differences of the exported q(t) and s(t) at the interior rows of uniform spacing h
// (all but the last, which is at T), skipping rows whose stencil contains one of `jumps` (s where
// s'' jumps). Errors relative to the largest magnitude of each quantity.
Errors differentiate(const PathProblem& problem, const Table& tab, double h, const std::vector<double>& jumps) {
  const int n = problem.dof();
  const tebench::RobotModel& robot = problem.robot();
  Eigen::MatrixXd M(n, n);
  Eigen::VectorXd q(n), qd(n), qdd(n), hv(n), g(n);
  double max_qd = 0, max_qdd = 0, max_tau = 0, max_sd = 0;
  Errors e;
  const size_t rows = tab.rows.size();
  for (size_t r = 0; r < rows; ++r) {
    for (int i = 0; i < n; ++i) {
      const std::string j = std::to_string(i + 1);
      max_qd = std::max(max_qd, std::abs(tab.at(r, "qdot" + j)));
      max_qdd = std::max(max_qdd, std::abs(tab.at(r, "qddot" + j)));
      max_tau = std::max(max_tau, std::abs(tab.at(r, "tau" + j)));
    }
    max_sd = std::max(max_sd, std::abs(tab.at(r, "sdot")));
  }
  int used = 0;
  for (size_t r = 1; r + 2 < rows; ++r) {
    bool skip = false;
    for (double sj : jumps) skip = skip || (tab.at(r - 1, "s") <= sj && sj <= tab.at(r + 1, "s"));
    if (skip) continue;
    ++used;
    for (int i = 0; i < n; ++i) {
      const std::string j = std::to_string(i + 1);
      const double qm = tab.at(r - 1, "q" + j), q0 = tab.at(r, "q" + j), qp = tab.at(r + 1, "q" + j);
      q[i] = q0;
      qd[i] = (qp - qm) / (2 * h);
      qdd[i] = (qp - 2 * q0 + qm) / (h * h);
      e.qdot = std::max(e.qdot, std::abs(qd[i] - tab.at(r, "qdot" + j)) / max_qd);
      e.qddot = std::max(e.qddot, std::abs(qdd[i] - tab.at(r, "qddot" + j)) / max_qdd);
    }
    e.sdot = std::max(e.sdot, std::abs((tab.at(r + 1, "s") - tab.at(r - 1, "s")) / (2 * h) - tab.at(r, "sdot")) / max_sd);
    robot.inertia(q, M);
    robot.velocityProduct(q, qd, hv);
    robot.gravity(q, g);
    const Eigen::VectorXd tau = M * qdd + hv + g;
    for (int i = 0; i < n; ++i)
      e.tau = std::max(e.tau, std::abs(tau[i] - tab.at(r, "tau" + std::to_string(i + 1))) / max_tau);
  }
  EXPECT_GT(used, static_cast<int>(rows) / 2);
  std::cout << problem.name() << ": " << used << " rows differentiated; relative errors s' " << e.sdot << ", q' "
            << e.qdot << ", q'' " << e.qddot << ", tau " << e.tau << "\n";
  return e;
}

TEST(Trajectory, TwoLinkLineSmoothProfileDifferentiatesBack) {
  const PathProblem problem = tebench::loadProblem("two-link-line");
  const double sf = problem.length(), B = 4.0;
  const Solution sol = sineProfile(sf, B, 201, true);
  const JointTrajectory tr = tebench::sampleJointTrajectory(problem, sol, 1000.0);
  // The same time law as the evaluator; the closed form to the Hermite reading's accuracy on 200
  // intervals (measured 3e-7 relative).
  const tebench::Metrics m = tebench::evaluate(problem, sol, 0.0);
  EXPECT_NEAR(tr.motion_time, m.motion_time, 1e-12 * m.motion_time);
  EXPECT_NEAR(tr.motion_time, sineMotionTime(sf, B), 1e-5 * tr.motion_time);
  ASSERT_EQ(tr.rows(), static_cast<size_t>(std::ceil(tr.motion_time * 1000.0)) + 1);

  const fs::path file = tempFile("two-link.csv");
  tebench::writeTrajectory(file.string(), tr, {problem.name(), "synthetic", 0.0});
  const Table tab = readCsv(file);
  ASSERT_EQ(tab.rows.size(), tr.rows());
  EXPECT_EQ(tab.units[tab.col("t")], "s");
  EXPECT_EQ(tab.units[tab.col("s")], "m");
  EXPECT_EQ(tab.units[tab.col("sddot")], "m/s^2");
  EXPECT_EQ(tab.units[tab.col("q1")], "rad");
  EXPECT_EQ(tab.units[tab.col("qdot2")], "rad/s");
  EXPECT_EQ(tab.units[tab.col("qddot2")], "rad/s^2");
  EXPECT_EQ(tab.units[tab.col("tau1")], "N m");
  EXPECT_EQ(tab.units[tab.col("tool_y")], "m");
  EXPECT_EQ(std::count(tab.names.begin(), tab.names.end(), "tool_z"), 0);  // planar
  EXPECT_EQ(tab.names.back(), "tool_y");

  // Uniform time, starting and ending at rest on the path's ends.
  for (size_t r = 0; r + 1 < tab.rows.size(); ++r) EXPECT_NEAR(tab.at(r, "t"), static_cast<double>(r) * 1e-3, 1e-12);
  EXPECT_DOUBLE_EQ(tab.rows.back()[0], tr.motion_time);
  EXPECT_EQ(tab.at(0, "s"), 0.0);
  EXPECT_DOUBLE_EQ(tab.at(tab.rows.size() - 1, "s"), sf);
  EXPECT_EQ(tab.at(0, "qdot1"), 0.0);

  const Errors e = differentiate(problem, tab, 1e-3, {});
  // Central differences at h = 1 ms: O(h^2) truncation (and O(h) where s''' jumps at the
  // profile's samples); measured 1.1e-6 (s'), 1.9e-6 (q'), 2.3e-6 (q''), 1.6e-6 (tau).
  EXPECT_LT(e.sdot, 1e-5);
  EXPECT_LT(e.qdot, 1e-5);
  EXPECT_LT(e.qddot, 1e-4);
  EXPECT_LT(e.tau, 1e-4);

  // The tool point: on the segment (1.6, 0.4) -> (0.4, 1.6) m, at distance s from its start
  // (s is the tip's arc length), by the forward kinematics of the exported q.
  const Eigen::Vector2d a(1.6, 0.4), b(0.4, 1.6), u = (b - a).normalized();
  double err = 0;
  for (size_t r = 0; r < tab.rows.size(); ++r) {
    const Eigen::Vector2d p(tab.at(r, "tool_x"), tab.at(r, "tool_y"));
    err = std::max(err, (p - (a + tab.at(r, "s") * u)).norm());
  }
  EXPECT_LT(err, 1e-12);
}

TEST(Trajectory, PumaLinearProfileDifferentiatesBackAwayFromJumps) {
  // Piecewise linear b: s'' is constant per interval and jumps at the 8 interior samples; the
  // time law is the exact parabola. The joint spline's q''' jumps at its waypoint too (harmless
  // for second differences).
  const PathProblem problem = tebench::loadProblem("puma560-joint-spline");
  const double sf = problem.length(), B = 0.5;
  const Solution sol = sineProfile(sf, B, 10, false);
  const JointTrajectory tr = tebench::sampleJointTrajectory(problem, sol, 1000.0);
  EXPECT_NEAR(tr.motion_time, tebench::evaluate(problem, sol, 0.0).motion_time, 1e-12 * tr.motion_time);
  const fs::path file = tempFile("puma.csv");
  tebench::writeTrajectory(file.string(), tr, {problem.name(), "synthetic", 0.0});
  const Table tab = readCsv(file);
  ASSERT_EQ(tab.rows.size(), tr.rows());
  EXPECT_EQ(tab.units[tab.col("s")], "rad");
  EXPECT_EQ(tab.units[tab.col("tau6")], "N m");
  EXPECT_EQ(tab.names.back(), "tool_z");
  const Errors e = differentiate(problem, tab, 1e-3, sol.s);
  // Measured 8e-13 (s': the parabola is exact), 9e-8 (q'), 3.9e-5 (q'': O(h) next to the spline's
  // q''' jump at its waypoint), 5.8e-7 (tau).
  EXPECT_LT(e.sdot, 1e-5);
  EXPECT_LT(e.qdot, 1e-5);
  EXPECT_LT(e.qddot, 1e-4);
  EXPECT_LT(e.tau, 1e-4);
  // s'' from the file is the interval's constant (b1 - b0) / (2 h) inside each interval.
  for (size_t r = 0; r + 1 < tab.rows.size(); ++r) {
    const double s = tab.at(r, "s");
    size_t k = 0;
    while (k + 2 < sol.s.size() && sol.s[k + 1] < s) ++k;
    if (s == sol.s[k + 1] || s == sol.s[k]) continue;  // at a sample: either side
    const double a = (sol.sdot[k + 1] * sol.sdot[k + 1] - sol.sdot[k] * sol.sdot[k]) / (2 * (sol.s[k + 1] - sol.s[k]));
    EXPECT_NEAR(tab.at(r, "sddot"), a, 1e-12 * std::abs(a) + 1e-14) << "row " << r;
  }
  // The tool point is the forward kinematics of the exported q.
  const tebench::Kinematics* kin = problem.robot().kinematics();
  ASSERT_NE(kin, nullptr);
  Eigen::VectorXd q(6);
  Eigen::Vector3d p;
  Eigen::Matrix3d R;
  for (size_t r = 0; r < tab.rows.size(); r += 97) {
    for (int i = 0; i < 6; ++i) {
      const std::string j = std::to_string(i + 1);
      q[i] = tab.at(r, "q" + j);
    }
    kin->toolPose(q, p, R);
    EXPECT_NEAR(p.x(), tab.at(r, "tool_x"), 1e-14);
    EXPECT_NEAR(p.z(), tab.at(r, "tool_z"), 1e-14);
  }
}

TEST(Trajectory, PointMassJsonHasMetresAndNewtons) {
  const PathProblem problem = tebench::loadProblem("point-mass");
  // Bang-bang of the double integrator as a linear-b profile: b = 2 (F/m) s up, down from D/2.
  const double F = 10.0 / 2.0, D = problem.length();
  Solution sol;
  sol.status = tebench::Status::kSolved;
  sol.s = {0.0, 0.5 * D, D};
  sol.sdot = {0.0, std::sqrt(F * D), 0.0};
  const JointTrajectory tr = tebench::sampleJointTrajectory(problem, sol, 200.0);
  EXPECT_NEAR(tr.motion_time, 2.0 * std::sqrt(D / F), 1e-14);  // closed form, exact reading
  const fs::path file = tempFile("point-mass.json");
  tebench::writeTrajectory(file.string(), tr, {problem.name(), "synthetic", 0.0});
  std::ifstream in(file);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["format"], "tebench-trajectory");
  EXPECT_EQ(j["units"]["q1"], "m");
  EXPECT_EQ(j["units"]["qddot1"], "m/s^2");
  EXPECT_EQ(j["units"]["tau1"], "N");
  EXPECT_FALSE(j["units"].contains("tool_x"));  // no kinematics
  const auto& t = j["data"]["t"];
  const auto& q = j["data"]["q1"];
  const auto& tau = j["data"]["tau1"];
  ASSERT_EQ(t.size(), tr.rows());
  // q(t) = F t^2 / 2 up to T / 2 and tau = +-m F: exactly the closed form.
  for (size_t r = 0; r < t.size(); ++r) {
    const double tt = t[r];
    if (tt < 0.5 * tr.motion_time) {
      EXPECT_NEAR(q[r].get<double>(), 0.5 * F * tt * tt, 1e-12);
      if (tt > 0.0) {
        EXPECT_NEAR(tau[r].get<double>(), 10.0, 1e-12);
      }
    } else if (tt > 0.5 * tr.motion_time) {
      EXPECT_NEAR(tau[r].get<double>(), -10.0, 1e-12);
    }
  }
}

TEST(Trajectory, BadInputIsRefused) {
  const PathProblem problem = tebench::loadProblem("point-mass");
  Solution sol;
  sol.s = {0.0, problem.length()};
  sol.sdot = {0.0, 0.0};  // stops inside: not readable
  EXPECT_THROW(tebench::sampleJointTrajectory(problem, sol, 1000.0), tebench::InputError);
  sol.sdot = {0.0, 1.0};
  EXPECT_THROW(tebench::sampleJointTrajectory(problem, sol, 0.0), tebench::InputError);
  EXPECT_THROW(tebench::sampleJointTrajectory(problem, sol, 1e12), tebench::InputError);  // too many rows
  EXPECT_THROW(tebench::writeTrajectory(tempFile("x.txt").string(), JointTrajectory{}, {}), tebench::InputError);
}

using Output = tebench::testing::CommandOutput;

Output runTebench(const std::string& args) {
  return tebench::testing::runShell(std::string(TEBENCH_BINARY_DIR) + "/harness/tebench " + args);
}

TEST(Trajectory, CommandLineWritesOneFilePerEps2) {
  const fs::path file = tempFile("cli.csv");
  const Output o = runTebench("solve --problem point-mass --method bangbang --eps2 0 --trajectory " + file.string() +
                              " --rate 500");
  ASSERT_EQ(o.code, 0) << o.text;
  EXPECT_NE(o.text.find("trajectory written to " + file.string()), std::string::npos) << o.text;
  const Table tab = readCsv(file);
  ASSERT_GT(tab.rows.size(), 10u);
  EXPECT_NEAR(tab.at(1, "t"), 2e-3, 1e-15);

  const Output two = runTebench("solve --problem point-mass --method bangbang --eps2 0,0.1 --trajectory " +
                                file.string());
  EXPECT_NE(two.text.find("_eps2_0.csv"), std::string::npos) << two.text;
  EXPECT_NE(two.text.find("no trajectory written"), std::string::npos) << two.text;  // bangbang: eps2 > 0 n/a

  const Output bad_ext = runTebench("solve --problem point-mass --method bangbang --trajectory out.txt");
  EXPECT_EQ(bad_ext.code, 2);
  EXPECT_NE(bad_ext.text.find("must end in .csv or .json"), std::string::npos) << bad_ext.text;
  const Output rate_alone = runTebench("solve --problem point-mass --method bangbang --rate 100");
  EXPECT_NE(rate_alone.code, 0);
  EXPECT_NE(rate_alone.text.find("--rate requires --trajectory"), std::string::npos) << rate_alone.text;
}

TEST(Trajectory, FilesReadBackExactly) {
  const PathProblem problem = tebench::loadProblem("two-link-line");
  const JointTrajectory tr =
      tebench::sampleJointTrajectory(problem, sineProfile(problem.length(), 0.5, 41, true), 250.0);
  for (const std::string ext : {".csv", ".json"}) {
    const fs::path file = tempFile("roundtrip" + ext);
    tebench::writeTrajectory(file.string(), tr, {problem.name(), "sine", 0.0125});
    const tebench::LoadedTrajectory back = tebench::readTrajectory(file.string());
    EXPECT_EQ(back.source.problem, problem.name()) << ext;
    EXPECT_EQ(back.source.method, "sine") << ext;
    EXPECT_EQ(back.source.eps2, 0.0125) << ext;
    EXPECT_EQ(back.trajectory.rate_hz, 250.0) << ext;
    EXPECT_EQ(back.trajectory.motion_time, tr.motion_time) << ext;
    EXPECT_EQ(back.trajectory.s_meaning, tr.s_meaning) << ext;
    ASSERT_EQ(back.trajectory.columns.size(), tr.columns.size()) << ext;
    for (size_t c = 0; c < tr.columns.size(); ++c) {
      EXPECT_EQ(back.trajectory.columns[c].name, tr.columns[c].name) << ext;
      EXPECT_EQ(back.trajectory.columns[c].unit, tr.columns[c].unit) << ext;
      EXPECT_EQ(back.trajectory.columns[c].values, tr.columns[c].values) << ext << " " << tr.columns[c].name;
    }
  }
  // Broken files: the message names the file and where.
  auto errorOf = [](const std::string& name, const std::string& text) {
    const fs::path f = tempFile(name);
    std::ofstream(f) << text;
    try {
      tebench::readTrajectory(f.string());
    } catch (const tebench::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(errorOf("short.csv", "t [s],q1 [m]\n0,1\n0.1\n"),
            tempFile("short.csv").string() + ": line 3: 1 cells, the header has 2");
  EXPECT_EQ(errorOf("word.csv", "t [s],q1 [m]\n0,x\n"),
            tempFile("word.csv").string() + ": line 2, column q1: 'x' is not a finite number");
  EXPECT_EQ(errorOf("nounit.csv", "t,q1 [m]\n0,1\n"),
            tempFile("nounit.csv").string() + ": line 1: header cell 't': expected 'name [unit]'");
  EXPECT_EQ(errorOf("empty.csv", "t [s]\n"), tempFile("empty.csv").string() + ": data: no rows");
  EXPECT_EQ(errorOf("other.json", "{\"format\": \"x\"}"),
            tempFile("other.json").string() + ": format: expected \"tebench-trajectory\"");
  EXPECT_NE(errorOf("x.txt", "").find("ends in .csv or .json"), std::string::npos);
}

// A sweep file with the given "trajectories" value (JSON text) in a folder of its own.
fs::path sweepWithTrajectories(const std::string& name, const std::string& trajectories) {
  const fs::path f = tempFile(name + ".json");
  std::ofstream(f) << R"({"name": ")" << name << R"(", "problems": ["two-link-line"],
    "methods": ["bangbang", {"method": "ipopt", "label": "ipopt-coarse", "options": {"N": 8}}],
    "eps2": [0, 0.01], "profile_points": 20, "feasibility_tolerance": 1e-11, "trajectories": )"
                   << trajectories << "}";
  return f;
}

TEST(Trajectory, SweepWritesOneFilePerSolvedFeasibleCase) {
  const fs::path sweep = sweepWithTrajectories("traj-sweep", R"({"rate_hz": 500, "format": "csv"})");
  const fs::path out = tempFile("runs");
  const Output o = runTebench("run " + sweep.string() + " --output " + out.string() + " --jobs 2 --no-figures");
  ASSERT_EQ(o.code, 0) << o.text;
  const fs::path run = out / "traj-sweep";
  const std::vector<nlohmann::json> recs = tebench::readResults(run.string());
  ASSERT_EQ(recs.size(), 4u);  // bangbang and ipopt-coarse at eps2 0 and 0.01
  size_t files = 0, solved_infeasible = 0;
  for (const auto& r : recs) {
    const bool want = tebench::isFeasibleSuccess(r);
    solved_infeasible += tebench::isSuccess(r["status"]) && !want;
    ASSERT_TRUE(r.contains("trajectory_file")) << r.dump();
    EXPECT_EQ(r["trajectory_file"].is_string(), want) << r.dump();
    if (!want) continue;
    ++files;
    const std::string rel = r["trajectory_file"];
    EXPECT_EQ(rel, "profiles/" + tebench::caseSlug(r) + ".trajectory.csv");
    const Table tab = readCsv(run / rel);
    std::ifstream in(run / rel);
    std::string first;
    std::getline(in, first);
    EXPECT_EQ(first, "# tebench trajectory: problem two-link-line, method " + r["method_name"].get<std::string>() +
                         ", eps2 " + tebench::exactNumber(r["eps2"].get<double>()));
    EXPECT_EQ(tab.names.front(), "t");
    EXPECT_EQ(tab.units.front(), "s");
    EXPECT_EQ(tab.names.back(), "tool_y");  // the planar arm's tool point
    // From the full profile at 500 Hz, ending at the evaluator's motion time of the same grid.
    EXPECT_NEAR(tab.at(1, "t"), 2e-3, 1e-15);
    EXPECT_NEAR(tab.rows.back()[0], r["motion_time"].get<double>(), 1e-12 * r["motion_time"].get<double>());
  }
  // The tolerance 1e-11 is below bangbang's measured violation on this problem (3e-10 at its
  // default rtol 1e-12, the integration's error between samples) and above ipopt's (0 on the evaluator's grid
  // here): bangbang at 0 is solved but infeasible, at 0.01 not applicable; ipopt-coarse is
  // feasible at both. So two files, and the solved, infeasible case has none.
  EXPECT_EQ(files, 2u);
  EXPECT_EQ(solved_infeasible, 1u);
  // Every file in profiles/ is a record's: no temporary names left; a second run (nothing to run)
  // keeps them.
  auto csvFiles = [&] {
    size_t n = 0;
    for (const auto& e : fs::directory_iterator(run / "profiles")) n += e.path().extension() == ".csv";
    return n;
  };
  EXPECT_EQ(csvFiles(), files);
  const Output again = runTebench("run " + sweep.string() + " --output " + out.string() + " --no-figures");
  ASSERT_EQ(again.code, 0) << again.text;
  EXPECT_NE(again.text.find("4 already done with the same inputs"), std::string::npos) << again.text;
  EXPECT_EQ(csvFiles(), files);
  for (const auto& r : tebench::readResults(run.string()))
    if (r["trajectory_file"].is_string()) {
      EXPECT_TRUE(fs::exists(run / r["trajectory_file"].get<std::string>()));
    }
  fs::remove_all(out);

  // Bad values name the sweep file, the field and the value, before anything runs.
  for (const auto& [value, field] : std::vector<std::pair<std::string, std::string>>{
           {R"({"rate_hz": 0})", "trajectories.rate_hz"},
           {R"({"rate_hz": "fast"})", "trajectories.rate_hz"},
           {R"({"format": "xml"})", "trajectories.format"},
           {R"({"rate": 100})", "trajectories.rate"},
           {R"(true)", "trajectories"}}) {
    const fs::path bad = sweepWithTrajectories("bad", value);
    try {
      tebench::loadSweep(bad.string());
      ADD_FAILURE() << value << " accepted";
    } catch (const tebench::InputError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind(bad.string() + ": " + field + ": ", 0), 0u) << msg;
      // The value as written ("xml", 0, "fast"; true), or "unknown key" for a misspelt key.
      const size_t colon = value.find(':');
      const std::string shown = value == "true" ? "true" : value.substr(colon + 2, value.size() - colon - 3);
      EXPECT_NE(msg.find(field.ends_with(".rate") ? "unknown key" : shown), std::string::npos) << msg;
    }
  }
}

TEST(Trajectory, MergedShardsKeepTheTrajectories) {
  const fs::path sweep = sweepWithTrajectories("traj-shards", R"({"rate_hz": 100, "format": "json"})");
  const fs::path out = tempFile("shard-runs");
  for (const char* k : {"1/2", "2/2"}) {
    const Output o = runTebench("run " + sweep.string() + " --output " + out.string() + " --shard " + k +
                                " --jobs 1 --no-figures");
    ASSERT_EQ(o.code, 0) << o.text;
  }
  const Output m = runTebench("merge " + (out / "traj-shards.shard-1-of-2").string() + " " +
                              (out / "traj-shards.shard-2-of-2").string() + " --output " + out.string() +
                              " --no-figures");
  ASSERT_EQ(m.code, 0) << m.text;
  size_t files = 0;
  for (const auto& r : tebench::readResults((out / "traj-shards").string())) {
    if (!r["trajectory_file"].is_string()) continue;
    ++files;
    const tebench::LoadedTrajectory t =
        tebench::readTrajectory((out / "traj-shards" / r["trajectory_file"].get<std::string>()).string());
    EXPECT_EQ(t.source.method, r["method_name"]);
    EXPECT_EQ(t.trajectory.rate_hz, 100.0);
    EXPECT_NEAR(t.trajectory.motion_time, r["motion_time"].get<double>(), 1e-12 * t.trajectory.motion_time);
  }
  EXPECT_EQ(files, 2u);  // as in SweepWritesOneFilePerSolvedFeasibleCase
  fs::remove_all(out);
}

}  // namespace
