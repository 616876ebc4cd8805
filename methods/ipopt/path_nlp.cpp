// The path-coordinate (convex) transcription; see nlp.h and docs/method-ipopt.md.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "methods/ipopt/nlp.h"

namespace tebench::ipopt_detail {

namespace {
constexpr double kInf = 2e19;  // beyond Ipopt's nlp_upper_bound_inf (1e19): no bound
// The initial profile stays below this fraction of the maximum-velocity curve.
constexpr double kInitialMvcFraction = 0.25;
}  // namespace

double safeAcceleration(const PathProblem& problem, int samples) {
  const int n = problem.dof();
  PathPoint p(n);
  PathWorkspace ws(n);
  double a = std::numeric_limits<double>::infinity();
  double width = std::numeric_limits<double>::infinity();
  for (int k = 0; k <= samples; ++k) {
    problem.evaluateValues(problem.length() * k / samples, p, ws);
    const AccelBounds ab = problem.accelBounds(p, 0.0);
    a = std::min(a, std::min(ab.hi, -ab.lo));
    width = std::min(width, ab.hi - ab.lo);
  }
  // With gravity, rest may admit only s'' of one sign somewhere; the initial point then need not
  // be feasible (Ipopt does not require it), any positive scale will do.
  if (a > 0.0 && std::isfinite(a)) return 0.5 * a;
  if (width > 0.0 && std::isfinite(width)) return 0.25 * width;
  return 1.0;
}

std::vector<double> pathGrid(double sf, int intervals, PathGrid grid) {
  const int N = intervals;
  std::vector<double> s(static_cast<size_t>(N) + 1);
  if (grid == PathGrid::kUniform) {
    const double h = sf / N;
    for (int k = 0; k <= N; ++k) s[k] = k * h;
    s[N] = sf;
    return s;
  }
  // In units of s_f, with d = u^2 the distance to the nearer end: the node count up to d is
  // proportional to G(u) = int_0^d sqrt((d' + l) / d') dd' = u sqrt(u^2 + l) + l asinh(u / sqrt(l)),
  // G'(u) = 2 sqrt(u^2 + l) > 0, G convex: Newton from the right end converges monotonically.
  const double l = kGradedLength;
  auto G = [l](double u) { return u * std::sqrt(u * u + l) + l * std::asinh(u / std::sqrt(l)); };
  const double u_half = std::sqrt(0.5), G_half = G(u_half);
  for (int k = 0; k <= N; ++k) {
    const double target = 2.0 * G_half * k / N;
    const bool upper = target > G_half;
    const double g = upper ? 2.0 * G_half - target : target;
    double u = u_half;
    for (int it = 0; it < 100; ++it) {
      const double step = (G(u) - g) / (2.0 * std::sqrt(u * u + l));
      u = std::max(u - step, 0.0);
      if (std::abs(step) <= 1e-16 * u_half) break;
    }
    s[k] = upper ? sf * (1.0 - u * u) : sf * u * u;
  }
  s[0] = 0.0;
  s[N] = sf;
  return s;
}

PathNlp::PathNlp(const PathProblem& problem, int intervals, TorquePoints points, PathGrid grid)
    : PathNlp(problem, pathGrid(problem.length(), intervals, grid), points) {}

PathNlp::PathNlp(const PathProblem& problem, std::vector<double> nodes, TorquePoints points)
    : N_(static_cast<int>(nodes.size()) - 1),
      n_(problem.dof()),
      E_(points == TorquePoints::kMidpoint ? 1 : points == TorquePoints::kEnds ? 2 : 3),
      sf_(problem.length()),
      s_(std::move(nodes)) {
  const int n = n_, N = N_, E = E_;
  PathPoint p(n);
  PathWorkspace ws(n);
  h_.resize(N);
  for (int k = 0; k < N; ++k) h_[k] = s_[k + 1] - s_[k];
  b_max_.assign(N + 1, kInf);
  std::vector<double> cap(N + 1);
  MatrixXd M(n, N + 1), C(n, N + 1), G(n, N + 1);
  const Limits& lim = problem.limits();
  for (int k = 0; k <= N; ++k) {
    problem.evaluateValues(s_[k], p, ws);
    M.col(k) = p.m;
    C.col(k) = p.c;
    G.col(k) = p.g;
    b_max_[k] = std::min(b_max_[k], problem.velocityCapSquared(p));  // +inf without velocity limits
    cap[k] = problem.mvcSquared(p);
  }
  // Velocity limits hold along the whole profile, not only at the nodes. b is linear on an
  // interval and the cap c(s) = min_i (v_i / q_i')^2 is not: where c bends below its chord, a
  // profile at the node caps exceeds it in between. With d = max (chord - c) over the interval
  // (sampled as the final check samples it), ends below c - d keep b <= c on the whole interval;
  // d = O(h^2) where c is smooth. Where c is unbounded at a sample (q_i' = 0 for every limited
  // joint), the ends are held below the interval's smallest sampled cap instead.
  if (lim.velocity_max.size() != 0) {
    const int sub = ipopt_detail::kCheckSubdivisions;
    std::vector<double> c(sub + 1);
    for (int k = 0; k < N; ++k) {
      const double ds = s_[k + 1] - s_[k];
      bool finite = true;
      double low = kInf;
      for (int j = 0; j <= sub; ++j) {
        problem.evaluateValues(j == sub ? s_[k + 1] : s_[k] + static_cast<double>(j) / sub * ds, p, ws);
        c[j] = problem.velocityCapSquared(p);
        finite = finite && std::isfinite(c[j]);
        low = std::min(low, c[j]);
      }
      double end0 = low, end1 = low;
      if (finite) {
        double d = 0.0;
        for (int j = 0; j <= sub; ++j) {
          const double w = static_cast<double>(j) / sub;
          d = std::max(d, (1.0 - w) * c[0] + w * c[sub] - c[j]);
        }
        // Both pairs of end caps are safe; keep the larger. Where c is smooth that is c - d (d is
        // O(h^2), c's change over the interval O(h)); at a kink (the limiting joint changes) d is
        // O(h) and the interval's minimum can be larger.
        if (c[0] + c[sub] - 2.0 * d >= 2.0 * low) {
          end0 = c[0] - d;
          end1 = c[sub] - d;
        }
      }
      b_max_[k] = std::min(b_max_[k], end0);
      b_max_[k + 1] = std::min(b_max_[k + 1], end1);
    }
  }
  for (int k = 0; k <= N; ++k) cap[k] = kInitialMvcFraction * std::min(cap[k], b_max_[k]);
  tau_min_ = lim.tau_min;
  tau_max_ = lim.tau_max;
  margin_hi_.assign(static_cast<size_t>(N) * n, 0.0);
  margin_lo_.assign(static_cast<size_t>(N) * n, 0.0);

  A0_.assign(E, MatrixXd(n, N));
  A1_.assign(E, MatrixXd(n, N));
  G_.assign(E, MatrixXd(n, N));
  M_.assign(E, MatrixXd(n, N));
  // Point order per interval: midpoint alone (E = 1); start, end (E = 2); start, midpoint, end
  // (E = 3, the cost from the midpoint alone: weights 0, 1, 0).
  if (E == 1) w_ = {1.0};
  else if (E == 2) w_ = {0.5, 0.5};
  else w_ = {0.0, 1.0, 0.0};
  const int e_start = E == 1 ? -1 : 0, e_mid = E == 2 ? -1 : (E == 1 ? 0 : 1), e_end = E - 1;
  for (int k = 0; k < N; ++k) {
    const double inv2h = 1.0 / (2.0 * h_[k]);
    if (e_mid >= 0) {
      problem.evaluateValues(0.5 * (s_[k] + s_[k + 1]), p, ws);
      A0_[e_mid].col(k) = -p.m * inv2h + 0.5 * p.c;
      A1_[e_mid].col(k) = p.m * inv2h + 0.5 * p.c;
      G_[e_mid].col(k) = p.g;
      M_[e_mid].col(k) = p.m;
    }
    if (e_start >= 0) {
      A0_[e_start].col(k) = -M.col(k) * inv2h + C.col(k);
      A1_[e_start].col(k) = M.col(k) * inv2h;
      G_[e_start].col(k) = G.col(k);
      M_[e_start].col(k) = M.col(k);
      A0_[e_end].col(k) = -M.col(k + 1) * inv2h;
      A1_[e_end].col(k) = M.col(k + 1) * inv2h + C.col(k + 1);
      G_[e_end].col(k) = G.col(k + 1);
      M_[e_end].col(k) = M.col(k + 1);
    }
  }
  Q00_.assign(N, 0.0);
  Q01_.assign(N, 0.0);
  Q11_.assign(N, 0.0);
  for (int k = 0; k < N; ++k) {
    for (int e = 0; e < E; ++e) {
      Q00_[k] += 2.0 * w_[e] * A0_[e].col(k).squaredNorm();
      Q01_[k] += 2.0 * w_[e] * A0_[e].col(k).dot(A1_[e].col(k));
      Q11_[k] += 2.0 * w_[e] * A1_[e].col(k).squaredNorm();
    }
  }

  row_on_.assign(static_cast<size_t>(fullRows()), 1);
  buildRows();
  // Hessian: tridiagonal in b. Entries 0..N-2: diagonal; N-1..2N-4: (v+1, v).
  for (int v = 0; v < N - 1; ++v) {
    hess_.row.push_back(v);
    hess_.col.push_back(v);
  }
  for (int v = 0; v + 1 < N - 1; ++v) {
    hess_.row.push_back(v + 1);
    hess_.col.push_back(v);
  }

  // Initial profile: constant safe acceleration forward and backward, under a fraction of the MVC.
  const double a0 = safeAcceleration(problem, std::min(N, 1000));
  b_init_.assign(N + 1, 0.0);
  std::vector<double> back(N + 1, 0.0);
  for (int k = 1; k <= N; ++k) b_init_[k] = std::min(b_init_[k - 1] + 2.0 * a0 * h_[k - 1], cap[k]);
  for (int k = N - 1; k >= 0; --k) back[k] = std::min(back[k + 1] + 2.0 * a0 * h_[k], cap[k]);
  double b_scale = 0.0;
  for (int k = 0; k <= N; ++k) {
    b_init_[k] = std::min(b_init_[k], back[k]);
    b_scale = std::max(b_scale, b_init_[k]);
  }
  if (!(b_scale > 0.0)) b_scale = 2.0 * a0 * *std::min_element(h_.begin(), h_.end());
  b_floor_ = kBFloorRel * b_scale;
  for (int k = 1; k < N; ++k) b_init_[k] = std::max(b_init_[k], 1e3 * b_floor_);
}

void PathNlp::buildRows() {
  rows_.clear();
  jac_ = Triplets();
  jac_values_.clear();
  // Jacobian: constant; row (E k + e) n + i depends on b_k and b_{k+1}.
  for (int r = 0; r < fullRows(); ++r) {
    if (!row_on_[static_cast<size_t>(r)]) continue;
    const int j = static_cast<int>(rows_.size());
    rows_.push_back(r);
    const int k = r / (E_ * n_), e = (r / n_) % E_, i = r % n_;
    if (var(k) >= 0) {
      jac_.row.push_back(j);
      jac_.col.push_back(var(k));
      jac_values_.push_back(A0_[e](i, k));
    }
    if (var(k + 1) >= 0) {
      jac_.row.push_back(j);
      jac_.col.push_back(var(k + 1));
      jac_values_.push_back(A1_[e](i, k));
    }
  }
}

double PathNlp::rowValue(const double* x, int r) const {
  const int k = r / (E_ * n_), e = (r / n_) % E_, i = r % n_;
  return A0_[e](i, k) * b(x, k) + A1_[e](i, k) * b(x, k + 1);
}

void PathNlp::rowBounds(int r, double& lo, double& hi) const {
  const int k = r / (E_ * n_), e = (r / n_) % E_, i = r % n_;
  const size_t c = static_cast<size_t>(k * n_ + i);
  lo = tau_min_[i] + margin_lo_[c] - G_[e](i, k);
  hi = tau_max_[i] - margin_hi_[c] - G_[e](i, k);
}

bool PathNlp::nearBound(const double* x, int r, double margin) const {
  double lo, hi;
  rowBounds(r, lo, hi);
  const int i = r % n_;
  const double d = margin * (tau_max_[i] - tau_min_[i]), v = rowValue(x, r);
  return !(v < hi - d && v > lo + d);  // NaN counts as near
}

void PathNlp::enableAllRows() {
  if (static_cast<int>(rows_.size()) == fullRows()) return;
  std::fill(row_on_.begin(), row_on_.end(), 1);
  buildRows();
}

void PathNlp::enableNearRows(const double* x, double margin, const std::vector<int>* keep) {
  for (int r = 0; r < fullRows(); ++r) row_on_[static_cast<size_t>(r)] = nearBound(x, r, margin) ? 1 : 0;
  if (keep)
    for (int r : *keep) row_on_[static_cast<size_t>(r)] = 1;
  buildRows();
}

std::vector<char> PathNlp::nearIntervals(const double* x, double margin) const {
  std::vector<char> near(static_cast<size_t>(N_) * n_, 0);
  for (int r = 0; r < fullRows(); ++r)
    if (nearBound(x, r, margin)) near[static_cast<size_t>((r / (E_ * n_)) * n_ + r % n_)] = 1;
  return near;
}

int PathNlp::enableViolatedRows(const double* x, double margin) {
  int added = 0;
  for (int r = 0; r < fullRows(); ++r) {
    if (row_on_[static_cast<size_t>(r)] || !nearBound(x, r, margin)) continue;
    row_on_[static_cast<size_t>(r)] = 1;
    ++added;
  }
  if (added > 0) buildRows();
  return added;
}

std::vector<double> PathNlp::compress(const std::vector<double>& full_lambda) const {
  std::vector<double> l(rows_.size(), 0.0);
  if (static_cast<int>(full_lambda.size()) != fullRows()) return l;
  for (size_t j = 0; j < rows_.size(); ++j) l[j] = full_lambda[static_cast<size_t>(rows_[j])];
  return l;
}

std::vector<double> PathNlp::expand(const std::vector<double>& lambda) const {
  std::vector<double> full(static_cast<size_t>(fullRows()), 0.0);
  for (size_t j = 0; j < rows_.size() && j < lambda.size(); ++j) full[static_cast<size_t>(rows_[j])] = lambda[j];
  return full;
}

void PathNlp::torqueTerms(int k, double b0, double b1, double& Q, double& dQ0, double& dQ1) const {
  Q = dQ0 = dQ1 = 0.0;
  for (int e = 0; e < E_; ++e) {
    const double w = w_[e];
    for (int i = 0; i < n_; ++i) {
      const double a0 = A0_[e](i, k), a1 = A1_[e](i, k);
      const double t = a0 * b0 + a1 * b1 + G_[e](i, k);
      Q += w * t * t;
      dQ0 += 2.0 * w * t * a0;
      dQ1 += 2.0 * w * t * a1;
    }
  }
}

void PathNlp::bounds(double* x_l, double* x_u, double* g_l, double* g_u) const {
  for (int k = 1; k < N_; ++k) {
    x_l[k - 1] = b_floor_;
    x_u[k - 1] = b_max_[k];
  }
  for (size_t j = 0; j < rows_.size(); ++j) rowBounds(rows_[j], g_l[j], g_u[j]);
}

void PathNlp::tighten(const std::vector<double>& over_hi, const std::vector<double>& over_lo) {
  bool enabled = false;
  for (size_t c = 0; c < margin_hi_.size() && c < over_hi.size(); ++c) {
    if (over_hi[c] > 0.0) margin_hi_[c] += kTightenFactor * over_hi[c];
    if (over_lo[c] > 0.0) margin_lo_[c] += kTightenFactor * over_lo[c];
    if (over_hi[c] > 0.0 || over_lo[c] > 0.0) {
      // The tightened rows of interval k, joint i take part from now on.
      const int k = static_cast<int>(c) / n_, i = static_cast<int>(c) % n_;
      for (int e = 0; e < E_; ++e) {
        char& on = row_on_[static_cast<size_t>((E_ * k + e) * n_ + i)];
        enabled = enabled || !on;
        on = 1;
      }
    }
  }
  if (enabled) buildRows();
}

void PathNlp::clearMargins() {
  std::fill(margin_hi_.begin(), margin_hi_.end(), 0.0);
  std::fill(margin_lo_.begin(), margin_lo_.end(), 0.0);
}

void PathNlp::initialPoint(double* x) const {
  for (int k = 1; k < N_; ++k) x[k - 1] = b_init_[k];
}

bool PathNlp::objective(const double* x, double* f) {
  double total = 0.0;
  for (int k = 0; k < N_; ++k) {
    const double b0 = b(x, k), b1 = b(x, k + 1);
    if (b0 < 0.0 || b1 < 0.0) return false;
    const double S = std::sqrt(b0) + std::sqrt(b1);
    if (!(S > 0.0)) return false;
    double Q, dQ0, dQ1;
    torqueTerms(k, b0, b1, Q, dQ0, dQ1);
    total += 2.0 * h_[k] / S * (1.0 + eps2_ * Q);
  }
  *f = total;
  return std::isfinite(total);
}

bool PathNlp::gradient(const double* x, double* grad) {
  std::fill(grad, grad + numVariables(), 0.0);
  for (int k = 0; k < N_; ++k) {
    const double b0 = b(x, k), b1 = b(x, k + 1);
    if (b0 < 0.0 || b1 < 0.0) return false;
    const double r0 = std::sqrt(b0), r1 = std::sqrt(b1), S = r0 + r1;
    if (!(S > 0.0)) return false;
    const double h = h_[k], dt = 2.0 * h / S;
    double Q, dQ0, dQ1;
    torqueTerms(k, b0, b1, Q, dQ0, dQ1);
    const double L = 1.0 + eps2_ * Q;
    // d dt / d b_j = -h / (S^2 sqrt(b_j)); b_0 = b_N = 0 are not variables, so the singular
    // derivative at rest never appears (interior b >= b_floor > 0).
    if (var(k) >= 0) {
      if (!(r0 > 0.0)) return false;
      grad[var(k)] += -h / (S * S * r0) * L + eps2_ * dt * dQ0;
    }
    if (var(k + 1) >= 0) {
      if (!(r1 > 0.0)) return false;
      grad[var(k + 1)] += -h / (S * S * r1) * L + eps2_ * dt * dQ1;
    }
  }
  return true;
}

bool PathNlp::constraints(const double* x, double* g) {
  for (size_t j = 0; j < rows_.size(); ++j) g[j] = rowValue(x, rows_[j]);
  return true;
}

bool PathNlp::jacobian(const double*, double* values) {
  std::copy(jac_values_.begin(), jac_values_.end(), values);
  return true;
}

bool PathNlp::hessian(const double* x, double obj_factor, const double*, double* values) {
  // The rows are linear: only the objective contributes.
  std::fill(values, values + hess_.size(), 0.0);
  const int off = N_ - 1;  // first off-diagonal entry
  for (int k = 0; k < N_; ++k) {
    const double b0 = b(x, k), b1 = b(x, k + 1);
    if (b0 < 0.0 || b1 < 0.0) return false;
    const double r0 = std::sqrt(b0), r1 = std::sqrt(b1), S = r0 + r1;
    if (!(S > 0.0)) return false;
    const double h = h_[k], dt = 2.0 * h / S;
    double Q, dQ0, dQ1;
    torqueTerms(k, b0, b1, Q, dQ0, dQ1);
    const double L = 1.0 + eps2_ * Q;
    const double S2 = S * S, S3 = S2 * S;
    const int v0 = var(k), v1 = var(k + 1);
    double d0 = 0.0, d1 = 0.0;  // d dt / d b
    // f = dt L:  f'' = dt'' L + dt' L'^T + L' dt'^T + dt L'',  L' = eps2 dQ, L'' = eps2 Q''.
    if (v0 >= 0) {
      if (!(r0 > 0.0)) return false;
      d0 = -h / (S2 * r0);
      const double dd = h * (1.0 / (S3 * b0) + 0.5 / (S2 * r0 * b0));
      values[v0] += obj_factor * (dd * L + 2.0 * eps2_ * d0 * dQ0 + eps2_ * dt * Q00_[k]);
    }
    if (v1 >= 0) {
      if (!(r1 > 0.0)) return false;
      d1 = -h / (S2 * r1);
      const double dd = h * (1.0 / (S3 * b1) + 0.5 / (S2 * r1 * b1));
      values[v1] += obj_factor * (dd * L + 2.0 * eps2_ * d1 * dQ1 + eps2_ * dt * Q11_[k]);
    }
    if (v0 >= 0 && v1 >= 0) {
      const double dd = h / (S3 * r0 * r1);
      values[off + v0] +=
          obj_factor * (dd * L + eps2_ * (d0 * dQ1 + d1 * dQ0) + eps2_ * dt * Q01_[k]);
    }
  }
  return true;
}

double PathNlp::motionTime(const double* x) const {
  double T = 0.0;
  for (int k = 0; k < N_; ++k) T += 2.0 * h_[k] / (std::sqrt(b(x, k)) + std::sqrt(b(x, k + 1)));
  return T;
}

void PathNlp::profile(const double* x, Solution& sol) const {
  sol.profile_kind = Solution::ProfileKind::kPiecewiseConstantAccel;
  sol.s = s_;
  sol.sdot.resize(N_ + 1);
  for (int k = 0; k <= N_; ++k) sol.sdot[k] = std::sqrt(std::max(b(x, k), 0.0));
}

void PathNlp::multipliers(const double* x, const double* lambda, Details& details) const {
  std::vector<double> ms(N_), mu1(N_, 0.0), mu2(N_, 0.0);
  std::vector<std::vector<double>> raw(n_, std::vector<double>(N_, 0.0));
  for (int k = 0; k < N_; ++k) {
    ms[k] = 0.5 * (s_[k] + s_[k + 1]);
    const double dt = 2.0 * h_[k] / (std::sqrt(b(x, k)) + std::sqrt(b(x, k + 1)));
    for (int e = 0; e < E_; ++e) {
      for (int i = 0; i < n_; ++i) {
        const double l = lambda[(E_ * k + e) * n_ + i];
        raw[i][k] += l;
        // lambda (tau_i - tau_max) matches mu (u - u_max) dt with u - u_max = (tau_i - tau_max)
        // / m_i: mu = lambda m_i / dt; the sign of lambda m_i tells the upper from the lower.
        const double lm = l * M_[e](i, k) / dt;
        if (lm > 0.0) mu1[k] += lm;
        else mu2[k] -= lm;
      }
    }
  }
  using MS = MultiplierSeries;
  details.multipliers.push_back({"mu1_upper", -1, MS::Side::kUpper, MS::Axis::kPath, ms, mu1});
  details.multipliers.push_back({"mu2_lower", -1, MS::Side::kLower, MS::Axis::kPath, ms, mu2});
  for (int i = 0; i < n_; ++i)
    details.multipliers.push_back({"torque_multiplier_j" + std::to_string(i), i, MS::Side::kBoth, MS::Axis::kPath, ms, raw[i]});
}

}  // namespace tebench::ipopt_detail
