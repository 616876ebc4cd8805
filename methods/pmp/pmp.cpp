#include "methods/pmp/pmp.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <iomanip>
#include <numeric>
#include <sstream>

#include "methods/common/cvode_integrator.h"
#include "methods/common/limit_check.h"

namespace tebench {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMachEps = std::numeric_limits<double>::epsilon();

// State vector y = (s, s', lambda1, lambda2, J): J is the running cost, integrated alongside so
// that the method's own cost carries the integration accuracy.
constexpr int kNumStates = 5;
enum StateIndex { kS = 0, kV = 1, kL1 = 2, kL2 = 3, kJ = 4 };

// Root functions; every one is positive while the current arc is valid and the event is its
// crossing to negative (CVODE direction -1 for all).
constexpr int kNumRoots = 6;
enum RootIndex {
  kRootLeave = 0,   // interior: s''_max - u_int;  bound arc: +-nu (the multiplier's sign)
  kRootJoint = 1,   // interior: u_int - s''_min;  bound arc: another joint becomes tighter
  kRootMvc = 2,     // bound arc: s''_max - s''_min (the maximum-velocity curve); interior: 1
  kRootStop = 3,    // s' (returning to rest: the end event)
  kRootEnd = 4,     // s_f - s (reaching the end of the path while still moving)
  kRootBreak = 5,   // s_k - s at the next path breakpoint (q''' jumps: the integrator restarts)
};

// Bracketing: a cold guess moves by this fraction of itself, and each failed step grows by
// kBracketGrowth. kMaxBracketSteps caps the expansion (2^-? to 3^40 covers any double scale).
constexpr double kColdStepRel = 0.25;
constexpr double kBracketGrowth = 3.0;
constexpr int kMaxBracketSteps = 60;
// With no extrapolation available, the first warm step is this fraction of |lambda1|.
constexpr double kWarmStepRel = 1e-3;
// Smallest warm step relative to |lambda1|: a few hundred ulps, so that the first step is
// resolved by the integration even when the guess is already converged.
constexpr double kMinStepRel = 1e-12;
// A trajectory that reaches s_f while still moving gets the miss b / (2 a) it would need to stop
// with deceleration a = -u; when u is not a deceleration the floor below (relative to the
// largest bound magnitude) keeps the miss finite and positive.
constexpr double kDecelFloorRel = 1e-3;
// Integration horizon: this many times a rest-to-rest estimate of the motion time. A trajectory
// that is still moving then is reported as "end event never reached".
constexpr double kHorizonFactor = 1e3;
// Largest torque violation (PathProblem::torqueViolation, relative to the violated limit)
// tolerated at the recorded samples: on bound arcs tau is the limit to rounding; interior arcs are
// strictly inside. 2e-8 of the limit is 1e-8 of the range tau_max - tau_min for symmetric limits,
// the tolerance this check had when it measured against the range.
constexpr double kSampleTorqueTol = 2e-8;
// At the end event an interior control may lie this far (relative to s''_max - s''_min) outside
// the bounds: the root location's own error. Beyond it the arm was stopped by an interior arc
// too short to resolve (a jump of u past its bound), which is not a trajectory.
constexpr double kArcSlackRel = 1e-6;
// A run reaching the MVC within this relative distance in lambda1(0) of the best stopped run marks
// an optimum that touches the curve (shoot()): the bracket collapsed onto that jump.
constexpr double kMvcContactRel = 1e-9;
// Recorded samples closer than this (relative to s_f) to the start or the end are left out of
// the profile. The states carry errors (CVODE's atol on s', ~1e-12; near s_f the rounding of s,
// ~1e-16 s_f) that a piece of length h passes on to its slope, i.e. to s'' and the torque, as
// error / h: on the point mass at eps2 = 0.01, pieces of 2e-11 next to the start were read
// 5.6e-6 over the torque limit, at 1e-9 s_f 5e-10. Near s_f the rounding alone would allow
// ~1e-12 s_f. The piece that reaches rest is then read with the O(h^1.5) error of an interior-arc
// end over <= 1e-9 s_f: measured 1e-10 of the motion time on two-link-line.
constexpr double kStartSampleRel = 1e-9;
constexpr double kEndSampleRel = 1e-9;
// A rest end reached on a bound arc keeps its samples this many uniform path spacings
// (s_f / samples) away. Uniform time samples come closer to rest ends in s like (k dt)^2: the
// last pieces were ~3e-7 s_f long, and the states' errors of ~1e-13 s_f (the integration's, and
// the stop root's location) turned into a torque 1.1-1.4e-6 of the limit over it, as the
// evaluator reads the pieces (random regression seeds 76, 106: the final lower arc; 125: the
// initial upper arc). On a bound arc b(s) is smooth (u does not depend on s' = sqrt(b)), so one
// longer piece reads it to O(h^4); interior ends are graded instead (sampleTimes()).
constexpr double kBoundRestGap = 0.5;
// Recorded samples graded towards each rest end over kRestSpan uniform intervals (sampleTimes()).
constexpr int kRestSpan = 16;
// Integration steps after a restart whose states are not recorded (run()).
constexpr int kFreshSteps = 3;
// ... nor samples closer to the restart than this fraction of a uniform sample spacing.
constexpr double kFreshSpacing = 0.5;
constexpr double kRestRatio = 0.9;
// Automatic start: when neither the continuation from the last solved value nor a cold start at
// the target succeeds, cold starts at 10, 100, ... times the target (continuing down) are tried.
constexpr int kColdStartDecades = 3;
// Continuation: halve the log-step at most this many times before giving up.
constexpr int kMaxContinuationRefinements = 6;
// Two eps2 closer than this (relative) are the same continuation step (1e-5 / 10 != 1e-6).
constexpr double kSameEps2Rel = 1e-9;

// The next continuation step from `from` towards `target` < from.
double nextStep(double from, double target, double factor) {
  const double next = from / factor;
  return next <= target * (1.0 + kSameEps2Rel) ? target : next;
}

struct Mode {
  int arc = 0;     // 0 interior, +1 on the upper bound s''_max, -1 on the lower bound s''_min
  int joint = -1;  // joint whose torque limit is active on a bound arc
};

const char* arcName(int arc) { return arc > 0 ? "upper" : (arc < 0 ? "lower" : "interior"); }

std::string num(double x) {
  std::ostringstream os;
  os << std::setprecision(6) << x;
  return os.str();
}

// One sample of the recorded trajectory.
struct Sample {
  double t;
  double y[kNumStates];
  Mode mode;
  bool at_root = false;  // a located root (arc switch or end event)
};

enum class RunEnd { kStopped, kReachedEnd, kMvc, kHorizon, kTimeLimit, kFailure };

struct Run {
  RunEnd end = RunEnd::kFailure;
  double miss = kNaN;  // s(t*) - s_f, or the extension described at kDecelFloorRel
  double t_end = kNaN, s_end = kNaN, sdot_end = kNaN, cost = kNaN;
  int end_arc = -1;  // the arc at the end event (0: interior), -1 before one
  std::string reason;
  bool usable() const { return end == RunEnd::kStopped || end == RunEnd::kReachedEnd || end == RunEnd::kMvc; }
};

// Start of the trajectory at rest: u(0) and lambda2(0) from H = 0 (independent of lambda1).
struct Start {
  bool feasible = false;
  std::string reason;
  double u0 = kNaN, lambda2 = kNaN;
  Mode mode;
};

// The state-costate system and its CVODE integrator for one problem; one eps2 at a time.
class Shooter final : public OdeSystem {
 public:
  Shooter(const PathProblem& problem, const PmpOptions& opt)
      : pb_(problem), opt_(opt), n_(problem.dof()), p_(n_), ws_(n_), tau_(n_), ub_(n_), lb_(n_),
        tmp_(n_), breaks_(problem.path().breakpoints()), cvode_(*this, config(opt)) {
    std::sort(breaks_.begin(), breaks_.end());
  }
  Shooter(const Shooter&) = delete;
  Shooter& operator=(const Shooter&) = delete;

