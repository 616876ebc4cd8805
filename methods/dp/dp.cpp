#include "methods/dp/dp.h"

#include "methods/common/limit_check.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <new>
#include <sstream>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

#include "methods/dp/dp_profile.h"

namespace tebench {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void cpuPause() {
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
  __builtin_ia32_pause();
#endif
}

// A waiting thread of a Team spins this long (pausing) before it sleeps: the gaps between the
// parallel phases of a solve (the envelope LP, the extraction) are shorter, and waking a sleeping
// thread takes tens of microseconds.
constexpr double kIdleSpinSeconds = 1e-4;

// Spins until ready() (checking the clock every 256 pauses), then sleeps on `word` until it is no
// longer `seen` and ready().
template <class Ready>
void waitFor(const std::atomic<unsigned>& word, Ready ready) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point t0 = Clock::now();
  for (int spin = 1; !ready(); ++spin) {
    cpuPause();
    if (spin % 256 != 0) continue;
    if (std::chrono::duration<double>(Clock::now() - t0).count() < kIdleSpinSeconds) continue;
    for (unsigned v = word.load(std::memory_order_acquire); !ready(); v = word.load(std::memory_order_acquire))
      word.wait(v, std::memory_order_acquire);
    return;
  }
}

// The threads of one solve, started once and used by every parallel phase (path evaluations, the
// recursion's passes, the final check), instead of starting and joining threads per phase.
class Team {
 public:
  // The caller and up to threads - 1 helpers (fewer when the system cannot start more).
  explicit Team(int threads) {
    helpers_.reserve(static_cast<size_t>(std::max(threads - 1, 0)));
    for (int t = 1; t < threads; ++t) {
      try {
        helpers_.emplace_back([this, t] { loop(t); });
      } catch (const std::system_error&) {
        break;  // run with the threads that could be started
      }
    }
  }
  ~Team() {
    quit_.store(true, std::memory_order_relaxed);
    generation_.fetch_add(1, std::memory_order_release);
    generation_.notify_all();
    for (auto& h : helpers_) h.join();
  }
  Team(const Team&) = delete;
  Team& operator=(const Team&) = delete;
  int size() const { return static_cast<int>(helpers_.size()) + 1; }
  // Each worker's measured time per unit of modelled work in the recursion (kernel ticks per
  // examined transition plus kRowWork per row; 0: not measured yet), kept between solves: the
  // layout gives the workers shares of a stage in inverse proportion (the calling thread's core
  // computed the same rows 2-9 % slower than the helper's on the development machine).
  std::vector<double>& rates() { return rates_; }
  // Runs f(0) on the caller and f(t), 0 < t < T, on helper t if it gets to it before f(0) is
  // done: a helper that the OS has not scheduled by then is not waited for, so f must get its work
  // done with any subset of f(1..T-1) taking part (a shared counter of chunks, or stealing). f(t)
  // for t beyond the helpers does not run. f handles its exceptions.
  void run(int T, const std::function<void(int)>& f) {
    job_ = &f;
    job_threads_ = T;
    DP_PROF(run_wall_ = prof::wallNow(); for (int u = 1; u < T && u < 4; ++u) ++prof::all().t[u].runs;)
    open_.store(true);
    generation_.fetch_add(1, std::memory_order_release);
    generation_.notify_all();
    f(0);
    // A helper enters (inside_ + 1) and then looks whether the job is still open; the caller
    // closes it and then waits for those inside (sequentially consistent: one of them sees the
    // other's write).
    open_.store(false);
    waitFor(inside_, [&] { return inside_.load() == 0; });
  }

 private:
  void loop(int t) {
    for (unsigned seen = 0;;) {
      waitFor(generation_, [&] { return generation_.load(std::memory_order_acquire) != seen; });
      seen = generation_.load(std::memory_order_acquire);
      if (quit_.load(std::memory_order_relaxed)) return;
      inside_.fetch_add(1);
      if (open_.load() && t < job_threads_) {
        DP_PROF(if (t < 4) {
          prof::all().t[t].start_delay += prof::wallNow() - run_wall_;
          ++prof::all().t[t].runs_joined;
        })
        (*job_)(t);
      }
      if (inside_.fetch_sub(1) == 1) inside_.notify_one();
    }
  }
  std::vector<std::thread> helpers_;
  std::vector<double> rates_;
  const std::function<void(int)>* job_ = nullptr;
  int job_threads_ = 0;
  DP_PROF(double run_wall_ = 0.0;)
  std::atomic<bool> quit_{false};
  alignas(64) std::atomic<unsigned> generation_{0};
  alignas(64) std::atomic<bool> open_{false};
  alignas(64) std::atomic<unsigned> inside_{0};
};

// Idle teams kept between solves, at most kIdleTeams: a solve takes one of its size (or starts one)
// and gives it back, so that consecutive solves do not start and join threads. Several solves at
// once (from several threads of the caller) each take their own.
constexpr size_t kIdleTeams = 4;
class TeamPool {
 public:
  std::unique_ptr<Team> take(int threads) {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      for (size_t i = 0; i < idle_.size(); ++i)
        if (idle_[i].first == threads) {
          std::unique_ptr<Team> team = std::move(idle_[i].second);
          idle_.erase(idle_.begin() + static_cast<std::ptrdiff_t>(i));
          return team;
        }
    }
    return std::make_unique<Team>(threads);
  }
  void give(int threads, std::unique_ptr<Team> team) {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (idle_.size() < kIdleTeams) idle_.emplace_back(threads, std::move(team));
    // otherwise the team is joined here
  }

 private:
  std::mutex mutex_;
  std::vector<std::pair<int, std::unique_ptr<Team>>> idle_;  // (threads asked for, team)
};

TeamPool& teamPool() {
  static TeamPool pool;
  return pool;
}

// A team of `threads` from the pool for one solve, given back at the end of the scope.
class TeamLease {
 public:
  explicit TeamLease(int threads) : threads_(threads), team_(teamPool().take(threads)) {}
  ~TeamLease() { teamPool().give(threads_, std::move(team_)); }
  TeamLease(const TeamLease&) = delete;
  TeamLease& operator=(const TeamLease&) = delete;
  Team& team() { return *team_; }

 private:
  int threads_;
  std::unique_ptr<Team> team_;
};

// Admissibility slack on every torque limit, as a torque violation (PathProblem::torqueViolation,
// relative to the limit's scale). Transitions exactly on a bound (the bang arcs along the grid
// top, which the envelope pass puts there by construction) must not be lost to rounding. 2e-9 is
// far above the ~1e-15 relative rounding of the band computation and far below any accuracy the
// grid can deliver; it is also the largest torque violation the method allows at the stages (see
// docs/method-dp.md). (For symmetric limits it is the 1e-9 of the range used before.)
constexpr double kTorqueSlack = 2e-9;
// Relative tolerance with which a vertex of the envelope LP must satisfy the other constraints:
// rounding of a 2x2 solve, well under kTorqueSlack so that the grid top lies inside the band.
constexpr double kVertexTolerance = 1e-12;
// Two constraint lines of the envelope LP with |det| below this (relative) count as parallel.
constexpr double kParallelTolerance = 1e-14;
// Stand-in for an unbounded maximum-velocity curve (a point mass without velocity limits) in the
// envelope LP. An envelope that reaches it means that the limits do not bound s'.
constexpr double kHugeB = 1e30;
// Largest grid accepted (nodes N_s * N_v): the policy takes 4 bytes a node, 1.6 GB here.
constexpr long long kMaxGridNodes = 400'000'000;
// Second pass: the grid top is capped at kCapMargin times the peak b of the first pass's profile.
// The first pass's error in b is a few per cent (docs/method-dp.md), so a margin of 2 keeps the
// optimum well inside; the pass runs only when the cap is below kCapMinGain times the highest
// grid top (otherwise the spacing would hardly change), and a profile reaching kCapTouch times
// the cap is reported as touching it.
constexpr double kCapMargin = 2.0;
constexpr double kCapMinGain = 0.8;
constexpr double kCapTouch = 0.98;
// Path evaluations (m, c, g at a point) handed to a thread at a time when the grid is built, and
// intervals of the profile at least per part of the final check.
constexpr int kMinTasksPerThread = 64;
// The final check's parts per thread at most (taken from a counter: a thread that is descheduled
// holds up only its part).
constexpr int kCheckPartsPerThread = 4;
// With several workers, each one's range of a stage is cut into three blocks, the unit of
// dependency tracking and of stealing: an edge block at each end that borders another worker's
// range, of a quarter of the range but at least kMinBlock rows (empty at the ends of the stage),
// and the interior between them (one worker: one block
// a stage).
constexpr int kMinBlock = 32;
constexpr int kEdgeFraction = 4;
// The layout (how a stage's rows are split between the workers) models a row's work as kRowWork
// plus its band width (the per-row part of the kernel, in units of examined transitions), sampled
// at kLayoutSamples rows per worker (with 4, the linear model between the samples gave worker 0
// 2.5 % more transitions than worker 1 on two-link-line at 400 x 400 and 1000 x 1000; with 16,
// 0.1-0.3 %, for the same time: the samples' bands are one vectorised call).
constexpr double kRowWork = 12.0;
constexpr int kLayoutSamples = 16;
// The workers' speeds (Team::rates) are measured on their own blocks of every kRateEvery-th stage
// (a sample longer than kRateMaxTicks was descheduled and is left out); a pass with at least
// kRateMinSamples per worker updates them (the mean of the old and the new), and a worker's share
// of a stage stays within kRateMaxSkew of the equal share.
constexpr int kRateEvery = 4;
constexpr double kRateMaxTicks = 1e6;
constexpr int kRateMinSamples = 16;
constexpr double kRateMaxSkew = 0.15;
// Rows of V in the ring: stage k may start while stage k + kRing - 1 is still being read.
constexpr int kRing = 8;
// With several workers the cuts between their ranges are multiples of kCutAlign rows, and the rows
// of V in the ring and of the policy start on a cache line (their strides are padded): two workers
// never write the same cache line of a stage (a line written by both would go back and forth
// between the cores at every stage). 16 int32 policy entries (and 2 lines of V) a line.
constexpr int kCutAlign = 16;
constexpr size_t kLine = 64;
// A worker looks at the others' progress (to adopt a lagging one's blocks) every kAdoptEvery
// stages: the progress line it reads is written by its owner at every stage.
constexpr int kAdoptEvery = 4;
// Stages of layout handed to a thread at a time when the layouts of a pass are computed.
constexpr int kLayoutChunk = 16;
// Fewer rows per stage than this per thread and the synchronisation between stages costs more
// than the split saves: the solve uses fewer threads (N_v = 2 runs on one).
constexpr int kMinRowsPerThread = 64;

