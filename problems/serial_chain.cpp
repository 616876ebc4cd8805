#include "problems/serial_chain.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace tebench {
namespace {

// The small operators on scalars, 3-vectors and 3x3 matrices below are always inlined: GCC -O3
// left cross() and + on dual numbers as calls (a quarter of pathCoefficients' time in perf).
//
// Truncated Taylor series x(t) = sum_k c[k] t^k, k <= N. N = 1 is a dual number (value and first
// derivative), the order the path coefficients' s-derivatives need. Products are truncated
// convolutions; sin and cos follow the recurrences of s = sin x, c = cos x (s' = c x', c' = -s x'):
//   k s_k = sum_{j=1..k} j x_j c_{k-j},   k c_k = -sum_{j=1..k} j x_j s_{k-j}.
template <int N>
struct Taylor {
  std::array<double, N + 1> c{};
  Taylor() = default;
  Taylor(double v) { c[0] = v; }  // NOLINT: constants lift implicitly, as in any AD type
};
template <int N>
[[gnu::always_inline]] inline Taylor<N> operator+(const Taylor<N>& a, const Taylor<N>& b) {
  Taylor<N> r;
  for (int k = 0; k <= N; ++k) r.c[k] = a.c[k] + b.c[k];
  return r;
}
template <int N>
[[gnu::always_inline]] inline Taylor<N> operator-(const Taylor<N>& a, const Taylor<N>& b) {
  Taylor<N> r;
  for (int k = 0; k <= N; ++k) r.c[k] = a.c[k] - b.c[k];
  return r;
}
template <int N>
[[gnu::always_inline]] inline Taylor<N> operator-(const Taylor<N>& a) {
  Taylor<N> r;
  for (int k = 0; k <= N; ++k) r.c[k] = -a.c[k];
  return r;
}
template <int N>
[[gnu::always_inline]] inline Taylor<N> operator*(const Taylor<N>& a, const Taylor<N>& b) {
  Taylor<N> r;
  for (int k = 0; k <= N; ++k)
    for (int j = 0; j <= k; ++j) r.c[k] += a.c[j] * b.c[k - j];
  return r;
}
template <int N>
[[gnu::always_inline]] inline Taylor<N> operator*(double a, const Taylor<N>& b) {
  Taylor<N> r;
  for (int k = 0; k <= N; ++k) r.c[k] = a * b.c[k];
  return r;
}
template <int N>
[[gnu::always_inline]] inline Taylor<N> operator*(const Taylor<N>& a, double b) {
  return b * a;
}
template <int N>
void sincos(const Taylor<N>& x, Taylor<N>& s, Taylor<N>& c) {
  s.c[0] = std::sin(x.c[0]);
  c.c[0] = std::cos(x.c[0]);
  for (int k = 1; k <= N; ++k) {
    double sk = 0.0, ck = 0.0;
    for (int j = 1; j <= k; ++j) {
      sk += j * x.c[j] * c.c[k - j];
      ck -= j * x.c[j] * s.c[k - j];
    }
    s.c[k] = sk / k;
    c.c[k] = ck / k;
  }
}
inline void sincos(double x, double& s, double& c) {
  s = std::sin(x);
  c = std::cos(x);
}

using Dual = Taylor<1>;

// 3-vectors and 3x3 matrices over any of these scalars.
template <class T>
struct V3 {
  T x = 0.0, y = 0.0, z = 0.0;
};
template <class T>
[[gnu::always_inline]] inline V3<T> lift(const Eigen::Vector3d& v) {
  return {T(v.x()), T(v.y()), T(v.z())};
}
template <class T>
[[gnu::always_inline]] inline V3<T> operator+(const V3<T>& a, const V3<T>& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class T>
[[gnu::always_inline]] inline V3<T> operator-(const V3<T>& a, const V3<T>& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <class T>
[[gnu::always_inline]] inline V3<T> operator*(const T& s, const V3<T>& a) {
  return {s * a.x, s * a.y, s * a.z};
}
template <class T>
[[gnu::always_inline]] inline V3<T> scale(double s, const V3<T>& a) {
  return {s * a.x, s * a.y, s * a.z};
}
template <class T>
[[gnu::always_inline]] inline V3<T> cross(const V3<T>& a, const V3<T>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class T>
[[gnu::always_inline]] inline V3<T> cross(const Eigen::Vector3d& a, const V3<T>& b) {
  return {a.y() * b.z - a.z() * b.y, a.z() * b.x - a.x() * b.z, a.x() * b.y - a.y() * b.x};
}
template <class T>
[[gnu::always_inline]] inline T dot(const Eigen::Vector3d& a, const V3<T>& b) {
  return a.x() * b.x + a.y() * b.y + a.z() * b.z;
}
template <class T>
[[gnu::always_inline]] inline V3<T> mul(const Eigen::Matrix3d& A, const V3<T>& v) {
  return {A(0, 0) * v.x + A(0, 1) * v.y + A(0, 2) * v.z, A(1, 0) * v.x + A(1, 1) * v.y + A(1, 2) * v.z,
          A(2, 0) * v.x + A(2, 1) * v.y + A(2, 2) * v.z};
}
template <class T>
[[gnu::always_inline]] inline V3<T> mulT(const Eigen::Matrix3d& A, const V3<T>& v) {
  return {A(0, 0) * v.x + A(1, 0) * v.y + A(2, 0) * v.z, A(0, 1) * v.x + A(1, 1) * v.y + A(2, 1) * v.z,
          A(0, 2) * v.x + A(1, 2) * v.y + A(2, 2) * v.z};
}

// Whether a joint axis is exactly z (every DH joint's).
inline bool isUnitZ(const Eigen::Vector3d& a) { return a.x() == 0.0 && a.y() == 0.0 && a.z() == 1.0; }

// rodrigues() below about z: the formula's terms with a zero factor are exact zeros and left out,
// the result is the same bit for bit (a x v = (-v_y, v_x, 0), a . v = v_z).
template <class T>
[[gnu::always_inline]] inline V3<T> rodriguesZ(const T& s, const T& c, const V3<T>& v) {
  return {c * v.x - s * v.y, c * v.y + s * v.x, c * v.z + (T(1.0) - c) * v.z};
}

// Rotation by angle (sin s, cos c) about the unit axis a, applied to v (Rodrigues):
//   R v = c v + s (a x v) + (1 - c)(a . v) a;  R^T v is the same with s -> -s.
template <class T>
[[gnu::always_inline]] inline V3<T> rodrigues(const Eigen::Vector3d& a, const T& s, const T& c, const V3<T>& v) {
  if (isUnitZ(a)) return rodriguesZ(s, c, v);
  const T k = (T(1.0) - c) * dot(a, v);
  const V3<T> axv = cross(a, v);
  return {c * v.x + s * axv.x + k * a.x(), c * v.y + s * axv.y + k * a.y(), c * v.z + s * axv.z + k * a.z()};
}

// Per-body state of one RNEA pass.
template <class T>
struct BodyState {
  T s = 0.0, c = 1.0;       // sin, cos of a revolute joint's angle
  V3<T> r;                  // origin of J_i in J_{i-1}
  V3<T> w, dw, a;           // angular velocity, angular acceleration, linear acceleration of J_i's origin (J_i)
  V3<T> f, n;               // force and moment body i receives from body i-1, about J_i's origin (J_i)
};

// Maps a J_i vector into J_{i-1}, and back (b: a body state with the joint's sin s and cos c).
template <class T, class B>
[[gnu::always_inline]] inline V3<T> toParent(const SerialJoint& j, const B& b, const V3<T>& v) {
  if (j.type == SerialJoint::Type::kRevolute) return mul(j.pre_R, rodrigues(j.axis, b.s, b.c, v));
  return mul(j.pre_R, v);
}
template <class T, class B>
[[gnu::always_inline]] inline V3<T> toChild(const SerialJoint& j, const B& b, const V3<T>& v) {
  const V3<T> u = mulT(j.pre_R, v);
  if (j.type == SerialJoint::Type::kRevolute) return rodrigues(j.axis, -b.s, b.c, u);
  return u;
}

// tau = ID(q, v, a). q, v, a, tau are arrays of n scalars; body holds n states.
template <class T>
void rnea(const SerialChainSpec& spec, const T* q, const T* v, const T* a, bool with_gravity, T* tau,
          BodyState<T>* body) {
  const int n = static_cast<int>(spec.joints.size());
  V3<T> w0, dw0, a0;
  if (with_gravity) a0 = lift<T>(-spec.gravity);
  for (int i = 0; i < n; ++i) {
    const SerialJoint& j = spec.joints[static_cast<size_t>(i)];
    BodyState<T>& b = body[i];
    const V3<T>& wp = i ? body[i - 1].w : w0;
    const V3<T>& dwp = i ? body[i - 1].dw : dw0;
    const V3<T>& ap = i ? body[i - 1].a : a0;
    const V3<T> ax = lift<T>(j.axis);
    if (j.type == SerialJoint::Type::kRevolute) {
      sincos(q[i], b.s, b.c);
      b.r = lift<T>(j.pre_p);
    } else {
      b.r = lift<T>(j.pre_p) + q[i] * mul(j.pre_R, ax);
    }
    const V3<T> a_origin = ap + cross(dwp, b.r) + cross(wp, cross(wp, b.r));
    const V3<T> wpc = toChild(j, b, wp);
    if (j.type == SerialJoint::Type::kRevolute) {
      b.w = wpc + v[i] * ax;
      b.dw = toChild(j, b, dwp) + a[i] * ax + cross(wpc, v[i] * ax);
      b.a = toChild(j, b, a_origin);
    } else {
      b.w = wpc;
      b.dw = toChild(j, b, dwp);
      b.a = toChild(j, b, a_origin) + a[i] * ax + cross(b.w, scale(2.0, v[i] * ax));
    }
    const V3<T> com = lift<T>(j.com);
    const V3<T> acom = b.a + cross(b.dw, com) + cross(b.w, cross(b.w, com));
    b.f = scale(j.mass, acom);
    b.n = mul(j.inertia, b.dw) + cross(b.w, mul(j.inertia, b.w)) + cross(com, b.f);
  }
  for (int i = n - 1; i >= 0; --i) {
    const SerialJoint& j = spec.joints[static_cast<size_t>(i)];
    BodyState<T>& b = body[i];
    if (i + 1 < n) {
      const SerialJoint& jc = spec.joints[static_cast<size_t>(i + 1)];
      const BodyState<T>& bc = body[i + 1];
      const V3<T> fc = toParent(jc, bc, bc.f);
      b.f = b.f + fc;
      b.n = b.n + toParent(jc, bc, bc.n) + cross(bc.r, fc);
    }
    tau[i] = dot(j.axis, j.type == SerialJoint::Type::kRevolute ? b.n : b.f) + j.motor_inertia * a[i];
  }
}

template <class T>
struct Scratch {
  std::vector<T> q, v, a, tau;
  std::vector<BodyState<T>> body;
  explicit Scratch(int n = 0) { resize(n); }
  void resize(int n) {
    const size_t m = static_cast<size_t>(n);
    if (q.size() == m) return;
    q.assign(m, T(0.0));
    v.assign(m, T(0.0));
    a.assign(m, T(0.0));
    tau.assign(m, T(0.0));
    body.assign(m, BodyState<T>());
  }
  void run(const SerialChainSpec& spec, bool with_gravity) {
    rnea(spec, q.data(), v.data(), a.data(), with_gravity, tau.data(), body.data());
  }
};

// Scratch of the matrix route (const members have no workspace argument): one per thread.
template <class T>
Scratch<T>& threadScratch(int n) {
  thread_local Scratch<T> s;
  s.resize(n);
  return s;
}

// Dual number x + dx e.
Dual dual(double x, double dx) {
  Dual r;
  r.c[0] = x;
  r.c[1] = dx;
  return r;
}

template <class T>
struct M3 {
  std::array<T, 9> e{};  // row-major
  T& operator()(int r, int c) { return e[static_cast<size_t>(3 * r + c)]; }
  const T& operator()(int r, int c) const { return e[static_cast<size_t>(3 * r + c)]; }
};
template <class T>
[[gnu::always_inline]] inline M3<T> mul(const M3<T>& A, const Eigen::Matrix3d& B) {
  M3<T> R;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R(r, c) = B(0, c) * A(r, 0) + B(1, c) * A(r, 1) + B(2, c) * A(r, 2);
  return R;
}
template <class T>
[[gnu::always_inline]] inline M3<T> mul(const M3<T>& A, const M3<T>& B) {
  M3<T> R;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R(r, c) = A(r, 0) * B(0, c) + A(r, 1) * B(1, c) + A(r, 2) * B(2, c);
  return R;
}
template <class T>
[[gnu::always_inline]] inline V3<T> mul(const M3<T>& A, const V3<T>& v) {
  return {A(0, 0) * v.x + A(0, 1) * v.y + A(0, 2) * v.z, A(1, 0) * v.x + A(1, 1) * v.y + A(1, 2) * v.z,
          A(2, 0) * v.x + A(2, 1) * v.y + A(2, 2) * v.z};
}
template <class T>
[[gnu::always_inline]] inline V3<T> mul(const M3<T>& A, const Eigen::Vector3d& v) {
  return mul(A, lift<T>(v));
}

// Rotation matrix by (s, c) about the unit axis a: c I + s [a]x + (1 - c) a a^T.
template <class T>
M3<T> rotation(const Eigen::Vector3d& a, const T& s, const T& c) {
  M3<T> R;
  const T k = T(1.0) - c;
  for (int r = 0; r < 3; ++r)
    for (int col = 0; col < 3; ++col) R(r, col) = (a[r] * a[col]) * k;
  for (int d = 0; d < 3; ++d) R(d, d) = R(d, d) + c;
  R(0, 1) = R(0, 1) - a.z() * s;
  R(1, 0) = R(1, 0) + a.z() * s;
  R(0, 2) = R(0, 2) + a.y() * s;
  R(2, 0) = R(2, 0) - a.y() * s;
  R(1, 2) = R(1, 2) - a.x() * s;
  R(2, 1) = R(2, 1) + a.x() * s;
  return R;
}

// toParent / toChild of the path passes. A DH chain's pre_R is a rotation about x (standard DH
// with theta offsets 0; the identity at the base): its first row and column are (1, 0, 0)
// exactly, and the products with those entries are left out. Each remaining component is the
// same sum in the same order, its dropped terms exact zeros (at most the sign of a zero result
// differs), so the results are toParent's and toChild's bit for bit.
bool isXFrame(const Eigen::Matrix3d& R) {
  return R(0, 0) == 1.0 && R(0, 1) == 0.0 && R(0, 2) == 0.0 && R(1, 0) == 0.0 && R(2, 0) == 0.0;
}
// A joint's fixed frame data, copied into the pass's workspace: read there, the compiler need not
// reload them after every store into the bodies (the spec could alias those doubles).
struct PathFrame {
  Eigen::Matrix3d R;     // pre_R
  Eigen::Vector3d axis;  // unit, in J_i
  bool revolute = true, x_frame = false, z_axis = false;
  void set(const SerialJoint& j) {
    R = j.pre_R;
    axis = j.axis;
    revolute = j.type == SerialJoint::Type::kRevolute;
    x_frame = isXFrame(R);
    z_axis = isUnitZ(axis);
  }
  // rodrigues(axis, s, c, v), its z-axis case decided once per joint.
  template <class T>
  [[gnu::always_inline]] V3<T> rotate(const T& s, const T& c, const V3<T>& v) const {
    return z_axis ? rodriguesZ(s, c, v) : rodrigues(axis, s, c, v);
  }
};
// The joint axis' products in the passes, about z (PathFrame::z_axis) without the products by its
// exact zeros. With ax = (0, 0, 1), x ax = (±0, ±0, x), and every dropped term is such a zero
// added, so the numbers are the general expressions' (at most the sign of a zero result differs):
//   v + x ax                     = (v.x, v.y, v.z + x)
//   (v + y ax) + w x (x ax)      = (v.x + w.y x, v.y - w.x x, v.z + y)
//   ax . v                       = v.z
template <class T>
[[gnu::always_inline]] inline V3<T> plusAxis(const PathFrame& f, const V3<T>& ax, const V3<T>& v, const T& x) {
  if (f.z_axis) return {v.x, v.y, v.z + x};
  return v + x * ax;
}
template <class T>
[[gnu::always_inline]] inline V3<T> plusAxisAndCross(const PathFrame& f, const V3<T>& ax, const V3<T>& v, const T& y,
                                                     const V3<T>& w, const T& x) {
  if (f.z_axis) return {v.x + w.y * x, v.y - w.x * x, v.z + y};
  return v + y * ax + cross(w, x * ax);
}
template <class T>
[[gnu::always_inline]] inline T axisDot(const PathFrame& f, const Eigen::Vector3d& axis, const V3<T>& v) {
  if (f.z_axis) return v.z;
  return dot(axis, v);
}
template <class T, class B>
[[gnu::always_inline]] inline V3<T> pathToParent(const B& b, const V3<T>& v) {
  const PathFrame& f = b.frame;
  const V3<T> u = f.revolute ? f.rotate(b.s, b.c, v) : v;
  if (f.x_frame) return {u.x, f.R(1, 1) * u.y + f.R(1, 2) * u.z, f.R(2, 1) * u.y + f.R(2, 2) * u.z};
  return mul(f.R, u);
}
template <class T, class B>
[[gnu::always_inline]] inline V3<T> pathToChild(const B& b, const V3<T>& v) {
  const PathFrame& f = b.frame;
  const V3<T> u =
      f.x_frame ? V3<T>{v.x, f.R(1, 1) * v.y + f.R(2, 1) * v.z, f.R(1, 2) * v.y + f.R(2, 2) * v.z} : mulT(f.R, v);
  if (f.revolute) return f.rotate(-b.s, b.c, u);
  return u;
}

// The path route's three RNEA passes (g = ID(q, 0, 0), m = ID(q, 0, q') and c = ID(q, q', q''),
// m and c without gravity) in one sweep over the chain: each joint's sincos is taken once for
// the three, and the passes' known zeros are left out (the g pass has w = w' = 0 everywhere, only
// the base acceleration -gravity propagates; the m pass has w = 0). Every other operation is
// rnea()'s, in its order, so the results are rnea()'s bit for bit (a dropped term is an exact
// zero added: at most the sign of a zero result differs). The same template serves pathValues
// (T = double) and pathCoefficients (T = Dual), so the values are the value parts of the
// coefficients bit for bit (a dual operation's value part is the plain operation).
template <class T>
struct PathBody {
  T s = 0.0, c = 1.0;         // sin, cos of a revolute joint's angle (toChild, toParent)
  PathFrame frame;            // the joint's pre_R and axis (pathToChild, pathToParent)
  V3<T> r;                    // origin of J_i in J_{i-1}
  V3<T> ga, gf, gn;           // g pass: acceleration of J_i's origin, force, moment (J_i)
  V3<T> mdw, ma, mf, mn;      // m pass: angular acceleration, and as above
  V3<T> cw, cdw, ca, cf, cn;  // c pass: angular velocity, and as above
};

// q, dq (= q'), ddq (= q'') per joint in; g, m, c per joint out.
template <class T>
void pathPasses(const SerialChainSpec& spec, const T* q, const T* dq, const T* ddq, T* g, T* m, T* c,
                PathBody<T>* body) {
  const int n = static_cast<int>(spec.joints.size());
  const V3<T> a0 = lift<T>(-spec.gravity), zero;
  for (int i = 0; i < n; ++i) {
    const SerialJoint& j = spec.joints[static_cast<size_t>(i)];
    PathBody<T>& b = body[i];
    const bool rev = j.type == SerialJoint::Type::kRevolute;
    const V3<T> ax = lift<T>(j.axis), com = lift<T>(j.com);
    if (rev) {
      sincos(q[i], b.s, b.c);
      b.r = lift<T>(j.pre_p);
    } else {
      b.r = lift<T>(j.pre_p) + q[i] * mul(j.pre_R, ax);
    }
    const PathBody<T>* pb = i ? &body[i - 1] : nullptr;
    // g pass: the origin's acceleration is the parent's, in J_i; acom = a; n = com x f.
    b.ga = pathToChild(b, pb ? pb->ga : a0);
    b.gf = scale(j.mass, b.ga);
    b.gn = cross(com, b.gf);
    {  // m pass (w = 0)
      const V3<T>& dwp = pb ? pb->mdw : zero;
      const V3<T> a_origin = (pb ? pb->ma : zero) + cross(dwp, b.r);
      if (rev) {
        b.mdw = plusAxis(b.frame, ax, pathToChild(b, dwp), dq[i]);
        b.ma = pathToChild(b, a_origin);
      } else {
        b.mdw = pathToChild(b, dwp);
        b.ma = plusAxis(b.frame, ax, pathToChild(b, a_origin), dq[i]);
      }
      b.mf = scale(j.mass, b.ma + cross(b.mdw, com));
      b.mn = mul(j.inertia, b.mdw) + cross(com, b.mf);
    }
    {  // c pass: the general recursion
      const V3<T>& wp = pb ? pb->cw : zero;
      const V3<T>& dwp = pb ? pb->cdw : zero;
      const V3<T> a_origin = (pb ? pb->ca : zero) + cross(dwp, b.r) + cross(wp, cross(wp, b.r));
      const V3<T> wpc = pathToChild(b, wp);
      if (rev) {
        b.cw = plusAxis(b.frame, ax, wpc, dq[i]);
        b.cdw = plusAxisAndCross(b.frame, ax, pathToChild(b, dwp), ddq[i], wpc, dq[i]);
        b.ca = pathToChild(b, a_origin);
      } else {
        b.cw = wpc;
        b.cdw = pathToChild(b, dwp);
        b.ca = pathToChild(b, a_origin) + ddq[i] * ax + cross(b.cw, scale(2.0, dq[i] * ax));
      }
      const V3<T> acom = b.ca + cross(b.cdw, com) + cross(b.cw, cross(b.cw, com));
      b.cf = scale(j.mass, acom);
      b.cn = mul(j.inertia, b.cdw) + cross(b.cw, mul(j.inertia, b.cw)) + cross(com, b.cf);
    }
  }
  for (int i = n - 1; i >= 0; --i) {
    const SerialJoint& j = spec.joints[static_cast<size_t>(i)];
    PathBody<T>& b = body[i];
    if (i + 1 < n) {
      const PathBody<T>& bc = body[i + 1];
      const V3<T> gfc = pathToParent(bc, bc.gf), mfc = pathToParent(bc, bc.mf), cfc = pathToParent(bc, bc.cf);
      b.gf = b.gf + gfc;
      b.gn = b.gn + pathToParent(bc, bc.gn) + cross(bc.r, gfc);
      b.mf = b.mf + mfc;
      b.mn = b.mn + pathToParent(bc, bc.mn) + cross(bc.r, mfc);
      b.cf = b.cf + cfc;
      b.cn = b.cn + pathToParent(bc, bc.cn) + cross(bc.r, cfc);
    }
    const bool rev = j.type == SerialJoint::Type::kRevolute;
    g[i] = axisDot(b.frame, j.axis, rev ? b.gn : b.gf);
    m[i] = axisDot(b.frame, j.axis, rev ? b.mn : b.mf) + j.motor_inertia * dq[i];
    c[i] = axisDot(b.frame, j.axis, rev ? b.cn : b.cf) + j.motor_inertia * ddq[i];
  }
}

// pathTorque's pass: rnea<double>(q, v, a) with gravity, through the path passes' frames
// (pathToChild, pathToParent: their x-frame and z-axis shortcuts). Every other operation is
// rnea()'s in its order, so tau is rnea()'s bit for bit (a dropped term is an exact zero added: at
// most the sign of a zero result differs).
struct TorqueBody {
  double s = 0.0, c = 1.0;
  PathFrame frame;
  V3<double> r, w, dw, a, f, n;
};
void torquePass(const SerialChainSpec& spec, const double* q, const double* v, const double* a, double* tau,
                TorqueBody* body) {
  using V = V3<double>;
  const int n = static_cast<int>(spec.joints.size());
  const V a0 = lift<double>(-spec.gravity), zero;
  for (int i = 0; i < n; ++i) {
    const SerialJoint& j = spec.joints[static_cast<size_t>(i)];
    TorqueBody& b = body[i];
    const bool rev = j.type == SerialJoint::Type::kRevolute;
    const V ax = lift<double>(j.axis), com = lift<double>(j.com);
    if (rev) {
      sincos(q[i], b.s, b.c);
      b.r = lift<double>(j.pre_p);
    } else {
      b.r = lift<double>(j.pre_p) + q[i] * mul(j.pre_R, ax);
    }
    const TorqueBody* pb = i ? &body[i - 1] : nullptr;
    const V& wp = pb ? pb->w : zero;
    const V& dwp = pb ? pb->dw : zero;
    const V a_origin = (pb ? pb->a : a0) + cross(dwp, b.r) + cross(wp, cross(wp, b.r));
    const V wpc = pathToChild(b, wp);
    if (rev) {
      b.w = plusAxis(b.frame, ax, wpc, v[i]);
      b.dw = plusAxisAndCross(b.frame, ax, pathToChild(b, dwp), a[i], wpc, v[i]);
      b.a = pathToChild(b, a_origin);
    } else {
      b.w = wpc;
      b.dw = pathToChild(b, dwp);
      b.a = pathToChild(b, a_origin) + a[i] * ax + cross(b.w, scale(2.0, v[i] * ax));
    }
    const V acom = b.a + cross(b.dw, com) + cross(b.w, cross(b.w, com));
    b.f = scale(j.mass, acom);
    b.n = mul(j.inertia, b.dw) + cross(b.w, mul(j.inertia, b.w)) + cross(com, b.f);
  }
  for (int i = n - 1; i >= 0; --i) {
    const SerialJoint& j = spec.joints[static_cast<size_t>(i)];
    TorqueBody& b = body[i];
    if (i + 1 < n) {
      const TorqueBody& bc = body[i + 1];
      const V fc = pathToParent(bc, bc.f);
      b.f = b.f + fc;
      b.n = b.n + pathToParent(bc, bc.n) + cross(bc.r, fc);
    }
    tau[i] = axisDot(b.frame, j.axis, j.type == SerialJoint::Type::kRevolute ? b.n : b.f) + j.motor_inertia * a[i];
  }
}
// The bodies' frames are the chain's, set once when its workspace is made (makeWorkspace: a
// workspace serves the chain that made it).
template <class Body>
void setFrames(const SerialChainSpec& spec, std::vector<Body>& body) {
  for (size_t i = 0; i < body.size(); ++i) body[i].frame.set(spec.joints[i]);
}
struct TorqueScratch {
  std::vector<double> q, v, a, tau;
  std::vector<TorqueBody> body;
  explicit TorqueScratch(const SerialChainSpec& spec)
      : q(spec.joints.size()), v(q), a(q), tau(q), body(spec.joints.size()) {
    setFrames(spec, body);
  }
};

template <class T>
struct PathScratch {
  std::vector<T> q, dq, ddq, g, m, c;
  std::vector<PathBody<T>> body;
  explicit PathScratch(const SerialChainSpec& spec)
      : q(spec.joints.size()), dq(q), ddq(q), g(q), m(q), c(q), body(spec.joints.size()) {
    setFrames(spec, body);
  }
  void run(const SerialChainSpec& spec) {
    pathPasses(spec, q.data(), dq.data(), ddq.data(), g.data(), m.data(), c.data(), body.data());
  }
};

struct SerialChainWorkspace final : RobotWorkspace {
  PathScratch<Dual> dual;     // pathCoefficients
  PathScratch<double> value;  // pathValues
  TorqueScratch torque;       // pathTorque
  explicit SerialChainWorkspace(const SerialChainSpec& spec) : dual(spec), value(spec), torque(spec) {}
};

// A rotation(z, s, c) (every DH joint's): mul(A, rotation(z, s, c)) without the products by the
// matrix's exact zeros, 15 products instead of 27. The numbers are the full product's (an exact 0
// added to a sum changes at most the sign of a zero result), including its (2, 2) entry
// (1 - c) + c, which is 1 only up to rounding.
template <class T>
[[gnu::always_inline]] inline M3<T> mulRotationZ(const M3<T>& A, const T& s, const T& c) {
  const T k = (T(1.0) - c) + c;
  const T ms = -s;
  M3<T> R;
  for (int r = 0; r < 3; ++r) {
    R(r, 0) = A(r, 0) * c + A(r, 1) * s;
    R(r, 1) = A(r, 0) * ms + A(r, 1) * c;
    R(r, 2) = A(r, 2) * k;
  }
  return R;
}
// R Rot(axis, s, c): a revolute joint's turn applied to the frame before it.
template <class T>
[[gnu::always_inline]] inline M3<T> turned(const M3<T>& R, const Eigen::Vector3d& axis, const T& s, const T& c) {
  return isUnitZ(axis) ? mulRotationZ(R, s, c) : mul(R, rotation(axis, s, c));
}

// Pose of J_i in the base frame for every i (and the tool), with scalar T.
template <class T>
void forwardKinematics(const SerialChainSpec& spec, const T* q, std::vector<M3<T>>* Rs, std::vector<V3<T>>* ps,
                       M3<T>& R_tool, V3<T>& p_tool) {
  M3<T> R;
  for (int d = 0; d < 3; ++d) R(d, d) = T(1.0);
  V3<T> p;
  for (size_t i = 0; i < spec.joints.size(); ++i) {
    const SerialJoint& j = spec.joints[i];
    p = p + mul(R, j.pre_p);
    R = mul(R, j.pre_R);
    if (j.type == SerialJoint::Type::kRevolute) {
      T s, c;
      sincos(q[i], s, c);
      R = turned(R, j.axis, s, c);
    } else {
      p = p + q[i] * mul(R, j.axis);
    }
    if (Rs) (*Rs)[i] = R;
    if (ps) (*ps)[i] = p;
  }
  p_tool = p + mul(R, spec.tool_p);
  R_tool = mul(R, spec.tool_R);
}

void checkSpec(const SerialChainSpec& spec) {
  if (spec.joints.empty()) throw std::invalid_argument("a serial chain needs at least one joint");
  for (size_t i = 0; i < spec.joints.size(); ++i) {
    const SerialJoint& j = spec.joints[i];
    const std::string who = "joint " + std::to_string(i + 1) + (j.name.empty() ? "" : " (" + j.name + ")");
    if (!(std::abs(j.axis.norm() - 1.0) < 1e-9)) throw std::invalid_argument(who + ": axis is not a unit vector");
    if (!((j.pre_R.transpose() * j.pre_R - Eigen::Matrix3d::Identity()).norm() < 1e-9 && j.pre_R.determinant() > 0))
      throw std::invalid_argument(who + ": fixed transform is not a rotation");
    if (!(j.mass >= 0.0)) throw std::invalid_argument(who + ": mass " + std::to_string(j.mass) + " is negative");
    if (!(j.motor_inertia >= 0.0)) throw std::invalid_argument(who + ": motor inertia is negative");
    const double scale = std::max(1.0, j.inertia.norm());
    if (!((j.inertia - j.inertia.transpose()).norm() <= 1e-12 * scale))
      throw std::invalid_argument(who + ": inertia tensor is not symmetric");
    const double lmin = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(j.inertia).eigenvalues().minCoeff();
    if (lmin < -1e-12 * scale)
      throw std::invalid_argument(who + ": inertia tensor is not positive semidefinite (smallest eigenvalue " +
                                  std::to_string(lmin) + ")");
  }
}

}  // namespace

SerialChainSpec chainFromDH(const std::vector<DHRow>& rows, bool modified, const Eigen::Vector3d& gravity,
                            const Eigen::Matrix3d& tool_R, const Eigen::Vector3d& tool_p) {
  using Eigen::AngleAxisd;
  using Eigen::Vector3d;
  SerialChainSpec spec;
  spec.gravity = gravity;
  // Fixed transform (R, p) of a DH product with theta and d set to their offsets.
  auto rotX = [](double t) { return Eigen::Matrix3d(AngleAxisd(t, Vector3d::UnitX())); };
  auto rotZ = [](double t) { return Eigen::Matrix3d(AngleAxisd(t, Vector3d::UnitZ())); };
  Eigen::Matrix3d carry_R = Eigen::Matrix3d::Identity();  // standard DH: previous row's trailing part
  Vector3d carry_p = Vector3d::Zero();
  for (const DHRow& r : rows) {
    SerialJoint j;
    j.type = r.prismatic ? SerialJoint::Type::kPrismatic : SerialJoint::Type::kRevolute;
    j.name = r.name;
    j.axis = Vector3d::UnitZ();
    j.mass = r.mass;
    j.motor_inertia = r.motor_inertia;
    // The joint moves about (along) z first: Rz(q) and Tz(q) commute with Rz(theta0) Tz(d0).
    const Eigen::Matrix3d Rz = rotZ(r.theta);
    const Vector3d pz(0.0, 0.0, r.d);
    if (!modified) {
      // T_i = motion * Rz(theta0) Tz(d0) Tx(a) Rx(alpha): the trailing part carries to the next joint
      // and maps the link's DH frame into J_i.
      j.pre_R = carry_R;
      j.pre_p = carry_p;
      const Eigen::Matrix3d post_R = Rz * rotX(r.alpha);
      const Vector3d post_p = pz + Rz * Vector3d(r.a, 0.0, 0.0);
      j.com = post_R * r.com + post_p;
      j.inertia = post_R * r.inertia * post_R.transpose();
      carry_R = post_R;
      carry_p = post_p;
    } else {
      // T_i = Rx(alpha) Tx(a) Rz(theta0) Tz(d0) * motion: the link's DH frame is J_i.
      j.pre_R = rotX(r.alpha) * Rz;
      j.pre_p = Vector3d(r.a, 0.0, 0.0) + rotX(r.alpha) * pz;
      j.com = r.com;
      j.inertia = r.inertia;
    }
    spec.joints.push_back(j);
  }
  if (!modified) {
    spec.tool_R = carry_R * tool_R;
    spec.tool_p = carry_p + carry_R * tool_p;
  } else {
    spec.tool_R = tool_R;
    spec.tool_p = tool_p;
  }
  return spec;
}

SerialChain::SerialChain(SerialChainSpec spec, std::string type_name)
    : spec_(std::move(spec)), type_name_(std::move(type_name)), n_(static_cast<int>(spec_.joints.size())) {
  checkSpec(spec_);
  if (spec_.task_dimension != 0 && spec_.task_dimension != 2 && spec_.task_dimension != 3 &&
      spec_.task_dimension != 6)
    throw std::invalid_argument("task dimension must be 2, 3 or 6");
  // M(q) = sum of body contributions is positive semidefinite for any inertial data; it is
  // positive definite unless some joint moves no mass (a massless chain end, a joint whose axis
  // passes through a point mass). Checked at q = 0 (a singular M there is singular on a set of q).
  MatrixXd M(n_, n_);
  inertia(VectorXd::Zero(n_), M);
  Eigen::LLT<MatrixXd> llt(M);
  if (llt.info() != Eigen::Success || M.diagonal().minCoeff() <= 1e-12 * std::max(1.0, M.diagonal().maxCoeff()))
    throw std::invalid_argument("the joint-space inertia matrix is singular at q = 0 (a joint moves no inertia)");
  // Planar: every joint axis, in the base frame at q = 0, along z (revolute) or in the xy plane
  // (prismatic). Tolerance: rounding of axes built from DH angles such as pi/2.
  constexpr double kAxisTol = 1e-12;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  planar_ = true;
  for (const SerialJoint& j : spec_.joints) {
    R = R * j.pre_R;
    const double az = std::abs((R * j.axis).normalized().z());
    if (j.type == SerialJoint::Type::kRevolute ? az < 1.0 - kAxisTol : az > kAxisTol) planar_ = false;
  }
}

void SerialChain::inverseDynamics(const VectorXd& q, const VectorXd& v, const VectorXd& a, VectorXd& tau) const {
  auto& s = threadScratch<double>(n_);
  for (int i = 0; i < n_; ++i) {
    s.q[static_cast<size_t>(i)] = q[i];
    s.v[static_cast<size_t>(i)] = v[i];
    s.a[static_cast<size_t>(i)] = a[i];
  }
  s.run(spec_, true);
  for (int i = 0; i < n_; ++i) tau[i] = s.tau[static_cast<size_t>(i)];
}

void SerialChain::inertia(const VectorXd& q, MatrixXd& M) const {
  auto& s = threadScratch<double>(n_);
  for (int i = 0; i < n_; ++i) {
    s.q[static_cast<size_t>(i)] = q[i];
    s.v[static_cast<size_t>(i)] = 0.0;
  }
  for (int col = 0; col < n_; ++col) {
    for (int i = 0; i < n_; ++i) s.a[static_cast<size_t>(i)] = i == col ? 1.0 : 0.0;
    s.run(spec_, false);
    for (int i = 0; i < n_; ++i) M(i, col) = s.tau[static_cast<size_t>(i)];
  }
  // The RNEA gives M(i, j) and M(j, i) by different sums; make the rounding symmetric.
  for (int i = 0; i < n_; ++i)
    for (int j = i + 1; j < n_; ++j) M(i, j) = M(j, i) = 0.5 * (M(i, j) + M(j, i));
}

void SerialChain::velocityProduct(const VectorXd& q, const VectorXd& v, VectorXd& h) const {
  auto& s = threadScratch<double>(n_);
  for (int i = 0; i < n_; ++i) {
    s.q[static_cast<size_t>(i)] = q[i];
    s.v[static_cast<size_t>(i)] = v[i];
    s.a[static_cast<size_t>(i)] = 0.0;
  }
  s.run(spec_, false);
  for (int i = 0; i < n_; ++i) h[i] = s.tau[static_cast<size_t>(i)];
}

void SerialChain::gravity(const VectorXd& q, VectorXd& g) const {
  auto& s = threadScratch<double>(n_);
  for (int i = 0; i < n_; ++i) {
    s.q[static_cast<size_t>(i)] = q[i];
    s.v[static_cast<size_t>(i)] = 0.0;
    s.a[static_cast<size_t>(i)] = 0.0;
  }
  s.run(spec_, true);
  for (int i = 0; i < n_; ++i) g[i] = s.tau[static_cast<size_t>(i)];
}

void SerialChain::derivativesAlong(const VectorXd& q, const VectorXd& v, const VectorXd& dq, MatrixXd& dM,
                                   VectorXd& dh, VectorXd& dg) const {
  // Without gravity the RNEA is M a + h, so its dual part along q + dq e is dM a + dh.
  auto& s = threadScratch<Dual>(n_);
  for (int i = 0; i < n_; ++i) {
    s.q[static_cast<size_t>(i)] = dual(q[i], dq[i]);
    s.v[static_cast<size_t>(i)] = 0.0;
  }
  for (int col = 0; col < n_; ++col) {
    for (int i = 0; i < n_; ++i) s.a[static_cast<size_t>(i)] = i == col ? 1.0 : 0.0;
    s.run(spec_, false);
    for (int i = 0; i < n_; ++i) dM(i, col) = s.tau[static_cast<size_t>(i)].c[1];
  }
  for (int i = 0; i < n_; ++i)
    for (int j = i + 1; j < n_; ++j) dM(i, j) = dM(j, i) = 0.5 * (dM(i, j) + dM(j, i));
  for (int i = 0; i < n_; ++i) {
    s.v[static_cast<size_t>(i)] = v[i];
    s.a[static_cast<size_t>(i)] = 0.0;
  }
  s.run(spec_, false);
  for (int i = 0; i < n_; ++i) dh[i] = s.tau[static_cast<size_t>(i)].c[1];
  for (int i = 0; i < n_; ++i) s.v[static_cast<size_t>(i)] = 0.0;
  s.run(spec_, true);
  for (int i = 0; i < n_; ++i) dg[i] = s.tau[static_cast<size_t>(i)].c[1];
}

std::unique_ptr<RobotWorkspace> SerialChain::makeWorkspace() const {
  return std::make_unique<SerialChainWorkspace>(spec_);
}

void SerialChain::pathCoefficients(const PathDerivatives& d, PathCoefficients& out, RobotWorkspace& base) const {
  auto& ws = static_cast<SerialChainWorkspace&>(base).dual;
  // Along s: q -> q + q' e, q' -> q' + q'' e, q'' -> q'' + q''' e, and each result's dual part is
  // its s-derivative. m and c without gravity: ID(q, 0, q') - g is the gravity-free RNEA (it is
  // linear in the base acceleration), which saves the subtraction and its rounding.
  for (int i = 0; i < n_; ++i) {
    const size_t k = static_cast<size_t>(i);
    ws.q[k] = dual(d.q[i], d.dq[i]);
    ws.dq[k] = dual(d.dq[i], d.ddq[i]);
    ws.ddq[k] = dual(d.ddq[i], d.dddq[i]);
  }
  ws.run(spec_);
  for (int i = 0; i < n_; ++i) {
    const size_t k = static_cast<size_t>(i);
    out.g[i] = ws.g[k].c[0];
    out.dg[i] = ws.g[k].c[1];
    out.m[i] = ws.m[k].c[0];
    out.dm[i] = ws.m[k].c[1];
    out.c[i] = ws.c[k].c[0];
    out.dc[i] = ws.c[k].c[1];
  }
}

void SerialChain::pathValues(const PathDerivatives& d, PathCoefficients& out, RobotWorkspace& base) const {
  auto& ws = static_cast<SerialChainWorkspace&>(base).value;
  for (int i = 0; i < n_; ++i) {
    const size_t k = static_cast<size_t>(i);
    ws.q[k] = d.q[i];
    ws.dq[k] = d.dq[i];
    ws.ddq[k] = d.ddq[i];
  }
  ws.run(spec_);
  for (int i = 0; i < n_; ++i) {
    const size_t k = static_cast<size_t>(i);
    out.g[i] = ws.g[k];
    out.m[i] = ws.m[k];
    out.c[i] = ws.c[k];
    out.dg[i] = out.dm[i] = out.dc[i] = std::numeric_limits<double>::quiet_NaN();  // not computed
  }
}

void SerialChain::pathTorque(const PathDerivatives& d, double a, double b, PathCoefficients&, VectorXd& tau,
                             RobotWorkspace& base) const {
  auto& ws = static_cast<SerialChainWorkspace&>(base).torque;
  const double v = std::sqrt(b);
  for (int i = 0; i < n_; ++i) {
    const size_t k = static_cast<size_t>(i);
    ws.q[k] = d.q[i];
    ws.v[k] = d.dq[i] * v;
    ws.a[k] = d.dq[i] * a + d.ddq[i] * b;
  }
  torquePass(spec_, ws.q.data(), ws.v.data(), ws.a.data(), ws.tau.data(), ws.body.data());
  for (int i = 0; i < n_; ++i) tau[i] = ws.tau[static_cast<size_t>(i)];
}

std::string SerialChain::jointUnit(int i) const {
  return spec_.joints.at(static_cast<size_t>(i)).type == SerialJoint::Type::kPrismatic ? "m" : "rad";
}

int SerialChain::taskDimension() const {
  if (spec_.task_dimension) return spec_.task_dimension;
  return n_ >= 6 ? 6 : std::min(n_, 3);
}

void SerialChain::toolPose(const VectorXd& q, Eigen::Vector3d& p, Eigen::Matrix3d& R) const {
  auto& s = threadScratch<double>(n_);
  for (int i = 0; i < n_; ++i) s.q[static_cast<size_t>(i)] = q[i];
  M3<double> Rt;
  V3<double> pt;
  forwardKinematics<double>(spec_, s.q.data(), nullptr, nullptr, Rt, pt);
  p = Eigen::Vector3d(pt.x, pt.y, pt.z);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R(r, c) = Rt(r, c);
}

void SerialChain::jacobian(const VectorXd& q, Jacobian& J) const {
  Eigen::Vector3d p;
  Eigen::Matrix3d R;
  poseAndJacobian(q, p, R, J);
}

void SerialChain::poseAndJacobian(const VectorXd& q, Eigen::Vector3d& p, Eigen::Matrix3d& R, Jacobian& J) const {
  thread_local std::vector<M3<double>> Rs;
  thread_local std::vector<V3<double>> ps;
  Rs.resize(static_cast<size_t>(n_));
  ps.resize(static_cast<size_t>(n_));
  auto& s = threadScratch<double>(n_);
  for (int i = 0; i < n_; ++i) s.q[static_cast<size_t>(i)] = q[i];
  M3<double> Rt;
  V3<double> pt;
  forwardKinematics<double>(spec_, s.q.data(), &Rs, &ps, Rt, pt);
  for (int i = 0; i < n_; ++i) {
    const size_t k = static_cast<size_t>(i);
    const SerialJoint& j = spec_.joints[k];
    const V3<double> z = mul(Rs[k], j.axis);
    if (j.type == SerialJoint::Type::kRevolute) {
      const V3<double> lin = cross(z, pt - ps[k]);
      J.col(i) << lin.x, lin.y, lin.z, z.x, z.y, z.z;
    } else {
      J.col(i) << z.x, z.y, z.z, 0.0, 0.0, 0.0;
    }
  }
  p = Eigen::Vector3d(pt.x, pt.y, pt.z);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R(r, c) = Rt(r, c);
}

namespace {

// A vector u fixed in a body turning at w (base frame; dw, ddw its s-derivatives) and its
// s-derivatives: u' = w x u, u'' = w' x u + w x u', u''' = w'' x u + 2 w' x u' + w x u''.
struct Attached {
  V3<double> u, du, ddu, dddu;
};
template <bool kThird>
Attached attached(const V3<double>& u, const V3<double>& w, const V3<double>& dw, const V3<double>& ddw) {
  Attached a;
  a.u = u;
  a.du = cross(w, u);
  a.ddu = cross(dw, u) + cross(w, a.du);
  if constexpr (kThird) a.dddu = cross(ddw, u) + scale(2.0, cross(dw, a.du)) + cross(w, a.ddu);
  return a;
}

// The tool jet by differentiating the forward kinematics along the path, joint by joint in the
// base frame (the RNEA's forward recursion with one order more). With J_{i-1} turning at w (and
// w', w''), the offset r = R_{i-1} pre_p and the joint axis z = R_{i-1} pre_R axis are fixed in
// J_{i-1}, so their derivatives are attached()'s, and
//   revolute:  w_i = w + z q',  w_i' = w' + z q'' + z' q',  w_i'' = w'' + z q''' + 2 z' q'' + z'' q';
//   prismatic: the origin gains z q and its derivatives by the product rule, w is unchanged.
// p and R are forwardKinematics<double>'s operations in its order (toolPose's numbers bit for
// bit; a zero offset, whose terms are exact zeros, is skipped). Without kThird, p''' and w'' are
// left out; nothing of lower order depends on them.
template <bool kThird>
void toolJetOf(const SerialChainSpec& spec, const PathDerivatives& d, ToolJet& out) {
  using V = V3<double>;
  M3<double> R;
  for (int k = 0; k < 3; ++k) R(k, k) = 1.0;
  V p, dp, ddp, dddp, w, dw, ddw;
  auto move = [&](const Attached& r) {
    p = p + r.u;
    dp = dp + r.du;
    ddp = ddp + r.ddu;
    if constexpr (kThird) dddp = dddp + r.dddu;
  };
  for (size_t k = 0; k < spec.joints.size(); ++k) {
    const SerialJoint& j = spec.joints[k];
    const auto i = static_cast<Eigen::Index>(k);
    const double q = d.q[i], dq = d.dq[i], ddq = d.ddq[i];
    if (!j.pre_p.isZero(0.0)) move(attached<kThird>(mul(R, j.pre_p), w, dw, ddw));  // else exact zeros
    R = mul(R, j.pre_R);
    const Attached z = attached<kThird>(mul(R, j.axis), w, dw, ddw);
    if (j.type == SerialJoint::Type::kRevolute) {
      double s, c;
      sincos(q, s, c);
      R = turned(R, j.axis, s, c);
      if constexpr (kThird) ddw = ddw + scale(d.dddq[i], z.u) + scale(2.0 * ddq, z.du) + scale(dq, z.ddu);
      dw = dw + scale(ddq, z.u) + scale(dq, z.du);
      w = w + scale(dq, z.u);
    } else {
      p = p + q * z.u;
      dp = dp + scale(q, z.du) + scale(dq, z.u);
      ddp = ddp + scale(q, z.ddu) + scale(2.0 * dq, z.du) + scale(ddq, z.u);
      if constexpr (kThird)
        dddp = dddp + scale(q, z.dddu) + scale(3.0 * dq, z.ddu) + scale(3.0 * ddq, z.du) + scale(d.dddq[i], z.u);
    }
  }
  if (!spec.tool_p.isZero(0.0)) move(attached<kThird>(mul(R, spec.tool_p), w, dw, ddw));
  R = mul(R, spec.tool_R);
  auto eig = [](const V& v) { return Eigen::Vector3d(v.x, v.y, v.z); };
  out.p = eig(p);
  out.dp = eig(dp);
  out.ddp = eig(ddp);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out.R(r, c) = R(r, c);
  out.w = eig(w);
  out.dw = eig(dw);
  if constexpr (kThird) {
    out.dddp = eig(dddp);
    out.ddw = eig(ddw);
  }
}

}  // namespace

void SerialChain::toolJet(const PathDerivatives& d, ToolJet& out) const { toolJetOf<true>(spec_, d, out); }

void SerialChain::toolJetSecondOrder(const PathDerivatives& d, ToolJet& out) const {
  toolJetOf<false>(spec_, d, out);
}

}  // namespace tebench
