// Problem files: the catalogue loads exactly as specified, and every kind of bad input gets one
// clear InputError naming the file, the field and the value. The command line turns those into
// a message and exit code 2, never a crash.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "problems/paths.h"
#include "problems/planar2r.h"
#include "problems/point_mass.h"
#include "problems/problem_file.h"
#include "tests/testing/command.h"
#include "tests/testing/problem_text.h"
#include "tests/testing/test_size.h"

namespace tebench {
namespace {

const char* kGood = R"({
  "name": "t",
  "robot": {"type": "planar2r", "link_lengths": [1.0, 1.0], "com_distances": [0.5, 0.5],
            "masses": [1.0, 1.0], "inertias": [0.08, 0.08]},
  "path": {"type": "planar2r_line", "start": [1.6, 0.4], "end": [0.4, 1.6], "elbow": "up"},
  "limits": {"torque_max": [40.0, 20.0]},
  "eps2": [0, 0.001]
})";

using testing::errorOf;
using testing::replaced;

TEST(ProblemFile, CatalogueIsExactlyAsSpecified) {
  const PathProblem pm = loadProblem("point-mass");
  ASSERT_EQ(pm.dof(), 1);
  const auto& robot = dynamic_cast<const PointMass&>(pm.robot());
  EXPECT_EQ(robot.mass(), 2.0);
  EXPECT_EQ(robot.gravityForce(), 0.0);
  EXPECT_EQ(pm.length(), 1.5);
  EXPECT_EQ(pm.limits().tau_max[0], 10.0);
  EXPECT_EQ(pm.limits().tau_min[0], -10.0);

  const PathProblem tl = loadProblem("two-link-line");
  const auto& arm = dynamic_cast<const Planar2R&>(tl.robot()).params();
  EXPECT_EQ(arm.l1, 1.0); EXPECT_EQ(arm.l2, 1.0);
  EXPECT_EQ(arm.lc1, 0.5); EXPECT_EQ(arm.lc2, 0.5);
  EXPECT_EQ(arm.m1, 1.0); EXPECT_EQ(arm.m2, 1.0);
  EXPECT_EQ(arm.I1, 0.08); EXPECT_EQ(arm.I2, 0.08);
  EXPECT_EQ(arm.gravity, 0.0);
  EXPECT_EQ(tl.limits().tau_max, Eigen::Vector2d(40.0, 20.0));
  EXPECT_EQ(tl.limits().tau_min, Eigen::Vector2d(-40.0, -20.0));
  EXPECT_NEAR(tl.length(), 1.2 * std::sqrt(2.0), 1e-15);
  // q1 = atan2(y, x) - atan2(l2 sin q2, l1 + l2 cos q2) at the start, elbow in (0, pi)
  const PathPoint p0 = tl.evaluate(0.0);
  const double q2 = std::acos((1.6 * 1.6 + 0.4 * 0.4 - 2.0) / 2.0);
  EXPECT_NEAR(p0.q[1], q2, 1e-14);
  EXPECT_NEAR(p0.q[0], std::atan2(0.4, 1.6) - std::atan2(std::sin(q2), 1.0 + std::cos(q2)), 1e-14);
  EXPECT_FALSE(tl.defaultEps2().empty());
}

TEST(ProblemFile, GoodFileParses) { EXPECT_EQ(errorOf(kGood), ""); }

struct BadCase {
  const char* label;
  std::string text;
  std::vector<std::string> must_mention;
};