// A thread waiting for a block spins this many times (a pause each, ~15 us in all, about a
// stage's work of a worker at N_v = 400) before it computes the block itself: its owner has
// probably been descheduled.
constexpr int kStealSpins = 500;
// A worker that starts a stage while another has finished fewer than that stage minus kAdoptLag
// (in stage ordinals) does the other's blocks of the stage too.
constexpr int kAdoptLag = 2;
// Tightening rounds of the final check at most (each one a full DP), and by how much more than the
// measured excess each round moves an interval's limits inward (as ipopt's and toppra's).
constexpr int kMaxTightenings = 2;
constexpr double kTightenFactor = 1.2;

struct HalfPlane {
  double ax, ay, r;  // ax x + ay y <= r
  double n1;         // |ax| + |ay|
};

// Maximises cx x + cy y over {ax x + ay y <= r for every half-plane} by enumerating the vertices
// (the polygon is bounded by box constraints). False when the polygon is empty.
bool lpMax(const std::vector<HalfPlane>& hp, double cx, double cy, double* bx, double* by) {
  bool found = false;
  double best = -kInf;
  // The sign of each normal's component across c (for c = (0, 1) or (1, 0), exactly what the test
  // below computes): a pair with equal strict signs fails that test for every det != 0, so it is
  // skipped before det is formed (the same vertices in the same order, fewer operations).
  constexpr size_t kSides = 64;
  signed char side[kSides] = {};
  const bool sided = hp.size() <= kSides;
  if (sided)
    for (size_t p = 0; p < hp.size(); ++p) {
      const double t = hp[p].ax * cy - hp[p].ay * cx;
      side[p] = static_cast<signed char>((t > 0.0) - (t < 0.0));
    }
  for (size_t p = 0; p < hp.size(); ++p) {
    for (size_t q = p + 1; q < hp.size(); ++q) {
      if (sided && side[p] * side[q] > 0) continue;
      const HalfPlane& u = hp[p];
      const HalfPlane& v = hp[q];
      const double det = u.ax * v.ay - u.ay * v.ax;
      const double scale = u.n1 * v.n1;
      if (!(std::abs(det) > kParallelTolerance * scale)) continue;
      // An optimal vertex has active constraints whose normals span c with non-negative weights
      // (c = l1 u + l2 v, l1, l2 >= 0; both signs are exact for c = (1, 0) or (0, 1)); the other
      // vertices cannot be the maximum of the polygon, so they are skipped before any division.
      if ((cx * v.ay - cy * v.ax) * det < 0.0 || (u.ax * cy - u.ay * cx) * det < 0.0) continue;
      const double x = (u.r * v.ay - u.ay * v.r) / det;
      const double y = (u.ax * v.r - u.r * v.ax) / det;
      if (!std::isfinite(x) || !std::isfinite(y)) continue;
      const double val = cx * x + cy * y;
      if (found && !(val > best)) continue;  // cannot win: skip the feasibility test
      bool ok = true;
      for (const HalfPlane& w : hp) {
        const double sc = std::abs(w.ax * x) + std::abs(w.ay * y) + std::abs(w.r);
        if (w.ax * x + w.ay * y - w.r > kVertexTolerance * sc) {
          ok = false;
          break;
        }
      }
      if (!ok) continue;
      found = true;
      best = val;
      *bx = x;
      *by = y;
    }
  }
  return found;
}

// Everything the recursion reads, computed once per solve.
struct Grid {
  int n = 0, Ns = 0, Nv = 0;
  double h = 0.0, inv2h = 0.0;
  std::vector<double> s;           // stage positions, Ns + 1
  std::vector<double> M, C, G;     // m, c, g at the stages, (Ns + 1) * n
  std::vector<double> A2;          // per interval k: m_{k+1} / (2h) + c_{k+1}, Ns * n
  // The torque at the middle of interval k, tau = AM y + (GM + BM x) (x, y: b at its ends; b is
  // linear, so b = (x + y)/2 there): AM = m/(2h) + c/2, BM = c/2 - m/(2h), GM = g, Ns * n.
  std::vector<double> AM, BM, GM;
  // Per stage: ||m a + c b + g||^2 = mm a^2 + 2 a (mc b + mg) + cc b^2 + 2 cg b + gg.
  std::vector<double> mm, mc, mg, cc, cg, gg;
  // Per interval k and joint l (k n + l): the torque limits widened by kTorqueSlack and moved
  // inward by the final check's tightening (Tightening), Ns * n.
  std::vector<double> lo, hi;
  std::vector<double> mvc;         // b_mvc at the stages (kHugeB when unbounded)
  std::vector<double> tau_min, tau_max;  // the torque limits (exact), n
  std::vector<double> fwd;         // the forward envelope (reachable from (0, 0)), Ns + 1
  std::vector<double> top, sqrt_top;  // grid top U_k and sqrt(U_k), Ns + 1
  std::vector<double> frac, sqrt_frac;  // i / (Nv - 1) and its root, Nv
  // The band of one row as straight lines in its b = x, per interval k (kBandSlots slots from
  // k kBandSlots): y >= lo_a + lo_b x and y <= hi_a + hi_b x for each of the nlines[k]
  // constraints (joint limits at both stages and the middle) whose torque depends on y; one whose
  // coefficient of y is exactly zero is a condition on x alone, lo <= xq + xp x <= hi for
  // nchecks[k] of them (otherwise the row has no successor).
  int slots = 0;
  std::vector<double> lo_a, lo_b, hi_a, hi_b;
  std::vector<double> xp, xq, xlo, xhi;
  std::vector<int> nlines, nchecks;
  size_t pstride = 0;  // of the policy's rows: N_v padded to a cache line
  int rows(int k) const { return top[k] > 0.0 ? Nv : 1; }
  double b(int k, int i) const { return top[k] * frac[i]; }
  double sdot(int k, int i) const { return sqrt_top[k] * sqrt_frac[i]; }
};

// The envelope LP's half-planes of interval k (the transition rule of the recursion with the exact
// limits) with x <= xcap and y <= ycap.
void envelopeConstraints(const Grid& g, int k, double xcap, double ycap, std::vector<HalfPlane>& hp) {
  auto push = [&](double ax, double ay, double r) { hp.push_back({ax, ay, r, std::abs(ax) + std::abs(ay)}); };
  hp.clear();
  const size_t un = static_cast<size_t>(g.n), o0 = static_cast<size_t>(k) * un, o1 = o0 + un;
  for (int l = 0; l < g.n; ++l) {
    // node k:   tau = m_k (y - x)/(2h) + c_k x + g_k
    const double ay0 = g.M[o0 + l] * g.inv2h, ax0 = g.C[o0 + l] - g.M[o0 + l] * g.inv2h;
    push(ax0, ay0, g.tau_max[l] - g.G[o0 + l]);
    push(-ax0, -ay0, g.G[o0 + l] - g.tau_min[l]);
    // node k+1: tau = (m_{k+1}/(2h) + c_{k+1}) y - m_{k+1} x/(2h) + g_{k+1}
    const double ay1 = g.A2[o0 + l], ax1 = -g.M[o1 + l] * g.inv2h;
    push(ax1, ay1, g.tau_max[l] - g.G[o1 + l]);
    push(-ax1, -ay1, g.G[o1 + l] - g.tau_min[l]);
    // the interval's middle: tau = BM x + AM y + GM
    push(g.BM[o0 + l], g.AM[o0 + l], g.tau_max[l] - g.GM[o0 + l]);
    push(-g.BM[o0 + l], -g.AM[o0 + l], g.GM[o0 + l] - g.tau_min[l]);
  }
  push(1.0, 0.0, xcap);
  push(-1.0, 0.0, 0.0);
  push(0.0, 1.0, ycap);
  push(0.0, -1.0, 0.0);
}

// The backward envelope at stage k (the grid top U_k and its root) from U_{k+1}: the largest b at
// s_k inside the forward envelope from which a transition reaches the states below U_{k+1}. False
// when there is none (no admissible path from s_k reaches the rest state at s_f).
bool backwardTop(Grid& g, int k, std::vector<HalfPlane>& hp) {
  envelopeConstraints(g, k, g.fwd[k], g.top[k + 1], hp);
  double x = 0.0, y = 0.0;
  if (!lpMax(hp, 1.0, 0.0, &x, &y)) return false;
  g.top[k] = std::clamp(x, 0.0, g.fwd[k]);
  g.sqrt_top[k] = std::sqrt(g.top[k]);
  return true;
}

std::string noPathMessage(const Grid& g, int k) {
  std::ostringstream os;
  os << "no admissible path from s = " << g.s[k] << " reaches the rest state at s_f (N_s = " << g.Ns << ")";
  return os.str();
}

// How far the final check moved each interval's torque limits inward (torque units, per interval
// k and joint l at k n + l; empty: not at all).
struct Tightening {
  std::vector<double> hi, lo;
  // Per stage: a cap on b = s'^2 below the maximum-velocity curve where a joint speed exceeded its
  // limit between the stages (empty: none).
  std::vector<double> b_cap;
};

