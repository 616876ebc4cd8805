#include "methods/bangbang/bangbang.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <functional>
#include <limits>
#include <sstream>
#include <vector>

#include "methods/common/cvode_integrator.h"
#include "methods/common/limit_check.h"

namespace tebench {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A joint's torque may pass its limit by this much (relative to PathProblem::torqueLimitScale)
// before the root function reports it. It keeps a constraint that has just stopped being active
// (or the partner constraint at a switching point, where both are exactly at their limits) from
// re-triggering on rounding noise; the resulting violation and motion-time change are ~1e-12
// relative, far below any tolerance a test or benchmark uses.
constexpr double kTorqueRootSlack = 1e-12;
// Likewise a joint speed may pass its limit by this much (relative) before the root function
// reports it: an arc that starts on the cap at a velocity switching point and leaves it below,
// tangentially, would otherwise "reach" it again on rounding (measured: random regression seed 138
// at rtol 1e-10, the switching point rejected).
constexpr double kVelocityRootSlack = 1e-12;
// Bisection on F(s) for switching points stops at this width, relative to s_f.
constexpr double kBisectRelTol = 1e-13;
// One-sided MVC values at a kink or path breakpoint are taken this far (relative to s_f) from it.
constexpr double kSideRelStep = 1e-11;
// At a zero-inertia point s* the arcs start this far (relative to s_f) either side of it, on
// the line b = b* + 2 a* (s - s*) through the singular point (Pham 2014). The line differs from
// the optimal profile by O(step^2 b''), which changes the motion time by ~1e-12 relative.
constexpr double kZipRelStep = 1e-6;
// An arc that reaches the MVC, or on which CVODE fails, within kZipCatchRelS s_f of a
// zero-inertia point s* and within kZipCatchRelB b* of its b*, is passing through the singular
// point: it is bridged over it along straight lines in b to the far start of that point's arcs and
// continued there (the integration cannot pass s*: s'' = 0/0 there and the arc is stiff nearby).
constexpr double kZipCatchRelS = 1e-3;
constexpr double kZipCatchRelB = 1e-2;
// ... provided the bridge's torques stay within the limits up to this (relative to
// PathProblem::torqueLimitScale), checked at kBridgeChecks points per straight piece. The line
// has the singular slope only at s*; at a distance d from it the torque error is O(d), so only
// arcs that end next to the singular line are bridged (those stopped kZipRelStep s_f before s*
// give errors ~1e-12); the others go through the ordinary switching-point search, whose arcs
// start on the line. The tolerance is below the evaluator's feasibility tolerance 1e-6.
constexpr double kBridgeTorqueTol = 1e-8;
// An arc that arrives kZipRelStep s_f before a zero-inertia point (in its direction) above the
// singular line, or on the zero-inertia joint's own limit, is stopped there: it cannot pass s*
// (the point caps b at b*, and on that joint's limit s'' = 0/0 at s*, the arcs diverging like
// |s - s*|^(-2 c / m') next to it when 2 c / m' > 0, as on a reversing path).
constexpr double kZipLineRelTol = 1e-9;
// An arc whose b exceeds this multiple of the MVC (or of kBlowUpCeiling times the largest finite
// b the problem knows of, where the MVC is unbounded) is diverging: numerical_failure.
constexpr double kBlowUpFactor = 4.0;
constexpr double kBlowUpCeiling = 1e6;
// ... unless a zero-inertia point lies this close ahead (relative to s_f): then the arc diverges
// into it (like |s - s*|^(-k)) and is stopped as if it had met the MVC.
constexpr double kZipDivergeRelS = 1e-2;
// Relative slack of the test whether s'' on a velocity cap is admissible (riding it).
constexpr double kRideRelTol = 1e-9;
constexpr int kBridgeChecks = 8;
// The refinement of a crossing (refineCrossing): at most this many Newton steps, each at most this
// far (relative to s_f).
constexpr int kCrossRefineSteps = 4;
constexpr double kCrossRefineRelS = 1e-6;
// The profile's refinement (writeProfile): intervals whose reading exceeds a limit by more than
// this (relative) are halved, at most kRefineDepth times (an interval's Hermite error falls as h^3).
constexpr double kRefineTarget = 1e-7;
constexpr int kRefineDepth = 5;
// CVODE's stop time when none is wanted (beyond any arc's time).
constexpr double kNoStopTime = 1e300;
// Two candidate switching points closer than this (relative to s_f) are the same point.
constexpr double kSameRelS = 1e-9;
// Integration steps of one arc before it is declared a failure.
constexpr long kMaxStepsPerArc = 2000000;
// Constraint switches within one arc before it is declared a failure (chattering).
constexpr int kMaxSwitchesPerArc = 10000;

enum class SwitchType { kTangent = 0, kVelocity = 1, kDiscontinuous = 2, kZeroInertia = 3 };
const char* toString(SwitchType t) {
  switch (t) {
    case SwitchType::kVelocity: return "velocity";
    case SwitchType::kTangent: return "tangent";
    case SwitchType::kDiscontinuous: return "discontinuous";
    case SwitchType::kZeroInertia: return "zero-inertia";
  }
  return "?";
}

// The active constraint of an arc: s'' = (tau_lim - c_j b - g_j) / m_j (a torque limit), or,
// with velocity = true, the velocity cap of joint j ridden as a boundary arc:
// b = (v_j / q'_j)^2, s'' = b'/2 = -v_j^2 q''_j / q'_j^3.
struct Constraint {
  int joint = -1;
  double tau_lim = 0.0;
  bool velocity = false;
};

// A sample of a phase-plane curve, s increasing along a Curve. al, ar: s'' just left and right of
// the sample (they differ at junctions); seg: the constraint active on [this sample, next sample];
// t: time along the curve.
struct Node {
  double s, b, al, ar, t;
  Constraint seg;
  bool junction;
};
using Curve = std::vector<Node>;

// Index k with c[k].s <= s < c[k+1].s (clamped to the valid interval range).
size_t findInterval(const Curve& c, double s) {
  size_t lo = 0, hi = c.size() - 1;
  while (hi - lo > 1) {
    const size_t mid = (lo + hi) / 2;
    if (c[mid].s <= s) lo = mid; else hi = mid;
  }
  return lo;
}

// b(s) on a curve: cubic Hermite per interval with db/ds = 2 s'' at its ends (C1 inside, exact at
// the samples). Constant extension outside the curve's range.
double hermiteB(const Curve& c, size_t k, double s) {
  const Node& n0 = c[k];
  const Node& n1 = c[k + 1];
  const double h = n1.s - n0.s;
  const double x = (s - n0.s) / h;
  const double h00 = (1 + 2 * x) * (1 - x) * (1 - x), h10 = x * (1 - x) * (1 - x);
  const double h01 = x * x * (3 - 2 * x), h11 = x * x * (x - 1);
  return h00 * n0.b + h10 * h * 2.0 * n0.ar + h01 * n1.b + h11 * h * 2.0 * n1.al;
}
double curveB(const Curve& c, double s) {
  if (s <= c.front().s) return c.front().b;
  if (s >= c.back().s) return c.back().b;
  return hermiteB(c, findInterval(c, s), s);
}

// A switching point (s, b) on the MVC. The backward arc starts at (back_s, back_b) with
// constraint `back`, the forward arc at (fwd_s, fwd_b) with `fwd`. They coincide with (s, b)
// except at a zero-inertia point, where the two starts lie kZipRelStep s_f either side and the
// profile bridges them with b linear in s (constant s'').
struct Candidate {
  double s, b;
  SwitchType type;
  double back_s, back_b, fwd_s, fwd_b;
  Constraint back, fwd;
};

// ---------------------------------------------------------------------------------------------
// The maximum-velocity curve with its slope and the acceleration on it (PathProblem::mvcPoint).
// F = d(b_mvc)/ds - 2 s''_mvc: its sign change from - to + marks a tangent or kink switching point.
double switchingFunction(const MvcPoint& m) { return m.db - 2.0 * m.a; }

class Mvc {
 public:
  explicit Mvc(const PathProblem& pb) : pb_(pb), p_(pb.dof()), ws_(pb.dof()) {}

  MvcPoint at(double s) {
    pb_.evaluate(s, p_, ws_);
    return at(p_);
  }
  MvcPoint at(const PathPoint& p) const {
    MvcPoint r = pb_.mvcPoint(p);
    if (r.finite()) r.b = std::max(r.b, 0.0);  // the torque MVC (velocity caps are handled apart)
    return r;
  }

 private:
  const PathProblem& pb_;
  PathPoint p_;
  PathWorkspace ws_;
};

// ---------------------------------------------------------------------------------------------
// One CVODE instance integrating arcs: states y = (s, s'), independent variable sigma (time along
// the arc's direction), ds/dsigma = dir s', ds'/dsigma = dir s''(s, s'^2) of the active constraint.
class ArcIntegrator final : public OdeSystem {
 public:
  enum class Stop { kTarget, kCross, kMvc, kZeroSpeed, kFailure, kTimeLimit };
  struct Result {
    Stop stop = Stop::kFailure;
    double s = 0, sd = 0, sigma = 0;
    int joint = -1;  // the constraint that ended the arc (kMvc)
    std::string message;
  };

  // Root functions: 2 per joint (torque limits), s' = 0, the target, the crossing, one per joint
  // with a velocity limit (b reaches its cap), one per zero-inertia point (the arc comes within
  // kZipRelStep s_f of it) and one per interior path knot (passed: restart there).
  ArcIntegrator(const PathProblem& pb, const BangBangOptions& opt, const Stopwatch& clock)
      : pb_(pb), opt_(opt), clock_(clock), n_(pb.dof()), p_(pb.dof()), ws_(pb.dof()),
        nv_(pb.limits().velocity_max.size() != 0 ? n_ : 0), zips_(usableZips(pb, opt)), knots_(interiorKnots(pb)),
        nroots_(2 * n_ + 3 + nv_ + static_cast<int>(zips_.size() + knots_.size())),
        cvode_(*this, config(nroots_, opt)) {
    root_dir_.assign(static_cast<size_t>(nroots_), -1);
    root_dir_[static_cast<size_t>(2 * n_ + 2)] = +1;  // crossing: b - b_curve rises through 0
    cvode_.setDeadline([this] { return clock_.seconds() > opt_.time_limit_s; });
  }
  // The zero-inertia points with a finite singular point (b* > 0, a* finite), sorted by s.
  const std::vector<ZeroInertiaPoint>& zips() const { return zips_; }
  // Above this b an arc on which the MVC is unbounded counts as diverging.
  void setCeiling(double b) { b_ceiling_ = b; }
  // b = the velocity cap of joint j (c.velocity) at s and s'' = b'/2 on it.
  void velocityCap(int j, double s, double* b, double* a) {
    evalAt(s);
    const double v = pb_.limits().velocity_max[j], dq = ws_.path.dq[j], ddq = ws_.path.ddq[j];
    *b = v * v / (dq * dq);
    *a = -v * v * ddq / (dq * dq * dq);
  }
  ArcIntegrator(const ArcIntegrator&) = delete;
  ArcIntegrator& operator=(const ArcIntegrator&) = delete;
  bool ok() const { return cvode_.ok(); }
  const std::string& cvodeMessage() const { return cvode_.message(); }
  long steps() const { return steps_; }
  int segments() const { return segments_; }