  bool ready() const { return cvode_.ok(); }
  const std::string& setupMessage() const { return cvode_.message(); }
  int optSamples() const { return opt_.samples; }
  int integrations() const { return integrations_; }
  // The last recording run's right-hand-side and root-function calls, and how many of them were
  // replayed from the shooting run before it (run()).
  size_t recordingCalls() const { return log_.seen(); }
  size_t replayedCalls() const { return log_.replayed(); }
  void setDeadline(const Stopwatch* clock, double limit_s) {
    clock_ = clock;
    limit_s_ = limit_s;
    cvode_.setDeadline([this] { return pastDeadline(); });
  }
  bool pastDeadline() const { return clock_ && clock_->seconds() > limit_s_; }

  // Fixes eps2 and the start (u(0), lambda2(0), first arc).
  const Start& setEps2(double eps2) {
    e2_ = eps2;
    start_ = Start{};
    pb_.evaluate(0.0, p_, ws_);
    bounds(0.0);
    const double mm = p_.m.squaredNorm(), mg = p_.m.dot(p_.g), gg = p_.g.squaredNorm();
    double lo = -kInf, hi = kInf;
    int jlo = -1, jhi = -1;
    for (int i = 0; i < n_; ++i) {
      if (ub_[i] < hi) { hi = ub_[i]; jhi = i; }
      if (lb_[i] > lo) { lo = lb_[i]; jlo = i; }
    }
    if (!(lo <= hi) || !(hi > 0.0)) {
      start_.reason = "the arm cannot accelerate forward from rest at s = 0 (s''_min = " + num(lo) +
                      ", s''_max = " + num(hi) + ")";
      return start_;
    }
    // Interior start: H = 1 + eps2 |m u + g|^2 + lambda2 u = 0 with dH/du = 0 gives
    // u^2 = (1 + eps2 g.g) / (eps2 m.m), lambda2 = -2 eps2 (m.m u + m.g).
    const double u_int = std::sqrt((1.0 + eps2 * gg) / (eps2 * mm));
    Start st;
    if (u_int > hi || u_int < lo) {
      // Bound start (paper eq. 26, with gravity): H = 0 at u = the active bound.
      st.u0 = u_int > hi ? hi : lo;
      st.mode = u_int > hi ? Mode{+1, jhi} : Mode{-1, jlo};
      PathProblem::torque(p_, st.u0, 0.0, tau_);
      st.lambda2 = -(1.0 + eps2 * tau_.squaredNorm()) / st.u0;
    } else {
      st.u0 = u_int;
      st.mode = Mode{0, -1};
      st.lambda2 = -2.0 * eps2 * (mm * u_int + mg);
    }
    st.feasible = true;
    start_ = st;
    horizon_ = kHorizonFactor * 2.0 * std::sqrt(pb_.length() / st.u0);
    return start_;
  }

  // A cold guess for lambda1(0) = dJ/ds at the start: for the point mass it is -J/(2 s_f) with J
  // about the motion time, estimated from u(0).
  double coldGuess() const { return -2.0 * std::sqrt(pb_.length() / start_.u0) / (2.0 * pb_.length()); }

  // The recorded sample times on (0, t_grid): `samples` uniform points, and within kRestSpan
  // uniform intervals of each rest end a geometric grading instead (ratio kRestRatio, down to
  // 2^-20 of an interval). Near rest on an interior arc u depends on s' = sqrt(b), so
  // b(s) = 2 u (s - s_end) + O(|s - s_end|^1.5) is not smooth in s, and its cubic Hermite reading
  // is accurate only where a piece is short against its distance d from the rest end: uniform
  // time samples give pieces of 2 dt / t times d there, i.e. as long as d itself next to the
  // end. Those few pieces made the evaluator's motion time 1.7e-8 short on two-link-line
  // (eps2 = 1e-3, 2000 samples); graded, every piece is at most 1 - kRestRatio^2 of its d
  // (docs/method-pmp.md, "Output"). Only an end reached on an interior arc is graded: on a bound
  // arc u does not depend on s' and b(s) is smooth, while near s_f pieces of ~1e-12 s_f would
  // carry the rounding of s (~1e-16 s_f) into their slope, i.e. into s'' and the torque.
  std::vector<double> sampleTimes(double t_grid, bool grade_start, bool grade_end) const {
    std::vector<double> g;
    if (opt_.samples <= 0) return g;
    const double dt = t_grid / opt_.samples;
    const int span = std::min(kRestSpan, opt_.samples / 2);
    std::vector<double> near;  // distances from a rest end, decreasing
    for (double d = span * dt * kRestRatio; d > dt * 0x1p-20; d *= kRestRatio) near.push_back(d);
    if (grade_start)
      for (auto it = near.rbegin(); it != near.rend(); ++it) g.push_back(*it);
    for (int k = grade_start ? span : 1; k < (grade_end ? opt_.samples - span + 1 : opt_.samples); ++k)
      g.push_back(k * dt);
    if (grade_end)
      for (double d : near) g.push_back(t_grid - d);
    return g;
  }

