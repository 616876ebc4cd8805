#include "methods/common/method.h"

#include <chrono>
#include <cmath>

namespace tebench {

const char* toString(Status s) {
  switch (s) {
    case Status::kSolved: return "solved";
    case Status::kAcceptable: return "acceptable";
    case Status::kNotApplicable: return "not_applicable";
    case Status::kIterationLimit: return "iteration_limit";
    case Status::kTimeLimit: return "time_limit";
    case Status::kInfeasible: return "infeasible";
    case Status::kNumericalFailure: return "numerical_failure";
    case Status::kError: return "error";
  }
  return "error";
}

std::vector<Solution> Method::solveSweep(const PathProblem& problem, const std::vector<double>& eps2) {
  std::vector<Solution> out;
  out.reserve(eps2.size());
  for (double e : eps2) {
    Stopwatch w;
    out.push_back(solve(problem, e));
    if (std::isnan(out.back().solve_time_s)) out.back().solve_time_s = w.seconds();
    notify(out.size() - 1, out.back());
  }
  return out;
}

std::string explainNotApplicable(const MethodInfo& info, const ProblemAttributes& a, double eps2) {
  return explainNotApplicable(info.name, info.capabilities, a, eps2);
}

std::string explainNotApplicable(const MethodInfo& info, const PathProblem& problem, double eps2) {
  return explainNotApplicable(info, attributesOf(problem), eps2);
}

Solution failedSolution(Status status, std::string message) {
  Solution s;
  s.status = status;
  s.message = std::move(message);
  return s;
}

Stopwatch::Stopwatch()
    : start_ns_(std::chrono::duration_cast<std::chrono::nanoseconds>(
                    std::chrono::steady_clock::now().time_since_epoch()).count()) {}

double Stopwatch::seconds() const {
  const long long now = std::chrono::duration_cast<std::chrono::nanoseconds>(
                            std::chrono::steady_clock::now().time_since_epoch()).count();
  return 1e-9 * static_cast<double>(now - start_ns_);
}

}  // namespace tebench
