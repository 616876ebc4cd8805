#include "harness/trajectory.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "problems/input_error.h"
#include "problems/input_file.h"
#include "problems/kinematics.h"

namespace tebench {
namespace {

// "u/s" for a plain unit, "(u)/s" for one with spaces or signs in it (e.g. "rad+m (mixed)").
std::string per(const std::string& unit, const std::string& denominator) {
  const bool plain = unit.find_first_of(" +") == std::string::npos;
  return (plain ? unit : "(" + unit + ")") + "/" + denominator;
}

// The generalised force of a joint whose coordinate has this unit.
std::string forceUnit(const std::string& joint_unit) {
  if (joint_unit == "rad") return "N m";
  if (joint_unit == "m") return "N";
  return "?";
}

}  // namespace

const TrajectoryColumn* JointTrajectory::column(const std::string& name) const {
  for (const auto& c : columns)
    if (c.name == name) return &c;
  return nullptr;
}

JointTrajectory sampleJointTrajectory(const PathProblem& problem, const Solution& sol, double rate_hz,
                                      const EvalOptions& options) {
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) {
    std::ostringstream os;
    os << "trajectory rate = " << rate_hz << " Hz: expected a positive finite number";
    throw InputError(os.str());
  }
  const std::string why = checkProfile(problem, sol);
  if (!why.empty()) throw InputError("cannot sample the trajectory: " + why);
  const double T = readMotionTime(problem, sol, options);
  if (!std::isfinite(T)) {
    const Metrics m = evaluate(problem, sol, 0.0, EvalOptions{options.intervals, false});
    throw InputError("cannot sample the trajectory: " + m.error);
  }
  if (T * rate_hz + 1.0 > kMaxTrajectoryRows) {
    std::ostringstream os;
    os << "trajectory at " << rate_hz << " Hz over T = " << T << " s would have " << T * rate_hz + 1.0
       << " rows, more than " << kMaxTrajectoryRows;
    throw InputError(os.str());
  }
  std::vector<double> times;
  for (long k = 0;; ++k) {
    const double t = static_cast<double>(k) / rate_hz;
    // A grid time within rounding of T is T itself (no near-duplicate last row).
    if (t >= T * (1.0 - 1e-12)) break;
    times.push_back(t);
  }
  times.push_back(T);
  const std::vector<PhaseState> states = sampleAtTimes(problem, sol, times, options);
  if (states.size() != times.size()) throw InputError("cannot sample the trajectory: the profile cannot be read");

  const int n = problem.dof();
  const RobotModel& robot = problem.robot();
  const Kinematics* kin = robot.kinematics();
  const std::string su = problem.path().parameterUnit();
  JointTrajectory tr;
  tr.rate_hz = rate_hz;
  tr.motion_time = T;
  tr.s_meaning = problem.path().parameterMeaning();
  auto add = [&](std::string name, std::string unit) {
    tr.columns.push_back(TrajectoryColumn{std::move(name), std::move(unit), {}});
    tr.columns.back().values.reserve(times.size());
  };
  add("t", "s");
  add("s", su);
  add("sdot", per(su, "s"));
  add("sddot", per(su, "s^2"));
  const char* kinds[] = {"q", "qdot", "qddot", "tau"};
  for (const char* kind : kinds) {
    for (int i = 0; i < n; ++i) {
      const std::string ju = robot.jointUnit(i);
      const std::string name = std::string(kind) + std::to_string(i + 1);  // joints 1..n
      const std::string k = kind;
      add(name, k == "q" ? ju : k == "qdot" ? per(ju, "s") : k == "qddot" ? per(ju, "s^2") : forceUnit(ju));
    }
  }
  const bool planar = kin && kin->planar();
  if (kin) {
    add("tool_x", "m");
    add("tool_y", "m");
    if (!planar) add("tool_z", "m");
  }

  PathDerivatives d(n);
  PathPoint p(n);
  PathWorkspace ws(n);
  VectorXd tau(n);
  Eigen::Vector3d tool;
  Eigen::Matrix3d R;
  for (const PhaseState& st : states) {
    problem.path().evaluate(st.s, d);
    problem.evaluateValues(st.s, p, ws);
    const double b = st.sdot * st.sdot;
    PathProblem::torque(p, st.sddot, b, tau);
    size_t c = 0;
    tr.columns[c++].values.push_back(st.t);
    tr.columns[c++].values.push_back(st.s);
    tr.columns[c++].values.push_back(st.sdot);
    tr.columns[c++].values.push_back(st.sddot);
    for (int i = 0; i < n; ++i) tr.columns[c++].values.push_back(d.q[i]);
    for (int i = 0; i < n; ++i) tr.columns[c++].values.push_back(d.dq[i] * st.sdot);
    for (int i = 0; i < n; ++i) tr.columns[c++].values.push_back(d.dq[i] * st.sddot + d.ddq[i] * b);
    for (int i = 0; i < n; ++i) tr.columns[c++].values.push_back(tau[i]);
    if (kin) {
      kin->toolPose(d.q, tool, R);
      tr.columns[c++].values.push_back(tool.x());
      tr.columns[c++].values.push_back(tool.y());
      if (!planar) tr.columns[c++].values.push_back(tool.z());
    }
  }
  return tr;
}

