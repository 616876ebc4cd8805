#include "harness/sweep.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "harness/registry.h"
#include "problems/input_file.h"
#include "problems/problem_file.h"

namespace tebench {

namespace fs = std::filesystem;
using nlohmann::json;

// Not instrumented by the sanitizers: the loop reads n bytes from p (the callers' buffers) and
// unsigned overflow is defined. Instrumented, hashing the 96 MB sanitizer build of tebench for the
// provenance took several seconds of every `tebench run` there; the values are the same either way.
#if defined(__GNUC__) || defined(__clang__)
__attribute__((no_sanitize("address", "undefined")))
#endif
unsigned long long fnv1aUpdate(unsigned long long h, const char* p, size_t n) {
  for (size_t i = 0; i < n; ++i) {
    h ^= static_cast<unsigned char>(p[i]);
    h *= 1099511628211ULL;
  }
  return h;
}

std::string fnv1aHex(unsigned long long h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", h);
  return buf;
}

std::string fnv1aHex(const std::string& data) { return fnv1aHex(fnv1aUpdate(kFnv1aBasis, data.data(), data.size())); }

std::string readFile(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file + ": cannot be read");
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

std::string exactNumber(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  // Prefer the shortest form that still round-trips (1e-05 rather than 1.0000000000000001e-05).
  for (int p = 1; p <= 17; ++p) {
    char b2[40];
    std::snprintf(b2, sizeof b2, "%.*g", p, x);
    if (std::strtod(b2, nullptr) == x) return b2;
  }
  return buf;
}

namespace {

// The accepted range of a sweep's time_limit_s (docs/sweep-format.md).
constexpr double kMinSweepTimeLimit = 0.01, kMaxSweepTimeLimit = 1e6;
// The highest trajectories.rate_hz (1 MHz: far beyond any controller's rate).
constexpr double kMaxTrajectoryRate = 1e6;

[[noreturn]] void fail(const std::string& source, const std::string& field, const std::string& why) {
  throw InputError(source + ": " + field + ": " + why);
}

void checkKeys(const json& obj, const std::set<std::string>& allowed, const std::string& source,
               const std::string& field) {
  for (const auto& [k, v] : obj.items()) {
    if (!allowed.count(k)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(source, field.empty() ? k : field + "." + k, "unknown key (known: " + list + ")");
    }
  }
}

std::vector<double> parseEps2(const json& j, const std::string& source, const std::string& field) {
  if (!j.is_array()) fail(source, field, "expected an array of numbers >= 0");
  std::vector<double> out;
  for (size_t i = 0; i < j.size(); ++i) {
    const std::string f = field + "[" + std::to_string(i) + "]";
    double x = 0.0;
    if (j[i].is_number()) {
      x = j[i].get<double>();
    } else if (j[i].is_string()) {
      const std::string t = j[i].get<std::string>();
      if (!parseStrictNumber(t, &x))
        fail(source, f, "'" + shortText(t) + "' is not a number in JSON's notation within double's normal range");
    } else {
      fail(source, f, shortJson(j[i]) + " is not a number");
    }
    if (!std::isfinite(x)) fail(source, f, "must be finite");
    if (x < 0.0) fail(source, f, exactNumber(x) + ": eps^2 must be >= 0");
    for (double y : out)
      if (y == x) fail(source, f, exactNumber(x) + " is listed twice");
    out.push_back(x);
  }
  if (out.empty()) fail(source, field, "is empty");
  return out;
}

std::string optionValue(const json& v, const std::string& source, const std::string& field) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_integer()) return std::to_string(v.get<long long>());
  if (v.is_number()) return exactNumber(v.get<double>());
  fail(source, field, shortJson(v) + ": expected a string, number or boolean");
}

SweepMethod makeMethod(const std::string& name, const std::string& label, OptionMap options, const std::string& source,
                       const std::string& field) {
  SweepMethod m;
  m.method = name;
  m.label = label.empty() ? name : label;
  m.options = std::move(options);
  try {
    const MethodInfo& info = findMethod(name);
    for (const auto& o : info.options) m.defaults[o.name] = o.default_value;
    m.threads_option = info.capabilities.threads_option;
    m.time_limit_option = info.capabilities.time_limit_option;
    info.make(m.options);  // validates the options (unknown names, malformed or out-of-range values)
  } catch (const InputError& e) {
    fail(source, field, e.what());
  }
  return m;
}

}  // namespace

