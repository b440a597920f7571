// A run's folder on disk: the folder rule, whole CSV rows and geometry frames, checkpoints of
// state.txt and run.json (run_folder.hpp).
#include "flexsim/run_folder.hpp"

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>

#include <sys/file.h>
#include <unistd.h>

#include "flexsim/json.hpp"

#include "folder_files.hpp"

namespace flexsim {

namespace fs = std::filesystem;
using folder::path_in;
using folder::read_text;

// ---- the run folder ---------------------------------------------------------------------------

namespace {
const char* const kRunFiles[] = {"run.json", "timeseries.csv", "state.txt", "geometry.json", "geometry.bin",
                                  "vibration.json"};
const char* const kRunFigures[] = {".png", ".gif", ".mp4"};   // tools/plot.py's figures, flexsim animate's animations
const char* const kViewPage = "view.html";

/// Deletes DIR/NAME and DIR/NAME.partial if they are there.
void remove_output(const std::string& dir, const std::string& name) {
  std::error_code ec;
  for (const std::string& n : {name, name + ".partial"}) {
    const fs::path p = fs::path(dir) / n;
    if (fs::exists(fs::symlink_status(p, ec)) && !fs::remove(p, ec) && ec) {
      throw FolderError("output folder " + dir + ": cannot delete " + p.string() + ": " + ec.message());
    }
  }
}

/// The folder rule (run.hpp): DIR made if need be; another run's files refused, or deleted by force.
void prepare_folder(const std::string& dir, bool force, bool continuing_here) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
    throw FolderError("output folder " + dir + ": exists and is not a folder");
  }
  fs::create_directories(dir, ec);
  if (ec) throw FolderError("output folder " + dir + ": cannot be made: " + ec.message());
  if (continuing_here) return;
  // a run leaves run.json from its start on (a killed one: "running"); a .partial file alone
  // is an unfinished write that recorded nothing, and is overwritten
  std::vector<fs::path> found, partial;
  for (const char* name : kRunFiles) {
    if (fs::exists(fs::path(dir) / name, ec)) found.push_back(fs::path(dir) / name);
    if (fs::exists(fs::symlink_status(fs::path(dir) / (std::string(name) + ".partial"), ec))) {
      partial.push_back(fs::path(dir) / (std::string(name) + ".partial"));
    }
  }
  if (found.empty()) return;
  if (!force) {
    throw FolderError("output folder " + dir + " holds another run (" + found.front().filename().string() +
                      "): give --force to replace it, another folder, or --from " + dir + " to continue it");
  }
  found.insert(found.end(), partial.begin(), partial.end());
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const fs::path ext = e.path().extension();   // figures and animations of the old run
    for (const char* figure : kRunFigures) {
      if (ext == figure) found.push_back(e.path());
    }
  }
  for (const fs::path& p : found) {
    if (!fs::remove(p, ec) && ec)
      throw FolderError("output folder " + dir + ": cannot delete " + p.string() + ": " + ec.message());
  }
}

/// Appends n bytes to f with one write; on a failure f is cut back to its `*written` bytes, its
/// whole rows or frames, and the reason is returned ("" when written).
std::string append_whole(std::FILE* f, const std::string& path, const char* data, std::size_t n, long* written) {
  if (std::fwrite(data, 1, n, f) == n) {
    *written += static_cast<long>(n);
    return "";
  }
  const std::string why = "cannot write " + path + ": " + std::strerror(errno);
  if (ftruncate(fileno(f), *written) != 0)
    return why + " (nor cut it back to its whole rows: " + std::strerror(errno) + ")";
  return why;
}

/// A run writes geometry.bin and geometry.json when its rows sample members (output.geometry_points).
bool writes_geometry(const Simulation& run) { return !run.output_rows().members().empty(); }

bool same_folder(const std::string& a, const std::string& b) {
  std::error_code ec;
  return fs::exists(a, ec) && fs::exists(b, ec) && fs::equivalent(a, b, ec);
}
}   // namespace

std::string force_deletes() {
  std::string s;
  for (const char* name : kRunFiles) s += (s.empty() ? "" : ", ") + std::string(name);
  std::string figures;
  for (const char* ext : kRunFigures) figures += (figures.empty() ? "*" : ", *") + std::string(ext);
  return s + " (and their .partial files), " + kViewPage + " and " + figures;
}

std::vector<std::string> run_folder_files(const Simulation& run) {
  std::vector<std::string> files;
  for (const std::string name : kRunFiles) {
    if (name.rfind("geometry.", 0) == 0 && !writes_geometry(run)) continue;
    if (name == "vibration.json" && !run.vibration()) continue;
    files.push_back(name);
  }
  return files;
}

