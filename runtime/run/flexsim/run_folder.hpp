// A run's folder (run_folder.cpp): the folder rule, whole rows and frames, checkpoints; a
// Simulation run into one.  Its reader is run_files.hpp.
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "flexsim/files.hpp"
#include "flexsim/run.hpp"
#include "flexsim/run_files.hpp"

namespace flexsim {

/// A run's folder.  The folder rule: DIR is created if need be; a DIR that holds another run
/// (run.json, timeseries.csv, state.txt, geometry.json or geometry.bin) is refused unless
/// `force`, which deletes them, their .partial files and the figures and animations beside them
/// (*.png, *.gif, *.mp4: tools/plot.py's, made from that run).  view.html, a page of the folder's earlier rows, is
/// deleted whenever a run starts in DIR (continued or not).
/// Continuing a run (`previous`: its rows come first) into its own folder needs no force.
///   timeseries.csv   written to timeseries.csv.partial in whole rows (a row buffer flushed
///                    with one write every 64 KiB and at least every second), renamed by
///                    finish(); a killed run leaves whole rows.
///   state.txt        the state at the last checkpoint or at the end (state_text()).
///   run.json         written at the start and at every checkpoint with status "running",
///                    and by finish() with the final status.
///   geometry.bin     with begin_geometry(): one frame of float32 per row (OutputRows::geometry),
///                    written and renamed like timeseries.csv; geometry.json, its header
///                    (docs/outputs.md), at the start, at every checkpoint and by finish().
/// A run without geometry continued in its own folder deletes the earlier run's.
/// Every file is replaced atomically (temp file + rename).
class RunFolder {
 public:
  /// Throws FolderError (the folder rule, a folder that cannot be made or written, or a
  /// previous run with other columns).
  RunFolder(const std::string& dir, const std::vector<std::string>& columns, bool force = false,
            const PreviousRun* previous = nullptr);
  void write_row(const std::vector<double>& row);   ///< "%.15g", comma-separated
  /// Flushes the rows, then writes state.txt (unless `state` is empty) and run.json (both
  /// describing the same time).
  void checkpoint(const std::string& state, const std::string& run_json);
  void finish(const std::string& state, const std::string& run_json);
  /// Without a state (rows saved from elsewhere, e.g. a Python result): no state.txt.
  void finish(const std::string& run_json) { finish("", run_json); }
  const std::string& dir() const { return dir_; }
  /// Why a write of the run's files failed ("" while none has): every later write is refused,
  /// and finish() writes run.json alone, leaving the whole rows and frames written so far in the
  /// .partial files and state.txt of the last checkpoint, as a killed run's (--from continues it).
  const std::string& write_error() const { return write_error_; }

  /// Starts geometry.bin, frames of `frame_floats` floats (the layout's frame_bytes, else refused),
  /// with geometry.json from `layout`
  /// (geometry_layout() of the run, or a geometry.json, whose frames and times are left out:
  /// Python's Result.save of a folder it loaded); a continued run's earlier frames are copied from the
  /// previous folder's geometry.bin (or .partial), which must have the same layout.  Throws
  /// FolderError.
  void begin_geometry(const std::string& layout, std::size_t frame_floats);
  /// Appends the frame of the row at t (frame_floats floats: per point x0, y0, dx, dy, or
  /// x0, y0, z0, dx, dy, dz with dims 3).
  void write_geometry(const float* frame, double t);

 private:
  /// Rows and frames written with one write each; a failed write cuts its file back to whole
  /// rows or frames and breaks the folder (write_error()).
  void flush_rows();
  [[noreturn]] void broken(const std::string& why);
  void write_geometry_header();
  std::string dir_, json_path_, state_path_;
  std::unique_ptr<AtomicFile> csv_;
  std::string buffer_;
  std::chrono::steady_clock::time_point flushed_;   // the last flush_rows()
  std::string previous_dir_;
  long previous_rows_ = 0;
  std::unique_ptr<AtomicFile> geo_;
  std::string geo_head_;   // geometry.json without its frames and times (the layout's JSON)
  std::size_t geo_frame_floats_ = 0;
  std::vector<double> geo_times_;
  std::vector<char> geo_buffer_;
  long csv_bytes_ = 0, geo_bytes_ = 0;   // written whole
  std::string write_error_;
};

/// What --force deletes of the run in a folder (the folder rule above), as the help and the README
/// say it: "run.json, timeseries.csv, ... (and their .partial files), view.html and *.png, ...".
std::string force_deletes();

/// The files `run` leaves in its folder, in the folder rule's order (the list --force deletes):
/// run.json, timeseries.csv, state.txt, geometry.json and geometry.bin with geometry, vibration.json
/// with control.vibration; what `flexsim run`'s summary lists.
std::vector<std::string> run_folder_files(const Simulation& run);

/// geometry.json without its frames and times (members, frame, points, the scene and its
/// digest), a JSON object's text: what two runs' geometries share to continue one another; ""
/// when `run` has no geometry.
std::string geometry_layout(const Simulation& run);

/// Whether `run`'s geometry can continue the previous run's (the same layout, and its frames and
/// times up to the state): nothing to check without geometry.  Throws FolderError.
void check_geometry_continues(const Simulation& run, const PreviousRun& previous);

/// Writes a run's kept rows (and their geometry frames), state and run.json into DIR (RunFolder).
void write_run_folder(const std::string& dir, const Simulation& run, const RunSource& source, bool force = false);

/// Runs `run` to its end into `folder`: rows as they come (and to `on_row`, if set), a
/// checkpoint (state.txt and a "running" run.json) at the first output row at or after every
/// multiple of `checkpoint_every` s (0: none) and at the start, then finish().  Returns the status.
RunStatus run_in_folder(Simulation& run, RunFolder& folder, const RunSource& source, double checkpoint_every = 0,
                        const Simulation::RowCallback& on_row = {});

}   // namespace flexsim
