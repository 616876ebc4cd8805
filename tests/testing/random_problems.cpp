#include "tests/testing/random_problems.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <stdexcept>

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

}  // namespace

const char* toString(CaseKind k) {
  switch (k) {
    case CaseKind::kPlanar2RLine: return "planar2r-line";
    case CaseKind::kPlanar2RSpline: return "planar2r-spline";
    case CaseKind::kReversingSpline: return "planar2r-reversing-spline";
    case CaseKind::kPlanar3RSpline: return "planar3r-spline";
    case CaseKind::kSpatial3RSpline: return "spatial3r-spline";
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
    }
    json doc = {{"name", name}, {"robot", robot}, {"path", path}};
    try {
      // Generous limits first, to measure the arm along the path.
      doc["limits"] = {{"torque_max", std::vector<double>(robot["type"] == "planar2r" ? 2 : 3, 1e9)}};
      const PathProblem loose = parseProblem(doc.dump(), name);
      if (!pathAcceptable(loose, c.kind)) continue;
      json limits;
      drawTorqueLimits(d, loose, limits);
      doc["limits"] = limits;
      if (c.velocity_limits) {
        const PathProblem torque_only = parseProblem(doc.dump(), name);
        if (!drawVelocityLimits(d, torque_only, limits)) continue;
        doc["limits"] = limits;
      }
      // eps2 scaled so that eps2 * (torque range)^2 spans 1e-2 to 1: the energy term is from a
      // small correction to dominant. Rounded to three digits to keep the file readable.
      double range2 = 0.0;
      for (size_t i = 0; i < limits["torque_max"].size(); ++i) {
        const double h = 0.5 * (limits["torque_max"][i].get<double>() - limits["torque_min"][i].get<double>());
        range2 += h * h;
      }
      std::ostringstream e;
      e.precision(3);
      e << d.logUniform(1e-2, 1.0) / range2;
      c.eps2 = {0.0, std::stod(e.str())};
      doc["eps2"] = c.eps2;
      c.json = doc.dump(1);
      c.problem();  // the loader's checks: holdable, can start and stop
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

}  // namespace tebench::testing
