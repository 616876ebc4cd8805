#include "tests/testing/random_problems.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <stdexcept>

#include "problems/kinematics.h"
#include "problems/problem_file.h"

namespace tebench::testing {
namespace {

using nlohmann::json;

constexpr double kPi = 3.14159265358979323846;

class Draw {
 public:
  explicit Draw(std::uint64_t seed) : rng_(seed) {}
  // Uniform in [0, 1): the top 53 bits of one 64-bit output.
  double unit() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }
  double logUniform(double lo, double hi) { return lo * std::pow(hi / lo, unit()); }
  bool coin(double p = 0.5) { return unit() < p; }
  int index(int n) { return std::min(n - 1, static_cast<int>(unit() * n)); }

 private:
  std::mt19937_64 rng_;
};

// Principal moments of a solid box of mass m and sides x, y, z about its centre (always
// satisfy the triangle inequality, as a real body's do).
json boxInertia(double m, double x, double y, double z) {
  return json::array({m * (y * y + z * z) / 12.0, m * (x * x + z * z) / 12.0, m * (x * x + y * y) / 12.0});
}

json planar2rRobot(Draw& d, bool gravity, double& l1, double& l2) {
  l1 = d.uniform(0.4, 1.5);
  l2 = d.uniform(0.3, 1.2);
  const double m1 = d.uniform(0.5, 5.0), m2 = d.uniform(0.3, 4.0);
  const double lc1 = l1 * d.uniform(0.3, 0.7), lc2 = l2 * d.uniform(0.3, 0.7);
  const double I1 = m1 * l1 * l1 / 12.0 * d.uniform(0.5, 1.5), I2 = m2 * l2 * l2 / 12.0 * d.uniform(0.5, 1.5);
  return {{"type", "planar2r"},
          {"link_lengths", {l1, l2}},
          {"com_distances", {lc1, lc2}},
          {"masses", {m1, m2}},
          {"inertias", {I1, I2}},
          {"gravity", gravity ? 9.81 : 0.0}};
}

// Three revolute joints; planar: z axes parallel (alpha = 0, d = 0), gravity along -y of the
// base (in the plane); spatial: random twists and offsets, gravity along -z.
json serial3Robot(Draw& d, bool planar, bool gravity) {
  json links = json::array();
  for (int i = 0; i < 3; ++i) {
    const double a = planar ? d.uniform(0.3, 1.0) : (d.coin(0.25) ? 0.0 : d.uniform(0.1, 0.8));
    static const double kTwists[] = {0.0, kPi / 2, -kPi / 2};
    const double alpha = planar ? 0.0 : (d.coin(0.75) ? kTwists[d.index(3)] : d.uniform(-kPi, kPi));
    const double dd = planar ? 0.0 : (d.coin(0.5) ? 0.0 : d.uniform(0.05, 0.6));
    const double mass = d.uniform(0.5, 5.0);
    const double side = d.uniform(0.05, 0.2);
    // Standard DH: the link frame sits at the link's far end, so the link body extends along -x.
    const double len = std::max(a, 0.1);
    json com = planar ? json::array({-a * d.uniform(0.3, 0.7), 0.0, 0.0})
                      : json::array({-a * d.uniform(0.3, 0.7), d.uniform(-0.1, 0.1), d.uniform(-0.1, 0.1)});
    links.push_back({{"a", a},
                     {"alpha", alpha},
                     {"d", dd},
                     {"theta", planar ? 0.0 : d.uniform(-kPi, kPi)},
                     {"mass", mass},
                     {"com", com},
                     {"inertia", boxInertia(mass, len, side, side)}});
  }
  json g = planar ? json::array({0.0, gravity ? -9.81 : 0.0, 0.0}) : json::array({0.0, 0.0, gravity ? -9.81 : 0.0});
  return {{"type", "serial_dh"}, {"convention", "standard"}, {"links", links}, {"gravity", g}};
}

json randomWalkWaypoints(Draw& d, int n, int count) {
  json w = json::array();
  std::vector<double> q(static_cast<size_t>(n));
  for (auto& x : q) x = d.uniform(-kPi, kPi);
  w.push_back(q);
  for (int k = 1; k < count; ++k) {
    for (auto& x : q) x += d.uniform(-1.5, 1.5);
    w.push_back(q);
  }
  return w;
}

// Three waypoints where joint r goes out by D and comes back by a fraction of it: q_r has an
// interior extremum, so q_r' = 0 inside the path (and m_r changes sign there on most arms).
json reversingWaypoints(Draw& d, int n) {
  const int r = d.index(n);
  std::vector<double> q0(static_cast<size_t>(n)), q1, q2;
  for (auto& x : q0) x = d.uniform(-kPi, kPi);
  q1 = q0;
  q2 = q0;
  const double D = (d.coin() ? 1.0 : -1.0) * d.uniform(0.4, 1.5);
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<size_t>(i);
    if (i == r) {
      q1[k] = q0[k] + D;
      q2[k] = q1[k] - D * d.uniform(0.3, 1.2);
    } else {
      q1[k] = q0[k] + d.uniform(-0.8, 0.8);
      q2[k] = q1[k] + d.uniform(-0.8, 0.8);
    }
  }
  return json::array({q0, q1, q2});
}