Sweep parseSweep(const std::string& text, const std::string& source) {
  const json j = parseJsonInput(text, source);
  if (!j.is_object()) fail(source, "(document)", "expected a JSON object");
  checkKeys(j, {"name", "description", "problems", "methods", "eps2", "time_limit_s", "evaluator", "profile_points",
                "feasibility_tolerance", "tracking", "trajectories", "torque_figure_eps2"},
            source, "");
  Sweep sw;
  sw.file = source;
  sw.text = text;

  if (!j.contains("name") || !j["name"].is_string()) fail(source, "name", "required string");
  sw.name = j["name"].get<std::string>();
  if (sw.name.empty() || sw.name.size() > kMaxNameChars ||
      sw.name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_.") !=
          std::string::npos ||
      sw.name[0] == '.')
    fail(source, "name", "'" + shortText(sw.name) + "': use 1 to " + std::to_string(kMaxNameChars) +
                             " letters, digits, '-', '_' and '.' (it names a folder)");
  if (j.contains("description")) {
    if (!j["description"].is_string()) fail(source, "description", "expected a string");
    sw.description = j["description"].get<std::string>();
  }
  if (j.contains("time_limit_s")) {
    // Bounded so that the methods' own time-limit options (a share of it) stay in their ranges.
    if (!j["time_limit_s"].is_number() || !(j["time_limit_s"].get<double>() >= kMinSweepTimeLimit) ||
        !(j["time_limit_s"].get<double>() <= kMaxSweepTimeLimit))
      fail(source, "time_limit_s",
           shortJson(j["time_limit_s"]) + ": expected a number in [" + exactNumber(kMinSweepTimeLimit) + ", " +
               exactNumber(kMaxSweepTimeLimit) + "] s");
    sw.time_limit_s = j["time_limit_s"].get<double>();
  }
  if (j.contains("evaluator")) {
    const json& e = j["evaluator"];
    if (!e.is_object()) fail(source, "evaluator", "expected an object");
    checkKeys(e, {"intervals"}, source, "evaluator");
    if (e.contains("intervals")) {
      if (!e["intervals"].is_number_integer() || e["intervals"].get<long long>() < 2 ||
          e["intervals"].get<long long>() > 10000000)
        fail(source, "evaluator.intervals", shortJson(e["intervals"]) + ": expected an integer in [2, 10000000]");
      sw.eval_intervals = e["intervals"].get<int>();
    }
  }
  if (j.contains("profile_points")) {
    if (!j["profile_points"].is_number_integer() || j["profile_points"].get<long long>() < 0 ||
        j["profile_points"].get<long long>() > 100000)
      fail(source, "profile_points", shortJson(j["profile_points"]) + ": expected an integer in [0, 100000]");
    sw.profile_points = j["profile_points"].get<int>();
  }
  if (j.contains("feasibility_tolerance")) {
    const json& t = j["feasibility_tolerance"];
    // 0 is allowed (any violation is infeasible); 1 would accept a torque twice its limit.
    if (!t.is_number() || !(t.get<double>() >= 0.0) || !(t.get<double>() < 1.0))
      fail(source, "feasibility_tolerance", shortJson(t) + ": expected a number in [0, 1) (relative to |limit|)");
    sw.feasibility_tolerance = t.get<double>();
  }
  if (j.contains("torque_figure_eps2")) {
    // Read by the report (report_figures.cpp) from the sweep text in provenance.json.
    const json& t = j["torque_figure_eps2"];
    if (!t.is_number() || !(t.get<double>() > 0.0) || !std::isfinite(t.get<double>()))
      fail(source, "torque_figure_eps2", shortJson(t) + ": expected a number > 0 (the report's torque figure shows "
                                                        "the problem's eps2 nearest to it)");
  }
  if (j.contains("tracking")) {
    const json& t = j["tracking"];
    if (!t.is_string() || (t != "pd" && t != "pd-ct" && t != "pd-ff"))
      fail(source, "tracking", t.dump() + ": expected \"pd\", \"pd-ct\" or \"pd-ff\"");
    sw.tracking = t.get<std::string>();
  }
  if (j.contains("trajectories")) {
    const json& t = j["trajectories"];
    if (!t.is_object())
      fail(source, "trajectories", shortJson(t) + ": expected {\"rate_hz\": HZ, \"format\": \"csv\"}");
    checkKeys(t, {"rate_hz", "format"}, source, "trajectories");
    sw.trajectory_rate_hz = 1000.0;
    sw.trajectory_format = "csv";
    if (t.contains("rate_hz")) {
      if (!t["rate_hz"].is_number() || !(t["rate_hz"].get<double>() > 0.0) ||
          !(t["rate_hz"].get<double>() <= kMaxTrajectoryRate))
        fail(source, "trajectories.rate_hz",
             shortJson(t["rate_hz"]) + ": expected a number of Hz in (0, " + exactNumber(kMaxTrajectoryRate) + "]");
      sw.trajectory_rate_hz = t["rate_hz"].get<double>();
    }
    if (t.contains("format")) {
      if (!t["format"].is_string() || (t["format"] != "csv" && t["format"] != "json"))
        fail(source, "trajectories.format", shortJson(t["format"]) + ": expected \"csv\" or \"json\"");
      sw.trajectory_format = t["format"].get<std::string>();
    }
  }
  std::vector<double> sweep_eps2;
  if (j.contains("eps2")) sweep_eps2 = parseEps2(j["eps2"], source, "eps2");

  // Problems.
  if (!j.contains("problems") || !j["problems"].is_array() || j["problems"].empty())
    fail(source, "problems", "required non-empty array");
  const fs::path base = source.empty() ? fs::current_path() : fs::absolute(fs::path(source)).parent_path();
  std::set<std::string> problem_names;
  for (size_t i = 0; i < j["problems"].size(); ++i) {
    const json& e = j["problems"][i];
    const std::string field = "problems[" + std::to_string(i) + "]";
    SweepProblem p;
    std::vector<double> own_eps2;
    if (e.is_string()) {
      p.spec = e.get<std::string>();
    } else if (e.is_object()) {
      checkKeys(e, {"problem", "eps2"}, source, field);
      if (!e.contains("problem") || !e["problem"].is_string()) fail(source, field + ".problem", "required string");
      p.spec = e["problem"].get<std::string>();
      if (e.contains("eps2")) own_eps2 = parseEps2(e["eps2"], source, field + ".eps2");
    } else {
      fail(source, field, "expected a problem name, a file, or {\"problem\": ..., \"eps2\": [...]}");
    }
    const bool is_file = p.spec.find('/') != std::string::npos || p.spec.find(".json") != std::string::npos;
    std::string file;
    if (is_file) {
      fs::path f(p.spec);
      if (f.is_relative()) f = base / f;
      p.spec = f.lexically_normal().string();
      file = p.spec;
    } else {
      file = (fs::path(catalogueDir()) / (p.spec + ".json")).string();
    }
    try {
      const PathProblem prob = loadProblem(p.spec);
      p.name = prob.name();
      p.content_hash = fnv1aHex(readInputFile(file, "the problem file"));
      p.eps2 = !own_eps2.empty() ? own_eps2 : !sweep_eps2.empty() ? sweep_eps2 : prob.defaultEps2();
      for (double x : p.eps2) checkEps2Range(prob, x, "eps2");
    } catch (const InputError& ex) {
      fail(source, field, ex.what());
    } catch (const std::exception& ex) {
      fail(source, field, std::string("cannot be loaded: ") + ex.what());
    }
    if (p.eps2.empty()) fail(source, field, "no eps2 list (none in the sweep, the entry or the problem file)");
    if (!problem_names.insert(p.name).second) fail(source, field, "problem '" + p.name + "' is listed twice");
    sw.problems.push_back(std::move(p));
  }

  // Methods: "all", or an array of names, "all", and {"method", "label", "options", "optional"}.
  json methods = j.contains("methods") ? j["methods"] : json("all");
  if (methods.is_string()) methods = json::array({methods});
  if (!methods.is_array() || methods.empty()) fail(source, "methods", "expected \"all\" or a non-empty array");
  std::set<std::string> labels, named;
  bool want_all = false;
  for (size_t i = 0; i < methods.size(); ++i) {
    const json& e = methods[i];
    const std::string field = "methods[" + std::to_string(i) + "]";
    if (e.is_string() && e.get<std::string>() == "all") {
      want_all = true;
      continue;
    }
    std::string name, label;
    OptionMap options;
    bool optional = false;
    std::string res_option;
    std::vector<std::string> res_values;
    if (e.is_string()) {
      name = e.get<std::string>();
    } else if (e.is_object()) {
      checkKeys(e, {"method", "label", "options", "optional", "resolutions"}, source, field);
      if (!e.contains("method") || !e["method"].is_string()) fail(source, field + ".method", "required string");
      name = e["method"].get<std::string>();
      if (e.contains("label")) {
        if (!e["label"].is_string() || e["label"].get<std::string>().empty())
          fail(source, field + ".label", "expected a non-empty string");
        if (e["label"].get<std::string>().size() > kMaxNameChars)
          fail(source, field + ".label", "'" + shortText(e["label"].get<std::string>()) + "': longer than " +
                                             std::to_string(kMaxNameChars) + " characters");
        label = e["label"].get<std::string>();
      }
      if (e.contains("optional")) {
        if (!e["optional"].is_boolean()) fail(source, field + ".optional", "expected true or false");
        optional = e["optional"].get<bool>();
      }
      if (e.contains("options")) {
        if (!e["options"].is_object()) fail(source, field + ".options", "expected an object NAME: VALUE");
        for (const auto& [k, v] : e["options"].items()) {
          options[k] = optionValue(v, source, field + ".options." + k);
          // Options reach the worker as -o NAME=VALUE, split at commas.
          if (options[k].find(',') != std::string::npos || k.find_first_of(",=") != std::string::npos)
            fail(source, field + ".options." + k, "names and values may not contain ',' (or '=' in a name)");
        }
      }
      if (e.contains("resolutions")) {
        const json& r = e["resolutions"];
        const std::string rf = field + ".resolutions";
        if (!r.is_object() || r.size() != 1 || !r.begin().value().is_array() || r.begin().value().empty())
          fail(source, rf, "expected {\"OPTION\": [VALUE, ...]}: one option and a non-empty list of its values");
        res_option = r.begin().key();
        if (options.count(res_option)) fail(source, rf, "option '" + res_option + "' is also set in options");
        std::set<std::string> seen;
        for (size_t k = 0; k < r.begin().value().size(); ++k) {
          const std::string vf = rf + "." + res_option + "[" + std::to_string(k) + "]";
          const std::string v = optionValue(r.begin().value()[k], source, vf);
          if (v.find(',') != std::string::npos) fail(source, vf, "values may not contain ','");
          if (!seen.insert(v).second) fail(source, vf, "'" + v + "' is listed twice");
          res_values.push_back(v);
        }
      }
    } else {
      fail(source, field, "expected a method name, \"all\" or {\"method\": ..., \"options\": {...}}");
    }
    if (optional) {
      if (!knownMethod(name)) {
        sw.skipped.push_back(name + " (" + field + ", optional, not registered in this build)");
        continue;
      }
    }
    named.insert(name);
    if (res_values.empty()) {
      SweepMethod m = makeMethod(name, label, options, source, field);
      m.family = m.label;
      if (!labels.insert(m.label).second) fail(source, field, "label '" + m.label + "' is used twice");
      sw.methods.push_back(std::move(m));
      continue;
    }
    // A list of resolutions: one variant per value, labelled "<label> <option>=<value>", in the order given.
    const std::string family = label.empty() ? name : label;
    for (size_t k = 0; k < res_values.size(); ++k) {
      OptionMap o = options;
      o[res_option] = res_values[k];
      const std::string res = res_option + "=" + res_values[k];
      SweepMethod m = makeMethod(name, family + " " + res, o, source,
                                 field + ".resolutions." + res_option + "[" + std::to_string(k) + "]");
      m.family = family;
      m.resolution = res;
      if (!labels.insert(m.label).second) fail(source, field, "label '" + m.label + "' is used twice");
      sw.methods.push_back(std::move(m));
    }
  }
  if (want_all) {
    for (const auto& info : methodRegistry()) {
      if (named.count(info.name)) continue;  // listed explicitly, with its own options
      SweepMethod m = makeMethod(info.name, "", {}, source, "methods (all)");
      m.family = m.label;
      if (!labels.insert(m.label).second) fail(source, "methods", "label '" + m.label + "' is used twice");
      sw.methods.push_back(std::move(m));
    }
  }
  if (sw.methods.empty()) fail(source, "methods", "no method to run (none registered in this build?)");
  return sw;
}

Sweep loadSweep(const std::string& file) { return parseSweep(readInputFile(file, "the sweep file"), file); }

}  // namespace tebench
