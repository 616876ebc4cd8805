#include "methods/common/capabilities.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace tebench {

const char* toString(MethodKind k) {
  switch (k) {
    case MethodKind::kTimeOptimalIntegrator: return "time_optimal_integrator";
    case MethodKind::kDirectTranscription: return "direct_transcription";
    case MethodKind::kIndirectShooting: return "indirect_shooting";
    case MethodKind::kDynamicProgramming: return "dynamic_programming";
    case MethodKind::kReachabilityAnalysis: return "reachability_analysis";
    case MethodKind::kClosedForm: return "closed_form";
  }
  return "unknown";
}

namespace {

std::string num(double x) {
  std::ostringstream os;
  os << x;
  return os.str();
}

}  // namespace

ProblemAttributes attributesOf(const PathProblem& problem, int samples) {
  ProblemAttributes a;
  a.problem = problem.name();
  a.dof = problem.dof();
  const Limits& lim = problem.limits();
  a.velocity_limits = lim.velocity_max.size() != 0;
  a.zero_inertia_points = problem.zeroInertiaPoints();
  a.max_limit_asymmetry = (lim.tau_min + lim.tau_max).cwiseAbs().maxCoeff();
  const double max_limit = std::max(lim.tau_min.cwiseAbs().maxCoeff(), lim.tau_max.cwiseAbs().maxCoeff());

  const int n = problem.dof();
  PathPoint p(n), p0(n);
  PathWorkspace ws(n);
  problem.evaluateValues(0.0, p0, ws);  // m, c, g only
  double max_m = 0.0;
  a.min_inertia = p0.m.minCoeff();
  for (int k = 0; k <= samples; ++k) {
    problem.evaluateValues(problem.length() * k / samples, p, ws);
    max_m = std::max(max_m, p.m.cwiseAbs().maxCoeff());
    a.min_inertia = std::min(a.min_inertia, p.m.minCoeff());
    a.max_inertia_change = std::max(a.max_inertia_change, (p.m - p0.m).cwiseAbs().maxCoeff());
    a.max_abs_gravity = std::max(a.max_abs_gravity, p.g.cwiseAbs().maxCoeff());
    a.max_abs_velocity_product = std::max(a.max_abs_velocity_product, p.c.cwiseAbs().maxCoeff());
  }
  a.scale = max_m + max_limit;
  return a;
}

std::string explainNotApplicable(const std::string& method, const Capabilities& caps, const ProblemAttributes& a,
                                 double eps2) {
  std::vector<std::string> why;
  if (eps2 == 0.0 && !caps.eps2_zero)
    why.push_back("eps2 = 0 (" + method + " addresses eps2 > 0 only; the time-optimal problem is bang-bang)");
  if (eps2 > 0.0 && !caps.eps2_positive)
    why.push_back("eps2 = " + num(eps2) + " > 0 (" + method + " addresses the time-optimal problem, eps2 = 0, only)");
  if (caps.max_dof > 0 && a.dof > caps.max_dof)
    why.push_back("joints = " + std::to_string(a.dof) + " (" + method + " handles at most " +
                  std::to_string(caps.max_dof) + ")");
  if (a.velocity_limits && !caps.velocity_limits)
    why.push_back("velocity_limits = yes (" + method + " handles torque limits only, not joint-velocity limits)");
  if (!a.zero_inertia_points.empty() && !caps.zero_inertia_points)
    why.push_back("zero_inertia_points = " + std::to_string(a.zero_inertia_points.size()) + ", the first at s = " +
                  num(a.zero_inertia_points.front()) + " (some m_i(s) = 0, where the bounds on s'' are singular; " +
                  method + " assumes none)");
  if (a.hasGravity() && !caps.gravity)
    why.push_back("gravity: max |g(s)| = " + num(a.max_abs_gravity) + " (" + method + " needs g = 0)");
  if (a.hasVelocityProduct() && !caps.velocity_products)
    why.push_back("velocity_products: max |c(s)| = " + num(a.max_abs_velocity_product) + " (" + method +
                  " needs c = 0)");
  if (!a.constantPositiveInertia() && !caps.varying_inertia)
    why.push_back("inertia: m(s) changes by " + num(a.max_inertia_change) + ", min m_i(s) = " + num(a.min_inertia) +
                  " (" + method + " needs a constant m > 0)");
  if (a.asymmetricLimits() && !caps.asymmetric_limits)
    why.push_back("asymmetric_limits: max |tau_min + tau_max| = " + num(a.max_limit_asymmetry) + " (" + method +
                  " needs tau_min = -tau_max)");
  if (why.empty()) return "";
  std::string out = method + " does not apply to problem '" + a.problem + "' at eps2 = " + num(eps2) + ": ";
  for (size_t i = 0; i < why.size(); ++i) out += (i ? "; " : "") + why[i];
  return out;
}

std::string describe(const Capabilities& caps) {
  std::string out = caps.eps2_zero && caps.eps2_positive ? "eps2 >= 0"
                    : caps.eps2_zero                     ? "eps2 = 0 only"
                    : caps.eps2_positive                 ? "eps2 > 0 only"
                                                         : "no eps2";
  out += caps.max_dof > 0 ? ", at most " + std::to_string(caps.max_dof) + " joint(s)" : ", any number of joints";
  std::vector<std::string> no;
  if (!caps.velocity_limits) no.push_back("velocity limits");
  if (!caps.zero_inertia_points) no.push_back("zero-inertia points");
  if (!caps.gravity) no.push_back("gravity");
  if (!caps.velocity_products) no.push_back("velocity products c(s)");
  if (!caps.varying_inertia) no.push_back("varying inertia m(s)");
  if (!caps.asymmetric_limits) no.push_back("asymmetric torque limits");
  if (!no.empty()) {
    out += "; not handled:";
    for (size_t i = 0; i < no.size(); ++i) out += (i ? ", " : " ") + no[i];
  }
  return out;
}

}  // namespace tebench
