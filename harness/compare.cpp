#include "harness/compare.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <nlohmann/json.hpp>
#include <ostream>
#include <set>
#include <sstream>
#include <tuple>
#include <vector>

#include "harness/metrics_table.h"
#include "harness/results.h"
#include "harness/sweep.h"

namespace tebench {

using nlohmann::json;

namespace {

using CaseKey = std::tuple<std::string, std::string, double>;

CaseKey keyOf(const json& r) {
  return {r["problem"].get<std::string>(), r["method"].get<std::string>(), r["eps2"].get<double>()};
}

double num(const json& r, const std::string& k) {
  return r.contains(k) && r[k].is_number() ? r[k].get<double>() : std::nan("");
}

// Status rank: a case moving to a higher rank is a regression.
int rank(const std::string& s) {
  if (isSuccess(s)) return 0;
  if (s == "not_applicable") return 1;
  return 2;
}

}  // namespace

int runCompare(const std::string& run_a, const std::string& run_b, const CompareOptions& o, std::ostream& out) {
  const std::vector<json> a = readResults(run_a), b = readResults(run_b);
  std::map<CaseKey, json> bmap;
  std::set<std::string> b_methods;
  for (const auto& r : b) {
    bmap[keyOf(r)] = r;
    b_methods.insert(r["method"].get<std::string>());
  }
  int regressions = 0, changes = 0, compared = 0, skipped = 0;
  std::vector<double> log_ratios;
  std::map<std::string, std::vector<double>> method_log_ratios;
  auto report = [&](const std::string& what, const json& r, const std::string& detail, bool fail) {
    out << (fail ? "REGRESSION " : "changed    ") << caseName(r) << ": " << what << " " << detail << "\n";
    (fail ? regressions : changes)++;
  };
  for (const auto& ra : a) {
    auto it = bmap.find(keyOf(ra));
    if (it == bmap.end()) {
      if (o.allow_missing_methods && !b_methods.count(ra["method"].get<std::string>())) {
        ++skipped;
        continue;
      }
      report("missing", ra, "in " + run_b, true);
      continue;
    }
    const json& rb = it->second;
    ++compared;
    const std::string sa = ra["status"].get<std::string>(), sb = rb["status"].get<std::string>();
    if (sa != sb) {
      const bool worse = rank(sb) > rank(sa);
      report("status", ra, sa + " -> " + sb + (sb != "solved" ? " (" + rb.value("message", "") + ")" : ""),
             worse || o.strict);
    }
    if (isSuccess(sa) && isSuccess(sb)) {
      for (const ResultColumn& c : resultColumns()) {
        const CompareRule& rule = c.compare;
        if (rule.kind == CompareRule::Kind::kNone) continue;
        const double va = num(ra, c.name), vb = num(rb, c.name);
        if (std::isnan(va) || std::isnan(vb)) continue;
        const auto over = o.tolerance.find(c.name);
        const double tol = over == o.tolerance.end() ? rule.tolerance : over->second;
        const bool relative = rule.kind == CompareRule::Kind::kRelative;
        const double diff = relative ? (vb - va) / std::max(std::abs(va), 1e-300) : vb - va;
        if (std::abs(diff) <= tol) continue;
        const bool worse = c.better == Better::kLower ? diff > 0 : c.better == Better::kHigher ? diff < 0 : true;
        if (!worse && !rule.report_better) continue;
        std::ostringstream d;
        d << std::setprecision(10) << va << " -> " << vb << " (" << std::showpos << std::setprecision(3) << diff
          << std::noshowpos << (relative ? "" : " absolute") << ", tolerance " << tol << ")";
        report(c.name, ra, d.str(), o.strict || (rule.worse_fails && worse));
      }
    }
    const double ta = num(ra, "solve_time_s"), tb = num(rb, "solve_time_s");
    if (ta > 0 && tb > 0 && isSuccess(sa) && isSuccess(sb)) {
      log_ratios.push_back(std::log(tb / ta));
      method_log_ratios[ra["method"].get<std::string>()].push_back(std::log(tb / ta));
    }
  }
  size_t extra = 0;
  std::map<CaseKey, bool> amap;
  for (const auto& r : a) amap[keyOf(r)] = true;
  for (const auto& r : b)
    if (!amap.count(keyOf(r))) ++extra;
  out << "compared " << compared << " case(s): " << regressions << " regression(s), " << changes
      << " other change(s) beyond tolerance";
  if (skipped) out << ", " << skipped << " case(s) of methods absent from " << run_b << " skipped";
  if (extra) out << ", " << extra << " case(s) only in " << run_b;
  out << "\n";
  auto geo = [](const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return std::exp(s / static_cast<double>(v.size()));
  };
  if (!log_ratios.empty()) {
    out << "solve time ratio B/A (geometric mean; reported, never failing): " << std::setprecision(3) << geo(log_ratios)
        << " over " << log_ratios.size() << " case(s)\n";
    for (const auto& [m, v] : method_log_ratios)
      out << "  " << std::left << std::setw(16) << m << std::setprecision(3) << geo(v) << " (" << v.size() << ")\n";
  }
  return regressions > 0 ? 1 : 0;
}

}  // namespace tebench
