// A run folder read back (run_files.cpp): its state and rows to continue it, its files for
// drawing (flexsim view, flexsim animate), and whether a run is writing it now.  The folder's
// writer is run_folder.hpp.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "flexsim/state_file.hpp"

namespace flexsim {

/// The output folder refuses or cannot be written; what() names the folder and the reason.
class FolderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The rows and state of a run folder, to continue it: DIR/state.txt and the first state.rows
/// data lines of DIR/timeseries.csv (or its .partial).  Throws FolderError naming the file.
struct PreviousRun {
  std::string dir;
  RunState state;
  std::string header;   ///< the CSV's first line
  std::vector<std::string> rows;   ///< its data lines t_0 .. t_{rows-1}
};
PreviousRun read_previous_run(const std::string& dir);

/// A run folder read back for drawing: geometry.json and geometry.bin (texts), run.json, and the
/// CSV's columns and rows.  The one check that the files are of one run: the geometry's scene is
/// run.json's, its system digest state.txt's (if there), its size its header's, and its frames
/// the CSV's rows at the same times.  Throws FolderError naming the file and the reason.
/// A run still going or killed (run.json says "running", its frames in geometry.bin.partial) is
/// refused unless `partial_ok`; then its whole frames and rows so far are read (`partial`):
/// geometry.bin.partial up to its last whole frame, timeseries.csv.partial up to its last whole
/// line, as many of each as both have.  The header's frames and times, written at the last
/// checkpoint, may count fewer: its times are checked as far as they go.  Nothing is written.
/// How far a partial run's files have been read (RunFiles::next): a follower reads only what
/// came after (read_run_files' `from`)
struct ReadFrom {
  long frame = 0;   ///< the frames and rows before it
  long csv_bytes = 0;   ///< the CSV's bytes before its row `frame` (0: none read)
};

struct RunFiles {
  std::string geometry_json, geometry_bin, run_json;
  long first = 0;   ///< geometry_bin and rows are frames first .. frames - 1 (> 0: a partial run read `from`)
  ReadFrom next;   ///< where the frames and rows read end (a partial run's; read on from there)
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  long frames = 0, frame_bytes = 0;
  int dims = 2;   ///< coordinates a point: 2 (planar run), 3 (spatial run: geometry.json's dims)
  bool partial = false;   ///< the whole frames so far of a run still going or killed
  std::string status;   ///< run.json's status
  double t_end = NAN;   ///< run.json's t_end (s)
  bool fixed_step =
      false;   ///< run.json's integrator takes fixed steps (fixed_step_method()): max_step applies, not rtol
};
RunFiles read_run_files(const std::string& dir, bool partial_ok = false);
/// A partial run's frames and rows after `from` (an earlier read's next; all of them if its files
/// are now shorter), its headers and checks as above; a finished run's all.
RunFiles read_run_files(const std::string& dir, const ReadFrom& from);

/// Whether a process is writing the run in DIR now: RunFolder holds a shared lock (flock) on
/// DIR/timeseries.csv.partial from its start until the file is closed, which the system does
/// however the process ends (SIGKILL too).  False for a killed run, a finished one, or in the
/// moment a run renames its files at its end.  Local file systems (flock).
bool run_being_written(const std::string& dir);

}   // namespace flexsim
