#include "harness/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <nlohmann/json.hpp>
#include <ostream>
#include <set>
#include <sstream>
#include <vector>

#include "harness/provenance.h"
#include "harness/results.h"
#include "harness/sweep.h"

namespace tebench {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// The paper's torque figure uses eps2 = 5.8e-5 (docs/formulation.md); the UCLA experiment 0.005.
constexpr double kTorqueFigureEps2 = 5.8e-5;
constexpr double kUclaEps2 = 0.005;
constexpr double kUclaTimeOptimal = 0.547, kUclaTimeEnergy = 0.628;
// A torque counts as saturated within this fraction of its limit (the profiles are resampled on a
// few hundred intervals, so exact equality is not expected).
constexpr double kSaturationRelTol = 5e-3;
// Verdicts of report.md. "Continuous": the time-optimal torque jumps, so its peak |dtau/dt| on the
// evaluator's grid is limited only by the grid, while a continuous torque's is the grid-independent
// slope of its ramps: continuous when the peak is this factor below the time-optimal one.
// "Still saturating": a torque at its limit for this share of the motion. "Far cheaper": median
// solve times an order of magnitude apart.
constexpr double kSmoothPeakRatio = 10.0;
constexpr double kMinSaturatedShare = 0.01;
constexpr double kFarCheaperRatio = 10.0;
// Dolan-More profiles: a case counts as solved by a method when its status is solved/acceptable
// and its cost is within this relative gap of the best cost for that (problem, eps2); a method
// that "converges" to a clearly worse answer is not credited with a fast solve.
constexpr double kProfileGapTol = 1e-2;
// Gaps below this are drawn at this value on the log axis.
constexpr double kGapFloor = 1e-9;

std::string fmt(double x, int prec = 4) {
  if (!std::isfinite(x)) return "–";
  std::ostringstream os;
  os << std::setprecision(prec) << x;
  return os.str();
}

std::string eps2Label(double e) { return e == 0.0 ? "0" : exactNumber(e); }

double num(const json& r, const char* k) { return r.contains(k) && r[k].is_number() ? r[k].get<double>() : NAN; }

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

struct Run {
  fs::path dir;
  std::vector<json> recs;
  json prov;
  std::vector<std::string> problems, methods;
  std::map<std::string, std::vector<double>> eps2;  // per problem, sorted
  std::map<std::tuple<std::string, std::string, double>, const json*> index;