json randomTipLine(Draw& d, double l1, double l2) {
  const double L = l1 + l2, inner = std::abs(l1 - l2);
  auto point = [&] {
    const double r = d.uniform(inner + 0.1 * L, 0.9 * L), th = d.uniform(-kPi, kPi);
    return json::array({r * std::cos(th), r * std::sin(th)});
  };
  return {{"type", "planar2r_line"}, {"start", point()}, {"end", point()}, {"elbow", d.coin() ? "up" : "down"}};
}

// The path must be long enough to matter and, for tip lines, stay away from sin q2 = 0.
bool pathAcceptable(const PathProblem& p, CaseKind kind) {
  if (p.length() < 0.1) return false;
  if (kind != CaseKind::kPlanar2RLine) return true;
  constexpr double kMinSinQ2 = 0.15;  // well conditioned: the inverse kinematics stays smooth
  for (int k = 0; k <= 200; ++k)
    if (std::abs(std::sin(p.evaluate(p.length() * k / 200).q[1])) < kMinSinQ2) return false;
  return true;
}

// Asymmetric torque limits around the range of the gravity torque along the path, with a margin
// set by the joint's inertia along the path (so that s'' of order 1-10 is available).
void drawTorqueLimits(Draw& d, const PathProblem& p, json& limits) {
  const int n = p.dof();
  constexpr int kSamples = 200;
  std::vector<double> glo(n, INFINITY), ghi(n, -INFINITY), mmax(n, 0.0);
  for (int k = 0; k <= kSamples; ++k) {
    const PathPoint pt = p.evaluate(p.length() * k / kSamples);
    for (int i = 0; i < n; ++i) {
      glo[i] = std::min(glo[i], pt.g[i]);
      ghi[i] = std::max(ghi[i], pt.g[i]);
      mmax[i] = std::max(mmax[i], std::abs(pt.m[i]));
    }
  }
  const double mall = *std::max_element(mmax.begin(), mmax.end());
  std::vector<double> tmin(n), tmax(n);
  for (int i = 0; i < n; ++i) {
    const double scale = d.uniform(1.0, 10.0) * (mmax[i] + 0.2 * mall);
    tmax[i] = ghi[i] + d.uniform(0.3, 1.5) * scale;
    tmin[i] = glo[i] - d.uniform(0.3, 1.5) * scale;
  }
  limits = {{"torque_min", tmin}, {"torque_max", tmax}};
}

