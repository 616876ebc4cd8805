// Problem files: JSON documents describing robot, path, limits and default eps^2 values.
// The format is documented in docs/problem-format.md.
#pragma once

#include <string>
#include <vector>

#include "problems/input_error.h"
#include "problems/path_problem.h"

namespace tebench {

// Parses a problem from JSON text. `source` names the file in error messages.
// Throws InputError("<source>: <field>: <value>: <reason>") on any problem.
PathProblem parseProblem(const std::string& json_text, const std::string& source);

// The accepted ranges of problem-file numbers (docs/problem-format.md): every number has
// |x| <= kMaxInputMagnitude; positive physical quantities (masses, lengths, inertias of planar2r,
// velocity limits) and each joint's torque range torque_max - torque_min are >= kMinPositiveInput;
// the path length is >= kMinPathLength (m or rad); eps2 is at most kMaxEps2Weight / tau^2 with tau
// the largest |torque limit| (the dimensionless weight of energy against time).
inline constexpr double kMaxInputMagnitude = 1e9;
inline constexpr double kMinPositiveInput = 1e-9;
inline constexpr double kMinPathLength = 1e-6;
inline constexpr double kMaxEps2Weight = 1e8;
// The torque ranges torque_max - torque_min of two joints differ by at most this factor.
inline constexpr double kMaxTorqueRangeRatio = 1e6;

// The largest eps2 accepted for `problem`: kMaxEps2Weight / (largest |torque limit|)^2.
double maxEps2(const PathProblem& problem);
// Throws InputError("<where> = <eps2>: ...") unless 0 <= eps2 <= maxEps2(problem).
void checkEps2Range(const PathProblem& problem, double eps2, const std::string& where);

// Reads and parses a file.
PathProblem loadProblemFile(const std::string& filename);

// NAME (a catalogue entry, e.g. "two-link-line") or a path to a .json file.
PathProblem loadProblem(const std::string& name_or_file);

// The catalogue folder: $TEBENCH_CATALOGUE if set, else problems/catalogue in the source tree.
std::string catalogueDir();
// Names of the catalogue problems (file stems), sorted.
std::vector<std::string> catalogueNames();

}  // namespace tebench
