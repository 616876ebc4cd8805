// The spline transcription of the `nlopt` method (transcription.h, docs/method-nlopt.md).
#include "methods/nlopt/transcription.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace tebench::nlopt_detail {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Gauss-Legendre nodes and weights on [-1, 1] (Newton on P_n from the Chebyshev guesses).
void gaussLegendre(int n, std::vector<double>& x, std::vector<double>& w) {
  x.resize(n);
  w.resize(n);
  for (int i = 0; i < n; ++i) {
    double z = std::cos(kPi * (i + 0.75) / (n + 0.5));
    double dp = 1.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = z;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      if (n == 1) p0 = 1.0;
      dp = n * (z * p1 - p0) / (z * z - 1.0);
      const double dz = p1 / dp;
      z -= dz;
      if (std::abs(dz) < 1e-16) break;
    }
    x[i] = z;
    w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
  }
}

}  // namespace

CubicSpline::CubicSpline(double length, int intervals) : L_(intervals), sf_(length), h_(length / intervals) {
  if (intervals < 1) throw std::invalid_argument("CubicSpline: at least one knot interval");
  t_.assign(static_cast<size_t>(L_) + 7, 0.0);
  for (int i = 1; i < L_; ++i) t_[3 + i] = i * h_;
  for (int k = L_ + 3; k < L_ + 7; ++k) t_[k] = sf_;
}

void CubicSpline::basis(double s, int* first, std::array<double, 4>& N, std::array<double, 4>& dN) const {
  // Knot span i with t_i <= s < t_{i+1}, 3 <= i <= L + 2.
  int i = 3 + static_cast<int>(std::floor(s / h_));
  if (i < 3) i = 3;
  if (i > L_ + 2) i = L_ + 2;
  const double* t = t_.data();
  // Cox-de Boor (Piegl & Tiller, A2.2), keeping the degree-2 values for the derivatives.
  double left[4], right[4], Nj[4] = {1.0, 0.0, 0.0, 0.0}, N2[3] = {0.0, 0.0, 0.0};
  for (int j = 1; j <= 3; ++j) {
    left[j] = s - t[i + 1 - j];
    right[j] = t[i + j] - s;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      const double tmp = Nj[r] / (right[r + 1] + left[j - r]);
      Nj[r] = saved + right[r + 1] * tmp;
      saved = left[j - r] * tmp;
    }
    Nj[j] = saved;
    if (j == 2)
      for (int r = 0; r < 3; ++r) N2[r] = Nj[r];
  }
  *first = i - 3;
  for (int r = 0; r < 4; ++r) {
    N[r] = Nj[r];
    const int k = i - 3 + r;  // B_{k,3}' = 3 B_{k,2} / (t_{k+3} - t_k) - 3 B_{k+1,2} / (t_{k+4} - t_{k+1})
    double d = 0.0;
    if (r >= 1) d += 3.0 * N2[r - 1] / (t[k + 3] - t[k]);
    if (r <= 2) d -= 3.0 * N2[r] / (t[k + 4] - t[k + 1]);
    dN[r] = d;
  }
}

double CubicSpline::greville(int j) const {
  const int k = j + 1;  // full index
  return (t_[k + 1] + t_[k + 2] + t_[k + 3]) / 3.0;
}

SplineTranscription::SplineTranscription(const PathProblem& problem, int coefficients, int quadrature)
    : problem_(problem), spline_(problem.length(), coefficients - 1) {
  std::vector<double> gx, gw;
  gaussLegendre(quadrature, gx, gw);
  const int L = spline_.intervals();
  const double h = spline_.knotSpacing(), sf = problem.length();
  // Pieces [a, a + len]; kind +1: b ~ (s - a) at the left end, -1: b ~ (a + len - s) at the right
  // end (substitution s = a + len u^2, resp. s = a + len - len u^2, ds = 2 len u du), 0: regular.
  struct Piece {
    double a, len;
    int kind;
  };
  std::vector<Piece> pieces;
  if (L == 1) {
    pieces = {{0.0, 0.5 * sf, +1}, {0.5 * sf, 0.5 * sf, -1}};
  } else {
    pieces.push_back({0.0, h, +1});
    for (int l = 1; l < L - 1; ++l) pieces.push_back({l * h, h, 0});
    pieces.push_back({(L - 1) * h, sf - (L - 1) * h, -1});
  }
  for (const Piece& pc : pieces) {
    for (int q = 0; q < quadrature; ++q) {
      const double u = 0.5 * (1.0 + gx[q]);
      double s, w;
      if (pc.kind == 0) {
        s = pc.a + pc.len * u;
        w = 0.5 * gw[q] * pc.len;
      } else {
        w = 0.5 * gw[q] * 2.0 * pc.len * u;
        s = pc.kind > 0 ? pc.a + pc.len * u * u : pc.a + pc.len - pc.len * u * u;
      }
      SplinePoint p = pointAt(s);
      p.weight = w;
      quad_.push_back(std::move(p));
    }
  }
}