// Fills the stage data; returns "" or why the problem cannot be gridded.
std::string buildGrid(const PathProblem& problem, const DpOptions& opt, const Tightening& tight, Team& team,
                      Grid& g) {
  const int n = problem.dof(), Ns = opt.stages, Nv = opt.velocity_points;
  const size_t un = static_cast<size_t>(n);
  DP_PROF(const double grid_cpu0 = prof::cpuNow();)
  g.n = n;
  g.Ns = Ns;
  g.Nv = Nv;
  g.pstride = (static_cast<size_t>(Nv) + kCutAlign - 1) / kCutAlign * kCutAlign;
  g.h = problem.length() / Ns;
  g.inv2h = 1.0 / (2.0 * g.h);
  const size_t nodes = static_cast<size_t>(Ns) + 1;
  g.s.resize(nodes);
  g.M.resize(nodes * un);
  g.C.resize(nodes * un);
  g.G.resize(nodes * un);
  g.A2.resize(static_cast<size_t>(Ns) * un);
  g.AM.resize(static_cast<size_t>(Ns) * un);
  g.BM.resize(static_cast<size_t>(Ns) * un);
  g.GM.resize(static_cast<size_t>(Ns) * un);
  for (auto* v : {&g.mm, &g.mc, &g.mg, &g.cc, &g.cg, &g.gg, &g.mvc, &g.top, &g.sqrt_top}) v->resize(nodes);
  g.lo.resize(static_cast<size_t>(Ns) * un);
  g.hi.resize(static_cast<size_t>(Ns) * un);
  const Limits& lim = problem.limits();
  for (size_t o = 0; o < g.lo.size(); ++o) {
    const int l = static_cast<int>(o % un);
    const double in_lo = tight.lo.empty() ? 0.0 : tight.lo[o], in_hi = tight.hi.empty() ? 0.0 : tight.hi[o];
    g.lo[o] = lim.tau_min[l] - kTorqueSlack * problem.torqueLimitScale(l, false) + in_lo;
    g.hi[o] = lim.tau_max[l] + kTorqueSlack * problem.torqueLimitScale(l, true) - in_hi;
  }
  for (int k = 0; k <= Ns; ++k) g.s[k] = (k == Ns) ? problem.length() : k * g.h;
  // m, c, g at the stages (tasks 0..Ns) and at the middles of the intervals (tasks Ns+1..2Ns), in
  // `threads` contiguous ranges at once.
  auto evaluate = [&](int t0, int t1) {
    PathPoint p(n);
    PathWorkspace ws(n);
    for (int t = t0; t < t1; ++t) {
      if (t <= Ns) {
        const int k = t;
        problem.evaluateValues(g.s[k], p, ws);
        const size_t o = static_cast<size_t>(k) * un;
        for (int l = 0; l < n; ++l) {
          g.M[o + l] = p.m[l];
          g.C[o + l] = p.c[l];
          g.G[o + l] = p.g[l];
        }
        g.mm[k] = p.m.squaredNorm();
        g.mc[k] = p.m.dot(p.c);
        g.mg[k] = p.m.dot(p.g);
        g.cc[k] = p.c.squaredNorm();
        g.cg[k] = p.c.dot(p.g);
        g.gg[k] = p.g.squaredNorm();
        const double mvc = problem.mvcSquared(p);
        g.mvc[k] = std::isfinite(mvc) ? std::min(mvc, kHugeB) : kHugeB;
      } else {
        const int k = t - Ns - 1;
        problem.evaluateValues(0.5 * (g.s[k] + g.s[k + 1]), p, ws);
        for (int l = 0; l < n; ++l) {
          const size_t o = static_cast<size_t>(k) * un + l;
          g.AM[o] = p.m[l] * g.inv2h + 0.5 * p.c[l];
          g.BM[o] = 0.5 * p.c[l] - p.m[l] * g.inv2h;
          g.GM[o] = p.g[l];
        }
      }
    }
  };
  // Chunks of kMinTasksPerThread evaluations, taken from a counter by the threads that run.
  const int tasks = 2 * Ns + 1, chunks = (tasks + kMinTasksPerThread - 1) / kMinTasksPerThread;
  std::vector<std::exception_ptr> errors(static_cast<size_t>(chunks));
  std::atomic<int> next_chunk{0};
  auto range = [&](int th) {
    DP_PROF(const double c0 = prof::cpuNow();)
    static_cast<void>(th);
    for (int c; (c = next_chunk.fetch_add(1, std::memory_order_relaxed)) < chunks;) {
      try {
        evaluate(c * kMinTasksPerThread, std::min(tasks, (c + 1) * kMinTasksPerThread));
      } catch (...) {
        errors[static_cast<size_t>(c)] = std::current_exception();
      }
    }
    DP_PROF(if (th < 4) prof::all().t[th].eval_cpu += prof::cpuNow() - c0;)
  };
  DP_PROF(const double ew0 = prof::wallNow();)
  team.run(std::min(chunks, team.size()), range);
  DP_PROF(prof::all().eval_wall += prof::wallNow() - ew0;)
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
  if (!tight.b_cap.empty())
    for (size_t k = 0; k < nodes; ++k) g.mvc[k] = std::min(g.mvc[k], tight.b_cap[k]);
  for (int k = 0; k < Ns; ++k)
    for (int l = 0; l < n; ++l) {
      const size_t o = static_cast<size_t>(k) * un + l, o1 = (static_cast<size_t>(k) + 1) * un + l;
      g.A2[o] = g.M[o1] * g.inv2h + g.C[o1];
    }
  // Band lines: the joint-l torque of a transition x -> y is alpha y + beta + gamma x at each of
  // the three points, so lo <= tau <= hi is y >= (lo - beta - gamma x)/alpha etc. for alpha > 0.
  g.slots = 3 * n;
  const size_t slots = static_cast<size_t>(g.slots) * static_cast<size_t>(Ns);
  for (auto* v : {&g.lo_a, &g.lo_b, &g.hi_a, &g.hi_b, &g.xp, &g.xq, &g.xlo, &g.xhi}) v->assign(slots, 0.0);
  g.nlines.assign(static_cast<size_t>(Ns), 0);
  g.nchecks.assign(static_cast<size_t>(Ns), 0);
  for (int k = 0; k < Ns; ++k) {
    const size_t o0 = static_cast<size_t>(k) * un, o1 = o0 + un, base = static_cast<size_t>(k) * g.slots;
    auto add = [&](double alpha, double beta, double gamma, double lo, double hi) {
      if (alpha == 0.0) {
        const size_t c = base + static_cast<size_t>(g.nchecks[k]++);
        g.xp[c] = gamma;
        g.xq[c] = beta;
        g.xlo[c] = lo;
        g.xhi[c] = hi;
        return;
      }
      const size_t c = base + static_cast<size_t>(g.nlines[k]++);
      const double ylo = alpha > 0.0 ? lo : hi, yhi = alpha > 0.0 ? hi : lo;
      g.lo_a[c] = (ylo - beta) / alpha;
      g.hi_a[c] = (yhi - beta) / alpha;
      g.lo_b[c] = g.hi_b[c] = -gamma / alpha;
    };
    for (int l = 0; l < n; ++l) {
      const double lo = g.lo[o0 + l], hi = g.hi[o0 + l];
      // node k: tau = m_k (y - x)/(2h) + c_k x + g_k
      add(g.M[o0 + l] * g.inv2h, g.G[o0 + l], g.C[o0 + l] - g.M[o0 + l] * g.inv2h, lo, hi);
      // node k+1: tau = A2 y - m_{k+1} x/(2h) + g_{k+1}
      add(g.A2[o0 + l], g.G[o1 + l], -g.M[o1 + l] * g.inv2h, lo, hi);
      // the interval's middle: tau = AM y + BM x + GM
      add(g.AM[o0 + l], g.GM[o0 + l], g.BM[o0 + l], lo, hi);
    }
  }
  g.frac.resize(static_cast<size_t>(Nv));
  g.sqrt_frac.resize(static_cast<size_t>(Nv));
  for (int i = 0; i < Nv; ++i) {
    g.frac[i] = (i == Nv - 1) ? 1.0 : static_cast<double>(i) / (Nv - 1);
    g.sqrt_frac[i] = std::sqrt(g.frac[i]);
  }

  // Grid top: the upper envelope of the states that lie on some admissible path, computed with
  // the same transition rule as the recursion (exact limits), as a 2-variable LP per interval:
  // forward from (0, 0) here, then backward from (s_f, 0) inside the forward envelope
  // (backwardTop), by the first pass of the recursion stage by stage ahead of its workers.
  std::vector<HalfPlane> hp;
  hp.reserve(6 * un + 4);
  g.tau_min.assign(lim.tau_min.data(), lim.tau_min.data() + n);
  g.tau_max.assign(lim.tau_max.data(), lim.tau_max.data() + n);
  std::vector<double>& fwd = g.fwd;
  fwd.assign(nodes, 0.0);
  double x = 0.0, y = 0.0;
  DP_PROF(const double lp0 = prof::cpuNow();)
  for (int k = 0; k < Ns; ++k) {
    envelopeConstraints(g, k, fwd[k], g.mvc[k + 1], hp);
    if (!lpMax(hp, 0.0, 1.0, &x, &y)) {
      std::ostringstream os;
      os << "no constant-s'' transition from the states reachable at s = " << g.s[k]
         << " to s = " << g.s[k + 1] << " satisfies the torque limits (N_s = " << Ns << ")";
      return os.str();
    }
    if (y >= 0.5 * kHugeB) return "the limits do not bound s' (the maximum-velocity curve is unbounded and so is the reachable set)";
    fwd[k + 1] = std::max(y, 0.0);
  }
  g.top[Ns] = 0.0;
  g.sqrt_top[Ns] = 0.0;
  DP_PROF(prof::all().lp_cpu += prof::cpuNow() - lp0; prof::all().grid_cpu += prof::cpuNow() - grid_cpu0;)
  return "";
}

// A cheap clock for the workers' speeds: the time-stamp counter where there is one.
inline unsigned long long ticks() {
#if defined(__GNUC__) && defined(__x86_64__)
  return __builtin_ia32_rdtsc();
#else
  return static_cast<unsigned long long>(std::chrono::steady_clock::now().time_since_epoch().count());
#endif
}

// The first address from p on that starts a cache line (p's buffer has a line to spare).
template <class T>
T* alignedTo(T* p) {
  const auto a = reinterpret_cast<std::uintptr_t>(p);
  return reinterpret_cast<T*>((a + kLine - 1) / kLine * kLine);
}

struct alignas(64) WorkerStats {
  long long transitions = 0;
};

