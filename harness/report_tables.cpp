#include "harness/report_tables.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <ostream>

#include "harness/results.h"
#include "harness/sweep.h"

namespace tebench {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// The larger of a record's torque and joint velocity violations (relative to |limit|).
double violationOf(const json& r) {
  const double tv = num(r, "max_torque_violation"), vv = num(r, "max_velocity_violation");
  return std::isnan(vv) ? tv : std::isnan(tv) ? vv : std::max(tv, vv);
}

// The first clause of a record's message, at most ~120 characters, for one line of prose.
std::string shortReason(const json& r) {
  std::string m = r.value("message", "");
  const size_t cut = m.find_first_of(";\n");
  if (cut != std::string::npos) m.resize(cut);
  if (m.size() > 120) m = m.substr(0, 117) + "...";
  return m.empty() ? r.value("status", "") : m;
}

// "What this run shows" for one problem, from the numbers alone: the time-optimal answer; for
// eps2 = 0 and for eps2 > 0 separately (methods differ in scope), the fastest and the most
// accurate feasible method; the solved-but-infeasible cases; the methods that failed, with the
// first reason; where a method applies only in part, which part.
void writeRunSummary(std::ostream& md, const Run& run, const std::string& p) {
  const auto& eps = run.eps2.at(p);
  md << "**What this run shows.** ";
  if (std::find(eps.begin(), eps.end(), 0.0) != eps.end()) {
    std::string best_m;
    double best_t = INFINITY;
    for (const auto& m : run.methods)
      if (run.feasiblySolved(p, m, 0.0)) {
        const double T = num(*run.find(p, m, 0.0), "motion_time");
        if (T < best_t) best_t = T, best_m = m;
      }
    if (!best_m.empty())
      md << "The shortest feasible time-optimal motion takes " << fmt(best_t, 6) << " s (" << best_m << "). ";
    else
      md << "No method found a feasible time-optimal motion. ";
  }
  for (const bool positive : {false, true}) {
    std::vector<double> group;
    for (double e : eps)
      if ((e > 0.0) == positive) group.push_back(e);
    if (group.empty()) continue;
    std::string fastest, accurate, error_kind;
    double fast_t = INFINITY, acc_e = INFINITY;
    int fast_n = 0;
    for (const auto& m : run.methods) {
      std::vector<double> times, errors;
      bool by_ref = false;
      for (double e : group) {
        if (!run.feasiblySolved(p, m, e)) continue;
        const json& r = *run.find(p, m, e);
        times.push_back(num(r, "solve_time_s"));
        const double ref = num(r, "ref_error");
        by_ref = by_ref || std::isfinite(ref);
        const double err = std::isfinite(ref) ? std::abs(ref) : num(r, "gap");
        if (std::isfinite(err)) errors.push_back(err);
      }
      if (times.empty()) continue;
      const double mt = median(times), me = median(errors);
      if (mt < fast_t) fast_t = mt, fastest = m, fast_n = static_cast<int>(times.size());
      if (me < acc_e) {
        acc_e = me, accurate = m;
        error_kind = by_ref ? "|error against the stored reference|" : "gap to the best feasible cost";
      }
    }
    const std::string where = positive ? "At ε² > 0" : "At ε² = 0";
    if (fastest.empty()) {
      md << where << " no method solved feasibly. ";
      continue;
    }
    md << where << " the fastest feasible method is " << fastest << " (median solve " << fmt(fast_t, 2) << " s, "
       << fast_n << " of " << group.size() << " ε²), the most accurate " << accurate << " (median " << error_kind
       << " " << fmt(acc_e, 2) << "). ";
  }
  std::string infeasible;
  for (const auto& m : run.methods) {
    int n = 0;
    double worst = 0.0;
    for (double e : eps) {
      const json* r = run.find(p, m, e);
      if (r && isSuccess(r->value("status", "")) && !isFeasibleSuccess(*r)) ++n, worst = std::max(worst, violationOf(*r));
    }
    if (n > 0)
      infeasible += (infeasible.empty() ? "" : ", ") + m + " (" + std::to_string(n) + " case(s), violation up to " +
                    fmt(worst, 2) + ")";
  }
  if (!infeasible.empty()) md << "Solved but infeasible, not ranked: " << infeasible << ". ";
  std::string na_all;
  for (const auto& m : run.methods) {
    int failed = 0, na = 0, applied_zero = 0, applied_positive = 0;
    const json* first_failure = nullptr;
    const json* first_na = nullptr;
    for (double e : eps) {
      const json* r = run.find(p, m, e);
      if (!r) continue;
      const std::string st = r->value("status", "");
      if (st == "not_applicable") {
        ++na;
        if (!first_na) first_na = r;
        continue;
      }
      ++(e > 0.0 ? applied_positive : applied_zero);
      if (!isSuccess(st)) {
        ++failed;
        if (!first_failure) first_failure = r;
      }
    }
    if (failed > 0)
      md << m << " did not solve " << failed << " of " << (applied_zero + applied_positive) << " ε² ("
         << first_failure->value("status", "") << ": " << shortReason(*first_failure) << "). ";
    if (na == 0) continue;
    if (applied_zero + applied_positive == 0) {
      na_all += (na_all.empty() ? "" : "; ") + m + " (" + shortReason(*first_na) + ")";
    } else {
      const int zeros = static_cast<int>(std::count(eps.begin(), eps.end(), 0.0));
      const int positives = static_cast<int>(eps.size()) - zeros;
      if (applied_positive == 0 && applied_zero == zeros) md << m << " applies at ε² = 0 only. ";
      else if (applied_zero == 0 && applied_positive == positives) md << m << " applies at ε² > 0 only. ";
      else md << m << " does not apply at " << na << " ε² (" << shortReason(*first_na) << "). ";
    }
  }
  if (!na_all.empty()) md << "Not applicable here: " << na_all << ". ";
  md << "\n\n";
}

}  // namespace

