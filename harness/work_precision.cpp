#include "harness/work_precision.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "harness/reference.h"
#include "harness/results.h"
#include "problems/input_error.h"

namespace tebench {

namespace fs = std::filesystem;
using nlohmann::json;

std::string familyOf(const json& r) {
  if (r.contains("method_family") && r["method_family"].is_string() && !r["method_family"].get<std::string>().empty())
    return r["method_family"].get<std::string>();
  return r.value("method", "");
}

std::vector<std::string> families(const std::vector<json>& recs) {
  std::vector<std::string> out;
  for (const auto& r : recs) {
    const std::string f = familyOf(r);
    if (std::find(out.begin(), out.end(), f) == out.end()) out.push_back(f);
  }
  return out;
}

bool hasResolutions(const std::vector<json>& recs) {
  std::map<std::string, std::set<std::string>> variants;
  for (const auto& r : recs) variants[familyOf(r)].insert(r.value("method", ""));
  for (const auto& [f, v] : variants)
    if (v.size() > 1) return true;
  return false;
}

std::vector<WorkPoint> workPoints(const std::vector<json>& recs, const std::string& problem, const std::string& family,
                                  double eps2) {
  std::vector<WorkPoint> out;
  for (const auto& r : recs) {
    if (r.value("problem", "") != problem || familyOf(r) != family || !r["eps2"].is_number() ||
        r["eps2"].get<double>() != eps2)
      continue;
    if (!isSuccess(r.value("status", "")) || !recordFeasible(r)) continue;
    const double e = num(r, "ref_error"), t = num(r, "solve_time_s");
    if (!std::isfinite(e) || !std::isfinite(t)) continue;
    out.push_back({t, std::abs(e), r.value("method", "")});
  }
  return out;
}

TimeToAccuracy timeToAccuracy(const std::vector<json>& recs, const std::string& problem, const std::string& family,
                              const std::map<double, double>& bar, double target) {
  TimeToAccuracy out;
  std::vector<double> times;
  for (const auto& [e, b] : bar) {
    ++out.eps2_count;
    double best = INFINITY;
    for (const WorkPoint& w : workPoints(recs, problem, family, e))
      if (w.error + b <= target) best = std::min(best, w.solve_time_s);
    if (std::isfinite(best)) times.push_back(best);
  }
  out.reached = static_cast<int>(times.size());
  out.median_time = times.empty() ? NAN : median(times);
  return out;
}

std::vector<double> workPrecisionEps2(const std::vector<double>& eps2) {
  std::vector<double> out;
  const auto add = [&](double e) {
    if (std::isfinite(e) && std::find(out.begin(), out.end(), e) == out.end()) out.push_back(e);
  };
  if (std::find(eps2.begin(), eps2.end(), 0.0) != eps2.end()) add(0.0);
  add(nearestPositiveEps2(eps2, kSaturatedEps2));
  if (!eps2.empty() && eps2.back() > 0.0) add(eps2.back());
  return out;
}

std::map<std::string, std::map<double, double>> referenceBars(const Run& run) {
  std::map<std::string, std::map<double, double>> out;
  const json refs = readJson(run.dir / "references.json");
  if (!refs.is_array()) return out;
  for (const auto& r : refs) {
    try {
      const ReferenceSet set = parseReferences(r, (run.dir / "references.json").string());
      for (const auto& v : set.values) out[set.problem][v.eps2] = v.cost_error;
    } catch (const InputError&) {
      continue;  // written by `tebench run` from validated files: only a hand-edited file lands here
    }
  }
  return out;
}

void writeReferences(std::ostream& md, const Run& run) {
  // A double default: json::value returns the default's type (NAN is a float).
  constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
  const json refs = readJson(run.dir / "references.json");
  if (!refs.is_array() || refs.empty()) return;
  md << "## Stored references\n\n"
        "`ref_error` = cost / J_ref − 1 (signed) against the reference stored beside each problem "
        "(`problems/catalogue/<name>.reference.json`, docs/references.md); the error bar is relative. A "
        "negative `ref_error` beyond the bar means the case undercut the optimum, which only an infeasible "
        "profile can.\n\n";
  for (const auto& r : refs) {
    md << "### " << r.value("problem", "?") << "\n\n`" << r.value("command", "") << "`\n\n"
       << "| ε² | T_ref [s] | J_ref [s] | error bar (J) | how |\n|---|---|---|---|---|\n";
    for (const auto& v : r.value("references", json::array())) {
      std::string note = v.value("note", "");
      for (char& c : note)
        if (c == '|') c = '/';
      md << "| " << eps2Label(v.value("eps2", kNone)) << " | " << fmt(v.value("motion_time", kNone), 12) << " | "
         << fmt(v.value("cost", kNone), 12) << " | " << fmt(v.value("cost_error", kNone), 2) << " | " << note << " |\n";
    }
    md << "\n";
  }
}

void writeWorkPrecision(std::ostream& md, const Run& run, const FigureSet& figs, const fs::path& figdir) {
  if (!hasResolutions(run.recs)) return;
  const auto bars = referenceBars(run);
  md << "## Work-precision\n\n"
        "Error against the stored reference (|ref_error|) versus solve time, one line per method over its "
        "resolutions, feasible cases only (violations at most 1e-6 of each limit). The table gives, per "
        "method, the median over the problem's ε² of the least solve time that reaches each relative "
        "accuracy, certified against the reference (|ref_error| + the reference's error bar ≤ the target), "
        "with the number of ε² at which it is reached; – where it never is.\n\n";
  for (const auto& p : run.problems) {
    md << "### " << p << "\n\n";
    const auto it = bars.find(p);
    if (it == bars.end()) {
      md << "No stored reference for this problem: no errors to draw.\n\n";
      continue;
    }
    // The eps2 of this run that have a reference (the reference file may list more).
    std::map<double, double> bar;
    for (double e : run.eps2.at(p))
      if (it->second.count(e)) bar[e] = it->second.at(e);
    md << "| method |";
    for (double t : kAccuracyTargets) md << " ≤ " << fmt(t, 1) << " |";
    md << "\n|---|";
    for (size_t k = 0; k < kAccuracyTargets.size(); ++k) md << "---|";
    md << "\n";
    for (const auto& f : families(run.recs)) {
      bool any = false;
      for (const auto& r : run.recs) any = any || (r.value("problem", "") == p && familyOf(r) == f);
      if (!any) continue;
      md << "| " << f << " |";
      for (double t : kAccuracyTargets) {
        const TimeToAccuracy a = timeToAccuracy(run.recs, p, f, bar, t);
        if (a.reached == 0)
          md << " – |";
        else
          md << " " << fmt(a.median_time, 3) << " s (" << a.reached << "/" << a.eps2_count << ") |";
      }
      md << "\n";
    }
    md << "\n";
    const auto fit = figs.work_precision.find(p);
    if (fit == figs.work_precision.end()) continue;
    for (const auto& fig : fit->second)
      if (fs::exists(figdir / fig.file)) md << "![" << fig.file << "](figures/" << fig.file << ")\n\n*" << fig.caption << "*\n\n";
  }
}

}  // namespace tebench