void writeTrajectory(const std::string& file, const JointTrajectory& tr, const TrajectorySource& src) {
  auto endsWith = [&](const std::string& ext) {
    return file.size() >= ext.size() && file.compare(file.size() - ext.size(), ext.size(), ext) == 0;
  };
  const bool csv = endsWith(".csv"), json = endsWith(".json");
  if (!csv && !json) throw InputError("--trajectory = '" + file + "': the file name must end in .csv or .json");
  std::ofstream out(file);
  if (!out) throw InputError("--trajectory = '" + file + "': cannot open the file for writing");
  out.precision(std::numeric_limits<double>::max_digits10);
  if (csv) {
    out << "# tebench trajectory: problem " << src.problem << ", method " << src.method << ", eps2 " << src.eps2
        << "\n# uniform time samples at " << tr.rate_hz << " Hz from t = 0 to T = " << tr.motion_time
        << " s (the last row is at T)\n# " << tr.s_meaning << "; joints numbered from 1; tau: joint torque (N m) or "
        << "force (N); tool: the tool point in the base frame (docs/trajectories.md)\n";
    for (size_t c = 0; c < tr.columns.size(); ++c)
      out << (c ? "," : "") << tr.columns[c].name << " [" << tr.columns[c].unit << "]";
    out << "\n";
    for (size_t r = 0; r < tr.rows(); ++r) {
      for (size_t c = 0; c < tr.columns.size(); ++c) out << (c ? "," : "") << tr.columns[c].values[r];
      out << "\n";
    }
  } else {
    nlohmann::json j;
    j["format"] = "tebench-trajectory";
    j["problem"] = src.problem;
    j["method"] = src.method;
    j["eps2"] = src.eps2;
    j["rate_hz"] = tr.rate_hz;
    j["motion_time"] = tr.motion_time;
    j["s_meaning"] = tr.s_meaning;
    j["columns"] = nlohmann::json::array();
    j["units"] = nlohmann::json::object();
    j["data"] = nlohmann::json::object();
    for (const auto& c : tr.columns) {
      j["columns"].push_back(c.name);
      j["units"][c.name] = c.unit;
      j["data"][c.name] = c.values;
    }
    out << j.dump() << "\n";
  }
  if (!out) throw InputError("--trajectory = '" + file + "': writing the file failed");
}

namespace {

[[noreturn]] void readFail(const std::string& file, const std::string& where, const std::string& why) {
  throw InputError(file + ": " + where + ": " + why);
}

// prefix + 'text' + suffix, built by appending (GCC 12 warns falsely, -Wrestrict, about
// "literal" + std::string temporaries once inlined).
std::string quoted(const char* prefix, const std::string& text, const char* suffix) {
  std::string q = prefix;
  q += '\'';
  q += shortText(text);
  q += '\'';
  q += suffix;
  return q;
}

// A cell of a CSV row: a finite number, all of the text.
double cellNumber(const std::string& text, const std::string& file, const std::string& where) {
  char* end = nullptr;
  const double x = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(x))
    readFail(file, where, quoted("", text, " is not a finite number"));
  return x;
}

// The text between `key` and the next `stop` (or the end) in line; "" when key is absent.
std::string between(const std::string& line, const std::string& key, const std::string& stop) {
  const size_t a = line.find(key);
  if (a == std::string::npos) return "";
  const size_t b = stop.empty() ? std::string::npos : line.find(stop, a + key.size());
  return line.substr(a + key.size(), b == std::string::npos ? std::string::npos : b - a - key.size());
}

void checkTrajectory(const JointTrajectory& tr, const std::string& file) {
  if (tr.columns.empty() || tr.columns.front().name != "t") readFail(file, "columns", "the first column must be t");
  if (tr.rows() == 0) readFail(file, "data", "no rows");
  for (const auto& c : tr.columns)
    if (c.values.size() != tr.rows()) readFail(file, "data." + c.name, "not as long as column t");
}