SplinePoint SplineTranscription::pointAt(double s) const {
  SplinePoint p;
  p.s = s;
  spline_.basis(s, &p.first, p.B, p.dB);
  PathPoint pp(problem_.dof());
  PathWorkspace ws(problem_.dof());
  problem_.evaluateValues(s, pp, ws);
  p.m = pp.m;
  p.c = pp.c;
  p.g = pp.g;
  p.b_max = std::numeric_limits<double>::infinity();
  const Limits& lim = problem_.limits();
  if (lim.velocity_max.size() != 0)
    for (int i = 0; i < problem_.dof(); ++i) {
      const double dq = std::abs(pp.dq[i]);
      if (dq > 0.0) p.b_max = std::min(p.b_max, std::pow(lim.velocity_max[i] / dq, 2));
    }
  return p;
}

double SplineTranscription::coefficient(const SplinePoint& p, int k, const double* y) const {
  const int full = p.first + k;
  if (full == 0 || full == spline_.intervals() + 2) return 0.0;  // fixed zero end values
  return b_ref_ * y[full - 1];
}

double SplineTranscription::b(const SplinePoint& p, const double* y) const {
  double v = 0.0;
  for (int k = 0; k < 4; ++k) v += p.B[k] * coefficient(p, k, y);
  return v;
}

double SplineTranscription::db(const SplinePoint& p, const double* y) const {
  double v = 0.0;
  for (int k = 0; k < 4; ++k) v += p.dB[k] * coefficient(p, k, y);
  return v;
}

double SplineTranscription::objective(const double* y, double* grad) const {
  const int K = numVariables(), last = spline_.intervals() + 2;
  if (grad)
    for (int j = 0; j < K; ++j) grad[j] = 0.0;
  double J = 0.0;
  for (const SplinePoint& p : quad_) {
    const double bb = b(p, y), d = db(p, y);
    if (!(bb > 0.0)) return std::numeric_limits<double>::infinity();
    const double rs = 1.0 / std::sqrt(bb);
    double tt = 0.0, tc = 0.0, tm = 0.0;
    for (int i = 0; i < p.m.size(); ++i) {
      const double tau = 0.5 * p.m[i] * d + p.c[i] * bb + p.g[i];
      tt += tau * tau;
      tc += tau * p.c[i];
      tm += tau * p.m[i];
    }
    const double L = 1.0 + eps2_ * tt;
    J += p.weight * L * rs;
    if (!grad) continue;
    // d/db [L / sqrt(b)] = -L / (2 b^{3/2}) + 2 eps2 (tau . c) / sqrt(b); d/db' = eps2 (tau . m) / sqrt(b).
    const double fb = p.weight * (-0.5 * L * rs / bb + 2.0 * eps2_ * tc * rs);
    const double fd = p.weight * eps2_ * tm * rs;
    for (int k = 0; k < 4; ++k) {
      const int full = p.first + k;
      if (full == 0 || full == last) continue;
      grad[full - 1] += b_ref_ * (fb * p.B[k] + fd * p.dB[k]);
    }
  }
  return J;
}

double SplineTranscription::motionTime(const double* y) const {
  double T = 0.0;
  for (const SplinePoint& p : quad_) T += p.weight / std::sqrt(b(p, y));
  return T;
}

void SplineTranscription::appendRows(const SplinePoint& p, LinearRows& rows) const {
  const int K = numVariables(), last = spline_.intervals() + 2, n = problem_.dof();
  rows.cols = K;
  const Limits& lim = problem_.limits();
  auto addRow = [&](const std::array<double, 4>& coef, double sign, double scale, double offset) {
    const size_t o = rows.A.size();
    rows.A.resize(o + static_cast<size_t>(K), 0.0);
    for (int k = 0; k < 4; ++k) {
      const int full = p.first + k;
      if (full == 0 || full == last) continue;
      rows.A[o + static_cast<size_t>(full - 1)] = sign * b_ref_ * coef[k] / scale;
    }
    rows.r.push_back(offset / scale);
  };
  for (int i = 0; i < n; ++i) {
    // tau_i = sum_k x_k (m_i B_k' / 2 + c_i B_k) + g_i
    std::array<double, 4> coef;
    for (int k = 0; k < 4; ++k) coef[k] = 0.5 * p.m[i] * p.dB[k] + p.c[i] * p.B[k];
    const double range = lim.tau_max[i] - lim.tau_min[i];
    addRow(coef, +1.0, range, p.g[i] - lim.tau_max[i]);
    addRow(coef, -1.0, range, lim.tau_min[i] - p.g[i]);
  }
  if (std::isfinite(p.b_max) && p.b_max > 0.0) addRow(p.B, +1.0, p.b_max, -p.b_max);
}

void SplineTranscription::violation(const SplinePoint& p, const double* y, double* torque, double* velocity) const {
  const double bb = b(p, y), d = db(p, y);
  const Limits& lim = problem_.limits();
  double vt = 0.0;
  for (int i = 0; i < problem_.dof(); ++i) {
    const double tau = 0.5 * p.m[i] * d + p.c[i] * bb + p.g[i];
    if (tau > lim.tau_max[i]) vt = std::max(vt, (tau - lim.tau_max[i]) / std::max(std::abs(lim.tau_max[i]), 1e-300));
    if (tau < lim.tau_min[i]) vt = std::max(vt, (lim.tau_min[i] - tau) / std::max(std::abs(lim.tau_min[i]), 1e-300));
  }
  *torque = vt;
  *velocity = (std::isfinite(p.b_max) && bb > p.b_max) ? std::sqrt(bb / p.b_max) - 1.0 : 0.0;
}

}  // namespace tebench::nlopt_detail