  // Integrates from rest with lambda1(0) = lambda1 until s' = 0 (or the path end, the MVC, a
  // failure). With rec, records every CVODE step, every arc switch (both sides) and `samples`
  // uniform time points up to t_grid.
  //
  // A run without rec keeps a log of its right-hand-side and root-function calls (CallLog); a run
  // with rec at the same eps2 replays it: CVODE's calls repeat those of the run before it call for
  // call when lambda1 is the same (the recording only reads CVODE's interpolant between steps), so
  // each call whose inputs (t, y, arc, breakpoint) equal the logged ones bit for bit returns the
  // logged values instead of evaluating the dynamics again. The first call that differs ends the
  // replay and everything from there on is evaluated: the numbers are the same either way.
  Run run(double lambda1, std::vector<Sample>* rec = nullptr, double t_grid = 0.0,
          std::vector<double>* switches = nullptr, std::vector<int>* switch_arcs = nullptr, bool grade_end = false) {
    ++integrations_;
    log_.begin(rec ? CallLog::kReplay : CallLog::kRecord, e2_);
    Run r;
    double* y = cvode_.state();
    y[kS] = 0.0; y[kV] = 0.0; y[kL1] = lambda1; y[kL2] = start_.lambda2; y[kJ] = 0.0;
    mode_ = start_.mode;
    next_break_ = static_cast<size_t>(std::upper_bound(breaks_.begin(), breaks_.end(), 0.0) - breaks_.begin());
    stop_reason_.clear();
    if (!cvode_.reinit(0.0)) {
      r.reason = cvode_.message();
      return r;
    }
    double t = 0.0;
    const std::vector<double> grid =
        (rec && t_grid > 0.0) ? sampleTimes(t_grid, start_.mode.arc == 0, grade_end) : std::vector<double>{};
    size_t k_grid = 0;
    int steps_since_restart = kFreshSteps + 1;  // the start from rest is recorded from its first step
    double t_restart = -kInf;
    const double grid_dt = (t_grid > 0.0 && opt_.samples > 0) ? t_grid / opt_.samples : 0.0;
    if (rec) rec->push_back(sample(0.0, y));
    if (switches) { switches->clear(); switch_arcs->clear(); }
    while (true) {
      const CvodeIntegrator::Step step = cvode_.step(horizon_, &t);
      if (step == CvodeIntegrator::Step::kFailure) {
        if (stop_reason_ == "time" || cvode_.timedOut()) {
          r.end = RunEnd::kTimeLimit;
          r.reason = "time limit of " + num(limit_s_) + " s reached during an integration";
        } else {
          r.end = RunEnd::kFailure;
          r.reason = "CVODE failed at t = " + num(t) + ", s = " + num(y[kS]) + ": " +
                     (stop_reason_.empty() ? cvode_.message() : stop_reason_ + " (" + cvode_.message() + ")");
        }
        return r;
      }
      const bool at_root = step == CvodeIntegrator::Step::kRoot;
      ++steps_since_restart;
      if (rec) {
        // The first steps after a restart (arc switch, path breakpoint) are short and of low
        // order: their states carry errors of the order of the tolerance, which samples a few
        // 1e-6 apart turn into an s'' inconsistent with the samples' s' (2.6e-6 of a torque limit
        // read between them on two-link-line at eps2 = 5.8e-5). They are not recorded; the
        // switch itself is (below), and the next samples are far enough from it. The state at
        // the restart is itself interpolated to the tolerance, so samples also keep half a
        // uniform spacing from it.
        const double near = kFreshSpacing * grid_dt;  // nor closer to the restart than this
        const bool fresh = steps_since_restart <= kFreshSteps || t - t_restart < near;
        double yk[kNumStates];
        for (; k_grid < grid.size() && grid[k_grid] < t; ++k_grid) {
          if (fresh || grid[k_grid] - t_restart < near) continue;
          if (!cvode_.interpolate(grid[k_grid], yk)) {
            r.reason = "recording the trajectory: " + cvode_.message();
            return r;
          }
          rec->push_back(sample(grid[k_grid], yk));
        }
        if (!fresh || at_root) {
          rec->push_back(sample(t, y));
          rec->back().at_root = at_root;
        }
      }
      if (at_root) {
        if (!cvode_.rootsFound(roots_)) {
          r.reason = cvode_.message();
          return r;
        }
        const int* roots = roots_.data();
        if ((roots[kRootStop] != 0 || roots[kRootEnd] != 0) &&
            (roots[kRootLeave] != 0 || roots[kRootJoint] != 0 || roots[kRootMvc] != 0)) {
          // The interior arc has become shorter than the root location resolves: the control
          // jumped past its bound and stopped the arm within one located root. Not a trajectory.
          r.end = RunEnd::kFailure;
          r.reason = "an arc switch and the end event coincide at t = " + num(t) + ", s = " + num(y[kS]) +
                     " (the " + arcName(mode_.arc) + " arc is shorter than the root location resolves)";
          return r;
        }
        if (roots[kRootStop] != 0 || roots[kRootEnd] != 0) {
          compute(y, mode_);
          if (mode_.arc == 0 && (u_int_ > hi_ + kArcSlackRel * (hi_ - lo_) || u_int_ < lo_ - kArcSlackRel * (hi_ - lo_))) {
            r.end = RunEnd::kFailure;
            r.reason = "the end event came inside an unresolved interior arc (u_int = " + num(u_int_) +
                       " outside [" + num(lo_) + ", " + num(hi_) + "] at s = " + num(y[kS]) + ")";
            return r;
          }
        }
        if (roots[kRootStop] != 0 || roots[kRootEnd] != 0) r.end_arc = mode_.arc;
        if (roots[kRootStop] != 0) {
          r.end = RunEnd::kStopped;
          r.miss = y[kS] - pb_.length();
          break;
        }
        if (roots[kRootEnd] != 0) {
          r.end = RunEnd::kReachedEnd;
          compute(y, mode_);
          const double floor = kDecelFloorRel * std::max({std::abs(hi_), std::abs(lo_), 1e-300});
          r.miss = y[kV] * y[kV] / (2.0 * std::max(-u_, floor));
          break;
        }
        if (roots[kRootBreak] != 0) ++next_break_;
        if (roots[kRootBreak] != 0 && roots[kRootLeave] == 0 && roots[kRootJoint] == 0 && roots[kRootMvc] == 0) {
          // A path breakpoint: the right-hand side's derivatives jump there (q''' does), so the
          // multistep history is restarted instead of being carried across it.
          if (!cvode_.reinit(t)) {
            r.reason = "at a path breakpoint: " + cvode_.message();
            return r;
          }
          steps_since_restart = 0;
          t_restart = t;
          continue;
        }
        if (roots[kRootMvc] != 0) {
          r.end = RunEnd::kMvc;
          // Too fast: count it as an overshoot by the whole path (only the sign matters).
          r.miss = pb_.length();
          r.reason = "reached the maximum-velocity curve at s = " + num(y[kS]) + ", s' = " + num(y[kV]);
          break;
        }
        switchMode(y, roots);
        if (switches) { switches->push_back(t); switch_arcs->push_back(mode_.arc); }
        if (rec) {
          rec->push_back(sample(t, y));
          rec->back().at_root = true;
        }
        if (!cvode_.reinit(t)) {
          r.reason = "at an arc switch: " + cvode_.message();
          return r;
        }
        steps_since_restart = 0;
        t_restart = t;
        continue;
      }
      if (t >= horizon_) {
        r.end = RunEnd::kHorizon;
        r.reason = "end event never reached: still moving (s = " + num(y[kS]) + ", s' = " + num(y[kV]) +
                   ") at t = " + num(t) + " s";
        return r;
      }
    }
    r.t_end = t;
    r.s_end = y[kS];
    r.sdot_end = y[kV];
    r.cost = y[kJ];
    return r;
  }

  // Derived quantities at a recorded sample (for the solution's series).
  struct Derived {
    double u, nu, H;
  };
  Derived derived(const Sample& smp, VectorXd& tau_out) {
    compute(smp.y, smp.mode, false, false);
    tau_out = tau_;
    const double H = 1.0 + e2_ * tau_.squaredNorm() + smp.y[kL1] * smp.y[kV] + smp.y[kL2] * u_;
    return {u_, nu_, H};
  }

 private:
  // Per-joint bounds on s'' at b = s'^2 at the current point p_.
  void bounds(double b) { pb_.jointAccelBounds(p_, b, lb_, ub_); }

  static CvodeConfig config(const PmpOptions& opt) {
    CvodeConfig c;
    c.states = kNumStates;
    c.method = opt.integrator == "bdf" ? CvodeConfig::Method::kBdf : CvodeConfig::Method::kAdams;
    c.rtol = opt.rtol;
    c.atol = opt.atol;
    c.roots = kNumRoots;
    c.root_directions.assign(kNumRoots, -1);
    c.max_steps = opt.max_steps;
    c.silence_hnil = true;
    return c;
  }

  // Everything at (y, mode): u, tau, nu, the root functions' ingredients and, with derivatives
  // (the right-hand side only), the slopes of the active bound that enter the costate rates. The
  // root functions, arc switches and recorded samples need no derivatives of the dynamics:
  // PathProblem::evaluateValues gives the same m, c, g at about half the cost of evaluate().
  // Without all_bounds (the right-hand side and the recorded samples: u, tau, nu alone) the
  // per-joint bounds are taken only on a bound arc, whose u is one of them, and hi_, lo_ are left
  // NaN; the numbers computed are the same.
  void compute(const double* y, Mode mode, bool derivatives = false, bool all_bounds = true) {
    const double s = y[kS], v = y[kV], l2 = y[kL2];
    if (derivatives) pb_.evaluate(s, p_, ws_);
    else pb_.evaluateValues(s, p_, ws_);
    const double b = v * v;
    hi_ = lo_ = kNaN;
    if (all_bounds || mode.arc != 0) bounds(b);
    if (all_bounds) {
      hi_ = kInf; lo_ = -kInf;
      for (int i = 0; i < n_; ++i) { hi_ = std::min(hi_, ub_[i]); lo_ = std::max(lo_, lb_[i]); }
    }
    const double mm = p_.m.squaredNorm();
    u_int_ = -(l2 + 2.0 * e2_ * (p_.m.dot(p_.c) * b + p_.m.dot(p_.g))) / (2.0 * e2_ * mm);
    u_ = mode.arc == 0 ? u_int_ : (mode.arc > 0 ? ub_[mode.joint] : lb_[mode.joint]);
    PathProblem::torque(p_, u_, b, tau_);
    // nu = mu1 - mu2 = -(lambda2 + 2 eps2 m.tau): mu1 >= 0 on upper arcs, mu2 = -nu >= 0 on lower.
    nu_ = mode.arc == 0 ? 0.0 : -(l2 + 2.0 * e2_ * p_.m.dot(tau_));
    // Derivatives of the active bound (tau_lim_j - c_j b - g_j) / m_j at u = that bound.
    dub_ds_ = 0.0; dub_dv_ = 0.0;
    if (derivatives && mode.arc != 0) {
      const int j = mode.joint;
      dub_ds_ = -(p_.dc[j] * b + p_.dg[j] + p_.dm[j] * u_) / p_.m[j];
      dub_dv_ = -2.0 * p_.c[j] * v / p_.m[j];
    }
  }