// The band of each row i in [i0, i1) of stage k as successor indices [jlo[i], jend[i]) (empty:
// jend[i] <= jlo[i]), from Grid's lines: the torque limits at both stages and the middle, for the
// rows whose b is U_k fr[i] (fr: g.frac, or the fractions of a layout's sample rows). ylo, yhi:
// scratch at the same indices. Line by line over the rows, so that the loops vectorise.
#if defined(__GNUC__)
[[gnu::always_inline]]
#endif
inline void stageBands(const Grid& g, int k, const double* fr, int i0, int i1, double* ylo, double* yhi, int* jlo,
                       int* jend) {
  const size_t base = static_cast<size_t>(k) * static_cast<size_t>(g.slots);
  const int nl = g.nlines[k], nx = g.nchecks[k];
  const double U0 = g.top[k], U1 = g.top[k + 1];
  const int rows1 = g.rows(k + 1);
  const double inv_step1 = (U1 > 0.0) ? (g.Nv - 1) / U1 : 0.0;
  for (int i = i0; i < i1; ++i) {
    ylo[i] = 0.0;
    yhi[i] = U1;
  }
  for (int c = 0; c < nl; ++c) {
    const double la = g.lo_a[base + c], lb = g.lo_b[base + c], ha = g.hi_a[base + c], hb = g.hi_b[base + c];
    for (int i = i0; i < i1; ++i) {
      const double x = U0 * fr[i];
      ylo[i] = std::max(ylo[i], la + lb * x);
      yhi[i] = std::min(yhi[i], ha + hb * x);
    }
  }
  for (int i = i0; i < i1; ++i) {
    const double x = U0 * fr[i];
    bool empty = !(ylo[i] <= yhi[i]);
    for (int c = 0; c < nx; ++c) {
      const size_t o = base + static_cast<size_t>(c);
      const double t = g.xq[o] + g.xp[o] * x;
      if (t < g.xlo[o] || t > g.xhi[o]) empty = true;
    }
    int lo = (ylo[i] <= 0.0) ? 0 : static_cast<int>(std::ceil(std::min(ylo[i] * inv_step1, 1e9)));
    const int hi = (yhi[i] >= U1) ? rows1 - 1 : static_cast<int>(std::floor(yhi[i] * inv_step1));
    if (x == 0.0) lo = std::max(lo, 1);  // b = 0 at both ends: the path would stop
    jlo[i] = lo;
    jend[i] = (empty || hi < lo) ? lo : std::min(hi, rows1 - 1) + 1;
  }
}

// Lanes of the first-minimum search: independent running minima, so that the search is not one
// chain of dependent comparisons (and the compiler can keep them in vector registers).
constexpr int kLanes = 8;
// Four doubles as one GCC/Clang vector (one AVX2 register, or two SSE2 ones).
using V4 = double __attribute__((vector_size(32)));

// The recursion's work for rows [i0, i1) of stage k with their bands (stageBands): best successor
// and cost-to-go. scratch: N_v doubles owned by the calling worker. Inlined into one function per
// instruction set (below).
#if defined(__GNUC__)
[[gnu::always_inline]]
#endif
inline void stageRows(const Grid& g, double eps2, int k, int i0, int i1, const int* jlo, const int* jend,
                      const double* vnext, double* vcur, int32_t* policy, double* scratch, WorkerStats& stats) {
  const double twoh = 2.0 * g.h, inv2h = g.inv2h, half_eps2 = 0.5 * eps2;
  const double U0 = g.top[k], sU0 = g.sqrt_top[k];
  const double U1 = g.top[k + 1], sU1 = g.sqrt_top[k + 1];
  // ||tau_k||^2 + ||tau_{k+1}||^2 = (mm a + p1 + 2 mc1 y) a + p0 + (cc1 y + 2 cg1) y, with a the
  // transition's s'', p1, p0 per row (b = x at stage k) and the rest per stage.
  const double mm = g.mm[k] + g.mm[k + 1];
  const double mc0 = g.mc[k], mg0 = g.mg[k], cc0 = g.cc[k], cg0 = g.cg[k], gg0 = g.gg[k];
  const double two_mc1 = 2.0 * g.mc[k + 1], mg1 = g.mg[k + 1], cc1 = g.cc[k + 1], two_cg1 = 2.0 * g.cg[k + 1],
               gg1 = g.gg[k + 1];
  const double* fr = g.frac.data();
  const double* sf = g.sqrt_frac.data();
  long long count = 0;
  for (int i = i0; i < i1; ++i) {
    const double x = U0 * fr[i], sx = sU0 * sf[i];
    const int j0 = jlo[i], j1 = jend[i];
    double best = kInf;
    int32_t arg = -1;
    if (j1 > j0) {
      const double p1 = 2.0 * (mc0 * x + mg0 + mg1);
      const double p0 = (cc0 * x + 2.0 * cg0) * x + gg0 + gg1;
      // Costs of the band into the worker's scratch row (a loop without branches, which the
      // compiler vectorises): the trapezoid in time of 1 + eps2 ||tau||^2 over the transition.
      for (int j = j0; j < j1; ++j) {
        const double y = U1 * fr[j];
        const double a = (y - x) * inv2h;
        const double e = (mm * a + (p1 + two_mc1 * y)) * a + (p0 + (cc1 * y + two_cg1) * y);
        scratch[j] = twoh / (sx + sU1 * sf[j]) * (1.0 + half_eps2 * std::max(e, 0.0)) + vnext[j];
      }
      // The first minimum: kLanes running minima, each with the index where it was first reached
      // (two vectors of 4 each; the indices as doubles so that their blend has the values' width),
      // then the least index among the lanes that hold the smallest value.
      const V4 lanes = {0.0, 1.0, 2.0, 3.0};
      V4 min0 = {kInf, kInf, kInf, kInf}, min1 = min0, at0 = lanes, at1 = lanes;  // per lane: minimum, index
      int j = j0;
      for (V4 j0v = lanes + j0, j1v = j0v + 4.0; j + kLanes <= j1; j += kLanes, j0v += kLanes, j1v += kLanes) {
        V4 v0, v1;
        std::memcpy(&v0, scratch + j, sizeof v0);
        std::memcpy(&v1, scratch + j + 4, sizeof v1);
        const auto less0 = v0 < min0, less1 = v1 < min1;
        min0 = less0 ? v0 : min0;
        min1 = less1 ? v1 : min1;
        at0 = less0 ? j0v : at0;
        at1 = less1 ? j1v : at1;
      }
      double lv[kLanes], li[kLanes];
      std::memcpy(lv, &min0, sizeof min0);
      std::memcpy(lv + 4, &min1, sizeof min1);
      std::memcpy(li, &at0, sizeof at0);
      std::memcpy(li + 4, &at1, sizeof at1);
      for (int l = 0; j < j1; ++j, ++l)
        if (scratch[j] < lv[l]) lv[l] = scratch[j], li[l] = j;
      for (int l = 0; l < kLanes; ++l) best = std::min(best, lv[l]);
      if (best < kInf) {
        double first = kInf;
        for (int l = 0; l < kLanes; ++l)
          if (lv[l] == best) first = std::min(first, li[l]);
        arg = static_cast<int32_t>(first);
      }
      count += j1 - j0;
    }
    vcur[i] = best;
    policy[i] = arg;
  }
  stats.transitions += count;
}

// The two kernels, compiled once per instruction set and chosen at run time (kernelsFor).
struct Kernels {
  void (*bands)(const Grid&, int, const double*, int, int, double*, double*, int*, int*);
  void (*rows)(const Grid&, double, int, int, int, const int*, const int*, const double*, double*, int32_t*,
               double*, WorkerStats&);
};

void stageBandsDefault(const Grid& g, int k, const double* fr, int i0, int i1, double* ylo, double* yhi, int* jlo,
                       int* jend) {
  stageBands(g, k, fr, i0, i1, ylo, yhi, jlo, jend);
}
void stageRowsDefault(const Grid& g, double eps2, int k, int i0, int i1, const int* jlo, const int* jend,
                      const double* vnext, double* vcur, int32_t* policy, double* scratch, WorkerStats& stats) {
  stageRows(g, eps2, k, i0, i1, jlo, jend, vnext, vcur, policy, scratch, stats);
}

#if defined(__GNUC__) && defined(__x86_64__)
// The same code for AVX2 + FMA (4 doubles a vector instead of SSE2's 2, and a rounding
// instruction for ceil/floor): the band's cost loop is bound by the division
// 2h / (sqrt(b_i) + sqrt(b_j)). Chosen at run time, so the binary still runs on any x86-64. FMA
// contraction changes the costs by round-off only.
__attribute__((target("avx2,fma"))) void stageBandsAvx2(const Grid& g, int k, const double* fr, int i0, int i1,
                                                          double* ylo, double* yhi, int* jlo, int* jend) {
  stageBands(g, k, fr, i0, i1, ylo, yhi, jlo, jend);
}
__attribute__((target("avx2,fma"))) void stageRowsAvx2(const Grid& g, double eps2, int k, int i0, int i1,
                                                         const int* jlo, const int* jend, const double* vnext,
                                                         double* vcur, int32_t* policy, double* scratch,
                                                         WorkerStats& stats) {
  stageRows(g, eps2, k, i0, i1, jlo, jend, vnext, vcur, policy, scratch, stats);
}

// Asks for the cache line at p in a writable state (PREFETCHW) ahead of a store to it.
__attribute__((target("prfchw"))) void prefetchWriteX86(const void* p) { __builtin_prefetch(p, 1, 3); }
void prefetchWriteNone(const void*) {}

// PREFETCHW where the CPU has it.
using PrefetchWrite = void (*)(const void*);
PrefetchWrite prefetchWriteFor() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("prfchw") ? prefetchWriteX86 : prefetchWriteNone;
}

Kernels kernelsFor() {
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return {stageBandsAvx2, stageRowsAvx2};
  return {stageBandsDefault, stageRowsDefault};
}
#else
Kernels kernelsFor() { return {stageBandsDefault, stageRowsDefault}; }
using PrefetchWrite = void (*)(const void*);
PrefetchWrite prefetchWriteFor() {
  return [](const void*) {};
}
#endif

std::string gridName(const DpOptions& o) {
  return "N_s = " + std::to_string(o.stages) + " intervals x N_v = " + std::to_string(o.velocity_points) +
         " velocity points";
}

int resolveThreads(int requested) {
  if (requested > 0) return requested;
  const unsigned hc = std::thread::hardware_concurrency();
  return hc == 0 ? 1 : static_cast<int>(hc);
}

// The threads of a solve: those asked for, fewer when a stage has too few rows for them.
int solveThreads(const DpOptions& opt) {
  return std::clamp(opt.velocity_points / kMinRowsPerThread, 1, resolveThreads(opt.threads));
}

