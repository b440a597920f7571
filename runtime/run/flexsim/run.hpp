// A simulation run as a library: what `flexsim run` does, for the command line and the Python
// module alike.
//
// A Simulation is built from plain descriptions (the scene library makes them from a YAML file; any
// other caller may fill them itself): the system, an optional controller, the simulation
// settings and the state form.  It owns the model, the plant (with the controller's inputs
// added to its generalized forces), the output rows and one integrator (integrator.hpp).
// A controller that cannot act at the initial state (singular Q'_dr,c) refuses the scene: the
// constructor throws its ControlError, before anything is integrated or written.
//
//   advance(t_target)   integrates from t() on until the solution reaches t_target (clipped
//                       to t_end), producing every output row at the output times
//                       t_k = min(t_end, k output_dt) <= t_target on the way (t_0 = 0 on the
//                       first call).  The integrator's steps depend on the output times only,
//                       so the rows are the same however a caller divides [0, t_end] into
//                       advance() calls.  Between any two steps it polls the stop request
//                       (request_stop(), async-signal-safe, and the stop check): a stopped
//                       run ends at that step boundary and can be advanced again.
//   how a run ends      status(): Completed (t_end reached), Failed (the integrator gave up, or
//                       anything else threw during advance(): its reason in failure()),
//                       Refused (the controller could not act at a later state), Interrupted
//                       (stopped on request; interrupted_by() says by what).  Every output row
//                       before the end is out, and nothing after it.
//   rows                each output row goes to the row callback, if set, and is kept in
//                       rows() unless keep_rows(false), with its geometry frame in
//                       kept_geometry() when the outputs have geometry.
//   run_state()         everything needed to continue: the integrated state at t() (bit for bit),
//                       the output count, the energy record (E0, W is in the state), the
//                       controller's counters and the integrator's settings and counts;
//                       resume(state) continues a new Simulation of the same scene from it.
//                       state_text() / parse_state() are its file, state.txt (docs/outputs.md).
//   run_json()          the run.json text of `flexsim run` (docs/outputs.md), with the scene's
//                       path and YAML text, which the run does not know, passed in.
//   RunFolder           a run's folder, by the folder rule: writes DIR/timeseries.csv (whole
//                       rows), DIR/state.txt and DIR/run.json; run_in_folder() runs a
//                       Simulation into one with optional periodic checkpoints.
// Not movable: the plant and the controller refer to the model.
#pragma once

#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "flexsim/control.hpp"
#include "flexsim/files.hpp"
#include "flexsim/integrator.hpp"
#include "flexsim/output_rows.hpp"
#include "flexsim/plant.hpp"
#include "flexsim/run_summary.hpp"
#include "flexsim/stiffness.hpp"
#include "flexsim/validity.hpp"