void writeMethodsSummary(std::ostream& md, const Run& run) {
  // Per-method summary.
  md << "## Methods at a glance\n\n"
     << "*Violation*: the largest max_torque_violation or max_velocity_violation of the method's solved cases, "
        "relative to |limit| (0.01 = 1 % over a limit); a case above the feasibility tolerance "
     << exactNumber(run.feasibility_tolerance)
     << " is *infeasible*: it counts in no gap, best cost or performance profile. *Max gap*: over the "
        "feasible solved cases.\n\n"
     << "| method | cases | solved | of which infeasible | not applicable | failed | median solve [s] | max gap "
        "(feasible) | max violation [rel. to \\|limit\\|] |\n"
        "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& m : run.methods) {
    int n = 0, ok = 0, infeasible = 0, na = 0, bad = 0;
    std::vector<double> st;
    double maxgap = NAN, maxviol = NAN;
    for (const auto& r : run.recs) {
      if (r["method"] != m) continue;
      ++n;
      const std::string s = r.value("status", "");
      if (isSuccess(s)) {
        ++ok;
        st.push_back(num(r, "solve_time_s"));
        const double v = violationOf(r);
        if (std::isfinite(v)) maxviol = std::isnan(maxviol) ? v : std::max(maxviol, v);
        if (!isFeasibleSuccess(r)) {
          ++infeasible;
          continue;
        }
        const double g = num(r, "gap");
        if (std::isfinite(g)) maxgap = std::isnan(maxgap) ? g : std::max(maxgap, g);
      } else if (s == "not_applicable") {
        ++na;
      } else {
        ++bad;
      }
    }
    md << "| " << m << " | " << n << " | " << ok << " | " << infeasible << " | " << na << " | " << bad << " | "
       << fmt(median(st), 3) << " | " << fmt(maxgap, 3) << " | " << fmt(maxviol, 2) << " |\n";
  }
  md << "\nSettings (each method's documented options with the values it ran with):\n\n";
  for (const auto& m : run.methods) {
    for (const auto& r : run.recs) {
      if (r["method"] != m) continue;
      std::string st = r.value("settings", "");
      for (size_t k = 0; (k = st.find(';', k)) != std::string::npos; k += 2) st.replace(k, 1, "; ");
      md << "- " << m << ": " << (st.empty() ? "defaults" : "`" + st + "`") << "\n";
      break;
    }
  }
  md << "\n";

}