// checkLimits over `threads` contiguous parts of the reading at once. The same result: each
// interval is measured independently (the reuse of an evaluation at a shared end is only a cache),
// and the parts are merged in order, the first largest excess winning as in one pass.
LimitCheck checkLimitsParallel(const PathProblem& problem, const std::vector<ProfileInterval>& reading, Team& team,
                               std::vector<double>* over_hi, std::vector<double>* over_lo,
                               std::vector<double>* over_v) {
  const int T = team.size();
  const int P = std::clamp(static_cast<int>(reading.size() / kMinTasksPerThread), 1, kCheckPartsPerThread * T);
  if (T == 1 || P == 1)
    return checkLimits(problem, reading, CheckDensity{}, over_hi, over_lo, nullptr, nullptr, over_v);
  struct Part {
    std::vector<ProfileInterval> reading;
    std::vector<double> hi, lo, v;
    LimitCheck check;
    std::exception_ptr error;
  };
  std::vector<Part> parts(static_cast<size_t>(P));
  std::atomic<int> next_part{0};
  // Parts taken from a counter by the threads that run; each copies its share of the reading.
  auto run = [&](int th) {
    DP_PROF(const double c0 = prof::cpuNow();)
    static_cast<void>(th);
    for (int t; (t = next_part.fetch_add(1, std::memory_order_relaxed)) < P;) {
      Part& q = parts[static_cast<size_t>(t)];
      try {
        const size_t a = reading.size() * static_cast<size_t>(t) / static_cast<size_t>(P);
        const size_t b = reading.size() * (static_cast<size_t>(t) + 1) / static_cast<size_t>(P);
        q.reading.assign(reading.begin() + static_cast<std::ptrdiff_t>(a),
                         reading.begin() + static_cast<std::ptrdiff_t>(b));
        q.check =
            checkLimits(problem, q.reading, CheckDensity{}, &q.hi, &q.lo, nullptr, nullptr, over_v ? &q.v : nullptr);
      } catch (...) {
        q.error = std::current_exception();
      }
    }
    DP_PROF(if (th < 4) prof::all().t[th].check_cpu += prof::cpuNow() - c0;)
  };
  team.run(T, run);
  LimitCheck out;
  if (over_hi) over_hi->clear();
  if (over_lo) over_lo->clear();
  if (over_v) over_v->clear();
  for (const Part& q : parts) {
    if (q.error) std::rethrow_exception(q.error);
    if (q.check.torque > out.torque) {
      out.torque = q.check.torque;
      out.torque_s = q.check.torque_s;
      out.torque_joint = q.check.torque_joint;
    }
    if (q.check.velocity > out.velocity) {
      out.velocity = q.check.velocity;
      out.velocity_s = q.check.velocity_s;
      out.velocity_joint = q.check.velocity_joint;
    }
    if (over_hi) over_hi->insert(over_hi->end(), q.hi.begin(), q.hi.end());
    if (over_lo) over_lo->insert(over_lo->end(), q.lo.begin(), q.lo.end());
    if (over_v) over_v->insert(over_v->end(), q.v.begin(), q.v.end());
  }
  return out;
}

class DpMethod : public Method {
 public:
  explicit DpMethod(DpOptions o) : options_(o) {}
  std::string name() const override { return "dp"; }
  Solution solve(const PathProblem& problem, double eps2) override { return solveDp(problem, eps2, options_); }

 private:
  DpOptions options_;
};

// One backward recursion over the grid, threads inside each stage.
struct RecursionResult {
  bool stopped = false;  // by the time limit
  int stages_left = 0;
  double v0 = kInf;      // cost-to-go from (0, 0)
  long long transitions = 0;
  int threads = 1;
  int no_path_at = -1;  // the stage from which the backward envelope found no path (or -1)
};

