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

namespace {

// The bars of the run's eps2 of problem p that have a reference (the reference file may list more).
std::map<double, double> runBars(const Run& run, const std::map<double, double>& problem_bars, const std::string& p) {
  std::map<double, double> bar;
  for (double e : run.eps2.at(p))
    if (problem_bars.count(e)) bar[e] = problem_bars.at(e);
  return bar;
}

bool familyOnProblem(const Run& run, const std::string& p, const std::string& f) {
  for (const auto& r : run.recs)
    if (r.value("problem", "") == p && familyOf(r) == f) return true;
  return false;
}

const json kNull;

// One cell of a time-to-accuracy row (`timeToAccuracyTable`): its median time, NaN when never reached.
double cellTime(const json& cell) {
  const json& t = field(cell, "median_time");
  return t.is_number() ? t.get<double>() : NAN;
}

int cellCount(const json& cell, const char* key) {
  const json& n = field(cell, key);
  return n.is_number_integer() ? n.get<int>() : 0;
}

std::string provText(const json& b, const std::string& key) {
  const json& v = field(b, key);
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number()) return fmt(v.get<double>(), 3);
  return "?";
}

// The comparison with the baseline run of one problem: this run's time / the baseline's per target.
void writeBaselineTable(std::ostream& md, const std::vector<std::string>& order, const json& mine, const json& theirs) {
  md << "Against the baseline (this run's time / the baseline's at the same accuracy; below 1: faster):\n\n| method |";
  for (double t : kAccuracyTargets) md << " ≤ " << fmt(t, 1) << " |";
  md << "\n|---|";
  for (size_t k = 0; k < kAccuracyTargets.size(); ++k) md << "---|";
  md << "\n";
  for (const auto& f : order) {
    const json& row = field(mine, f);
    if (!row.is_array()) continue;
    md << "| " << f << " |";
    const json& old_row = field(theirs, f);
    for (size_t k = 0; k < kAccuracyTargets.size(); ++k) {
      const json& now = k < row.size() ? row[k] : kNull;
      const json& then = old_row.is_array() && k < old_row.size() ? old_row[k] : kNull;
      const double a = cellTime(now), b = cellTime(then);
      const int na = cellCount(now, "reached"), nb = cellCount(then, "reached");
      const std::string counts =
          na != nb ? ", " + std::to_string(na) + " against " + std::to_string(nb) + " ε²" : std::string();
      if (!old_row.is_array())
        md << (std::isfinite(a) ? " – (not in the baseline) |" : " – |");
      else if (std::isfinite(a) && std::isfinite(b))
        md << " " << fmt(a / b, 2) << "× (" << fmt(a, 3) << " / " << fmt(b, 3) << " s" << counts << ") |";
      else if (std::isfinite(a))
        md << " reached (the baseline never did) |";
      else if (std::isfinite(b))
        md << " **not reached** (the baseline: " << fmt(b, 3) << " s) |";
      else
        md << " – |";
    }
    md << "\n";
  }
  md << "\n";
}

}  // namespace

json timeToAccuracyTable(const Run& run) {
  const auto bars = referenceBars(run);
  json out = json::object();
  for (const auto& p : run.problems) {
    const auto it = bars.find(p);
    if (it == bars.end()) continue;
    const std::map<double, double> bar = runBars(run, it->second, p);
    json fams = json::object();
    for (const auto& f : families(run.recs)) {
      if (!familyOnProblem(run, p, f)) continue;
      json row = json::array();
      for (double t : kAccuracyTargets) {
        const TimeToAccuracy a = timeToAccuracy(run.recs, p, f, bar, t);
        row.push_back({{"target", t},
                       {"median_time", a.reached > 0 ? json(a.median_time) : json(nullptr)},
                       {"reached", a.reached},
                       {"eps2_count", a.eps2_count}});
      }
      fams[f] = row;
    }
    out[p] = fams;
  }
  return out;
}