  int rhs(double t, const double* y, double* f) override {
    Shooter* self = this;
    if (self->pastDeadline()) { self->stop_reason_ = "time"; return -1; }
    if (log_.replay(false, t, y, mode_, next_break_, f, kNumStates)) return 0;
    self->compute(y, self->mode_, true, false);
    const double e2 = self->e2_, v = y[kV], u = self->u_;
    const PathPoint& p = self->p_;
    self->tmp_ = p.dm * u + p.dc * (v * v) + p.dg;  // d tau / ds at fixed (s', u)
    f[kS] = v;
    f[kV] = u;
    f[kL1] = -2.0 * e2 * self->tau_.dot(self->tmp_) + self->nu_ * self->dub_ds_;
    f[kL2] = -4.0 * e2 * v * self->tau_.dot(p.c) - y[kL1] + self->nu_ * self->dub_dv_;
    f[kJ] = 1.0 + e2 * self->tau_.squaredNorm();
    for (int i = 0; i < kNumStates; ++i)
      if (!std::isfinite(f[i])) {
        self->stop_reason_ = "non-finite right-hand side at s = " + num(y[kS]) + ", s' = " + num(v);
        return -1;
      }
    log_.record(false, t, y, mode_, next_break_, f, kNumStates);
    return 0;
  }

  int roots(double t, const double* y, double* g) override {
    Shooter* self = this;
    if (log_.replay(true, t, y, mode_, next_break_, g, kNumRoots)) return 0;
    self->compute(y, self->mode_);
    const Mode m = self->mode_;
    const int n = self->n_;
    if (m.arc == 0) {
      g[kRootLeave] = self->hi_ - self->u_int_;
      g[kRootJoint] = self->u_int_ - self->lo_;
      g[kRootMvc] = 1.0;
    } else if (m.arc > 0) {
      double other = kInf;
      for (int i = 0; i < n; ++i) if (i != m.joint) other = std::min(other, self->ub_[i]);
      g[kRootLeave] = self->nu_;
      g[kRootJoint] = std::isfinite(other) ? other - self->ub_[m.joint] : 1.0;
      g[kRootMvc] = self->ub_[m.joint] - self->lo_;
    } else {
      double other = -kInf;
      for (int i = 0; i < n; ++i) if (i != m.joint) other = std::max(other, self->lb_[i]);
      g[kRootLeave] = -self->nu_;
      g[kRootJoint] = std::isfinite(other) ? self->lb_[m.joint] - other : 1.0;
      g[kRootMvc] = self->hi_ - self->lb_[m.joint];
    }
    g[kRootStop] = y[kV];
    g[kRootEnd] = self->pb_.length() - y[kS];
    g[kRootBreak] = self->next_break_ < self->breaks_.size() ? self->breaks_[self->next_break_] - y[kS] : 1.0;
    log_.record(true, t, y, mode_, next_break_, g, kNumRoots);
    return 0;
  }

  // The new arc after a root of kRootLeave or kRootJoint at state y.
  void switchMode(const double* y, const int* roots) {
    compute(y, mode_);
    Mode next = mode_;
    if (mode_.arc == 0) {
      if (roots[kRootLeave] != 0) next = Mode{+1, argUb()};
      else next = Mode{-1, argLb()};
    } else if (roots[kRootLeave] != 0) {
      next = Mode{0, -1};
    } else {
      // Another joint's bound became the tighter one.
      int best = -1;
      for (int i = 0; i < n_; ++i) {
        if (i == mode_.joint) continue;
        if (best < 0 || (mode_.arc > 0 ? ub_[i] < ub_[best] : lb_[i] > lb_[best])) best = i;
      }
      next.joint = best;
    }
    mode_ = next;
  }
  int argUb() const { return static_cast<int>(std::min_element(ub_.data(), ub_.data() + n_) - ub_.data()); }
  int argLb() const { return static_cast<int>(std::max_element(lb_.data(), lb_.data() + n_) - lb_.data()); }

  Sample sample(double t, const double* y) const {
    Sample s;
    s.t = t;
    std::copy(y, y + kNumStates, s.y);
    s.mode = mode_;
    return s;
  }

  // The calls of the last run without recording (see run()): each one's inputs and results.
  class CallLog {
   public:
    enum Use { kRecord, kReplay };
    // A run starts: kRecord clears the log; kReplay replays it when it was recorded at eps2.
    void begin(Use use, double eps2) {
      pos_ = 0;
      seen_ = 0;
      if (use == kRecord) {
        calls_.clear();
        eps2_ = eps2;
        state_ = kRecording;
      } else {
        state_ = eps2 == eps2_ && !calls_.empty() ? kReplaying : kOff;
      }
    }
    // Of the calls since the last begin(kReplay): how many there were, and how many were replayed.
    size_t seen() const { return seen_; }
    size_t replayed() const { return pos_; }
    void record(bool root, double t, const double* y, const Mode& mode, size_t next_break, const double* out, int n) {
      if (state_ != kRecording) return;
      if (calls_.size() >= kMaxCalls) {  // a very long run: the recording evaluates beyond this
        state_ = kOff;
        return;
      }
      Call& c = calls_.emplace_back();
      set(c, root, t, y, mode, next_break);
      std::copy(out, out + n, c.out);
    }
    // The logged results of this call into out when its inputs are the next logged call's.
    bool replay(bool root, double t, const double* y, const Mode& mode, size_t next_break, double* out, int n) {
      ++seen_;
      if (state_ != kReplaying) return false;
      Call probe;
      set(probe, root, t, y, mode, next_break);
      if (pos_ >= calls_.size() || !same(probe, calls_[pos_])) {
        state_ = kOff;
        return false;
      }
      std::copy(calls_[pos_].out, calls_[pos_].out + n, out);
      ++pos_;
      return true;
    }

   private:
    struct Call {
      double in[kNumStates + 1];  // t, y
      int arc, joint;
      size_t next_break;
      bool root;
      double out[std::max(kNumStates, kNumRoots)];
    };
    static void set(Call& c, bool root, double t, const double* y, const Mode& mode, size_t next_break) {
      c.in[0] = t;
      std::copy(y, y + kNumStates, c.in + 1);
      c.arc = mode.arc;
      c.joint = mode.joint;
      c.next_break = next_break;
      c.root = root;
    }
    // Bit for bit (memcmp: -0 and +0 differ, as they may in what follows).
    static bool same(const Call& a, const Call& b) {
      return a.root == b.root && a.arc == b.arc && a.joint == b.joint && a.next_break == b.next_break &&
             std::memcmp(a.in, b.in, sizeof a.in) == 0;
    }
    // At most this many calls are kept (120 bytes each, ~8 MB; a warm PUMA 560 run makes ~840).
    static constexpr size_t kMaxCalls = size_t{1} << 16;
    enum State { kOff, kRecording, kReplaying } state_ = kOff;
    std::vector<Call> calls_;
    double eps2_ = kNaN;
    size_t pos_ = 0, seen_ = 0;
  };