  // Integrates from (s0, sd0) with constraint c, in direction dir (+1: s increasing, the arc is
  // an acceleration arc on the upper bound unless fixed; -1: s decreasing, deceleration arc on
  // the lower bound). Stops at s = s_target, at s' = 0, on crossing `cross` (if given, inside its
  // range), or where the constraints leave no admissible s'' (the MVC). With fixed = true the
  // constraint never switches and joint roots are ignored (used to re-integrate one known piece).
  // Samples are appended to `out` in integration order with sigma in Node::t.
  Result run(double s0, double sd0, Constraint c, int dir, double s_target, const Curve* cross,
             bool fixed, std::vector<Node>& out) {
    Result r;
    dir_ = dir;
    active_ = c;
    s_target_ = s_target;
    cross_ = cross;
    fixed_ = fixed;
    double sigma = 0.0;
    double a_in = accel(s0, sd0);
    out.push_back(Node{s0, sd0 * sd0, a_in, a_in, 0.0, active_, false});
    s_origin_ = s0;  // the state is the displacement s - s0: its tolerance is relative to it
    double* y = cvode_.state();
    y[0] = 0.0;
    y[1] = sd0;
    if (!cvode_.reinit(0.0) || !cvode_.setRootDirections(root_dir_)) return fail(r, cvode_.message());
    ++segments_;
    long steps = 0;
    int switches = 0;
    for (;;) {
      double t = 0.0;
      CvodeIntegrator::Step step = cvode_.step(sigma + 1e10, &t);
      bool synthetic = false;
      if (step == CvodeIntegrator::Step::kStep && !fixed_) {
        const int i = missedRoot(sigma, t, &t);
        if (i == -2) return fail(r, cvode_.message());
        if (i >= 0) {
          roots_found_.assign(static_cast<size_t>(nroots_), 0);
          roots_found_[static_cast<size_t>(i)] = 1;
          step = CvodeIntegrator::Step::kRoot;
          synthetic = true;
        }
      }
      const double s = s_origin_ + y[0], sd = y[1];
      if (step == CvodeIntegrator::Step::kFailure) {
        r.s = out.back().s;  // the last accepted step
        r.sd = std::sqrt(out.back().b);
        std::ostringstream os;
        if (cvode_.timedOut()) {
          r.stop = Stop::kTimeLimit;
          os << "time limit " << opt_.time_limit_s << " s reached inside an integration step at s = " << r.s
             << ", s' = " << r.sd;
          r.message = os.str();
          return r;
        }
        os << "CVODE failed (" << cvode_.message() << ") at s = " << s << ", s' = " << sd << " on the "
           << limitName(active_) << " of joint " << active_.joint + 1;
        return fail(r, os.str());
      }
      ++steps;
      ++steps_;
      sigma = t;
      if (step == CvodeIntegrator::Step::kStep) {
        const double a = accel(s, sd);
        if (!fixed_ && diverging(s, sd)) {
          std::ostringstream os;
          const ZeroInertiaPoint* z = zipAhead(s);
          if (z) {
            // Diverging into a zero-inertia point (which caps b at b* only there): the arc cannot
            // pass it, as if it had met the MVC.
            out.push_back(Node{s, sd * sd, a, a, t, active_, true});
            r.stop = Stop::kMvc;
            r.joint = z->joint;
            os << "the arc diverges (s' = " << sd << " at s = " << s << ") into the zero-inertia point of joint "
               << z->joint + 1 << " at s = " << z->s;
            r.message = os.str();
            return r;
          }
          os << "the arc diverges at s = " << s << ": s' = " << sd << " is above " << kBlowUpFactor
             << " x the maximum-velocity curve s'_max = " << std::sqrt(pb_.mvcSquared(p_)) << " on the "
             << limitName(active_) << " of joint " << active_.joint + 1;
          return fail(r, os.str());
        }
        out.push_back(Node{s, sd * sd, a, a, t, active_, false});
      } else {
        if (!synthetic && !cvode_.rootsFound(roots_found_)) return fail(r, cvode_.message());
        const double a = accel(s, sd);
        r.s = s;
        r.sd = sd;
        r.sigma = t;
        auto found = [&](int k) { return roots_found_[static_cast<size_t>(k)] != 0; };
        if (found(2 * n_ + 1)) {
          out.push_back(Node{s_target_, sd * sd, a, a, t, active_, true});
          r.s = s_target_;
          r.stop = Stop::kTarget;
          return r;
        }
        if (found(2 * n_ + 2) && cross_ && s >= cross_->front().s && s <= cross_->back().s) {
          out.push_back(Node{s, sd * sd, a, a, t, active_, true});
          r.stop = Stop::kCross;
          return r;
        }
        if (found(2 * n_)) {
          out.push_back(Node{s, sd * sd, a, a, t, active_, true});
          r.stop = Stop::kZeroSpeed;
          return r;
        }
        if (!fixed_) {
          // A zero-inertia point ahead (kZipRelStep s_f before it).
          for (size_t z = 0; z < zips_.size(); ++z) {
            if (!found(2 * n_ + 3 + nv_ + static_cast<int>(z))) continue;
            const ZeroInertiaPoint& zp = zips_[z];
            const double b_line = zp.b + 2.0 * zp.a * (s - zp.s);
            const bool on_joint = !active_.velocity && active_.joint == zp.joint;
            // Above the singular line, or arriving at s* above b* (the line alone, steep where
            // a* is large, lies below 0 a step before s* and would stop every arc).
            const double b_arrive = sd * sd + 2.0 * a * (zp.s - s);
            if ((sd * sd >= b_line * (1.0 - kZipLineRelTol) && b_arrive >= zp.b * (1.0 - kZipLineRelTol)) || on_joint) {
              out.push_back(Node{s, sd * sd, a, a, t, active_, true});
              r.stop = Stop::kMvc;
              r.joint = zp.joint;
              std::ostringstream os;
              os << "the arc reaches the zero-inertia point of joint " << zp.joint + 1 << " at s = " << zp.s
                 << " with s' = " << sd << " at s = " << s << " (the singular arc has s' = "
                 << std::sqrt(std::max(b_line, 0.0)) << " there)";
              r.message = os.str();
              return r;
            }
          }
          // A velocity cap reached: ride it when its s'' is admissible there.
          int vhit = -1;
          for (int j = 0; j < nv_ && vhit < 0; ++j)
            if (found(2 * n_ + 3 + j) && !(active_.velocity && active_.joint == j)) vhit = j;
          if (vhit >= 0) {
            double bc = 0.0, ac = 0.0;
            velocityCap(vhit, s, &bc, &ac);
            evalAt(s);
            lo_.resize(n_);
            hi_.resize(n_);
            pb_.jointAccelBounds(p_, bc, lo_, hi_);
            const double lo = lo_.maxCoeff(), hi = hi_.minCoeff();
            const double slack = kRideRelTol * std::max({std::abs(lo), std::abs(hi), std::abs(ac), 1e-300});
            if (ac >= lo - slack && ac <= hi + slack) {
              active_ = Constraint{vhit, 0.0, true};
              out.push_back(Node{s, sd * sd, a, ac, t, active_, true});
              y[1] = std::sqrt(bc);  // exactly on the cap
              if (!cvode_.reinit(t)) return fail(r, cvode_.message());
              ++segments_;
              continue;
            }
            out.push_back(Node{s, sd * sd, a, a, t, active_, true});
            r.stop = Stop::kMvc;
            r.joint = vhit;
            std::ostringstream os;
            os << "the velocity limit of joint " << vhit + 1 << " is reached at s = " << s << ", s' = " << sd
               << " where it cannot be followed (s'' on it " << ac << ", admissible [" << lo << ", " << hi << "])";
            r.message = os.str();
            return r;
          }
        }
        int hit = -1;
        double hit_lim = 0.0;
        for (int j = 0; j < n_ && hit < 0; ++j) {
          if (found(2 * j)) { hit = j; hit_lim = pb_.limits().tau_max[j]; }
          else if (found(2 * j + 1)) { hit = j; hit_lim = pb_.limits().tau_min[j]; }
        }
        if (hit < 0 || fixed_) {
          // A zero-inertia point passed below its singular line, a path knot, or a crossing
          // outside the other curve's range: keep going, restarting (so that CVODE does not
          // refuse a root function that stays at zero next to the root; at a knot, so that no
          // multistep formula spans the jump of ds''/ds, which cost up to 1e-4 of a torque limit
          // in the reading between the samples).
          bool knot = false;
          for (size_t k = 0; k < knots_.size(); ++k) knot = knot || found(2 * n_ + 3 + nv_ + static_cast<int>(zips_.size() + k));
          if (knot && !fixed_ && std::abs(s - out.back().s) > kSameRelS * pb_.length()) {
            if (!redoToKnot(t, out)) {
              fail(r, "re-integrating the step to the knot at s = " + std::to_string(s) + ": " + cvode_.message());
              if (cvode_.timedOut()) r.stop = Stop::kTimeLimit;
              return r;
            }
          } else {
            out.push_back(Node{s, sd * sd, a, a, t, active_, knot});
          }
          if (!cvode_.reinit(t)) return fail(r, cvode_.message());
          ++segments_;
          continue;
        }
        evalAt(s);
        const double mj = p_.m[hit];
        const bool zero_inertia = PathProblem::isZeroInertia(p_, hit);
        const bool upper = (hit_lim == pb_.limits().tau_max[hit]) == (mj > 0.0);
        if (zero_inertia || upper != (dir_ > 0)) {
          out.push_back(Node{s, sd * sd, a, a, t, active_, true});
          r.stop = Stop::kMvc;
          r.joint = hit;
          std::ostringstream os;
          os << "the maximum-velocity curve is reached at s = " << s << ", s' = " << sd << " (joint " << hit + 1
             << " at its " << (hit_lim == pb_.limits().tau_max[hit] ? "upper" : "lower") << " torque limit "
             << hit_lim << " while joint " << active_.joint + 1 << " is at its " << limitName(active_) << ")";
          r.message = os.str();
          return r;
        }
        if (++switches > kMaxSwitchesPerArc) {
          std::ostringstream os;
          os << "more than " << kMaxSwitchesPerArc << " constraint switches on one arc (chattering between joints "
             << active_.joint << " and " << hit << " near s = " << s << ", s' = " << sd << ")";
          return fail(r, os.str());
        }
        active_ = Constraint{hit, hit_lim};
        const double a_new = accel(s, sd);
        out.push_back(Node{s, sd * sd, a, a_new, t, active_, true});
        if (!cvode_.reinit(t)) return fail(r, cvode_.message());
        ++segments_;
      }
      if (steps > kMaxStepsPerArc) {
        std::ostringstream os;
        os << "more than " << kMaxStepsPerArc << " integration steps on one arc (at s = " << s << ", s' = " << sd << ")";
        return fail(r, os.str());
      }
      if (clock_.seconds() > opt_.time_limit_s) {
        r.stop = Stop::kTimeLimit;
        r.s = s;
        r.sd = sd;
        std::ostringstream os;
        os << "time limit " << opt_.time_limit_s << " s reached at s = " << s << ", s' = " << sd;
        r.message = os.str();
        return r;
      }
    }
  }

