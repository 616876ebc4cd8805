// Profiling probes of methods/dp/dp.cpp: compiled in only with -DTEBENCH_DP_PROFILE (x86-64), in a
// scratch build (cmake -DCMAKE_CXX_FLAGS=-DTEBENCH_DP_PROFILE ...); otherwise DP_PROF(...) expands
// to nothing. Per solve (separately for 1, 2 and 3+ threads), printed to stderr at exit: the CPU
// time (CLOCK_THREAD_CPUTIME_ID) of the serial phases and of each thread in the parallel ones,
// and per thread TSC time in the stage kernels, waiting for blocks, committing them and in the
// layouts, with counts of blocks, waits, steals and adoptions. A stage of a worker is "clean"
// when it computed exactly its own blocks, stole and adopted nothing and took less than 150 us
// (at the 2.1 GHz TSC of the development machine: a longer one was descheduled); the clean
// stages' per-stage figures are what the load leaves intact. Per owner of a block (and per thread
// that computed it): the kernel's time per examined transition, which shows how balanced the
// layout is whoever ran the blocks. See docs/method-dp.md.
#pragma once
#if defined(TEBENCH_DP_PROFILE) && defined(__x86_64__)
#include <x86intrin.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
namespace prof {
inline double cpuNow() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}
inline double wallNow() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }
struct Cat {
  unsigned long long kernel = 0, wait = 0, commit = 0, layout = 0, stage = 0;
  long long stages = 0, waits = 0, ensures = 0, blocks = 0;
  void add(const Cat& o) {
    kernel += o.kernel, wait += o.wait, commit += o.commit, layout += o.layout, stage += o.stage;
    stages += o.stages, waits += o.waits, ensures += o.ensures, blocks += o.blocks;
  }
};
struct alignas(64) Thread {
  Cat cur, clean, dirty;
  unsigned long long stage_t0 = 0;
  bool stage_dirty = false;
  void endStage(int q) {
    cur.stage = __rdtsc() - stage_t0;
    cur.stages = 1;
    if (stage_dirty || cur.blocks != q || cur.stage > 150 * 2100ull) dirty.add(cur); else clean.add(cur);
    cur = Cat{};
    stage_dirty = false;
    stage_t0 = __rdtsc();
  }
  unsigned long long kernel = 0, wait = 0, commit = 0, layout = 0;
  long long blocks = 0, waits = 0, steals = 0, adopted = 0, ensures = 0, discarded = 0;
  double pass_cpu = 0, pass_wall = 0, eval_cpu = 0, check_cpu = 0, start_delay = 0;
  long long runs_joined = 0, runs = 0;
};
struct All {
  Thread t[4];
  long long solves = 0, passes = 0, stages = 0;
  double team_cpu = 0, grid_cpu = 0, eval_wall = 0, lp_cpu = 0, alloc_cpu = 0, extract_cpu = 0, check_wall = 0,
         check_main_cpu = 0, solve_cpu = 0, solve_wall = 0, pass_wall = 0, read_cpu = 0;
  // Per owner of a block (whoever computed it): TSC in its bands and rows kernels, rows and
  // transitions, over the blocks that took < 100 us (longer ones were descheduled).
  unsigned long long own_bands[4] = {}, own_rows_tsc[4] = {};
  long long own_blocks[4] = {}, own_rows[4] = {}, own_trans[4] = {};
  // the same per (owner, thread that computed it), threads 0 and 1
  unsigned long long by_tsc[4][2] = {};
  long long by_trans[4][2] = {};
  void owner(int u, int th, unsigned long long bands, unsigned long long rows, int n, long long trans) {
    if (u >= 4 || bands + rows > 100 * 2100ull) return;
    own_bands[u] += bands, own_rows_tsc[u] += rows, ++own_blocks[u], own_rows[u] += n, own_trans[u] += trans;
    if (th < 2) by_tsc[u][th] += bands + rows, by_trans[u][th] += trans;
  }
  unsigned long long tsc0 = __rdtsc();
  double wall0 = wallNow();
  ~All() {
    const double ghz = (__rdtsc() - tsc0) / (wallNow() - wall0) / 1e9;
    const double S = solves > 0 ? static_cast<double>(solves) : 1.0;
    auto us = [&](double s) { return 1e6 * s / S; };
    auto cy = [&](unsigned long long c) { return 1e-3 * c / ghz / S; };
    if (solves == 0) return;
    std::fprintf(stderr, "dp profile: %lld solves, %lld passes, %lld stages (per solve below, us)\n", solves, passes,
                 stages);
    std::fprintf(stderr, "  solve: wall %.0f cpu(main) %.0f | team start cpu %.1f | grid cpu %.0f (eval wall %.0f, "
                 "LP %.0f) | alloc %.1f | extract %.1f | check wall %.0f (readProfile %.0f, main cpu %.0f) | passes wall %.0f\n",
                 us(solve_wall), us(solve_cpu), us(team_cpu), us(grid_cpu), us(eval_wall), us(lp_cpu), us(alloc_cpu),
                 us(extract_cpu), us(check_wall), us(read_cpu), us(check_main_cpu), us(pass_wall));
    for (int u = 0; u < 4; ++u)
      if (own_blocks[u] > 0)
        std::fprintf(stderr, "  owner %d: per stage: bands %.0f ns, rows %.0f ns, rows %.1f, transitions %.0f "
                     "(ns per transition %.3f, blocks %lld)\n", u, 1e3 * cy(own_bands[u]) / (stages / S),
                     1e3 * cy(own_rows_tsc[u]) / (stages / S), own_rows[u] / (double)stages,
                     own_trans[u] / (double)stages, (double)own_rows_tsc[u] / ghz / own_trans[u], own_blocks[u]);
    for (int u = 0; u < 4; ++u)
      for (int th = 0; th < 2; ++th)
        if (by_trans[u][th] > 0)
          std::fprintf(stderr, "  owner %d by thread %d: %.1f%% of its transitions, ns per transition (bands + rows) "
                       "%.3f\n",
                       u, th, 100.0 * by_trans[u][th] / own_trans[u], (double)by_tsc[u][th] / ghz / by_trans[u][th]);
    for (int i = 0; i < 4; ++i) {
      const Thread& x = t[i];
      if (x.runs == 0 && x.pass_cpu == 0) continue;
      std::fprintf(stderr, "  thread %d: pass cpu %.0f wall %.0f | kernel %.0f wait %.0f commit %.0f layout %.0f | "
                   "eval cpu %.0f check cpu %.0f | blocks %.0f waits %.0f ensures %.0f steals %.1f adopted %.1f "
                   "discarded %.1f | runs joined %lld/%lld, start delay %.1f us/run\n",
                   i, us(x.pass_cpu), us(x.pass_wall), cy(x.kernel), cy(x.wait), cy(x.commit), cy(x.layout),
                   us(x.eval_cpu), us(x.check_cpu), x.blocks / S, x.waits / S, x.ensures / S, x.steals / S,
                   x.adopted / S, x.discarded / S, x.runs_joined, x.runs,
                   x.runs_joined ? 1e6 * x.start_delay / x.runs_joined : 0.0);
      auto cat = [&](const char* name, const Cat& c) {
        const double n = c.stages > 0 ? static_cast<double>(c.stages) : 1.0;
        auto ns = [&](unsigned long long v) { return v / ghz / n; };
        std::fprintf(stderr, "    %s stages %lld (%.1f%%): per stage ns: total %.0f kernel %.0f wait %.0f commit %.0f "
                     "layout %.0f other %.0f | per stage: blocks %.2f ensures %.2f waits %.3f\n", name, c.stages,
                     100.0 * c.stages / std::max(1.0, static_cast<double>(x.clean.stages + x.dirty.stages)), ns(c.stage),
                     ns(c.kernel), ns(c.wait), ns(c.commit), ns(c.layout),
                     ns(c.stage - c.kernel - c.wait - c.commit - c.layout), c.blocks / n, c.ensures / n, c.waits / n);
      };
      const Cat& clean = x.clean;
      const Cat& dirty = x.dirty;
      cat("clean", clean);
      cat("dirty", dirty);
    }
  }
};
inline int& set() {
  static int s = 0;
  return s;
}
inline All& all() {
  static All a[3];
  return a[std::min(set(), 2)];
}
}  // namespace prof
#pragma GCC diagnostic pop
#define DP_PROF(...) __VA_ARGS__
#else
#define DP_PROF(...)
#endif
