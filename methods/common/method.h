// The interface every method family implements, and the description the registry keeps.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "methods/common/options.h"
#include "methods/common/solution.h"
#include "problems/path_problem.h"

namespace tebench {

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
  virtual std::vector<Solution> solveSweep(const PathProblem& problem, const std::vector<double>& eps2);
};

struct MethodInfo {
  std::string name;
  std::string summary;
  // The method family ("shooting", "dynamic-programming", "transcription", "phase-plane", ...):
  // report.md's claims about families of methods (harness/claims/) select methods by it.
  std::string family;
  std::vector<OptionDoc> options;
  // Builds a configured method; throws InputError on a bad or unknown option.
  std::function<std::unique_ptr<Method>(const OptionMap&)> make;
};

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
