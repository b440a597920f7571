// A run folder read back: its state and rows to continue it (read_previous_run), its files for
// drawing (read_run_files: flexsim view, flexsim animate), and whether a run is writing it.
#include "flexsim/run_files.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include "flexsim/json.hpp"

#include "folder_files.hpp"

namespace flexsim {

namespace fs = std::filesystem;
using folder::path_in;
using folder::read_file;
using folder::read_text;

PreviousRun read_previous_run(const std::string& dir) {
  PreviousRun p;
  p.dir = dir;
  const std::string state_path = path_in(dir, "state.txt");
  const std::string state_text = read_file(state_path, ": not a folder of a run to continue");
  try {
    p.state = parse_state(state_text, state_path);
  } catch (const std::invalid_argument& e) {
    throw FolderError(e.what());
  }
  // an unfinished run (killed) leaves its newer rows in the .partial file
  const std::string csv = folder::newest(dir, "timeseries.csv");
  std::ifstream in(csv);
  if (!in) throw FolderError(csv + ": cannot read (" + std::strerror(errno) + ")");
  std::getline(in, p.header);
  for (std::string line; static_cast<long>(p.rows.size()) < p.state.rows && std::getline(in, line);) {
    p.rows.push_back(line);
  }
  if (static_cast<long>(p.rows.size()) < p.state.rows) {
    throw FolderError(csv + ": " + std::to_string(p.rows.size()) + " rows, the state " + state_path + " follows " +
                      std::to_string(p.state.rows));
  }
  if (!p.rows.empty()) {   // the last row kept is the state's last output time (rows are "%.15g")
    const double t = std::strtod(p.rows.back().c_str(), nullptr);
    if (!(std::fabs(t - p.state.t_reached) <= 1e-12 * std::max(1.0, std::fabs(t)))) {
      char at[128];
      std::snprintf(at, sizeof at, "t = %.17g s, the state's at %.17g s", t, p.state.t_reached);
      throw FolderError(csv + ": row " + std::to_string(p.rows.size()) + " is at " + at +
                        ": the files are of different runs");
    }
  }
  return p;
}

// ---- a run folder read back (flexsim view, flexsim animate) ---------------------------------------

namespace {

const char* const kNoGeometry = ": the run wrote no geometry (run it again with --geometry-points K >= 2)";
const char* const kStale =
    ": the geometry is not of the run beside it (run it again, or with --force into a clean folder)";

/// The JSON object in the file `path` of text `text`, or a FolderError naming it (and the line
/// where it stops being JSON)
Json parse_json(const std::string& text, const std::string& path) {
  Json j;
  try {
    j = parse_json_text(text, path);
  } catch (const std::runtime_error& e) {
    throw FolderError(e.what());
  }
  if (!j.is_object()) throw FolderError(path + ": not a JSON object");
  return j;
}

/// j's string `key`, or "" if absent or not a string
std::string text_of(const Json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_string() ? it->get<std::string>() : "";
}

/// j's number `key`, or NaN if absent or not a number (null: a value that was not finite)
double number_of(const Json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : NAN;
}

/// "PATH:LINE: KEY" of the header text `text` at `key` (LINE: where the key is written, if it is)
std::string where(const std::string& hpath, const std::string& text, const char* key) {
  const std::size_t at = text.find("\"" + std::string(key) + "\"");
  if (at == std::string::npos) return hpath + ": " + key;
  return hpath + ":" + std::to_string(1 + std::count(text.begin(), text.begin() + at, '\n')) + ": " + key;
}

/// A header's frame layout against its dims: frame_bytes the frame of its points
/// (folder::geometry_frame_bytes), values_per_point 2 dims names, its members' points its points;
/// else the frames would be decoded as another layout's (garbage drawn)
void check_layout(const Json& head, const std::string& text, const std::string& hpath, int dims) {
  const double points = number_of(head, "points"), frame_bytes = number_of(head, "frame_bytes");
  if (!(points >= 1) || points != std::floor(points)) {
    throw FolderError(where(hpath, text, "points") + ": " + head.value("points", Json()).dump() +
                      ": not a whole number of points >= 1");
  }
  const std::size_t n = static_cast<std::size_t>(points), need = folder::geometry_frame_bytes(dims, n);
  if (frame_bytes != static_cast<double>(need)) {
    throw FolderError(where(hpath, text, "frame_bytes") + ": " + head["frame_bytes"].dump() + ", a frame of " +
                      std::to_string(n) + " points in " + std::to_string(dims) + " dims is " + std::to_string(need) +
                      " bytes (2 dims float32 a point): the header and its frames disagree");
  }
  const auto values = head.find("values_per_point");
  if (values != head.end() && (!values->is_array() || values->size() != static_cast<std::size_t>(2 * dims))) {
    throw FolderError(where(hpath, text, "values_per_point") + ": " + values->dump() + ": not " +
                      std::to_string(2 * dims) + " names, a point's values in " + std::to_string(dims) + " dims");
  }
  const auto members = head.find("members");
  double sum = 0;
  for (std::size_t m = 0; members != head.end() && members->is_array() && m < members->size(); ++m) {
    sum += number_of((*members)[m], "points");
  }
  if (members == head.end() || !members->is_array() || sum != points) {
    throw FolderError(where(hpath, text, "members") + ": their points add up to " + json_text(sum, -1) + ", not the " +
                      std::to_string(n) + " points of a frame");
  }
}

/// frames and frame_bytes of a geometry header, checked against the frames' file (a finished
/// run's holds them all; a partial run's, written after the header, may hold more); its layout checked
std::pair<long, long> geometry_size(const Json& head, const std::string& text, const std::string& hpath, int dims,
                                    const std::string& bin, const std::string& gpath, bool partial) {
  const double frames = number_of(head, "frames"), frame_bytes = number_of(head, "frame_bytes");
  if (text_of(head, "format") != "flexsim-geometry 1" || !(frame_bytes > 0) || !(frames >= 0)) {
    throw FolderError(hpath + ": not a flexsim geometry header (format \"flexsim-geometry 1\")");
  }
  check_layout(head, text, hpath, dims);
  const long n = static_cast<long>(frames), bytes = static_cast<long>(frame_bytes);
  if (!partial && static_cast<long>(bin.size()) != n * bytes) {
    throw FolderError(gpath + ": " + std::to_string(bin.size()) + " bytes, its header " + hpath + " says " +
                      std::to_string(n) + " frames of " + std::to_string(bytes));
  }
  return {n, bytes};
}

/// One run's files: the geometry's scene is run.json's, its system digest state.txt's (if there)
void check_one_run(const Json& head, const Json& run, const fs::path& d) {
  const std::string hpath = (d / "geometry.json").string();
  if (text_of(head, "scene_name") != text_of(run, "scene_name")) {
    throw FolderError(hpath + ": scene " + text_of(head, "scene_name") + ", run.json's " + text_of(run, "scene_name") +
                      kStale);
  }
  std::error_code ec;
  if (!fs::exists(d / "state.txt", ec)) return;
  std::string digest;
  try {
    digest = parse_state(read_file(d / "state.txt", ""), (d / "state.txt").string()).system_digest;
  } catch (const std::invalid_argument& e) {
    throw FolderError(e.what());
  }
  if (digest != text_of(head, "system_digest")) {
    throw FolderError(hpath + ": system digest " + text_of(head, "system_digest") + ", state.txt's " + digest + kStale);
  }
}

/// The CSV's columns and rows; every row of as many numbers as there are columns
/// `ends`: the text's offset after each row's line
void parse_csv(const std::string& text, const std::string& path, RunFiles& f, std::vector<long>& ends) {
  std::istringstream cs(text);
  std::string header;
  std::getline(cs, header);
  std::stringstream hs(header);
  for (std::string c; std::getline(hs, c, ',');) f.columns.push_back(c);
  for (std::string line; std::getline(cs, line);) {
    if (line.empty()) continue;
    ends.push_back(cs.eof() ? static_cast<long>(text.size()) : static_cast<long>(cs.tellg()));
    std::vector<double> r;
    std::stringstream ls(line);
    for (std::string v; std::getline(ls, v, ',');) {
      char* end = nullptr;
      r.push_back(std::strtod(v.c_str(), &end));
      if (v.empty() || *end != '\0') throw FolderError(path + ": not a number: '" + v + "'");
    }
    if (r.size() != f.columns.size()) {
      throw FolderError(path + ": a row of " + std::to_string(r.size()) + " values, " +
                        std::to_string(f.columns.size()) + " columns");
    }
    f.rows.push_back(std::move(r));
  }
}

/// The header's times against the rows', as far as they go (a partial run's header is of its
/// last checkpoint)
void check_times(const Json& head, const RunFiles& f, long frames, const std::string& hpath, const std::string& cpath) {
  const auto it = head.find("times");
  const Json times = it != head.end() && it->is_array() ? *it : Json::array();
  for (long k = f.first; k < std::min(frames, f.frames); ++k) {
    const double t = k < static_cast<long>(times.size()) && times[k].is_number() ? times[k].get<double>() : NAN;
    const double row_time = f.rows[k - f.first][0];
    if (!(std::fabs(t - row_time) <= 1e-9 * std::max(1.0, std::fabs(t)))) {
      char at[128];
      std::snprintf(at, sizeof at, "frame %ld at t = %.17g s, row %ld of ", k, t, k);
      char row_t[40];
      std::snprintf(row_t, sizeof row_t, " at %.17g s", row_time);
      throw FolderError(hpath + ": " + at + cpath + row_t + kStale);
    }
  }
}

/// read_run_files; `retry`: once more if a run ends (renames its .partial files) while being read
RunFiles read_run_files(const std::string& dir, bool partial_ok, ReadFrom from, bool retry) {
  const fs::path d(dir);
  RunFiles f;
  f.run_json = read_file(d / "run.json", "");
  const Json run = parse_json(f.run_json, (d / "run.json").string());
  // a run still going or killed: run.json says "running", its rows and frames so far are in the
  // .partial files (or, in the moment between their renaming and run.json's, in the final ones)
  f.status = text_of(run, "status");
  f.partial = f.status == "running";
  if (f.partial && !partial_ok) {
    throw FolderError((d / "run.json").string() +
                      ": status running: the run is still going or was killed, its frames " +
                      "are in geometry.bin.partial (flexsim view " + dir +
                      " draws them so far; continue a killed run " + "with flexsim run SCENE --from " + dir + ")");
  }
  const auto newest = [&](const char* name) { return f.partial ? folder::newest(dir, name) : path_in(dir, name); };
  const std::string gpath = newest("geometry.bin"), cpath = newest("timeseries.csv"),
                    hpath = path_in(dir, "geometry.json");
  // the header first: the frames it counts were written before it (RunFolder::checkpoint)
  f.geometry_json = read_file(hpath, kNoGeometry);
  const Json head = parse_json(f.geometry_json, hpath);
  // a planar run's header has no dims; a spatial run's says 3
  f.dims = head.contains("dims") ? (head["dims"] == 3 ? 3 : head["dims"] == 2 ? 2 : 0) : 2;
  if (f.dims == 0) throw FolderError(hpath + ": dims: " + head["dims"].dump() + ": not 2 (planar) or 3 (spatial)");
  const double bytes_said = number_of(head, "frame_bytes");
  std::error_code ec;
  if (!f.partial || !(bytes_said > 0) || fs::file_size(gpath, ec) < from.frame * bytes_said ||
      fs::file_size(cpath, ec) < static_cast<std::uintmax_t>(from.csv_bytes) || ec)
    from = {};   // a finished run, or files shorter than read before: read whole
  f.first = from.frame;
  std::string csv_text;
  if (!folder::read_text_from(gpath, static_cast<long>(from.frame * bytes_said), false, f.geometry_bin) ||
      !folder::read_text_from(cpath, from.csv_bytes, true, csv_text)) {
    if (f.partial && retry)
      return read_run_files(dir, partial_ok, from, false);   // a .partial renamed meanwhile: the run has just ended
    f.geometry_bin = read_file(gpath, kNoGeometry), csv_text = read_file(cpath, "");   // the error, naming the file
  }
  if (f.partial) csv_text.erase(csv_text.rfind('\n') + 1);   // whole lines only (npos + 1 = 0: none)
  const auto [frames, frame_bytes] =
      geometry_size(head, f.geometry_json, hpath, f.dims, f.geometry_bin, gpath, f.partial);
  check_one_run(head, run, d);
  std::vector<long> ends;   // the rows' ends in csv_text
  parse_csv(csv_text, cpath, f, ends);
  // a partial run: as many whole frames as it has whole rows (either file may be ahead of the other)
  f.frames = frames;
  f.frame_bytes = frame_bytes;
  if (f.partial) {
    const long read =
        std::min(static_cast<long>(f.geometry_bin.size()) / frame_bytes, static_cast<long>(f.rows.size()));
    f.frames = f.first + read;
    if (f.frames == 0) throw FolderError(gpath + ": no whole frame with its row yet (the run has just started?)");
    f.geometry_bin.resize(static_cast<std::size_t>(read * frame_bytes));
    f.rows.resize(static_cast<std::size_t>(read));
    // csv_text is the header's line, then the file from from.csv_bytes (or from after that line)
    const long header = static_cast<long>(csv_text.find('\n') + 1);
    const long start = from.csv_bytes > 0 ? from.csv_bytes : header;
    f.next = {f.frames, read > 0 ? start + ends[read - 1] - header : start};
  } else if (static_cast<long>(f.rows.size()) != frames) {
    throw FolderError(hpath + ": " + std::to_string(frames) + " frames, " + cpath + " " +
                      std::to_string(f.rows.size()) + " rows" + kStale);
  }
  check_times(head, f, frames, hpath, cpath);
  f.t_end = number_of(run, "t_end");
  f.fixed_step = fixed_step_method(text_of(run, "integrator"));
  return f;
}
}   // namespace

RunFiles read_run_files(const std::string& dir, bool partial_ok) { return read_run_files(dir, partial_ok, {}, true); }
RunFiles read_run_files(const std::string& dir, const ReadFrom& from) { return read_run_files(dir, true, from, true); }

bool run_being_written(const std::string& dir) {
  const int fd = ::open(path_in(dir, "timeseries.csv.partial").c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool held = flock(fd, LOCK_EX | LOCK_NB) != 0 && errno == EWOULDBLOCK;   // RunFolder's shared lock
  ::close(fd);   // and with it this test's lock, if it got one
  return held;
}

}   // namespace flexsim
