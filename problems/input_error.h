// Caller mistakes (bad problem files, unknown methods or options, bad values) are reported by
// throwing InputError at the public boundary; the command line prints what() and exits non-zero.
#pragma once

#include <stdexcept>
#include <string>

namespace tebench {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace tebench
