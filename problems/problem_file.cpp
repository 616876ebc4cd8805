#include "problems/problem_file.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>

#include "problems/cartesian_paths.h"
#include "problems/input_file.h"
#include "problems/paths.h"
#include "problems/planar2r.h"
#include "problems/point_mass.h"
#include "problems/serial_chain.h"
#include "problems/urdf_chain.h"

namespace tebench {
namespace {

using nlohmann::json;

std::string fmtNum(double x) {
  std::ostringstream os;
  os << x;
  return os.str();
}

// Reads one JSON object, remembering its field path for messages and refusing unknown keys.
class Reader {
 public:
  Reader(const json& j, std::string source, std::string where)
      : j_(j), source_(std::move(source)), where_(std::move(where)) {
    if (!j_.is_object()) fail(where_, j_, "expected an object");
  }

  [[noreturn]] void fail(const std::string& field, const json& value, const std::string& why) const {
    std::ostringstream os;
    os << source_ << ": field '" << field << "'";
    if (!value.is_null()) os << " = " << shortJson(value);
    os << ": " << why;
    throw InputError(os.str());
  }
  std::string path(const std::string& key) const { return where_.empty() ? key : where_ + "." + key; }

  bool has(const std::string& key) const { return j_.contains(key); }

  const json& get(const std::string& key) {
    used_.insert(key);
    if (!j_.contains(key)) fail(path(key), json(), "missing (required)");
    return j_.at(key);
  }

  std::string str(const std::string& key) {
    const json& v = get(key);
    if (!v.is_string()) fail(path(key), v, "expected a string");
    return v.get<std::string>();
  }
  std::string str(const std::string& key, const std::string& def) { return has(key) ? str(key) : (used_.insert(key), def); }

  double num(const std::string& key, bool positive = false, bool nonneg = false) {
    const json& v = get(key);
    return checkNum(path(key), v, positive, nonneg);
  }
  double num(const std::string& key, double def, bool positive, bool nonneg) {
    if (!has(key)) return def;
    return num(key, positive, nonneg);
  }

  VectorXd vec(const std::string& key, Eigen::Index size, bool positive = false) {
    const json& v = get(key);
    if (!v.is_array()) fail(path(key), v, "expected an array of numbers");
    if (size >= 0 && static_cast<Eigen::Index>(v.size()) != size)
      fail(path(key), v, "expected " + std::to_string(size) + " entries, got " + std::to_string(v.size()));
    if (v.empty()) fail(path(key), v, "must not be empty");
    VectorXd out(static_cast<Eigen::Index>(v.size()));
    for (size_t i = 0; i < v.size(); ++i)
      out[static_cast<Eigen::Index>(i)] = checkNum(path(key) + "[" + std::to_string(i) + "]", v[i], positive, false);
    return out;
  }

  void finish() const {
    for (auto it = j_.begin(); it != j_.end(); ++it)
      if (!used_.count(it.key())) fail(path(it.key()), json(), "unknown field");
  }

  double checkNum(const std::string& field, const json& v, bool positive, bool nonneg) const {
    // JSON has no NaN/inf literal; nlohmann turns them into null, and strings like "nan" stay strings.
    if (!v.is_number()) fail(field, v, "expected a finite number");
    const double x = v.get<double>();
    if (!std::isfinite(x)) fail(field, v, "expected a finite number");
    if (!(std::abs(x) <= kMaxInputMagnitude))
      fail(field, v,
           "outside the accepted range: |value| <= " + fmtNum(kMaxInputMagnitude) + " (docs/problem-format.md)");
    if (positive && !(x > 0.0)) fail(field, v, "must be positive");
    if (positive && !(x >= kMinPositiveInput))
      fail(field, v, "below the accepted range: positive values are >= " + fmtNum(kMinPositiveInput) +
                         " (docs/problem-format.md)");
    if (nonneg && !(x >= 0.0)) fail(field, v, "must be non-negative");
    return x;
  }

  const std::string& source() const { return source_; }