namespace flexsim {

class ErrorEstimator;

enum class RunStatus { Running, Completed, Failed, Refused, Interrupted };
/// "running", "completed", "failed", "refused", "interrupted" (run.json's status).
const char* status_name(RunStatus s);
/// "SIGINT", "SIGTERM", ... ("signal N" for others).
std::string signal_name(int sig);

/// What run.json echoes of the scene file.
struct RunSource {
  std::string scene_path;   ///< the file ("<string>" for a scene given as text)
  std::string scene_yaml;   ///< its text
  std::string resumed_from = {};   ///< the folder whose state the run continued, if any
};

/// Where a run is, to continue it (Simulation::run_state(), resume(); the file state.txt).
struct RunState {
  std::string scene_name;
  std::string system_digest;          ///< system_digest() of the run's system and controller
  std::string state_form;             ///< "encke" | "absolute": the form of y
  std::string integrator;             ///< the run's method, tolerances and output interval
  double rtol = 0, atol_factor = 0, max_step = 0, output_dt = 0;
  double max_local_error = kExpAdamsMaxLocalError;   ///< (absent from older states: the default)
  double t_end = 0;                   ///< the run's end time (0: absent from older states)
  double t = 0;                       ///< time of y: a step boundary or an output time
  long rows = 0;                      ///< output rows produced: t_0 .. t_{rows-1}
  double t_reached = 0;               ///< the last row's time
  std::vector<std::string> names;     ///< Plant::state_name of each component of y
  std::vector<double> y;              ///< [y_q, y_v, W] at t
  OutputRows::EnergyRecord energy;
  std::vector<long> saturated_rows;   ///< per control target
  std::vector<double> first_saturation_t;
  IntegratorStats stats;              ///< counts so far
  double wall_time_s = 0;
  std::vector<std::string> validity;  ///< the validity checks' records (ValidityGuards::state_lines)
};

/// What a state belongs to, as 16 hex digits (FNV-1a of the values): the system and its maneuver
/// (the environment, every body's parameters and dampers, every coordinate's mode, initial value,
/// rate, profile and force) and the controller's targets.  Not the simulation settings, which a
/// continued run may change (t_end, the integrator).  A state is continued only by a run whose
/// digest is the state's.
std::string system_digest(const Model& model, const std::optional<ControlDesc>& control);

/// The settings of a run that continues `state`: the scene's, with the state's integrator,
/// tolerances and maximum step (a restart continues the same run).  t_end stays the caller's
/// (flexsim run --from: the state's own t_end, unless --t-end).
SimulationSettings continued_settings(const SimulationSettings& scene, const RunState& state);

/// state.txt: one "key value" a line, doubles as %.17g (they read back bit for bit).
std::string state_text(const RunState& s);
/// Reads state_text(); throws std::invalid_argument "PATH:LINE: reason".
RunState parse_state(const std::string& text, const std::string& path);

class Simulation {
 public:
  Simulation(const SystemDesc& system, const std::optional<ControlDesc>& control, const SimulationSettings& settings,
             StateForm form = StateForm::Encke);
  /// The same with explicit integrator options instead of the settings' (the work-precision
  /// study); settings give t_end and output_dt.
  Simulation(const SystemDesc& system, const std::optional<ControlDesc>& control, const SimulationSettings& settings,
             StateForm form, const IntegratorOptions& options);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  const Model& model() const { return model_; }
  Plant& plant() { return plant_; }
  const Plant& plant() const { return plant_; }
  const Controller* controller() const { return controller_ ? &*controller_ : nullptr; }
  const OutputRows& output_rows() const { return rows_; }
  /// The full columns and the geometry of the rows (OutputRows::configure); before advance().
  void configure_outputs(const OutputSettings& settings) { rows_.configure(settings); }
  const std::vector<std::string>& columns() const { return rows_.columns(); }
  const SimulationSettings& settings() const { return settings_; }
  /// The options the run integrates with: `auto` already replaced by the chosen method.
  const IntegratorOptions& integrator_options() const { return options_; }
  /// What `auto` chose and why (rho = 0 when the settings named a method).
  const MethodChoice& method_choice() const { return choice_; }
  StateForm state_form() const { return form_; }

  using RowCallback = std::function<void(const std::vector<double>& row)>;
  void on_row(RowCallback callback) { on_row_ = std::move(callback); }
  void keep_rows(bool keep) { keep_rows_ = keep; }
  const std::vector<std::vector<double>>& rows() const { return kept_; }
  /// The geometry frames of rows() (OutputRows::geometry() at each), one after the other;
  /// empty without geometry.
  const std::vector<float>& kept_geometry() const { return kept_geometry_; }

  /// See the header comment.  Returns status(): Running (t_target < t_end reached),
  /// Completed (t_end reached), Interrupted, Failed or Refused (failure() says why; the rows
  /// up to the failure are out).  A Completed, Failed or Refused run does not advance any more.
  RunStatus advance(double t_target);
  RunStatus run_to_end() { return advance(settings_.t_end); }
  /// Stops the current or next advance() at its next step boundary; the stop clears the request
  /// (one made between advance() calls, e.g. while a caller writes a checkpoint, is not lost).
  /// Async-signal-safe; `sig`, if given, is the signal that asked (interrupted_by()).
  void request_stop(int sig = 0) {
    stop_signal_ = sig;
    stop_requested_ = true;
  }
  /// Polled between steps with request_stop()'s flag (e.g. Python's signal check); may be empty.
  void set_stop_check(std::function<bool()> check) { stop_check_ = std::move(check); }
  /// Ends the run, failed, with the reason (a fault of the caller's during it: a file that cannot
  /// be written); after a failure already recorded, `why` is added to its reason and its time kept.
  void fail(const std::string& why) {
    if (failure_.empty()) {
      end(RunStatus::Failed, why, t());
    } else {
      end(RunStatus::Failed, failure_ + "; then " + why, failure_t_);
    }
  }