  const PathProblem& pb_;
  const PmpOptions& opt_;
  int n_;
  PathPoint p_;
  PathWorkspace ws_;
  VectorXd tau_, ub_, lb_, tmp_;
  double e2_ = kNaN;
  Start start_;
  Mode mode_;
  double horizon_ = kInf;
  // Values set by compute():
  double hi_ = kNaN, lo_ = kNaN, u_int_ = kNaN, u_ = kNaN, nu_ = kNaN, dub_ds_ = 0.0, dub_dv_ = 0.0;
  const Stopwatch* clock_ = nullptr;
  double limit_s_ = kInf;
  std::string stop_reason_;
  int integrations_ = 0;
  std::vector<int> roots_;
  std::vector<double> breaks_;  // the path's breakpoints, sorted
  size_t next_break_ = 0;
  CallLog log_;
  CvodeIntegrator cvode_;
};

// Outcome of the 1-D search on lambda1(0) for one eps2.
struct Shot {
  Status status = Status::kError;
  std::string message;
  double lambda1 = kNaN, miss = kNaN;
  int evals = 0;
  Run run;  // the run at lambda1
};

bool sameSign(double a, double b) { return (a > 0.0 && b > 0.0) || (a < 0.0 && b < 0.0); }

// Bracket the root of miss(lambda1) starting at `guess` with first step `step`, then Brent's
// method (inverse quadratic interpolation safeguarded by bisection). The miss increases with
// lambda1 (a larger lambda1 keeps lambda2 low, so the arm accelerates longer).
Shot shoot(Shooter& sh, double eps2, double guess, double step, const PmpOptions& opt, double sf) {
  Shot out;
  const double ftol = opt.miss_tol * sf;
  // The search aims at miss = -ftol/2: converged runs then stop (s' = 0) just short of s_f. A run
  // that reaches s_f still moving has a miss of O(s'^2) but would misstate the motion time by
  // O(s'), so it never counts as converged.
  const double offset = 0.5 * ftol;
  double best_x = kNaN, best_f = kInf;  // best stopped run (|miss| smallest)
  double any_x = kNaN, any_f = kInf;    // best run of any kind
  Run best_run, any_run, solved_run;
  double solved_x = kNaN;
  // The run closest to the best stopped one in lambda1(0) that reached the maximum-velocity
  // curve, and where: if the search ends between the two, the optimum touches the curve there.
  double mvc_x = kNaN, mvc_s = kNaN;
  std::string last_reason;
  auto f = [&](double x, double& fx) -> bool {
    ++out.evals;
    Run r = sh.run(x);
    if (r.end == RunEnd::kTimeLimit) { last_reason = r.reason; return false; }
    if (!r.usable()) { last_reason = r.reason + " (lambda1(0) = " + num(x) + ")"; return false; }
    if (r.end == RunEnd::kMvc && (std::isnan(mvc_x) || std::isnan(best_x) ||
                                  std::abs(x - best_x) < std::abs(mvc_x - best_x))) {
      mvc_x = x;
      mvc_s = r.s_end;
    }
    fx = r.miss + offset;
    if (r.end == RunEnd::kStopped && std::abs(r.miss) < std::abs(best_f)) { best_f = r.miss; best_x = x; best_run = r; }
    if (std::abs(r.miss) < std::abs(any_f)) { any_f = r.miss; any_x = x; any_run = r; }
    if (r.end == RunEnd::kStopped && std::abs(r.miss) <= ftol) { solved_x = x; solved_run = r; }
    return true;
  };
  auto finish = [&](Status st, std::string msg) {
    out.status = st;
    out.message = std::move(msg);
    if (st == Status::kSolved) {
      out.lambda1 = solved_x; out.miss = solved_run.miss; out.run = solved_run;
    } else if (!std::isnan(best_x)) {
      out.lambda1 = best_x; out.miss = best_f; out.run = best_run;
    } else {
      out.lambda1 = any_x; out.miss = any_f; out.run = any_run;
    }
    return out;
  };
  auto acceptable = [&]() { return !std::isnan(best_x) && std::abs(best_f) <= opt.acceptable_miss_tol * sf; };
  // The search ended with the best stopped run short of s_f and a run that touches the MVC next
  // to it (within kMvcContactRel of lambda1(0)): the miss jumps from "stops short" to "touches
  // the curve", so the optimum rides the curve, a state-constrained arc the shooting does not
  // integrate. Not a numerical failure: the method does not apply to this eps2.
  auto mvcContact = [&]() {
    return !std::isnan(mvc_x) && !std::isnan(best_x) && best_f < 0.0 &&
           std::abs(mvc_x - best_x) <= kMvcContactRel * std::max(std::abs(best_x), 1e-300);
  };
  auto mvcMessage = [&]() {
    return "at eps2 = " + num(eps2) + " the optimum touches the maximum-velocity curve at s = " + num(mvc_s) +
           " (lambda1(0) = " + num(mvc_x) + " reaches it, " + num(best_x) + " stops " + num(-best_f) +
           " m short of s_f): a state-constrained arc, which the shooting does not treat; use ipopt";
  };
  auto failure = [&](const std::string& what) {
    if (sh.pastDeadline())
      return finish(Status::kTimeLimit, "time limit of " + num(opt.time_limit_s) + " s reached at eps2 = " +
                                            num(eps2) + " after " + std::to_string(out.evals) +
                                            " integrations (best miss " + num(any_f) + " m)");
    return finish(Status::kNumericalFailure, "at eps2 = " + num(eps2) + ": " + what);
  };

  if (!(step > 0.0) || !std::isfinite(step)) step = kColdStepRel * std::abs(sh.coldGuess());
  double a = guess, fa = 0.0;
  if (!f(a, fa)) return failure("shooting failed at the starting guess: " + last_reason);
  if (!std::isnan(solved_x)) return finish(Status::kSolved, "");
  // Bracket.
  double b = a, fb = fa;
  double dir = fa > 0.0 ? -1.0 : 1.0;
  int tries = 0;
  while (sameSign(fa, fb)) {
    if (++tries > kMaxBracketSteps || out.evals >= opt.max_iter)
      return finish(out.evals >= opt.max_iter ? Status::kIterationLimit : Status::kNumericalFailure,
                    "no bracket for lambda1(0) at eps2 = " + num(eps2) + ": the miss keeps the sign of " +
                        num(fa) + " m from " + num(guess) + " to " + num(b));
    a = b; fa = fb;
    b = a + dir * step;
    if (!f(b, fb)) {
      if (sh.pastDeadline()) return failure("");
      // An unusable trajectory (integration failure): retreat and approach with smaller steps.
      b = a; fb = fa;
      step *= 0.25;
      continue;
    }
    if (!std::isnan(solved_x)) return finish(Status::kSolved, "");
    step *= kBracketGrowth;
  }
  // Brent (zbrent).
  double c = b, fc = fb, d = b - a, e = d;
  while (true) {
    if (sameSign(fb, fc)) { c = a; fc = fa; e = d = b - a; }
    if (std::abs(fc) < std::abs(fb)) { a = b; b = c; c = a; fa = fb; fb = fc; fc = fa; }
    const double tol1 = 2.0 * kMachEps * std::abs(b);
    const double xm = 0.5 * (c - b);
    if (!std::isnan(solved_x)) return finish(Status::kSolved, "");
    if (std::abs(xm) <= tol1) {
      std::string msg = "lambda1(0) resolved to machine precision (" + num(b) + ") at eps2 = " + num(eps2) +
                        " but the best miss is " + num(std::isnan(best_x) ? any_f : best_f) + " m > " + num(ftol) +
                        " m: the shooting is too sensitive (the miss jumps between neighbouring doubles)";
      if (!acceptable() && mvcContact()) return finish(Status::kNotApplicable, mvcMessage());
      return finish(acceptable() ? Status::kAcceptable : Status::kNumericalFailure, msg);
    }
    if (out.evals >= opt.max_iter) {
      const std::string msg = "max_iter = " + std::to_string(opt.max_iter) + " integrations at eps2 = " +
                              num(eps2) + ", best miss " + num(any_f) + " m";
      if (!acceptable() && mvcContact()) return finish(Status::kNotApplicable, mvcMessage());
      return finish(acceptable() ? Status::kAcceptable : Status::kIterationLimit, msg);
    }
    if (std::abs(e) >= tol1 && std::abs(fa) > std::abs(fb)) {
      const double s = fb / fa;
      double p, q;
      if (a == c) {
        p = 2.0 * xm * s;
        q = 1.0 - s;
      } else {
        const double qq = fa / fc, r = fb / fc;
        p = s * (2.0 * xm * qq * (qq - r) - (b - a) * (r - 1.0));
        q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
      }
      if (p > 0.0) q = -q; else p = -p;
      if (2.0 * p < std::min(3.0 * xm * q - std::abs(tol1 * q), std::abs(e * q))) {
        e = d;
        d = p / q;
      } else {
        d = xm;
        e = d;
      }
    } else {
      d = xm;
      e = d;
    }
    a = b;
    fa = fb;
    b += std::abs(d) > tol1 ? d : std::copysign(tol1, xm);
    if (!f(b, fb)) return failure("shooting failed inside the bracket: " + last_reason);
  }
}

struct History {
  std::vector<std::pair<double, double>> solved;  // (eps2, lambda1(0)), eps2 decreasing
  // Guess and first bracketing step at eps2 (log-linear extrapolation from the last two).
  void guess(double eps2, double& g, double& step) const {
    const auto& [e1, l1] = solved.back();
    bool extrapolated = false;
    if (solved.size() >= 2 && solved[solved.size() - 2].first > e1 * (1.0 + kSameEps2Rel)) {
      const auto& [e0, l0] = solved[solved.size() - 2];
      const double w = (std::log(eps2) - std::log(e1)) / (std::log(e1) - std::log(e0));
      g = l1 + w * (l1 - l0);
      step = std::max(0.1 * std::abs(g - l1), kMinStepRel * std::abs(g));
      extrapolated = std::isfinite(g) && std::isfinite(step) && step > 0.0;
    }
    if (!extrapolated) {
      g = l1;
      step = std::max(kWarmStepRel * std::abs(g), kMinStepRel * std::abs(g));
    }
  }
};

// Builds the common Solution from the converged run (recorded again with samples).
Solution buildSolution(const PathProblem& pb, Shooter& sh, double eps2, const Shot& shot) {
  Solution sol;
  std::vector<Sample> rec;
  std::vector<double> switches;
  std::vector<int> switch_arcs;
  rec.reserve(static_cast<size_t>(2 * pb.dof() + 4 * std::max(sh.optSamples(), 16)));
  const Run r = sh.run(shot.lambda1, &rec, shot.run.t_end, &switches, &switch_arcs, shot.run.end_arc == 0);
  if (r.end == RunEnd::kTimeLimit)
    return failedSolution(Status::kTimeLimit, "at eps2 = " + num(eps2) + ", recording the converged run: " + r.reason);
  if (r.end != RunEnd::kStopped)
    return failedSolution(Status::kNumericalFailure, "at eps2 = " + num(eps2) +
                                                         ": the recording integration did not reproduce the "
                                                         "converged run: " + r.reason);
  const int n = pb.dof();
  const double sf = pb.length();
  std::vector<double> t, lam1, lam2, mu, u, H, arc, s_t, sdot_t;
  std::vector<std::vector<double>> tau(n);
  VectorXd tv(n);
  double h_drift = 0.0, mu_min = kInf;
  for (const Sample& smp : rec) {
    const auto d = sh.derived(smp, tv);
    t.push_back(smp.t);
    s_t.push_back(smp.y[kS]);
    sdot_t.push_back(smp.y[kV]);
    lam1.push_back(smp.y[kL1]);
    lam2.push_back(smp.y[kL2]);
    const double m = smp.mode.arc > 0 ? d.nu : (smp.mode.arc < 0 ? -d.nu : 0.0);
    mu.push_back(m);
    if (smp.mode.arc != 0) mu_min = std::min(mu_min, m);
    u.push_back(d.u);
    H.push_back(d.H);
    arc.push_back(smp.mode.arc);
    for (int i = 0; i < n; ++i) tau[i].push_back(tv[i]);
    h_drift = std::max(h_drift, std::abs(d.H));
  }
  // Safety net: every sample's torque within the limits (exact on bound arcs, inside on interior
  // arcs). A violation means an arc switch was stepped over.
  double worst = 0.0;
  size_t worst_k = 0;
  for (size_t k = 0; k < rec.size(); ++k) {
    // At a located switch the interior control is off its bound by (slope of u_int) x (root
    // location error): harmless for arcs of any duration but large for the ~1e-16 s interior arcs
    // of eps2 < 1e-15, which last no time. Those samples are left out.
    if (rec[k].at_root) continue;
    for (int i = 0; i < n; ++i) {
      const double v = pb.torqueViolation(i, tau[i][k]);
      if (v > worst) { worst = v; worst_k = k; }
    }
  }
  if (worst > kSampleTorqueTol)
    return failedSolution(Status::kNumericalFailure,
                          "the shooting trajectory at eps2 = " + num(eps2) + " exceeds a torque limit by " +
                              num(worst) + " of the limit at t = " + num(rec[worst_k].t) +
                              " (an arc switch was not resolved)");
  // Profile: smooth arcs with s'' = u at every sample; at an arc switch (two samples at one time,
  // the old arc's and the new arc's) u may jump, which is a break. The recorded run comes to rest
  // at s_end = s_f + miss; scaled by s_f / s_end (s, s' and s'' alike, so the time is unchanged)
  // it comes to rest exactly at (s_f, 0). Clamping the last sample to (s_f, 0) instead would read
  // the final approach 2 miss / s' too fast, ~1e-6 of the motion time at miss = 1e-9 s_f.
  sol.profile_kind = Solution::ProfileKind::kSmoothArcs;
  const double scale = sf / r.s_end;
  // The gaps at bound-arc rest ends stay within the first and the last arc (and path segment):
  // at most half way to the nearest located root (arc switch, path breakpoint).
  double first_root = sf, last_root = 0.0;
  for (size_t k = 1; k + 1 < rec.size(); ++k)
    if (rec[k].at_root) {
      first_root = std::min(first_root, rec[k].y[kS] * scale);
      last_root = std::max(last_root, rec[k].y[kS] * scale);
    }
  const double bound_gap = sh.optSamples() > 0 ? kBoundRestGap * sf / sh.optSamples() : 0.0;
  const double start_gap =
      std::max(sf * kStartSampleRel, rec.front().mode.arc != 0 ? std::min(bound_gap, 0.5 * first_root) : 0.0);
  const double end_gap =
      std::max(sf * kEndSampleRel, r.end_arc != 0 ? std::min(bound_gap, 0.5 * (sf - last_root)) : 0.0);
  for (size_t k = 0; k + 1 < rec.size(); ++k) {
    const double s = rec[k].y[kS] * scale;
    // The run stops at s_f (the last sample, added below); a sample within rounding of it, or one
    // at rest before it (s' interpolated to <= 0 just before the stop root), would read as the
    // profile stopping inside the path.
    if (s >= sf - end_gap) break;
    if (k > 0 && !(rec[k].y[kV] > 0.0)) continue;
    // Likewise a sample within rounding of the start: b there is of the order of the rounding
    // of s'^2, and its reading could dip below zero.
    if (k > 0 && s <= start_gap) continue;
    if (!sol.s.empty() && !(s > sol.s.back())) {
      if (s == sol.s.back() && sol.s.size() > 1 && u[k] * scale != sol.sddot.back()) {
        if (sol.sddot_breaks.empty() || sol.sddot_breaks.back().index != sol.s.size() - 1)
          sol.sddot_breaks.push_back({sol.s.size() - 1, sol.sddot.back()});
        sol.sddot.back() = u[k] * scale;
      }
      continue;
    }
    sol.s.push_back(s);
    sol.sdot.push_back(std::max(rec[k].y[kV], 0.0) * scale);
    sol.sddot.push_back(u[k] * scale);
  }
  sol.s.push_back(sf);
  sol.sdot.push_back(0.0);
  sol.sddot.push_back(u.back() * scale);

  sol.status = shot.status;
  sol.message = shot.message;
  sol.motion_time = r.t_end;
  sol.cost = r.cost;
  sol.iterations = shot.evals;
  Details& D = sol.details;
  D.numbers["lambda1_0"] = shot.lambda1;
  D.numbers["lambda2_0"] = rec.front().y[kL2];
  D.numbers["u_0"] = u.front();
  D.numbers["miss"] = r.miss;
  D.numbers["terminal_sdot"] = r.sdot_end;
  D.numbers["H_drift"] = h_drift;
  D.numbers["mu_min"] = std::isfinite(mu_min) ? mu_min : 0.0;
  D.numbers["arc_switches"] = static_cast<double>(switches.size());
  D.numbers["recording_calls"] = static_cast<double>(sh.recordingCalls());
  D.numbers["replayed_calls"] = static_cast<double>(sh.replayedCalls());
  D.numbers["eps2"] = eps2;
  std::string seq = arcName(rec.front().mode.arc);
  for (int a : switch_arcs) seq += std::string(" ") + arcName(a);
  D.text["arc_sequence"] = seq;
  D.text["end_event"] = r.end == RunEnd::kStopped ? "s' = 0" : "s = s_f";
  for (size_t k = 0; k < switches.size() && k < switch_arcs.size(); ++k)  // kind: the arc it enters
    D.switches.push_back({std::nan(""), std::nan(""), switches[k], arcName(switch_arcs[k])});
  D.multipliers.push_back({"mu", -1, MultiplierSeries::Side::kBoth, MultiplierSeries::Axis::kTime, t, std::move(mu)});
  D.series["t"] = std::move(t);
  D.series["s_t"] = std::move(s_t);
  D.series["sdot_t"] = std::move(sdot_t);
  D.series["lambda1"] = std::move(lam1);
  D.series["lambda2"] = std::move(lam2);
  D.series["u"] = std::move(u);
  D.series["H"] = std::move(H);
  D.series["arc"] = std::move(arc);
  for (int i = 0; i < n; ++i) D.series["tau_" + std::to_string(i)] = std::move(tau[i]);
  return sol;
}

// eps2 > 0 only (at eps2 = 0 the Hamiltonian is linear in u: bang-bang, singular); torque limits
// only (a velocity limit is a state constraint). Zero-inertia points are handled where the
// optimum passes them below the maximum-velocity curve (there joint i only makes the s'' bounds
// one-sided, PathProblem::jointAccelBounds); an optimum that would touch the curve is answered
// at run time with not_applicable naming the s of the contact (shoot()).
Capabilities pmpCapabilities() {
  Capabilities c;
  c.eps2_zero = false;
  c.velocity_limits = false;
  c.zero_inertia_points = true;
  c.time_limit_option = "time_limit_s";
  return c;
}

// The attributes explainNotApplicable needs for pmp's capabilities. pmp declines only eps2 = 0
// and velocity limits, neither of which needs attributesOf()'s scan of the dynamics along the path
// (2000 evaluations: as long as a warm solve of two-link-line, 1/6 of one on the PUMA 560); a
// capability set that declines more gets the full scan.
ProblemAttributes pmpAttributes(const PathProblem& pb) {
  const Capabilities c = pmpCapabilities();
  if (!(c.eps2_positive && c.max_dof == 0 && c.zero_inertia_points && c.gravity && c.velocity_products &&
        c.varying_inertia && c.asymmetric_limits))
    return attributesOf(pb);
  ProblemAttributes a;
  a.problem = pb.name();
  a.dof = pb.dof();
  a.velocity_limits = pb.limits().velocity_max.size() != 0;
  return a;
}

}  // namespace