 private:
  const json& j_;
  std::string source_, where_;
  std::set<std::string> used_;
};

// A symmetric inertia tensor from [Ixx, Iyy, Izz] or [Ixx, Iyy, Izz, Ixy, Ixz, Iyz], positive semidefinite.
Eigen::Matrix3d readInertia(Reader& r, const std::string& key) {
  const VectorXd v = r.vec(key, -1);
  if (v.size() != 3 && v.size() != 6)
    r.fail(r.path(key), json(std::vector<double>(v.data(), v.data() + v.size())),
           "expected [Ixx, Iyy, Izz] or [Ixx, Iyy, Izz, Ixy, Ixz, Iyz]");
  Eigen::Matrix3d I = v.head<3>().asDiagonal();
  if (v.size() == 6) {
    I(0, 1) = I(1, 0) = v[3];
    I(0, 2) = I(2, 0) = v[4];
    I(1, 2) = I(2, 1) = v[5];
  }
  const double lmin = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues().minCoeff();
  if (lmin < -1e-12 * std::max(1.0, I.norm()))
    r.fail(r.path(key), json(std::vector<double>(v.data(), v.data() + v.size())),
           "inertia tensor about the centre of mass is not positive semidefinite (smallest eigenvalue " +
               std::to_string(lmin) + ")");
  return I;
}

Eigen::Vector3d vec3(Reader& r, const std::string& key) {
  const VectorXd v = r.vec(key, 3);
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

// Roll-pitch-yaw (about fixed x, then y, then z), as in URDF.
Eigen::Matrix3d rpyMatrix(const Eigen::Vector3d& rpy) {
  using Eigen::AngleAxisd;
  using Eigen::Vector3d;
  return (AngleAxisd(rpy[2], Vector3d::UnitZ()) * AngleAxisd(rpy[1], Vector3d::UnitY()) *
          AngleAxisd(rpy[0], Vector3d::UnitX()))
      .toRotationMatrix();
}

// Reflected motor inertia G^2 Jm from the optional "gear_ratio" and "rotor_inertia" of one link.
double readMotor(Reader& r) {
  if (!r.has("gear_ratio") && !r.has("rotor_inertia")) return 0.0;
  if (!r.has("gear_ratio")) r.fail(r.path("gear_ratio"), json(), "missing (rotor_inertia is given)");
  if (!r.has("rotor_inertia")) r.fail(r.path("rotor_inertia"), json(), "missing (gear_ratio is given)");
  const double G = r.num("gear_ratio");
  if (G == 0.0) r.fail(r.path("gear_ratio"), G, "must not be zero");
  return G * G * r.num("rotor_inertia", false, true);
}

// serial_dh and urdf robots (docs/problem-format.md).
std::unique_ptr<RobotModel> readSerialChain(Reader& robot, const std::string& type) {
  SerialChainSpec spec;
  if (type == "serial_dh") {
    const std::string conv = robot.str("convention", "standard");
    if (conv != "standard" && conv != "modified")
      robot.fail(robot.path("convention"), conv, "expected \"standard\" or \"modified\"");
    const json& links = robot.get("links");
    if (!links.is_array() || links.empty())
      robot.fail(robot.path("links"), links, "expected a non-empty array of DH rows");
    std::vector<DHRow> rows;
    for (size_t k = 0; k < links.size(); ++k) {
      Reader l(links[k], robot.source(), robot.path("links") + "[" + std::to_string(k) + "]");
      DHRow row;
      row.name = l.str("name", "");
      row.a = l.num("a");
      row.alpha = l.num("alpha");
      row.d = l.num("d", 0.0, false, false);
      row.theta = l.num("theta", 0.0, false, false);
      const std::string joint = l.str("joint", "revolute");
      if (joint != "revolute" && joint != "prismatic")
        l.fail(l.path("joint"), joint, "expected \"revolute\" or \"prismatic\"");
      row.prismatic = joint == "prismatic";
      row.mass = l.num("mass", false, true);
      row.com = vec3(l, "com");
      row.inertia = readInertia(l, "inertia");
      row.motor_inertia = readMotor(l);
      l.finish();
      rows.push_back(row);
    }
    const Eigen::Vector3d g = robot.has("gravity") ? vec3(robot, "gravity") : Eigen::Vector3d(0.0, 0.0, -9.81);
    Eigen::Matrix3d tool_R = Eigen::Matrix3d::Identity();
    Eigen::Vector3d tool_p = Eigen::Vector3d::Zero();
    if (robot.has("tool")) {
      Reader t(robot.get("tool"), robot.source(), robot.path("tool"));
      if (t.has("position")) tool_p = vec3(t, "position");
      if (t.has("rpy")) tool_R = rpyMatrix(vec3(t, "rpy"));
      t.finish();
    }
    spec = chainFromDH(rows, conv == "modified", g, tool_R, tool_p);
  } else {
    namespace fs = std::filesystem;
    const std::string file = robot.str("file");
    fs::path full(file);
    if (full.is_relative()) full = fs::path(robot.source()).parent_path() / full;
    const std::string base = robot.str("base"), tip = robot.str("tip");
    try {
      checkInputFile(full.string(), "the URDF file");
    } catch (const InputError& e) {
      robot.fail(robot.path("file"), file, e.what());
    }
    try {
      spec = chainFromUrdf(full.string(), base, tip);
    } catch (const std::invalid_argument& e) {
      robot.fail(robot.path("file"), file, e.what());
    }
    if (robot.has("gravity")) spec.gravity = vec3(robot, "gravity");
    if (robot.has("reflected_motor_inertia")) {
      const VectorXd r = robot.vec("reflected_motor_inertia", static_cast<Eigen::Index>(spec.joints.size()));
      for (Eigen::Index i = 0; i < r.size(); ++i) {
        if (!(r[i] >= 0.0))
          robot.fail(robot.path("reflected_motor_inertia") + "[" + std::to_string(i) + "]", r[i], "must be non-negative");
        spec.joints[static_cast<size_t>(i)].motor_inertia = r[i];
      }
    }
  }
  if (robot.has("task_dimension")) {
    const double td = robot.num("task_dimension");
    if (td != 2 && td != 3 && td != 6) robot.fail(robot.path("task_dimension"), td, "expected 2, 3 or 6");
    spec.task_dimension = static_cast<int>(td);
  }
  robot.finish();
  try {
    return std::make_unique<SerialChain>(std::move(spec), type);
  } catch (const std::invalid_argument& e) {
    robot.fail(robot.path(type == "urdf" ? "file" : "links"), json(), e.what());
  }
}

std::unique_ptr<RobotModel> readRobot(Reader& robot) {
  const std::string type = robot.str("type");
  if (type == "planar2r") {
    Planar2RParams p;
    const VectorXd L = robot.vec("link_lengths", 2, true);
    const VectorXd lc = robot.vec("com_distances", 2, true);
    const VectorXd m = robot.vec("masses", 2, true);
    const VectorXd I = robot.vec("inertias", 2, true);
    p.l1 = L[0]; p.l2 = L[1]; p.lc1 = lc[0]; p.lc2 = lc[1];
    p.m1 = m[0]; p.m2 = m[1]; p.I1 = I[0]; p.I2 = I[1];
    p.gravity = robot.num("gravity", 0.0, false, true);
    robot.finish();
    return std::make_unique<Planar2R>(p);
  }
  if (type == "point_mass") {
    const double mass = robot.num("mass", true);
    const double f = robot.num("gravity_force", 0.0, false, false);
    robot.finish();
    return std::make_unique<PointMass>(mass, f);
  }
  if (type == "serial_dh" || type == "urdf") return readSerialChain(robot, type);
  robot.fail(robot.path("type"), type, "unknown robot type (known: planar2r, point_mass, serial_dh, urdf)");
}

// Joint waypoints from a CSV file: one waypoint per line, n comma-separated numbers; blank
// lines and lines starting with '#' are skipped, and so is a first line that is not numeric
// (a header).
std::vector<VectorXd> readWaypointsCsv(Reader& path, const std::string& field, const std::string& name, int n) {
  namespace fs = std::filesystem;
  fs::path file(name);
  if (file.is_relative()) file = fs::path(path.source()).parent_path() / file;
  std::string text;
  try {
    text = readInputFile(file.string(), "the waypoints file");
  } catch (const InputError& e) {
    path.fail(field, name, e.what());
  }
  std::istringstream in(text);
  std::vector<VectorXd> pts;
  std::string line;
  bool first = true;
  for (int lineno = 1; std::getline(in, line); ++lineno) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto begin = line.find_first_not_of(" \t");
    if (begin == std::string::npos || line[begin] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    VectorXd q(n);
    bool numeric = true;
    std::string bad;
    for (size_t i = 0; i < cells.size() && static_cast<int>(i) < n; ++i) {
      const std::string& c = cells[i];
      char* endp = nullptr;
      const double v = std::strtod(c.c_str(), &endp);
      const bool rest_blank = endp != c.c_str() && std::string(endp).find_first_not_of(" \t") == std::string::npos;
      if (!rest_blank || !std::isfinite(v)) {
        numeric = false;
        bad = "column " + std::to_string(i + 1) + " = '" + shortText(c) + "' is not a finite number";
        break;
      }
      q[static_cast<Eigen::Index>(i)] = v;
    }
    if (!numeric && first && pts.empty()) {  // a header line
      first = false;
      continue;
    }
    first = false;
    const std::string at = file.string() + " line " + std::to_string(lineno) + ": ";
    if (!numeric) path.fail(field, name, at + bad);
    if (static_cast<int>(cells.size()) != n)
      path.fail(field, name, at + "expected " + std::to_string(n) + " numbers, got " + std::to_string(cells.size()));
    pts.push_back(q);
  }
  if (pts.size() < 2) path.fail(field, name, file.string() + ": expected at least 2 waypoints, got " + std::to_string(pts.size()));
  return pts;
}

std::string jointUnitOf(const RobotModel& robot) {
  std::vector<std::string> units;
  for (int i = 0; i < robot.dof(); ++i) units.push_back(robot.jointUnit(i));
  return jointSpaceUnit(units);
}

// A point of a Cartesian path: (x, y) for a planar robot, (x, y, z) otherwise.
Eigen::Vector3d readPoint(Reader& path, const std::string& key, bool planar) {
  const VectorXd v = path.vec(key, planar ? 2 : 3);
  return planar ? Eigen::Vector3d(v[0], v[1], 0.0) : Eigen::Vector3d(v[0], v[1], v[2]);
}

std::unique_ptr<Path> readPath(Reader& path, int n, const RobotModel& robot) {
  const std::string type = path.str("type");
  try {
    if (type == "joint_line") {
      const VectorXd a = path.vec("start", n), b = path.vec("end", n);
      path.finish();
      if ((a - b).norm() == 0.0) path.fail(path.path("end"), json(), "coincides with start");
      return std::make_unique<JointLinePath>(a, b, jointUnitOf(robot));
    }
    if (type == "joint_spline") {
      std::vector<VectorXd> pts;
      if (path.has("waypoints") == path.has("waypoints_file"))
        path.fail(path.path("waypoints"), json(), "give exactly one of 'waypoints' and 'waypoints_file'");
      if (path.has("waypoints")) {
        const json& w = path.get("waypoints");
        if (!w.is_array() || w.size() < 2) path.fail(path.path("waypoints"), w, "expected an array of at least 2 waypoints");
        for (size_t k = 0; k < w.size(); ++k) {
          const std::string f = path.path("waypoints") + "[" + std::to_string(k) + "]";
          if (!w[k].is_array() || static_cast<int>(w[k].size()) != n)
            path.fail(f, w[k], "expected " + std::to_string(n) + " numbers");
          VectorXd q(n);
          for (int i = 0; i < n; ++i) q[i] = path.checkNum(f, w[k][static_cast<size_t>(i)], false, false);
          pts.push_back(q);
        }
      } else {
        pts = readWaypointsCsv(path, path.path("waypoints_file"), path.str("waypoints_file"), n);
      }
      SplineEnds ends;
      if (path.has("start_tangent")) ends.start_tangent = path.vec("start_tangent", n);
      if (path.has("end_tangent")) ends.end_tangent = path.vec("end_tangent", n);
      path.finish();
      for (size_t k = 1; k < pts.size(); ++k)
        if ((pts[k] - pts[k - 1]).norm() == 0.0)
          path.fail(path.path(path.has("waypoints") ? "waypoints" : "waypoints_file"), json(),
                    "waypoints " + std::to_string(k - 1) + " and " + std::to_string(k) + " coincide");
      return std::make_unique<JointSplinePath>(pts, ends, jointUnitOf(robot));
    }
    if (type == "planar2r_line") {
      const auto* arm = dynamic_cast<const Planar2R*>(&robot);
      if (!arm) path.fail(path.path("type"), type, "needs robot type planar2r");
      const VectorXd a = path.vec("start", 2), b = path.vec("end", 2);
      const std::string elbow = path.str("elbow", "up");
      if (elbow != "up" && elbow != "down")
        path.fail(path.path("elbow"), elbow, "expected \"up\" (q2 in (0, pi)) or \"down\" (q2 in (-pi, 0))");
      path.finish();
      return std::make_unique<Planar2RLinePath>(arm->params().l1, arm->params().l2, Eigen::Vector2d(a[0], a[1]),
                                                Eigen::Vector2d(b[0], b[1]), elbow == "up" ? 1 : -1);
    }
    if (type == "tool_line" || type == "tool_arc") {
      const Kinematics* kin = robot.kinematics();
      if (!kin) path.fail(path.path("type"), type, "needs a robot with kinematics (robot type " + robot.type() + " has none)");
      const bool planar = kin->planar();
      std::unique_ptr<ToolCurve> curve;
      if (type == "tool_line") {
        const Eigen::Vector3d a = readPoint(path, "start", planar), b = readPoint(path, "end", planar);
        if ((a - b).norm() == 0.0) path.fail(path.path("end"), json(), "coincides with start");
        curve = std::make_unique<ToolLine>(a, b);
      } else {
        const Eigen::Vector3d c = readPoint(path, "centre", planar), a = readPoint(path, "start", planar);
        const Eigen::Vector3d normal = planar ? Eigen::Vector3d::UnitZ() : readPoint(path, "normal", false);
        const double angle = path.num("angle");
        if (!(std::abs(angle) > 0.0) || std::abs(angle) > 2.0 * M_PI)
          path.fail(path.path("angle"), angle, "expected 0 < |angle| <= 2 pi [rad]");
        if ((a - c).norm() == 0.0) path.fail(path.path("start"), json(), "coincides with centre (radius 0)");
        if (!planar && normal.norm() == 0.0) path.fail(path.path("normal"), json(), "must not be zero");
        if (!planar && std::abs(normal.normalized().dot(a - c)) > 1e-9 * (a - c).norm())
          path.fail(path.path("start"), json(), "start - centre must be perpendicular to the normal");
        curve = std::make_unique<ToolArc>(c, a, normal, angle);
      }
      const VectorXd seed = path.vec("seed", n);
      CartesianPathOptions opt;
      opt.min_singular_value = path.num("min_singular_value", opt.min_singular_value, false, true);
      if (path.has("joint_min") != path.has("joint_max"))
        path.fail(path.path(path.has("joint_min") ? "joint_max" : "joint_min"), json(), "missing (joint_min and joint_max go together)");
      if (path.has("joint_min")) {
        opt.joint_min = path.vec("joint_min", n);
        opt.joint_max = path.vec("joint_max", n);
        for (int i = 0; i < n; ++i)
          if (!(opt.joint_min[i] < opt.joint_max[i]))
            path.fail(path.path("joint_min") + "[" + std::to_string(i) + "]", opt.joint_min[i], "must be below joint_max");
      }
      path.finish();
      return std::make_unique<CartesianPath>(*kin, std::move(curve), seed, opt);
    }
  } catch (const std::invalid_argument& e) {
    path.fail(path.path("type"), type, e.what());
  }
  path.fail(path.path("type"), type,
            "unknown path type (known: joint_line, joint_spline, planar2r_line, tool_line, tool_arc)");
}

}  // namespace

PathProblem parseProblem(const std::string& text, const std::string& source) {
  const json j = parseJsonInput(text, source);
  Reader top(j, source, "");
  const std::string name = top.str("name");
  // The name becomes part of file names in run folders (profiles, figures).
  if (name.empty() || name.size() > kMaxNameChars)
    top.fail("name", name, "expected 1 to " + std::to_string(kMaxNameChars) + " characters");
  if (top.has("description")) top.str("description");

  Reader robot_r(top.get("robot"), source, "robot");
  std::unique_ptr<RobotModel> robot = readRobot(robot_r);
  const int n = robot->dof();

  Reader path_r(top.get("path"), source, "path");
  std::unique_ptr<Path> path = readPath(path_r, n, *robot);
  const double sf = path->length();
  if (!std::isfinite(sf)) top.fail("path", json(), "the path length s_f = " + fmtNum(sf) + " is not finite");
  if (!(sf >= kMinPathLength))
    top.fail("path", json(), "the path length s_f = " + fmtNum(sf) + " " + path->parameterUnit() +
                                 " is below the accepted " + fmtNum(kMinPathLength) + " (a degenerate path)");

  Reader lim(top.get("limits"), source, "limits");
  Limits limits;
  limits.tau_max = lim.vec("torque_max", n);
  limits.tau_min = lim.has("torque_min") ? lim.vec("torque_min", n) : VectorXd(-limits.tau_max);
  for (int i = 0; i < n; ++i) {
    if (!(limits.tau_min[i] < limits.tau_max[i]))
      lim.fail("limits.torque_min[" + std::to_string(i) + "]", limits.tau_min[i],
               "must be below torque_max[" + std::to_string(i) + "] = " + std::to_string(limits.tau_max[i]));
    if (!(limits.tau_max[i] - limits.tau_min[i] >= kMinPositiveInput))
      lim.fail("limits.torque_min[" + std::to_string(i) + "]", limits.tau_min[i],
               "the torque range torque_max - torque_min = " + fmtNum(limits.tau_max[i] - limits.tau_min[i]) +
                   " of joint " + std::to_string(i) + " is below the accepted " + fmtNum(kMinPositiveInput));
  }
  {
    const VectorXd range = limits.tau_max - limits.tau_min;
    Eigen::Index lo = 0, hi = 0;
    range.minCoeff(&lo);
    range.maxCoeff(&hi);
    if (range[hi] > kMaxTorqueRangeRatio * range[lo])
      lim.fail("limits.torque_max[" + std::to_string(lo) + "]", limits.tau_max[lo],
               "the torque ranges of joints " + std::to_string(lo) + " and " + std::to_string(hi) + " (" +
                   fmtNum(range[lo]) + " and " + fmtNum(range[hi]) + ") differ by more than the accepted factor " +
                   fmtNum(kMaxTorqueRangeRatio) + " (docs/problem-format.md)");
  }
  if (lim.has("velocity_max")) limits.velocity_max = lim.vec("velocity_max", n, true);
  lim.finish();

  std::vector<double> eps2;
  if (top.has("eps2")) {
    const json& e = top.get("eps2");
    if (!e.is_array()) top.fail("eps2", e, "expected an array of numbers");
    for (size_t k = 0; k < e.size(); ++k)
      eps2.push_back(top.checkNum("eps2[" + std::to_string(k) + "]", e[k], false, true));
  }
  top.finish();

  std::optional<PathProblem> problem;
  try {
    problem.emplace(name, std::move(robot), std::move(path), std::move(limits), std::move(eps2));
    problem->checkHoldable();
    problem->checkRestToRest();
  } catch (const std::invalid_argument& e) {
    throw InputError(source + ": field 'limits': " + e.what());
  }
  for (size_t k = 0; k < problem->defaultEps2().size(); ++k)
    checkEps2Range(*problem, problem->defaultEps2()[k], source + ": field 'eps2[" + std::to_string(k) + "]'");
  return std::move(*problem);
}

double maxEps2(const PathProblem& problem) {
  const Limits& L = problem.limits();
  const double tau = std::max(L.tau_max.cwiseAbs().maxCoeff(), L.tau_min.cwiseAbs().maxCoeff());
  return kMaxEps2Weight / (tau * tau);
}

void checkEps2Range(const PathProblem& problem, double eps2, const std::string& where) {
  if (!(eps2 >= 0.0) || !std::isfinite(eps2))
    throw InputError(where + " = " + fmtNum(eps2) + ": eps2 must be finite and >= 0");
  if (eps2 > maxEps2(problem))
    throw InputError(where + " = " + fmtNum(eps2) + ": above the accepted " + fmtNum(maxEps2(problem)) +
                     " for problem '" + problem.name() +
                     "' (eps2 times the largest |torque limit| squared may be at most " + fmtNum(kMaxEps2Weight) +
                     "; docs/problem-format.md)");
}

PathProblem loadProblemFile(const std::string& filename) {
  return parseProblem(readInputFile(filename, "the problem file"), filename);
}

std::string catalogueDir() {
  if (const char* env = std::getenv("TEBENCH_CATALOGUE")) return env;
  return TEBENCH_CATALOGUE_DIR;
}

std::vector<std::string> catalogueNames() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(catalogueDir(), ec))
    // <name>.reference.json beside a problem holds its stored references (harness/reference.h).
    if (e.path().extension() == ".json" && e.path().stem().extension() != ".reference")
      names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

PathProblem loadProblem(const std::string& name_or_file) {
  namespace fs = std::filesystem;
  const fs::path cat = fs::path(catalogueDir()) / (name_or_file + ".json");
  if (name_or_file.find('/') == std::string::npos && name_or_file.find(".json") == std::string::npos) {
    std::error_code ec;
    // symlink_status: an entry that is a dangling link or a link loop is reported by loadProblemFile.
    if (fs::exists(fs::symlink_status(cat, ec))) return loadProblemFile(cat.string());
    std::string known;
    for (const auto& n : catalogueNames()) known += (known.empty() ? "" : ", ") + n;
    throw InputError("unknown problem '" + name_or_file + "' (catalogue: " + known + "; or give a .json file)");
  }
  return loadProblemFile(name_or_file);
}

}  // namespace tebench
