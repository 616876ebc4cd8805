// Reading input files (problem, sweep, waypoint, URDF and result files) defensively: bounded in
// size and kind of file, JSON parsed strictly, and rejected values echoed only in short. Every
// failure is an InputError naming the file (and, for JSON, the field). Internal to the problems
// and harness libraries (it includes nlohmann/json); not part of the public problem interface.
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>

#include "problems/input_error.h"

namespace tebench {

// Input files larger than this are refused before reading (the largest committed file is below
// 1 MB; a 2000-waypoint spline is ~100 kB). Result files written by tebench may be larger.
inline constexpr std::size_t kMaxInputFileBytes = 64u << 20;
inline constexpr std::size_t kMaxResultFileBytes = std::size_t{1} << 30;
// JSON values nested deeper than this are refused while parsing (problem and sweep files need 5
// levels; printing or destroying a value is recursive, so an unbounded depth overflows the stack).
inline constexpr int kMaxJsonDepth = 64;
// Names that become parts of file names (problems, sweeps, method labels) have at most this many
// characters (a file name has at most 255 bytes).
inline constexpr std::size_t kMaxNameChars = 100;
// Echoed values and names are cut to this many characters in messages.
inline constexpr std::size_t kMaxEchoChars = 200;

// Throws InputError unless `file` is a regular file (after following symlinks) of at most
// max_bytes: not there, a folder, a FIFO, a device, a symlink loop or too large. `what` names the
// file's role in the message ("the problem file").
void checkInputFile(const std::string& file, const std::string& what, std::size_t max_bytes = kMaxInputFileBytes);
// checkInputFile, then the whole content (read errors are InputErrors too).
std::string readInputFile(const std::string& file, const std::string& what, std::size_t max_bytes = kMaxInputFileBytes);

// Parses JSON text strictly: InputError("<source>: ...") on a syntax error, a number outside
// double range (naming the field), nesting deeper than kMaxJsonDepth, or a key given twice in one
// object (JSON leaves duplicates undefined; nlohmann would keep the last silently).
nlohmann::json parseJsonInput(const std::string& text, const std::string& source);

// v.dump(), cut to kMaxEchoChars with the full length noted; never throws (invalid UTF-8 is
// replaced).
std::string shortJson(const nlohmann::json& v);
// s cut to kMaxEchoChars with the full length noted.
std::string shortText(const std::string& s);

// A number written in JSON's grammar (optional '-', digits, optional fraction and exponent;
// surrounding blanks refused) whose value is finite and not rounded to zero or a subnormal: true
// and *x set, else false. strtod alone also takes hex ("0x10"), "inf", "nan" and silently turns
// "1e-400" into 0.
bool parseStrictNumber(const std::string& text, double* x);

}  // namespace tebench