TEST(ProblemFile, BadInputNamesFileFieldAndValue) {
  const std::string g = kGood;
  const std::vector<BadCase> cases = {
      {"malformed", "{ \"name\": ", {"bad.json", "not valid JSON"}},
      {"missing robot", replaced(g, "\"robot\"", "\"robott\""), {"bad.json", "robot", "missing"}},
      {"unknown field", replaced(g, "\"eps2\"", "\"eps_2\""), {"bad.json", "eps_2", "unknown field"}},
      {"unknown nested field", replaced(g, "\"elbow\"", "\"elbows\""), {"path.elbows", "unknown field"}},
      {"nan as string", replaced(g, "\"masses\": [1.0, 1.0]", "\"masses\": [\"nan\", 1.0]"), {"robot.masses[0]", "\"nan\"", "finite"}},
      {"non-positive mass", replaced(g, "\"masses\": [1.0, 1.0]", "\"masses\": [0.0, 1.0]"), {"robot.masses[0]", "0.0", "positive"}},
      {"negative inertia", replaced(g, "\"inertias\": [0.08, 0.08]", "\"inertias\": [0.08, -1]"), {"robot.inertias[1]", "-1", "positive"}},
      {"wrong length", replaced(g, "\"torque_max\": [40.0, 20.0]", "\"torque_max\": [40.0]"), {"limits.torque_max", "expected 2 entries"}},
      {"non-positive limit", replaced(g, "\"torque_max\": [40.0, 20.0]", "\"torque_max\": [40.0, -20.0]"), {"limits.torque_min[1]", "20"}},
      {"outside workspace", replaced(g, "\"end\": [0.4, 1.6]", "\"end\": [2.4, 1.6]"), {"path", "outside the workspace", "2.4"}},
      {"through singularity", replaced(g, "\"start\": [1.6, 0.4]", "\"start\": [0.0, 0.0]"), {"path", "singularity"}},
      {"unknown robot", replaced(g, "\"type\": \"planar2r\"", "\"type\": \"puma\""), {"robot.type", "puma", "unknown robot type"}},
      {"unknown path", replaced(g, "\"type\": \"planar2r_line\"", "\"type\": \"circle\""), {"path.type", "circle", "unknown path type"}},
      {"bad elbow", replaced(g, "\"elbow\": \"up\"", "\"elbow\": \"sideways\""), {"path.elbow", "sideways"}},
      {"negative eps2", replaced(g, "[0, 0.001]", "[0, -0.001]"), {"eps2[1]", "-0.001", "non-negative"}},
      {"string number", replaced(g, "\"torque_max\": [40.0, 20.0]", "\"torque_max\": [\"40\", 20.0]"), {"limits.torque_max[0]", "\"40\""}},
      {"robot not object", replaced(g, "\"robot\": {", "\"robot\": 3, \"x\": {"), {"robot", "expected an object"}},
  };
  for (const auto& c : cases) {
    const std::string msg = errorOf(c.text);
    EXPECT_FALSE(msg.empty()) << c.label << ": parsed without error";
    for (const auto& word : c.must_mention)
      EXPECT_NE(msg.find(word), std::string::npos) << c.label << ": message '" << msg << "' lacks '" << word << "'";
  }
}

// The planar two-link arm of kGood (in a vertical plane) as standard DH rows: the link frame sits
// at the link's far end, so the centre of mass is at (lc - l, 0, 0); gravity along -y.
const char* kDhPlanar = R"({
  "name": "dh",
  "robot": {"type": "serial_dh", "convention": "standard", "gravity": [0, -9.81, 0],
            "links": [
              {"a": 1.0, "alpha": 0, "mass": 1.0, "com": [-0.5, 0, 0], "inertia": [0.01, 0.01, 0.08]},
              {"a": 1.0, "alpha": 0, "mass": 1.0, "com": [-0.5, 0, 0], "inertia": [0.01, 0.01, 0.08]}]},
  "path": {"type": "joint_line", "start": [0.1, 0.5], "end": [1.2, 2.0]},
  "limits": {"torque_max": [40.0, 20.0]}
})";