void writeProblemTables(std::ostream& md, const Run& run, const FigureSet& figs, const fs::path& figdir) {
  // Per problem: table and figures.
  for (const auto& p : run.problems) {
    md << "## " << p << "\n\n";
    writeRunSummary(md, run, p);
    md << "Each cell: motion time T [s], the signed error against the stored reference (cost / J_ref − 1, "
          "marked r; see Stored references) or, without a reference, the gap to the best feasible cost, solve time; "
          "or the status. An infeasible case (violation above "
       << exactNumber(run.feasibility_tolerance)
       << " relative to |limit|) is marked **infeasible** with its violation; its gap is not a ranking.\n\n"
          "| ε² | best feasible cost [s] |";
    for (const auto& m : run.methods) md << " " << m << " |";
    md << "\n|---|---|";
    for (size_t k = 0; k < run.methods.size(); ++k) md << "---|";
    md << "\n";
    for (double e : run.eps2.at(p)) {
      const json* any = nullptr;
      for (const auto& m : run.methods)
        if (run.find(p, m, e)) any = run.find(p, m, e);
      md << "| " << eps2Label(e) << " | " << (any ? fmt(num(*any, "best_cost"), 6) : "–") << " |";
      for (const auto& m : run.methods) {
        const json* r = run.find(p, m, e);
        if (!r) {
          md << " |";
        } else if (isSuccess(r->value("status", ""))) {
          const double ref = num(*r, "ref_error");
          md << " " << fmt(num(*r, "motion_time"), 5) << ", "
             << (std::isfinite(ref) ? fmt(ref, 2) + " r" : fmt(num(*r, "gap"), 2)) << ", "
             << fmt(num(*r, "solve_time_s"), 2) << " s"
             << (r->value("status", "") == "acceptable" ? " (acceptable)" : "")
             << (isFeasibleSuccess(*r) ? "" : ", **infeasible** (violation " + fmt(violationOf(*r), 2) + ")") << " |";
        } else {
          md << " " << r->value("status", "") << " |";
        }
      }
      md << "\n";
    }
    md << "\n";
    for (const auto& f : figs.by_problem.at(p))
      if (fs::exists(figdir / f.file))
        md << "![" << f.file << "](figures/" << f.file << ")\n\n*" << f.caption << "*\n\n";
  }
  if (!figs.global.empty() && fs::exists(figdir / figs.global.front().file)) {
    md << "## All cases\n\n";
    for (const auto& f : figs.global)
      md << "![" << f.file << "](figures/" << f.file << ")\n\n*" << f.caption << "*\n\n";
  }

}

void writeInfeasible(std::ostream& md, const Run& run) {
  md << "## Solved but infeasible\n\n"
     << "Cases a method reported solved or acceptable whose measured torque or joint velocity violation exceeds the "
        "feasibility tolerance "
     << exactNumber(run.feasibility_tolerance)
     << " (relative to |limit|). Their status stays the method's own; they count in no ranking. *Below best*: how "
        "much cheaper than the best feasible cost of the same (problem, ε²) the case is, 1 − cost / best (negative: "
        "dearer).\n\n";
  int n = 0;
  for (const auto& r : run.recs) {
    if (!isSuccess(r.value("status", "")) || isFeasibleSuccess(r)) continue;
    if (n++ == 0)
      md << "| problem | method | ε² | status | torque violation | velocity violation | cost [s] | best feasible "
            "cost [s] | below best |\n|---|---|---|---|---|---|---|---|---|\n";
    const double c = num(r, "cost"), b = num(r, "best_cost");
    md << "| " << r.value("problem", "") << " | " << r.value("method", "") << " | "
       << eps2Label(r["eps2"].get<double>()) << " | " << r.value("status", "") << " | "
       << fmt(num(r, "max_torque_violation"), 2) << " | " << fmt(num(r, "max_velocity_violation"), 2) << " | "
       << fmt(c, 8) << " | " << fmt(b, 8) << " | " << fmt(1.0 - c / b, 2) << " |\n";
  }
  if (n == 0) md << "None.\n";
  md << "\n";
}

