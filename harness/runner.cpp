#include "harness/runner.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstring>
#include <deque>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <ostream>
#include <set>
#include <sstream>
#include <thread>

#include "harness/metrics_table.h"
#include "harness/provenance.h"
#include "harness/record.h"
#include "harness/reference.h"
#include "harness/report.h"
#include "harness/results.h"
#include "problems/input_error.h"
#include "problems/problem_file.h"

namespace tebench {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Samples of the maximum-velocity curve written for the phase-plane figure.
constexpr int kMvcPoints = 400;
// Share of the harness's per-case limit given to a method's own time_limit_s option.
constexpr double kOwnTimeLimitShare = 0.9;
// Kept from a worker's stderr for the message of a crashed case.
constexpr size_t kStderrTail = 600;
// Finished cases are written to results.json and results.csv (writeDue): the first at once, then
// whenever kWriteCostFactor times the last write's duration has passed, and at least every
// kWriteInterval_s (and at the end). The parent then spends at most ~1/kWriteCostFactor of its
// time writing, and a small run is written case by case; a kill -9 loses at most the cases of the
// last interval, which a resume runs again.
constexpr double kWriteInterval_s = 1.0;
constexpr double kWriteCostFactor = 20.0;

struct Case {
  size_t problem, method;
  double eps2;
  std::string key;
  OptionMap options;  // effective (threads=1 added when several workers run)
  int shard = 0;      // 1..N when the run is sharded
};

struct Job {
  std::vector<size_t> cases;  // indices into the plan, in eps2 order
  bool retry = false;         // a single case re-run after its job failed
};

struct Worker {
  pid_t pid = -1;
  int out_fd = -1, err_fd = -1;
  Job job;
  std::string out_buf, err_buf;
  std::vector<bool> received;
  double deadline = 0.0;
  bool killed_for_time = false;
};

// The signal that asked the run to stop (SIGINT, SIGTERM, SIGHUP), 0 while none did.
volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void onStopSignal(int sig) { g_stop_signal = sig; }

// Handlers for the stop signals while a run lives; the previous ones come back at its end.
class StopSignals {
 public:
  StopSignals() {
    g_stop_signal = 0;
    struct sigaction sa {};
    sa.sa_handler = onStopSignal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;  // no SA_RESTART: poll() returns at once with EINTR
    for (size_t i = 0; i < kSignals.size(); ++i) ::sigaction(kSignals[i], &sa, &old_[i]);
    // A file-size limit (ulimit -f) makes write() fail with EFBIG, reported like a full disk,
    // instead of killing the run with SIGXFSZ.
    struct sigaction ignore {};
    ignore.sa_handler = SIG_IGN;
    sigemptyset(&ignore.sa_mask);
    ::sigaction(SIGXFSZ, &ignore, &old_xfsz_);
  }
  ~StopSignals() {
    for (size_t i = 0; i < kSignals.size(); ++i) ::sigaction(kSignals[i], &old_[i], nullptr);
    ::sigaction(SIGXFSZ, &old_xfsz_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  static constexpr std::array<int, 3> kSignals = {SIGINT, SIGTERM, SIGHUP};
  std::array<struct sigaction, 3> old_{};
  struct sigaction old_xfsz_ {};
};

bool harnessFailure(const std::string& status) { return status == "crashed" || status == "timeout"; }

// "name.tmp.<digits>": a temporary of writeFileAtomic left by a process killed between its write
// and its rename.
bool isLeftoverTemporary(const std::string& name) {
  const size_t at = name.rfind(".tmp.");
  return at != std::string::npos && at > 0 && at + 5 < name.size() &&
         name.find_first_not_of("0123456789", at + 5) == std::string::npos;
}

std::string hostName() {
  char host[256] = "";
  if (::gethostname(host, sizeof host - 1) != 0) return "";
  return host;
}

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

std::string optionsText(const OptionMap& o) {
  std::string s;
  for (const auto& [k, v] : o) s += (s.empty() ? "" : ";") + k + "=" + v;
  return s;
}

std::string clock(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = std::lround(seconds);
  std::ostringstream os;
  os << s / 60 << ":" << std::setw(2) << std::setfill('0') << s % 60;
  return os.str();
}

std::string signalName(int sig) {
  const char* d = ::strsignal(sig);
  return "signal " + std::to_string(sig) + (d ? std::string(" (") + d + ")" : "");
}

std::string tail(const std::string& s) {
  std::string t = s.size() > kStderrTail ? "..." + s.substr(s.size() - kStderrTail) : s;
  for (char& c : t)
    if (c == '\n' || c == '\r') c = ' ';
  while (!t.empty() && t.back() == ' ') t.pop_back();
  return t;
}

class Runner {
 public:
  Runner(const Sweep& sw, const RunOptions& opt, const ShardSpec& shard, std::ostream& out)
      : sw_(sw), opt_(opt), shard_(shard), out_(out) {
    jobs_ = opt.jobs > 0 ? opt.jobs : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    dir_ = (fs::path(opt.output_root) / runFolderName(sw.name, shard)).string();
    tty_ = ::isatty(STDOUT_FILENO) == 1;
    exe_ = selfExecutable();
  }

  int run() {
    plan();
    fs::create_directories(dir_);
    // Two runs on one folder would both run every case and overwrite each other's results.
    const RunFolderLock lock(dir_, opt_.command_line);
    loadPrevious();  // may refuse the run: nothing is written before
    fs::create_directories(fs::path(dir_) / "profiles");
    removeLeftoverTemporaries();
    const StopSignals signals;
    try {
      return runLocked();
    } catch (const InputError& e) {
      // A results or profile file could not be written (full disk, read-only folder): stop at
      // once. Every file was replaced whole or not at all, so the previous versions are intact.
      stopWorkers();
      throw InputError(std::string(e.what()) +
                       "; the run stopped, the files written before are intact: fix the cause and run the same "
                       "command again to resume");
    } catch (...) {
      stopWorkers();
      throw;
    }
  }

 private:
  int runLocked() {
    // Rewritten at once: after a kill between the two renames results.csv may lag one case behind
    // results.json; this repairs it before any case runs.
    writeAll();
    loadStoredReferences();
    writeProvenance(false);
    writeProblemCurves();
    std::deque<Job> queue = pendingJobs();
    size_t pending = 0;
    for (const auto& j : queue) pending += j.cases.size();
    out_ << "tebench run: sweep '" << sw_.name << "'";
    if (shard_.count > 0)
      out_ << ", shard " << shard_.index << " of " << shard_.count << " (" << sweep_cases_.size() << " cases in all)";
    out_ << ": " << plan_.size() << " cases (" << sw_.problems.size() << " problems x " << sw_.methods.size()
         << " methods x eps2), " << plan_.size() - pending
         << " already done with the same inputs, " << pending << " to run on " << jobs_ << " worker(s); results in "
         << dir_ << "\n";
    for (const auto& s : sw_.skipped) out_ << "  skipped method " << s << "\n";
    for (const auto& n : notes_) out_ << "  note: " << n << "\n";
    out_.flush();
    total_ = pending;
    start_ = now();
    load_start_ = loadAverage();
    std::vector<Worker>& running = running_;
    while ((!queue.empty() || !running.empty()) && g_stop_signal == 0) {
      while (static_cast<int>(running.size()) < jobs_ && !queue.empty() && g_stop_signal == 0) {
        running.push_back(spawn(queue.front()));
        queue.pop_front();
      }
      pollWorkers(running, queue);
      progress(false);
      // Cases finished since the last write are written within kWriteInterval_s even while the
      // remaining workers run on (pollWorkers returns at least twice a second).
      if (writeDue()) writeAll();
    }
    if (g_stop_signal != 0) return interrupted(static_cast<int>(g_stop_signal));
    progress(true);
    writeAll();
    writeProvenance(true);
    removeStaleProfiles();
    if (opt_.figures) {
      try {
        const std::string note = writeFiguresAndReport(dir_, out_);
        if (!note.empty()) out_ << note << "\n";
      } catch (const std::exception& e) {
        out_ << "tebench run: report/figures failed: " << e.what() << "\n";
      }
    }
    out_ << "tebench run: done: " << done_ << " case(s) run, " << failures_ << " not solved; " << dir_
         << "/results.csv\n";
    return 0;
  }

  // Stopped by a signal: the workers are killed, the cases they had not finished stay pending (a
  // worker dying of the same Ctrl-C is no crash), the files hold every finished case.
  int interrupted(int sig) {
    stopWorkers();
    if (tty_) out_ << "\n";
    notes_.push_back("interrupted by " + signalName(sig) + " after " + std::to_string(done_) + " of " +
                     std::to_string(total_) + " case(s)");
    writeAll();
    writeProvenance(false);
    out_ << "tebench run: interrupted by " << signalName(sig) << ": " << done_ << " of " << total_
         << " case(s) finished and kept in " << dir_ << "/results.json; run the same command again to resume\n";
    out_.flush();
    return 128 + sig;
  }

  // Kills the running workers (ours, by pid) and reaps them: none outlives the run.
  void stopWorkers() {
    for (Worker& w : running_) {
      if (w.pid > 0) ::kill(w.pid, SIGKILL);
      for (int* fd : {&w.out_fd, &w.err_fd})
        if (*fd >= 0) {
          ::close(*fd);
          *fd = -1;
        }
    }
    for (Worker& w : running_) {
      int status = 0;
      while (w.pid > 0 && ::waitpid(w.pid, &status, 0) < 0 && errno == EINTR) {
      }
      w.pid = -1;
    }
    running_.clear();
  }

  // Temporaries of a run killed between a write and its rename (this folder is locked: no other
  // process writes here now).
  void removeLeftoverTemporaries() {
    size_t n = 0;
    std::error_code ec;
    for (const fs::path& d : {fs::path(dir_), fs::path(dir_) / "profiles"})
      for (const auto& e : fs::directory_iterator(d, ec))
        if (e.is_regular_file(ec) && isLeftoverTemporary(e.path().filename().string()) && fs::remove(e.path(), ec))
          ++n;
    if (n > 0) notes_.push_back("removed " + std::to_string(n) + " temporary file(s) left by an interrupted run");
  }

  void plan() {
    std::vector<std::string> job_names;
    std::vector<size_t> job_cases;
    std::vector<Case> all;
    for (size_t p = 0; p < sw_.problems.size(); ++p) {
      // A value listed twice (in the problem file's own list) is one case: two would share a key.
      std::vector<double> eps2;
      for (double e : sw_.problems[p].eps2) {
        if (std::find(eps2.begin(), eps2.end(), e) == eps2.end())
          eps2.push_back(e);
        else
          notes_.push_back("problem '" + sw_.problems[p].name + "': eps2 " + exactNumber(e) +
                           " is listed more than once; it is run once");
      }
      for (size_t m = 0; m < sw_.methods.size(); ++m) {
        const SweepMethod& meth = sw_.methods[m];
        OptionMap eff = meth.options;
        // Methods with threads of their own share the cores with the other workers.
        if (jobs_ > 1 && !meth.threads_option.empty() && !eff.count(meth.threads_option))
          eff[meth.threads_option] = "1";
        // Methods with a time limit of their own stop a little before the harness would kill them,
        // and report status time_limit with their message.
        if (!meth.time_limit_option.empty() && !eff.count(meth.time_limit_option))
          eff[meth.time_limit_option] = exactNumber(kOwnTimeLimitShare * sw_.time_limit_s);
        job_names.push_back(sw_.problems[p].name + "\n" + meth.label);
        job_cases.push_back(eps2.size());
        for (double e : eps2) {
          Case c{p, m, e, "", eff, static_cast<int>(job_names.size())};  // the job's number for now
          // The label is part of the key: two entries whose effective options coincide are two cases.
          json in = {{"problem_hash", sw_.problems[p].content_hash},
                     {"problem", sw_.problems[p].spec},
                     {"method", meth.method},
                     {"label", meth.label},
                     {"options", eff},
                     {"eps2", exactNumber(e)},
                     {"eval_intervals", sw_.eval_intervals},
                     {"profile_points", sw_.profile_points},
                     {"binary", binaryHash()}};
          // Only a tracking sweep has the key: the keys of runs without it are unchanged.
          if (!sw_.tracking.empty()) in["tracking"] = sw_.tracking;
          if (sw_.trajectory_rate_hz > 0.0)
            in["trajectories"] = {exactNumber(sw_.trajectory_rate_hz), sw_.trajectory_format};
          c.key = fnv1aHex(in.dump());
          all.push_back(std::move(c));
        }
      }
    }
    std::set<std::string> keys;
    for (const Case& c : all)
      if (!keys.insert(c.key).second) throw std::logic_error("two cases of the plan share the key " + c.key);
    const std::vector<int> shard_of = shardAssignment(job_names, job_cases, std::max(1, shard_.count));
    for (Case& c : all) {
      c.shard = shard_of[static_cast<size_t>(c.shard - 1)];
      sweep_cases_.push_back({sw_.problems[c.problem].name, sw_.methods[c.method].label, c.eps2, c.shard});
      if (shard_.count == 0 || c.shard == shard_.index) plan_.push_back(std::move(c));
    }
  }

  // The stored reference beside each problem file (harness/reference.h), when it was made from
  // the same problem file content; the ones used go to references.json for the report.
  void loadStoredReferences() {
    json used = json::array();
    for (const SweepProblem& p : sw_.problems) {
      const std::string file = referenceFileFor(problemFileOf(p.spec));
      if (!fs::exists(file)) continue;
      try {
        ReferenceSet r = loadReferences(file);
        if (r.problem_hash != p.content_hash) {
          out_ << "tebench run: ignoring " << file << ": made for another version of problem '" << p.name
               << "' (regenerate: " << r.command << ")\n";
          continue;
        }
        used.push_back(toJson(r));
        references_[p.name] = std::move(r);
      } catch (const InputError& e) {
        out_ << "tebench run: ignoring the stored reference: " << e.what() << "\n";
      }
    }
    writeFileAtomic((fs::path(dir_) / "references.json").string(), used.dump(1) + "\n");
  }

  // The records of the folder's previous run: those of planned cases with the same key are reused
  // (with --retry-failed not the crashed and timed-out ones; with --force none). Records of cases
  // outside this sweep (another problem, label or eps2) would be lost by the rewrite: refused,
  // naming them, unless --drop-other-cases.
  void loadPrevious() {
    if (!fs::exists(fs::path(dir_) / "results.json")) return;
    std::vector<json> old;
    try {
      old = readResults(dir_);
    } catch (const InputError& e) {
      out_ << "tebench run: ignoring previous results: " << e.what() << "\n";
      return;
    }
    std::set<std::string> planned;
    for (const auto& c : plan_)
      planned.insert(identity(sw_.problems[c.problem].name, sw_.methods[c.method].label, c.eps2));
    std::vector<std::string> other;
    for (const json& r : old) {
      if (!planned.count(identity(r.value("problem", ""), r.value("method", ""), r["eps2"].get<double>())))
        other.push_back(caseName(r));
      if (r.contains("key") && r["key"].is_string()) previous_[r["key"].get<std::string>()] = r;
    }
    if (!other.empty() && !opt_.drop_other_cases) {
      std::string list;
      for (size_t i = 0; i < other.size() && i < 5; ++i) list += (i ? "; " : "") + other[i];
      if (other.size() > 5) list += "; ...";
      throw InputError(dir_ + "/results.json holds " + std::to_string(other.size()) + " case(s) that are not in " +
                       (sw_.file.empty() ? std::string("this sweep") : sw_.file) + " (" + list +
                       "): this run would drop their records and profiles. Run the whole sweep again, use another "
                       "--output, or pass --drop-other-cases to discard them");
    }
    if (!other.empty()) notes_.push_back("dropped the records of " + std::to_string(other.size()) +
                                         " case(s) not in this sweep (--drop-other-cases)");
    if (opt_.force) return;
    size_t kept_failures = 0;
    for (const auto& c : plan_) {
      auto it = previous_.find(c.key);
      if (it == previous_.end()) continue;
      if (harnessFailure(it->second.value("status", ""))) {
        if (opt_.retry_failed) continue;
        ++kept_failures;
      }
      records_[c.key] = it->second;
    }
    if (kept_failures > 0)
      notes_.push_back(std::to_string(kept_failures) +
                       " case(s) recorded crashed or timeout are kept as done; --retry-failed re-runs them");
  }

  static std::string identity(const std::string& problem, const std::string& label, double eps2) {
    return problem + "\n" + label + "\n" + exactNumber(eps2);
  }

  std::deque<Job> pendingJobs() {
    std::deque<Job> q;
    std::map<std::pair<size_t, size_t>, Job> by_pm;
    std::vector<std::pair<size_t, size_t>> order;
    for (size_t i = 0; i < plan_.size(); ++i) {
      if (records_.count(plan_[i].key)) continue;
      const auto pm = std::make_pair(plan_[i].problem, plan_[i].method);
      if (!by_pm.count(pm)) order.push_back(pm);
      by_pm[pm].cases.push_back(i);
    }
    for (const auto& pm : order) q.push_back(by_pm[pm]);
    return q;
  }

  Worker spawn(const Job& job) {
    const Case& c0 = plan_[job.cases.front()];
    const SweepProblem& prob = sw_.problems[c0.problem];
    const SweepMethod& meth = sw_.methods[c0.method];
    std::vector<std::string> args = {exe_,
                                     "solve",
                                     "--problem",
                                     prob.spec,
                                     "--method",
                                     meth.method,
                                     "--json",
                                     "--eval-intervals",
                                     std::to_string(sw_.eval_intervals)};
    if (sw_.profile_points > 0) {
      args.push_back("--profile-points");
      args.push_back(std::to_string(sw_.profile_points));
    }
    if (!sw_.tracking.empty()) {
      args.push_back("--track");
      args.push_back(sw_.tracking);
    }
    if (sw_.trajectory_rate_hz > 0.0) {  // a name of its own per worker; store() moves each case's file
      args.push_back("--trajectory");
      args.push_back((fs::path(dir_) / "profiles" / (".trajectory-" + std::to_string(++spawned_) + "." +
                                                     sw_.trajectory_format)).string());
      args.push_back("--rate");
      args.push_back(exactNumber(sw_.trajectory_rate_hz));
    }
    std::string eps;
    for (size_t i : job.cases) {
      if (!eps.empty()) eps += ',';
      eps += exactNumber(plan_[i].eps2);
    }
    args.push_back("--eps2");
    args.push_back(eps);
    for (const auto& [k, v] : c0.options) {
      args.push_back("-o");
      args.push_back(k + "=" + v);
    }
    int out_pipe[2], err_pipe[2];
    if (::pipe(out_pipe) != 0 || ::pipe(err_pipe) != 0)
      throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
    const pid_t parent = ::getpid();
    const pid_t pid = ::fork();
    if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
    if (pid == 0) {
      // A worker dies with the run, however the run ends (kill -9 too): no orphan computes on.
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (::getppid() != parent) ::_exit(127);
      ::dup2(out_pipe[1], STDOUT_FILENO);
      ::dup2(err_pipe[1], STDERR_FILENO);
      const int devnull = ::open("/dev/null", O_RDONLY);
      if (devnull >= 0) ::dup2(devnull, STDIN_FILENO);
      ::close(out_pipe[0]);
      ::close(err_pipe[0]);
      ::close(out_pipe[1]);
      ::close(err_pipe[1]);
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(exe_.c_str(), argv.data());
      const char msg[] = "tebench run: exec of the worker failed\n";
      [[maybe_unused]] auto ignored = ::write(STDERR_FILENO, msg, sizeof msg - 1);
      ::_exit(127);
    }
    ::close(out_pipe[1]);
    ::close(err_pipe[1]);
    Worker w;
    w.pid = pid;
    w.out_fd = out_pipe[0];
    w.err_fd = err_pipe[0];
    w.job = job;
    w.received.assign(job.cases.size(), false);
    // Records of a warm-started sweep come when the whole job is done: its budget is the
    // per-case limit times the number of cases.
    w.deadline = now() + sw_.time_limit_s * static_cast<double>(job.cases.size());
    return w;
  }

  void pollWorkers(std::vector<Worker>& running, std::deque<Job>& queue) {
    std::vector<pollfd> fds;
    for (const auto& w : running) {
      if (w.out_fd >= 0) fds.push_back({w.out_fd, POLLIN, 0});
      if (w.err_fd >= 0) fds.push_back({w.err_fd, POLLIN, 0});
    }
    double wait = 0.5;
    for (const auto& w : running) wait = std::min(wait, std::max(0.0, w.deadline - now()));
    if (!fds.empty()) ::poll(fds.data(), fds.size(), static_cast<int>(wait * 1000.0) + 1);
    char buf[65536];
    for (auto& w : running) {
      for (int* fd : {&w.out_fd, &w.err_fd}) {
        if (*fd < 0) continue;
        pollfd p{*fd, POLLIN, 0};
        if (::poll(&p, 1, 0) <= 0) continue;
        const ssize_t n = ::read(*fd, buf, sizeof buf);
        if (n > 0) {
          (fd == &w.out_fd ? w.out_buf : w.err_buf).append(buf, static_cast<size_t>(n));
        } else if (n == 0 || (errno != EINTR && errno != EAGAIN)) {
          ::close(*fd);
          *fd = -1;
        }
      }
      if (w.err_buf.size() > 4 * kStderrTail) w.err_buf.erase(0, w.err_buf.size() - 2 * kStderrTail);
      size_t nl;
      while ((nl = w.out_buf.find('\n')) != std::string::npos) {
        const std::string line = w.out_buf.substr(0, nl);
        w.out_buf.erase(0, nl + 1);
        handleLine(w, line);
      }
      if (!w.killed_for_time && w.pid > 0 && now() > w.deadline) {
        ::kill(w.pid, SIGKILL);  // our own child, by its pid
        w.killed_for_time = true;
      }
    }
    for (auto it = running.begin(); it != running.end();) {
      if (it->out_fd < 0 && it->err_fd < 0) {
        finish(*it, queue);
        it = running.erase(it);
      } else {
        ++it;
      }
    }
  }

  void handleLine(Worker& w, const std::string& line) {
    // A method may print to stdout itself (a solver banner): the record is the JSON object that
    // starts at the first '{' of its line; anything else is ignored.
    const size_t brace = line.find('{');
    if (brace == std::string::npos) return;
    json rec;
    try {
      rec = json::parse(line.substr(brace));
    } catch (const json::parse_error&) {
      return;
    }
    if (!rec.is_object() || !rec.contains("eps2") || !rec["eps2"].is_number()) return;
    const double e = rec["eps2"].get<double>();
    for (size_t k = 0; k < w.job.cases.size(); ++k) {
      if (w.received[k] || plan_[w.job.cases[k]].eps2 != e) continue;
      w.received[k] = true;
      store(plan_[w.job.cases[k]], std::move(rec));
      return;
    }
  }

  void finish(Worker& w, std::deque<Job>& queue) {
    // Both pipes are closed; the worker has normally exited. One that closed them and lives on is
    // still subject to its deadline.
    int status = 0;
    for (;;) {
      const pid_t r = ::waitpid(w.pid, &status, WNOHANG);
      if (r == w.pid || (r < 0 && errno != EINTR)) break;
      if (!w.killed_for_time && (now() > w.deadline || g_stop_signal != 0)) {
        ::kill(w.pid, SIGKILL);
        w.killed_for_time = true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    w.pid = -1;  // reaped: never signalled again (stopWorkers)
    std::string why;
    if (w.killed_for_time) {
      std::ostringstream os;
      os << "time limit " << sw_.time_limit_s * static_cast<double>(w.job.cases.size()) << " s exceeded; worker killed";
      why = os.str();
    } else if (WIFSIGNALED(status)) {
      why = "worker died of " + signalName(WTERMSIG(status));
    } else if (WIFEXITED(status) && WEXITSTATUS(status) != 0 && WEXITSTATUS(status) != 3) {
      why = "worker exited with code " + std::to_string(WEXITSTATUS(status));
    } else {
      why = "worker ended without a record for this case";
    }
    // A worker that died of the signal stopping the run did not crash: its cases stay pending.
    if (g_stop_signal != 0) return;
    const std::string err = tail(w.err_buf);
    std::vector<size_t> missing;
    for (size_t k = 0; k < w.job.cases.size(); ++k)
      if (!w.received[k]) missing.push_back(w.job.cases[k]);
    if (missing.empty()) return;
    if (w.job.cases.size() > 1) {
      // Re-run the unfinished cases one per process, so that one bad case cannot take the others.
      for (auto it = missing.rbegin(); it != missing.rend(); ++it) queue.push_front(Job{{*it}, true});
      return;
    }
    const Case& c = plan_[missing.front()];
    json rec = {{"problem", sw_.problems[c.problem].name},
                {"method", sw_.methods[c.method].method},
                {"eps2", c.eps2},
                {"status", w.killed_for_time ? "timeout" : "crashed"},
                {"message", why + (err.empty() ? "" : "; stderr: " + err)}};
    store(c, std::move(rec));
  }

  void store(const Case& c, json rec) {
    const SweepMethod& meth = sw_.methods[c.method];
    rec["problem"] = sw_.problems[c.problem].name;
    rec["method_name"] = meth.method;
    rec["method"] = meth.label;
    rec["method_family"] = meth.family;
    rec["options"] = optionsText(c.options);
    OptionMap settings = meth.defaults;  // what the method ran with: its defaults, overridden
    for (const auto& [k, v] : c.options) settings[k] = v;
    rec["settings"] = optionsText(settings);
    rec["eval_intervals"] = sw_.eval_intervals;
    rec["key"] = c.key;
    // A crashed or timed-out case has no values: null (integers -1), as a method that reports none.
    for (const ResultColumn& col : resultColumns())
      if (col.value != nullptr && !rec.contains(col.name)) rec[col.name] = col.integer ? json(-1) : json();
    if (!rec.contains("details")) rec["details"] = json::object();
    if (rec.contains("profile")) {
      const std::string rel = "profiles/" + caseSlug(rec) + ".json";
      json prof = rec["profile"];
      prof["problem"] = rec["problem"];
      prof["method"] = rec["method"];
      prof["eps2"] = rec["eps2"];
      writeFileAtomic((fs::path(dir_) / rel).string(), prof.dump() + "\n");
      rec.erase("profile");
      rec["profile_file"] = rel;
    } else {
      rec["profile_file"] = nullptr;
    }
    if (sw_.trajectory_rate_hz > 0.0) keepTrajectory(rec);
    const std::string status = rec["status"].get<std::string>();
    ++done_;
    if (!isSuccess(status) && status != "not_applicable") {
      ++failures_;
      if (tty_) out_ << "\r\033[K  " << caseName(rec) << ": " << status << " (" << rec.value("message", "") << ")\n";
    }
    if (!tty_) {
      out_ << "[" << done_ << "/" << total_ << "] " << caseName(rec) << ": " << status;
      if (rec["cost"].is_number()) out_ << ", cost " << exactNumber(rec["cost"].get<double>());
      if (rec["solve_time_s"].is_number())
        out_ << ", " << std::setprecision(3) << rec["solve_time_s"].get<double>() << " s";
      if (!isSuccess(status) && status != "not_applicable") out_ << " (" << rec.value("message", "") << ")";
      out_ << "\n";
      out_.flush();
    }
    records_[c.key] = std::move(rec);
    // Rewriting both files whole after every case made the parent's cost grow with the square of
    // the cases (about 10 s of CPU for the 378 cases of the default sweep, taken from the workers'
    // two cores): writeDue, and at the end (runLocked, interrupted).
    unwritten_ = true;
    if (writeDue()) writeAll();
  }

  bool writeDue() const {
    if (!unwritten_) return false;
    if (done_at_write_ == 0) return true;  // this run's first finished case
    return now() - last_write_ >= std::min(kWriteInterval_s, kWriteCostFactor * last_write_cost_);
  }

  // The trajectory the worker wrote (solve --trajectory) goes beside the profile when the case is
  // solved and feasible for the sweep's tolerance; any other case's is removed.
  void keepTrajectory(json& rec) {
    const std::string written = rec.value("trajectory_file", "");
    rec.erase("trajectory_note");
    rec["trajectory_file"] = nullptr;
    if (written.empty()) return;
    const json feasible = feasibleFlag(rec, sw_.feasibility_tolerance);
    std::error_code ec;
    if (isSuccess(rec["status"].get<std::string>()) && feasible.is_boolean() && feasible.get<bool>()) {
      const std::string rel = "profiles/" + caseSlug(rec) + ".trajectory." + sw_.trajectory_format;
      fs::rename(written, fs::path(dir_) / rel, ec);
      if (!ec) rec["trajectory_file"] = rel;
    } else {
      fs::remove(written, ec);
    }
  }

  void writeAll() {
    const double t0 = now();
    // Set on every way out (a failed write throws and stops the run).
    struct Stamp {
      Runner& r;
      double t0;
      ~Stamp() {
        r.last_write_ = now();
        r.last_write_cost_ = r.last_write_ - t0;
      }
    } stamp{*this, t0};
    unwritten_ = false;
    done_at_write_ = done_;
    std::vector<json> recs;
    for (const auto& c : plan_) {
      auto it = records_.find(c.key);
      if (it != records_.end()) recs.push_back(it->second);
    }
    markFeasible(recs, sw_.feasibility_tolerance);  // also for records reused from a run with another tolerance
    computeGaps(recs);
    computeReferenceErrors(recs, references_);
    writeResults(dir_, recs);
  }

  void progress(bool final) {
    if (!tty_) return;
    const double el = now() - start_;
    const double rem = done_ > 0 ? el / static_cast<double>(done_) * static_cast<double>(total_ - done_) : NAN;
    out_ << "\r  " << done_ << "/" << total_ << " cases, " << failures_ << " not solved, elapsed " << clock(el)
         << ", remaining ~" << (done_ > 0 ? clock(rem) : std::string("?")) << "   ";
    if (final) out_ << "\n";
    out_.flush();
  }

  // Profiles of cases that are no longer in the sweep (or no longer have a profile) would feed the
  // figures with stale data: remove them.
  void removeStaleProfiles() {
    std::set<std::string> keep;
    for (const auto& c : plan_) {
      auto it = records_.find(c.key);
      if (it != records_.end() && it->second.contains("profile_file") && it->second["profile_file"].is_string())
        keep.insert((fs::path(dir_) / it->second["profile_file"].get<std::string>()).filename().string());
      if (it != records_.end() && it->second.contains("trajectory_file") && it->second["trajectory_file"].is_string())
        keep.insert(fs::path(it->second["trajectory_file"].get<std::string>()).filename().string());
    }
    for (const auto& sp : sw_.problems) keep.insert("mvc__" + fileSafe(sp.name) + ".json");
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(fs::path(dir_) / "profiles", ec)) {
      const bool ours = e.path().extension() == ".json" || e.path().extension() == ".csv";  // .csv: trajectories
      if (ours && !keep.count(e.path().filename().string())) fs::remove(e.path(), ec);
    }
  }

  // For the figures: each problem's maximum-velocity curve and torque limits.
  void writeProblemCurves() {
    for (const auto& sp : sw_.problems) {
      const PathProblem prob = loadProblem(sp.spec);
      json j;
      j["problem"] = prob.name();
      j["length"] = prob.length();
      j["tau_min"] = std::vector<double>(prob.limits().tau_min.data(), prob.limits().tau_min.data() + prob.dof());
      j["tau_max"] = std::vector<double>(prob.limits().tau_max.data(), prob.limits().tau_max.data() + prob.dof());
      // Units for the figures' axes: of s, and of each joint's torque (a force on a prismatic joint).
      j["s_unit"] = prob.path().parameterUnit();
      json tu = json::array();
      for (int i = 0; i < prob.dof(); ++i) tu.push_back(prob.robot().jointUnit(i) == "m" ? "N" : "N·m");
      j["torque_units"] = tu;
      json s = json::array(), v = json::array();
      PathPoint p(prob.dof());
      PathWorkspace ws(prob.dof());
      for (int k = 0; k <= kMvcPoints; ++k) {
        const double sk = prob.length() * k / kMvcPoints;
        prob.evaluateValues(sk, p, ws);
        const double b = prob.mvcSquared(p);
        s.push_back(sk);
        v.push_back(std::isfinite(b) ? json(std::sqrt(b)) : json());
      }
      j["s"] = s;
      j["sdot_max"] = v;
      writeFileAtomic((fs::path(dir_) / "profiles" / ("mvc__" + fileSafe(prob.name()) + ".json")).string(),
                      j.dump() + "\n");
    }
  }

  void writeProvenance(bool complete) {
    json p = collectProvenance();
    p["sweep_file"] = sw_.file;
    p["sweep_name"] = sw_.name;
    p["sweep"] = sw_.text;
    p["command_line"] = opt_.command_line;
    p["workers"] = jobs_;
    p["feasibility_tolerance"] = sw_.feasibility_tolerance;
    p["complete"] = complete;
    p["elapsed_s"] = complete ? now() - start_ : 0.0;  // wall clock of this invocation's cases
    p["load_average_start"] = load_start_;
    p["load_average_end"] = loadAverage();
    p["cases_planned"] = plan_.size();
    p["cases_run_this_time"] = done_;
    p["cases_reused"] = complete ? plan_.size() - done_ : 0;
    p["skipped_methods"] = sw_.skipped;
    p["notes"] = notes_;
    p["host"] = hostName();
    if (shard_.count > 0) {
      // What `tebench merge` checks the shards against: every case of the sweep with its shard,
      // and the problem files' content.
      json hashes = json::object();
      for (const auto& sp : sw_.problems) hashes[sp.name] = sp.content_hash;
      p["shard"] = {{"index", shard_.index},
                    {"count", shard_.count},
                    {"problem_hashes", hashes},
                    {"sweep_cases", sweep_cases_}};
    }
    json methods = json::array();
    for (const auto& m : sw_.methods)
      methods.push_back({{"label", m.label}, {"method", m.method}, {"options", m.options}});
    p["methods"] = methods;
    writeFileAtomic((fs::path(dir_) / "provenance.json").string(), p.dump(2) + "\n");
  }

  const Sweep& sw_;
  const RunOptions& opt_;
  const ShardSpec shard_;
  std::ostream& out_;
  int jobs_ = 1;
  int spawned_ = 0;  // workers started (names their trajectory files)
  std::string dir_, exe_;
  bool tty_ = false;
  std::vector<Case> plan_;  // this run's cases (a shard's only)
  json sweep_cases_ = json::array();  // every case of the sweep: [problem, label, eps2, shard]
  std::vector<std::string> notes_;
  std::map<std::string, json> previous_, records_;
  std::map<std::string, ReferenceSet> references_;  // by problem name
  std::vector<Worker> running_;
  size_t total_ = 0, done_ = 0, failures_ = 0;
  double start_ = 0.0;
  json load_start_;  // loadAverage() when the cases started
  double last_write_ = 0.0;       // when writeAll last ended (now())
  double last_write_cost_ = 0.0;  // how long it took
  size_t done_at_write_ = 0;      // done_ when writeAll last ran
  bool unwritten_ = false;        // records_ holds cases that writeAll has not written yet
};

}  // namespace

void checkOutputWritable(const std::string& output_root, const std::string& name) {
  const fs::path target = fs::path(output_root) / name;
  fs::path p = fs::absolute(target);
  std::error_code ec;
  while (!fs::exists(p, ec)) {
    if (!p.has_parent_path() || p.parent_path() == p) break;
    p = p.parent_path();
  }
  if (!fs::is_directory(p, ec))
    throw InputError("--output " + output_root + ": " + p.string() + " is not a folder, cannot hold " +
                     target.string());
  if (::access(p.c_str(), W_OK | X_OK) != 0)
    throw InputError("--output " + output_root + ": folder " + p.string() + " is not writable");
  const fs::path res = target / "results.json";
  if (fs::exists(res, ec) && ::access(res.c_str(), W_OK) != 0)
    throw InputError("--output " + output_root + ": " + res.string() + " is not writable");
}

ShardSpec parseShard(const std::string& text) {
  const auto bad = [&] {
    return InputError("--shard '" + text + "': expected K/N with integers 1 <= K <= N <= 100000 (e.g. 2/8)");
  };
  const size_t slash = text.find('/');
  if (slash == std::string::npos) throw bad();
  const std::string k = text.substr(0, slash), n = text.substr(slash + 1);
  for (const std::string* part : {&k, &n})
    if (part->empty() || part->size() > 6 || part->find_first_not_of("0123456789") != std::string::npos) throw bad();
  ShardSpec s{std::stoi(k), std::stoi(n)};
  if (s.index < 1 || s.count < 1 || s.index > s.count || s.count > 100000) throw bad();
  return s;
}

std::string runFolderName(const std::string& sweep_name, const ShardSpec& shard) {
  if (shard.count == 0) return sweep_name;
  return sweep_name + ".shard-" + std::to_string(shard.index) + "-of-" + std::to_string(shard.count);
}

std::vector<int> shardAssignment(const std::vector<std::string>& names, const std::vector<size_t>& cases, int count) {
  if (count < 1 || names.size() != cases.size()) throw std::invalid_argument("shardAssignment: bad arguments");
  // The hash order mixes problems and methods, so that no shard gets all the jobs of one method
  // (their costs differ by orders of magnitude) when the shard count divides the method count.
  std::vector<std::string> hash(names.size());
  for (size_t i = 0; i < names.size(); ++i) hash[i] = fnv1aHex(names[i]);
  std::vector<size_t> order(names.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return hash[a] < hash[b]; });
  std::vector<size_t> load(static_cast<size_t>(count), 0);
  std::vector<int> shard(names.size(), 0);
  for (size_t i : order) {
    const size_t k = static_cast<size_t>(std::min_element(load.begin(), load.end()) - load.begin());
    shard[i] = static_cast<int>(k) + 1;
    load[k] += cases[i];
  }
  return shard;
}

RunFolderLock::RunFolderLock(const std::string& dir, const std::string& command_line) {
  const std::string file = (fs::path(dir) / ".tebench.lock").string();
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw InputError(dir + ": cannot create the lock file " + file + ": " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    if (err == ENOLCK || err == EOPNOTSUPP || err == ENOSYS) {
      // A file system without locks (some network mounts): run as before, unprotected.
      std::cerr << "tebench: warning: " << file << ": cannot lock (" << std::strerror(err)
                << "); not protected against a second run on this folder\n";
      ::close(fd_);
      fd_ = -1;
      return;
    }
    char buf[1024];
    const ssize_t n = ::pread(fd_, buf, sizeof buf - 1, 0);
    std::string holder = n > 0 ? std::string(buf, static_cast<size_t>(n)) : std::string();
    while (!holder.empty() && (holder.back() == '\n' || holder.back() == '\r')) holder.pop_back();
    ::close(fd_);
    fd_ = -1;
    if (err != EWOULDBLOCK) throw InputError(dir + ": cannot lock " + file + ": " + std::strerror(err));
    throw InputError(dir + ": in use by another tebench process (" + (holder.empty() ? "holder unknown" : holder) +
                     "); a second run on the same folder would overwrite its results: wait for it to end, "
                     "or use another --output");
  }
  const std::string text = "pid " + std::to_string(::getpid()) + " on host " + hostName() + ": " + command_line + "\n";
  if (::ftruncate(fd_, 0) == 0) {
    [[maybe_unused]] const ssize_t w = ::pwrite(fd_, text.data(), text.size(), 0);
  }
}

RunFolderLock::~RunFolderLock() {
  if (fd_ >= 0) ::close(fd_);
}

int runSweep(const Sweep& sweep, const RunOptions& options, std::ostream& out) {
  const ShardSpec shard = options.shard.empty() ? ShardSpec{} : parseShard(options.shard);
  checkOutputWritable(options.output_root, runFolderName(sweep.name, shard));
  Runner r(sweep, options, shard, out);
  return r.run();
}

}  // namespace tebench