TEST(ProblemFile, SerialDhReproducesPlanar2R) {
  const PathProblem dh = parseProblem(kDhPlanar, "dh.json");
  const std::string t = R"({
  "name": "p2",
  "robot": {"type": "planar2r", "link_lengths": [1.0, 1.0], "com_distances": [0.5, 0.5],
            "masses": [1.0, 1.0], "inertias": [0.08, 0.08], "gravity": 9.81},
  "path": {"type": "joint_line", "start": [0.1, 0.5], "end": [1.2, 2.0]},
  "limits": {"torque_max": [40.0, 20.0]}
})";
  const PathProblem p2 = parseProblem(t, "p2.json");
  ASSERT_EQ(dh.robot().type(), "serial_dh");
  ASSERT_EQ(p2.robot().type(), "planar2r");
  for (double s = 0.0; s <= dh.length(); s += dh.length() / 9) {
    const PathPoint a = dh.evaluate(s), b = p2.evaluate(s);
    EXPECT_LE((a.m - b.m).norm() + (a.c - b.c).norm() + (a.g - b.g).norm(), 1e-12) << s;
    EXPECT_LE((a.dm - b.dm).norm() + (a.dc - b.dc).norm() + (a.dg - b.dg).norm(), 1e-12) << s;
  }
}

// Writes `text` to a fresh file in the temporary directory and returns its path.
std::string writeTemp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("tebench_problem_file_test_" + name);
  std::ofstream(path) << text;
  return path.string();
}

// A two-link URDF arm; BRANCH is replaced by extra XML.
const char* kUrdf = R"(<?xml version="1.0"?>
<robot name="two">
  <link name="base"/>
  <link name="l1"><inertial><origin xyz="0.5 0 0"/><mass value="MASS"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.08" iyz="0" izz="IZZ"/></inertial></link>
  <link name="l2"><inertial><origin xyz="0.5 0 0"/><mass value="1"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.08" iyz="0" izz="0.08"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j2" type="continuous"><parent link="l1"/><child link="l2"/><origin xyz="1 0 0"/>
    <axis xyz="0 0 1"/></joint>
  BRANCH
</robot>)";

std::string urdfProblem(const std::string& urdf_file, const std::string& base = "base", const std::string& tip = "l2") {
  return R"({"name": "u", "robot": {"type": "urdf", "file": ")" + urdf_file + R"(", "base": ")" + base +
         R"(", "tip": ")" + tip + R"(", "gravity": [0, -9.81, 0]},
  "path": {"type": "joint_line", "start": [0.1, 0.5], "end": [1.2, 2.0]},
  "limits": {"torque_max": [40.0, 20.0]}})";
}

std::string urdfText(const std::string& mass, const std::string& izz, const std::string& branch) {
  return replaced(replaced(replaced(kUrdf, "MASS", mass), "IZZ", izz), "BRANCH", branch);
}

TEST(ProblemFile, UrdfArmMatchesItsDhDescription) {
  const std::string f = writeTemp("good.urdf", urdfText("1", "0.08", ""));
  const PathProblem u = parseProblem(urdfProblem(f), "u.json");
  const PathProblem dh = parseProblem(kDhPlanar, "dh.json");
  for (double s = 0.0; s <= dh.length(); s += dh.length() / 9) {
    const PathPoint a = dh.evaluate(s), b = u.evaluate(s);
    EXPECT_LE((a.m - b.m).norm() + (a.c - b.c).norm() + (a.g - b.g).norm(), 1e-12) << s;
    EXPECT_LE((a.dm - b.dm).norm() + (a.dc - b.dc).norm() + (a.dg - b.dg).norm(), 1e-12) << s;
  }
  // A relative file name is read next to the problem file.
  const std::string dir = std::filesystem::path(f).parent_path().string();
  EXPECT_NO_THROW(parseProblem(urdfProblem(std::filesystem::path(f).filename().string()), dir + "/p.json"));
}