// With `envelope`, the pass first completes the grid: worker 0 computes the backward envelope
// (g.top, from stage N_s - 1 down) and the layouts stage by stage, publishing each stage as it
// goes, while the other workers start the recursion on the stages published.
RecursionResult runRecursion(Grid& g, bool envelope, double eps2, Team& team, const Stopwatch& clock,
                             double time_limit_s, int32_t* policy, std::vector<double>& ring) {
  const int Ns = g.Ns, Nv = g.Nv;
  const size_t uNv = static_cast<size_t>(Nv);
  // V_k lives in row k % kRing of the ring (stage k reads row (k + 1) % kRing). While the threads
  // run, the ring is only accessed through relaxed atomics (std::atomic_ref): a thread that
  // computes a block that another has already committed (below) may read a row being rewritten;
  // its result is discarded, and there is no data race.
  const size_t rstride = (uNv + 7) / 8 * 8;
  ring.assign(static_cast<size_t>(kRing) * rstride + 8, kInf);
  double* const ring0 = alignedTo<double>(ring.data());
  auto vrow = [&](int k) { return &ring0[static_cast<size_t>(k % kRing) * rstride]; };
  vrow(Ns)[0] = 0.0;  // cost-to-go at (s_f, b = 0)
  const int T = team.size();
  const size_t uT = static_cast<size_t>(T);
  std::vector<WorkerStats> stats(uT);
  // Per worker: costs, ylo, yhi, V_{k+1} (copy), V_k and the policy of its block (before commit).
  std::vector<double> scratch(5 * uT * uNv);
  std::vector<int> bands(3 * uT * uNv);  // jlo, jend, policy
  const Kernels kernels = kernelsFor();
  const PrefetchWrite prefetch_write = prefetchWriteFor();
  // Each stage's rows are cut into T contiguous ranges of about equal work (layout below), range
  // t owned by worker t and cut into q blocks. A worker does its blocks stage after stage (stage
  // ordinal m = 0..Ns-1 is stage k = Ns-1-m), those next to another worker's range first: the
  // blocks that the neighbour will need from this stage are then ready about a stage before it
  // needs them. A block waits only for the blocks of stage k+1 that its rows' bands read (and,
  // before it overwrites a ring row, for the stage that read it last): there is no barrier, and
  // workers exchange data only across the range boundaries. A block is computed into the worker's
  // own buffers and then committed (copied to the ring and the policy) by the first worker that
  // claims it. A worker that has waited kStealSpins for a block computes it itself, so a thread
  // that the OS deschedules holds up nobody for long; the results are the same whoever computes a
  // block.
  const int q = (T == 1) ? 1 : 3;
  const int B = T * q;
  // Block (m, b) has flag (m % kRing, b) = 2m + 1 while it is being committed, >= 2m + 2 when
  // done: a ring (a flag is reused kRing stages later, after every reader of its old value, by
  // the ring check below, so its value only grows), one cache line per flag.
  struct alignas(64) Flag {
    std::atomic<int> v{0};
  };
  std::vector<Flag> done(static_cast<size_t>(kRing) * static_cast<size_t>(B));
  auto flag = [&](int m, int b) -> std::atomic<int>& {
    return done[static_cast<size_t>(m % kRing) * static_cast<size_t>(B) + static_cast<size_t>(b)].v;
  };
  // progress[t]: worker t has gone through its blocks of stage ordinals [0, progress[t]) (each of
  // them committed, by it or by a thief).
  std::vector<Flag> progress(uT);
  alignas(64) std::atomic<bool> stop{false};
  struct Worker {
    double *costs = nullptr, *ylo = nullptr, *yhi = nullptr, *vnext = nullptr, *vcur = nullptr;
    int *jlo = nullptr, *jend = nullptr, *pol = nullptr;
    int complete = 0;  // stage ordinals [0, complete) are known to be done
    int id = 0;
    int min_progress = 0;  // the smallest progress[] last read
    WorkerStats* stats = nullptr;
    std::vector<int> stolen_at;  // per owner: its progress when this worker last stole from it
  };
  // The cuts c[0..T] of every stage ordinal m (at cuts[m (T + 1)]), from 0 to the stage's rows:
  // the work of a row is modelled as kRowWork + its band width, sampled at kLayoutSamples T + 1
  // rows and taken as linear in between; cut t lies where the modelled work reaches t/T of the
  // stage's. Computed before the pass by the team (chunks of kLayoutChunk stages from a counter):
  // a table that every worker reads, instead of each worker computing the layouts it needs.
  std::vector<int> cuts(static_cast<size_t>(Ns) * (uT + 1), 0);
  // goals[t]: the part of a stage's modelled work before cut t, from the workers' measured speeds
  // (equal shares until they are known).
  std::vector<double>& rates = team.rates();
  if (rates.size() != uT) rates.assign(uT, 0.0);
  std::vector<double> goals(uT + 1, 0.0);
  {
    std::vector<double> share(uT, 1.0 / T);
    if (std::all_of(rates.begin(), rates.end(), [](double r) { return r > 0.0; })) {
      double sum = 0.0;
      for (size_t t = 0; t < uT; ++t) sum += share[t] = 1.0 / rates[t];
      double clamped = 0.0;
      for (size_t t = 0; t < uT; ++t)
        clamped += share[t] = std::clamp(share[t] / sum, (1.0 - kRateMaxSkew) / T, (1.0 + kRateMaxSkew) / T);
      for (double& x : share) x /= clamped;
    }
    for (size_t t = 0; t < uT; ++t) goals[t + 1] = goals[t] + share[t];
  }
  struct alignas(64) RateSample {
    double ticks = 0.0, work = 0.0;
    int n = 0;
  };
  std::vector<RateSample> rate_samples(uT);
  auto layout = [&](int m, int* c, double* wt, double* sfr, double* sylo, double* syhi, int* sjlo, int* sjend) {
    const int k = Ns - 1 - m, R = g.rows(k), S = kLayoutSamples * T;
    c[0] = 0;
    c[T] = R;
    if (T == 1) return;
    // The sample rows' bands in one call (their fractions of the grid top gathered into sfr).
    for (int s = 0; s <= S; ++s) sfr[s] = g.frac[std::min(R - 1, static_cast<int>(static_cast<long long>(R) * s / S))];
    kernels.bands(g, k, sfr, 0, S + 1, sylo, syhi, sjlo, sjend);
    for (int s = 0; s <= S; ++s) wt[s] = kRowWork + std::max(0, sjend[s] - sjlo[s]);
    double total = 0.0;
    for (int s = 0; s < S; ++s) total += wt[s] + wt[s + 1];
    double acc = 0.0;
    int s = 0;
    for (int t = 1; t < T; ++t) {
      const double goal = total * goals[static_cast<size_t>(t)];
      while (s < S - 1 && acc + wt[s] + wt[s + 1] < goal) acc += wt[s] + wt[s + 1], ++s;
      const double seg = wt[s] + wt[s + 1], f = std::clamp((goal - acc) / seg, 0.0, 1.0);
      const long cut = std::lround(R * (s + f) / S / kCutAlign) * kCutAlign;
      c[t] = std::clamp(static_cast<int>(cut), c[t - 1], R);
    }
  };
  // Per thread: the weights, fractions and band scratch (ylo, yhi; jlo, jend) of the samples.
  const size_t samples = static_cast<size_t>(kLayoutSamples) * uT + 1;
  std::vector<double> lscratch(4 * uT * samples);
  std::vector<int> lbands(2 * uT * samples);
  auto layoutBy = [&](int t, int m) {
    double* wt = &lscratch[4 * static_cast<size_t>(t) * samples];
    int* sj = &lbands[2 * static_cast<size_t>(t) * samples];
    layout(m, &cuts[static_cast<size_t>(m) * (uT + 1)], wt, wt + samples, wt + 2 * samples, wt + 3 * samples, sj,
           sj + samples);
  };
  // Stage ordinals [0, ready) have their grid tops and layouts (negative: the envelope failed).
  alignas(64) std::atomic<int> ready{envelope ? 0 : Ns};
  int no_path_at = -1;
  std::vector<HalfPlane> hp;
  hp.reserve(6 * static_cast<size_t>(g.n) + 4);
  if (envelope) {
    // worker 0, below
  } else if (T == 1) {
    for (int m = 0; m < Ns; ++m) layoutBy(0, m);
  } else {
    const int chunks = (Ns + kLayoutChunk - 1) / kLayoutChunk;
    std::atomic<int> next_chunk{0};
    team.run(T, [&](int t) {
      DP_PROF(const unsigned long long tl = __rdtsc();)
      for (int c; (c = next_chunk.fetch_add(1, std::memory_order_relaxed)) < chunks;)
        for (int m = c * kLayoutChunk; m < std::min(Ns, (c + 1) * kLayoutChunk); ++m) layoutBy(t, m);
      DP_PROF(prof::all().t[t].layout += __rdtsc() - tl;)
    });
  }
  auto layoutOf = [&](int m) -> const int* { return &cuts[static_cast<size_t>(m) * (uT + 1)]; };
  // The rows [c0, c1) of range t split into blocks: [c0, a) (the edge next to range t - 1), [a, b)
  // (the interior) and [b, c1) (the edge next to range t + 1); one worker: [c0, c1) alone.
  auto split = [&](int t, int c0, int c1, int* a, int* b) {
    if (q == 1) {
      *a = c0;
      *b = c1;
      return;
    }
    const int len = c1 - c0, e = std::min(len / 2, std::max(kMinBlock, len / kEdgeFraction));
    *a = c0 + (t > 0 ? e : 0);
    *b = c1 - (t < T - 1 ? e : 0);
  };
  // Rows [i0, i1) of block b of stage ordinal m.
  auto blockRows = [&](int m, int b, int* i0, int* i1) {
    const int* cut = layoutOf(m);
    const int t = b / q, j = b % q, c0 = cut[t], c1 = cut[t + 1];
    if (q == 1) {
      *i0 = c0;
      *i1 = c1;
      return;
    }
    int a = 0, e = 0;
    split(t, c0, c1, &a, &e);
    *i0 = (j == 0) ? c0 : (j == 1) ? a : e;
    *i1 = (j == 0) ? a : (j == 1) ? e : c1;
  };
  // The block of stage ordinal m holding row i (i < the stage's rows).
  auto blockOf = [&](int m, int i) {
    const int* cut = layoutOf(m);
    int t = 0;
    while (t + 1 < T && cut[t + 1] <= i) ++t;
    if (q == 1) return t;
    int a = 0, e = 0;
    split(t, cut[t], cut[t + 1], &a, &e);
    return t * q + (i < a ? 0 : i < e ? 1 : 2);
  };
  // Whether block b of stage ordinal m has no rows (the outer edges of the first and last ranges,
  // or a range of a stage with fewer rows than workers): it is done from the start, its flag is
  // neither written nor waited for (a ring slot's flag still only grows: the next non-empty block
  // in the slot claims it from its older value).
  auto emptyBlock = [&](int m, int b) {
    int i0 = 0, i1 = 0;
    blockRows(m, b, &i0, &i1);
    return i0 >= i1;
  };
  // compute(w, m, b) and ensure(w, m, b) call each other; false: stopped by the time limit.
  std::function<bool(Worker&, int, int)> compute, ensure;
  // Waits until block (m, b) is done, computing it after kStealSpins. *stole: it was computed here.
  // A worker that has stolen from the owner u steals u's next blocks without waiting for as long
  // as u's progress has not moved (u is probably still descheduled).
  auto ensureBlock = [&](Worker& w, int m, int b, bool* stole) {
    const std::atomic<int>& f = flag(m, b);
    const size_t u = static_cast<size_t>(b / q);
    DP_PROF(prof::Thread& pt = prof::all().t[w.id]; ++pt.ensures; ++pt.cur.ensures; unsigned long long tw = 0;)
    for (int spin = 0;; ++spin) {
      const int v = f.load(std::memory_order_acquire);
      if (spin == 0 && v < 2 * m + 2 && emptyBlock(m, b)) return true;  // nothing to wait for
      DP_PROF(if (v < 2 * m + 2 && tw == 0) {
        tw = __rdtsc();
        ++pt.waits;
        ++pt.cur.waits;
      })
      if (v >= 2 * m + 2) {
        DP_PROF(if (tw) {
          pt.wait += __rdtsc() - tw;
          pt.cur.wait += __rdtsc() - tw;
        })
        return true;
      }
      if (stop.load(std::memory_order_relaxed)) return false;
      if (v == 2 * m + 1) {  // being committed (a short copy)
        cpuPause();
        continue;
      }
      const int owner_progress = progress[u].v.load(std::memory_order_relaxed);
      if (spin < kStealSpins && owner_progress != w.stolen_at[u]) {  // wait
        if (spin % 1024 == 1023) std::this_thread::yield();
        cpuPause();
        continue;
      }
      w.stolen_at[u] = owner_progress;
      DP_PROF(pt.wait += __rdtsc() - tw; pt.cur.wait += __rdtsc() - tw; ++pt.steals; pt.stage_dirty = true;)
      if (!compute(w, m, b)) return false;
      DP_PROF(tw = __rdtsc();)
      *stole = true;
    }
  };
  ensure = [&](Worker& w, int m, int b) {
    bool stole = false;
    return ensureBlock(w, m, b, &stole);
  };
  // Whether every block of stage ordinal m is known to be committed (from the workers' progress).
  auto stageDone = [&](Worker& w, int m) {
    if (w.min_progress > m) return true;
    int least = Ns;
    for (const Flag& p : progress) least = std::min(least, p.v.load(std::memory_order_acquire));
    w.min_progress = least;
    return least > m;
  };
  compute = [&](Worker& w, int m, int b) {
    std::atomic<int>& f = flag(m, b);
    if (f.load(std::memory_order_acquire) >= 2 * m + 1) return true;  // committed already
    int i0 = 0, i1 = 0;
    blockRows(m, b, &i0, &i1);
    if (i0 >= i1) return true;  // an empty block is never claimed nor waited for (emptyBlock)
    // The last readers of the ring row that V_k overwrites (those of V_{k + kRing}) and of the
    // flag that this block reuses must be done.
    for (; w.complete <= m - kRing + 1; ++w.complete) {
      if (stageDone(w, w.complete)) continue;
      for (int c = 0; c < B; ++c)
        if (!ensure(w, w.complete, c)) return false;
    }
    const int k = Ns - 1 - m;
    if (q > 1 && b % q != 1) {
      // An edge block: its flag and the lines of its V and policy rows were last read by the
      // neighbour (kRing stages ago, or are shared with its range); the stores below find them
      // writable if they are asked for now, while the block is computed.
      prefetch_write(&flag(m, b));
      const double* vd = vrow(k);
      const int32_t* pd = &policy[static_cast<size_t>(k) * g.pstride];
      for (int i = i0; i < i1; i += static_cast<int>(kLine / sizeof(double))) prefetch_write(vd + i);
      for (int i = i0; i < i1; i += static_cast<int>(kLine / sizeof(int32_t))) prefetch_write(pd + i);
    }
    int lo = Nv, hi = 0;
    long long count = 0;
    if (i0 < i1) {
      // The bands depend on the grid only: computed before waiting (and again if a wait computed
      // another block in these buffers).
      DP_PROF(unsigned long long tband = 0;)
      for (bool again = true; again;) {
        DP_PROF(const unsigned long long tk = __rdtsc();)
        kernels.bands(g, k, g.frac.data(), i0, i1, w.ylo, w.yhi, w.jlo, w.jend);
        DP_PROF(tband = __rdtsc() - tk; prof::all().t[w.id].kernel += tband; prof::all().t[w.id].cur.kernel += tband;)
        lo = Nv;
        hi = 0;
        for (int i = i0; i < i1; ++i) {
          if (w.jend[i] <= w.jlo[i]) continue;
          lo = std::min(lo, w.jlo[i]);
          hi = std::max(hi, w.jend[i]);
        }
        // The blocks of stage k + 1 that the bands read.
        again = false;
        if (m > 0 && lo < hi)
          for (int c = blockOf(m - 1, lo), c1 = blockOf(m - 1, hi - 1); c <= c1; ++c)
            if (!ensureBlock(w, m - 1, c, &again)) return false;
      }
      const double* src = vrow(k + 1);
      for (int j = lo; j < hi; ++j) w.vnext[j] = std::atomic_ref<const double>(src[j]).load(std::memory_order_relaxed);
      WorkerStats local;
      DP_PROF(const unsigned long long tk = __rdtsc();)
      const bool sample = T > 1 && b / q == w.id && m % kRateEvery == 0;  // the worker's speed
      const unsigned long long t0 = sample ? ticks() : 0;
      kernels.rows(g, eps2, k, i0, i1, w.jlo, w.jend, w.vnext, w.vcur, w.pol, w.costs, local);
      if (sample) {
        const double dt = static_cast<double>(ticks() - t0);
        RateSample& r = rate_samples[static_cast<size_t>(w.id)];
        if (dt < kRateMaxTicks) {
          r.ticks += dt;
          r.work += kRowWork * (i1 - i0) + static_cast<double>(local.transitions);
          ++r.n;
        }
      }
      DP_PROF(prof::all().t[w.id].kernel += __rdtsc() - tk; ++prof::all().t[w.id].blocks;
              prof::all().t[w.id].cur.kernel += __rdtsc() - tk; ++prof::all().t[w.id].cur.blocks;
              prof::all().owner(b / q, w.id, tband, __rdtsc() - tk, i1 - i0, local.transitions);)
      count = local.transitions;
    }
    // Commit: claim the block, copy, publish; a block claimed by another worker is discarded.
    DP_PROF(const unsigned long long tc = __rdtsc();)
    for (int v = f.load(std::memory_order_acquire);;) {
      if (v >= 2 * m + 1) {
        DP_PROF(++prof::all().t[w.id].discarded;)
        return true;
      }
      if (f.compare_exchange_weak(v, 2 * m + 1, std::memory_order_acq_rel, std::memory_order_acquire)) break;
    }
    double* dst = vrow(k);
    int32_t* pdst = &policy[static_cast<size_t>(k) * g.pstride];
    for (int i = i0; i < i1; ++i) {
      std::atomic_ref<double>(dst[i]).store(w.vcur[i], std::memory_order_relaxed);
      pdst[i] = w.pol[i];
    }
    w.stats->transitions += count;
    f.store(2 * m + 2, std::memory_order_release);
    DP_PROF(prof::all().t[w.id].commit += __rdtsc() - tc; prof::all().t[w.id].cur.commit += __rdtsc() - tc;)
    return true;
  };
  auto work = [&](int t) {
    const size_t o = static_cast<size_t>(t) * uNv;
    DP_PROF(const double pc0 = prof::cpuNow(), pw0 = prof::wallNow();
            struct Done {
              int t;
              double c0, w0;
              ~Done() {
                prof::all().t[t].pass_cpu += prof::cpuNow() - c0;
                prof::all().t[t].pass_wall += prof::wallNow() - w0;
              }
            } done_probe{t, pc0, pw0};)
    Worker w;
    w.id = t;
    DP_PROF(prof::all().t[t].cur = prof::Cat{}; prof::all().t[t].stage_dirty = false;
            prof::all().t[t].stage_t0 = __rdtsc();)
    w.costs = &scratch[5 * o];
    w.ylo = &scratch[5 * o + uNv];
    w.yhi = &scratch[5 * o + 2 * uNv];
    w.vnext = &scratch[5 * o + 3 * uNv];
    w.vcur = &scratch[5 * o + 4 * uNv];
    w.jlo = &bands[3 * o];
    w.jend = &bands[3 * o + uNv];
    w.pol = &bands[3 * o + 2 * uNv];
    w.stats = &stats[static_cast<size_t>(t)];
    w.stolen_at.assign(uT, -1);
    // Own blocks of each stage: the edges (those next to a neighbour's range) first, the interior
    // last.
    auto order = [&](int, int n) { return (q == 1) ? 0 : (n == 0) ? 2 : (n == 1) ? 0 : 1; };
    if (envelope && t == 0) {
      for (int m = 0; m < Ns; ++m) {
        if (!backwardTop(g, Ns - 1 - m, hp)) {
          no_path_at = Ns - 1 - m;
          ready.store(-1, std::memory_order_release);
          return;
        }
        layoutBy(0, m);
        ready.store(m + 1, std::memory_order_release);
      }
    }
    for (int m = 0; m < Ns; ++m) {
      if (stop.load(std::memory_order_relaxed)) return;
      for (int spin = 1, r; (r = ready.load(std::memory_order_acquire)) <= m; ++spin) {
        if (r < 0) return;  // no path: the pass is abandoned
        if (spin % 1024 == 0) std::this_thread::yield();
        cpuPause();
      }
      // A worker more than kAdoptLag stages behind (descheduled, or not started yet): its blocks
      // of this stage are done here first, in order, rather than stolen one by one from inside
      // this worker's blocks (which recomputes their bands and nests).
      for (int u = 0; u < T && m % kAdoptEvery == 0; ++u)
        if (u != t && progress[static_cast<size_t>(u)].v.load(std::memory_order_relaxed) < m - kAdoptLag)
          for (int n = 0; n < q; ++n) {
            DP_PROF(++prof::all().t[t].adopted; prof::all().t[t].stage_dirty = true;)
            if (!compute(w, m, u * q + order(u, n))) return;
          }
      for (int n = 0; n < q; ++n) {
        if (n == 2) {
          // Before the interior: the neighbours' edge blocks of this stage (done first by them)
          // are read by this worker's edge blocks of the next stage; fetching their flags and V
          // rows now overlaps the transfers between the cores with the interior's work.
          const int* cut = layoutOf(m);
          const double* vd = vrow(Ns - 1 - m);
          constexpr int kAhead = 4 * static_cast<int>(kLine / sizeof(double));  // rows of V fetched
          if (t > 0) {
            __builtin_prefetch(&flag(m, (t - 1) * q + 2));
            for (int i = std::max(0, cut[t] - kAhead); i < cut[t]; i += kAhead / 4) __builtin_prefetch(vd + i);
          }
          if (t + 1 < T) {
            __builtin_prefetch(&flag(m, (t + 1) * q));
            for (int i = cut[t + 1]; i < std::min(cut[T], cut[t + 1] + kAhead); i += kAhead / 4)
              __builtin_prefetch(vd + i);
          }
        }
        if (!compute(w, m, t * q + order(t, n))) return;
      }
      // (a block that a thief is still committing is waited for: progress means committed)
      for (int j = 0; j < q; ++j)
        if (!ensure(w, m, t * q + j)) return;
      progress[static_cast<size_t>(t)].v.store(m + 1, std::memory_order_release);
      DP_PROF(prof::all().t[t].endStage(q == 1 ? 1 : 3 - (t == 0) - (t == T - 1));)
      if (t == 0 && m + 1 < Ns && clock.seconds() > time_limit_s) stop.store(true);
    }
    // The caller does not wait for helpers that have not started (Team::run): it makes sure that
    // every block of the pass is committed, computing those that nobody has.
    if (t == 0)
      for (; w.complete < Ns; ++w.complete) {
        if (stageDone(w, w.complete)) continue;
        for (int c = 0; c < B; ++c)
          if (!ensure(w, w.complete, c)) return;
      }
  };
  DP_PROF(const double rw0 = prof::wallNow(); ++prof::all().passes; prof::all().stages += Ns;)
  team.run(T, work);
  if (std::all_of(rate_samples.begin(), rate_samples.end(), [](const RateSample& r) { return r.n >= kRateMinSamples; }))
    for (size_t t = 0; t < uT; ++t) {
      const double rate = rate_samples[t].ticks / rate_samples[t].work;
      rates[t] = rates[t] > 0.0 ? 0.5 * (rates[t] + rate) : rate;
    }
  DP_PROF(prof::all().pass_wall += prof::wallNow() - rw0;)
  RecursionResult r;
  r.stopped = stop.load();
  // The stages done: ordinal m is when its flags have reached 2m + 2 (a larger value is a later
  // stage's, which began only after m was done).
  // (Only stages with a layout: an abandoned first pass has none beyond `ready`.)
  int stages_done = 0;
  const int laid_out = std::clamp(ready.load(), 0, Ns);
  for (bool all = true; all && stages_done < laid_out; stages_done += all ? 1 : 0)
    for (int b = 0; b < B && all; ++b)
      all = emptyBlock(stages_done, b) || flag(stages_done, b).load() >= 2 * stages_done + 2;
  r.stages_left = Ns - stages_done;
  r.v0 = r.stopped ? kInf : vrow(0)[0];
  for (const auto& st : stats) r.transitions += st.transitions;
  r.threads = T;
  r.no_path_at = no_path_at;
  return r;
}