RunFolder::RunFolder(const std::string& dir, const std::vector<std::string>& columns, bool force,
                     const PreviousRun* previous)
    : dir_(dir), json_path_(path_in(dir, "run.json")), state_path_(path_in(dir, "state.txt")) {
  std::string header;
  for (std::size_t i = 0; i < columns.size(); ++i) header += (i ? "," : "") + columns[i];
  if (previous && previous->header != header) {
    throw FolderError(path_in(previous->dir, "timeseries.csv") +
                      ": its columns are not this run's: continue with its " +
                      "output settings (--full, the scene's output.full), or is it another scene?");
  }
  prepare_folder(dir, force, previous && same_folder(previous->dir, dir));
  if (previous) previous_dir_ = previous->dir, previous_rows_ = previous->state.rows;
  remove_output(dir, kViewPage);   // a page of the folder's earlier rows (flexsim view DIR draws it again)
  try {
    csv_ = std::make_unique<AtomicFile>(path_in(dir, "timeseries.csv"));
  } catch (const std::runtime_error& e) {
    throw FolderError("output folder " + dir + ": " + e.what());
  }
  std::setvbuf(csv_->get(), nullptr, _IONBF, 0);   // flush_rows() writes whole rows with one write()
  // the sign that this run is being written (run_being_written()): a shared lock on the rows'
  // .partial file, taken before run.json is, and let go when it closes, however the process ends
  flock(fileno(csv_->get()), LOCK_SH);
  buffer_ = header + "\n";
  if (previous) {
    for (const std::string& r : previous->rows) buffer_ += r + "\n";
  }
  flush_rows();
}

void RunFolder::write_row(const std::vector<double>& row) {
  char buf[32];
  for (std::size_t i = 0; i < row.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%s%.15g", i ? "," : "", row[i]);
    buffer_ += buf;
  }
  buffer_ += '\n';
  // every 64 KiB, and at least every second for a reader watching the run (flexsim view)
  if (buffer_.size() >= (1 << 16) || std::chrono::steady_clock::now() - flushed_ >= std::chrono::seconds(1))
    flush_rows();
}

void RunFolder::flush_rows() {
  flushed_ = std::chrono::steady_clock::now();
  if (!write_error_.empty()) throw FolderError(write_error_);   // nothing more after a failed write
  if (geo_ && !geo_buffer_.empty()) {   // whole frames, with one write
    const std::string why = append_whole(geo_->get(), path_in(dir_, "geometry.bin.partial"), geo_buffer_.data(),
                                         geo_buffer_.size(), &geo_bytes_);
    if (!why.empty()) broken(why);
    geo_buffer_.clear();
  }
  if (buffer_.empty()) return;
  const std::string why =
      append_whole(csv_->get(), path_in(dir_, "timeseries.csv.partial"), buffer_.data(), buffer_.size(), &csv_bytes_);
  if (!why.empty()) broken(why);
  buffer_.clear();
}

void RunFolder::broken(const std::string& why) {
  write_error_ = why;
  throw FolderError(why);
}

// ---- geometry.bin and geometry.json -------------------------------------------------------------

std::string geometry_layout(const Simulation& run) {
  const OutputRows& rows = run.output_rows();
  const std::vector<Member>& members = rows.members();
  if (members.empty()) return "";
  const int points = geometry_points(members);
  Json list = Json::array();
  int offset = 0;
  for (const Member& mb : members) {
    list.push_back({{"name", mb.name},
                    {"kind", member_kind_name(mb.kind)},
                    {"unit", mb.unit + 1},
                    {"offset", offset},
                    {"points", mb.points}});
    offset += mb.points;
  }
  Json h;
  h["format"] = "flexsim-geometry 1";
  h["scene_name"] = run.desc().name;
  h["system_digest"] = run.run_state().system_digest;
  const EnvType env = run.desc().env.type;
  h["environment"] = env == EnvType::Orbit ? "orbit" : env == EnvType::Free ? "free" : "ground";
  h["frame"] = frame_name(rows.settings().frame);
  h["origin"] = "D_1, the platform's frame origin (the ground point on a ground scene)";
  h["units"] = "m";
  h["dtype"] = "float32 little-endian";
  // a planar run's header has no dims (two coordinates a point, as before there were three)
  const int dims = rows.geometry_dims();
  if (dims == 3) h["dims"] = 3;
  h["values_per_point"] = dims == 3 ? Json{"x0", "y0", "z0", "dx", "dy", "dz"} : Json{"x0", "y0", "dx", "dy"};
  h["beam_points"] = rows.settings().geometry_points;
  h["points"] = points;
  h["frame_bytes"] = folder::geometry_frame_bytes(dims, points);
  h["output_dt"] = run.settings().output_dt;
  h["members"] = list;
  return h.dump(2);
}