TEST(ProblemFile, BadSerialChainsNameFileFieldAndValue) {
  const std::string d = kDhPlanar;
  const std::string good_urdf = writeTemp("good2.urdf", urdfText("1", "0.08", ""));
  const std::vector<BadCase> cases = {
      {"negative mass", replaced(d, R"("mass": 1.0, "com": [-0.5, 0, 0], "inertia": [0.01, 0.01, 0.08]},)",
                                R"("mass": -2.0, "com": [-0.5, 0, 0], "inertia": [0.01, 0.01, 0.08]},)"),
       {"bad.json", "robot.links[0].mass", "-2", "non-negative"}},
      {"inertia not PSD", replaced(d, R"("inertia": [0.01, 0.01, 0.08]},)", R"("inertia": [0.01, 0.01, 0.08, 0.5, 0, 0]},)"),
       {"bad.json", "robot.links[0].inertia", "0.5", "positive semidefinite"}},
      {"inertia length", replaced(d, R"("inertia": [0.01, 0.01, 0.08]},)", R"("inertia": [0.01, 0.08]},)"),
       {"robot.links[0].inertia", "[Ixx, Iyy, Izz]"}},
      {"convention", replaced(d, R"("convention": "standard")", R"("convention": "craig")"), {"robot.convention", "craig"}},
      {"joint type", replaced(d, R"("a": 1.0, "alpha": 0, "mass")", R"("a": 1.0, "alpha": 0, "joint": "ball", "mass")"),
       {"robot.links[0].joint", "ball"}},
      {"gear without rotor", replaced(d, R"("a": 1.0, "alpha": 0, "mass")", R"("a": 1.0, "alpha": 0, "gear_ratio": 50, "mass")"),
       {"robot.links[0].rotor_inertia", "missing"}},
      {"massless", replaced(d, R"("mass": 1.0, "com": [-0.5, 0, 0], "inertia": [0.01, 0.01, 0.08]}])",
                                   R"("mass": 0, "com": [-0.5, 0, 0], "inertia": [0, 0, 0]}])"),
       {"bad.json", "robot.links", "singular"}},
      {"unknown link field", replaced(d, R"("a": 1.0, "alpha": 0, "mass")", R"("a": 1.0, "alpha": 0, "masss": 1, "mass")"),
       {"robot.links[0].masss", "unknown field"}},
      {"missing urdf", urdfProblem("/nonexistent/arm.urdf"), {"bad.json", "robot.file", "/nonexistent/arm.urdf", "no such file"}},
      {"not urdf", urdfProblem(writeTemp("junk.urdf", "<robot><link></robot>")), {"robot.file", "not a valid URDF"}},
      {"unknown base", urdfProblem(good_urdf, "world"), {"robot.file", "base link 'world'"}},
      {"unknown tip", urdfProblem(good_urdf, "base", "l9"), {"robot.file", "tip link 'l9'"}},
      {"tip above base", urdfProblem(good_urdf, "l2", "l1"), {"robot.file", "does not descend"}},
      {"urdf inertia not PSD", urdfProblem(writeTemp("npd.urdf", urdfText("1", "-0.5", ""))),
       {"robot.file", "link 'l1'", "positive semidefinite", "-0.5"}},
      {"non-serial", urdfProblem(writeTemp("tree.urdf", urdfText("1", "0.08", R"(<link name="side"><inertial><mass value="2"/>
         <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
         <joint name="js" type="fixed"><parent link="l1"/><child link="side"/></joint>)"))),
       {"bad.json", "robot.file", "link 'side'", "not a serial chain"}},
  };
  for (const auto& c : cases) {
    const std::string msg = errorOf(c.text);
    EXPECT_FALSE(msg.empty()) << c.label << ": parsed without error";
    for (const auto& word : c.must_mention)
      EXPECT_NE(msg.find(word), std::string::npos) << c.label << ": message '" << msg << "' lacks '" << word << "'";
  }
}

TEST(ProblemFile, LimitsThatCannotHoldTheArmAreRejected) {
  std::string t = replaced(kGood, "\"inertias\": [0.08, 0.08]", "\"inertias\": [0.08, 0.08], \"gravity\": 9.81");
  t = replaced(t, "\"torque_max\": [40.0, 20.0]", "\"torque_max\": [1.0, 1.0]");
  const std::string msg = errorOf(t);
  EXPECT_NE(msg.find("cannot hold the arm"), std::string::npos) << msg;
  EXPECT_NE(msg.find("bad.json"), std::string::npos) << msg;
}

// A point mass pushed by a constant force f (m q'' + f = tau) whose torque limit equals f: the
// limits hold it at rest everywhere (tau = f is allowed), but from rest s''_max = (tau_max - f)/m = 0,
// so it can never leave s = 0. Reversing the path makes the same arm unable to stop at s_f.
std::string pushedPointMass(double force, double tau_min, double tau_max, double q0, double q1) {
  std::ostringstream os;
  os << R"({"name": "pushed", "robot": {"type": "point_mass", "mass": 2.0, "gravity_force": )" << force
     << R"(}, "path": {"type": "joint_line", "start": [)" << q0 << "], \"end\": [" << q1
     << R"(]}, "limits": {"torque_min": [)" << tau_min << "], \"torque_max\": [" << tau_max << "]}}";
  return os.str();
}

TEST(ProblemFile, HoldableEverywhereButUnableToStartOrStopIsRejected) {
  // Can be held everywhere, cannot start: checkHoldable alone accepts it.
  const std::string cannot_start = pushedPointMass(5.0, -10.0, 5.0, 0.0, 1.0);
  std::string msg = errorOf(cannot_start);
  EXPECT_NE(msg.find("bad.json"), std::string::npos) << msg;
  EXPECT_NE(msg.find("cannot leave s = 0 forward"), std::string::npos) << msg;
  EXPECT_NE(msg.find("at s = 0 "), std::string::npos) << msg;
  EXPECT_NE(msg.find("joint 1"), std::string::npos) << msg;
  {
    Limits lim{VectorXd::Constant(1, -10.0), VectorXd::Constant(1, 5.0), VectorXd()};
    const PathProblem p("pushed", std::make_unique<PointMass>(2.0, 5.0),
                        std::make_unique<JointLinePath>(VectorXd::Zero(1), VectorXd::Ones(1)), lim);
    EXPECT_NO_THROW(p.checkHoldable());
    EXPECT_THROW(p.checkRestToRest(), std::invalid_argument);
  }
  // The force pulls towards s = 0 at the lower limit: it starts (s''_max = 15/2) but cannot brake.
  msg = errorOf(pushedPointMass(-5.0, -5.0, 10.0, 0.0, 1.0));
  EXPECT_NE(msg.find("cannot stop at s_f"), std::string::npos) << msg;
  EXPECT_NE(msg.find("at s = 1 "), std::string::npos) << msg;
  // Moving the other way (q' = -1, m = -2) it brakes easily but now cannot start: s'' <= 0 at s = 0.
  msg = errorOf(pushedPointMass(-5.0, -5.0, 10.0, 1.0, 0.0));
  EXPECT_NE(msg.find("cannot leave s = 0 forward"), std::string::npos) << msg;
  // A margin in the limit is enough to start.
  EXPECT_EQ(errorOf(pushedPointMass(5.0, -10.0, 5.5, 0.0, 1.0)), "");
}

TEST(ProblemFile, UnknownCatalogueNameListsTheCatalogue) {
  try {
    loadProblem("no-such-problem");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("two-link-line"), std::string::npos);
  }
  EXPECT_THROW(loadProblemFile("/nonexistent/x.json"), InputError);
}

// ---- joint waypoints from CSV files, clamped ends, Cartesian tool paths ----

const char* kArm = R"("robot": {"type": "planar2r", "link_lengths": [1.0, 1.0], "com_distances": [0.5, 0.5],
            "masses": [1.0, 1.0], "inertias": [0.08, 0.08]}, "limits": {"torque_max": [40.0, 20.0]})";

