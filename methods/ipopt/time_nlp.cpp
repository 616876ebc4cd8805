// The time-domain Hermite-Simpson transcription; see nlp.h and docs/method-ipopt.md.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "methods/ipopt/nlp.h"

namespace tebench::ipopt_detail {

namespace {
constexpr double kInf = 2e19;  // beyond Ipopt's nlp_upper_bound_inf (1e19): no bound
// Bounds on T relative to the initial guess: wide enough never to bind at an optimum.
constexpr double kTimeRangeLo = 1e-3, kTimeRangeHi = 1e3;
// Points' entries in the Hessian (lower triangle): ss, vs, us, vv, uv, uu, Ts, Tv, Tu.
constexpr int kHessPerPoint = 9;
// How far outside [0, s_f] (relative to s_f) s may be evaluated (finite-difference checks only).
constexpr double kOutsideMarginRel = 1e-4;
}  // namespace

namespace {
std::vector<double> uniformFractions(int segments) {
  return std::vector<double>(static_cast<size_t>(std::max(segments, 1)), 1.0 / std::max(segments, 1));
}
}  // namespace

TimeNlp::TimeNlp(const PathProblem& problem, int segments) : TimeNlp(problem, uniformFractions(segments)) {}

TimeNlp::TimeNlp(const PathProblem& problem, std::vector<double> fractions)
    : problem_(problem),
      N_(static_cast<int>(fractions.size())),
      n_(problem.dof()),
      P_(2 * N_ + 1),
      sf_(problem.length()),
      a_safe_(safeAcceleration(problem, 1000)),
      tau_min_(problem.limits().tau_min),
      tau_max_(problem.limits().tau_max),
      margin_hi_(static_cast<size_t>(P_) * n_, 0.0),
      margin_lo_(static_cast<size_t>(P_) * n_, 0.0),
      x_cache_(3 * P_ + 1, 0.0),
      M_(n_, P_), C_(n_, P_), G_(n_, P_), dM_(n_, P_), dC_(n_, P_), dG_(n_, P_),
      d2M_(n_, P_), d2C_(n_, P_), d2G_(n_, P_),
      p_(n_), pp_(n_), pm_(n_), ws_(n_), tau_(n_), ts_(n_), tv_(n_) {
  // Normalised to sum 1: segment k lasts f_k T.
  double total = 0.0;
  for (double f : fractions) total += f;
  f_ = std::move(fractions);
  for (double& f : f_) f /= total;
  W_.assign(static_cast<size_t>(P_), 0.0);
  time_.assign(static_cast<size_t>(P_), 0.0);
  for (int k = 0; k < N_; ++k) {
    W_[2 * k] += f_[k] / 6.0, W_[2 * k + 1] += 4.0 * f_[k] / 6.0, W_[2 * k + 2] += f_[k] / 6.0;
    time_[2 * k + 1] = time_[2 * k] + 0.5 * f_[k];
    time_[2 * k + 2] = time_[2 * k] + f_[k];
  }
  time_[P_ - 1] = 1.0;
  const int T = Tidx();
  for (int k = 0; k < N_; ++k) {
    const int j0 = 2 * k, jm = j0 + 1, j1 = j0 + 2;
    auto add = [&](int r, int c) {
      jac_.row.push_back(r);
      jac_.col.push_back(c);
    };
    const int r = 4 * k;
    add(r, 3 * jm), add(r, 3 * j0), add(r, 3 * j1), add(r, 3 * j0 + 1), add(r, 3 * j1 + 1), add(r, T);
    add(r + 1, 3 * jm + 1), add(r + 1, 3 * j0 + 1), add(r + 1, 3 * j1 + 1), add(r + 1, 3 * j0 + 2),
        add(r + 1, 3 * j1 + 2), add(r + 1, T);
    add(r + 2, 3 * j1), add(r + 2, 3 * j0), add(r + 2, 3 * j0 + 1), add(r + 2, 3 * jm + 1),
        add(r + 2, 3 * j1 + 1), add(r + 2, T);
    add(r + 3, 3 * j1 + 1), add(r + 3, 3 * j0 + 1), add(r + 3, 3 * j0 + 2), add(r + 3, 3 * jm + 2),
        add(r + 3, 3 * j1 + 2), add(r + 3, T);
  }
  for (int j = 0; j < P_; ++j)
    for (int i = 0; i < n_; ++i)
      for (int c = 0; c < 3; ++c) {
        jac_.row.push_back(4 * N_ + j * n_ + i);
        jac_.col.push_back(3 * j + c);
      }
  for (int j = 0; j < P_; ++j) {
    const int s = 3 * j, v = s + 1, u = s + 2;
    const int rows[kHessPerPoint] = {s, v, u, v, u, u, T, T, T};
    const int cols[kHessPerPoint] = {s, s, s, v, v, u, s, v, u};
    for (int e = 0; e < kHessPerPoint; ++e) {
      hess_.row.push_back(rows[e]);
      hess_.col.push_back(cols[e]);
    }
  }
}

void TimeNlp::bounds(double* x_l, double* x_u, double* g_l, double* g_u) const {
  for (int j = 0; j < P_; ++j) {
    x_l[3 * j] = 0.0;
    x_u[3 * j] = sf_;
    x_l[3 * j + 1] = 0.0;
    x_u[3 * j + 1] = kInf;
    x_l[3 * j + 2] = -kInf;
    x_u[3 * j + 2] = kInf;
  }
  x_u[0] = 0.0;                    // s_0 = 0
  x_u[1] = 0.0;                    // v_0 = 0
  x_l[3 * (P_ - 1)] = sf_;         // s_N = s_f
  x_u[3 * (P_ - 1) + 1] = 0.0;     // v_N = 0
  const double T0 = 2.0 * std::sqrt(sf_ / a_safe_);
  x_l[Tidx()] = kTimeRangeLo * T0;
  x_u[Tidx()] = kTimeRangeHi * T0;
  for (int r = 0; r < 4 * N_; ++r) g_l[r] = g_u[r] = 0.0;
  for (int j = 0; j < P_; ++j)
    for (int i = 0; i < n_; ++i) {
      g_l[4 * N_ + j * n_ + i] = tau_min_[i] + margin_lo_[static_cast<size_t>(j * n_ + i)];
      g_u[4 * N_ + j * n_ + i] = tau_max_[i] - margin_hi_[static_cast<size_t>(j * n_ + i)];
    }
}

void TimeNlp::initialPoint(double* x) const {
  // Accelerate at a_safe to the middle, decelerate to the end (times T0/2 each).
  const double T0 = 2.0 * std::sqrt(sf_ / a_safe_);
  for (int j = 0; j < P_; ++j) {
    const double t = T0 * time_[j];
    double s, v, u;
    if (2.0 * t <= T0) {
      s = 0.5 * a_safe_ * t * t, v = a_safe_ * t, u = a_safe_;
    } else {
      const double r = T0 - t;
      s = sf_ - 0.5 * a_safe_ * r * r, v = a_safe_ * r, u = -a_safe_;
    }
    x[3 * j] = std::clamp(s, 0.0, sf_);
    x[3 * j + 1] = std::max(v, 0.0);
    x[3 * j + 2] = u;
  }
  x[0] = 0.0, x[1] = 0.0, x[3 * (P_ - 1)] = sf_, x[3 * (P_ - 1) + 1] = 0.0;
  x[Tidx()] = T0;
}

bool TimeNlp::update(const double* x, bool second) {
  const int nv = numVariables();
  const bool same = cache_valid_ && std::memcmp(x, x_cache_.data(), sizeof(double) * nv) == 0;
  if (same && (!second || cache_second_)) return true;
  if (!same) {
    for (int j = 0; j < P_; ++j) {
      // Ipopt keeps s inside [0, s_f] (bound_relax_factor = 0), but its derivative checker also
      // perturbs the fixed end values: the paths' formulas continue smoothly a little beyond.
      const double s = x[3 * j];
      if (!(s >= -kOutsideMarginRel * sf_ && s <= (1.0 + kOutsideMarginRel) * sf_)) return false;
      problem_.evaluate(s, p_, ws_);
      M_.col(j) = p_.m, C_.col(j) = p_.c, G_.col(j) = p_.g;
      dM_.col(j) = p_.dm, dC_.col(j) = p_.dc, dG_.col(j) = p_.dg;
    }
    std::memcpy(x_cache_.data(), x, sizeof(double) * nv);
    cache_valid_ = true;
    cache_second_ = false;
  }
  if (second) {
    const double d = kSecondDerivativeStepRel * sf_;
    for (int j = 0; j < P_; ++j) {
      // Central difference (the paths continue smoothly just outside [0, s_f]).
      const double sc =
          std::clamp(x[3 * j], d - kOutsideMarginRel * sf_, (1.0 + kOutsideMarginRel) * sf_ - d);
      problem_.evaluate(sc + d, pp_, ws_);
      problem_.evaluate(sc - d, pm_, ws_);
      d2M_.col(j) = (pp_.dm - pm_.dm) / (2.0 * d);
      d2C_.col(j) = (pp_.dc - pm_.dc) / (2.0 * d);
      d2G_.col(j) = (pp_.dg - pm_.dg) / (2.0 * d);
    }
    cache_second_ = true;
  }
  return true;
}

bool TimeNlp::objective(const double* x, double* f) {
  if (!update(x, false)) return false;
  const double T = x[Tidx()];
  double e = 0.0;
  for (int j = 0; j < P_; ++j) {
    const double v = x[3 * j + 1], u = x[3 * j + 2];
    tau_ = M_.col(j) * u + C_.col(j) * (v * v) + G_.col(j);
    e += W_[j] * tau_.squaredNorm();
  }
  *f = T + eps2_ * T * e;
  return std::isfinite(*f);
}

bool TimeNlp::gradient(const double* x, double* grad) {
  if (!update(x, false)) return false;
  const double T = x[Tidx()];
  double e = 0.0;
  for (int j = 0; j < P_; ++j) {
    const double v = x[3 * j + 1], u = x[3 * j + 2];
    tau_ = M_.col(j) * u + C_.col(j) * (v * v) + G_.col(j);
    ts_ = dM_.col(j) * u + dC_.col(j) * (v * v) + dG_.col(j);
    const double w = W_[j];
    e += w * tau_.squaredNorm();
    const double K = 2.0 * eps2_ * w * T;
    grad[3 * j] = K * tau_.dot(ts_);
    grad[3 * j + 1] = K * 2.0 * v * tau_.dot(C_.col(j));
    grad[3 * j + 2] = K * tau_.dot(M_.col(j));
  }
  grad[Tidx()] = 1.0 + eps2_ * e;
  return true;
}

bool TimeNlp::constraints(const double* x, double* g) {
  if (!update(x, false)) return false;
  const double T = x[Tidx()];
  for (int k = 0; k < N_; ++k) {
    const double h8 = T * f_[k] / 8.0, h6 = T * f_[k] / 6.0;
    const double* a = x + 3 * (2 * k);  // node 0: s, v, u; midpoint at a + 3, node 1 at a + 6
    const double *m = a + 3, *c = a + 6;
    g[4 * k] = m[0] - 0.5 * (a[0] + c[0]) - h8 * (a[1] - c[1]);
    g[4 * k + 1] = m[1] - 0.5 * (a[1] + c[1]) - h8 * (a[2] - c[2]);
    g[4 * k + 2] = c[0] - a[0] - h6 * (a[1] + 4.0 * m[1] + c[1]);
    g[4 * k + 3] = c[1] - a[1] - h6 * (a[2] + 4.0 * m[2] + c[2]);
  }
  for (int j = 0; j < P_; ++j) {
    const double v = x[3 * j + 1], u = x[3 * j + 2];
    tau_ = M_.col(j) * u + C_.col(j) * (v * v) + G_.col(j);
    for (int i = 0; i < n_; ++i) g[4 * N_ + j * n_ + i] = tau_[i];
  }
  return true;
}

bool TimeNlp::jacobian(const double* x, double* values) {
  if (!update(x, false)) return false;
  const double T = x[Tidx()];
  double* out = values;
  for (int k = 0; k < N_; ++k) {
    const double i8 = f_[k] / 8.0, i6 = f_[k] / 6.0, h8 = T * i8, h6 = T * i6;
    const double* a = x + 3 * (2 * k);
    const double *m = a + 3, *c = a + 6;
    // order as in the constructor
    *out++ = 1.0, *out++ = -0.5, *out++ = -0.5, *out++ = -h8, *out++ = h8;
    *out++ = -(a[1] - c[1]) * i8;
    *out++ = 1.0, *out++ = -0.5, *out++ = -0.5, *out++ = -h8, *out++ = h8;
    *out++ = -(a[2] - c[2]) * i8;
    *out++ = 1.0, *out++ = -1.0, *out++ = -h6, *out++ = -4.0 * h6, *out++ = -h6;
    *out++ = -(a[1] + 4.0 * m[1] + c[1]) * i6;
    *out++ = 1.0, *out++ = -1.0, *out++ = -h6, *out++ = -4.0 * h6, *out++ = -h6;
    *out++ = -(a[2] + 4.0 * m[2] + c[2]) * i6;
  }
  for (int j = 0; j < P_; ++j) {
    const double v = x[3 * j + 1], u = x[3 * j + 2];
    for (int i = 0; i < n_; ++i) {
      *out++ = dM_(i, j) * u + dC_(i, j) * v * v + dG_(i, j);
      *out++ = 2.0 * C_(i, j) * v;
      *out++ = M_(i, j);
    }
  }
  return true;
}

bool TimeNlp::hessian(const double* x, double obj_factor, const double* lambda, double* values) {
  if (!update(x, true)) return false;
  const double T = x[Tidx()];
  std::fill(values, values + hess_.size(), 0.0);
  for (int j = 0; j < P_; ++j) {
    const double v = x[3 * j + 1], u = x[3 * j + 2];
    const double alpha = eps2_ * W_[j];
    const double K = 2.0 * alpha * T * obj_factor;
    tau_ = M_.col(j) * u + C_.col(j) * (v * v) + G_.col(j);
    ts_ = dM_.col(j) * u + dC_.col(j) * (v * v) + dG_.col(j);
    tv_ = 2.0 * v * C_.col(j);
    double* H = values + kHessPerPoint * j;
    // Gauss-Newton part of the cost, K J^T J with J = [ts tv m]
    H[0] += K * ts_.squaredNorm();
    H[1] += K * tv_.dot(ts_);
    H[2] += K * M_.col(j).dot(ts_);
    H[3] += K * tv_.squaredNorm();
    H[4] += K * M_.col(j).dot(tv_);
    H[5] += K * M_.col(j).squaredNorm();
    // second derivatives of tau_i weighted by K tau_i (cost) + lambda (torque rows)
    for (int i = 0; i < n_; ++i) {
      const double w = K * tau_[i] + lambda[4 * N_ + j * n_ + i];
      H[0] += w * (d2M_(i, j) * u + d2C_(i, j) * v * v + d2G_(i, j));
      H[1] += w * 2.0 * dC_(i, j) * v;
      H[2] += w * dM_(i, j);
      H[3] += w * 2.0 * C_(i, j);
    }
    // d^2 / dT dx of the cost
    const double KT = 2.0 * alpha * obj_factor;
    H[6] += KT * tau_.dot(ts_);
    H[7] += KT * tau_.dot(tv_);
    H[8] += KT * tau_.dot(M_.col(j));
  }
  // Collocation rows are bilinear in T and (v, u).
  for (int k = 0; k < N_; ++k) {
    const double i8 = f_[k] / 8.0, i6 = f_[k] / 6.0;
    const int j0 = 2 * k, jm = j0 + 1, j1 = j0 + 2;
    const double l1 = lambda[4 * k], l2 = lambda[4 * k + 1], l3 = lambda[4 * k + 2],
                 l4 = lambda[4 * k + 3];
    double* H0 = values + kHessPerPoint * j0;
    double* Hm = values + kHessPerPoint * jm;
    double* H1 = values + kHessPerPoint * j1;
    H0[7] += -l1 * i8 - l3 * i6;
    H1[7] += l1 * i8 - l3 * i6;
    Hm[7] += -4.0 * l3 * i6;
    H0[8] += -l2 * i8 - l4 * i6;
    H1[8] += l2 * i8 - l4 * i6;
    Hm[8] += -4.0 * l4 * i6;
  }
  return true;
}

void TimeNlp::tighten(const std::vector<int>& from, const std::vector<double>& over_hi,
                      const std::vector<double>& over_lo) {
  // A point's rows border two profile intervals: the larger excess of the two moves them.
  std::vector<double> add_hi(margin_hi_.size(), 0.0), add_lo(margin_lo_.size(), 0.0);
  for (size_t q = 0; q + 1 < from.size(); ++q)
    for (int i = 0; i < n_; ++i) {
      const size_t c = q * static_cast<size_t>(n_) + static_cast<size_t>(i);
      if (c >= over_hi.size()) break;
      for (int j = from[q]; j <= from[q + 1]; ++j) {
        const size_t r = static_cast<size_t>(j * n_ + i);
        add_hi[r] = std::max(add_hi[r], kTightenFactor * over_hi[c]);
        add_lo[r] = std::max(add_lo[r], kTightenFactor * over_lo[c]);
      }
    }
  for (size_t r = 0; r < add_hi.size(); ++r) margin_hi_[r] += add_hi[r], margin_lo_[r] += add_lo[r];
}

void TimeNlp::clearMargins() {
  std::fill(margin_hi_.begin(), margin_hi_.end(), 0.0);
  std::fill(margin_lo_.begin(), margin_lo_.end(), 0.0);
}

void TimeNlp::profile(const double* x, std::vector<double>& s, std::vector<double>& sdot,
                      std::vector<int>* from, std::vector<double>* sddot) const {
  s.clear();
  sdot.clear();
  if (from) from->clear();
  if (sddot) sddot->clear();
  // Relative spacing under which a collocation point repeats the previous one in s (the evaluator
  // needs s strictly increasing).
  constexpr double kMinSpacingRel = 1e-12;
  for (int j = 0; j < P_; ++j) {
    double sj = x[3 * j];
    const double vj = std::max(x[3 * j + 1], 0.0);
    if (j == P_ - 1) {
      sj = sf_;
      while (!s.empty() && s.back() >= sf_ - kMinSpacingRel * sf_) {
        s.pop_back(), sdot.pop_back();
        if (from) from->pop_back();
        if (sddot) sddot->pop_back();
      }
    } else if (!s.empty() && sj <= s.back() + kMinSpacingRel * sf_) {
      continue;
    }
    s.push_back(j == 0 ? 0.0 : sj);
    sdot.push_back(j == 0 || j == P_ - 1 ? 0.0 : vj);
    if (from) from->push_back(j);
    if (sddot) sddot->push_back(x[3 * j + 2]);
  }
}

void TimeNlp::profile(const double* x, Solution& sol) const {
  // Smooth arcs: b = s'^2 on each interval between collocation points read as the cubic Hermite
  // interpolant in s with db/ds = 2 u_j at both ends (the reading the collocation implies), or as
  // the linear one (constant s'' = the chord's), whichever exceeds the limits less there. Both
  // interpolate the same samples; the choice only matters on intervals that straddle a switch of
  // s'', where the cubic overshoots (docs/method-ipopt.md, "The profile"). A linear interval's
  // constant s'' is given as a break at its ends. The final check (limit_check.cpp) measures the
  // same reading.
  std::vector<double> u;
  profile(x, sol.s, sol.sdot, nullptr, &u);
  sol.profile_kind = Solution::ProfileKind::kSmoothArcs;
  sol.sddot_breaks.clear();
  sol.sddot = u;
  const size_t n = sol.s.size();
  if (n < 2) return;
  const std::vector<ProfileInterval> cubic = readProfile(sol), linear = readLinearProfile(sol.s, sol.sdot);
  const CheckDensity density{kCheckSubdivisions, 0};
  std::vector<double> ch, cl, lh, ll;
  tebench::checkLimits(problem_, cubic, density, &ch, &cl);
  tebench::checkLimits(problem_, linear, density, &lh, &ll);
  auto excess = [&](const std::vector<double>& hi, const std::vector<double>& lo, size_t q) {
    double e = 0.0;
    for (int i = 0; i < n_; ++i) {
      const size_t c = q * static_cast<size_t>(n_) + static_cast<size_t>(i);
      e = std::max({e, problem_.torqueViolation(i, tau_max_[i] + hi[c]), problem_.torqueViolation(i, tau_min_[i] - lo[c])});
    }
    return e;
  };
  std::vector<double> left(n), right(u);
  left[0] = u[0];
  for (size_t q = 0; q + 1 < n; ++q) {
    left[q + 1] = u[q + 1];
    if (excess(lh, ll, q) < excess(ch, cl, q)) {
      const double a = 0.5 * (linear[q].b1 - linear[q].b0) / linear[q].h;
      right[q] = a;
      left[q + 1] = a;
    }
  }
  for (size_t k = 0; k < n; ++k) {
    sol.sddot[k] = k + 1 == n ? left[k] : right[k];
    if (k > 0 && k + 1 < n && left[k] != right[k]) sol.sddot_breaks.push_back({k, left[k]});
  }
}

void TimeNlp::multipliers(const double* x, const double* lambda, Details& details) {
  if (!update(x, false)) return;
  std::vector<double> ms(P_), mu1(P_, 0.0), mu2(P_, 0.0);
  std::vector<std::vector<double>> raw(n_, std::vector<double>(P_, 0.0));
  const double T = x[Tidx()];
  for (int j = 0; j < P_; ++j) {
    ms[j] = x[3 * j];
    const double dt = T * W_[j];  // Simpson weight of point j in time
    for (int i = 0; i < n_; ++i) {
      const double l = lambda[4 * N_ + j * n_ + i];
      raw[i][j] = l;
      const double lm = l * M_(i, j) / dt;  // see PathNlp::multipliers
      if (lm > 0.0) mu1[j] += lm;
      else mu2[j] -= lm;
    }
  }
  using MS = MultiplierSeries;
  details.multipliers.push_back({"mu1_upper", -1, MS::Side::kUpper, MS::Axis::kPath, ms, mu1});
  details.multipliers.push_back({"mu2_lower", -1, MS::Side::kLower, MS::Axis::kPath, ms, mu2});
  for (int i = 0; i < n_; ++i)
    details.multipliers.push_back({"torque_multiplier_j" + std::to_string(i), i, MS::Side::kBoth, MS::Axis::kPath, ms, raw[i]});
}

}  // namespace tebench::ipopt_detail
