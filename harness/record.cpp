#include "harness/record.h"

#include <cmath>

namespace tebench {

nlohmann::json numberOrNull(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }

nlohmann::json caseRecord(const std::string& problem, const std::string& method, double eps2,
                          const Solution& sol, const Metrics& m) {
  nlohmann::json j;
  j["problem"] = problem;
  j["method"] = method;
  j["eps2"] = eps2;
  std::string status = toString(sol.status);
  std::string message = sol.message;
  if (hasProfile(sol.status) && !m.valid) {
    // The method claimed success but its profile cannot be measured: that is an error.
    status = "error";
    message = "evaluator rejected the profile: " + m.error + (message.empty() ? "" : "; " + message);
  }
  j["status"] = status;
  j["message"] = message;
  j["motion_time"] = numberOrNull(m.motion_time);
  j["cost"] = numberOrNull(m.cost);
  j["energy"] = numberOrNull(m.energy);
  j["peak_torque"] = numberOrNull(m.peak_torque);
  j["rms_torque"] = numberOrNull(m.rms_torque);
  j["max_torque_violation"] = numberOrNull(m.max_torque_violation);
  j["max_velocity_violation"] = numberOrNull(m.max_velocity_violation);
  j["start_speed"] = numberOrNull(m.start_speed);
  j["end_speed"] = numberOrNull(m.end_speed);
  j["tau_dot_sq_integral"] = numberOrNull(m.tau_dot_sq_integral);
  j["peak_tau_dot"] = numberOrNull(m.peak_tau_dot);
  j["torque_total_variation"] = numberOrNull(m.torque_total_variation);
  j["solve_time_s"] = numberOrNull(sol.solve_time_s);
  j["iterations"] = sol.iterations;
  j["method_motion_time"] = numberOrNull(sol.motion_time);
  j["method_cost"] = numberOrNull(sol.cost);
  nlohmann::json d = nlohmann::json::object();
  for (const auto& [k, v] : sol.details.numbers) d[k] = numberOrNull(v);
  for (const auto& [k, v] : sol.details.text) d[k] = v;
  j["details"] = d;
  return j;
}

}  // namespace tebench