  const json* find(const std::string& p, const std::string& m, double e) const {
    auto it = index.find({p, m, e});
    return it == index.end() ? nullptr : it->second;
  }
  bool solved(const std::string& p, const std::string& m, double e) const {
    const json* r = find(p, m, e);
    return r && isSuccess(r->value("status", "")) && (*r)["cost"].is_number();
  }
  json profile(const json& r) const {
    if (!r.contains("profile_file") || !r["profile_file"].is_string()) return json();
    return readJson(dir / r["profile_file"].get<std::string>());
  }
  json mvc(const std::string& p) const { return readJson(dir / "profiles" / ("mvc__" + fileSafe(p) + ".json")); }
};

Run loadRun(const std::string& dir) {
  Run run;
  run.dir = dir;
  run.recs = readResults(dir);
  computeGaps(run.recs);  // as `tebench run` does (the same records give the same gaps)
  run.prov = readJson(run.dir / "provenance.json");
  for (const auto& r : run.recs) {
    const std::string p = r["problem"], m = r["method"];
    if (std::find(run.problems.begin(), run.problems.end(), p) == run.problems.end()) run.problems.push_back(p);
    if (std::find(run.methods.begin(), run.methods.end(), m) == run.methods.end()) run.methods.push_back(m);
    auto& e = run.eps2[p];
    const double x = r["eps2"].get<double>();
    if (std::find(e.begin(), e.end(), x) == e.end()) e.push_back(x);
  }
  for (auto& [p, e] : run.eps2) std::sort(e.begin(), e.end());
  for (const auto& r : run.recs) run.index[{r["problem"], r["method"], r["eps2"].get<double>()}] = &r;
  return run;
}

// The method whose profiles the figures show for a problem: the most cases solved within
// kProfileGapTol of the best, then the smallest total gap.
std::vector<std::string> rankMethods(const Run& run, const std::string& p) {
  std::vector<std::pair<std::pair<int, double>, std::string>> score;
  for (const auto& m : run.methods) {
    int good = 0;
    double gaps = 0.0;
    for (double e : run.eps2.at(p)) {
      if (!run.solved(p, m, e)) continue;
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

class Gnuplot {
 public:
  explicit Gnuplot(fs::path figdir) : dir_(std::move(figdir)) {
    available_ = std::system("command -v gnuplot >/dev/null 2>&1") == 0;
  }
  bool available() const { return available_; }
  std::string data(const std::string& name, const std::string& text) {
    fs::create_directories(dir_ / "data");
    writeFileAtomic((dir_ / "data" / name).string(), text);
    return "data/" + name;
  }
  // Writes <name>.gp and renders <name>.png; returns "" or the error.
  std::string render(const std::string& name, const std::string& body, int w = 900, int h = 600) {
    std::ostringstream gp;
    gp << "set terminal pngcairo size " << w << "," << h << " enhanced font 'DejaVu Sans,10'\n"
       << "set output '" << name << ".png'\nset datafile missing 'NaN'\nset grid lc rgb '#dddddd'\n"
       << "set key box opaque\n"
       << body << "\nunset output\n";
    writeFileAtomic((dir_ / (name + ".gp")).string(), gp.str());
    if (!available_) return "gnuplot missing";
    const std::string cmd = "cd '" + dir_.string() + "' && gnuplot '" + name + ".gp' > '" + name + ".log' 2>&1";
    const int rc = std::system(cmd.c_str());
    std::ifstream log(dir_ / (name + ".log"));
    std::stringstream ls;
    ls << log.rdbuf();
    std::string errors;
    std::string line;
    while (std::getline(ls, line))
      if (line.find("rror") != std::string::npos || line.find("arning") != std::string::npos) errors += line + " ";
    if (rc != 0) return "gnuplot failed on " + name + ".gp: " + errors;
    if (errors.empty()) fs::remove(dir_ / (name + ".log"));
    return errors.empty() ? "" : "gnuplot on " + name + ".gp: " + errors;
  }

 private:
  fs::path dir_;
  bool available_ = false;
};

std::string quote(const std::string& s) {
  std::string q;
  for (char c : s) {
    if (c == '\'')
      q += "''";
    else
      q += c;
  }
  return "'" + q + "' noenhanced";  // names such as mu1_upper: no subscripts
}

std::string eps2Tics(const std::vector<double>& e) {
  std::string t = "set xtics (";
  for (size_t k = 0; k < e.size(); ++k)
    t += (k ? ", " : "") + std::string("'") + eps2Label(e[k]) + "' " + std::to_string(k);
  return t + ") rotate by -45\nset xlabel 'ε²'\nset xrange [-0.5:" + std::to_string(e.size()) + "-0.5]\n";
}

// Detail series holding a bound multiplier: "mu", "mu1_upper", ... but not "mu_s" (the s grid
// the multipliers of a transcription live on).
bool isMuSeries(const std::string& name) { return name.rfind("mu", 0) == 0 && name != "mu_s"; }

// Line colours for families of curves (black is kept for the time-optimal profile).
const std::vector<std::string> kColours = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                           "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
// The phase-plane figure's height reaches at most this multiple of the highest profile.
constexpr double kMvcViewFactor = 2.5;

struct Figure {
  std::string file, caption;
};

// (1) Phase plane.
void figPhase(const Run& run, const std::string& p, const std::string& m, Gnuplot& gp, std::vector<Figure>& figs,
              std::vector<std::string>& notes) {
  const std::string base = "phase_" + fileSafe(p);
  std::ostringstream plot;
  double vmax = 0.0;
  std::vector<std::string> parts;
  int colour = 0;
  for (double e : run.eps2.at(p)) {
    if (!run.solved(p, m, e)) continue;
    const json prof = run.profile(*run.find(p, m, e));
    const auto s = numbers(prof["s"]), v = numbers(prof["sdot"]);
    if (s.empty()) continue;
    std::ostringstream d;
    for (size_t k = 0; k < s.size() && k < v.size(); ++k) {
      d << s[k] << " " << v[k] << "\n";
      if (std::isfinite(v[k])) vmax = std::max(vmax, v[k]);
    }
    const std::string f = gp.data(base + "_" + fileSafe(eps2Label(e)) + ".dat", d.str());
    if (e == 0.0)
      parts.push_back("'" + f + "' w l lw 3 lc rgb 'black' t 'time-optimal (ε²=0)'");
    else
      parts.push_back("'" + f + "' w l lw 1.5 lc rgb '" + kColours[colour++ % kColours.size()] +
                      "' t 'ε²=" + eps2Label(e) + "'");
  }
  if (parts.empty()) return;
  const json mvc = run.mvc(p);
  const auto ms = numbers(mvc["s"]), mv = numbers(mvc["sdot_max"]);
  bool has_mvc = false;
  double mvc_min = INFINITY;
  std::ostringstream d;
  for (size_t k = 0; k < ms.size() && k < mv.size(); ++k) {
    d << ms[k] << " " << (std::isfinite(mv[k]) ? mv[k] : NAN) << "\n";
    has_mvc = has_mvc || std::isfinite(mv[k]);
    if (std::isfinite(mv[k])) mvc_min = std::min(mvc_min, mv[k]);
  }
  // Show the MVC where it comes near the profiles (up to kMvcViewFactor times their top).
  double ytop = 1.3 * vmax;
  if (has_mvc) ytop = std::max(ytop, std::min(1.15 * mvc_min, kMvcViewFactor * vmax));
  if (has_mvc)
    parts.insert(parts.begin(), "'" + gp.data(base + "_mvc.dat", d.str()) + "' w l lw 2 dt 2 lc rgb '#cc0000' t 'MVC'");
  plot << "set title " << quote(p + ": phase plane, method " + m) << "\nset xlabel 's'\nset ylabel 'ds/dt'\n"
       << "set yrange [0:" << ytop << "]\nset key top right\nplot ";
  for (size_t k = 0; k < parts.size(); ++k) plot << (k ? ", \\\n  " : "") << parts[k];
  const std::string err = gp.render(base, plot.str());
  if (!err.empty()) notes.push_back(err);
  figs.push_back(
      {base + ".png", "Phase plane ṡ(s) of " + p + " for each ε² (" + m + ")" +
                          (has_mvc ? ", with the maximum-velocity curve (dashed)" : " (no MVC: no velocity bound)") +
                          " and the time-optimal profile (thick). Paper Fig. 2."});
}

// (2) Torques over time, time-optimal and one time-energy solution, with mu when provided.
void figTorques(const Run& run, const std::string& p, const std::vector<std::string>& ranked, Gnuplot& gp,
                std::vector<Figure>& figs, std::vector<std::string>& notes) {
  const auto& eps = run.eps2.at(p);
  double e1 = NAN;
  for (double e : eps)
    if (e > 0 &&
        (std::isnan(e1) || std::abs(std::log(e / kTorqueFigureEps2)) < std::abs(std::log(e1 / kTorqueFigureEps2))))
      e1 = e;
  if (std::isnan(e1)) return;
  // Time-optimal panel: the best-ranked method that solved eps2 = 0. Time-energy panel: a method
  // that reports a multiplier series, preferably against time (the paper's Fig. 3 is PMP's), else
  // the best-ranked one.
  std::string m0, m;
  int m_score = -1;
  bool m_has_mu = false;
  for (const auto& c : ranked) {
    if (m0.empty() && run.solved(p, c, 0.0)) m0 = c;
    if (!run.solved(p, c, e1)) continue;
    const json prof = run.profile(*run.find(p, c, e1));
    int score = 0;
    if (prof.contains("series")) {
      const size_t nt = prof["series"].contains("t") ? prof["series"]["t"].size() : 0;
      for (const auto& [k, v] : prof["series"].items())
        if (isMuSeries(k)) score = std::max(score, nt == v.size() ? 2 : 1);
    }
    if (score > m_score) {
      m = c;
      m_score = score;
      m_has_mu = score > 0;
    }
  }
  if (m.empty() || m0.empty()) return;
  const json mvc = run.mvc(p);
  const auto tmin = numbers(mvc["tau_min"]), tmax = numbers(mvc["tau_max"]);
  const std::string base = "torques_" + fileSafe(p);
  std::ostringstream g;
  const int rows = m_has_mu ? 3 : 2;
  double lo = 0.0, hi = 0.0;
  for (size_t i = 0; i < tmax.size() && i < tmin.size(); ++i) {
    lo = std::min(lo, tmin[i]);
    hi = std::max(hi, tmax[i]);
  }
  g << "set multiplot layout " << rows << ",1 title " << quote(p + ": torques") << "\n"
    << "set xlabel 't [s]'\nset ylabel 'τ'\nset key outside right\n";
  if (hi > lo) g << "set yrange [" << lo - 0.1 * (hi - lo) << ":" << hi + 0.1 * (hi - lo) << "]\n";
  for (double e : {0.0, e1}) {
    const std::string& me = e == 0.0 ? m0 : m;
    const json prof = run.profile(*run.find(p, me, e));
    const auto t = numbers(prof["t"]);
    std::ostringstream d;
    const size_t n = prof["tau"].size();
    for (size_t k = 0; k < t.size(); ++k) {
      d << t[k];
      for (size_t i = 0; i < n; ++i) d << " " << numbers(prof["tau"][i])[k];
      d << "\n";
    }
    const std::string f = gp.data(base + "_" + fileSafe(eps2Label(e)) + ".dat", d.str());
    g << "set title 'ε² = " << eps2Label(e) << (e == 0 ? " (time-optimal)" : "") << ", " << me << "' noenhanced\nplot ";
    for (size_t i = 0; i < n; ++i)
      g << (i ? ", " : "") << "'" << f << "' u 1:" << i + 2 << " w l lw 2 lc " << i + 1 << " t 'τ_" << i + 1 << "'";
    for (size_t i = 0; i < tmax.size(); ++i)
      g << ", " << tmax[i] << " w l dt 2 lc " << i + 1 << " notitle, " << tmin[i] << " w l dt 2 lc " << i + 1
        << " notitle";
    g << "\n";
  }
  if (m_has_mu) {
    const json prof = run.profile(*run.find(p, m, e1));
    const auto t = numbers(prof["series"].value("t", json()));
    const auto mu_s = numbers(prof["series"].value("mu_s", json()));
    const auto ps = numbers(prof["s"]), pt = numbers(prof["t"]);
    // Time of a path position, from the profile's own (s, t) samples.
    auto timeAt = [&](double s) {
      auto it = std::lower_bound(ps.begin(), ps.end(), s);
      if (it == ps.begin()) return pt.empty() ? NAN : pt.front();
      if (it == ps.end()) return pt.back();
      const size_t k = static_cast<size_t>(it - ps.begin());
      const double w = (s - ps[k - 1]) / (ps[k] - ps[k - 1]);
      return pt[k - 1] + w * (pt[k] - pt[k - 1]);
    };
    g << "set title 'bound multiplier μ, ε² = " << eps2Label(e1) << ", " << m
      << "' noenhanced\nset ylabel 'μ'\nset yrange [*:*]\nplot ";
    int k = 0;
    for (const auto& [name, v] : prof["series"].items()) {
      if (!isMuSeries(name)) continue;
      const auto mu = numbers(v);
      std::ostringstream d;
      for (size_t j = 0; j < mu.size(); ++j) {
        const double x = t.size() == mu.size() ? t[j] : mu_s.size() == mu.size() ? timeAt(mu_s[j]) : NAN;
        d << x << " " << mu[j] << "\n";
      }
      g << (k++ ? ", " : "") << "'" << gp.data(base + "_" + fileSafe(name) + ".dat", d.str()) << "' w l lw 2 t "
        << quote(name);
    }
    g << "\n";
  }
  g << "unset multiplot\n";
  const std::string err = gp.render(base, g.str(), 900, 300 * rows);
  if (!err.empty()) notes.push_back(err);
  figs.push_back({base + ".png", "Joint torques of " + p + " over time: time-optimal (bang-bang, " + m0 +
                                     ") and ε² = " + eps2Label(e1) + " (" + m + "); dashed: limits" +
                                     (m_has_mu ? "; bottom: the bound multiplier μ" : "") + ". Paper Fig. 3."});
}

// Per-method series over the categorical eps2 axis.
std::string methodLines(const Run& run, const std::string& p, const std::string& base, const char* key, Gnuplot& gp,
                        double floor = 0.0) {
  std::string parts;
  const auto& eps = run.eps2.at(p);
  int lc = 0;
  for (const auto& m : run.methods) {
    ++lc;
    std::ostringstream d;
    int n = 0;
    for (size_t k = 0; k < eps.size(); ++k) {
      double v = run.solved(p, m, eps[k]) ? num(*run.find(p, m, eps[k]), key) : NAN;
      if (floor > 0 && std::isfinite(v)) v = std::max(v, floor);
      if (std::isfinite(v)) ++n;
      d << k << " " << v << "\n";
    }
    if (n == 0) continue;
    const std::string f = gp.data(base + "_" + key + "_" + fileSafe(m) + ".dat", d.str());
    parts += (parts.empty() ? "" : ", ") + std::string("'") + f + "' w lp lw 2 pt " + std::to_string(lc) + " lc " +
             std::to_string(lc) + " t " + quote(m);
  }
  return parts;
}

// (3) Motion time vs eps2, energy vs motion time.
void figTradeoff(const Run& run, const std::string& p, Gnuplot& gp, std::vector<Figure>& figs,
                 std::vector<std::string>& notes) {
  const std::string base = "tradeoff_" + fileSafe(p);
  const std::string lines = methodLines(run, p, base, "motion_time", gp);
  if (lines.empty()) return;
  std::string scatter;
  int lc = 0;
  for (const auto& m : run.methods) {
    ++lc;
    std::ostringstream d;
    int n = 0;
    for (double e : run.eps2.at(p)) {
      if (!run.solved(p, m, e)) continue;
      d << num(*run.find(p, m, e), "motion_time") << " " << num(*run.find(p, m, e), "energy") << "\n";
      ++n;
    }
    if (n == 0) continue;
    scatter += (scatter.empty() ? "" : ", ") + std::string("'") +
               gp.data(base + "_energy_" + fileSafe(m) + ".dat", d.str()) + "' w lp lw 2 pt " + std::to_string(lc) +
               " lc " + std::to_string(lc) + " t " + quote(m);
  }
  std::ostringstream g;
  g << "set multiplot layout 1,2 title " << quote(p + ": the time-energy trade-off") << "\n"
    << eps2Tics(run.eps2.at(p))
    << "set ylabel 'motion time [s]'\nset key top left\nset title 'motion time vs ε²'\nplot " << lines << "\n"
    << "set xtics auto norotate\nset xrange [*:*]\nset xlabel 'motion time [s]'\nset ylabel 'energy ∫τ^Tτ dt'\n"
    << "set logscale xy\nset title 'energy vs motion time (one point per ε², log-log)'\nset key top right\nplot "
    << scatter << "\nunset multiplot\n";
  const std::string err = gp.render(base, g.str(), 1200, 500);
  if (!err.empty()) notes.push_back(err);
  figs.push_back({base + ".png", "Motion time rises with ε² with diminishing returns; energy against motion time (" +
                                     p + "). Paper Fig. 4."});
}

// (4) Solve time and cost gap vs eps2.
void figSolver(const Run& run, const std::string& p, Gnuplot& gp, std::vector<Figure>& figs,
               std::vector<std::string>& notes) {
  const std::string base = "solver_" + fileSafe(p);
  const std::string times = methodLines(run, p, base, "solve_time_s", gp, 1e-6);
  const std::string gaps = methodLines(run, p, base, "gap", gp, kGapFloor);
  if (times.empty()) return;
  std::ostringstream g;
  g << "set multiplot layout 1,2 title " << quote(p + ": solvers") << "\n"
    << eps2Tics(run.eps2.at(p)) << "set logscale y\nset format y '10^{%L}'\nset key top left\n"
    << "set ylabel 'solve time [s]'\nset title 'solve time vs ε² (solved cases)'\nplot " << times << "\n"
    << "set ylabel 'cost / best cost - 1'\nset title 'cost gap vs ε² (gaps below " << fmt(kGapFloor)
    << " drawn at it)'\n"
    << "plot " << gaps << "\nunset multiplot\n";
  const std::string err = gp.render(base, g.str(), 1200, 500);
  if (!err.empty()) notes.push_back(err);
  figs.push_back(
      {base + ".png",
       "Solve time per case and the gap of each method's cost to the best cost any method found, " + p + "."});
}

// (5) Dolan-More performance profile of solve time.
void figPerfProfile(const Run& run, Gnuplot& gp, std::vector<Figure>& figs, std::vector<std::string>& notes) {
  std::map<std::string, std::vector<double>> ratios;
  int cases = 0;
  for (const auto& p : run.problems) {
    for (double e : run.eps2.at(p)) {
      double best = INFINITY;
      std::map<std::string, double> t;
      for (const auto& m : run.methods) {
        if (!run.solved(p, m, e)) continue;
        const json& r = *run.find(p, m, e);
        const double g = num(r, "gap"), st = num(r, "solve_time_s");
        if (!(g <= kProfileGapTol) || !(st >= 0)) continue;
        t[m] = std::max(st, 1e-6);
        best = std::min(best, t[m]);
      }
      if (t.empty()) continue;
      ++cases;
      for (const auto& m : run.methods) ratios[m].push_back(t.count(m) ? t[m] / best : INFINITY);
    }
  }
  if (cases == 0) return;
  double rmax = 2.0;
  for (const auto& [m, v] : ratios)
    for (double r : v)
      if (std::isfinite(r)) rmax = std::max(rmax, r);
  std::string parts;
  int lc = 0;
  for (const auto& m : run.methods) {
    ++lc;
    auto v = ratios[m];
    std::sort(v.begin(), v.end());
    std::ostringstream d;
    d << 1.0 << " " << 0.0 << "\n";
    for (size_t k = 0; k < v.size(); ++k)
      if (std::isfinite(v[k])) d << v[k] << " " << static_cast<double>(k + 1) / static_cast<double>(v.size()) << "\n";
    const double last =
        static_cast<double>(std::count_if(v.begin(), v.end(), [](double r) { return std::isfinite(r); })) /
        static_cast<double>(v.size());
    d << rmax * 2 << " " << last << "\n";
    parts += (parts.empty() ? "" : ", ") + std::string("'") + gp.data("perf_profile_" + fileSafe(m) + ".dat", d.str()) +
             "' w steps lw 2 lc " + std::to_string(lc) + " t " + quote(m);
  }
  std::ostringstream g;
  g << "set title 'performance profile of solve time (Dolan–Moré), " << cases << " cases'\n"
    << "set logscale x 2\nset xrange [1:" << rmax * 2 << "]\nset yrange [0:1.05]\n"
    << "set xlabel 'τ: solve time / fastest solve time of the case'\nset ylabel 'fraction of cases solved within τ'\n"
    << "set key bottom right\nplot " << parts << "\n";
  const std::string err = gp.render("perf_profile", g.str());
  if (!err.empty()) notes.push_back(err);
  figs.push_back(
      {"perf_profile.png", "Dolan–Moré performance profile of solve time over all " + std::to_string(cases) +
                               " (problem, ε²) cases: a method is credited with a case when it solved it within " +
                               fmt(100 * kProfileGapTol) +
                               "% of the best cost; failures and not-applicable cases never count, so a curve's height "
                               "at the right is the share of cases the method solved."});
}

// Fraction of the motion with some torque within kSaturationRelTol of its limit, and the largest
// torque step between neighbouring samples relative to the joint's torque range.
std::pair<double, double> saturationAndStep(const json& prof, const std::vector<double>& tmin,
                                            const std::vector<double>& tmax) {
  const auto t = numbers(prof["t"]);
  if (t.size() < 2 || !prof["tau"].is_array()) return {NAN, NAN};
  double sat = 0.0, step = 0.0;
  const size_t n = std::min(prof["tau"].size(), tmax.size());
  std::vector<std::vector<double>> tau;
  for (size_t i = 0; i < n; ++i) tau.push_back(numbers(prof["tau"][i]));
  auto saturated = [&](size_t k) {
    for (size_t i = 0; i < n; ++i) {
      const double range = tmax[i] - tmin[i];
      if (tau[i][k] >= tmax[i] - kSaturationRelTol * range || tau[i][k] <= tmin[i] + kSaturationRelTol * range)
        return true;
    }
    return false;
  };
  for (size_t k = 0; k + 1 < t.size(); ++k) {
    if (saturated(k) && saturated(k + 1)) sat += t[k + 1] - t[k];
    for (size_t i = 0; i < n; ++i) step = std::max(step, std::abs(tau[i][k + 1] - tau[i][k]) / (tmax[i] - tmin[i]));
  }
  return {sat / t.back(), step};
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

std::string writeFiguresAndReport(const std::string& dir, std::ostream& log) {
  const Run run = loadRun(dir);
  const fs::path figdir = run.dir / "figures";
  fs::remove_all(figdir);  // everything in it is made here: no stale figure survives
  fs::create_directories(figdir);
  Gnuplot gp(figdir);
  std::vector<std::string> notes;
  std::map<std::string, std::vector<Figure>> figs_by_problem;
  std::vector<Figure> global_figs;
  std::map<std::string, std::vector<std::string>> ranked;
  for (const auto& p : run.problems) {
    ranked[p] = rankMethods(run, p);
    auto& figs = figs_by_problem[p];
    if (!ranked[p].empty()) {
      figPhase(run, p, ranked[p].front(), gp, figs, notes);
      figTorques(run, p, ranked[p], gp, figs, notes);
    }
    figTradeoff(run, p, gp, figs, notes);
    figSolver(run, p, gp, figs, notes);
  }
  figPerfProfile(run, gp, global_figs, notes);
  if (!gp.available())
    notes = {"gnuplot not found: figures skipped (scripts and data written to " + figdir.string() + ")"};

  std::ostringstream md;
  const json& pv = run.prov;
  md << "# tebench run: " << pv.value("sweep_name", run.dir.filename().string()) << "\n\n";
  md << "Generated by `tebench` from `results.json` (every case, every metric: see `results.csv`). Cost "
        "J = ∫(1 + ε²‖τ‖²)dt, measured by the shared evaluator on "
     << (run.recs.empty() ? std::string("?") : run.recs.front().value("eval_intervals", json(0)).dump())
     << " intervals; *gap* = cost / (best feasible cost any method found for that problem and ε²) − 1.\n\n";

  // Paper claims next to this run.
  md << "## The paper's claims and this run\n\n| Shiller (1996) claims | this run shows | verdict |\n|---|---|---|\n";
  for (const auto& p : run.problems) {
    if (ranked[p].empty()) continue;
    const std::string m = ranked[p].front();
    const auto& eps = run.eps2.at(p);
    const json mvc = run.mvc(p);
    const auto tmin = numbers(mvc["tau_min"]), tmax = numbers(mvc["tau_max"]);
    // Claim 1: smooth continuous torques, saturated at small eps.
    double e1 = NAN;
    for (double e : eps)
      if (e > 0 &&
          (std::isnan(e1) || std::abs(std::log(e / kTorqueFigureEps2)) < std::abs(std::log(e1 / kTorqueFigureEps2))))
        e1 = e;
    if (run.solved(p, m, 0.0) && std::isfinite(e1) && run.solved(p, m, e1)) {
      const auto [sat0, step0] = saturationAndStep(run.profile(*run.find(p, m, 0.0)), tmin, tmax);
      const auto [sat1, step1] = saturationAndStep(run.profile(*run.find(p, m, e1)), tmin, tmax);
      md << "| " << p << ": time-energy torques are smooth and continuous, and still saturate at small ε | " << m
         << ": largest torque step between neighbouring profile samples, relative to the torque range: "
         << fmt(step0, 2) << " at ε² = 0 (bang-bang switch) vs " << fmt(step1, 2) << " at ε² = " << eps2Label(e1)
         << "; share of the motion with a torque within " << fmt(100 * kSaturationRelTol)
         << "% of its limit: " << fmt(100 * sat0, 3) << "% vs " << fmt(100 * sat1, 3) << "%; peak τ̇ "
         << fmt(num(*run.find(p, m, 0.0), "peak_tau_dot"), 3) << " vs "
         << fmt(num(*run.find(p, m, e1), "peak_tau_dot"), 3) << " | "
         << (num(*run.find(p, m, e1), "peak_tau_dot") * kSmoothPeakRatio < num(*run.find(p, m, 0.0), "peak_tau_dot") &&
                     sat1 > kMinSaturatedShare
                 ? "agrees"
                 : "**differs**")
         << " |\n";
    }
    // Claim 2: motion time rises with eps2 with diminishing returns.
    std::vector<std::pair<double, double>> te;
    for (double e : eps)
      if (run.solved(p, m, e)) te.push_back({e, num(*run.find(p, m, e), "motion_time")});
    if (te.size() >= 3) {
      bool mono = true;
      for (size_t k = 1; k < te.size(); ++k) mono = mono && te[k].second >= te[k - 1].second * (1 - 1e-6);
      md << "| " << p << ": motion time rises with ε², with diminishing returns in energy | " << m << ": T = ";
      for (size_t k = 0; k < te.size(); ++k)
        md << (k ? ", " : "") << fmt(te[k].second, 4) << " (" << eps2Label(te[k].first) << ")";
      md << " s: " << (mono ? "non-decreasing in ε²" : "**not monotone**");
      bool energy_falls = true;
      double prev_energy = INFINITY;
      for (double e : eps) {
        if (!run.solved(p, m, e)) continue;
        const double en = num(*run.find(p, m, e), "energy");
        energy_falls = energy_falls && en <= prev_energy * (1 + 1e-6);
        prev_energy = en;
      }
      if (run.solved(p, m, 0.0) && std::isfinite(e1) && run.solved(p, m, e1)) {
        const json &r0 = *run.find(p, m, 0.0), &r1 = *run.find(p, m, e1);
        md << "; at ε² = " << eps2Label(e1) << " the motion takes "
           << fmt(100 * (num(r1, "motion_time") / num(r0, "motion_time") - 1), 3) << "% longer and uses "
           << fmt(100 * (1 - num(r1, "energy") / num(r0, "energy")), 3) << "% less energy than time-optimal";
      }
      md << " | " << (mono && energy_falls ? "agrees" : "**differs**") << " |\n";
    }
    // Claim 4: UCLA DDArm (a two-link arm: compared with the two-link problems).
    if (p.find("two-link") != std::string::npos && run.solved(p, m, 0.0) && run.solved(p, m, kUclaEps2)) {
      const double r = num(*run.find(p, m, kUclaEps2), "motion_time") / num(*run.find(p, m, 0.0), "motion_time");
      md << "| UCLA Direct Drive Arm: T = " << kUclaTimeOptimal << " s → " << kUclaTimeEnergy << " s at ε² = 0.005 (×"
         << fmt(kUclaTimeEnergy / kUclaTimeOptimal, 4) << "; arm and path not published) | " << p << " (" << m
         << "): T = " << fmt(num(*run.find(p, m, 0.0), "motion_time"), 4) << " s → "
         << fmt(num(*run.find(p, m, kUclaEps2), "motion_time"), 4) << " s at ε² = 0.005 (×" << fmt(r, 4) << ") | "
         << (r > 1.0 ? "direction agrees; the size is not comparable (another arm and path)" : "**differs**") << " |\n";
    }
  }
  {
    std::vector<double> pmp, dp;
    for (const auto& r : run.recs) {
      if (!isSuccess(r.value("status", ""))) continue;
      if (r.value("method_name", "") == "pmp") pmp.push_back(num(r, "solve_time_s"));
      if (r.value("method_name", "") == "dp") dp.push_back(num(r, "solve_time_s"));
    }
    md << "| PMP shooting is far cheaper than dynamic programming | ";
    if (!pmp.empty() && !dp.empty())
      md << "median solve time pmp " << fmt(median(pmp), 3) << " s (" << pmp.size() << " solved cases) vs dp "
         << fmt(median(dp), 3) << " s (" << dp.size()
         << "), dp at its grid of this sweep: ratio dp/pmp = " << fmt(median(dp) / median(pmp), 3) << " | "
         << (median(dp) > kFarCheaperRatio * median(pmp) ? "agrees" : "**differs**") << " |\n";
    else
      md << "not measured: this run lacks solved " << (pmp.empty() ? "pmp" : "")
         << (pmp.empty() && dp.empty() ? " and " : "") << (dp.empty() ? "dp" : "") << " cases | – |\n";
  }
  md << "\n";

  // Per-method summary.
  md << "## Methods at a glance\n\n| method | cases | solved | not applicable | failed | median solve [s] | max gap "
        "(solved) |\n"
        "|---|---|---|---|---|---|---|\n";
  for (const auto& m : run.methods) {
    int n = 0, ok = 0, na = 0, bad = 0;
    std::vector<double> st;
    double maxgap = NAN;
    for (const auto& r : run.recs) {
      if (r["method"] != m) continue;
      ++n;
      const std::string s = r.value("status", "");
      if (isSuccess(s)) {
        ++ok;
        st.push_back(num(r, "solve_time_s"));
        const double g = num(r, "gap");
        if (std::isfinite(g)) maxgap = std::isnan(maxgap) ? g : std::max(maxgap, g);
      } else if (s == "not_applicable") {
        ++na;
      } else {
        ++bad;
      }
    }
    md << "| " << m << " | " << n << " | " << ok << " | " << na << " | " << bad << " | " << fmt(median(st), 3) << " | "
       << fmt(maxgap, 3) << " |\n";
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

  // Per problem: table and figures.
  for (const auto& p : run.problems) {
    md << "## " << p
       << "\n\nEach cell: motion time T [s], gap to the best cost, solve time; or the status.\n\n| ε² | best cost |";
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
          md << " " << fmt(num(*r, "motion_time"), 5) << ", " << fmt(num(*r, "gap"), 2) << ", "
             << fmt(num(*r, "solve_time_s"), 2) << " s"
             << (r->value("status", "") == "acceptable" ? " (acceptable)" : "") << " |";
        } else {
          md << " " << r->value("status", "") << " |";
        }
      }
      md << "\n";
    }
    md << "\n";
    for (const auto& f : figs_by_problem[p])
      if (fs::exists(figdir / f.file))
        md << "![" << f.file << "](figures/" << f.file << ")\n\n*" << f.caption << "*\n\n";
  }
  if (!global_figs.empty() && fs::exists(figdir / global_figs.front().file)) {
    md << "## All cases\n\n";
    for (const auto& f : global_figs)
      md << "![" << f.file << "](figures/" << f.file << ")\n\n*" << f.caption << "*\n\n";
  }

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
     << nna << " case(s) were not applicable (a method that does not address that ε², e.g. bang-bang at ε² > 0).\n\n";
  if (!notes.empty()) {
    md << "Figure notes: ";
    for (const auto& n : notes) md << n << " ";
    md << "\n\n";
  }

  // Provenance.
  md << "## Provenance\n\n";
  if (pv.is_object()) {
    md << "- commit `" << (pv["git_commit"].is_string() ? pv["git_commit"].get<std::string>() : "unknown") << "`"
       << (pv["git_dirty"].is_boolean() && pv["git_dirty"].get<bool>() ? " (tree dirty)" : "") << ", tebench "
       << pv.value("tebench_version", "?") << ", " << pv.value("build_type", "?") << " build, "
       << pv.value("compiler", "?") << ", flags `" << pv.value("cxx_flags", "?") << "`\n";
    if (pv.contains("versions")) {
      md << "- ";
      bool first = true;
      for (const auto& [k, v] : pv["versions"].items()) {
        md << (first ? "" : ", ") << k << " " << (v.is_string() ? v.get<std::string>() : v.dump());
        first = false;
      }
      md << "\n";
    }
    md << "- " << (pv["cpu"].is_string() ? pv["cpu"].get<std::string>() : "unknown CPU") << ", "
       << pv.value("cores", json(0)).dump() << " cores, " << pv.value("os", "") << "; "
       << pv.value("workers", json(0)).dump() << " worker process(es); " << pv.value("cases_run_this_time", json(0)).dump()
       << " case(s) run in " << fmt(pv.value("elapsed_s", NAN), 3) << " s, " << pv.value("cases_reused", json(0)).dump()
       << " reused from an earlier run\n";
    md << "- " << pv.value("date", "?") << ": `" << pv.value("command_line", "") << "`; sweep file `"
       << pv.value("sweep_file", "") << "` (its content is in provenance.json)\n";
    if (pv.contains("skipped_methods") && !pv["skipped_methods"].empty()) {
      md << "- methods of the sweep not in this build:";
      for (const auto& s : pv["skipped_methods"]) md << " " << s.get<std::string>() << ";";
      md << "\n";
    }
  } else {
    md << "provenance.json missing.\n";
  }
  writeFileAtomic((run.dir / "report.md").string(), md.str());
  log << "tebench: wrote " << (run.dir / "report.md").string()
      << (gp.available() ? " and figures/*.png" : " (no figures: gnuplot not found)") << "\n";
  std::string note;
  for (const auto& n : notes) note += (note.empty() ? "" : "\n") + n;
  return note;
}

}  // namespace tebench