  double t() const { return integ_.t(); }
  double t_end() const { return settings_.t_end; }
  /// The integrated state y = [y_q, y_v, W] at t() (plant.hpp), size plant().size().
  std::vector<double> y() const;
  /// All coordinates q and rates q' at t() (Model::coords order).
  std::vector<double> q() const;
  std::vector<double> qd() const;
  /// Restarts the integrator at t() from y (default: the current state), after a change of
  /// the plant's inputs or of the state; the output rows continue at the next output time.
  void reinit();
  void reinit(const std::vector<double>& y);

  RunStatus status() const { return status_; }
  const std::string& failure() const { return failure_; }
  /// When the run failed or was refused: the integrator's time at the failure (beyond t(), the
  /// last output time reached), or the row's at which the controller refused; NaN otherwise.
  double failure_t() const { return failure_t_; }
  /// What interrupted the run: "SIGINT", "SIGTERM", "request" (request_stop()), "stop check".
  const std::string& interrupted_by() const { return interrupted_by_; }
  IntegratorStats stats() const;
  double t_reached() const { return t_reached_; }   ///< time of the last output row
  double wall_time_s() const { return wall_s_; }    ///< spent in advance()

  RunState run_state() const;
  /// Continues from `state` (of a run of the same scene): the integrator restarts at state.t
  /// from state.y, the rows at output time state.rows.  Before any advance() only; throws
  /// std::invalid_argument when the state does not fit (other coordinates, state form or
  /// output interval, or t_end not beyond state.t).
  void resume(const RunState& state);

  /// The validity checks (validity.hpp) at every output row, and the warnings so far: theirs and
  /// the error estimate's.
  const ValidityGuards& validity() const { return *guards_; }
  std::vector<Warning> warnings() const;
  /// The run's key figures (run_summary.hpp) over the rows so far; nullptr before the first row.
  const RunSummary* summary() const { return summary_ ? &*summary_ : nullptr; }
  /// Integrates a second copy of the run in lockstep at a tighter tolerance (error_estimate.hpp):
  /// run.json's "error_estimate".  Before any advance(), after resume() if the run continues one.
  void estimate_error();
  const ErrorEstimator* error_estimator() const { return estimator_.get(); }

  /// run.json's "control" value ("null" without a controller).
  std::string control_json() const;
  std::string run_json(const RunSource& source) const;

 private:
  void emit_row(double t, const double* y);
  /// run.json's "local_error_estimate": exp-adams' largest local error estimate
  /// (IntegratorStats::local_error), its time and component; "null" for the other methods.
  std::string local_error_json(const IntegratorStats& st) const;
  void full_state(std::vector<double>* q, std::vector<double>* qd) const;
  void end(RunStatus status, const std::string& why, double t);

  Plant& controlled_plant(const std::optional<ControlDesc>& control);