// Joint speed limits at 25-100 % of the joint speed the torque-limited MVC would reach at its
// median height, so that they bind on part of the path.
bool drawVelocityLimits(Draw& d, const PathProblem& p, json& limits) {
  const int n = p.dof();
  constexpr int kSamples = 100;
  std::vector<double> mvc;
  std::vector<double> dqmax(n, 0.0);
  for (int k = 0; k <= kSamples; ++k) {
    const PathPoint pt = p.evaluate(p.length() * k / kSamples);
    mvc.push_back(std::sqrt(p.mvcSquared(pt)));
    for (int i = 0; i < n; ++i) dqmax[i] = std::max(dqmax[i], std::abs(pt.dq[i]));
  }
  std::nth_element(mvc.begin(), mvc.begin() + kSamples / 2, mvc.end());
  const double median = mvc[kSamples / 2];
  if (!std::isfinite(median) || !(median > 0.0)) return false;
  std::vector<double> v(n);
  for (int i = 0; i < n; ++i) {
    if (!(dqmax[i] > 0.0)) return false;
    v[i] = d.uniform(0.25, 1.0) * dqmax[i] * median;
  }
  limits["velocity_max"] = v;
  return true;
}

// eps2 scaled so that eps2 * (torque range)^2 spans 1e-2 to 1: the energy term is from a small
// correction to dominant. Rounded to three digits to keep the file readable.
double drawEps2(Draw& d, const json& limits) {
  double range2 = 0.0;
  for (size_t i = 0; i < limits["torque_max"].size(); ++i) {
    const double h = 0.5 * (limits["torque_max"][i].get<double>() - limits["torque_min"][i].get<double>());
    range2 += h * h;
  }
  std::ostringstream e;
  e.precision(3);
  e << d.logUniform(1e-2, 1.0) / range2;
  return std::stod(e.str());
}

// The rest of a case once its torque limits are drawn: the velocity limits (when the case has
// them, drawn on the torque-limited problem) and eps2, then the case's text, checked by the loader
// (holdable, can start and stop; InputError otherwise). false: no velocity limits fit, draw again.
bool finishCase(Draw& d, const std::string& name, json& doc, json& limits, RandomCase& c) {
  doc["limits"] = limits;
  if (c.velocity_limits) {
    const PathProblem torque_only = parseProblem(doc.dump(), name);
    if (!drawVelocityLimits(d, torque_only, limits)) return false;
    doc["limits"] = limits;
  }
  c.eps2 = {0.0, drawEps2(d, limits)};
  doc["eps2"] = c.eps2;
  c.json = doc.dump(1);
  c.problem();
  return true;
}

}  // namespace

const char* toString(CaseKind k) {
  switch (k) {
    case CaseKind::kPlanar2RLine: return "planar2r-line";
    case CaseKind::kPlanar2RSpline: return "planar2r-spline";
    case CaseKind::kReversingSpline: return "planar2r-reversing-spline";
    case CaseKind::kPlanar3RSpline: return "planar3r-spline";
    case CaseKind::kSpatial3RSpline: return "spatial3r-spline";
    case CaseKind::kPuma560ToolLine: return "puma560-tool-line";
    case CaseKind::kPuma560ToolArc: return "puma560-tool-arc";
    case CaseKind::kPuma560Spline: return "puma560-spline";
    case CaseKind::kPandaSpline: return "panda-spline";
  }
  return "?";
}

PathProblem RandomCase::problem() const { return parseProblem(json, "random case seed " + std::to_string(seed)); }

