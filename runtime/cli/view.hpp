// `flexsim view DIR`: DIR/view.html, one self-contained page (viewer/view.html with the run's
// geometry.bin, geometry.json, timeseries.csv and run.json embedded), docs/outputs.md; of a run
// still going or killed, its whole frames so far.
#pragma once

#include <stdexcept>
#include <string>

namespace flexsim::cli {

/// A folder the viewer refuses: a missing or damaged file, or files of two runs.  what() names
/// the file and the reason.
class ViewError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The page written by write_view().
struct View {
  std::string path;        ///< the page
  bool partial = false;    ///< of a run still going or killed: its whole frames so far (RunFiles::partial)
  long frames = 0;         ///< the frames in the page
  double t_last = 0;       ///< the last one's time (s)
  double t_end = 0;        ///< the run's t_end (s)
};

/// Writes the page atomically with every `every`-th frame and row (1: all) to `out`, by default
/// DIR/view.html, or for a run still going or killed (read_run_files' partial) DIR.view.html
/// beside the folder: nothing is written into the folder of a run in progress (its own
/// view.html would outlive the rows it shows).  Refuses (ViewError) a folder whose geometry is
/// not of the run beside it: other frames than the CSV's rows or at other times, another scene,
/// or another system digest than state.txt's.
View write_view(const std::string& dir, int every = 1, const std::string& out = "");

}  // namespace flexsim::cli
