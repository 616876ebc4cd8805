// The interface every method family implements, and the description the registry keeps.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "methods/common/capabilities.h"
#include "methods/common/options.h"
#include "methods/common/solution.h"
#include "problems/path_problem.h"

namespace tebench {

// Told each solution of a sweep as soon as it is final (index: its position in the eps2 list),
// before the sweep returns them all; lets a caller show progress. Never timed with the solve.
using SolutionObserver = std::function<void(size_t index, const Solution& solution)>;

class Method {
 public:
  virtual ~Method() = default;
  virtual std::string name() const = 0;

  // Solves the problem for one eps2 >= 0. Algorithmic failures are statuses; a method may throw
  // only for caller mistakes (InputError). solve_time_s is set by the method or, if left NaN,
  // by the caller who timed the call.
  virtual Solution solve(const PathProblem& problem, double eps2) = 0;

  // Solves for each eps2 in the order given. The default solves each independently and times
  // each call; methods with warm starts (Ipopt, shooting continuation) override it and must set
  // solve_time_s of every solution themselves.
  // Every override calls notify(k, solution) once per eps2 as each solution becomes final.
  virtual std::vector<Solution> solveSweep(const PathProblem& problem, const std::vector<double>& eps2);

  // The observer solveSweep notifies (empty: none).
  void setObserver(SolutionObserver observer) { observer_ = std::move(observer); }
  void notify(size_t index, const Solution& solution) const {
    if (observer_) observer_(index, solution);
  }
  const SolutionObserver& observer() const { return observer_; }

 private:
  SolutionObserver observer_;
};

struct MethodInfo {
  std::string name;
  std::string summary;
  MethodKind kind = MethodKind::kDirectTranscription;
  Capabilities capabilities;  // what it addresses (methods/common/capabilities.h)
  std::vector<OptionDoc> options;
  // Builds a configured method; throws InputError on a bad or unknown option.
  std::function<std::unique_ptr<Method>(const OptionMap&)> make;
};

// "" when the method applies to the problem at eps2, else why not (explainNotApplicable).
std::string explainNotApplicable(const MethodInfo& info, const ProblemAttributes& a, double eps2);
std::string explainNotApplicable(const MethodInfo& info, const PathProblem& problem, double eps2);

// A Solution with the given status and message (and nothing else).
Solution failedSolution(Status status, std::string message);

// Wall-clock seconds since construction (steady clock).
class Stopwatch {
 public:
  Stopwatch();
  double seconds() const;

 private:
  long long start_ns_;
};

}  // namespace tebench
