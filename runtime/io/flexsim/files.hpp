// Files that appear under their name only once complete (temp file + rename), and the bit of
// JSON text building that run.json and wp.json need.
#pragma once

#include <cstdio>
#include <string>

namespace flexsim {

/// A file that appears under its name only once complete: written to NAME.partial, renamed by
/// commit().  A killed run leaves only the .partial file.
class AtomicFile {
 public:
  explicit AtomicFile(std::string path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  std::FILE* get() { return f_; }
  void commit();   ///< flush, close, rename; throws std::runtime_error on an I/O error

 private:
  std::string path_, tmp_;
  std::FILE* f_ = nullptr;
};

/// Writes `text` to `path` atomically.
void write_file_atomic(const std::string& path, const std::string& text);

}   // namespace flexsim
