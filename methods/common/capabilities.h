// What a method addresses, declared once (Drake's ProgramAttributes / SolverInterface pattern):
// each method states the problem attributes it handles; a problem's attributes are computed once;
// explainNotApplicable names the attributes a method does not handle. The methods' own
// not_applicable checks, the harness (threads rule, time limits), the tests and `tebench list`
// all read the same declaration.
#pragma once

#include <string>
#include <vector>

#include "problems/path_problem.h"

namespace tebench {

// The method family, for whoever needs to pick one by kind (e.g. the report's time-optimal
// reference) without matching method names.
enum class MethodKind {
  kTimeOptimalIntegrator,  // phase-plane integration of the eps2 = 0 problem (bang-bang arcs)
  kDirectTranscription,    // discretise, then solve a nonlinear program
  kIndirectShooting,       // Pontryagin's necessary conditions, shooting on the costates
  kDynamicProgramming,     // backward recursion over a phase-plane grid
  kReachabilityAnalysis,   // time-optimal by controllable sets on an s grid (TOPP-RA)
  kClosedForm,             // an analytic solution (test methods)
};
// "time_optimal_integrator", "direct_transcription", "indirect_shooting", "dynamic_programming",
// "reachability_analysis", "closed_form".
const char* toString(MethodKind k);

// The attributes of one problem that decide which methods apply. Computed by sampling the
// path once (attributesOf); the values are kept so that an explanation can quote them.
struct ProblemAttributes {
  std::string problem;  // its name
  int dof = 0;
  bool velocity_limits = false;             // some joint-velocity limit is given
  std::vector<double> zero_inertia_points;  // PathProblem::zeroInertiaPoints()
  // Largest |g_i(s)| and |c_i(s)| over the samples, and the largest change of m_i(s) from m_i(0).
  double max_abs_gravity = 0.0;
  double max_abs_velocity_product = 0.0;
  double max_inertia_change = 0.0;
  double min_inertia = 0.0;           // smallest m_i(s) over the samples (signed)
  double max_limit_asymmetry = 0.0;   // max_i |tau_min_i + tau_max_i|
  double scale = 1.0;                 // max |m| + max |tau limit|: what "zero" is relative to

  // Relative size under which a quantity counts as zero: kZeroRelTol * scale.
  static constexpr double kZeroRelTol = 1e-12;
  bool hasGravity() const { return max_abs_gravity > kZeroRelTol * scale; }
  bool hasVelocityProduct() const { return max_abs_velocity_product > kZeroRelTol * scale; }
  // m(s) constant along the path with every m_i > 0 (a point mass driven forward).
  bool constantPositiveInertia() const { return max_inertia_change <= kZeroRelTol * scale && min_inertia > 0.0; }
  bool asymmetricLimits() const { return max_limit_asymmetry > kZeroRelTol * scale; }
};

// Samples `samples` + 1 points of the path (plus the zero-inertia scan). Cheap next to any solve;
// compute it once per problem and pass it on.
ProblemAttributes attributesOf(const PathProblem& problem, int samples = 2000);

// What a method handles. The defaults are "handles everything"; a method declares what it does
// not.
struct Capabilities {
  bool eps2_zero = true;                // addresses eps2 = 0 (the time-optimal problem)
  bool eps2_positive = true;            // addresses eps2 > 0
  int max_dof = 0;                      // largest number of joints; 0: any number
  bool velocity_limits = true;          // joint-velocity limits (a state constraint on s')
  bool zero_inertia_points = true;      // points where some m_i(s) = 0 (singular s'' bounds)
  bool gravity = true;                  // g(s) != 0
  bool velocity_products = true;        // c(s) != 0
  bool varying_inertia = true;          // m(s) not a positive constant
  bool asymmetric_limits = true;        // tau_min != -tau_max
  // Options the harness sets: the method's own worker threads (set to 1 when several worker
  // processes share the cores) and its own wall-clock limit (set a little below the harness's).
  // "" when the method has none.
  std::string threads_option;
  std::string time_limit_option;
};

// "" when the method applies to the problem at eps2; otherwise every unsatisfied attribute, each
// naming the attribute and the problem's value, e.g.
//   "pmp does not apply to problem 'x' at eps2 = 0: eps2 = 0 (it addresses eps2 > 0 only)".
std::string explainNotApplicable(const std::string& method, const Capabilities& caps, const ProblemAttributes& a,
                                 double eps2);
// The capability set in words, for `tebench list`: e.g. "eps2 = 0 only; not: velocity limits".
std::string describe(const Capabilities& caps);

}  // namespace tebench
