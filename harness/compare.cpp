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

struct MethodSummary {
  int compared = 0, regressions = 0, changes = 0;
  std::set<std::string> settings_a, settings_b;  // the effective settings of its cases, per run
  std::vector<double> ratios;                    // solve time B/A
};

// A case's effective method settings and evaluator grid, as one string.
std::string settingsOf(const json& r) {
  std::string s = r.contains("settings") && r["settings"].is_string() ? r["settings"].get<std::string>() : "";
  if (r.contains("eval_intervals") && r["eval_intervals"].is_number()) {
    if (!s.empty()) s += ';';
    s += "eval_intervals=";
    s += std::to_string(r["eval_intervals"].get<long>());
  }
  return s;
}

std::string joinSet(const std::set<std::string>& v) {
  std::string out;
  for (const auto& x : v) {
    if (!out.empty()) out += " | ";
    out += '{';
    out += x;
    out += '}';
  }
  return out;
}

// Linear-interpolation quantile (q in [0, 1]) of a non-empty sample.
double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double x = q * static_cast<double>(v.size() - 1);
  const size_t i = static_cast<size_t>(x);
  if (i + 1 >= v.size()) return v.back();
  return v[i] + (x - static_cast<double>(i)) * (v[i + 1] - v[i]);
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
  std::vector<double> ratios;
  std::map<std::string, MethodSummary> per_method;
  std::vector<std::string> regression_lines, detail_lines;  // detail: every line, in case order
  auto report = [&](const std::string& what, const json& r, const std::string& detail, bool fail) {
    const std::string line =
        std::string(fail ? "REGRESSION " : "changed    ") + caseName(r) + ": " + what + " " + detail;
    detail_lines.push_back(line);
    if (fail) regression_lines.push_back(line);
    MethodSummary& ms = per_method[r["method"].get<std::string>()];
    (fail ? ms.regressions : ms.changes)++;
    (fail ? regressions : changes)++;
  };
  for (const auto& ra : a) {
    MethodSummary& msa = per_method[ra["method"].get<std::string>()];
    msa.settings_a.insert(settingsOf(ra));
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
    ++msa.compared;
    msa.settings_b.insert(settingsOf(rb));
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
        if (rule.kind == CompareRule::Kind::kFlag) {
          if (!ra.contains(c.name) || !rb.contains(c.name) || !ra[c.name].is_boolean() || !rb[c.name].is_boolean() ||
              ra[c.name] == rb[c.name])
            continue;
          const bool fa = ra[c.name].get<bool>(), fb = rb[c.name].get<bool>();
          const bool worse = c.better == Better::kHigher ? !fb : c.better == Better::kLower ? fb : true;
          if (!worse && !rule.report_better) continue;
          std::ostringstream d;
          d << std::boolalpha << fa << " -> " << fb << " (max_torque_violation " << std::setprecision(3)
            << num(ra, "max_torque_violation") << " -> " << num(rb, "max_torque_violation")
            << ", max_velocity_violation " << num(ra, "max_velocity_violation") << " -> "
            << num(rb, "max_velocity_violation") << ")";
          report(c.name, ra, d.str(), o.strict || (rule.worse_fails && worse));
          continue;
        }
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
      ratios.push_back(tb / ta);
      msa.ratios.push_back(tb / ta);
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
  out << "\n\n";
  // One row per method of A: counts, whether its settings differ, solve-time ratios.
  out << std::left << std::setw(18) << "method" << std::right << std::setw(7) << "cases" << std::setw(13)
      << "regressions" << std::setw(9) << "changes" << std::setw(10) << "settings"
      << "   solve time B/A: median [25%, 75%]\n";
  auto ratioText = [](std::vector<double> v) {
    if (v.empty()) return std::string("-");
    std::ostringstream os;
    os << std::setprecision(3) << quantile(v, 0.5) << " [" << quantile(v, 0.25) << ", " << quantile(v, 0.75) << "] ("
       << v.size() << ")";
    return os.str();
  };
  std::vector<std::string> settings_lines;
  for (const auto& [m, ms] : per_method) {
    const bool differ = ms.compared > 0 && ms.settings_a != ms.settings_b;
    out << std::left << std::setw(18) << m << std::right << std::setw(7) << ms.compared << std::setw(13)
        << ms.regressions << std::setw(9) << ms.changes << std::setw(10)
        << (ms.compared ? (differ ? "DIFFER" : "same") : "-") << "   " << ratioText(ms.ratios) << "\n";
    if (differ) {
      std::string line = "settings of ";
      line += m;
      line += ": A ";
      line += joinSet(ms.settings_a);
      line += "; B ";
      line += joinSet(ms.settings_b);
      settings_lines.push_back(line);
    }
  }
  out << std::left << std::setw(18) << "all" << std::right << std::setw(7) << compared << std::setw(13) << regressions
      << std::setw(9) << changes << std::setw(10) << (settings_lines.empty() ? "same" : "DIFFER") << "   "
      << ratioText(ratios) << "\n";
  out << "(solve time ratios over the cases solved in both runs: reported, never failing)\n";
  for (const auto& l : settings_lines) out << l << "\n";
  if (o.verbose) {
    if (!detail_lines.empty()) out << "\n";
    for (const auto& l : detail_lines) out << l << "\n";
  } else if (!regression_lines.empty() || changes > 0) {
    out << "\n";
    constexpr size_t kShown = 20;
    for (size_t k = 0; k < regression_lines.size() && k < kShown; ++k) out << regression_lines[k] << "\n";
    if (regression_lines.size() > kShown) out << "... " << regression_lines.size() - kShown << " more regression(s)\n";
    out << "(--verbose lists every case that changed)\n";
  }
  return regressions > 0 ? 1 : 0;
}

}  // namespace tebench
