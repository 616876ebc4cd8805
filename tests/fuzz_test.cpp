// A seeded mutation fuzzer of problem files and sweep files (issue 15, item 10). Each case takes a
// committed file (the catalogue's problems, the committed sweeps), applies 1 to 4 mutations drawn
// from its seed (field deletion, type changes, extreme and non-finite numbers, truncation, deep
// nesting, long strings, invalid UTF-8, duplicate keys, resized arrays, scaled numbers, byte flips)
// and runs it
//   - through the check path in process: runCheck (what `tebench check` runs) for problem files,
//     loadSweep (what `tebench run` validates with) for sweep files; or
//   - through `tebench solve --json` as a process with short limits (problem files, one method
//     and one eps2 per case, the methods in turn).
// A case fails on a crash (signal, sanitizer report), a hang (no return within the watchdog), an
// exception other than InputError (exit code 4 on the command line), an exit code other than
// 0/2/3, and a non-finite number or an unparsable JSON line in the output; every failure prints
// its case number, which reproduces it: TEBENCH_FUZZ_ONLY=<case> runs that case alone in process
// and keeps its file. TEBENCH_FUZZ_CASES and TEBENCH_FUZZ_SOLVE_CASES set the counts (docs/
// testing.md: 1e6 for a release), TEBENCH_FUZZ_SEED the base seed.
//
// The check cases run in forked children, a chunk each, so that a crash or a hang costs one child:
// the child writes the number of the case it is in to shared memory, the parent reads it when the
// child dies or stops advancing, reports it, and goes on after it.
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <new>
#include <nlohmann/json.hpp>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "harness/solve_command.h"
#include "harness/sweep.h"
#include "problems/input_error.h"
#include "tests/testing/test_methods.h"
#include "tests/testing/test_size.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const fs::path kSource = fs::path(TEBENCH_TEST_DATA_DIR) / ".." / "..";
const std::string kTebench = std::string(TEBENCH_BINARY_DIR) + "/harness/tebench";

long envLong(const char* name, long fallback) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? std::atol(v) : fallback;
}