std::string problemWithPath(const std::string& path_json) {
  return std::string("{\"name\": \"t\", ") + kArm + ", \"path\": " + path_json + "}";
}

class Files : public ::testing::Test {
 protected:
  std::filesystem::path dir_ = std::filesystem::temp_directory_path() /
                               ("tebench_pf_" + std::to_string(::getpid()));
  void SetUp() override { std::filesystem::create_directories(dir_ / "sub"); }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const auto p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  // Writes the problem file sub/p.json with the given path and returns the loader's message ("" if it loads).
  std::string errorOfFile(const std::string& path_json) {
    try {
      loadProblemFile(write("sub/p.json", problemWithPath(path_json)));
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
};

TEST_F(Files, WaypointsFromCsvRelativeToTheProblemFile) {
  write("sub/w.csv", "# planner output\nq1,q2\n0.0, 0.3\n0.5,1.0\r\n\n1.3,0.8\n1.5,1.6\n");
  const PathProblem p = loadProblemFile(write("sub/p.json", problemWithPath(
      R"({"type": "joint_spline", "waypoints_file": "w.csv", "start_tangent": [1.0, 0.0]})")));
  const std::vector<VectorXd> w = {Eigen::Vector2d(0.0, 0.3), Eigen::Vector2d(0.5, 1.0), Eigen::Vector2d(1.3, 0.8),
                                   Eigen::Vector2d(1.5, 1.6)};
  const JointSplinePath ref(w, SplineEnds{Eigen::Vector2d(1.0, 0.0), VectorXd()});
  EXPECT_EQ(p.path().type(), "joint_spline");
  EXPECT_EQ(p.path().parameterUnit(), "rad");
  EXPECT_DOUBLE_EQ(p.length(), ref.length());
  EXPECT_EQ(p.path().breakpoints(), ref.breakpoints());
  PathDerivatives a(2), b(2);
  for (double s : {0.0, 0.4, 1.1, ref.length()}) {
    p.path().evaluate(s, a);
    ref.evaluate(s, b);
    EXPECT_EQ(a.q, b.q);
    EXPECT_EQ(a.dq, b.dq);
  }
}

TEST_F(Files, BadWaypointFilesNameFileFieldLineAndValue) {
  write("sub/letters.csv", "0.0,0.3\n0.5,abc\n");
  write("sub/short.csv", "0.0,0.3\n0.5\n");
  write("sub/one.csv", "q1,q2\n0.0,0.3\n");
  write("sub/same.csv", "0.0,0.3\n0.0,0.3\n");
  const std::vector<BadCase> cases = {
      {"missing file", problemWithPath(R"({"type": "joint_spline", "waypoints_file": "nope.csv"})"),
       {"p.json", "path.waypoints_file", "nope.csv", "cannot open"}},
      {"not a number", problemWithPath(R"({"type": "joint_spline", "waypoints_file": "letters.csv"})"),
       {"path.waypoints_file", "letters.csv line 2", "column 2", "'abc'"}},
      {"wrong width", problemWithPath(R"({"type": "joint_spline", "waypoints_file": "short.csv"})"),
       {"short.csv line 2", "expected 2 numbers, got 1"}},
      {"one waypoint", problemWithPath(R"({"type": "joint_spline", "waypoints_file": "one.csv"})"),
       {"one.csv", "at least 2 waypoints, got 1"}},
      {"repeated waypoint", problemWithPath(R"({"type": "joint_spline", "waypoints_file": "same.csv"})"),
       {"path.waypoints_file", "waypoints 0 and 1 coincide"}},
      {"both sources", problemWithPath(R"({"type": "joint_spline", "waypoints_file": "one.csv", "waypoints": [[0, 0], [1, 1]]})"),
       {"path.waypoints", "exactly one"}},
      {"bad tangent", problemWithPath(R"({"type": "joint_spline", "waypoints": [[0, 0], [1, 1]], "end_tangent": [1, 2, 3]})"),
       {"path.end_tangent", "expected 2 entries"}},
      {"nan tangent", problemWithPath(R"({"type": "joint_spline", "waypoints": [[0, 0], [1, 1]], "start_tangent": ["nan", 0]})"),
       {"path.start_tangent[0]", "finite"}},
  };
  for (const auto& c : cases) {
    const std::string msg = errorOfFile(c.text.substr(c.text.find("\"path\": ") + 8, c.text.size() - c.text.find("\"path\": ") - 9));
    EXPECT_FALSE(msg.empty()) << c.label << ": parsed without error";
    for (const auto& word : c.must_mention)
      EXPECT_NE(msg.find(word), std::string::npos) << c.label << ": message '" << msg << "' lacks '" << word << "'";
  }
}

TEST(ProblemFile, ToolPathsParseAndBadOnesAreNamed) {
  // The generic tool line of the catalogue problem gives the same joint path as planar2r_line.
  const std::string line = problemWithPath(
      R"({"type": "tool_line", "start": [1.6, 0.4], "end": [0.4, 1.6], "seed": [-0.5, 1.5]})");
  const PathProblem generic = parseProblem(line, "line.json");
  const PathProblem closed = loadProblem("two-link-line");
  EXPECT_EQ(generic.path().type(), "tool_line");
  EXPECT_EQ(generic.path().parameterUnit(), "m");
  EXPECT_NEAR(generic.length(), closed.length(), 1e-15);
  for (double s : {0.0, 0.5, 1.2, closed.length()})
    EXPECT_LT((generic.evaluate(s).q - closed.evaluate(s).q).norm(), 1e-12) << "s = " << s;
  const PathProblem arc = parseProblem(problemWithPath(
      R"({"type": "tool_arc", "centre": [1.0, 0.5], "start": [1.5, 0.5], "angle": 1.5, "seed": [0, 1.5],
          "min_singular_value": 0.01, "joint_min": [-3, 0], "joint_max": [3, 3]})"), "arc.json");
  EXPECT_NEAR(arc.length(), 0.75, 1e-15);

  const std::string pm = R"({"name": "t", "robot": {"type": "point_mass", "mass": 1.0}, "limits": {"torque_max": [1.0]},
      "path": {"type": "tool_line", "start": [0, 0], "end": [1, 0], "seed": [0]}})";
  const std::string g = line;
  const std::vector<BadCase> cases = {
      {"no kinematics", pm, {"path.type", "tool_line", "needs a robot with kinematics", "point_mass"}},
      {"3-d point on a planar arm", replaced(g, "\"start\": [1.6, 0.4]", "\"start\": [1.6, 0.4, 0]"), {"path.start", "expected 2 entries"}},
      {"missing seed", replaced(g, ", \"seed\": [-0.5, 1.5]", ""), {"path.seed", "missing"}},
      {"seed off the workspace", replaced(g, "\"start\": [1.6, 0.4]", "\"start\": [2.6, 0.4]"), {"line.json", "path", "start of the path"}},
      {"into the singularity margin", replaced(replaced(g, "\"end\": [0.4, 1.6]", "\"end\": [1.999, 0.0]"), "\"seed\"", "\"min_singular_value\": 0.1, \"seed\""), {"path", "singularity margin at s = "}},
      {"negative margin", replaced(g, "\"seed\"", "\"min_singular_value\": -1, \"seed\""), {"path.min_singular_value", "-1", "non-negative"}},
      {"joint limits", replaced(g, "\"seed\"", "\"joint_min\": [-3, 1.0], \"joint_max\": [3, 1.5], \"seed\""), {"path", "joint limits at s = ", "q[1]"}},
      {"half the joint limits", replaced(g, "\"seed\"", "\"joint_min\": [-3, 1.0], \"seed\""), {"path.joint_max", "missing"}},
      {"zero angle", problemWithPath(R"({"type": "tool_arc", "centre": [1.0, 0.5], "start": [1.5, 0.5], "angle": 0, "seed": [0, 1.5]})"),
       {"path.angle", "0 < |angle|"}},
      {"zero radius", problemWithPath(R"({"type": "tool_arc", "centre": [1.0, 0.5], "start": [1.0, 0.5], "angle": 1, "seed": [0, 1.5]})"),
       {"path.start", "radius 0"}},
  };
  for (const auto& c : cases) {
    std::string msg;
    try {
      parseProblem(c.text, "line.json");
    } catch (const InputError& e) {
      msg = e.what();
    }
    EXPECT_FALSE(msg.empty()) << c.label << ": parsed without error";
    for (const auto& word : c.must_mention)
      EXPECT_NE(msg.find(word), std::string::npos) << c.label << ": message '" << msg << "' lacks '" << word << "'";
  }
}

