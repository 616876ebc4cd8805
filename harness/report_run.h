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

// Dolan-More profiles and the figures' reference method: a case counts as solved by a method when
// its status is solved/acceptable and its cost is within this relative gap of the best cost for
// that (problem, eps2); a method that "converges" to a clearly worse answer is not credited.
inline constexpr double kProfileGapTol = 1e-2;

struct Run {
  std::filesystem::path dir;
  std::vector<nlohmann::json> recs;
  nlohmann::json prov;
  std::vector<std::string> problems, methods;       // in the order of the records
  std::map<std::string, std::vector<double>> eps2;  // per problem, sorted
  std::map<std::string, std::string> method_name;   // label -> registry name
  std::map<std::tuple<std::string, std::string, double>, const nlohmann::json*> index;

  const nlohmann::json* find(const std::string& p, const std::string& m, double e) const;
  bool solved(const std::string& p, const std::string& m, double e) const;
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
nlohmann::json readJson(const std::filesystem::path& file);  // null when missing or invalid
double median(std::vector<double> v);
// The eps2 > 0 of the list nearest `target` in log scale; NaN when there is none.
double nearestPositiveEps2(const std::vector<double>& eps2, double target);

struct Figure {
  std::string file, caption;
};

}  // namespace tebench
