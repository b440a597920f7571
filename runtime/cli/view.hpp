// `flexsim view DIR`: DIR/view.html, one self-contained page (viewer/view.html with the run's
// geometry.bin, geometry.json, timeseries.csv and run.json embedded), docs/outputs.md.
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

/// Writes DIR/view.html atomically with every `every`-th frame and row (1: all); returns its path.
/// Refuses (ViewError) a folder whose geometry is not of the run beside it: other frames than
/// the CSV's rows or at other times, another scene, or another system digest than state.txt's.
std::string write_view(const std::string& dir, int every = 1);

}  // namespace flexsim::cli
