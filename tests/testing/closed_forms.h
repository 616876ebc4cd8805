// Closed-form solutions used as analytic anchors by the tests (derivations in
// docs/closed-forms.md).
#pragma once

#include <algorithm>
#include <cmath>

namespace tebench::closed_form {

// Rest-to-rest point mass m over distance D with |tau| <= F, no gravity, cost
// J = integral (1 + eps2 tau^2) dt.
struct PointMassOptimum {
  double motion_time;
  double cost;
  double energy;           // integral tau^2 dt
  double saturated_time;   // length of each saturated arc (0 in the unsaturated regime)
  bool saturated;
};

// eps2 = 0: bang-bang, T = 2 sqrt(m D / F).
inline double pointMassTimeOptimal(double m, double D, double F) { return 2.0 * std::sqrt(m * D / F); }

// eps2 = 0 with a speed limit |q'| <= v: accelerate at a = F/m, cruise at v, decelerate. The
// triangle's peak speed is sqrt(a D); below v it is the bang-bang T, else a trapezoid with
// T = D / v + v / a (docs/closed-forms.md). In the phase plane b = s'^2 = min(2 a s, v^2, 2 a (D - s)).
inline double pointMassTimeOptimalVelocityLimited(double m, double D, double F, double v) {
  const double a = F / m;
  if (v * v >= a * D) return 2.0 * std::sqrt(D / a);
  return D / v + v / a;
}
inline double pointMassVelocityLimitedB(double m, double D, double F, double v, double s) {
  const double a = F / m;
  return std::min({2.0 * a * s, v * v, 2.0 * a * (D - s)});
}

inline PointMassOptimum pointMassTimeEnergy(double m, double D, double F, double eps2) {
  PointMassOptimum r{};
  const double eF2 = eps2 * F * F;
  if (eF2 >= 1.0) {
    // Unsaturated: tau linear in t, T = sqrt(6 eps m D), J = 4T/3, peak |tau| = 1/eps <= F.
    const double eps = std::sqrt(eps2);
    r.motion_time = std::sqrt(6.0 * eps * m * D);
    r.energy = 12.0 * m * m * D * D / std::pow(r.motion_time, 3);
    r.cost = r.motion_time + eps2 * r.energy;
    r.saturated = false;
    return r;
  }
  // Saturated: tau = F on [0, t1], linear to -F over the middle 2w, -F on the last t1.
  // H = 0 at the bound start and the costate being linear give w / (t1 + w) = 2 eps2 F^2 / (1 + eps2 F^2).
  const double rr = 2.0 * eF2 / (1.0 + eF2);
  const double rho = rr / (1.0 - rr);  // w / t1
  const double t1 = std::sqrt(D * m / (2.0 * F * (0.5 + rho + rho * rho / 3.0)));
  const double w = rho * t1;
  r.motion_time = 2.0 * (t1 + w);
  r.energy = 2.0 * F * F * (t1 + w / 3.0);
  r.cost = r.motion_time + eps2 * r.energy;
  r.saturated_time = t1;
  r.saturated = true;
  return r;
}

}  // namespace tebench::closed_form