RandomCase randomCase(std::uint64_t seed) {
  Draw d(seed);
  RandomCase c;
  c.seed = seed;
  c.kind = static_cast<CaseKind>(seed % 5);
  c.gravity = d.coin();
  c.velocity_limits = d.coin();
  const std::string name = "random-" + std::to_string(seed);
  for (int attempt = 0; attempt < 1000; ++attempt) {
    json robot, path;
    switch (c.kind) {
      case CaseKind::kPlanar2RLine: {
        double l1 = 0, l2 = 0;
        robot = planar2rRobot(d, c.gravity, l1, l2);
        path = randomTipLine(d, l1, l2);
        break;
      }
      case CaseKind::kPlanar2RSpline: {
        double l1 = 0, l2 = 0;
        robot = planar2rRobot(d, c.gravity, l1, l2);
        path = {{"type", "joint_spline"}, {"waypoints", randomWalkWaypoints(d, 2, 2 + d.index(3))}};
        break;
      }
      case CaseKind::kReversingSpline: {
        double l1 = 0, l2 = 0;
        robot = planar2rRobot(d, c.gravity, l1, l2);
        path = {{"type", "joint_spline"}, {"waypoints", reversingWaypoints(d, 2)}};
        break;
      }
      case CaseKind::kPlanar3RSpline:
      case CaseKind::kSpatial3RSpline: {
        const bool planar = c.kind == CaseKind::kPlanar3RSpline;
        robot = serial3Robot(d, planar, c.gravity);
        path = {{"type", "joint_spline"},
                {"waypoints", d.coin(0.3) ? reversingWaypoints(d, 3) : randomWalkWaypoints(d, 3, 2 + d.index(3))}};
        break;
      }
      default:  // the spatial kinds: spatialCase
        throw std::logic_error("randomCase: not a planar kind");
    }
    json doc = {{"name", name}, {"robot", robot}, {"path", path}};
    try {
      // Generous limits first, to measure the arm along the path.
      doc["limits"] = {{"torque_max", std::vector<double>(robot["type"] == "planar2r" ? 2 : 3, 1e9)}};
      const PathProblem loose = parseProblem(doc.dump(), name);
      if (!pathAcceptable(loose, c.kind)) continue;
      json limits;
      drawTorqueLimits(d, loose, limits);
      if (!finishCase(d, name, doc, limits, c)) continue;
    } catch (const InputError&) {
      continue;  // path outside the workspace, or limits the loader refuses: draw again
    }
    std::ostringstream os;
    os << "seed " << seed << ": " << toString(c.kind) << (c.gravity ? ", gravity" : ", no gravity")
       << (c.velocity_limits ? ", velocity limits" : ", no velocity limits");
    c.description = os.str();
    return c;
  }
  throw std::runtime_error("randomCase: no valid problem after 1000 draws for seed " + std::to_string(seed));
}

