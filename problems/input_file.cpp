#include "problems/input_file.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <vector>

namespace tebench {

namespace fs = std::filesystem;
using nlohmann::json;

void checkInputFile(const std::string& file, const std::string& what, std::size_t max_bytes) {
  std::error_code ec;
  const fs::file_status st = fs::status(file, ec);
  if (ec == std::errc::no_such_file_or_directory || st.type() == fs::file_type::not_found)
    throw InputError(shortText(file) + ": cannot open " + what + " (no such file)");
  if (ec) throw InputError(shortText(file) + ": cannot open " + what + " (" + ec.message() + ")");
  if (st.type() == fs::file_type::directory) throw InputError(shortText(file) + ": " + what + " is a folder");
  if (st.type() != fs::file_type::regular)
    throw InputError(shortText(file) + ": " + what + " is not a regular file (a FIFO, device or socket is refused)");
  const std::uintmax_t size = fs::file_size(file, ec);
  if (ec) throw InputError(shortText(file) + ": cannot open " + what + " (" + ec.message() + ")");
  if (size > max_bytes)
    throw InputError(shortText(file) + ": " + what + " has " + std::to_string(size) +
                     " bytes, more than the limit of " + std::to_string(max_bytes) + " bytes");
}

std::string readInputFile(const std::string& file, const std::string& what, std::size_t max_bytes) {
  checkInputFile(file, what, max_bytes);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(shortText(file) + ": cannot open " + what);
  // Read at most one byte beyond the limit: the size checked above may change before the read.
  std::string text;
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text.append(buf, static_cast<std::size_t>(in.gcount()));
    if (text.size() > max_bytes)
      throw InputError(shortText(file) + ": " + what + " is larger than the limit of " + std::to_string(max_bytes) +
                       " bytes");
  }
  if (in.bad()) throw InputError(shortText(file) + ": reading " + what + " failed");
  return text;
}

namespace {

// Where the parser is: one frame per open object or array, for the field path in messages and
// the keys seen in each object.
struct Frame {
  bool object = false;
  std::string key;        // the current key (objects)
  std::size_t index = 0;  // the current element (arrays)
  std::set<std::string> keys;
};

std::string fieldPath(const std::vector<Frame>& frames) {
  std::string p;
  for (const Frame& f : frames) {
    if (f.object) {
      if (f.key.empty() && f.keys.empty()) continue;
      if (!p.empty()) p += '.';
      p += f.key;
    } else {
      p += '[';
      p += std::to_string(f.index);
      p += ']';
    }
  }
  return p;
}

}  // namespace

json parseJsonInput(const std::string& text, const std::string& source) {
  std::vector<Frame> frames;
  auto fail = [&](const std::string& why) -> void {
    const std::string field = fieldPath(frames);
    std::string msg = source;
    msg += ": ";
    if (!field.empty()) {
      msg += "field '";
      msg += shortText(field);
      msg += "': ";
    }
    msg += why;
    throw InputError(msg);
  };
  // An element of the innermost array is complete: the next one has the next index.
  auto elementDone = [&]() {
    if (!frames.empty() && !frames.back().object) ++frames.back().index;
  };
  const json::parser_callback_t cb = [&](int depth, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
      case json::parse_event_t::array_start:
        if (depth >= kMaxJsonDepth)
          fail("nested deeper than " + std::to_string(kMaxJsonDepth) + " levels (refused: no input needs that)");
        frames.push_back(Frame{event == json::parse_event_t::object_start, "", 0, {}});
        break;
      case json::parse_event_t::key: {
        Frame& f = frames.back();
        f.key = parsed.get<std::string>();
        if (!f.keys.insert(f.key).second)
          fail("the key appears twice in one object (JSON keys must be unique; which one counts would be a guess)");
        break;
      }
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        frames.pop_back();
        elementDone();
        break;
      case json::parse_event_t::value:
        elementDone();
        break;
    }
    return true;
  };
  try {
    return json::parse(text, cb);
  } catch (const json::parse_error& e) {
    fail(std::string("not valid JSON: ") + e.what());
  } catch (const json::exception& e) {
    // out_of_range.406: a number beyond double range (1e999).
    fail(std::string("not a valid number: ") + e.what());
  }
  return json();  // not reached: fail throws
}

std::string shortText(const std::string& s) {
  if (s.size() <= kMaxEchoChars) return s;
  std::size_t cut = kMaxEchoChars;
  while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xC0) == 0x80) --cut;  // not inside a UTF-8 sequence
  return s.substr(0, cut) + "... (" + std::to_string(s.size()) + " characters)";
}

std::string shortJson(const json& v) {
  // A long string is cut before dumping: a 100 MB value is not copied whole.
  if (v.is_string() && v.get_ref<const std::string&>().size() > kMaxEchoChars) {
    std::string q = "\"";
    q += shortText(v.get_ref<const std::string&>());
    q += '"';
    return q;
  }
  return shortText(v.dump(-1, ' ', false, json::error_handler_t::replace));
}

bool parseStrictNumber(const std::string& text, double* x) {
  static const std::regex kJsonNumber(R"(-?(0|[1-9][0-9]*)(\.[0-9]+)?([eE][+-]?[0-9]+)?)");
  if (text.size() > 400 || !std::regex_match(text, kJsonNumber)) return false;
  errno = 0;
  const double v = std::strtod(text.c_str(), nullptr);
  if (errno == ERANGE || !std::isfinite(v)) return false;  // overflow, or underflow to 0 / a subnormal
  *x = v;
  return true;
}

}  // namespace tebench
