// A run folder loaded for the report (harness/report.cpp): its records, indexed, and the helpers
// shared by the figures (report_figures.cpp), the tables (report_tables.cpp) and the claims
// (claims.cpp). Internal to the harness.
#pragma once

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <tuple>
#include <vector>

namespace tebench {

// The figures' reference method (rankMethods): a case counts as solved by a method when it is
// solved/acceptable, feasible, and its cost is within this relative gap of the best feasible cost
// for that (problem, eps2); a method that "converges" to a clearly worse answer is not credited.
inline constexpr double kProfileGapTol = 1e-2;
// The Dolan-More performance profile's accuracy: a method is credited with a case when it solved
// it feasibly with a gap of at most this (stated in the figure's caption). 1e-3 separates a
// converged answer from a coarse grid's (dp's default grid is ~1e-2 off on the catalogue).
inline constexpr double kPerfProfileAccuracy = 1e-3;

struct Run {
  std::filesystem::path dir;
  std::vector<nlohmann::json> recs;
  nlohmann::json prov;
  // The run's tolerance (provenance.json; the default for a run without one): loadRun resets every
  // record's "feasible" with it.
  double feasibility_tolerance = 0.0;
  std::vector<std::string> problems, methods;       // in the order of the records
  std::map<std::string, std::vector<double>> eps2;  // per problem, sorted
  std::map<std::string, std::string> method_name;   // label -> registry name
  std::map<std::tuple<std::string, std::string, double>, const nlohmann::json*> index;

  const nlohmann::json* find(const std::string& p, const std::string& m, double e) const;
  bool solved(const std::string& p, const std::string& m, double e) const;
  // Solved (as above) and feasible: the cases a ranking counts.
  bool feasiblySolved(const std::string& p, const std::string& m, double e) const;
  nlohmann::json profile(const nlohmann::json& r) const;  // the case's profile file, or null
  nlohmann::json mvc(const std::string& p) const;         // the problem's MVC file, or null
};

Run loadRun(const std::string& dir);

// The methods whose profiles the figures and claims show for a problem, best first: the most
// cases solved within kProfileGapTol of the best, then the smallest total gap.
std::vector<std::string> rankMethods(const Run& run, const std::string& problem);

// A number column of a record (NaN when absent or null). The key must be a column of
// harness/metrics_table.h (std::logic_error otherwise).
double num(const nlohmann::json& record, const std::string& column);
std::string fmt(double x, int prec = 4);  // "–" when not finite
std::string eps2Label(double e);
std::vector<double> numbers(const nlohmann::json& array);  // non-numbers become NaN
// j[key] for a json that may not be an object or may lack the key (then a null json). Reading
// files written by other runs, never use const operator[]: a missing key is undefined behaviour.
const nlohmann::json& field(const nlohmann::json& j, const std::string& key);
nlohmann::json readJson(const std::filesystem::path& file);  // null when missing or invalid
double median(std::vector<double> v);
// The eps2 > 0 of the list nearest `target` in log scale; NaN when there is none.
double nearestPositiveEps2(const std::vector<double>& eps2, double target);

struct Figure {
  std::string file, caption;
};

}  // namespace tebench