  SimulationSettings settings_;
  StateForm form_;
  Model model_;
  Plant plant_;
  OutputRows rows_;
  std::optional<Controller> controller_;
  std::string refusal_;        // before options_: the controller may refuse while auto measures rho
  MethodChoice choice_;        // what `auto` stood for (choice_.rho = 0: a method was named)
  IntegratorOptions options_;  // after controlled_plant(): auto sees the closed loop
  Integrator integ_;
  std::optional<ControlDesc> control_desc_;
  std::unique_ptr<ValidityGuards> guards_;
  std::unique_ptr<ErrorEstimator> estimator_;
  std::optional<RunSummary> summary_;   // made at the first row, when the columns are final
  RowCallback on_row_;
  bool keep_rows_ = true;
  std::vector<std::vector<double>> kept_;
  std::vector<float> kept_geometry_;
  std::atomic<bool> stop_requested_{false};
  std::atomic<int> stop_signal_{0};
  std::function<bool()> stop_check_;
  RunStatus status_ = RunStatus::Running;
  std::string failure_, interrupted_by_;
  double failure_t_ = NAN;
  long next_output_ = 0;   // k of the next output time t_k
  double t_reached_ = 0, wall_s_ = 0, resumed_at_;
  std::string digest_;   // system_digest(model_, control)
  IntegratorStats prior_;  // counts of the runs this one continues
};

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
  std::string header;              ///< the CSV's first line
  std::vector<std::string> rows;   ///< its data lines t_0 .. t_{rows-1}
};
PreviousRun read_previous_run(const std::string& dir);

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

  /// Starts geometry.bin, frames of `points` points, with geometry.json from `layout`
  /// (geometry_layout() of the run); a continued run's earlier frames are copied from the
  /// previous folder's geometry.bin (or .partial), which must have the same layout.  Throws
  /// FolderError.
  void begin_geometry(const std::string& layout, int points);
  /// Appends the frame of the row at t (16 * points bytes: `points` times x0, y0, dx, dy).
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
  std::string geo_head_;           // geometry.json without its frames and times
  std::size_t geo_frame_floats_ = 0;
  std::vector<double> geo_times_;
  std::vector<char> geo_buffer_;
  long csv_bytes_ = 0, geo_bytes_ = 0;   // written whole
  std::string write_error_;
};

/// What --force deletes of the run in a folder (the folder rule above), as the help and the README
/// say it: "run.json, timeseries.csv, ... (and their .partial files), view.html and *.png, ...".
std::string force_deletes();

/// geometry.json up to its frames and times (members, frame, points, the scene and its digest):
/// what two runs' geometries share to continue one another; "" when `run` has no geometry.
std::string geometry_layout(const Simulation& run);

/// Whether `run`'s geometry can continue the previous run's (the same members, frame and points,
/// and its frames up to the state): nothing to check without geometry.  Throws FolderError;
/// returns the previous geometry.json's text ("" without geometry).
std::string check_geometry_continues(const Simulation& run, const PreviousRun& previous);

/// A run folder read back for drawing: geometry.json and geometry.bin (texts), run.json, and the
/// CSV's columns and rows.  The one check that the files are of one run: the geometry's scene is
/// run.json's, its system digest state.txt's (if there), its size its header's, and its frames
/// the CSV's rows at the same times.  Throws FolderError naming the file and the reason.
/// A run still going or killed (run.json says "running", its frames in geometry.bin.partial) is
/// refused unless `partial_ok`; then its whole frames and rows so far are read (`partial`):
/// geometry.bin.partial up to its last whole frame, timeseries.csv.partial up to its last whole
/// line, as many of each as both have.  The header's frames and times, written at the last
/// checkpoint, may count fewer: its times are checked as far as they go.  Nothing is written.
struct RunFiles {
  std::string geometry_json, geometry_bin, run_json;
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  long frames = 0, frame_bytes = 0;
  bool partial = false;   ///< the whole frames so far of a run still going or killed
  std::string status;     ///< run.json's status
  double t_end = NAN;     ///< run.json's t_end (s)
  bool fixed_step = false;   ///< run.json's integrator takes fixed steps (fixed_step_method()): max_step applies, not rtol
};
RunFiles read_run_files(const std::string& dir, bool partial_ok = false);

/// Whether a process is writing the run in DIR now: RunFolder holds a shared lock (flock) on
/// DIR/timeseries.csv.partial from its start until the file is closed, which the system does
/// however the process ends (SIGKILL too).  False for a killed run, a finished one, or in the
/// moment a run renames its files at its end.  Local file systems (flock).
bool run_being_written(const std::string& dir);

/// Writes a run's kept rows (and their geometry frames), state and run.json into DIR (RunFolder).
void write_run_folder(const std::string& dir, const Simulation& run, const RunSource& source, bool force = false);

/// Runs `run` to its end into `folder`: rows as they come (and to `on_row`, if set), a
/// checkpoint (state.txt and a "running" run.json) at the first output row at or after every
/// multiple of `checkpoint_every` s (0: none) and at the start, then finish().  Returns the status.
RunStatus run_in_folder(Simulation& run, RunFolder& folder, const RunSource& source, double checkpoint_every = 0,
                        const Simulation::RowCallback& on_row = {});

}  // namespace flexsim