  // The constraint giving s''_max (dir > 0) or s''_min (dir < 0) at (s, b); joint -1 if none.
  Constraint bound(double s, double b, int dir) {
    evalAt(s);
    const AccelBounds ab = pb_.accelBounds(p_, b);
    const int j = dir > 0 ? ab.hi_joint : ab.lo_joint;
    const double lim = dir > 0 ? ab.hi_limit : ab.lo_limit;
    if (j < 0 || std::isnan(lim)) return Constraint{};  // unbounded, or no s'' at all
    return Constraint{j, lim};
  }

  double accelOf(Constraint c, double s, double sd) {
    if (c.joint < 0) return std::numeric_limits<double>::quiet_NaN();
    const Constraint keep = active_;
    active_ = c;
    const double a = accel(s, sd);
    active_ = keep;
    return a;
  }

 private:
  const char* limitName(Constraint c) const {
    if (c.velocity) return "velocity limit";
    return c.tau_lim == pb_.limits().tau_max[c.joint] ? "upper torque limit" : "lower torque limit";
  }
  // The step that found a knot root spans the knot, where ds''/ds jumps; its state interpolated
  // there carries the multistep formula's error across the jump (measured: 4e-8 relative in b, a
  // 6e-5 torque excess in the reading next to the knot). The step is redone from the last sample
  // with the knot's sigma as CVODE's stop time, so that no step spans it, and the samples are
  // appended up to and including the knot (a junction). Roots are not looked for on the way (the
  // first pass found none before the knot). False on a CVODE failure.
  bool redoToKnot(double sigma_knot, std::vector<Node>& out) {
    const Node prev = out.back();
    double* y = cvode_.state();
    y[0] = prev.s - s_origin_;
    y[1] = std::sqrt(std::max(prev.b, 0.0));
    fixed_ = true;
    bool ok = cvode_.reinit(prev.t) && cvode_.setStopTime(sigma_knot);
    for (int k = 0; ok && k < 100000; ++k) {
      double t = 0.0;
      const CvodeIntegrator::Step st = cvode_.step(sigma_knot + 1e10, &t);
      if (st != CvodeIntegrator::Step::kStep && st != CvodeIntegrator::Step::kStop) {
        ok = false;
        break;
      }
      const double s = s_origin_ + y[0], a = accel(s, y[1]);
      out.push_back(Node{s, y[1] * y[1], a, a, t, active_, st == CvodeIntegrator::Step::kStop});
      ++steps_;
      if (st == CvodeIntegrator::Step::kStop) break;
    }
    fixed_ = false;
    return cvode_.setStopTime(kNoStopTime) && ok;
  }
  // The path's interior breakpoints (spline knots: q''' jumps there, and so does ds''/ds).
  static std::vector<double> interiorKnots(const PathProblem& pb) {
    std::vector<double> out;
    for (double s : pb.path().breakpoints())
      if (s > 0.0 && s < pb.length()) out.push_back(s);
    return out;
  }
  static std::vector<ZeroInertiaPoint> usableZips(const PathProblem& pb, const BangBangOptions& opt) {
    std::vector<ZeroInertiaPoint> out;
    for (const ZeroInertiaPoint& z : pb.zeroInertiaSingularities(opt.scan_points, kBisectRelTol))
      if (z.b > 0.0 && std::isfinite(z.b) && std::isfinite(z.a)) out.push_back(z);
    return out;
  }
  // CVODE reports a root only where a root function has opposite signs at the ends of a step; a
  // joint's torque that grazes its limit inside one of Adams' long steps goes over it and back
  // unseen (measured: 2.5e-5 of a limit). The root functions are checked at three interior points
  // of the step [t0, t1] on CVODE's interpolant; the first one found below zero (positive at both
  // ends) is located by bisection and the state set there. Returns its index, -1 when none, -2
  // when the interpolation fails.
  int missedRoot(double t0, double t1, double* te) {
    g0_.resize(static_cast<size_t>(nroots_));
    g1_.resize(static_cast<size_t>(nroots_));
    gm_.resize(static_cast<size_t>(nroots_));
    double y0[2], y1[2], ym[2];
    double* y = cvode_.state();
    y1[0] = y[0];
    y1[1] = y[1];
    if (!cvode_.interpolate(t0, y0)) return -2;
    roots(t0, y0, g0_.data());
    roots(t1, y1, g1_.data());
    const int skip = 2 * n_ + 2;  // the crossing rises through 0: not a dip
    for (double f : {0.25, 0.5, 0.75}) {
      const double tm = t0 + f * (t1 - t0);
      if (!cvode_.interpolate(tm, ym)) return -2;
      roots(tm, ym, gm_.data());
      for (int i = 0; i < nroots_; ++i) {
        const size_t u = static_cast<size_t>(i);
        if (i == skip || !(g0_[u] > 0.0 && g1_[u] > 0.0 && gm_[u] < 0.0)) continue;
        double lo = t0, hi = tm;
        for (int it = 0; it < 100 && hi - lo > 1e-15 * std::max(std::abs(lo), std::abs(hi)); ++it) {
          const double mid = 0.5 * (lo + hi);
          if (!cvode_.interpolate(mid, ym)) return -2;
          roots(mid, ym, gm_.data());
          (gm_[u] < 0.0 ? hi : lo) = mid;
        }
        if (!cvode_.interpolate(hi, ym)) return -2;
        y[0] = ym[0];
        y[1] = ym[1];
        *te = hi;
        return i;
      }
    }
    return -1;
  }
  // The nearest zero-inertia point ahead of s in the arc's direction within kZipDivergeRelS s_f.
  const ZeroInertiaPoint* zipAhead(double s) const {
    const ZeroInertiaPoint* best = nullptr;
    for (const ZeroInertiaPoint& z : zips_) {
      const double ahead = dir_ > 0 ? z.s - s : s - z.s;
      if (ahead >= 0.0 && ahead <= kZipDivergeRelS * pb_.length() &&
          (!best || ahead < (dir_ > 0 ? best->s - s : s - best->s)))
        best = &z;
    }
    return best;
  }
  // Whether b = sd^2 at s is beyond kBlowUpFactor x the MVC (or the ceiling where it is unbounded).
  bool diverging(double s, double sd) {
    if (!std::isfinite(sd)) return true;
    evalAt(s);
    const double cap = pb_.mvcSquared(p_);
    const double lim = std::isfinite(cap) ? kBlowUpFactor * cap : b_ceiling_;
    return sd * sd > lim && sd * sd > 1e-300;
  }
  Result& fail(Result& r, const std::string& msg) {
    r.stop = Stop::kFailure;
    r.message = msg;
    return r;
  }
  // m, c, g, q' and q'' at s: values only (the arcs, their roots and bounds need no s-derivatives
  // of the dynamics; PathProblem::evaluateValues gives the same numbers as evaluate at ~2/3 of
  // its cost).
  void evalAt(double s) {
    if (s != cached_s_) {
      pb_.evaluateValues(s, p_, ws_);
      cached_s_ = s;
    }
  }
  double accel(double s, double sd) {
    evalAt(s);
    const int j = active_.joint;
    if (active_.velocity) {
      const double v = pb_.limits().velocity_max[j], dq = ws_.path.dq[j];
      return -v * v * ws_.path.ddq[j] / (dq * dq * dq);
    }
    return (active_.tau_lim - p_.c[j] * sd * sd - p_.g[j]) / p_.m[j];
  }

  static CvodeConfig config(int nroots, const BangBangOptions& opt) {
    CvodeConfig c;
    c.states = 2;
    c.method = CvodeConfig::Method::kAdams;
    c.rtol = opt.rtol;
    c.atol = opt.atol;
    c.roots = nroots;
    return c;
  }

  int rhs(double, const double* y, double* ydot) override {
    const double s = s_origin_ + y[0], sd = y[1];
    const double a = accel(s, sd);
    if (!std::isfinite(a)) return 1;  // recoverable: CVODE retries with a smaller step
    ydot[0] = dir_ * sd;
    ydot[1] = dir_ * a;
    return 0;
  }

  int roots(double, const double* y, double* g) override {
    const double s = s_origin_ + y[0], sd = y[1];
    const double b = sd * sd;
    const double a = accel(s, sd);
    const PathPoint& p = p_;
    const Limits& L = pb_.limits();
    const int n = n_;
    for (int j = 0; j < n; ++j) {
      if ((j == active_.joint && !active_.velocity) || fixed_) {
        g[2 * j] = g[2 * j + 1] = 1.0;
        continue;
      }
      const double tau = p.m[j] * a + p.c[j] * b + p.g[j];
      g[2 * j] = L.tau_max[j] - tau + kTorqueRootSlack * pb_.torqueLimitScale(j, true);
      g[2 * j + 1] = tau - L.tau_min[j] + kTorqueRootSlack * pb_.torqueLimitScale(j, false);
    }
    g[2 * n] = sd;
    g[2 * n + 1] = dir_ > 0 ? s_target_ - s : s - s_target_;
    g[2 * n + 2] = cross_ ? b - curveB(*cross_, s) : -1.0;
    for (int j = 0; j < nv_; ++j) {
      const double v = L.velocity_max[j], dq = ws_.path.dq[j];
      g[2 * n + 3 + j] =
          (fixed_ || (active_.velocity && active_.joint == j)) ? 1.0 : 1.0 - dq * dq * b / (v * v) + kVelocityRootSlack;
    }
    const double d = kZipRelStep * pb_.length();
    for (size_t z = 0; z < zips_.size(); ++z)
      g[static_cast<size_t>(2 * n + 3 + nv_) + z] = fixed_ ? 1.0 : dir_ > 0 ? zips_[z].s - d - s : s - zips_[z].s - d;
    const size_t k0 = static_cast<size_t>(2 * n + 3 + nv_) + zips_.size();
    for (size_t k = 0; k < knots_.size(); ++k) g[k0 + k] = fixed_ ? 1.0 : dir_ > 0 ? knots_[k] - s : s - knots_[k];
    return 0;
  }