std::string slurp(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// --- the mutator -------------------------------------------------------------------------------

// Raw text that JSON cannot hold as a value is put in as a marker string and substituted after
// the dump.
struct Raw {
  std::string marker, text;
};

class Mutator {
 public:
  explicit Mutator(uint64_t seed) : rng_(seed) {}

  // `base` mutated 1..max_mutations times; light: numbers scaled, fields deleted or retyped only
  // (most results stay loadable, for the solve cases).
  std::string mutate(json base, int max_mutations, bool light) {
    const int n = pick(1, max_mutations);
    for (int k = 0; k < n; ++k) light ? lightStep(base) : step(base);
    std::string text = base.dump(pick(0, 1) ? 2 : -1);
    for (const Raw& r : raws_) {
      const std::string quoted = "\"" + r.marker + "\"";
      const size_t at = text.find(quoted);
      if (at != std::string::npos) text.replace(at, quoted.size(), r.text);
    }
    if (!light && chance(0.08)) text.resize(static_cast<size_t>(pick(0, static_cast<int>(text.size()))));  // truncation
    if (!light && chance(0.05) && !text.empty())  // a byte flipped
      text[static_cast<size_t>(pick(0, static_cast<int>(text.size()) - 1))] ^= static_cast<char>(1 << pick(0, 7));
    return text;
  }

 private:
  int pick(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  bool chance(double p) { return std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < p; }

  // Every value of the tree (pointers into it), the root included.
  static void collect(json& j, std::vector<json*>& all) {
    all.push_back(&j);
    if (j.is_object() || j.is_array())
      for (auto& c : j) collect(c, all);
  }
  json* anyNode(json& root) {
    std::vector<json*> all;
    collect(root, all);
    return all[static_cast<size_t>(pick(0, static_cast<int>(all.size()) - 1))];
  }
  json* nodeWhere(json& root, const std::function<bool(const json&)>& ok) {
    std::vector<json*> all, good;
    collect(root, all);
    for (json* p : all)
      if (ok(*p)) good.push_back(p);
    if (good.empty()) return nullptr;
    return good[static_cast<size_t>(pick(0, static_cast<int>(good.size()) - 1))];
  }
  std::string raw(const std::string& text) {
    raws_.push_back({"@@fuzz" + std::to_string(raws_.size()) + "@@", text});
    return raws_.back().marker;
  }

  double extreme() {
    static const double values[] = {0.0,
                                    -0.0,
                                    1e308,
                                    -1e308,
                                    5e-324,
                                    -5e-324,
                                    2.2250738585072014e-308,
                                    1e-300,
                                    -1.0,
                                    1e20,
                                    -1e20,
                                    1e9,
                                    1e-9,
                                    1e6,
                                    9007199254740993.0,
                                    0.5,
                                    1e-15,
                                    3.14159,
                                    1e-250,
                                    1e250,
                                    42.0,
                                    -42.0,
                                    1e-6,
                                    2.0};
    return values[pick(0, static_cast<int>(std::size(values)) - 1)];
  }
  std::string nonFinite() {
    static const char* tokens[] = {
        "NaN",  "nan", "Infinity", "-Infinity", "inf", "1e999", "-1e999", "1e-999",
        "0x10", "1.",  ".5",       "01",        "+1",  "1e",    "-",      "123456789012345678901234567890"};
    return tokens[pick(0, static_cast<int>(std::size(tokens)) - 1)];
  }
  json otherType(const json& v) {
    switch (pick(0, 8)) {
      case 0:
        return nullptr;
      case 1:
        return true;
      case 2:
        return "text";
      case 3:
        return 0;
      case 4:
        return json::array();
      case 5:
        return json::object();
      case 6:
        return json::array({v});
      case 7:
        return json{{"value", v}};
      default:
        return v.is_number() ? json(v.dump()) : json(extreme());
    }
  }
  std::string nested(int depth) {
    const std::string open(static_cast<size_t>(depth), pick(0, 1) ? '[' : '{');
    std::string t;
    if (open[0] == '[') return open + "1" + std::string(static_cast<size_t>(depth), ']');
    for (int i = 0; i < depth; ++i) t += "{\"a\":";
    return t + "1" + std::string(static_cast<size_t>(depth), '}');
  }
  std::string badUtf8() {
    static const char* bytes[] = {"\xff", "\xfe\xff", "\xc3", "\xc0\xaf", "\xed\xa0\x80", "\xf4\x90\x80\x80", "\x80"};
    return bytes[pick(0, static_cast<int>(std::size(bytes)) - 1)];
  }

  void lightStep(json& root) {
    switch (pick(0, 5)) {
      case 0:
      case 1:
      case 2: {  // a number scaled by 10^u or negated
        json* p = nodeWhere(root, [](const json& j) { return j.is_number(); });
        if (p == nullptr) return;
        const double x = p->get<double>();
        *p = chance(0.2) ? -x : x * std::pow(10.0, std::uniform_real_distribution<double>(-6.0, 6.0)(rng_));
        return;
      }
      case 3: {  // a number replaced by an extreme value
        json* p = nodeWhere(root, [](const json& j) { return j.is_number(); });
        if (p != nullptr) *p = extreme();
        return;
      }
      case 4:
        deleteField(root);
        return;
      default: {
        json* p = anyNode(root);
        if (p != &root) *p = otherType(*p);
        return;
      }
    }
  }

  void deleteField(json& root) {
    json* p = nodeWhere(root, [](const json& j) { return (j.is_object() || j.is_array()) && !j.empty(); });
    if (p == nullptr) return;
    if (p->is_object()) {
      auto it = p->begin();
      std::advance(it, pick(0, static_cast<int>(p->size()) - 1));
      p->erase(it.key());
    } else {
      p->erase(static_cast<size_t>(pick(0, static_cast<int>(p->size()) - 1)));
    }
  }

  void step(json& root) {
    switch (pick(0, 12)) {
      case 0:
      case 1:
        deleteField(root);
        return;
      case 2: {
        json* p = anyNode(root);
        if (p != &root) *p = otherType(*p);
        return;
      }
      case 3: {
        json* p = nodeWhere(root, [](const json& j) { return j.is_number(); });
        if (p != nullptr) *p = extreme();
        return;
      }
      case 4: {
        json* p = nodeWhere(root, [](const json& j) { return j.is_number(); });
        if (p != nullptr) *p = raw(nonFinite());
        return;
      }
      case 5: {
        json* p = anyNode(root);
        static const int depths[] = {10, 63, 64, 65, 200, 5000, 100000};
        if (p != &root) *p = raw(nested(depths[pick(0, static_cast<int>(std::size(depths)) - 1)]));
        return;
      }
      case 6: {
        json* p = nodeWhere(root, [](const json& j) { return j.is_string(); });
        if (p == nullptr) p = anyNode(root);
        if (p == &root) return;
        static const size_t lengths[] = {0, 101, 300, 5000, 200000};
        *p = std::string(lengths[pick(0, static_cast<int>(std::size(lengths)) - 1)],
                         static_cast<char>('a' + pick(0, 25)));
        return;
      }
      case 7: {
        json* p = nodeWhere(root, [](const json& j) { return j.is_string(); });
        if (p == nullptr) return;
        std::string s = p->get<std::string>();
        const std::string m = raw("\"" + s.substr(0, s.size() / 2) + badUtf8() + s.substr(s.size() / 2) + "\"");
        *p = m;
        return;
      }
      case 8: {  // a duplicate key in an object
        json* p = nodeWhere(root, [](const json& j) { return j.is_object() && !j.empty(); });
        if (p == nullptr) return;
        auto it = p->begin();
        std::advance(it, pick(0, static_cast<int>(p->size()) - 1));
        const std::string key = it.key();
        const json value = chance(0.5) ? it.value() : otherType(it.value());
        const std::string marker = "@@dup" + std::to_string(raws_.size()) + "@@";
        (*p)[marker] = value;
        raws_.push_back({marker, json(key).dump()});  // the dump's "marker": becomes "key":
        return;
      }
      case 9: {  // an array emptied or repeated
        json* p = nodeWhere(root, [](const json& j) { return j.is_array(); });
        if (p == nullptr) return;
        if (chance(0.3)) {
          *p = json::array();
        } else {
          json big = json::array();
          const int times = pick(2, 8);
          for (int t = 0; t < times; ++t)
            for (const auto& e : *p) big.push_back(e);
          *p = big;
        }
        return;
      }
      case 10: {  // two values swapped
        json* a = anyNode(root);
        json* b = anyNode(root);
        if (a == &root || b == &root || a == b) return;
        // Not an ancestor and its descendant: copy both first.
        const json va = *a, vb = *b;
        *a = vb;
        std::vector<json*> all;
        collect(root, all);
        if (std::find(all.begin(), all.end(), b) != all.end()) *b = va;
        return;
      }
      case 11: {  // a new unknown field
        json* p = nodeWhere(root, [](const json& j) { return j.is_object(); });
        if (p != nullptr) (*p)["fuzz_extra"] = extreme();
        return;
      }
      default:
        lightStep(root);
        return;
    }
  }

  std::mt19937_64 rng_;
  std::vector<Raw> raws_;
};

// The seed of case `index`: reproducible one by one, and all its bits mixed (splitmix64), so that
// neighbouring cases differ in every bit the choices below read.
uint64_t caseSeed(uint64_t base, long index) {
  uint64_t z = base * 0x9E3779B97F4A7C15ull + static_cast<uint64_t>(index) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// --- the inputs --------------------------------------------------------------------------------

struct Corpus {
  std::vector<json> problems, sweeps;
  // The problem files of the planar2r and point-mass robots, cheap to check, and those of serial
  // chains (DH or URDF: the PUMA 560, the planar 3R), whose loader checks along the path take 0.05
  // to 0.5 s (recursive dynamics in Taylor arithmetic, inverse kinematics of tool paths): those
  // are drawn for one problem case in ten, so that the run stays within CI's budget.
  std::vector<size_t> cheap, costly;
  // A problem file drawn from a seed.
  const json& problem(uint64_t seed) const {
    const bool rare = !costly.empty() && (cheap.empty() || (seed >> 20) % 10 == 0);
    const auto& from = rare ? costly : cheap;
    return problems[from[static_cast<size_t>(seed % from.size())]];
  }
};

// The catalogue's problem files and the committed sweeps. The problem files that name other
// files (a CSV of waypoints, a URDF) are mutated in a copy of the catalogue's layout.
Corpus loadCorpus(const fs::path& work) {
  Corpus c;
  for (const auto& e : fs::directory_iterator(kSource / "problems" / "catalogue")) {
    const std::string name = e.path().filename().string();
    if (e.path().extension() == ".json" && name.find(".reference.") == std::string::npos)
      c.problems.push_back(json::parse(slurp(e.path())));
    else if (e.path().extension() == ".csv")
      fs::copy_file(e.path(), work / "cat" / name, fs::copy_options::overwrite_existing);
  }
  for (const auto& e : fs::directory_iterator(kSource / "problems" / "robots"))
    fs::copy_file(e.path(), work / "robots" / e.path().filename(), fs::copy_options::overwrite_existing);
  // Small sweeps: the quick sweep and the test's reduced one (the default sweep loads 16
  // problems per case, and adds nothing the others do not reach).
  for (const fs::path& f :
       {kSource / "harness" / "sweeps" / "quick.json", fs::path(TEBENCH_TEST_DATA_DIR) / "harness_reduced_sweep.json"})
    c.sweeps.push_back(json::parse(slurp(f)));
  json pm = {{"name", "fz"},
             {"problems", {"point-mass", "two-link-arc"}},
             {"methods", {"bangbang", {{"method", "dp"}, {"label", "dp-small"}, {"options", {{"stages", 50}}}}}},
             {"eps2", {0, 1e-3}},
             {"time_limit_s", 5},
             {"evaluator", {{"intervals", 400}}},
             {"profile_points", 10},
             {"feasibility_tolerance", 1e-6}};
  c.sweeps.push_back(pm);
  for (size_t i = 0; i < c.problems.size(); ++i) {
    const std::string type = c.problems[i]["robot"].value("type", "");
    (type == "serial_dh" || type == "urdf" ? c.costly : c.cheap).push_back(i);
  }
  return c;
}

bool hasNonFiniteWord(const std::string& text) {
  static const std::regex word("(^|[^A-Za-z_])-?(nan|inf|infinity)([^A-Za-z_]|$)", std::regex::icase);
  return std::regex_search(text, word);
}

// Every number of a JSON value is finite.
bool allFinite(const json& j) {
  if (j.is_number_float()) return std::isfinite(j.get<double>());
  if (j.is_object() || j.is_array())
    for (const auto& c : j)
      if (!allFinite(c)) return false;
  return true;
}

// --- the check path, in forked chunks -------------------------------------------------------------

struct Shared {
  std::atomic<long> current;     // the case being run
  std::atomic<long> started_ms;  // when it started (steady clock)
  std::atomic<long> accepted, rejected, failed_at;
  char failure[512];
};

long nowMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// One check case: "" when it passed (accepted or rejected with an InputError), else the failure.
std::string checkCase(const Corpus& corpus, const fs::path& work, uint64_t base, long index, bool* accepted,
                      bool keep = false) {
  const uint64_t seed = caseSeed(base, index);
  Mutator m(seed);
  const bool sweep = index % 4 == 3;  // a quarter sweeps
  const json& base_file =
      sweep ? corpus.sweeps[static_cast<size_t>(seed % corpus.sweeps.size())] : corpus.problem(seed);
  const std::string text = m.mutate(base_file, 4, false);
  const fs::path file =
      work / (sweep ? "sw" : "cat") / (keep ? "case-" + std::to_string(index) + ".json" : "fuzz.json");
  std::ofstream(file, std::ios::binary | std::ios::trunc) << text;
  if (keep) std::cout << "case " << index << " kept in " << file << "\n";
  std::ostringstream out;
  *accepted = false;
  try {
    if (sweep) {
      (void)tebench::loadSweep(file.string());
    } else {
      tebench::runCheck(file.string(), out);
      // The summary is text: s'_max = inf is right for a point mass (no maximum-velocity curve),
      // an infinite path length is not ("ok ... s_f = inf" was a probe finding).
      if (hasNonFiniteWord(out.str().substr(0, out.str().find("s'_max"))))
        return "a non-finite number in the check output: " + out.str().substr(0, 300);
    }
    *accepted = true;
  } catch (const tebench::InputError& e) {
    if (std::strlen(e.what()) > 5000)
      return "an error message of " + std::to_string(std::strlen(e.what())) + " characters";
  } catch (const std::exception& e) {
    return std::string("internal error (exit code 4): ") + e.what();
  }
  return "";
}

// One case: "" when it passed, else the failure; *accepted tells an accepted input from a rejected one.
using CaseFn = std::function<std::string(long index, bool* accepted)>;

void runChunk(const CaseFn& one, long from, long to, Shared* sh) {
  for (long i = from; i < to; ++i) {
    sh->started_ms = nowMs();
    sh->current = i;
    bool ok = false;
    const std::string fail = one(i, &ok);
    if (!fail.empty()) {
      std::snprintf(sh->failure, sizeof sh->failure, "%s", fail.c_str());
      sh->failed_at = i;
      ::_exit(10);
    }
    ++(ok ? sh->accepted : sh->rejected);
  }
  sh->current = to;
  ::_exit(0);
}

struct ChunkedResult {
  long accepted = 0, rejected = 0, crashes = 0, hangs = 0, internal = 0;
  std::vector<std::pair<long, std::string>> failures;  // case, what
};

// Cases [0, cases) in forked children of `chunk` cases each; a case running longer than hang_ms
// is a hang. After a failure the next child starts after the failing case; at most max_failures.
ChunkedResult runChunked(const CaseFn& one, long cases, long chunk, long hang_ms, size_t max_failures = 20) {
  ChunkedResult res;
  auto* sh =
      static_cast<Shared*>(::mmap(nullptr, sizeof(Shared), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0));
  if (sh == MAP_FAILED) {
    res.failures.push_back({-1, "mmap failed"});
    return res;
  }
  new (sh) Shared{};
  for (long from = 0; from < cases;) {
    const long to = std::min(cases, from + chunk);
    sh->current = from;
    sh->started_ms = nowMs();
    sh->failed_at = -1;
    std::fflush(nullptr);
    const pid_t pid = ::fork();
    if (pid < 0) {
      res.failures.push_back({from, "fork failed"});
      break;
    }
    if (pid == 0) runChunk(one, from, to, sh);
    int status = 0;
    bool hung = false;
    for (;;) {
      const pid_t r = ::waitpid(pid, &status, WNOHANG);
      if (r == pid) break;
      if (nowMs() - sh->started_ms.load() > hang_ms) {
        ::kill(pid, SIGKILL);  // our child, by its pid
        ::waitpid(pid, &status, 0);
        hung = true;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    const long at = sh->current.load();
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0 && !hung) {
      from = to;
      continue;
    }
    std::string what;
    if (hung) {
      ++res.hangs;
      what = "hang (no return in " + std::to_string(hang_ms) + " ms)";
    } else if (WIFEXITED(status) && WEXITSTATUS(status) == 10) {
      ++res.internal;
      what = sh->failure;
    } else {
      ++res.crashes;
      what = WIFSIGNALED(status) ? "crash: signal " + std::to_string(WTERMSIG(status))
                                 : "crash: exit code " + std::to_string(WEXITSTATUS(status)) + " (a sanitizer report?)";
    }
    res.failures.push_back({at, what});
    if (res.failures.size() >= max_failures) break;
    from = at + 1;
  }
  res.accepted = sh->accepted.load();
  res.rejected = sh->rejected.load();
  ::munmap(sh, sizeof(Shared));
  return res;
}

// The fuzzer's own detection: a crash, a hang and an internal error are each found, named by
// their case, and the cases after them still run.
TEST(FuzzHarness, FindsCrashesHangsAndInternalErrorsByCase) {
  const CaseFn fake = [](long i, bool* accepted) -> std::string {
    *accepted = i % 2 == 0;
    if (i == 17) std::raise(SIGSEGV);
    if (i == 42)
      for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));
    if (i == 77) return "internal error (exit code 4): boom";
    return "";
  };
  // Under the sanitizers the SEGV handler symbolizes its report before the child exits, which on a
  // loaded machine took longer than a second and was then counted as a hang: 10 s there.
  const ChunkedResult r = runChunked(fake, 100, 30, tebench::testing::bySize(1000L, 10000L));
  ASSERT_EQ(r.failures.size(), 3u);
  EXPECT_EQ(r.failures[0].first, 17);
  // A signal in Release; under the sanitizers their SEGV handler reports and exits or aborts.
  EXPECT_EQ(r.failures[0].second.rfind("crash: ", 0), 0u) << r.failures[0].second;
  EXPECT_EQ(r.failures[1].first, 42);
  EXPECT_EQ(r.failures[1].second.rfind("hang", 0), 0u) << r.failures[1].second;
  EXPECT_EQ(r.failures[2].first, 77);
  EXPECT_EQ(r.failures[2].second, "internal error (exit code 4): boom");
  EXPECT_EQ(r.crashes, 1);
  EXPECT_EQ(r.hangs, 1);
  EXPECT_EQ(r.internal, 1);
  EXPECT_EQ(r.accepted + r.rejected, 97);  // every other case ran
}

class Fuzz : public ::testing::Test {
 protected:
  void SetUp() override {
    work_ = fs::temp_directory_path() / ("tebench_fuzz_" + std::to_string(::getpid()));
    fs::remove_all(work_);
    for (const char* d : {"cat", "robots", "sw"}) fs::create_directories(work_ / d);
    tebench::registerTestMethods();  // the reduced sweep's test-pointmass
    corpus_ = loadCorpus(work_);
    ASSERT_GT(corpus_.problems.size(), 10u);
  }
  void TearDown() override {
    if (std::getenv("TEBENCH_FUZZ_ONLY") == nullptr) fs::remove_all(work_);
  }
  fs::path work_;
  Corpus corpus_;
};

TEST_F(Fuzz, CheckPathNeverCrashesHangsOrFailsInternally) {
  const uint64_t base = static_cast<uint64_t>(envLong("TEBENCH_FUZZ_SEED", 1));
  // 10 000 cases in the Release pass; 2000 under the sanitizers (~10x slower per case: 360 s of a
  // loaded 2-core machine for 10 000), the same mutation kinds, each hundreds of times.
  const long cases = envLong("TEBENCH_FUZZ_CASES", tebench::testing::bySize(10000L, 2000L));
  if (const char* only = std::getenv("TEBENCH_FUZZ_ONLY")) {
    bool ok = false;
    const std::string fail = checkCase(corpus_, work_, base, std::atol(only), &ok, true);
    EXPECT_EQ(fail, "") << "case " << only;
    std::cout << "case " << only << ": " << (fail.empty() ? (ok ? "accepted" : "rejected") : fail) << "\n";
    return;
  }
  // A case takes about a millisecond; one that needs this long is a hang.
  const long hang_ms = tebench::testing::bySize(10000L, 30000L);
  const auto t0 = std::chrono::steady_clock::now();
  const ChunkedResult r = runChunked(
      [&](long i, bool* accepted) { return checkCase(corpus_, work_, base, i, accepted); }, cases, 2000, hang_ms);
  for (const auto& [at, what] : r.failures)
    ADD_FAILURE() << "case " << at << " (TEBENCH_FUZZ_SEED=" << base << " TEBENCH_FUZZ_ONLY=" << at << "): " << what;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "[ fuzz     ] check path: " << cases << " cases (" << r.accepted << " accepted, " << r.rejected
            << " rejected with an input error), " << r.crashes << " crashes, " << r.hangs << " hangs, " << r.internal
            << " internal errors, in " << wall << " s\n";
}

// --- the solve path, as processes ------------------------------------------------------------------

struct SolveOutcome {
  int code = -1;  // exit code; 128 + signal; -2 hang
  std::string out;
};

SolveOutcome runProcess(const std::vector<std::string>& args, double limit_s) {
  int pipefd[2];
  if (::pipe(pipefd) != 0) return {};
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(pipefd[1], STDOUT_FILENO);
    ::dup2(pipefd[1], STDERR_FILENO);
    ::close(pipefd[0]);
    ::close(pipefd[1]);
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(args[0].c_str(), argv.data());
    ::_exit(127);
  }
  ::close(pipefd[1]);
  SolveOutcome o;
  const auto t0 = std::chrono::steady_clock::now();
  char buf[65536];
  bool hung = false;
  for (;;) {
    pollfd p{pipefd[0], POLLIN, 0};
    const int ready = ::poll(&p, 1, 100);
    if (ready > 0) {
      const ssize_t n = ::read(pipefd[0], buf, sizeof buf);
      if (n <= 0) break;
      if (o.out.size() < (1u << 24)) o.out.append(buf, static_cast<size_t>(n));
    }
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > limit_s) {
      ::kill(pid, SIGKILL);  // our child, by its pid
      hung = true;
      break;
    }
  }
  ::close(pipefd[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (hung)
    o.code = -2;
  else if (WIFEXITED(status))
    o.code = WEXITSTATUS(status);
  else if (WIFSIGNALED(status))
    o.code = 128 + WTERMSIG(status);
  return o;
}

TEST_F(Fuzz, SolvePathNeverCrashesHangsOrPrintsNonFiniteNumbers) {
  ASSERT_TRUE(fs::exists(kTebench)) << kTebench << " missing: build the tebench target first";
  const uint64_t base = static_cast<uint64_t>(envLong("TEBENCH_FUZZ_SEED", 1));
  const long cases = envLong("TEBENCH_FUZZ_SOLVE_CASES", tebench::testing::bySize(200L, 30L));
  // Short limits: each method stops itself after time_limit_s; a process that runs this long hangs.
  const double hang_s = tebench::testing::bySize(30.0, 90.0);
  const std::vector<std::pair<std::string, std::string>> methods = {
      {"bangbang", "time_limit_s=1"},
      {"toppra", "N=200"},
      {"pmp", "time_limit_s=1"},
      {"dp", "stages=40,velocity_points=100,time_limit_s=1"},
      {"ipopt", "N=60,time_limit_s=1"},
      {"ipopt-time", "N=30,time_limit_s=1"},
      {"nlopt", "coefficients=8,check_intervals=400,time_limit_s=1"}};
  const double eps2s[] = {0.0, 5.8e-5, 1e-3, 0.1};
  std::map<int, long> codes;
  long failures = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (long i = 0; i < cases && failures < 20; ++i) {
    const uint64_t seed = caseSeed(base + 1000003, i);
    Mutator m(seed);
    const json& problem = corpus_.problem(seed);
    const std::string text = m.mutate(problem, 2, i % 3 != 0);  // two thirds light: mostly loadable
    const fs::path file = work_ / "cat" / "solve.json";
    std::ofstream(file, std::ios::binary | std::ios::trunc) << text;
    const auto& [method, options] = methods[static_cast<size_t>(i) % methods.size()];
    const double eps2 = eps2s[(seed >> 8) % std::size(eps2s)];
    const SolveOutcome o = runProcess({kTebench, "solve", "--problem", file.string(), "--method", method, "--json",
                                       "--eval-intervals", "300", "--eps2", tebench::exactNumber(eps2), "-o", options},
                                      hang_s);
    ++codes[o.code];
    std::string why;
    if (o.code == -2)
      why = "hang (no return in " + std::to_string(static_cast<int>(hang_s)) + " s)";
    else if (o.code != 0 && o.code != 2 && o.code != 3)
      why = "exit code " + std::to_string(o.code);
    std::istringstream lines(o.out);
    for (std::string line; why.empty() && std::getline(lines, line);) {
      if (line.empty() || line[0] != '{') continue;
      try {
        if (!allFinite(json::parse(line))) why = "a non-finite number in " + line.substr(0, 200);
      } catch (const json::exception& e) {
        why = std::string("an unparsable JSON line (") + e.what() + "): " + line.substr(0, 200);
      }
    }
    if (!why.empty()) {
      ++failures;
      const fs::path kept = fs::temp_directory_path() / ("tebench_fuzz_solve_case_" + std::to_string(i) + ".json");
      std::ofstream(kept, std::ios::binary) << text;
      ADD_FAILURE() << "solve case " << i << " (TEBENCH_FUZZ_SEED=" << base << "; problem kept in " << kept
                    << "; tebench solve --problem " << kept << " --method " << method << " --eps2 " << eps2 << " -o "
                    << options << "): " << why << "\n"
                    << o.out.substr(0, 1500);
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "[ fuzz     ] solve path: " << cases << " cases, exit codes:";
  for (const auto& [c, n] : codes) std::cout << " " << c << ": " << n;
  std::cout << "; " << failures << " failures, in " << wall << " s\n";
}

}  // namespace