namespace {
/// A geometry header's layout: the header without its frames and times, or nullopt if `text`
/// is not a JSON object
std::optional<Json> layout_of(const std::string& text) {
  Json h = Json::parse(text, nullptr, false);
  if (h.is_discarded() || !h.is_object()) return std::nullopt;
  h.erase("frames");
  h.erase("times");
  return h;
}

/// A layout's frame_bytes (geometry_layout() writes it)
std::size_t frame_bytes_of(const Json& layout) { return layout.at("frame_bytes").get<std::size_t>(); }

/// check_geometry_continues for a geometry of `layout`: the previous header's times of the state's rows
std::vector<double> check_layout_continues(const std::string& layout, const PreviousRun& previous) {
  const std::string head_path = path_in(previous.dir, "geometry.json");
  std::string old;
  const std::optional<Json> mine = layout_of(layout);
  std::optional<Json> theirs;
  if (read_text(head_path, old)) theirs = layout_of(old);
  if (!mine || !theirs || *mine != *theirs) {
    throw FolderError(head_path +
                      ": missing or of another layout (members, frame, points): the earlier frames "
                      "cannot be continued; continue with the run's --geometry-points and --frame, or 0 for none");
  }
  const std::string bin = folder::newest(previous.dir, "geometry.bin");
  std::error_code ec;
  const auto size = fs::file_size(bin, ec);
  const std::size_t need = static_cast<std::size_t>(previous.state.rows) * frame_bytes_of(*mine);
  if (ec || size < need) {
    throw FolderError(bin + ": fewer than the " + std::to_string(previous.state.rows) + " frames of the state");
  }
  // the earlier frames' times are the earlier rows' (t_k = k output_dt up to the state)
  const Json all = Json::parse(old);
  const auto times = all.find("times");
  std::vector<double> t;
  for (long k = 0; times != all.end() && times->is_array() && k < static_cast<long>(times->size()) &&
                   k < previous.state.rows && (*times)[k].is_number();
       ++k) {
    t.push_back((*times)[k].get<double>());
  }
  if (static_cast<long>(t.size()) < previous.state.rows)
    throw FolderError(head_path + ": fewer times than the state's rows");
  return t;
}

/// t as the CSV's rows write it (%.15g): the header's times are the rows' t column
double as_written(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.15g", t);
  return std::strtod(buf, nullptr);
}
}   // namespace

void check_geometry_continues(const Simulation& run, const PreviousRun& previous) {
  if (run.output_rows().members().empty()) return;
  check_layout_continues(geometry_layout(run), previous);
}

void RunFolder::begin_geometry(const std::string& layout, std::size_t frame_floats) {
  const std::optional<Json> head = layout_of(layout);
  if (!head) throw FolderError("output folder " + dir_ + ": the geometry's layout is not a JSON object");
  const auto bytes = head->find("frame_bytes");
  if (bytes == head->end() || !bytes->is_number_unsigned() || *bytes != frame_floats * sizeof(float)) {
    throw FolderError("output folder " + dir_ + ": the geometry's layout has frame_bytes " +
                      (bytes == head->end() ? std::string("none") : bytes->dump()) + ", its frames " +
                      std::to_string(frame_floats * sizeof(float)));
  }
  geo_head_ = head->dump();
  geo_frame_floats_ = frame_floats;
  geo_times_.clear();
  if (!previous_dir_.empty()) {
    // a continued run: the earlier frames first, from a geometry of the same layout
    PreviousRun p;
    p.dir = previous_dir_;
    p.state.rows = previous_rows_;
    geo_times_ = check_layout_continues(layout, p);
    const std::string bin = folder::newest(previous_dir_, "geometry.bin");
    std::ifstream in(bin, std::ios::binary);
    std::vector<char> frames(static_cast<std::size_t>(previous_rows_) * frame_floats * sizeof(float));
    if (!in.read(frames.data(), static_cast<std::streamsize>(frames.size()))) {
      throw FolderError(bin + ": fewer than the " + std::to_string(previous_rows_) + " frames of the state");
    }
    geo_buffer_ = std::move(frames);
  }
  // opened after the earlier frames are read: a run continued in its own folder replaces its own .partial
  try {
    geo_ = std::make_unique<AtomicFile>(path_in(dir_, "geometry.bin"));
  } catch (const std::runtime_error& e) {
    throw FolderError("output folder " + dir_ + ": " + e.what());
  }
  std::setvbuf(geo_->get(), nullptr, _IONBF, 0);
  write_geometry_header();
}