  const PathProblem& pb_;
  const BangBangOptions& opt_;
  const Stopwatch& clock_;
  int n_;
  PathPoint p_;
  PathWorkspace ws_;
  double cached_s_ = std::numeric_limits<double>::quiet_NaN();
  int nv_ = 0;
  std::vector<ZeroInertiaPoint> zips_;
  std::vector<double> knots_;
  int nroots_ = 0;
  double b_ceiling_ = kInf;
  VectorXd lo_, hi_;
  std::vector<double> g0_, g1_, gm_;
  CvodeIntegrator cvode_;
  std::vector<int> roots_found_, root_dir_;
  int dir_ = 1;
  Constraint active_;
  double s_target_ = 0.0;
  double s_origin_ = 0.0;
  const Curve* cross_ = nullptr;
  bool fixed_ = false;
  long steps_ = 0;
  int segments_ = 0;
};


// Turns integration-order samples (Node::t = sigma) into a Curve with s increasing and time
// t = t0 + sigma (dir > 0) or t0 - sigma (dir < 0). Samples closer than min_ds are merged.
Curve toCurve(const std::vector<Node>& raw, int dir, double t0, double min_ds) {
  Curve c;
  c.reserve(raw.size());
  const size_t N = raw.size();
  for (size_t k = 0; k < N; ++k) {
    Node n;
    if (dir > 0) {
      n = raw[k];
      n.t = t0 + raw[k].t;
    } else {
      const size_t i = N - 1 - k;
      n = raw[i];
      n.al = raw[i].ar;  // later in integration = left in s
      n.ar = raw[i].al;
      n.seg = i > 0 ? raw[i - 1].seg : raw[i].seg;
      n.t = t0 - raw[i].t;
    }
    if (!c.empty() && n.s - c.back().s <= min_ds) {
      // Keep the curve's end points exactly (the first sample is kept by default).
      if (k + 1 == N && c.size() > 1) {
        c.back().s = n.s;
        c.back().b = n.b;
        c.back().t = n.t;
      }
      c.back().ar = n.ar;
      c.back().seg = n.seg;
      c.back().junction = c.back().junction || n.junction;
      continue;
    }
    c.push_back(n);
  }
  return c;
}

// The point at s on the curve through `from` with its constraint from.seg, reached in direction
// dir (+1: s increasing) by re-integrating that piece: b, s'' and the time from `from` (the stored
// samples give them only at the samples). On a zero-inertia bridge (no constraint, read with
// dir = +1 only) b is linear in s.
bool alongPiece(ArcIntegrator& integ, const Node& from, int dir, double s, double min_ds, double* b, double* a,
                double* dt, std::string* why) {
  if (std::abs(s - from.s) <= min_ds) {
    *b = from.b;
    *a = from.ar;  // the s'' after `from` in the direction of travel (raw arcs and curves alike)
    *dt = 0.0;
    return true;
  }
  if (from.seg.joint < 0) {
    *a = from.ar;
    *b = std::max(from.b + 2.0 * from.ar * (s - from.s), 0.0);
    *dt = 2.0 * std::abs(s - from.s) / (std::sqrt(std::max(from.b, 0.0)) + std::sqrt(*b));
    return true;
  }
  std::vector<Node> tmp;
  const ArcIntegrator::Result r =
      integ.run(from.s, std::sqrt(std::max(from.b, 0.0)), from.seg, dir, s, nullptr, true, tmp);
  if (r.stop != ArcIntegrator::Stop::kTarget) {
    std::ostringstream os;
    os << "re-integrating the piece from s = " << from.s << " to " << s << " failed: " << r.message;
    *why = os.str();
    return false;
  }
  *b = r.sd * r.sd;
  *a = integ.accelOf(from.seg, s, r.sd);
  *dt = r.sigma;
  return true;
}

// Where an arc meets a stored curve c. CVODE locates the root of b_arc - b_c with b_c from the
// cubic interpolant of c's samples, whose error on Adams' long steps (~1e-9 in b) would make the
// junction's b disagree with c's own arc: read between the samples that disagreement is an s''
// error of (1e-9 / h), measured up to 1.9e-6 of a torque limit. Both curves are re-integrated to
// the crossing from their last samples (`from` for the arc, reached in direction dir; for c its
// sample on the side of c that the profile keeps, k + 1 with keep_right, else k, so that the
// junction agrees with its kept neighbour to the integration's rounding rather than to the
// tolerance of a second integration) and the crossing moved by Newton steps on b_arc - b_c
// (slope 2 (s''_arc - s''_c)) until they agree to rounding. t_curve: c's time at the crossing.
struct Crossing {
  double s = 0, b = 0, a_arc = 0, a_curve = 0, dt_arc = 0, t_curve = 0;
  size_t k = 0;
};
bool refineCrossing(ArcIntegrator& integ, const Node& from, int dir, const Curve& c, bool keep_right, double s_root,
                    double sf, double min_ds, Crossing* x, std::string* why) {
  double s = s_root;
  for (int it = 0; it < kCrossRefineSteps; ++it) {
    const size_t k = findInterval(c, s);
    Crossing y;
    y.s = s;
    y.k = k;
    double b_arc = 0.0, dt_curve = 0.0;
    Node right = c[k + 1];  // read leftwards: the constraint of [k, k + 1], s'' on its left
    right.seg = c[k].seg;
    right.ar = c[k + 1].al;
    if (!(keep_right ? alongPiece(integ, right, -1, s, min_ds, &y.b, &y.a_curve, &dt_curve, why)
                     : alongPiece(integ, c[k], +1, s, min_ds, &y.b, &y.a_curve, &dt_curve, why)) ||
        !alongPiece(integ, from, dir, s, min_ds, &b_arc, &y.a_arc, &y.dt_arc, why))
      return false;
    y.t_curve = keep_right ? c[k + 1].t - dt_curve : c[k].t + dt_curve;
    *x = y;
    const double delta = b_arc - y.b, slope = 2.0 * (y.a_arc - y.a_curve);
    if (std::abs(delta) <= 1e-15 * std::max(y.b, 1e-300) || !(std::abs(slope) > 0.0)) break;
    const double next = s - delta / slope;
    // Only a small move of a transversal crossing, which stays on the arc's side of `from` and
    // inside c.
    if (!(std::abs(next - s) <= kCrossRefineRelS * sf) || (next - from.s) * dir < 0.0 || next < c.front().s ||
        next > c.back().s)
      break;
    s = next;
  }
  return true;
}

// Switching-point candidates on the MVC: sign changes of F = d(b_mvc)/ds - 2 a_mvc from - to +
// (tangent points and kinks), path breakpoints (discontinuities of the MVC) and zero-inertia
// points (sign changes of some m_i, PathProblem::zeroInertiaSingularities on the same scan grid).
std::vector<Candidate> findCandidates(const PathProblem& pb, const BangBangOptions& opt, Mvc& mvc,
                                      ArcIntegrator& integ) {
  std::vector<Candidate> out;
  const int n = pb.dof();
  const double sf = pb.length();
  const double side = kSideRelStep * sf;
  const int N = opt.scan_points;
  PathPoint p(n);
  PathWorkspace ws(n);
  std::vector<MvcPoint> scan(static_cast<size_t>(N) + 1);
  for (int k = 0; k <= N; ++k) {
    pb.evaluate(sf * k / N, p, ws);
    scan[static_cast<size_t>(k)] = mvc.at(p);
  }
  auto usable = [](const MvcPoint& m) { return m.finite() && std::isfinite(m.a) && std::isfinite(m.db); };
  auto regular = [&](double s, SwitchType type) {
    const MvcPoint L = mvc.at(std::max(s - side, 0.0)), R = mvc.at(std::min(s + side, sf));
    const MvcPoint M = mvc.at(s);
    Candidate c;
    c.s = c.back_s = c.fwd_s = s;
    c.b = c.back_b = c.fwd_b = std::min({M.b, L.b, R.b});
    c.type = type;
    if (type == SwitchType::kTangent && (L.up_joint != R.up_joint || L.lo_joint != R.lo_joint))
      c.type = SwitchType::kDiscontinuous;
    // Arcs leaving it: s''_min of the left side's crossing pair, s''_max of the right side's.
    if (L.lo_joint >= 0) c.back = Constraint{L.lo_joint, L.lo_limit};
    else c.back = integ.bound(s, c.b * (1.0 - 1e-9), -1);
    if (R.up_joint >= 0 && R.lo_joint >= 0) c.fwd = Constraint{R.up_joint, R.up_limit};
    else c.fwd = integ.bound(s, c.b * (1.0 - 1e-9), +1);
    pb.evaluate(s, p, ws);
    if (pb.velocityCapSquared(p) < c.b) return;  // under a velocity cap: not on the MVC
    if (std::isfinite(c.b) && c.back.joint >= 0 && c.fwd.joint >= 0) out.push_back(c);
  };
  // Zero-inertia point at s* with joint i's cap b* and singular acceleration a*: arcs start on the
  // line b = b* + 2 a* (s - s*) either side, if the MVC is not below that line there.
  auto zeroInertia = [&](const ZeroInertiaPoint& z) {
    const double s = z.s, b = z.b, a = z.a;
    if (!(b > 0.0) || std::isnan(a)) return;
    const double d = kZipRelStep * sf;
    Candidate c;
    c.s = s;
    c.b = b;
    c.type = SwitchType::kZeroInertia;
    c.back_s = std::max(s - d, 0.0);
    c.fwd_s = std::min(s + d, sf);
    c.back_b = b + 2.0 * a * (c.back_s - s);
    c.fwd_b = b + 2.0 * a * (c.fwd_s - s);
    for (double sx : {c.back_s, c.fwd_s}) {
      pb.evaluate(sx, p, ws);
      const double bx = sx < s ? c.back_b : c.fwd_b;
      if (!(bx > 0.0) || !pb.accelBounds(p, bx).feasible()) return;  // b* is above the MVC nearby
    }
    c.back = integ.bound(c.back_s, c.back_b, -1);
    c.fwd = integ.bound(c.fwd_s, c.fwd_b, +1);
    if (c.back.joint >= 0 && c.fwd.joint >= 0) out.push_back(c);
  };
  for (const ZeroInertiaPoint& z : integ.zips()) zeroInertia(z);
  // Velocity caps: where the cap is the MVC, riding it needs s''_min <= s''_cap <= s''_max. A
  // switching point is where s''_cap - s''_min changes sign from - to + (left of it the cap falls
  // faster than the arm can decelerate, so the profile stays below it; from there on it can be
  // followed): maximum deceleration backward from it, the cap (or s''_max) forward.
  if (pb.limits().velocity_max.size() != 0) {
    VectorXd lo(n), hi(n);
    struct VelocityCap {
      bool on = false;  // the velocity cap is the MVC here
      int joint = -1;
      double b = 0, a = 0, f = 0;  // cap, s'' on it, s''_cap - s''_min
    };
    auto vcap = [&](double s) {
      VelocityCap v;
      pb.evaluate(s, p, ws);
      // The lowest joint cap, in the arcs' own formula v^2 / q'^2 (PathProblem::velocityCapSquared
      // rounds differently: matching it with == lost the joint now and then, and with it the
      // bisection, which then stopped 0.04 in s'' short of the switching point).
      double bc = kInf;
      for (int j = 0; j < n; ++j) {
        const double vm = pb.limits().velocity_max[j], dq = ws.path.dq[j];
        if (dq != 0.0 && vm * vm / (dq * dq) < bc) {
          bc = vm * vm / (dq * dq);
          v.joint = j;
        }
      }
      if (v.joint < 0 || !(bc < mvc.at(p).b)) return VelocityCap{};
      const double vm = pb.limits().velocity_max[v.joint], dq = ws.path.dq[v.joint];
      v.on = true;
      v.b = bc;
      v.a = -vm * vm * ws.path.ddq[v.joint] / (dq * dq * dq);
      pb.jointAccelBounds(p, bc, lo, hi);
      v.f = v.a - lo.maxCoeff();
      return v;
    };
    VelocityCap v0 = vcap(0.0);
    for (int k = 0; k < N; ++k) {
      const VelocityCap v1 = vcap(sf * (k + 1) / N);
      if (v0.on && v1.on && v0.f < 0.0 && v1.f >= 0.0) {
        double lo_s = sf * k / N, hi_s = sf * (k + 1) / N;
        for (int it = 0; it < 200 && hi_s - lo_s > kBisectRelTol * sf; ++it) {
          const double mid = 0.5 * (lo_s + hi_s);
          const VelocityCap vm = vcap(mid);
          if (!vm.on) break;
          if (vm.f < 0.0) lo_s = mid; else hi_s = mid;
        }
        const VelocityCap vs = vcap(hi_s);
        if (vs.on) {
          Candidate c;
          c.s = c.back_s = c.fwd_s = hi_s;
          c.b = c.back_b = c.fwd_b = vs.b;
          c.type = SwitchType::kVelocity;
          c.back = integ.bound(hi_s, vs.b * (1.0 - 1e-12), -1);
          pb.jointAccelBounds(p, vs.b, lo, hi);
          c.fwd = vs.a <= hi.minCoeff() ? Constraint{vs.joint, 0.0, true} : integ.bound(hi_s, vs.b * (1.0 - 1e-12), +1);
          if (c.back.joint >= 0 && c.fwd.joint >= 0) out.push_back(c);
        }
      }
      v0 = v1;
    }
  }
  for (int k = 0; k < N; ++k) {
    const MvcPoint& m0 = scan[static_cast<size_t>(k)];
    const MvcPoint& m1 = scan[static_cast<size_t>(k) + 1];
    if (!usable(m0) || !usable(m1) || !(switchingFunction(m0) < 0.0 && switchingFunction(m1) >= 0.0)) continue;
    double lo = sf * k / N, hi = sf * (k + 1) / N;
    for (int it = 0; it < 200 && hi - lo > kBisectRelTol * sf; ++it) {
      const double mid = 0.5 * (lo + hi);
      const MvcPoint mm = mvc.at(mid);
      if (!usable(mm)) break;
      if (switchingFunction(mm) < 0.0) lo = mid; else hi = mid;
    }
    regular(0.5 * (lo + hi), SwitchType::kTangent);
  }
  for (double s : pb.path().breakpoints())
    if (s > 0.0 && s < sf) regular(s, SwitchType::kDiscontinuous);
  std::sort(out.begin(), out.end(), [](const Candidate& a, const Candidate& b) { return a.s < b.s; });
  // A sign change of F next to a zero-inertia point or a breakpoint is that point.
  std::vector<Candidate> merged;
  for (const Candidate& c : out) {
    if (!merged.empty() && c.s - merged.back().s <= std::max(kSameRelS, 2.0 * kZipRelStep) * sf) {
      // Zero-inertia over discontinuous over tangent (a kink found by bisection at a singular or
      // breakpoint is that point); among equals the lower one.
      const int rank_c = static_cast<int>(c.type), rank_m = static_cast<int>(merged.back().type);
      if (rank_c > rank_m || (rank_c == rank_m && c.b < merged.back().b)) merged.back() = c;
      continue;
    }
    merged.push_back(c);
  }
  return merged;
}

struct UsedSwitch {
  double s, sd;
  SwitchType type;
};

Solution statusFrom(const ArcIntegrator::Result& r, const std::string& where) {
  switch (r.stop) {
    case ArcIntegrator::Stop::kTimeLimit: return failedSolution(Status::kTimeLimit, where + ": " + r.message);
    default: return failedSolution(Status::kNumericalFailure, where + ": " + r.message);
  }
}

// Whether the straight lines in b through the points (s_i, b_i) keep every torque within its
// limits up to kBridgeTorqueTol.
bool bridgeFeasible(const PathProblem& pb, std::initializer_list<std::pair<double, double>> points) {
  const int n = pb.dof();
  const Limits& L = pb.limits();
  PathPoint p(n);
  PathWorkspace ws(n);
  const std::pair<double, double>* prev = nullptr;
  for (const auto& pt : points) {
    if (prev && pt.first > prev->first) {
      const double h = pt.first - prev->first, a = (pt.second - prev->second) / (2.0 * h);
      for (int k = 0; k <= kBridgeChecks; ++k) {
        const double x = static_cast<double>(k) / kBridgeChecks;
        pb.evaluate(prev->first + x * h, p, ws);
        const double b = prev->second + x * (pt.second - prev->second);
        for (int i = 0; i < n; ++i) {
          const double tau = p.m[i] * a + p.c[i] * b + p.g[i];
          if (tau > L.tau_max[i] + kBridgeTorqueTol * pb.torqueLimitScale(i, true) ||
              tau < L.tau_min[i] - kBridgeTorqueTol * pb.torqueLimitScale(i, false))
            return false;
        }
      }
    }
    prev = &pt;
  }
  return true;
}

// Appends to c straight lines in b (constant s'') from c.back() through the points (s_i, b_i),
// with their exact times 2 ds / (sqrt(b0) + sqrt(b1)); points not beyond c.back() are skipped.
void appendBridge(Curve& c, std::initializer_list<std::pair<double, double>> points, double min_ds) {
  for (const auto& [s1, b1] : points) {
    Node& n0 = c.back();
    if (s1 - n0.s <= min_ds) continue;
    const double h = s1 - n0.s, a = (b1 - n0.b) / (2.0 * h);
    n0.ar = a;
    n0.seg = Constraint{};
    n0.junction = true;
    const double t1 = n0.t + 2.0 * h / (std::sqrt(std::max(n0.b, 0.0)) + std::sqrt(std::max(b1, 0.0)));
    c.push_back(Node{s1, b1, a, a, t1, Constraint{}, true});
  }
}

// The returned profile (Solution::ProfileKind::kSmoothArcs) from the curve P.
//
// b between P's samples: quintic Hermite with b' = 2 s'' and b'' = 2 ds''/ds of the interval's
// constraint at both ends (the arc's own ODE), and s'' the constraint's at (s, b). Adams takes
// long steps (a few hundred per profile at rtol 1e-10), over which the cubic interpolant (curveB)
// is off by ~1e-12 in b, enough to move s'' = b'/2 by ~1e-6 of a torque limit.
class ProfileSampler {
 public:
  ProfileSampler(const PathProblem& pb, const Curve& c)
      : pb_(pb), c_(c), p_(pb.dof()), pe_(pb.dof()), ws_(pb.dof()), wse_(pb.dof()) {}
  // b and s'' at s, and the active constraint there (joint -1 on a zero-inertia bridge); point()
  // then holds the path's values at s (m, c, g, q': PathProblem::evaluateValues).
  Constraint at(double s, double* b, double* a) {
    const size_t k = findInterval(c_, s);
    const Node& n0 = c_[k];
    const Node& n1 = c_[k + 1];
    const int j = n0.seg.joint;
    pb_.evaluateValues(s, p_, ws_);
    if (j < 0) {  // a zero-inertia bridge: b linear, s'' constant
      *b = n0.b + (n1.b - n0.b) * (s - n0.s) / (n1.s - n0.s);
      *a = n0.ar;
      return n0.seg;
    }
    if (n0.seg.velocity) {  // on a velocity cap: b and s'' = b'/2 of the cap, exactly
      const double v = pb_.limits().velocity_max[j], dq = ws_.path.dq[j];
      *b = v * v / (dq * dq);
      *a = -v * v * ws_.path.ddq[j] / (dq * dq * dq);
      return n0.seg;
    }
    if (loaded_ != k) {
      end(n0, j, n0.seg.tau_lim, &d0_, &dd0_);
      end(n1, j, n0.seg.tau_lim, &d1_, &dd1_);
      loaded_ = k;
    }
    const double h = n1.s - n0.s, x = (s - n0.s) / h, x2 = x * x, x3 = x2 * x;
    const double y = 1.0 - x, y2 = y * y, y3 = y2 * y;
    // The quintic Hermite basis as products of powers of x and 1 - x (no cancellation at the ends).
    *b = y3 * (1.0 + 3.0 * x + 6.0 * x2) * n0.b + y3 * x * (1.0 + 3.0 * x) * h * d0_ +
         0.5 * y3 * x2 * h * h * dd0_ + x3 * (1.0 + 3.0 * y + 6.0 * y2) * n1.b -
         x3 * y * (1.0 + 3.0 * y) * h * d1_ + 0.5 * x3 * y2 * h * h * dd1_;
    *b = std::max(*b, 0.0);
    *a = (n0.seg.tau_lim - p_.c[j] * *b - p_.g[j]) / p_.m[j];
    return n0.seg;
  }
  const PathPoint& point() const { return p_; }