void writeFailures(std::ostream& md, const Run& run, const FigureSet& figs) {
  // Failures.
  md << "## Failures\n\n";
  int nfail = 0, nna = 0;
  for (const auto& r : run.recs) {
    const std::string s = r.value("status", "");
    if (s == "not_applicable") ++nna;
    if (isSuccess(s) || s == "not_applicable") continue;
    std::string msg = r.value("message", "");
    if (msg.size() > 300) msg = msg.substr(0, 300) + "...";
    for (char& c : msg)
      if (c == '|' || c == '\n') c = ' ';
    if (nfail++ == 0) md << "| case | status | message |\n|---|---|---|\n";
    md << "| " << caseName(r) << " | " << s << " | " << msg << " |\n";
  }
  if (nfail == 0) md << "None.";
  md << "\n"
     << nna << " case(s) were not applicable (a method that does not address that problem or ε²).\n\n";
  if (!figs.notes.empty()) {
    md << "Figure notes: ";
    for (const auto& n : figs.notes) md << n << " ";
    md << "\n\n";
  }

}

void writeProvenance(std::ostream& md, const Run& run) {
  const json& pv = run.prov;
  // Provenance.
  md << "## Provenance\n\n";
  if (pv.is_object()) {
    md << "- commit `" << (field(pv, "git_commit").is_string() ? field(pv, "git_commit").get<std::string>() : "unknown") << "`"
       << (field(pv, "git_dirty").is_boolean() && field(pv, "git_dirty").get<bool>() ? " (tree dirty)" : "") << ", tebench "
       << pv.value("tebench_version", "?") << ", " << pv.value("build_type", "?") << " build, "
       << pv.value("compiler", "?") << ", flags `" << pv.value("cxx_flags", "?") << "`\n";
    if (pv.contains("versions")) {
      md << "- ";
      bool first = true;
      for (const auto& [k, v] : field(pv, "versions").items()) {
        md << (first ? "" : ", ") << k << " " << (v.is_string() ? v.get<std::string>() : v.dump());
        first = false;
      }
      md << "\n";
    }
    md << "- " << (field(pv, "cpu").is_string() ? field(pv, "cpu").get<std::string>() : "unknown CPU") << ", "
       << pv.value("cores", json(0)).dump() << " cores, " << pv.value("os", "") << "; "
       << pv.value("workers", json(0)).dump() << " worker process(es); " << pv.value("cases_run_this_time", json(0)).dump()
       << " case(s) run in " << fmt(pv.value("elapsed_s", NAN), 3) << " s, " << pv.value("cases_reused", json(0)).dump()
       << " reused from an earlier run";
    if (field(pv, "load_average_start").is_number() && field(pv, "load_average_end").is_number())
      md << "; load average " << fmt(field(pv, "load_average_start").get<double>(), 2) << " at the start, "
         << fmt(field(pv, "load_average_end").get<double>(), 2) << " at the end";
    md << "\n";
    md << "- " << pv.value("date", "?") << ": `" << pv.value("command_line", "") << "`; sweep file `"
       << pv.value("sweep_file", "") << "` (its content is in provenance.json)\n";
    if (pv.contains("merged_from") && field(pv, "merged_from").is_array()) {
      md << "- merged from " << field(pv, "merged_from").size() << " shard(s) (`tebench merge`; hosts and times in "
         << "provenance.json):";
      for (const auto& s : field(pv, "merged_from"))
        md << " " << s.value("index", json(0)).dump() << "/" << s.value("count", json(0)).dump() << " on "
           << (s.contains("host") && s["host"].is_string() ? s["host"].get<std::string>() : std::string("?")) << ";";
      md << "\n";
    }
    if (pv.contains("skipped_methods") && !field(pv, "skipped_methods").empty()) {
      md << "- methods of the sweep not in this build:";
      for (const auto& s : field(pv, "skipped_methods")) md << " " << s.get<std::string>() << ";";
      md << "\n";
    }
  } else {
    md << "provenance.json missing.\n";
  }
}

}  // namespace tebench
