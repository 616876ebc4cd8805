#pragma once
// Editing problem-file text in tests: one substitution that must match, and the loader's error.
#include <gtest/gtest.h>

#include <string>

#include "problems/input_error.h"
#include "problems/problem_file.h"

namespace tebench::testing {

// `text` with the first `from` replaced by `to` (a test failure when `from` is absent).
inline std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

// Parses `text` as file "bad.json" and returns the error message ("" if it parsed).
inline std::string errorOf(const std::string& text) {
  try {
    parseProblem(text, "bad.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace tebench::testing