// Forward extraction from (0, 0) along the policy; returns the motion time and the peak b.
double extract(const Grid& g, const int32_t* policy, std::vector<double>& sdot, double* peak_b) {
  sdot.resize(g.s.size());
  int i = 0;
  double T = 0.0;
  *peak_b = 0.0;
  for (int k = 0; k <= g.Ns; ++k) {
    sdot[k] = g.sdot(k, i);
    *peak_b = std::max(*peak_b, g.b(k, i));
    if (k == g.Ns) break;
    const int j = policy[static_cast<size_t>(k) * g.pstride + static_cast<size_t>(i)];
    T += 2.0 * g.h / (g.sdot(k, i) + g.sdot(k + 1, j));
    i = j;
  }
  return T;
}

Solution solveImpl(const PathProblem& problem, double eps2, const DpOptions& opt, const Tightening& tight,
                   Team& team) {
  const Stopwatch clock;
  Grid g;
  const std::string why = buildGrid(problem, opt, tight, team, g);
  if (!why.empty()) {
    Solution sol = failedSolution(Status::kInfeasible, "dp (" + gridName(opt) + ") on " + problem.name() + ": " + why);
    sol.solve_time_s = clock.seconds();
    return sol;
  }
  const double envelope_time = clock.seconds();
  const int Ns = opt.stages, Nv = opt.velocity_points;
  // Every row that the extraction can reach is written by the recursion: no initialisation (the
  // pages are first touched by the workers).
  const size_t nodes = static_cast<size_t>(Ns) * g.pstride;
  DP_PROF(const double al0 = prof::cpuNow();)
  const std::unique_ptr<int32_t[]> policy_store(new int32_t[nodes + kLine / sizeof(int32_t)]);
  int32_t* const policy = alignedTo<int32_t>(policy_store.get());
  std::vector<double> ring;
  DP_PROF(prof::all().alloc_cpu += prof::cpuNow() - al0;)

  const RecursionResult r1 = runRecursion(g, true, eps2, team, clock, opt.time_limit_s, policy, ring);
  if (r1.no_path_at >= 0) {
    Solution sol = failedSolution(Status::kInfeasible, "dp (" + gridName(opt) + ") on " + problem.name() + ": " +
                                                           noPathMessage(g, r1.no_path_at));
    sol.solve_time_s = clock.seconds();
    return sol;
  }
  Solution sol;
  auto& num = sol.details.numbers;
  num["stages"] = Ns;
  num["velocity_points"] = Nv;
  num["threads"] = r1.threads;
  num["transitions"] = static_cast<double>(r1.transitions);
  num["policy_bytes"] = static_cast<double>(nodes * sizeof(int32_t));  // with the rows' padding
  num["envelope_time_s"] = envelope_time;
  sol.details.series["grid_top_sdot"] = g.sqrt_top;
  if (r1.stopped) {
    std::ostringstream os;
    os << "dp (" << gridName(opt) << ") on " << problem.name() << ": time limit " << opt.time_limit_s
       << " s reached with " << r1.stages_left << " of " << Ns << " stages left";
    sol.status = Status::kTimeLimit;
    sol.message = os.str();
    sol.solve_time_s = clock.seconds();
    return sol;
  }
  if (!std::isfinite(r1.v0)) {
    sol.status = Status::kInfeasible;
    sol.message = "dp (" + gridName(opt) + ") on " + problem.name() +
                  ": the grid is too coarse to hold any admissible path from rest to rest (refine it)";
    sol.solve_time_s = clock.seconds();
    return sol;
  }
  sol.s = g.s;
  sol.profile_kind = Solution::ProfileKind::kPiecewiseConstantAccel;  // one s'' per transition
  double peak_b = 0.0;
  DP_PROF(const double ex0 = prof::cpuNow();)
  sol.motion_time = extract(g, policy, sol.sdot, &peak_b);
  DP_PROF(prof::all().extract_cpu += prof::cpuNow() - ex0;)
  sol.cost = r1.v0;
  sol.status = Status::kSolved;
  sol.message = "dp (" + gridName(opt) + "): optimal on the grid";
  sol.iterations = 1;
  num["pass1_cost"] = r1.v0;
  num["mean_band_width"] = static_cast<double>(r1.transitions) / (static_cast<double>(Ns) * Nv);

  // Second pass on the grid capped at kCapMargin times the first pass's peak b, where that cap is
  // below the envelope somewhere: the same N_v points over the range the optimum uses.
  const double cap = kCapMargin * peak_b;
  const double top_max = *std::max_element(g.top.begin(), g.top.end());
  if (opt.cap_pass && cap < kCapMinGain * top_max) {
    for (size_t k = 0; k < g.top.size(); ++k) {
      g.top[k] = std::min(g.top[k], cap);
      g.sqrt_top[k] = std::sqrt(g.top[k]);
    }
    const RecursionResult r2 = runRecursion(g, false, eps2, team, clock, opt.time_limit_s, policy, ring);
    num["transitions"] += static_cast<double>(r2.transitions);
    num["cap_b"] = cap;
    if (r2.stopped) {
      sol.details.text["cap_pass"] = "stopped by the time limit; the first pass's profile is returned";
    } else if (r2.v0 < r1.v0) {
      // The capped grid is a different grid: keep whichever profile is cheaper.
      double peak2 = 0.0;
      sol.motion_time = extract(g, policy, sol.sdot, &peak2);
      sol.cost = r2.v0;
      sol.iterations = 2;
      sol.details.series["grid_top_sdot"] = g.sqrt_top;
      sol.details.text["cap_pass"] = peak2 >= kCapTouch * cap ? "used; the profile touches the cap" : "used";
      sol.message = "dp (" + gridName(opt) + "): optimal on the grid capped at b = " + std::to_string(cap);
    } else {
      sol.details.text["cap_pass"] = "not better than the first pass";
    }
  }
  num["recursion_time_s"] = clock.seconds() - envelope_time;
  sol.solve_time_s = clock.seconds();
  return sol;
}

}  // namespace

