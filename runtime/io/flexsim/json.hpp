// The project's one JSON library (nlohmann-json, ordered: keys stay in the order they are set)
// and the one way its files are written.
#pragma once

#include <algorithm>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

namespace flexsim {

using Json = nlohmann::ordered_json;

/// `j` as a file's text: indented by 2, UTF-8 as it is (a byte that is not UTF-8 becomes U+FFFD
/// rather than an exception), newline-terminated; `indent` -1: one line, no newline.  Numbers
/// are the shortest text that parses back to the same double; NaN and infinities are null.
inline std::string json_text(const Json& j, int indent = 2) {
  std::string s = j.dump(indent, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
  return indent < 0 ? s : s + "\n";
}

/// `text`, the content of the file `path`, parsed; throws std::runtime_error
/// "PATH:LINE: not JSON: why" (the line of the first byte nlohmann could not read).
inline Json parse_json_text(const std::string& text, const std::string& path) {
  try {
    return Json::parse(text);
  } catch (const Json::parse_error& e) {
    const std::size_t at = std::min<std::size_t>(e.byte, text.size());
    const long line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(at), '\n');
    const std::string what = e.what(), after = ": ";
    const std::size_t why = what.find(after, what.find("column"));   // nlohmann's "... at line L, column C: why"
    throw std::runtime_error(path + ":" + std::to_string(line) +
                             ": not JSON: " + (why == std::string::npos ? what : what.substr(why + after.size())));
  }
}

}   // namespace flexsim
