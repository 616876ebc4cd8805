#include "harness/track_command.h"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <ostream>
#include <sstream>

#include "harness/metrics_table.h"
#include "harness/record.h"
#include "harness/registry.h"
#include "harness/solve_command.h"
#include "problems/input_error.h"
#include "problems/problem_file.h"

namespace tebench {

int runTrack(const TrackRequest& req, std::ostream& out) {
  const PathProblem problem = loadProblem(req.problem);
  const MethodInfo& info = findMethod(req.method);
  const double eps2 = parseEps2List({req.eps2}, "--eps2").front();
  TrackingOptions to = req.tracking;
  to.controller = parseController(req.controller, "--controller");
  if (req.motors) to.motors = {MotorParams{}};
  std::unique_ptr<Method> method = info.make(req.options);
  Solution sol;
  try {
    sol = method->solveSweep(problem, {eps2}).front();
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    sol = failedSolution(Status::kError, std::string("method threw: ") + e.what());
  }
  EvalOptions eo;
  eo.intervals = req.eval_intervals;
  Metrics m = hasProfile(sol.status) ? evaluate(problem, sol, eps2, eo) : Metrics{};
  out << problem.name() << ", " << info.name << ", eps2 = " << eps2 << ": " << toString(sol.status);
  if (!m.valid) {
    out << (m.error.empty() ? "" : " (evaluator: " + m.error + ")") << (sol.message.empty() ? "" : ": " + sol.message)
        << "\n";
    return 3;
  }
  out << ", T = " << std::setprecision(8) << m.motion_time << " s, cost " << m.cost << "\n";
  const TrackingResult tr = simulateTracking(problem, sol, to);
  if (!tr.valid) {
    out << "tracking failed: " << tr.error << "\n";
    return 3;
  }
  m.tracking = tr.metrics;
  std::ostringstream rate;
  if (to.rate_hz > 0.0)
    rate << to.rate_hz << " Hz";
  else
    rate << "continuous";
  out << "controller " << toString(to.controller) << ", rate " << rate.str() << ", w = "
      << to.natural_frequency << " rad/s, zeta = " << to.damping << ", mass scale " << to.mass_scale
      << (to.saturate ? ", saturated at the limits" : ", no saturation") << (to.motors.empty() ? "" : ", DC motors")
      << "\n  Kp =";
  for (int i = 0; i < problem.dof(); ++i) out << " " << std::setprecision(5) << tr.kp[i];
  out << ", Kd =";
  for (int i = 0; i < problem.dof(); ++i) out << " " << std::setprecision(5) << tr.kd[i];
  out << "\n";
  for (const ResultColumn& c : resultColumns()) {
    if (c.origin != ColumnOrigin::kTracking) continue;
    const double v = c.value(m, sol);
    if (!std::isfinite(v)) continue;
    out << "  " << std::left << std::setw(30) << c.name << std::setprecision(6) << v << " " << c.unit << "\n";
  }
  if (!req.csv.empty()) {
    std::ofstream f(req.csv);
    if (!f) throw InputError("--csv " + req.csv + ": cannot open for writing");
    writeTrackingCsv(tr, f);
    out << "wrote " << req.csv << " (" << tr.t.size() << " samples)\n";
  }
  return 0;
}

}  // namespace tebench