std::string PmpOptions::validate() const {
  auto bad = [](const std::string& what, double v) { return what + " = " + num(v); };
  if (!(rtol > 0.0 && rtol < 1.0)) return bad("rtol must lie in (0, 1): rtol", rtol);
  if (!(atol > 0.0)) return bad("atol must be positive: atol", atol);
  if (integrator != "adams" && integrator != "bdf") return "integrator must be adams or bdf: " + integrator;
  if (!(miss_tol > 0.0)) return bad("miss_tol must be positive: miss_tol", miss_tol);
  if (!(acceptable_miss_tol >= miss_tol)) return bad("acceptable_miss_tol must be >= miss_tol", acceptable_miss_tol);
  if (max_iter < 1) return bad("max_iter must be >= 1: max_iter", max_iter);
  if (max_steps < 10) return bad("max_steps must be >= 10: max_steps", static_cast<double>(max_steps));
  if (!(time_limit_s > 0.0)) return bad("time_limit_s must be positive: time_limit_s", time_limit_s);
  if (!std::isnan(continuation_start_eps2) && !(continuation_start_eps2 > 0.0 && std::isfinite(continuation_start_eps2)))
    return bad("continuation_start_eps2 must be positive (or unset: automatic)", continuation_start_eps2);
  if (!(continuation_factor > 1.0)) return bad("continuation_factor must be > 1", continuation_factor);
  if (samples < 0) return bad("samples must be >= 0", samples);
  if (!std::isnan(lambda1_guess) && !std::isfinite(lambda1_guess)) return bad("lambda1_guess must be finite", lambda1_guess);
  return "";
}