LoadedTrajectory readCsvTrajectory(const std::string& file, const std::string& text) {
  LoadedTrajectory out;
  JointTrajectory& tr = out.trajectory;
  std::istringstream in(text);
  std::string line;
  size_t line_no = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::string where = "line ";
    where += std::to_string(line_no);
    if (line.empty()) continue;
    if (line[0] == '#') {
      if (line.find("# tebench trajectory: ") == 0) {
        out.source.problem = between(line, "problem ", ", method ");
        out.source.method = between(line, ", method ", ", eps2 ");
        const std::string e = between(line, ", eps2 ", "");
        if (!e.empty()) out.source.eps2 = cellNumber(e, file, where + " (eps2)");
      } else if (line.find("# uniform time samples at ") == 0) {
        tr.rate_hz = cellNumber(between(line, "at ", " Hz"), file, where + " (rate)");
      } else if (line_no == 3) {
        tr.s_meaning = line.substr(2, line.find("; joints numbered") - 2);
      }
      continue;
    }
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    if (!header) {
      for (const std::string& c : cells) {
        const size_t open = c.find(" [");
        if (open == std::string::npos || c.back() != ']')
          readFail(file, where, quoted("header cell ", c, ": expected 'name [unit]'"));
        tr.columns.push_back(TrajectoryColumn{c.substr(0, open), c.substr(open + 2, c.size() - open - 3), {}});
      }
      header = true;
      continue;
    }
    if (cells.size() != tr.columns.size())
      readFail(file, where,
               std::to_string(cells.size()) + " cells, the header has " + std::to_string(tr.columns.size()));
    for (size_t c = 0; c < cells.size(); ++c)
      tr.columns[c].values.push_back(cellNumber(cells[c], file, where + ", column " + tr.columns[c].name));
  }
  if (!header) readFail(file, "header", "no header line of 'name [unit]' cells");
  checkTrajectory(tr, file);
  tr.motion_time = tr.columns.front().values.back();
  return out;
}

LoadedTrajectory readJsonTrajectory(const std::string& file, const std::string& text) {
  const nlohmann::json j = parseJsonInput(text, file);
  if (!j.is_object() || j.value("format", "") != "tebench-trajectory")
    readFail(file, "format", "expected \"tebench-trajectory\"");
  LoadedTrajectory out;
  JointTrajectory& tr = out.trajectory;
  auto str = [&](const char* key) {
    if (!j.contains(key) || !j[key].is_string()) readFail(file, key, "expected a string");
    return j[key].get<std::string>();
  };
  auto num = [&](const char* key) {
    if (!j.contains(key) || !j[key].is_number()) readFail(file, key, "expected a number");
    return j[key].get<double>();
  };
  out.source = TrajectorySource{str("problem"), str("method"), num("eps2")};
  tr.rate_hz = num("rate_hz");
  tr.s_meaning = str("s_meaning");
  if (!j.contains("columns") || !j["columns"].is_array()) readFail(file, "columns", "expected an array of names");
  if (!j.contains("units") || !j["units"].is_object()) readFail(file, "units", "expected an object");
  if (!j.contains("data") || !j["data"].is_object()) readFail(file, "data", "expected an object");
  for (const auto& name : j["columns"]) {
    if (!name.is_string()) readFail(file, "columns", shortJson(name) + " is not a name");
    const std::string n = name.get<std::string>();
    if (!j["units"].contains(n) || !j["units"][n].is_string()) readFail(file, "units." + n, "expected a string");
    if (!j["data"].contains(n) || !j["data"][n].is_array()) readFail(file, "data." + n, "expected an array");
    TrajectoryColumn col{n, j["units"][n].get<std::string>(), {}};
    for (const auto& v : j["data"][n]) {
      if (!v.is_number()) readFail(file, "data." + n, shortJson(v) + " is not a number");
      col.values.push_back(v.get<double>());
    }
    tr.columns.push_back(std::move(col));
  }
  checkTrajectory(tr, file);
  tr.motion_time = tr.columns.front().values.back();
  return out;
}

}  // namespace

LoadedTrajectory readTrajectory(const std::string& file) {
  const std::string text = readInputFile(file, "the trajectory file", kMaxResultFileBytes);
  if (file.size() > 4 && file.ends_with(".csv")) return readCsvTrajectory(file, text);
  if (file.size() > 5 && file.ends_with(".json")) return readJsonTrajectory(file, text);
  throw InputError(file + ": a trajectory file name ends in .csv or .json");
}

}  // namespace tebench
