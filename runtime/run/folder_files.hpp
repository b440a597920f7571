// The files of a run folder, for its writer (run_folder.cpp) and its reader (run_files.cpp):
// a file's path in the folder and its whole text.  Private to the run room.
#pragma once

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "flexsim/run_files.hpp"

namespace flexsim::folder {

/// Bytes of a geometry.bin frame of `points` points in `dims` coordinates: x0.., dx.. in float32
/// (geometry.json's frame_bytes, written and checked by this one rule)
inline std::size_t geometry_frame_bytes(int dims, std::size_t points) { return 2 * dims * sizeof(float) * points; }

inline std::string path_in(const std::string& dir, const std::string& name) {
  return (std::filesystem::path(dir) / name).string();
}

/// The whole file p into text; false if it cannot be opened or read.
inline bool read_text(const std::filesystem::path& p, std::string& text) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return false;
  std::ostringstream s;
  s << in.rdbuf();
  text = s.str();
  return !in.bad();
}

/// File p's text from byte `from` on (0: the whole file) after its first line and its newline
/// (`keep_first_line`); false if it cannot be opened or read.  What a follower has read already
/// is not read again.
inline bool read_text_from(const std::filesystem::path& p, long from, bool keep_first_line, std::string& text) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return false;
  text.clear();
  if (from > 0 && keep_first_line) {
    std::getline(in, text);
    text += '\n';
  }
  if (from > 0) in.seekg(from);
  std::ostringstream s;
  s << in.rdbuf();
  text += s.str();
  return !in.bad();
}

/// The whole file p, or a FolderError naming it, the system's reason and the remedy.
inline std::string read_file(const std::filesystem::path& p, const std::string& remedy) {
  std::string text;
  if (!read_text(p, text)) throw FolderError(p.string() + ": cannot read (" + std::strerror(errno) + ")" + remedy);
  return text;
}

/// The newer of DIR/NAME.partial (a run going on or killed) and DIR/NAME.
inline std::string newest(const std::string& dir, const std::string& name) {
  const std::string partial = path_in(dir, name + ".partial");
  std::error_code ec;
  return std::filesystem::exists(partial, ec) ? partial : path_in(dir, name);
}

}   // namespace flexsim::folder
