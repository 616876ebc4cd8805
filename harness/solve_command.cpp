#include "harness/solve_command.h"

#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <ostream>
#include <sstream>

#include "harness/evaluator.h"
#include "harness/record.h"
#include "harness/registry.h"
#include "problems/input_file.h"
#include "problems/problem_file.h"

namespace tebench {

std::vector<double> parseEps2List(const std::vector<std::string>& values, const std::string& field) {
  std::vector<double> out;
  for (const std::string& v : values) {
    double x = 0.0;
    if (!parseStrictNumber(v, &x))
      throw InputError(field + " = '" + shortText(v) +
                       "': expected a finite number in JSON's notation within double's normal range");
    if (x < 0.0) throw InputError(field + " = '" + v + "': eps^2 must be >= 0");
    out.push_back(x);
  }
  if (out.empty()) throw InputError(field + ": no eps^2 value given");
  return out;
}

namespace {

std::string fmt(double x, int prec = 6) {
  if (!std::isfinite(x)) return "-";
  std::ostringstream os;
  os << std::setprecision(prec) << x;
  return os.str();
}

}  // namespace

int runSolve(const SolveRequest& req, std::ostream& out) {
  const PathProblem problem = loadProblem(req.problem);
  const MethodInfo& info = findMethod(req.method);
  const std::vector<double> eps2 = req.eps2.empty() ? problem.defaultEps2() : parseEps2List(req.eps2, "--eps2");
  if (eps2.empty()) throw InputError(req.problem + ": no --eps2 given and the problem lists none");
  for (double e : eps2) checkEps2Range(problem, e, "--eps2");
  std::unique_ptr<Method> method = info.make(req.options);
  EvalOptions eo;
  eo.intervals = req.eval_intervals;

  std::vector<Solution> sols;
  try {
    sols = method->solveSweep(problem, eps2);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    sols.assign(eps2.size(), failedSolution(Status::kError, std::string("method threw: ") + e.what()));
  }

  int code = 0;
  if (!req.json) {
    out << std::left << std::setw(16) << "method" << std::setw(10) << "eps2" << std::setw(18) << "status"
        << std::setw(13) << "time [s]" << std::setw(13) << "cost" << std::setw(13) << "energy" << std::setw(12)
        << "viol" << std::setw(10) << "feasible" << std::setw(11) << "solve [s]"
        << "\n";
  }
  for (size_t k = 0; k < eps2.size(); ++k) {
    const Solution& sol = sols[k];
    const Metrics m = hasProfile(sol.status) ? evaluate(problem, sol, eps2[k], eo) : Metrics{};
    const nlohmann::json rec = caseRecord(problem.name(), info.name, eps2[k], sol, m, req.feasibility_tolerance);
    const std::string status = rec["status"];
    if (status != "solved" && status != "acceptable" && status != "not_applicable") code = 3;
    if (req.json) {
      nlohmann::json full = rec;
      if (req.profile_points > 0 && m.valid) full["profile"] = profileRecord(problem, sol, req.profile_points);
      out << full.dump() << std::endl;  // flushed: the sweep runner reads records as they come
    } else {
      out << std::left << std::setw(16) << info.name << std::setw(10) << fmt(eps2[k], 3) << std::setw(18) << status
          << std::setw(13) << fmt(m.motion_time, 8) << std::setw(13) << fmt(m.cost, 8) << std::setw(13)
          << fmt(m.energy, 7) << std::setw(12) << fmt(m.max_torque_violation, 2) << std::setw(10)
          << (rec["feasible"].is_boolean() ? (rec["feasible"].get<bool>() ? "yes" : "NO") : "-") << std::setw(11)
          << fmt(sol.solve_time_s, 3) << "\n";
      if (status != "solved" && status != "acceptable" && !rec["message"].get<std::string>().empty())
        out << "    " << rec["message"].get<std::string>() << "\n";
    }
  }
  return code;
}

int runList(std::ostream& out) {
  out << "Problems (catalogue " << catalogueDir() << "):\n";
  for (const auto& n : catalogueNames()) {
    try {
      const PathProblem p = loadProblem(n);
      out << "  " << std::left << std::setw(18) << n << p.robot().type() << ", " << p.dof() << " joint(s), path "
          << p.path().type() << ", s_f = " << p.length() << "\n";
    } catch (const InputError& e) {
      out << "  " << std::left << std::setw(18) << n << "INVALID: " << e.what() << "\n";
    }
  }
  out << "Methods:\n";
  for (const auto& m : methodRegistry()) {
    out << "  " << std::left << std::setw(18) << m.name << m.summary << "\n";
    out << "      " << toString(m.kind) << "; " << describe(m.capabilities) << "\n";
    for (const auto& o : m.options)
      out << "      " << std::left << std::setw(20) << (o.name + "=" + o.default_value + " ") << o.help << "\n";
  }
  return 0;
}

int runCheck(const std::string& file, std::ostream& out) {
  const PathProblem p = loadProblemFile(file);
  out << file << ": ok: problem '" << p.name() << "', robot " << p.robot().type() << " (" << p.dof()
      << " joints), path " << p.path().type() << " with s_f = " << p.length() << " " << p.path().parameterUnit()
      << " (" << p.path().parameterMeaning() << "; " << p.path().breakpoints().size() << " breakpoint(s))";
  const auto zi = p.zeroInertiaPoints();
  out << ", " << zi.size() << " zero-inertia point(s)";
  out << ", s'_max(0) = " << p.mvc(0.0) << "\n";
  // Which methods apply (their declared capabilities), at eps2 = 0 and at eps2 > 0.
  const ProblemAttributes a = attributesOf(p);
  for (const auto& m : methodRegistry()) {
    for (double e : {0.0, 1.0}) {
      const std::string why = explainNotApplicable(m, a, e);
      if (!why.empty()) out << "  " << why << "\n";
    }
  }
  return 0;
}

}  // namespace tebench