 private:
  // b' = 2 s'' and b'' = 2 ds''/ds on joint j's limit at node n, from
  // m s'' + c b + g = tau_lim: ds''/ds = -(m' s'' + c' b + 2 c s'' + g') / m (the full evaluation,
  // with the s-derivatives, into its own point).
  void end(const Node& n, int j, double lim, double* d, double* dd) {
    pb_.evaluate(n.s, pe_, wse_);
    const double a = (lim - pe_.c[j] * n.b - pe_.g[j]) / pe_.m[j];
    *d = 2.0 * a;
    *dd = -2.0 * (pe_.dm[j] * a + pe_.dc[j] * n.b + 2.0 * pe_.c[j] * a + pe_.dg[j]) / pe_.m[j];
  }

  const PathProblem& pb_;
  const Curve& c_;
  PathPoint p_, pe_;
  PathWorkspace ws_, wse_;
  size_t loaded_ = static_cast<size_t>(-1);
  double d0_ = 0, dd0_ = 0, d1_ = 0, dd1_ = 0;
};

// Samples: uniform (profile_points) merged with the arcs' junctions and their integration steps.
// s'' at a sample: its arc's at (s, b), or at an arc sample the
// one stored on each side (a break where they differ); on a zero-inertia bridge the bridge's.
//
// Every path evaluation here (values only) is added to `cache`, in increasing s, which the final
// check then reads instead of evaluating again (bit for bit the same numbers): the refinement's
// test points (a quarter and three quarters of each interval) and the uniform samples are points
// the check measures too (the check's samples of an interval are its quarters, at the default
// density and spacing), so it evaluates only the midpoints and the arcs' own samples.
struct ProfileSample {
  double s, b, a, a_left;
  long val = -1;  // its path values in the pool (uniform samples), -1: none
};
struct ProfileEvent {
  double s;
  const Node* node;  // nullptr: a uniform sample
  bool junction;
};
// writeProfile's working arrays, kept per thread from one solve to the next: a fresh ~1 MB a solve
// cost more than the path evaluations it holds (first-touch page faults, measured 20 % of a
// two-link-line solve).
struct ProfileScratch {
  std::vector<ProfileSample> base, out;
  std::vector<ProfileEvent> ev;
  std::vector<double> next_junction, pool;
  std::vector<std::pair<double, long>> inside;
  void clear() {
    base.clear();
    out.clear();
    ev.clear();
    next_junction.clear();
    pool.clear();
    inside.clear();
  }
};

void writeProfile(const PathProblem& pb, const Curve& P, int profile_points, Solution& sol, PathValueCache& cache) {
  const double sf = pb.length();
  const int M = profile_points - 1;
  using Sample = ProfileSample;
  thread_local ProfileScratch scratch;
  scratch.clear();
  std::vector<Sample>& base = scratch.base;
  base.reserve(static_cast<size_t>(M) + 1 + P.size());
  ProfileSampler sampler(pb, P);
  // The path values of the uniform samples and of the points evaluated inside the interval being
  // refined, 4n per point (m, c, g, q'), handed to the cache in increasing s.
  const size_t width = 4 * static_cast<size_t>(pb.dof());
  std::vector<double>& pool = scratch.pool;
  pool.reserve(width * (static_cast<size_t>(M) + 16));
  auto keep = [&](const PathPoint& q) {
    for (const VectorXd* x : {&q.m, &q.c, &q.g, &q.dq}) pool.insert(pool.end(), x->data(), x->data() + x->size());
    return static_cast<long>(pool.size() / width) - 1;
  };
  auto hand = [&](double s, long val) { cache.add(s, pool.data() + width * static_cast<size_t>(val)); };
  // Samples within kSameRelS s_f of the last one are that sample (its s'' to the right becomes
  // theirs): two samples 1e-11 apart, e.g. a knot reached twice, read as one interval, turned their
  // ~1e-16 relative rounding in b into a 2.6e-5 torque excess.
  auto push = [&](double s, const Node* at) {
    if (!base.empty() && s - base.back().s <= kSameRelS * sf) {
      if (at && base.size() > 1) base.back().a = at->ar;
      return;
    }
    Sample x{s, 0.0, 0.0, 0.0};
    if (at) {
      x.b = std::max(at->b, 0.0);
      x.a = at->ar;
      x.a_left = at->al;
    } else {
      sampler.at(s, &x.b, &x.a);
      x.val = keep(sampler.point());
      x.a_left = x.a;
    }
    base.push_back(x);
  };
  // Samples closer than `gap` (a quarter of the uniform spacing) are not both kept: each carries
  // its own rounding and integration error in b (~1e-12 relative), which the reading's
  // b' = 2 s'' would turn into an s'' error of that over the distance (measured up to 2e-4 of a
  // torque limit with samples 1e-6 apart). Junctions (switching points, crossings, constraint
  // switches, where s'' or its slope jumps) are always kept; integration steps are kept before
  // uniform samples. Steps inside the first and last uniform intervals are left out: next to the
  // rest points b carries CVODE's absolute error in s relative to a tiny s.
  const double gap = 0.25 * sf / M, rest_gap = sf / M;
  using Event = ProfileEvent;
  std::vector<Event>& ev = scratch.ev;
  ev.reserve(static_cast<size_t>(M) + P.size());
  {
    size_t j = 0;
    for (int i = 1; i < M; ++i) {
      const double s = sf * i / M;
      for (; j < P.size() && P[j].s <= s; ++j)
        if (P[j].s > 0.0 && P[j].s < sf && (P[j].junction || (P[j].s >= rest_gap && sf - P[j].s >= rest_gap)))
          ev.push_back(Event{P[j].s, &P[j], P[j].junction});
      ev.push_back(Event{s, nullptr, false});
    }
    for (; j < P.size(); ++j)
      if (P[j].s > 0.0 && P[j].s < sf && P[j].junction) ev.push_back(Event{P[j].s, &P[j], true});
    // The path's breakpoints (spline knots: q''' jumps, so does ds''/ds): a cubic read across one
    // would be off by O(h) in s''.
    for (double bp : pb.path().breakpoints())
      if (bp > 0.0 && bp < sf) ev.push_back(Event{bp, nullptr, true});
    std::stable_sort(ev.begin(), ev.end(), [](const Event& x, const Event& y) { return x.s < y.s; });
  }
  std::vector<double>& next_junction = scratch.next_junction;
  next_junction.assign(ev.size() + 1, sf);
  for (size_t k = ev.size(); k-- > 0;) next_junction[k] = ev[k].junction ? ev[k].s : next_junction[k + 1];
  push(0.0, &P.front());
  std::vector<bool> kept_junction = {true};
  for (size_t k = 0; k < ev.size(); ++k) {
    const Event& e = ev[k];
    if (e.junction) {
      if (base.size() > 1 && !kept_junction.back() && e.s - base.back().s < gap) {
        base.pop_back();
        kept_junction.pop_back();
      }
      const size_t before = base.size();
      push(e.s, e.node);
      if (base.size() > before) kept_junction.push_back(true);
      continue;
    }
    if (e.s - base.back().s < gap || next_junction[k + 1] - e.s < gap || sf - e.s < gap) continue;
    push(e.s, e.node);
    kept_junction.push_back(false);
  }
  if (base.size() > 1 && !kept_junction.back() && sf - base.back().s < gap) base.pop_back();
  push(sf, &P.back());
  base.front().s = 0.0;
  base.front().b = 0.0;
  base.back().s = sf;
  base.back().b = 0.0;
  base.back().a = base.back().a_left = P.back().al;

  // Refinement: the reading (cubic Hermite in b with b' = 2 s'' at the samples) is checked at a
  // quarter and three quarters of each interval, near where the Hermite derivative's error peaks
  // (h/2 +- h/(2 sqrt 3)); an interval whose torque or speed there exceeds a limit by more than
  // kRefineTarget (relative, as the final check measures) is halved with a sample from the arcs,
  // up to kRefineDepth times. Where s'' varies fast next to a small limit (a 0.04 N m bound beside
  // a 40 N m one on a reversing path) the uniform spacing alone read 1.6e-5 over it.
  std::vector<Sample>& out = scratch.out;
  out.reserve(base.size());
  {
    const int n = pb.dof();
    const Limits& L = pb.limits();
    const bool vel = L.velocity_max.size() != 0;
    PathPoint p(n);
    PathWorkspace ws(n);
    long budget = 4L * M;  // samples the refinement may add
    // The points evaluated inside the current interval (two test points, more where it is halved),
    // staged in the pool and handed to the cache sorted.
    std::vector<std::pair<double, long>>& inside = scratch.inside;
    cache.reserve(3 * base.size() + 16);
    auto excess = [&](const Sample& x0, const Sample& x1) {
      ProfileInterval q{x0.s, x1.s, x1.s - x0.s, x0.b, x1.b, 2.0 * x0.a, 2.0 * x1.a_left, false};
      double worst = 0.0;
      for (double f : {0.25, 0.75}) {
        const double x = f * q.h, b = std::max(q.b(x), 0.0), a = 0.5 * q.db(x);
        pb.evaluateValues(q.s0 + x, p, ws);
        inside.emplace_back(q.s0 + x, keep(p));
        for (int i = 0; i < n; ++i) {
          const double t = p.m[i] * a + p.c[i] * b + p.g[i];
          if (t > L.tau_max[i] || t < L.tau_min[i]) worst = std::max(worst, pb.torqueViolation(i, t));  // else 0
          if (vel) worst = std::max(worst, std::abs(p.dq[i]) * std::sqrt(b) / L.velocity_max[i] - 1.0);
        }
      }
      return worst;
    };
    // A halving is kept only when it helps (both halves below half the excess): where the excess
    // comes from the samples' own error in b (~rtol b, e.g. next to a restart), which the reading
    // divides by h, shorter intervals would read worse.
    std::function<void(const Sample&, const Sample&, double, int)> refine = [&](const Sample& x0, const Sample& x1,
                                                                                double e, int depth) {
      if (depth < kRefineDepth && budget > 0 && x1.s - x0.s > 4.0 * kSameRelS * sf && e > kRefineTarget) {
        Sample mid{0.5 * (x0.s + x1.s), 0.0, 0.0, 0.0};
        sampler.at(mid.s, &mid.b, &mid.a);
        inside.emplace_back(mid.s, keep(sampler.point()));
        mid.a_left = mid.a;
        const double e0 = excess(x0, mid), e1 = excess(mid, x1);
        if (std::max(e0, e1) < 0.5 * e) {
          --budget;
          refine(x0, mid, e0, depth + 1);
          refine(mid, x1, e1, depth + 1);
          return;
        }
      }
      out.push_back(x1);
    };
    out.push_back(base.front());
    for (size_t k = 0; k + 1 < base.size(); ++k) {
      const size_t pool_size = pool.size();
      inside.clear();
      refine(base[k], base[k + 1], excess(base[k], base[k + 1]), 0);
      std::sort(inside.begin(), inside.end());
      for (const auto& [s, val] : inside) hand(s, val);
      pool.resize(pool_size);  // the staged points are in the cache now
      if (base[k + 1].val >= 0) hand(base[k + 1].s, base[k + 1].val);
    }
  }

  sol.profile_kind = Solution::ProfileKind::kSmoothArcs;
  sol.s.resize(out.size());
  sol.sdot.resize(out.size());
  sol.sddot.resize(out.size());
  sol.sddot_breaks.clear();
  for (size_t k = 0; k < out.size(); ++k) {
    sol.s[k] = out[k].s;
    sol.sdot[k] = std::sqrt(out[k].b);
    sol.sddot[k] = out[k].a;
    if (k > 0 && k + 1 < out.size() && out[k].a_left != out[k].a) sol.sddot_breaks.push_back({k, out[k].a_left});
  }
  sol.sddot.back() = out.back().a_left;
}

Solution solveImpl(const PathProblem& pb, const BangBangOptions& opt, const Stopwatch& clock, PathValueCache& cache) {
  const double sf = pb.length();
  const double min_ds = 1e-14 * sf;  // samples closer than this are one sample
  ArcIntegrator integ(pb, opt, clock);
  if (!integ.ok()) return failedSolution(Status::kNumericalFailure, "could not set up CVODE: " + integ.cvodeMessage());
  Mvc mvc(pb);
  std::vector<Candidate> candidates;  // found when the MVC is first reached
  bool have_candidates = false;
  int arcs = 0;
  std::vector<Node> raw;
  std::string why;
  // The largest finite b the problem knows of (MVC samples, zero-inertia caps): arcs beyond
  // kBlowUpCeiling times it, where the MVC gives no bound, are diverging.
  double b_known = 0.0;
  {
    PathPoint p(pb.dof());
    PathWorkspace ws(pb.dof());
    for (int k = 0; k <= 200; ++k) {
      pb.evaluateValues(sf * k / 200, p, ws);
      const double b = pb.mvcSquared(p);
      if (std::isfinite(b)) b_known = std::max(b_known, b);
    }
    for (const ZeroInertiaPoint& z : integ.zips()) b_known = std::max(b_known, z.b);
    if (b_known > 0.0) integ.setCeiling(kBlowUpCeiling * b_known);
  }

  // A zero-inertia point the arc (direction dir) that ended at (s_end, b_end) is passing through.
  auto zipAhead = [&](double s_end, double b_end, int dir) -> const Candidate* {
    if (integ.zips().empty()) return nullptr;  // no zero-inertia candidates: the search can wait
    if (!have_candidates) {
      candidates = findCandidates(pb, opt, mvc, integ);
      have_candidates = true;
    }
    for (const Candidate& c : candidates) {
      if (c.type != SwitchType::kZeroInertia || std::abs(c.s - s_end) > kZipCatchRelS * sf ||
          std::abs(b_end - c.b) > kZipCatchRelB * c.b)
        continue;
      if (dir > 0 ? (s_end < c.fwd_s && bridgeFeasible(pb, {{s_end, b_end}, {c.s, c.b}, {c.fwd_s, c.fwd_b}}))
                  : (s_end > c.back_s && bridgeFeasible(pb, {{c.back_s, c.back_b}, {c.s, c.b}, {s_end, b_end}})))
        return &c;
    }
    return nullptr;
  };

  // Maximum deceleration backward from (s_f, 0), bridged over the zero-inertia points it meets.
  std::vector<Curve> pieces;             // right to left
  std::vector<const Candidate*> bridges;  // bridges[i] joins pieces[i + 1] to pieces[i]
  std::vector<UsedSwitch> used_end;       // zero-inertia points on the final arc
  {
    double s_start = sf, sd_start = 0.0;
    Constraint cb = integ.bound(sf, 0.0, -1);
    if (cb.joint < 0) return failedSolution(Status::kInfeasible, "no torque limit bounds s'' at s = s_f");
    for (;;) {
      raw.clear();
      const ArcIntegrator::Result rb = integ.run(s_start, sd_start, cb, -1, 0.0, nullptr, false, raw);
      ++arcs;
      if (rb.stop == ArcIntegrator::Stop::kTimeLimit) return statusFrom(rb, "deceleration arc into s_f");
      if (rb.stop == ArcIntegrator::Stop::kZeroSpeed) {
        std::ostringstream os;
        os << "the deceleration arc into s_f = " << sf << " stops (s' = 0) at s = " << rb.s
           << ": the arm cannot be brought to rest at the end";
        return failedSolution(Status::kInfeasible, os.str());
      }
      const Candidate* z = nullptr;
      if (rb.stop == ArcIntegrator::Stop::kFailure || rb.stop == ArcIntegrator::Stop::kMvc)
        z = zipAhead(raw.back().s, raw.back().b, -1);
      if (!z && rb.stop == ArcIntegrator::Stop::kFailure) return statusFrom(rb, "deceleration arc into s_f");
      pieces.push_back(toCurve(raw, -1, 0.0, min_ds));
      if (!z) break;
      if (arcs >= opt.max_arcs) {
        std::ostringstream os;
        os << "arc limit max_arcs = " << opt.max_arcs << " reached on the deceleration arc into s_f at s = " << z->s;
        return failedSolution(Status::kIterationLimit, os.str());
      }
      bridges.push_back(z);
      used_end.push_back(UsedSwitch{z->s, std::sqrt(z->b), z->type});
      s_start = z->back_s;
      sd_start = std::sqrt(z->back_b);
      cb = z->back;
    }
  }
  for (const Curve& c : pieces)
    for (const Node& x : c) b_known = std::max(b_known, x.b);
  if (b_known > 0.0) integ.setCeiling(kBlowUpCeiling * b_known);
  Curve B = pieces.back();
  for (size_t i = pieces.size() - 1; i-- > 0;) {
    const Curve& right = pieces[i];
    appendBridge(B, {{bridges[i]->s, bridges[i]->b}, {right.front().s, right.front().b}}, min_ds);
    const double shift = B.back().t - right.front().t;
    B.back().ar = right.front().ar;
    B.back().seg = right.front().seg;
    for (size_t k = 1; k < right.size(); ++k) {
      Node n = right[k];
      n.t += shift;
      B.push_back(n);
    }
  }

  Curve P;
  std::vector<UsedSwitch> used;
  double s0 = 0.0, sd0 = 0.0, t0 = 0.0;
  Constraint c0 = integ.bound(0.0, 0.0, +1);
  if (c0.joint < 0) return failedSolution(Status::kInfeasible, "no torque limit bounds s'' at s = 0");
  for (;;) {
    if (arcs >= opt.max_arcs) {
      std::ostringstream os;
      os << "arc limit max_arcs = " << opt.max_arcs << " reached at s = " << s0 << ", s' = " << sd0;
      return failedSolution(Status::kIterationLimit, os.str());
    }
    raw.clear();
    ArcIntegrator::Result r = integ.run(s0, sd0, c0, +1, sf, &B, false, raw);
    ++arcs;
    if (r.stop == ArcIntegrator::Stop::kTimeLimit) return statusFrom(r, "acceleration arc");
    const Candidate* z = nullptr;
    if (r.stop == ArcIntegrator::Stop::kFailure || r.stop == ArcIntegrator::Stop::kMvc)
      z = zipAhead(raw.back().s, raw.back().b, +1);
    if (!z && r.stop == ArcIntegrator::Stop::kFailure) return statusFrom(r, "acceleration arc");
    Crossing x;
    if (r.stop == ArcIntegrator::Stop::kCross) {
      if (raw.size() < 2 || !refineCrossing(integ, raw[raw.size() - 2], +1, B, true, r.s, sf, min_ds, &x, &why))
        return failedSolution(Status::kNumericalFailure, why);
      raw.back().s = x.s;
      raw.back().b = x.b;
      raw.back().al = raw.back().ar = x.a_arc;
      raw.back().t = raw[raw.size() - 2].t + x.dt_arc;
    }
    const Curve F = toCurve(raw, +1, t0, min_ds);
    if (P.empty()) {
      P = F;
    } else {
      P.back().ar = F.front().ar;
      P.back().seg = F.front().seg;
      P.back().junction = true;
      P.insert(P.end(), F.begin() + 1, F.end());
    }
    if (z) {
      // Through a zero-inertia point: bridge over it and accelerate on from its far side.
      appendBridge(P, {{z->s, z->b}, {z->fwd_s, z->fwd_b}}, min_ds);
      used.push_back(UsedSwitch{z->s, std::sqrt(z->b), z->type});
      s0 = z->fwd_s;
      sd0 = std::sqrt(z->fwd_b);
      t0 = P.back().t;
      c0 = z->fwd;
      continue;
    }
    if (r.stop == ArcIntegrator::Stop::kCross) {
      const size_t k = x.k;
      const double shift = P.back().t - x.t_curve;
      P.back().ar = x.a_curve;
      P.back().seg = B[k].seg;
      P.back().junction = true;
      for (size_t i = k + 1; i < B.size(); ++i) {
        if (B[i].s - P.back().s <= min_ds) continue;
        Node n = B[i];
        n.t += shift;
        P.push_back(n);
      }
      for (size_t i = used_end.size(); i-- > 0;)
        if (used_end[i].s > x.s) used.push_back(used_end[i]);
      break;
    }
    if (r.stop == ArcIntegrator::Stop::kTarget) {
      std::ostringstream os;
      os << "the acceleration arc reached s_f with s' = " << r.sd << " without meeting the deceleration arc";
      return failedSolution(Status::kNumericalFailure, os.str());
    }
    if (r.stop == ArcIntegrator::Stop::kZeroSpeed) {
      std::ostringstream os;
      os << "the maximum-acceleration arc stops (s' = 0) at s = " << r.s << ": no motion along the path reaches s_f";
      return failedSolution(Status::kInfeasible, os.str());
    }
    // The MVC is reached: back up from the next switching point that joins the profile.
    const double s_hit = r.s;
    const std::string hit_message = r.message;
    if (!have_candidates) {
      candidates = findCandidates(pb, opt, mvc, integ);
      have_candidates = true;
    }
    bool joined = false;
    std::string rejected;  // why candidates after s_hit were rejected
    for (const Candidate& c : candidates) {
      if (c.s <= s_hit + min_ds) continue;
      if (c.s >= B.front().s && c.b >= curveB(B, c.s)) continue;  // above the final arc: not reached
      if (arcs >= opt.max_arcs) break;
      raw.clear();
      const ArcIntegrator::Result rb = integ.run(c.back_s, std::sqrt(c.back_b), c.back, -1, 0.0, &P, false, raw);
      ++arcs;
      if (rb.stop == ArcIntegrator::Stop::kTimeLimit) return statusFrom(rb, "deceleration arc from a switching point");
      if (rb.stop != ArcIntegrator::Stop::kCross) {
        // Leaves the MVC region (or cannot be integrated): not a switching point of this profile.
        std::ostringstream os;
        os << "; " << toString(c.type) << " point at s = " << c.s << " rejected: " << rb.message;
        if (rejected.size() < 2000) rejected += os.str();
        continue;
      }
      Crossing xb;
      if (raw.size() < 2 || !refineCrossing(integ, raw[raw.size() - 2], -1, P, false, rb.s, sf, min_ds, &xb, &why))
        return failedSolution(Status::kNumericalFailure, why);
      raw.back().s = xb.s;
      raw.back().b = xb.b;
      raw.back().al = raw.back().ar = xb.a_arc;
      raw.back().t = raw[raw.size() - 2].t + xb.dt_arc;
      const Curve Bk = toCurve(raw, -1, 0.0, min_ds);
      const size_t k = xb.k;
      const double t_x = xb.t_curve;
      const bool at_sample = xb.s - P[k].s <= min_ds;
      const double a_left = at_sample ? P[k].al : xb.a_curve;
      P.resize(at_sample ? k : k + 1);
      P.push_back(Node{xb.s, xb.b, a_left, Bk.front().ar, t_x, Bk.front().seg, true});
      const double shift = t_x - Bk.front().t;
      for (size_t i = 1; i < Bk.size(); ++i) {
        Node n = Bk[i];
        n.t += shift;
        P.push_back(n);
      }
      P.back().junction = true;
      if (c.fwd_s > c.back_s) {
        // Zero-inertia bridge: b linear from (back_s, back_b) to (fwd_s, fwd_b).
        const double h = c.fwd_s - c.back_s, a = (c.fwd_b - c.back_b) / (2.0 * h);
        P.back().ar = a;
        P.back().seg = Constraint{};
        auto dtTo = [&](double s1, double b1) {
          return 2.0 * (s1 - P.back().s) / (std::sqrt(P.back().b) + std::sqrt(b1));
        };
        P.push_back(Node{c.s, c.b, a, a, P.back().t + dtTo(c.s, c.b), Constraint{}, true});
        P.push_back(Node{c.fwd_s, c.fwd_b, a, a, P.back().t + dtTo(c.fwd_s, c.fwd_b), Constraint{}, true});
      }
      while (!used.empty() && used.back().s >= xb.s) used.pop_back();
      used.push_back(UsedSwitch{c.s, std::sqrt(c.b), c.type});
      s0 = c.fwd_s;
      sd0 = std::sqrt(c.fwd_b);
      t0 = P.back().t;
      c0 = c.fwd;
      joined = true;
      break;
    }
    if (!joined) {
      if (arcs >= opt.max_arcs) {
        std::ostringstream os;
        os << "arc limit max_arcs = " << opt.max_arcs << " reached while looking for a switching point after s = " << s_hit;
        return failedSolution(Status::kIterationLimit, os.str());
      }
      return failedSolution(Status::kNumericalFailure,
                            hit_message + ", and no switching point after it joins the profile" + rejected);
    }
  }

  Solution sol;
  sol.status = Status::kSolved;
  sol.motion_time = P.back().t - P.front().t;
  sol.cost = sol.motion_time;
  sol.iterations = arcs;
  writeProfile(pb, P, opt.profile_points, sol, cache);

  Details& d = sol.details;
  d.numbers["arcs"] = arcs;
  d.numbers["segments"] = integ.segments();
  d.numbers["cvode_steps"] = static_cast<double>(integ.steps());
  d.numbers["candidate_switching_points"] = static_cast<double>(candidates.size());
  d.numbers["switching_points"] = static_cast<double>(used.size());
  d.numbers["rtol"] = opt.rtol;
  d.numbers["atol"] = opt.atol;
  std::ostringstream os;
  for (const UsedSwitch& u : used) {
    d.switches.push_back({u.s, u.sd, std::numeric_limits<double>::quiet_NaN(), toString(u.type)});
    os << (os.tellp() > 0 ? "; " : "") << toString(u.type) << " at s = " << u.s << ", s' = " << u.sd;
  }
  d.text["switching_points"] = used.empty() ? "none" : os.str();
  return sol;
}

class BangBangMethod final : public Method {
 public:
  explicit BangBangMethod(BangBangOptions o) : opt_(o) {}
  std::string name() const override { return "bangbang"; }
  Solution solve(const PathProblem& problem, double eps2) override { return solveBangBang(problem, eps2, opt_); }