std::vector<Solution> solvePmpSweep(const PathProblem& pb, const std::vector<double>& eps2,
                                    const PmpOptions& opt, const SolutionObserver& done) {
  const std::string why = opt.validate();
  if (!why.empty()) throw InputError("method 'pmp': " + why);
  for (double e : eps2)
    if (!std::isfinite(e) || e < 0.0) throw InputError("method 'pmp': eps2 = " + num(e) + " must be finite and >= 0");

  std::vector<Solution> out(eps2.size());
  std::vector<size_t> order(eps2.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t i, size_t j) { return eps2[i] > eps2[j]; });

  const ProblemAttributes attributes = pmpAttributes(pb);
  Shooter sh(pb, opt);
  const double sf = pb.length();
  History hist;  // the solved chain so far (eps2 decreasing), warm start of the next value
  auto isOk = [](Status s) { return s == Status::kSolved || s == Status::kAcceptable; };

  for (size_t idx : order) {
    const double target = eps2[idx];
    Stopwatch clock;
    Solution& sol = out[idx];
    // Tells `done` at the end of this iteration, whichever way it ends (not while unwinding).
    struct Notify {
      const SolutionObserver& f;
      size_t k;
      const Solution& s;
      ~Notify() {
        if (f && std::uncaught_exceptions() == 0) f(k, s);
      }
    } notify_done{done, idx, sol};
    const std::string na = explainNotApplicable("pmp", pmpCapabilities(), attributes, target);
    if (!na.empty()) {
      sol = failedSolution(Status::kNotApplicable, na);
      sol.solve_time_s = clock.seconds();
      continue;
    }
    if (!sh.ready()) {
      sol = failedSolution(Status::kError, "could not set up CVODE: " + sh.setupMessage());
      sol.solve_time_s = clock.seconds();
      continue;
    }
    sh.setDeadline(&clock, opt.time_limit_s);
    const int integrations0 = sh.integrations();
    // One attempt: solve at `first` (warm from `h` when it has values, else from lambda1_guess
    // or the cold guess), then continue down to the target, halving the log-step on failure.
    // Returns the last shot; on success h ends with the target.
    std::vector<double> chain;
    auto attempt = [&](double first, History& h, std::string& where) {
      Shot shot;
      chain.clear();
      double next = first;
      int refinements = 0;
      while (true) {
        const Start& st = sh.setEps2(next);
        if (!st.feasible) {
          shot.status = Status::kInfeasible;
          shot.message = "pmp on " + pb.name() + ": " + st.reason;
          break;
        }
        double g, step;
        if (!h.solved.empty()) {
          h.guess(next, g, step);
        } else if (!std::isnan(opt.lambda1_guess)) {
          g = opt.lambda1_guess;
          step = std::max(kWarmStepRel * 1e-3 * std::abs(g), kMinStepRel * std::abs(g));
        } else {
          g = sh.coldGuess();
          step = kColdStepRel * std::abs(g);
        }
        shot = shoot(sh, next, g, step, opt, sf);
        if (isOk(shot.status)) {
          chain.push_back(next);
          h.solved.emplace_back(next, shot.lambda1);
          if (next == target) break;
          refinements = 0;
          next = nextStep(next, target, opt.continuation_factor);
          continue;
        }
        if (shot.status == Status::kTimeLimit || shot.status == Status::kNotApplicable || h.solved.empty() ||
            ++refinements > kMaxContinuationRefinements)
          break;
        next = std::sqrt(next * h.solved.back().first);  // halve the step in log eps2
      }
      where = next == target ? "" : " at the continuation step eps2 = " + num(next);
      return shot;
    };
    // The attempts, in order: continue from the last solved value; then cold starts at the
    // target and at larger eps2 (continuing down), where the shooting may bracket more easily.
    // continuation_start_eps2, when set, is the one cold start above the target.
    std::vector<double> cold_starts = {target};
    if (!std::isnan(opt.lambda1_guess)) {
      // The guess belongs to the target (the benchmark's warm solve): no other start uses it.
    } else if (!std::isnan(opt.continuation_start_eps2)) {
      if (target < opt.continuation_start_eps2)
        cold_starts = {opt.continuation_start_eps2};
    } else {
      for (int k = 1; k <= kColdStartDecades; ++k) cold_starts.push_back(target * std::pow(10.0, k));
    }
    Shot shot;
    std::string tried;  // each failed attempt, for the message
    bool solved = false;
    auto note = [&](const std::string& what, const std::string& where, const Shot& s) {
      tried += (tried.empty() ? "" : "; ") + what + where + " (" + toString(s.status) + "): " + s.message;
    };
    if (!hist.solved.empty()) {
      History h = hist;
      std::string where;
      shot = attempt(nextStep(h.solved.back().first, target, opt.continuation_factor), h, where);
      solved = isOk(shot.status) && h.solved.back().first == target;
      if (solved) hist = h;
      else note("continuing from the solved eps2 = " + num(hist.solved.back().first), where, shot);
    }
    for (size_t k = 0; !solved && k < cold_starts.size(); ++k) {
      if (shot.status == Status::kTimeLimit || shot.status == Status::kInfeasible ||
          shot.status == Status::kNotApplicable)
        break;  // out of time, or an answer that no other start changes
      History h;
      std::string where;
      const double first = cold_starts[k];
      shot = attempt(first, h, where);
      solved = isOk(shot.status) && !h.solved.empty() && h.solved.back().first == target;
      if (solved) hist = h;
      else note(first == target ? "cold start" : "cold start at eps2 = " + num(first), where, shot);
    }
    if (solved) {
      sol = buildSolution(pb, sh, target, shot);
    } else {
      const Status st = sh.pastDeadline() ? Status::kTimeLimit : shot.status;
      sol = failedSolution(st, "eps2 = " + num(target) + " not solved: " + tried);
      sol.details.numbers["lambda1_0_best"] = shot.lambda1;
      sol.details.numbers["miss_best"] = shot.miss;
    }
    sol.details.numbers["integrations"] = sh.integrations() - integrations0;
    sol.details.numbers["continuation_steps"] = std::max(0, static_cast<int>(chain.size()) - 1);
    sol.details.series["continuation_eps2"] = solved ? chain : std::vector<double>{};
    if (!hist.solved.empty()) sol.details.numbers["smallest_eps2_reached"] = hist.solved.back().first;
    if (sol.iterations < 0) sol.iterations = shot.evals;
    // The final check: the sampled arcs as the evaluator reads them (methods/common/limit_check.h).
    if (opt.final_check) {
      // An excess is reported as `acceptable` with the profile kept: it is the sampled output's
      // reading between samples (measured up to ~1e-5 on the catalogue problems), not the optimum's.
      finalCheck("pmp", pb, sol, "", CheckDensity{}, true);
    } else {
      reportExcess(pb, sol);
    }
    sol.solve_time_s = clock.seconds();
  }
  return out;
}

