// Per-method options come as NAME=VALUE strings (command line, sweep files). OptionReader parses
// them with defaults and ranges, and refuses unknown names (InputError naming method, key, value).
#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

#include "problems/input_error.h"

namespace tebench {

using OptionMap = std::map<std::string, std::string>;

// Documentation of one option, for `tebench list`.
struct OptionDoc {
  std::string name, default_value, help;
};

// "k=v,k2=v2" -> map; throws InputError on an empty list or entry, an entry without NAME=, or a
// name given twice.
OptionMap parseOptionList(const std::string& text);

class OptionReader {
 public:
  OptionReader(const OptionMap& options, std::string method);
  double getDouble(const std::string& key, double def, double min, double max);
  int getInt(const std::string& key, int def, int min, int max);
  bool getBool(const std::string& key, bool def);
  std::string getString(const std::string& key, const std::string& def,
                        const std::vector<std::string>& allowed = {});
  // Throws InputError if an option was given that no get* call asked for.
  void finish() const;

 private:
  [[noreturn]] void fail(const std::string& key, const std::string& value, const std::string& why) const;
  const OptionMap& options_;
  std::string method_;
  std::set<std::string> known_;
};

}  // namespace tebench
