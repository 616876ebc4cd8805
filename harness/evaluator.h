// The one evaluator: turns any method's phase-plane profile into the metrics every comparison
// uses, on a grid that does not depend on the method. Methods report what they claim; this
// reports what was measured.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "methods/common/solution.h"
#include "problems/path_problem.h"

namespace tebench {

struct EvalOptions {
  // Sub-sampling: each interval [s_k, s_k+1] of the method's profile is split into
  // ceil(intervals (s_k+1 - s_k) / s_f) equal pieces (pieces next to a small s' are halved
  // further). The profile is read as the method declares (Solution::ProfileKind): b = s'^2
  // linear in s (time exact: 2 ds / (sqrt(b_k) + sqrt(b_k+1))) or the cubic Hermite interpolant
  // with b' = 2 s'' (time by 10-point Gauss-Legendre of ds / sqrt(b), with s - s_end ~ u^2 at a
  // rest end). Torques, energy and violations at 5 Gauss-Legendre nodes and both ends of every
  // piece, with s'' = b'/2 of the reading. No allocation per piece.
  int intervals = 4000;
  // Also measure at 2 x intervals and report the change as Metrics::eval_error_estimate.
  bool estimate_error = true;
};

// Closed-loop tracking of the profile by a simulated controller (harness/tracking.h,
// docs/tracking.md): all NaN unless tracking was requested. Errors are sampled at the control
// instants, over the motion and the tail after it.
struct TrackingMetrics {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double peak_joint_error = kNaN;  // max over samples and i of |q_r,i - q_i| (joint units)
  double rms_joint_error = kNaN;   // sqrt(mean over samples of |q_r - q|^2)
  double peak_tip_error_mm = kNaN;  // max |p(q_r) - p(q)| of the tool point [mm] (robots with kinematics)
  double rms_tip_error_mm = kNaN;
  double final_joint_error = kNaN;  // max_i |e_i| at the reference's end T
  double final_tip_error_mm = kNaN;
  double settling_time = kNaN;  // time after T until max_i |e_i| stays below the tolerance (NaN: never)
  double peak_command_torque = kNaN;  // max |commanded torque| (after saturation)
  double saturated_time = kNaN;       // time during which some command was clamped
  double peak_current = kNaN, peak_voltage = kNaN, copper_loss = kNaN;  // with motors
};

struct Metrics {
  bool valid = false;
  std::string error;  // why the profile could not be measured
  double motion_time = kNaN;
  double cost = kNaN;         // J = T + eps2 * energy
  double energy = kNaN;       // integral of tau^T tau dt
  double peak_torque = kNaN;  // max_i,t |tau_i|
  double rms_torque = kNaN;   // sqrt(energy / T)
  // max over t and i of PathProblem::torqueViolation (excess relative to the violated limit; 0 when feasible)
  double max_torque_violation = kNaN;
  double max_velocity_violation = kNaN;  // same, for joint velocity limits (0 when none)
  double start_speed = kNaN, end_speed = kNaN;  // s' at s = 0 and s = s_f
  // Smoothness, from torques at the grid nodes (s'' at a node: mean of its two intervals):
  double tau_dot_sq_integral = kNaN;     // sum |dtau|^2 / dt  ~ integral |tau_dot|^2 dt
  double peak_tau_dot = kNaN;            // max |dtau| / dt
  double torque_total_variation = kNaN;  // sum_k sum_i |dtau_i|
  // Torque jumps make the first two grow without bound as the grid is refined (they are infinite
  // for bang-bang); total variation converges.
  // The evaluator's own numerical error (dimensionless): the larger relative change of motion
  // time and cost from intervals to 2 x intervals (an estimate of the error at intervals, the
  // quadrature converging at high order). It does not cover how well the method's samples
  // describe its trajectory, which is the method's accuracy.
  double eval_error_estimate = kNaN;
  TrackingMetrics tracking;
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
};

// Node-wise samples of the read trajectory at the pieces' ends (for figures and tests); s'' at a
// node is the mean of its two sides.
struct Trajectory {
  std::vector<double> t, s, sdot, sddot;
  std::vector<std::vector<double>> tau;  // tau[k][i]
};

Metrics evaluate(const PathProblem& problem, const Solution& solution, double eps2,
                 const EvalOptions& options = {});
// Checks a profile's shape (sizes, ends at 0 and s_f, increasing s, finite s' >= 0); returns ""
// when it is fine, else the reason.
std::string checkProfile(const PathProblem& problem, const Solution& solution);
// The resampled trajectory at the evaluation grid's nodes. Requires a valid profile.
Trajectory sampleTrajectory(const PathProblem& problem, const Solution& solution,
                            const EvalOptions& options = {});

// The read profile at given times: the same pieces and the same time law as evaluate() (so the
// last time is Metrics::motion_time of the same intervals), inverted within each piece.
struct PhaseState {
  double t, s, sdot, sddot;
};
// times must be increasing and in [0, T] (T: the profile's motion time; a time beyond T gives
// the end state). s'' is the reading's b'/2 at s; at a piece boundary, that of the piece on the
// left (the first piece at t = 0). Returns the empty vector when the profile cannot be read
// (checkProfile or evaluate says why).
std::vector<PhaseState> sampleAtTimes(const PathProblem& problem, const Solution& solution,
                                      const std::vector<double>& times, const EvalOptions& options = {});
// The motion time of the read profile on the evaluator's grid (NaN when it cannot be read).
double readMotionTime(const PathProblem& problem, const Solution& solution, const EvalOptions& options = {});

}  // namespace tebench
