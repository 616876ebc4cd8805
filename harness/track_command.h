// The work behind `tebench track`: solve one case, simulate a controller tracking it
// (harness/tracking.h), print the tracking metrics and write the simulated trajectory as CSV.
#pragma once

#include <iosfwd>
#include <string>

#include "harness/tracking.h"
#include "methods/common/options.h"

namespace tebench {

struct TrackRequest {
  std::string problem;  // catalogue name or file
  std::string method;   // registry name
  std::string eps2;     // as typed
  OptionMap options;    // method options
  std::string controller = "pd";
  TrackingOptions tracking;
  bool motors = false;  // the default motor of docs/tracking.md on every joint
  int eval_intervals = 4000;
  std::string csv;  // file for the simulated trajectory ("" none)
};

// Returns 0 when the case was solved and tracked, 3 when the method failed or the simulation could
// not run. Throws InputError on bad input.
int runTrack(const TrackRequest& req, std::ostream& out);

}  // namespace tebench
