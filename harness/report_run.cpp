#include "harness/report_run.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "harness/metrics_table.h"
#include "harness/results.h"
#include "harness/sweep.h"

namespace tebench {

namespace fs = std::filesystem;
using nlohmann::json;

const json* Run::find(const std::string& p, const std::string& m, double e) const {
  auto it = index.find({p, m, e});
  return it == index.end() ? nullptr : it->second;
}

bool Run::solved(const std::string& p, const std::string& m, double e) const {
  const json* r = find(p, m, e);
  return r && isSuccess(r->value("status", "")) && (*r)["cost"].is_number();
}

bool Run::feasiblySolved(const std::string& p, const std::string& m, double e) const {
  const json* r = find(p, m, e);
  return r && isFeasibleSuccess(*r);
}

json Run::profile(const json& r) const {
  if (!r.contains("profile_file") || !r["profile_file"].is_string()) return json();
  return readJson(dir / r["profile_file"].get<std::string>());
}

json Run::mvc(const std::string& p) const { return readJson(dir / "profiles" / ("mvc__" + fileSafe(p) + ".json")); }

Run loadRun(const std::string& dir) {
  Run run;
  run.dir = dir;
  run.recs = readResults(dir);
  run.prov = readJson(run.dir / "provenance.json");
  const json& tol = field(run.prov, "feasibility_tolerance");
  run.feasibility_tolerance = tol.is_number() ? tol.get<double>() : kDefaultFeasibilityTolerance;
  markFeasible(run.recs, run.feasibility_tolerance);
  computeGaps(run.recs);  // as `tebench run` does (the same records give the same gaps)
  for (const auto& r : run.recs) {
    const std::string p = r["problem"], m = r["method"];
    if (std::find(run.problems.begin(), run.problems.end(), p) == run.problems.end()) run.problems.push_back(p);
    if (std::find(run.methods.begin(), run.methods.end(), m) == run.methods.end()) run.methods.push_back(m);
    run.method_name[m] = r.value("method_name", m);
    auto& e = run.eps2[p];
    const double x = r["eps2"].get<double>();
    if (std::find(e.begin(), e.end(), x) == e.end()) e.push_back(x);
  }
  for (auto& [p, e] : run.eps2) std::sort(e.begin(), e.end());
  for (const auto& r : run.recs) run.index[{r["problem"], r["method"], r["eps2"].get<double>()}] = &r;
  return run;
}

std::vector<std::string> rankMethods(const Run& run, const std::string& p) {
  std::vector<std::pair<std::pair<int, double>, std::string>> score;
  for (const auto& m : run.methods) {
    int good = 0;
    double gaps = 0.0;
    for (double e : run.eps2.at(p)) {
      if (!run.feasiblySolved(p, m, e)) continue;
      const double g = num(*run.find(p, m, e), "gap");
      if (std::isfinite(g) && g <= kProfileGapTol) {
        ++good;
        gaps += g;
      }
    }
    if (good > 0) score.push_back({{-good, gaps}, m});
  }
  std::sort(score.begin(), score.end());
  std::vector<std::string> out;
  for (const auto& s : score) out.push_back(s.second);
  return out;
}

double num(const json& r, const std::string& k) {
  column(k);  // a key no record has is a programming error
  return r.contains(k) && r[k].is_number() ? r[k].get<double>() : NAN;
}

const json& field(const json& j, const std::string& key) {
  static const json null_json;
  if (!j.is_object()) return null_json;
  const auto it = j.find(key);
  return it == j.end() ? null_json : *it;
}

std::string fmt(double x, int prec) {
  if (!std::isfinite(x)) return "–";
  std::ostringstream os;
  os << std::setprecision(prec) << x;
  return os.str();
}

std::string eps2Label(double e) { return e == 0.0 ? "0" : exactNumber(e); }

json readJson(const fs::path& f) {
  std::ifstream in(f);
  if (!in) return json();
  try {
    return json::parse(in);
  } catch (const json::parse_error&) {
    return json();
  }
}

std::vector<double> numbers(const json& a) {
  std::vector<double> v;
  if (!a.is_array()) return v;
  for (const auto& x : a) v.push_back(x.is_number() ? x.get<double>() : NAN);
  return v;
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double nearestPositiveEps2(const std::vector<double>& eps, double target) {
  double e1 = NAN;
  for (double e : eps)
    if (e > 0 && (std::isnan(e1) || std::abs(std::log(e / target)) < std::abs(std::log(e1 / target)))) e1 = e;
  return e1;
}

}  // namespace tebench