// ---- the command line ----

using CliRun = testing::CommandOutput;

CliRun runTebench(const std::string& args) {
  return testing::runShell(std::string(TEBENCH_BINARY_DIR) + "/harness/tebench " + args);
}

class Cli : public ::testing::Test {
 protected:
  std::filesystem::path dir_ = std::filesystem::temp_directory_path() /
                               ("tebench_cli_" + std::to_string(::getpid()));
  void SetUp() override { std::filesystem::create_directories(dir_); }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const auto p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
};

TEST_F(Cli, CheckAcceptsGoodAndRejectsBadFiles) {
  const CliRun ok = runTebench("check " + write("good.json", kGood));
  EXPECT_EQ(ok.code, 0) << ok.text;
  const std::string bad = write("bad.json", replaced(kGood, "\"masses\": [1.0, 1.0]", "\"masses\": [-1.0, 1.0]"));
  const CliRun r = runTebench("check " + bad);
  EXPECT_EQ(r.code, 2) << r.text;
  EXPECT_NE(r.text.find("bad.json"), std::string::npos) << r.text;
  EXPECT_NE(r.text.find("robot.masses[0]"), std::string::npos) << r.text;
}

TEST_F(Cli, SolveRejectsUnknownMethodAndNegativeEps2) {
  CliRun r = runTebench("solve --problem point-mass --method no-such-method --eps2 0");
  EXPECT_EQ(r.code, 2) << r.text;
  EXPECT_NE(r.text.find("unknown method 'no-such-method'"), std::string::npos) << r.text;
  r = runTebench("solve --problem point-mass --method bangbang --eps2=-1");
  EXPECT_EQ(r.code, 2) << r.text;
  EXPECT_NE(r.text.find("-1"), std::string::npos) << r.text;
  r = runTebench("solve --problem point-mass --method bangbang --eps2 nan");
  EXPECT_EQ(r.code, 2) << r.text;
  EXPECT_NE(r.text.find("nan"), std::string::npos) << r.text;
  r = runTebench("solve --problem no-such-problem --method x --eps2 0");
  EXPECT_EQ(r.code, 2) << r.text;
  EXPECT_NE(r.text.find("unknown problem"), std::string::npos) << r.text;
  r = runTebench("frobnicate");
  EXPECT_NE(r.code, 0) << r.text;
  EXPECT_LT(r.code, 128) << "crashed: " << r.text;
}

