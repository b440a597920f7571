// `flexsim view DIR`: DIR/view.html, one self-contained page (viewer/view.html with the run's
// geometry.bin, geometry.json, timeseries.csv and run.json embedded; a spatial run's, geometry.json
// dims 3, drawn in 3D by viewer/view3d.js), docs/outputs.md; of a run still going or killed, its
// whole frames so far.  `flexsim view --follow DIR`: that page kept
// up to date while the run goes on (follow_view()).
#pragma once

#include <csignal>
#include <functional>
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
  std::string path;   ///< the page
  bool partial = false;   ///< of a run still going or killed: its whole frames so far (RunFiles::partial)
  long frames = 0;   ///< the frames in the page
  double t_last = 0;   ///< the last one's time (s)
  double t_end = 0;   ///< the run's t_end (s)
  std::string status;   ///< run.json's status
  std::string led_here;   ///< DIR.view.html, the page of the run while it ran, now leading to `path` ("" if none)
};

/// Writes the page atomically with every `every`-th frame and row (1: all) to `out`, by default
/// DIR/view.html, or for a run still going or killed (read_run_files' partial) DIR.view.html
/// beside the folder: nothing is written into the folder of a run in progress (its own
/// view.html would outlive the rows it shows).  Of a finished run, with no `out`: a
/// DIR.view.html that flexsim view wrote beside the folder is replaced by a page that leads to
/// DIR/view.html (View::led_here), so that no page of the run's earlier frames stays as if
/// current.  Refuses (ViewError) a folder whose geometry is not of the run beside it: other
/// frames than the CSV's rows or at other times, another scene, or another system digest than
/// state.txt's.
View write_view(const std::string& dir, int every = 1, const std::string& out = "");

/// How follow_view() ended.
struct Followed {
  enum class End {
    Ended,   ///< run.json says the run ended: its final page written (`page`), the live one leads there
    Killed,   ///< run.json says running but no process writes the run (run_being_written()), twice in a row
    Stopped,   ///< `stop` was set (SIGINT, SIGTERM): the live page keeps its frames and no longer reloads
  };
  End end = End::Ended;
  View page;   ///< the last page written
  std::string live;   ///< the live page (DIR.view.html or `out`)
};

/// `flexsim view --follow DIR`: writes the live page (as write_view() for a partial run, to
/// DIR.view.html or `out`, atomically) every `interval` s, the page reloading itself as often
/// (not while it plays) and keeping its time, magnification, plots and zoom in its address,
/// until the run ends (then write_view()'s final page, DIR/view.html or `out`, and DIR.view.html
/// leads there), is found killed, or `stop` is set (its value: the signal).  Every end is said in
/// the page (the banner).  interval = max(2 s, 5 times the last page's writing time).  While
/// the run's process holds its folder, a read that fails (no whole frame yet) is tried again for
/// up to 30 s; otherwise it is thrown (ViewError) after the live page says so.  `on_first_page` is called
/// once, with the first page written.
Followed follow_view(const std::string& dir, int every, const std::string& out, const volatile std::sig_atomic_t& stop,
                     const std::function<void(const View&, double interval)>& on_first_page);

}   // namespace flexsim::cli