namespace {

// ---- The spatial family (spatialCase) ----

json readCatalogueJson(const std::string& stem) {
  const std::string file = catalogueDir() + "/" + stem + ".json";
  std::ifstream in(file);
  if (!in) throw std::runtime_error("spatialCase: cannot read " + file);
  return json::parse(in);
}

std::string robotFile(const std::string& name) {
  return (std::filesystem::path(catalogueDir()) / ".." / "robots" / name).lexically_normal().string();
}

// One arm of the family: its robot field and joint limits.
struct SpatialArm {
  std::string model;  // "dh", "urdf" (PUMA 560) or "panda"
  bool motors = false;
  json robot;
  std::vector<double> qmin, qmax, tau;  // joint limits [rad], published torque limits [N m]
  int dof() const { return static_cast<int>(qmin.size()); }
};

SpatialArm spatialArm(Draw& d, bool panda, bool gravity) {
  SpatialArm a;
  a.motors = d.coin();
  const json g = json::array({0.0, 0.0, gravity ? -9.81 : 0.0});
  if (panda) {
    const json cat = readCatalogueJson("panda-urdf-joint-spline");
    a.model = "panda";
    a.robot = cat["robot"];
    a.robot["file"] = robotFile("panda.urdf");
    // problems/robots/panda.urdf's joint limits.
    a.qmin = {-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973};
    a.qmax = {2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973};
    a.tau = cat["limits"]["torque_max"].get<std::vector<double>>();
    if (a.motors) {
      // The URDF has no motor data: G^2 J_m of the order of the PUMA's (0.2-0.8 kg m^2 on the
      // big joints), drawn per joint.
      std::vector<double> r(7);
      for (int i = 0; i < 7; ++i) r[static_cast<size_t>(i)] = d.uniform(0.05, i < 4 ? 0.8 : 0.2);
      a.robot["reflected_motor_inertia"] = r;
    }
  } else {
    // The DH table of puma560-tool-line-motors.json, with its motors, or the same arm from
    // problems/robots/puma560.urdf with the reflected motor inertia of puma560-urdf-joint-spline.
    const json dh = readCatalogueJson("puma560-tool-line-motors");
    a.qmin = dh["path"]["joint_min"].get<std::vector<double>>();
    a.qmax = dh["path"]["joint_max"].get<std::vector<double>>();
    a.tau = dh["limits"]["torque_max"].get<std::vector<double>>();
    if (d.coin()) {
      a.model = "dh";
      a.robot = dh["robot"];
      if (!a.motors)
        for (auto& link : a.robot["links"]) {
          link.erase("gear_ratio");
          link.erase("rotor_inertia");
        }
    } else {
      a.model = "urdf";
      a.robot = readCatalogueJson("puma560-urdf-joint-spline")["robot"];
      a.robot["file"] = robotFile("puma560.urdf");
      if (!a.motors) a.robot.erase("reflected_motor_inertia");
    }
  }
  a.robot["gravity"] = g;
  return a;
}

// A random configuration inside the joint limits, `margin` of each range away from them.
std::vector<double> configInside(Draw& d, const SpatialArm& a, double margin) {
  std::vector<double> q(static_cast<size_t>(a.dof()));
  for (size_t i = 0; i < q.size(); ++i) {
    const double w = a.qmax[i] - a.qmin[i];
    q[i] = d.uniform(a.qmin[i] + margin * w, a.qmax[i] - margin * w);
  }
  return q;
}

double clampInside(const SpatialArm& a, size_t i, double x, double margin) {
  const double w = a.qmax[i] - a.qmin[i];
  return std::clamp(x, a.qmin[i] + margin * w, a.qmax[i] - margin * w);
}

// Joint-spline waypoints: a random walk of 2-4 points, a reversing triple (one joint out and
// back: q_r' = 0 inside), or 8-14 samples of a smooth curve (a planner's CSV).
json spatialWaypoints(Draw& d, const SpatialArm& a, std::string& variant) {
  constexpr double kMargin = 0.1;
  const auto n = static_cast<size_t>(a.dof());
  json w = json::array();
  const double pick = d.unit();
  if (pick < 0.3) {
    variant = "reversing";
    const size_t r = static_cast<size_t>(d.index(a.dof()));
    std::vector<double> q0 = configInside(d, a, 0.25), q1 = q0, q2 = q0;
    const double D = (d.coin() ? 1.0 : -1.0) * d.uniform(0.4, 1.2);
    for (size_t i = 0; i < n; ++i) {
      if (i == r) {
        q1[i] = clampInside(a, i, q0[i] + D, kMargin);
        q2[i] = clampInside(a, i, q1[i] - (q1[i] - q0[i]) * d.uniform(0.3, 1.2), kMargin);
      } else {
        q1[i] = clampInside(a, i, q0[i] + d.uniform(-0.6, 0.6), kMargin);
        q2[i] = clampInside(a, i, q1[i] + d.uniform(-0.6, 0.6), kMargin);
      }
    }
    w = json::array({q0, q1, q2});
  } else if (pick < 0.5) {
    variant = "sampled";
    const int count = 8 + d.index(7);
    std::vector<double> c(n), amp(n), om(n), ph(n);
    for (size_t i = 0; i < n; ++i) {
      const double width = a.qmax[i] - a.qmin[i];
      c[i] = 0.5 * (a.qmin[i] + a.qmax[i]) + d.uniform(-0.2, 0.2) * width;
      amp[i] = d.uniform(0.05, 0.3) * width;
      om[i] = d.uniform(1.0, 5.0);
      ph[i] = d.uniform(-kPi, kPi);
    }
    for (int k = 0; k < count; ++k) {
      const double t = static_cast<double>(k) / (count - 1);
      std::vector<double> q(n);
      for (size_t i = 0; i < n; ++i) q[i] = clampInside(a, i, c[i] + amp[i] * std::sin(om[i] * t + ph[i]), kMargin);
      w.push_back(q);
    }
  } else {
    variant = "walk";
    std::vector<double> q = configInside(d, a, kMargin);
    w.push_back(q);
    const int count = 2 + d.index(3);
    for (int k = 1; k < count; ++k) {
      for (size_t i = 0; i < n; ++i) q[i] = clampInside(a, i, q[i] + d.uniform(-1.0, 1.0), kMargin);
      w.push_back(q);
    }
  }
  return w;
}

json randomUnitVector(Draw& d) {
  for (;;) {
    const double x = d.uniform(-1, 1), y = d.uniform(-1, 1), z = d.uniform(-1, 1);
    const double r = std::sqrt(x * x + y * y + z * z);
    if (r > 0.1 && r <= 1.0) return json::array({x / r, y / r, z / r});
  }
}

// A tool line or arc starting at the tool point of a random configuration q0 (the IK seed), with
// the orientation held at q0's; the loader's continuation decides whether it is followable.
json spatialToolPath(Draw& d, const SpatialArm& a, bool arc, std::string& variant) {
  const std::vector<double> q0 = configInside(d, a, 0.15);
  // The robot alone, to read the tool point at q0: any valid path and limits will do.
  std::vector<double> q1 = q0;
  q1[0] += 0.1;
  json probe = {{"name", "probe"},
                {"robot", a.robot},
                {"path", {{"type", "joint_line"}, {"start", q0}, {"end", q1}}},
                {"limits", {{"torque_max", std::vector<double>(static_cast<size_t>(a.dof()), 1e9)}}}};
  const PathProblem p = parseProblem(probe.dump(), "spatialCase probe");
  Eigen::Vector3d x0;
  Eigen::Matrix3d R;
  Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(q0.data(), a.dof());
  p.robot().kinematics()->toolPose(q, x0, R);
  const std::vector<double> start = {x0.x(), x0.y(), x0.z()};
  json path = {{"seed", q0}, {"start", start}, {"joint_min", a.qmin}, {"joint_max", a.qmax}};
  if (arc) {
    path["type"] = "tool_arc";
    const json nj = randomUnitVector(d);
    const Eigen::Vector3d nrm(nj[0].get<double>(), nj[1].get<double>(), nj[2].get<double>());
    const json uj = randomUnitVector(d);
    Eigen::Vector3d u(uj[0].get<double>(), uj[1].get<double>(), uj[2].get<double>());
    u -= u.dot(nrm) * nrm;
    if (u.norm() < 0.1) u = nrm.unitOrthogonal();
    u.normalize();
    const double r = d.uniform(0.05, 0.2);
    const Eigen::Vector3d centre = x0 - r * u;
    path["centre"] = {centre.x(), centre.y(), centre.z()};
    path["normal"] = nj;
    path["angle"] = (d.coin() ? 1.0 : -1.0) * d.uniform(0.5, 3.0);
    variant = "arc";
  } else {
    path["type"] = "tool_line";
    const json uj = randomUnitVector(d);
    const double L = d.uniform(0.05, 0.4);
    path["end"] = {start[0] + L * uj[0].get<double>(), start[1] + L * uj[1].get<double>(),
                   start[2] + L * uj[2].get<double>()};
    variant = "line";
  }
  // A quarter of the paths may pass closer to the singular set than the loader's default allows.
  if (d.coin(0.25)) {
    path["min_singular_value"] = 1e-4;
    variant += ", min_singular_value 1e-4";
  }
  return path;
}

// Joint paths stay inside the joint limits (a spline may overshoot its waypoints).
bool insideJointLimits(const PathProblem& p, const SpatialArm& a) {
  for (int k = 0; k <= 200; ++k) {
    const Eigen::VectorXd q = p.evaluate(p.length() * k / 200).q;
    for (int i = 0; i < a.dof(); ++i)
      if (q[i] < a.qmin[static_cast<size_t>(i)] || q[i] > a.qmax[static_cast<size_t>(i)]) return false;
  }
  return true;
}

// The published torque limits scaled per joint and per sign by 0.5-2 (asymmetric).
void scaledPublishedLimits(Draw& d, const SpatialArm& a, json& limits) {
  std::vector<double> tmin(a.tau.size()), tmax(a.tau.size());
  for (size_t i = 0; i < a.tau.size(); ++i) {
    tmax[i] = a.tau[i] * d.uniform(0.5, 2.0);
    tmin[i] = -a.tau[i] * d.uniform(0.5, 2.0);
  }
  limits = {{"torque_min", tmin}, {"torque_max", tmax}};
}

}  // namespace