 private:
  BangBangOptions opt_;
};

// The time-optimal problem only; zero-inertia points (singular arcs) and velocity limits (boundary
// arcs on the velocity cap) are handled.
Capabilities bangbangCapabilities() {
  Capabilities c;
  c.eps2_positive = false;
  c.time_limit_option = "time_limit_s";
  return c;
}

std::string fmt(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

}  // namespace

std::string BangBangOptions::validate() const {
  std::ostringstream os;
  if (!(rtol >= 1e-14 && rtol <= 1e-2)) os << "rtol = " << rtol << " is outside [1e-14, 1e-2]";
  else if (!(atol > 0.0 && atol <= 1.0)) os << "atol = " << atol << " is outside (0, 1]";
  else if (profile_points < 2) os << "profile_points = " << profile_points << " is below 2";
  else if (scan_points < 2) os << "scan_points = " << scan_points << " is below 2";
  else if (max_arcs < 2) os << "max_arcs = " << max_arcs << " is below 2";
  else if (!(time_limit_s > 0.0)) os << "time_limit_s = " << time_limit_s << " is not positive";
  return os.str();
}

Solution solveBangBang(const PathProblem& problem, double eps2, const BangBangOptions& options) {
  const std::string why = options.validate();
  if (!why.empty()) throw InputError("method 'bangbang': " + why);
  if (!(eps2 >= 0.0)) throw InputError("method 'bangbang': eps2 = " + fmt(eps2) + " must be >= 0");
  Stopwatch clock;
  Solution sol;
  // The profile's path evaluations, read again by the final check; per thread, its storage kept from
  // one solve to the next (as writeProfile's arrays).
  thread_local PathValueCache cache(problem.dof());
  cache.clear(problem.dof());
  // bangbang handles every problem attribute; only eps2 > 0 is outside it. The attributes (a
  // sampling of the path, ~2000 evaluations, as costly as a quarter of a solve on two-link-line) are
  // then needed only for the explanation's wording.
  const Capabilities caps = bangbangCapabilities();
  const bool attribute_free = caps.max_dof == 0 && caps.velocity_limits && caps.zero_inertia_points &&
                              caps.gravity && caps.velocity_products && caps.varying_inertia && caps.asymmetric_limits;
  const bool applicable = attribute_free && ((eps2 == 0.0 && caps.eps2_zero) || (eps2 > 0.0 && caps.eps2_positive));
  const std::string na = applicable ? "" : explainNotApplicable("bangbang", caps, attributesOf(problem), eps2);
  if (!na.empty()) {
    sol = failedSolution(Status::kNotApplicable, na);
  } else {
    try {
      sol = solveImpl(problem, options, clock, cache);
    } catch (const std::exception& e) {
      sol = failedSolution(Status::kError, std::string("bangbang: ") + e.what());
    }
  }
  // The final check: the written profile as the evaluator reads it (methods/common/limit_check.h).
  if (options.final_check) {
    cache.setRecording(false);  // one check: what it evaluates is not read again
    finalCheck("bangbang", problem, sol, "", {}, false, &cache);
  } else {
    reportExcess(problem, sol);
  }
  sol.solve_time_s = clock.seconds();
  return sol;
}

MethodInfo bangbangMethodInfo() {
  const BangBangOptions d;
  MethodInfo info;
  info.name = "bangbang";
  info.kind = MethodKind::kTimeOptimalIntegrator;
  info.capabilities = bangbangCapabilities();
  info.summary =
      "time-optimal (eps2 = 0) phase-plane integration: maximum acceleration/deceleration arcs "
      "joined at switching points on the maximum-velocity curve (CVODE with root finding)";
  info.options = {
      {"rtol", fmt(d.rtol), "CVODE relative tolerance (motion time converges as it tightens)"},
      {"atol", fmt(d.atol), "CVODE absolute tolerance on s and s'"},
      {"profile_points", std::to_string(d.profile_points),
       "uniform samples of the returned profile (integration steps and switching/junction points are added exactly)"},
      {"scan_points", std::to_string(d.scan_points), "scan intervals when searching the MVC for switching points"},
      {"max_arcs", std::to_string(d.max_arcs), "limit on integrated bang-bang arcs (iteration_limit beyond)"},
      {"final_check", "true",
       "flag (numerical_failure) a profile that exceeds a limit by more than 1e-6 as the evaluator reads it; "
       "false: report the excess with status acceptable"},
      {"time_limit_s", fmt(d.time_limit_s), "wall-clock limit of one solve (time_limit beyond)"},
  };
  info.make = [](const OptionMap& m) -> std::unique_ptr<Method> {
    OptionReader r(m, "bangbang");
    BangBangOptions o;
    o.rtol = r.getDouble("rtol", o.rtol, 1e-14, 1e-2);
    o.atol = r.getDouble("atol", o.atol, 1e-300, 1.0);
    o.profile_points = r.getInt("profile_points", o.profile_points, 2, 100000000);
    o.scan_points = r.getInt("scan_points", o.scan_points, 2, 100000000);
    o.max_arcs = r.getInt("max_arcs", o.max_arcs, 2, 100000000);
    o.final_check = r.getBool("final_check", o.final_check);
    o.time_limit_s = r.getDouble("time_limit_s", o.time_limit_s, 1e-6, 1e9);
    r.finish();
    return std::make_unique<BangBangMethod>(o);
  };
  return info;
}

}  // namespace tebench