Solution solvePmp(const PathProblem& problem, double eps2, const PmpOptions& options) {
  return solvePmpSweep(problem, {eps2}, options).front();
}

namespace {

class PmpMethod final : public Method {
 public:
  explicit PmpMethod(PmpOptions o) : opt_(std::move(o)) {}
  std::string name() const override { return "pmp"; }
  Solution solve(const PathProblem& problem, double eps2) override { return solvePmp(problem, eps2, opt_); }
  std::vector<Solution> solveSweep(const PathProblem& problem, const std::vector<double>& eps2) override {
    return solvePmpSweep(problem, eps2, opt_, observer());
  }

 private:
  PmpOptions opt_;
};

}  // namespace

MethodInfo pmpMethodInfo() {
  const PmpOptions d;
  MethodInfo info;
  info.name = "pmp";
  info.kind = MethodKind::kIndirectShooting;
  info.capabilities = pmpCapabilities();
  info.summary = "Pontryagin indirect shooting on lambda1(0) (Shiller 1996): CVODE forward integration of "
                 "(s, s', lambda1, lambda2) with arc-switch roots, bracketed Brent search, continuation in eps2; "
                 "zero-inertia points while the optimum stays below the MVC (touching it: not_applicable, naming s)";
  info.options = {
      {"rtol", num(d.rtol), "CVODE relative tolerance"},
      {"atol", num(d.atol), "CVODE absolute tolerance"},
      {"integrator", d.integrator, "adams (non-stiff, fixed point) or bdf (Newton, dense)"},
      {"miss_tol", num(d.miss_tol), "converged when |s(t*) - s_f| <= miss_tol * s_f"},
      {"acceptable_miss_tol", num(d.acceptable_miss_tol),
       "miss accepted (status acceptable) when lambda1(0) cannot be resolved further"},
      {"max_iter", std::to_string(d.max_iter), "shooting integrations per eps2"},
      {"max_steps", std::to_string(d.max_steps), "CVODE steps per integration"},
      {"time_limit_s", num(d.time_limit_s), "wall-clock limit per requested eps2 (continuation included)"},
      {"continuation_start_eps2", "auto",
       "cold solves below this start here; auto: at the target, then 10, 100, 1000 times it"},
      {"continuation_factor", num(d.continuation_factor), "eps2 ratio between continuation steps"},
      {"samples", std::to_string(d.samples), "uniform time samples of the output (plus CVODE steps)"},
      {"lambda1_guess", "none", "warm start for lambda1(0) at the largest eps2"},
      {"final_check", "true",
       "flag (numerical_failure) a profile that exceeds a limit by more than 1e-6 as the evaluator reads it; "
       "false: report the excess with status acceptable"},
  };
  info.make = [](const OptionMap& m) -> std::unique_ptr<Method> {
    OptionReader r(m, "pmp");
    PmpOptions o;
    o.rtol = r.getDouble("rtol", o.rtol, 1e-14, 1e-2);
    o.atol = r.getDouble("atol", o.atol, 1e-300, 1.0);
    o.integrator = r.getString("integrator", o.integrator, {"adams", "bdf"});
    o.miss_tol = r.getDouble("miss_tol", o.miss_tol, 1e-16, 1.0);
    o.acceptable_miss_tol = r.getDouble("acceptable_miss_tol", o.acceptable_miss_tol, 1e-16, 1.0);
    o.max_iter = r.getInt("max_iter", o.max_iter, 1, 1000000);
    o.max_steps = r.getInt("max_steps", static_cast<int>(o.max_steps), 10, 1000000000);
    o.time_limit_s = r.getDouble("time_limit_s", o.time_limit_s, 1e-9, 1e9);
    o.continuation_start_eps2 = r.getDouble("continuation_start_eps2", o.continuation_start_eps2, 1e-300, 1e300);
    o.continuation_factor = r.getDouble("continuation_factor", o.continuation_factor, 1.0 + 1e-9, 1e300);
    o.samples = r.getInt("samples", o.samples, 0, 100000000);
    o.lambda1_guess = r.getDouble("lambda1_guess", o.lambda1_guess, -1e300, 1e300);
    o.final_check = r.getBool("final_check", o.final_check);
    r.finish();
    const std::string why = o.validate();
    if (!why.empty()) throw InputError("method 'pmp': " + why);
    return std::make_unique<PmpMethod>(o);
  };
  return info;
}

}  // namespace tebench