void RunFolder::write_geometry(const float* frame, double t) {
  const char* p = reinterpret_cast<const char*>(frame);   // float32 little-endian on this machine
  geo_buffer_.insert(geo_buffer_.end(), p, p + geo_frame_floats_ * sizeof(float));
  geo_times_.push_back(as_written(t));
  if (geo_buffer_.size() >= (1 << 20)) flush_rows();
}

void RunFolder::write_geometry_header() {
  Json h = Json::parse(geo_head_);
  h["frames"] = geo_times_.size();
  h["times"] = geo_times_;
  write_file_atomic(path_in(dir_, "geometry.json"), json_text(h));
}

void RunFolder::checkpoint(const std::string& state, const std::string& run_json) {
  flush_rows();
  try {
    if (geo_) write_geometry_header();
    if (!state.empty()) write_file_atomic(state_path_, state);
    write_file_atomic(json_path_, run_json);
  } catch (const std::runtime_error& e) {
    broken(e.what());
  }
}

void RunFolder::finish(const std::string& state, const std::string& run_json) {
  if (!write_error_.empty()) {
    // a write failed: the files stay as a killed run's (whole rows and frames in the .partial
    // files, state.txt of the last checkpoint, which they hold, for --from), run.json says why
    try {
      write_file_atomic(json_path_, run_json);
    } catch (const std::runtime_error& e) {
      throw FolderError(std::string(e.what()) + " (after " + write_error_ + ")");
    }
    return;
  }
  flush_rows();
  try {
    csv_->commit();
    if (geo_) geo_->commit();
  } catch (const std::runtime_error& e) {
    broken(e.what());
  }
  checkpoint(state, run_json);
}

/// vibration.json: the LQR's design (vibration.hpp) of a run with control.vibration; a run
/// without it continued in its own folder deletes the earlier run's.
void write_vibration(const std::string& dir, const Simulation& run) {
  if (!run.vibration()) return remove_output(dir, "vibration.json");
  write_file_atomic(path_in(dir, "vibration.json"), json_text(run.vibration()->json()));
}

void write_run_folder(const std::string& dir, const Simulation& run, const RunSource& source, bool force) {
  RunFolder folder(dir, run.columns(), force);
  write_vibration(dir, run);
  const std::string layout = geometry_layout(run);
  const std::size_t floats = run.output_rows().geometry().size();   // a frame's
  if (!layout.empty()) folder.begin_geometry(layout, floats);
  for (std::size_t r = 0; r < run.rows().size(); ++r) {
    folder.write_row(run.rows()[r]);
    if (!layout.empty()) folder.write_geometry(run.kept_geometry().data() + r * floats, run.rows()[r][0]);
  }
  folder.finish(state_text(run.run_state()), run.run_json(source));
}

RunStatus run_in_folder(Simulation& run, RunFolder& folder, const RunSource& source, double checkpoint_every,
                        const Simulation::RowCallback& on_row) {
  run.keep_rows(false);
  write_vibration(folder.dir(), run);
  const bool geometry = writes_geometry(run);
  if (geometry) {
    folder.begin_geometry(geometry_layout(run), run.output_rows().geometry().size());
  } else {   // a run continued in its own folder without geometry: the earlier run's would be stale
    remove_output(folder.dir(), "geometry.bin");
    remove_output(folder.dir(), "geometry.json");
  }
  run.on_row([&](const std::vector<double>& row) {   // a write that fails here fails the run (advance())
    folder.write_row(row);
    if (geometry) folder.write_geometry(run.output_rows().geometry().data(), row[0]);
    if (on_row) on_row(row);
  });
  const auto checkpoint = [&] { folder.checkpoint(state_text(run.run_state()), run.run_json(source)); };
  try {
    // the first row (none for a resumed run), then a "running" run.json and state
    if (run.advance(run.t()) == RunStatus::Running) checkpoint();
    const double every = checkpoint_every > 0 ? checkpoint_every : std::numeric_limits<double>::infinity();
    double next = (std::floor(run.t() / every) + 1) * every;
    while (run.status() == RunStatus::Running && run.advance(std::min(next, run.t_end())) == RunStatus::Running) {
      checkpoint();
      while (next <= run.t()) next += every;
    }
    folder.finish(state_text(run.run_state()), run.run_json(source));
  } catch (const std::exception& e) {   // a file that cannot be written ends the run, failed, and run.json says so
    if (run.status() != RunStatus::Failed) run.fail(e.what());
    folder.finish(state_text(run.run_state()), run.run_json(source));
  }
  return run.status();
}

}   // namespace flexsim
