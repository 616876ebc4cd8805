#include "harness/record.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "harness/metrics_table.h"

namespace tebench {

nlohmann::json numberOrNull(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }

namespace {

// Profiles are for figures: 7 significant digits keep the files small and are far below what a
// plot can show.
nlohmann::json numberArray(const std::vector<double>& v) {
  nlohmann::json a = nlohmann::json::array();
  char buf[32];
  for (double x : v) {
    std::snprintf(buf, sizeof buf, "%.7g", x);
    a.push_back(numberOrNull(std::strtod(buf, nullptr)));
  }
  return a;
}

// At most points + 1 indices of 0..n-1 at a uniform stride, first and last included.
std::vector<size_t> keptIndices(size_t n, int points) {
  const size_t max_n = static_cast<size_t>(points) + 1;
  std::vector<size_t> idx;
  if (n <= max_n) {
    for (size_t k = 0; k < n; ++k) idx.push_back(k);
    return idx;
  }
  const double stride = static_cast<double>(n - 1) / static_cast<double>(max_n - 1);
  for (size_t k = 0; k < max_n; ++k) idx.push_back(static_cast<size_t>(std::lround(static_cast<double>(k) * stride)));
  return idx;
}

std::vector<double> pick(const std::vector<double>& v, const std::vector<size_t>& idx) {
  std::vector<double> out;
  for (size_t k : idx) out.push_back(v[k]);
  return out;
}

std::vector<double> decimate(const std::vector<double>& v, int points) {
  return pick(v, keptIndices(v.size(), points));
}

}  // namespace

nlohmann::json profileRecord(const PathProblem& problem, const Solution& sol, int points) {
  nlohmann::json p = nlohmann::json::object();
  EvalOptions eo;
  eo.intervals = points;
  // The evaluator's grid also keeps the method's own nodes: decimate to the requested size.
  const Trajectory tr = sampleTrajectory(problem, sol, eo);
  const std::vector<size_t> idx = keptIndices(tr.s.size(), points);
  p["s"] = numberArray(pick(tr.s, idx));
  p["sdot"] = numberArray(pick(tr.sdot, idx));
  p["t"] = numberArray(pick(tr.t, idx));
  nlohmann::json tau = nlohmann::json::array();
  for (int i = 0; i < problem.dof(); ++i) {
    std::vector<double> ti;
    for (size_t k : idx) ti.push_back(tr.tau[k][static_cast<size_t>(i)]);
    tau.push_back(numberArray(ti));
  }
  p["tau"] = tau;
  nlohmann::json series = nlohmann::json::object();
  for (const auto& [k, v] : sol.details.series) series[k] = numberArray(decimate(v, points));
  p["series"] = series;
  nlohmann::json mult = nlohmann::json::array();
  for (const MultiplierSeries& m : sol.details.multipliers) {
    const std::vector<size_t> mi = keptIndices(std::min(m.x.size(), m.value.size()), points);
    mult.push_back({{"name", m.name},
                    {"joint", m.joint},
                    {"side", m.side == MultiplierSeries::Side::kUpper   ? "upper"
                             : m.side == MultiplierSeries::Side::kLower ? "lower"
                                                                        : "both"},
                    {"axis", m.axis == MultiplierSeries::Axis::kTime ? "t" : "s"},
                    {"x", numberArray(pick(m.x, mi))},
                    {"value", numberArray(pick(m.value, mi))}});
  }
  p["multipliers"] = mult;
  nlohmann::json sw = nlohmann::json::array();
  for (const SwitchPoint& x : sol.details.switches)
    sw.push_back({{"s", numberOrNull(x.s)}, {"sdot", numberOrNull(x.sdot)}, {"t", numberOrNull(x.t)}, {"kind", x.kind}});
  p["switches"] = sw;
  return p;
}

nlohmann::json caseRecord(const std::string& problem, const std::string& method, double eps2, const Solution& sol,
                          const Metrics& m) {
  nlohmann::json j;
  j["problem"] = problem;
  j["method"] = method;
  j["eps2"] = eps2;
  std::string status = toString(sol.status);
  std::string message = sol.message;
  if (hasProfile(sol.status) && !m.valid) {
    // The method claimed success but its profile cannot be measured: that is an error.
    status = "error";
    message = "evaluator rejected the profile: " + m.error + (message.empty() ? "" : "; " + message);
  }
  j["status"] = status;
  j["message"] = message;
  for (const ResultColumn& c : resultColumns()) {
    if (c.value == nullptr) continue;
    const double v = c.value(m, sol);
    j[c.name] = c.integer ? nlohmann::json(static_cast<long long>(v)) : numberOrNull(v);
  }
  nlohmann::json d = nlohmann::json::object();
  for (const auto& [k, v] : sol.details.numbers) d[k] = numberOrNull(v);
  for (const auto& [k, v] : sol.details.text) d[k] = v;
  if (sol.details.nlp.variables >= 0) d["nlp_variables"] = sol.details.nlp.variables;
  if (sol.details.nlp.constraints >= 0) d["nlp_constraints"] = sol.details.nlp.constraints;
  j["details"] = d;
  return j;
}

}  // namespace tebench
