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

// Reads and parses a file.
PathProblem loadProblemFile(const std::string& filename);

// NAME (a catalogue entry, e.g. "two-link-line") or a path to a .json file.
PathProblem loadProblem(const std::string& name_or_file);

// The catalogue folder: $TEBENCH_CATALOGUE if set, else problems/catalogue in the source tree.
std::string catalogueDir();
// Names of the catalogue problems (file stems), sorted.
std::vector<std::string> catalogueNames();

}  // namespace tebench
