// Closed-loop tracking: a controller follows a method's trajectory on the simulated robot
// (docs/tracking.md). The plant is the problem's own rigid-body model, optionally scaled (model
// error), optionally driven through a DC motor per joint; the controller samples the reference at
// a control rate with zero-order hold and saturates its commanded torque at the problem's limits.
// CVODE (methods/common/cvode_integrator.h) integrates the plant between control instants.
#pragma once

#include <Eigen/Dense>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "harness/evaluator.h"
#include "methods/common/solution.h"
#include "problems/path_problem.h"

namespace tebench {

// One joint's armature circuit L di/dt + R i + k_b G q' = v, joint torque G k_t i, |v| <= v_max.
struct MotorParams {
  double gear = 100.0;           // G, motor turns per joint turn (joint side = G x motor side)
  double torque_constant = 0.1;  // k_t [N·m/A]
  double emf_constant = 0.1;     // k_b [V·s/rad] (= k_t in SI units)
  double resistance = 1.0;       // R [Ω]
  double inductance = 1e-3;      // L [H] (electrical time constant L/R = 1 ms)
  double voltage_max = 0.0;      // [V]; 0: the sizing rule of docs/tracking.md (set from the reference)
};

enum class Controller {
  kPd,                 // tau = Kp e + Kd e'                                  (the paper's set-up)
  kPdComputedTorque,   // tau = M^(q) (qdd_r + w^2 e + 2 zeta w e') + h^(q, q') + g^(q)
  kPdFeedforward,      // tau = Kp e + Kd e' + tau_r(t), tau_r the reference torque
};
// "pd", "pd-ct", "pd-ff".
const char* toString(Controller c);
// Parses those names; throws InputError naming `field` and the value otherwise.
Controller parseController(const std::string& name, const std::string& field);

struct TrackingOptions {
  Controller controller = Controller::kPd;
  // Control rate [Hz]: the reference and the state are sampled at k / rate and the command held
  // until the next sample. 0: continuous control (the command is recomputed inside the plant's
  // right-hand side; for checks against continuous-time closed forms).
  double rate_hz = 1000.0;
  // Gains rule: joint i gets Kp_i = M_ii w^2, Kd_i = 2 zeta w M_ii, with M = M(q_r(0)) of the
  // nominal model (the reflected inertia at the start), so that each joint alone would be a
  // second-order loop of natural frequency w and damping zeta. pd-ct uses w, zeta directly.
  double natural_frequency = 2.0 * 3.14159265358979323846 * 10.0;  // w [rad/s] (10 Hz)
  double damping = 1.0;                                           // zeta (critical)
  // Model error: the plant's M, h and g are the nominal ones times this factor (every link's mass
  // and inertia scaled alike); the controller keeps the nominal model.
  double mass_scale = 1.0;
  bool saturate = true;  // clamp the commanded torque to [tau_min, tau_max] of the problem
  // Time simulated after the reference ends (holding its end point), for overshoot and settling.
  double tail_s = 0.2;
  double settling_tolerance = 1e-3;  // max_i |e_i| (joint units) for the settling time
  // The armature circuits; empty: ideal torque sources. One entry per joint, or one for all.
  std::vector<MotorParams> motors;
  // Integrator tolerances (CVODE Adams). Also the error measure's floor: see docs/tracking.md.
  double rtol = 1e-9, atol = 1e-11;
  // The reference's reading (sampleTrajectory's grid, EvalOptions::intervals).
  int reference_intervals = 4000;
  // Samples for the metrics and the CSV when rate_hz = 0 [Hz].
  double continuous_sample_hz = 1000.0;
};

// One simulated run, sampled at the control instants (and at the reference's end time T).
struct TrackingResult {
  bool valid = false;
  std::string error;  // why it could not be simulated
  TrackingMetrics metrics;
  double reference_time = 0.0;  // T of the reference
  std::vector<double> t;
  // Per sample, one vector of dof() values each.
  std::vector<Eigen::VectorXd> q, qdot, q_ref, qdot_ref, tau_cmd, tau_applied, tau_ref, current, voltage;
  // Tool point (robots with kinematics; else empty): error |p(q) - p(q_r)| [m], speeds [m/s].
  std::vector<double> tip_error, tip_speed, tip_speed_ref;
  // Integrals over [0, t] at each sample: work of the applied torques, copper loss.
  std::vector<double> work, copper_loss;
  Eigen::VectorXd kp, kd;  // the gains used
  std::vector<MotorParams> motors;  // as used (voltage limits resolved)
};

// Simulates the tracking of `solution` (a profile the evaluator accepts) on `problem`.
TrackingResult simulateTracking(const PathProblem& problem, const Solution& solution, const TrackingOptions& options);

// The simulated trajectory as CSV: t, then per joint q, qdot, q_ref, qdot_ref, tau_cmd,
// tau_applied, tau_ref (and current, voltage with motors), then tip_error_mm, tip_speed,
// tip_speed_ref with kinematics.
void writeTrackingCsv(const TrackingResult& result, std::ostream& out);

// The series the report draws, decimated to at most points + 1 samples: controller, t, and per
// joint tau_cmd and tau_ref (arrays of arrays), with kinematics tip_error_mm, tip_speed and
// tip_speed_ref.
nlohmann::json trackingRecord(const TrackingResult& result, const TrackingOptions& options, int points);

}  // namespace tebench
