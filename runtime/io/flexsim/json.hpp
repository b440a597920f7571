// The project's one JSON library (nlohmann-json, ordered: keys stay in the order they are set)
// and the one way its files are written.
#pragma once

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

}  // namespace flexsim
