// The final check of both transcriptions: the returned profile as the evaluator reads it.
#include <algorithm>
#include <cmath>

#include "methods/ipopt/nlp.h"

namespace tebench::ipopt_detail {

namespace {
double excess(double v, double lo, double hi) {
  if (v > hi) return (v - hi) / std::max(std::abs(hi), 1e-300);
  if (v < lo) return (lo - v) / std::max(std::abs(lo), 1e-300);
  return 0.0;
}
}  // namespace

LimitCheck checkLimits(const PathProblem& problem, const std::vector<double>& s,
                       const std::vector<double>& sdot, int sub, std::vector<double>* over_hi,
                       std::vector<double>* over_lo) {
  LimitCheck out;
  const int n = problem.dof();
  const size_t cells = s.size() > 1 ? (s.size() - 1) * static_cast<size_t>(n) : 0;
  if (over_hi) over_hi->assign(cells, 0.0);
  if (over_lo) over_lo->assign(cells, 0.0);
  const Limits& lim = problem.limits();
  const bool vel = lim.velocity_max.size() != 0;
  PathPoint p(n);
  PathWorkspace ws(n);
  VectorXd tau(n);
  for (size_t k = 0; k + 1 < s.size(); ++k) {
    const double ds = s[k + 1] - s[k];
    if (!(ds > 0.0)) continue;
    const double b0 = sdot[k] * sdot[k], b1 = sdot[k + 1] * sdot[k + 1];
    const double a = (b1 - b0) / (2.0 * ds);  // the interval's constant s''
    for (int j = 0; j <= sub; ++j) {
      const double w = static_cast<double>(j) / sub;
      const double sj = (j == sub) ? s[k + 1] : s[k] + w * ds;
      const double b = (1.0 - w) * b0 + w * b1;
      problem.evaluate(sj, p, ws);
      tau = PathProblem::torque(p, a, b);
      for (int i = 0; i < n; ++i) {
        const double e = excess(tau[i], lim.tau_min[i], lim.tau_max[i]);
        const size_t cell = k * static_cast<size_t>(n) + static_cast<size_t>(i);
        if (over_hi) (*over_hi)[cell] = std::max((*over_hi)[cell], tau[i] - lim.tau_max[i]);
        if (over_lo) (*over_lo)[cell] = std::max((*over_lo)[cell], lim.tau_min[i] - tau[i]);
        if (e > out.torque) out.torque = e, out.torque_s = sj, out.torque_joint = i;
        if (vel) {
          const double v = std::abs(p.dq[i]) * std::sqrt(std::max(b, 0.0));
          out.velocity = std::max(out.velocity, std::max(0.0, v - lim.velocity_max[i]) / lim.velocity_max[i]);
        }
      }
    }
  }
  return out;
}

}  // namespace tebench::ipopt_detail