void writeBaseline(const std::string& run_dir, const std::string& baseline_dir) {
  std::error_code ec;
  if (!fs::is_directory(run_dir, ec)) throw InputError(run_dir + ": not a run folder");
  const Run base = loadRun(baseline_dir);  // InputError when its results.json is missing or bad
  if (!hasResolutions(base.recs))
    throw InputError("--baseline " + baseline_dir +
                     ": no method of that run has several resolutions, so it has no time-to-accuracy table");
  json b = json::object();
  b["path"] = baseline_dir;
  for (const char* key : {"git_commit", "git_dirty", "date", "elapsed_s", "command_line", "cpu", "cores", "workers",
                          "sweep_name", "load_average_start", "load_average_end"})
    if (base.prov.is_object() && base.prov.contains(key)) b[key] = base.prov[key];
  b["time_to_accuracy"] = timeToAccuracyTable(base);
  writeFileAtomic((fs::path(run_dir) / "baseline.json").string(), b.dump(2) + "\n");
}

bool removeBaseline(const std::string& run_dir) {
  std::error_code ec;
  return fs::remove(fs::path(run_dir) / "baseline.json", ec);
}

void writeWorkPrecision(std::ostream& md, const Run& run, const FigureSet& figs, const fs::path& figdir) {
  if (!hasResolutions(run.recs)) return;
  const json table = timeToAccuracyTable(run);
  const json base = readJson(run.dir / "baseline.json");
  const json& base_table = field(base, "time_to_accuracy");
  md << "## Work-precision\n\n"
        "Error against the stored reference (|ref_error|) versus solve time, one line per method over its "
        "resolutions, feasible cases only (violations at most 1e-6 of each limit). The table gives, per "
        "method, the median over the problem's ε² of the least solve time that reaches each relative "
        "accuracy, certified against the reference (|ref_error| + the reference's error bar ≤ the target), "
        "with the number of ε² at which it is reached; – where it never is.\n\n";
  if (base_table.is_object()) {
    std::string commit = provText(base, "git_commit");
    if (commit.size() > 12) commit.resize(12);
    md << "**Baseline.** The second table of each problem divides this run's times by those of the earlier run `"
       << provText(base, "path") << "` (commit `" << commit << "`, " << provText(base, "date") << ", the whole sweep in "
       << provText(base, "elapsed_s") << " s on " << provText(base, "workers")
       << " worker(s); its table is kept in baseline.json). Each figure is a median of one run; the two runs ran at "
          "different times, so a ratio holds only as far as the machine's state was the same in both (the "
          "provenance of each run gives its date and elapsed time).\n\n";
  }
  for (const auto& p : run.problems) {
    md << "### " << p << "\n\n";
    const json& rows = field(table, p);
    if (!rows.is_object()) {
      md << "No stored reference for this problem: no errors to draw.\n\n";
      continue;
    }
    md << "| method |";
    for (double t : kAccuracyTargets) md << " ≤ " << fmt(t, 1) << " |";
    md << "\n|---|";
    for (size_t k = 0; k < kAccuracyTargets.size(); ++k) md << "---|";
    md << "\n";
    // In the order of the records (the json object is sorted by name).
    for (const auto& f : families(run.recs)) {
      const json& row = field(rows, f);
      if (!row.is_array()) continue;
      md << "| " << f << " |";
      for (const auto& cell : row) {
        const double t = cellTime(cell);
        if (!std::isfinite(t))
          md << " – |";
        else
          md << " " << fmt(t, 3) << " s (" << cellCount(cell, "reached") << "/" << cellCount(cell, "eps2_count") << ") |";
      }
      md << "\n";
    }
    md << "\n";
    if (base_table.is_object()) {
      if (field(base_table, p).is_object())
        writeBaselineTable(md, families(run.recs), rows, field(base_table, p));
      else
        md << "The baseline run has no time-to-accuracy table for this problem.\n\n";
    }
    const auto fit = figs.work_precision.find(p);
    if (fit == figs.work_precision.end()) continue;
    for (const auto& fig : fit->second)
      if (fs::exists(figdir / fig.file)) md << "![" << fig.file << "](figures/" << fig.file << ")\n\n*" << fig.caption << "*\n\n";
  }
}

}  // namespace tebench