std::string DpOptions::validate() const {
  std::ostringstream os;
  if (stages < 1) os << "stages = " << stages << " must be at least 1";
  else if (velocity_points < 2) os << "velocity_points = " << velocity_points << " must be at least 2";
  else if (static_cast<long long>(stages) * velocity_points > kMaxGridNodes)
    os << "stages x velocity_points = " << stages << " x " << velocity_points << " exceeds " << kMaxGridNodes
       << " grid nodes";
  else if (threads < 0 || threads > 256) os << "threads = " << threads << " must lie in [0, 256]";
  else if (!(time_limit_s > 0.0)) os << "time_limit_s = " << time_limit_s << " must be positive";
  return os.str();
}

Solution solveDp(const PathProblem& problem, double eps2, const DpOptions& options) {
  const std::string why = options.validate();
  if (!why.empty()) throw InputError("method 'dp': " + why);
  if (!(eps2 >= 0.0) || !std::isfinite(eps2)) {
    std::ostringstream os;
    os << "method 'dp': eps2 = " << eps2 << " must be finite and >= 0";
    throw InputError(os.str());
  }
  try {
    // The transitions hold the limits at both stages and the middle of each interval; inside a
    // stage the torque can still exceed them (O(h^3)). The final check reads the profile as the
    // evaluator does; while it exceeds half the tolerance, the violated intervals' limits move
    // inward by kTightenFactor times the measured excess and the DP runs again (kMaxTightenings
    // rounds at most); what remains above the tolerance is flagged. A joint speed can exceed its
    // limit between the stages too (the maximum-velocity curve caps b at the stages only): the b
    // of both ends of such an interval is capped at the profile's b there over
    // (1 + kTightenFactor e)^2, e the relative excess, which lowers the interval's linear b by
    // that factor.
    const Stopwatch clock;
    Tightening tight;
    DP_PROF(prof::set() = solveThreads(options) - 1;
            const double sc0 = prof::cpuNow(), sw0 = prof::wallNow(); ++prof::all().solves;)
    TeamLease lease(solveThreads(options));
    Team& team = lease.team();
    DP_PROF(prof::all().team_cpu += prof::cpuNow() - sc0;)
    Solution sol = solveImpl(problem, eps2, options, tight, team);
    double check_time = 0.0;
    int rounds = 0;
    LimitCheck last;  // the check of the profile in sol
    bool checked = false;
    for (; options.final_check && hasProfile(sol.status); ++rounds) {
      const double t0 = clock.seconds();
      std::vector<double> over_hi, over_lo, over_v;
      DP_PROF(const double ck0 = prof::cpuNow();)
      const std::vector<ProfileInterval> reading = readProfile(sol);
      DP_PROF(prof::all().read_cpu += prof::cpuNow() - ck0;)
      last = checkLimitsParallel(problem, reading, team, &over_hi, &over_lo,
                                 problem.limits().velocity_max.size() != 0 ? &over_v : nullptr);
      DP_PROF(prof::all().check_main_cpu += prof::cpuNow() - ck0;)
      checked = true;
      check_time += clock.seconds() - t0;
      DP_PROF(prof::all().check_wall += clock.seconds() - t0;)
      if (last.worst() <= kCheckTarget || rounds == kMaxTightenings) break;
      if (tight.hi.empty()) {
        tight.hi.assign(over_hi.size(), 0.0);
        tight.lo.assign(over_lo.size(), 0.0);
      }
      for (size_t k = 0; k < over_hi.size(); ++k) {
        tight.hi[k] += kTightenFactor * std::max(over_hi[k], 0.0);
        tight.lo[k] += kTightenFactor * std::max(over_lo[k], 0.0);
      }
      for (size_t k = 0; k < over_v.size(); ++k) {
        if (!(over_v[k] > 0.0)) continue;
        if (tight.b_cap.empty()) tight.b_cap.assign(sol.sdot.size(), INFINITY);
        const double f = 1.0 + kTightenFactor * over_v[k];
        for (size_t i : {k, k + 1}) tight.b_cap[i] = std::min(tight.b_cap[i], sol.sdot[i] * sol.sdot[i] / (f * f));
      }
      Solution next = solveImpl(problem, eps2, options, tight, team);
      if (!hasProfile(next.status)) break;  // the tightened grid holds no path: flag the last one
      sol = std::move(next);
    }
    const double t0 = clock.seconds();
    if (checked && hasProfile(sol.status) && last.worst() <= kFeasibilityTol) {
      // the loop's last check passed (finalCheck would measure the same profile again)
      sol.details.numbers["checked_torque_violation"] = last.torque;
      sol.details.numbers["checked_velocity_violation"] = last.velocity;
    } else if (options.final_check) {
      finalCheck("dp (" + gridName(options) + ")", problem, sol,
                 "between the stages after " + std::to_string(rounds) + " tightening rounds");
    } else {
      reportExcess(problem, sol);
    }
    sol.details.numbers["tightening_rounds"] = rounds;
    sol.details.numbers["final_check_time_s"] = check_time + clock.seconds() - t0;
    sol.solve_time_s = clock.seconds();
    DP_PROF(prof::all().solve_cpu += prof::cpuNow() - sc0; prof::all().solve_wall += prof::wallNow() - sw0;)
    return sol;
  } catch (const std::bad_alloc&) {
    return failedSolution(Status::kError, "dp (" + gridName(options) + ") on " + problem.name() +
                                              ": out of memory for the grid");
  } catch (const std::system_error& e) {
    return failedSolution(Status::kError, std::string("dp: ") + e.what());
  }
}

MethodInfo dpMethodInfo() {
  MethodInfo info;
  info.name = "dp";
  info.kind = MethodKind::kDynamicProgramming;
  // Every problem and eps2 >= 0 (the grid bounds s'^2 directly); its own threads and time limit.
  info.capabilities.threads_option = "threads";
  info.capabilities.time_limit_option = "time_limit_s";
  info.summary =
      "dynamic programming on a (s, s'^2) grid with constant-s'' transitions (Shin & McKay 1986); "
      "optimal on the grid, threads inside each stage";
  const DpOptions d;
  info.options = {
      {"stages", std::to_string(d.stages), "N_s: intervals in s"},
      {"velocity_points", std::to_string(d.velocity_points),
       "N_v: points of the b = s'^2 grid per stage, from 0 to the reachable envelope"},
      {"threads", "0", "worker threads inside a stage; 0: all cores (hardware_concurrency)"},
      {"time_limit_s", "600", "wall-clock limit of one solve (status time_limit)"},
      {"cap_pass", "true", "second pass with the grid capped at twice the first pass's peak s'^2 (keeps the cheaper)"},
      {"final_check", "true",
       "flag (numerical_failure) a profile that exceeds a limit by more than 1e-6 between the stages as the "
       "evaluator reads it; false: report the excess with status acceptable"},
  };
  info.make = [](const OptionMap& options) -> std::unique_ptr<Method> {
    OptionReader r(options, "dp");
    DpOptions o;
    o.stages = r.getInt("stages", o.stages, 1, 1'000'000);
    o.velocity_points = r.getInt("velocity_points", o.velocity_points, 2, 1'000'000);
    o.threads = r.getInt("threads", o.threads, 0, 256);
    o.time_limit_s = r.getDouble("time_limit_s", o.time_limit_s, 1e-6, 1e9);
    o.cap_pass = r.getBool("cap_pass", o.cap_pass);
    o.final_check = r.getBool("final_check", o.final_check);
    r.finish();
    const std::string why = o.validate();
    if (!why.empty()) throw InputError("method 'dp': " + why);
    return std::make_unique<DpMethod>(o);
  };
  return info;
}

}  // namespace tebench
