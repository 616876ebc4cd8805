// The `nlopt` method's transcription, without NLopt headers (the tests check its derivatives):
// b(s) = s'^2 as a clamped cubic B-spline on K - 1 uniform knot intervals, zero at both ends,
// with K free coefficients; cost by Gauss-Legendre quadrature in s (the 1/sqrt(b) end
// singularities removed by s = h u^2); torque and velocity limits as linear inequality rows at
// sample points. See docs/method-nlopt.md.
#pragma once

#include <array>
#include <vector>

#include "problems/path_problem.h"

namespace tebench::nlopt_detail {

// Clamped cubic B-spline on [0, s_f] with `intervals` uniform knot intervals: intervals + 3 basis
// functions B_0 ... B_{intervals+2}; B_0 (1 at s = 0) and the last (1 at s_f) carry the fixed zero
// end values, the others are the free coefficients x_0 ... x_{K-1}, K = intervals + 1.
class CubicSpline {
 public:
  CubicSpline(double length, int intervals);
  int intervals() const { return L_; }
  int freeCoefficients() const { return L_ + 1; }
  double knotSpacing() const { return h_; }
  // The four basis functions nonzero at s: B_{first} ... B_{first+3} and their s-derivatives.
  // first is a full index (0 ... intervals + 2); free index = full index - 1.
  void basis(double s, int* first, std::array<double, 4>& value, std::array<double, 4>& slope) const;
  // Greville abscissa of free coefficient j (where coefficient j "sits").
  double greville(int j) const;

 private:
  int L_;
  double sf_, h_;
  std::vector<double> t_;  // knots, L + 7
};

// One point where the spline and the path are evaluated (quadrature node or constraint sample).
struct SplinePoint {
  double s = 0.0, weight = 0.0;  // weight: quadrature weight (ds, including the substitution)
  int first = 0;                 // full index of the first nonzero basis function
  std::array<double, 4> B{}, dB{};
  VectorXd m, c, g;
  double b_max = 0.0;  // velocity limit on b = s'^2 (+inf when none)
};

// Linear inequality rows A y + r + margin <= 0 in the scaled unknowns y (b coefficients =
// b_ref * y); margin (0 unless the solver leaves rows violated) tightens every row alike.
struct LinearRows {
  int cols = 0;
  double margin = 0.0;
  std::vector<double> A;  // row-major, rows() x cols
  std::vector<double> r;
  int rows() const { return static_cast<int>(r.size()); }
};

class SplineTranscription {
 public:
  // quadrature: Gauss-Legendre nodes per knot interval.
  SplineTranscription(const PathProblem& problem, int coefficients, int quadrature);

  int numVariables() const { return spline_.freeCoefficients(); }
  const CubicSpline& spline() const { return spline_; }
  double bRef() const { return b_ref_; }
  void setBRef(double b_ref) { b_ref_ = b_ref; }
  void setEps2(double eps2) { eps2_ = eps2; }

  // J(y) = integral (1 + eps2 |tau|^2) / sqrt(b) ds and, when grad is non-null, dJ/dy.
  double objective(const double* y, double* grad) const;
  // Motion time T(y) = integral ds / sqrt(b).
  double motionTime(const double* y) const;

  // The point at s (path coefficients, basis, velocity bound on b).
  SplinePoint pointAt(double s) const;
  // Appends the rows for the limits at p: per joint (tau_i - tau_max_i) / range_i <= 0 and
  // (tau_min_i - tau_i) / range_i <= 0, and with a velocity bound (b - b_max) / b_max <= 0.
  void appendRows(const SplinePoint& p, LinearRows& rows) const;

  // b and b' at p for scaled coefficients y.
  double b(const SplinePoint& p, const double* y) const;
  double db(const SplinePoint& p, const double* y) const;
  // Largest relative excess at p (as the evaluator measures it: over |limit|), torque and
  // velocity separately.
  void violation(const SplinePoint& p, const double* y, double* torque, double* velocity) const;

 private:
  double coefficient(const SplinePoint& p, int k, const double* y) const;
  const PathProblem& problem_;
  CubicSpline spline_;
  std::vector<SplinePoint> quad_;
  double eps2_ = 0.0;
  double b_ref_ = 1.0;
};

}  // namespace tebench::nlopt_detail