// Every catalogue problem loads and `tebench check` accepts its file, and docs/catalogue.md has a
// paragraph for it (a heading "### `name`" followed by text).
TEST(Catalogue, EveryProblemLoadsChecksAndIsDocumented) {
  const std::vector<std::string> names = catalogueNames();
  EXPECT_GE(names.size(), 16u);
  std::ifstream doc(std::string(TEBENCH_TEST_DATA_DIR) + "/../../docs/catalogue.md");
  ASSERT_TRUE(doc) << "docs/catalogue.md not found";
  std::stringstream ss;
  ss << doc.rdbuf();
  const std::string text = ss.str();
  // Every problem is checked in the Release pass; under the sanitizers (~10x slower, 90 s of a
  // loaded machine) every other one, the documentation of all of them.
  const size_t stride = tebench::testing::bySize<size_t>(1, 2);
  for (size_t k = 0; k < names.size(); ++k) {
    const std::string& name = names[k];
    if (k % stride == 0) {
      const CliRun r =
          runTebench("check '" + std::string(TEBENCH_TEST_DATA_DIR) + "/../../problems/catalogue/" + name + ".json'");
      EXPECT_EQ(r.code, 0) << name << ": " << r.text;
      EXPECT_NE(r.text.find("ok: problem '" + name + "'"), std::string::npos) << r.text;
    }
    const std::string heading = "### `" + name + "`\n";
    const auto at = text.find(heading);
    ASSERT_NE(at, std::string::npos) << "docs/catalogue.md has no paragraph for " << name;
    // The paragraph: non-blank text before the next heading.
    const auto body = text.find_first_not_of("\n", at + heading.size());
    ASSERT_NE(body, std::string::npos) << name;
    EXPECT_NE(text[body], '#') << "docs/catalogue.md: empty paragraph for " << name;
    EXPECT_GT(text.find("\n#", body) - body, 200u) << "docs/catalogue.md: paragraph for " << name << " too short";
  }
}

}  // namespace
}  // namespace tebench