RandomCase spatialCase(std::uint64_t seed) {
  // A stream of its own (the golden-ratio constant keeps it apart from randomCase's seeds).
  Draw d(seed ^ 0x9E3779B97F4A7C15ULL);
  RandomCase c;
  c.seed = seed;
  static const CaseKind kKinds[] = {CaseKind::kPuma560ToolLine, CaseKind::kPuma560ToolArc, CaseKind::kPuma560Spline,
                                    CaseKind::kPandaSpline};
  c.kind = kKinds[seed % 4];
  c.gravity = d.coin(0.85);
  c.velocity_limits = d.coin(0.4);
  const std::string name = "spatial-" + std::to_string(seed);
  for (int attempt = 0; attempt < 200; ++attempt) {
    const SpatialArm arm = spatialArm(d, c.kind == CaseKind::kPandaSpline, c.gravity);
    std::string variant;
    bool published = false;
    json doc = {{"name", name}, {"robot", arm.robot}};
    try {
      if (c.kind == CaseKind::kPuma560ToolLine || c.kind == CaseKind::kPuma560ToolArc)
        doc["path"] = spatialToolPath(d, arm, c.kind == CaseKind::kPuma560ToolArc, variant);
      else
        doc["path"] = {{"type", "joint_spline"}, {"waypoints", spatialWaypoints(d, arm, variant)}};
      doc["limits"] = {{"torque_max", std::vector<double>(static_cast<size_t>(arm.dof()), 1e9)}};
      const PathProblem loose = parseProblem(doc.dump(), name);
      if (loose.length() < 0.05 || !insideJointLimits(loose, arm)) continue;
      json limits;
      published = d.coin();
      if (published)
        scaledPublishedLimits(d, arm, limits);
      else
        drawTorqueLimits(d, loose, limits);
      if (!finishCase(d, name, doc, limits, c)) continue;
    } catch (const InputError&) {
      continue;  // not followable inside the limits, or limits the loader refuses: draw again
    }
    std::ostringstream os;
    os << "spatial seed " << seed << ": " << toString(c.kind) << " (" << arm.model
       << (arm.motors ? ", motors" : ", no motors") << ", " << variant << ", "
       << (published ? "published torque limits scaled" : "torque limits around gravity") << ")"
       << (c.gravity ? ", gravity" : ", no gravity")
       << (c.velocity_limits ? ", velocity limits" : ", no velocity limits");
    c.description = os.str();
    return c;
  }
  throw std::runtime_error("spatialCase: no valid problem after 200 draws for seed " + std::to_string(seed));
}

}  // namespace tebench::testing
