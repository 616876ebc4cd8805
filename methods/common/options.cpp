#include "methods/common/options.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

namespace tebench {

OptionMap parseOptionList(const std::string& text) {
  OptionMap out;
  if (text.empty()) throw InputError("option '': expected NAME=VALUE");
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError("option '" + item + "' (in '" + text + "'): expected NAME=VALUE");
    const std::string key = item.substr(0, eq);
    if (!out.emplace(key, item.substr(eq + 1)).second)
      throw InputError("option " + key + " is given twice in '" + text + "'");
  }
  if (text.back() == ',') throw InputError("option list '" + text + "': ends with ','");
  return out;
}

OptionReader::OptionReader(const OptionMap& options, std::string method)
    : options_(options), method_(std::move(method)) {}

void OptionReader::fail(const std::string& key, const std::string& value, const std::string& why) const {
  throw InputError("method '" + method_ + "': option " + key + "=" + value + ": " + why);
}

double OptionReader::getDouble(const std::string& key, double def, double min, double max) {
  known_.insert(key);
  auto it = options_.find(key);
  if (it == options_.end()) return def;
  char* end = nullptr;
  const double v = std::strtod(it->second.c_str(), &end);
  if (it->second.empty() || *end != '\0' || !std::isfinite(v)) fail(key, it->second, "expected a finite number");
  if (v < min || v > max) {
    std::ostringstream os;
    os << "must lie in [" << min << ", " << max << "]";
    fail(key, it->second, os.str());
  }
  return v;
}

int OptionReader::getInt(const std::string& key, int def, int min, int max) {
  known_.insert(key);
  auto it = options_.find(key);
  if (it == options_.end()) return def;
  char* end = nullptr;
  const long v = std::strtol(it->second.c_str(), &end, 10);
  if (it->second.empty() || *end != '\0') fail(key, it->second, "expected an integer");
  if (v < min || v > max)
    fail(key, it->second, "must lie in [" + std::to_string(min) + ", " + std::to_string(max) + "]");
  return static_cast<int>(v);
}

bool OptionReader::getBool(const std::string& key, bool def) {
  known_.insert(key);
  auto it = options_.find(key);
  if (it == options_.end()) return def;
  if (it->second == "true" || it->second == "1" || it->second == "yes") return true;
  if (it->second == "false" || it->second == "0" || it->second == "no") return false;
  fail(key, it->second, "expected true or false");
}

std::string OptionReader::getString(const std::string& key, const std::string& def,
                                    const std::vector<std::string>& allowed) {
  known_.insert(key);
  auto it = options_.find(key);
  if (it == options_.end()) return def;
  if (!allowed.empty()) {
    bool ok = false;
    std::string list;
    for (const auto& a : allowed) {
      ok = ok || a == it->second;
      list += (list.empty() ? "" : ", ") + a;
    }
    if (!ok) fail(key, it->second, "expected one of: " + list);
  }
  return it->second;
}

void OptionReader::finish() const {
  for (const auto& [k, v] : options_) {
    if (!known_.count(k)) {
      std::string list;
      for (const auto& n : known_) list += (list.empty() ? "" : ", ") + n;
      fail(k, v, "unknown option (known: " + (list.empty() ? std::string("none") : list) + ")");
    }
  }
}

}  // namespace tebench
