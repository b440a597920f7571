// A simulation run as a library: what `flexsim run` does, for the command line and the Python
// module alike.
//
// A Simulation is built from plain descriptions (the scene library makes them from a YAML file; any
// other caller may fill them itself): the system, an optional controller, the simulation
// settings and the state form.  It owns the model, the plant (with the controller's inputs
// added to its generalized forces), the output rows and one integrator (integrator.hpp).
//
//   advance(t_target)   integrates from t() on until the solution reaches t_target (clipped
//                       to t_end), producing every output row at the output times
//                       t_k = min(t_end, k output_dt) <= t_target on the way (t_0 = 0 on the
//                       first call).  The integrator's steps depend on the output times only,
//                       so the rows are the same however a caller divides [0, t_end] into
//                       advance() calls.  Between any two steps it polls the stop request
//                       (request_stop(), async-signal-safe, and the stop check): a stopped
//                       run ends at that step boundary and can be advanced again.
//   rows                each output row goes to the row callback, if set, and is kept in
//                       rows() unless keep_rows(false).
//   run_json()          the run.json text of `flexsim run` (docs/outputs.md), with the scene's
//                       path and YAML text, which the run does not know, passed in.
//   RunFolder           writes DIR/timeseries.csv (as rows come) and DIR/run.json, each
//                       appearing only when complete.
// Not movable: the plant and the controller refer to the model.
#pragma once

#include <atomic>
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

namespace flexsim {

enum class RunStatus { Running, Completed, Failed, Stopped };
/// "running", "completed", "failed", "stopped" (run.json's status).
const char* status_name(RunStatus s);

/// What run.json echoes of the scene file.
struct RunSource {
  std::string scene_path;   ///< the file ("<string>" for a scene given as text)
  std::string scene_yaml;   ///< its text
};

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
  const Controller* controller() const { return controller_ ? &*controller_ : nullptr; }
  const OutputRows& output_rows() const { return rows_; }
  const std::vector<std::string>& columns() const { return rows_.columns(); }
  const SimulationSettings& settings() const { return settings_; }
  const IntegratorOptions& integrator_options() const { return options_; }
  StateForm state_form() const { return form_; }

  using RowCallback = std::function<void(const std::vector<double>& row)>;
  void on_row(RowCallback callback) { on_row_ = std::move(callback); }
  void keep_rows(bool keep) { keep_rows_ = keep; }
  const std::vector<std::vector<double>>& rows() const { return kept_; }

  /// See the header comment.  Returns status(): Running (t_target < t_end reached),
  /// Completed (t_end reached), Stopped or Failed (failure() says why; the rows up to the
  /// failure are out).  A Completed or Failed run does not advance any more.
  RunStatus advance(double t_target);
  RunStatus run_to_end() { return advance(settings_.t_end); }
  /// Stops the current or next advance() at a step boundary; the flag clears when advance() returns.
  void request_stop() { stop_requested_ = true; }
  /// Polled between steps with request_stop()'s flag (e.g. Python's signal check); may be empty.
  void set_stop_check(std::function<bool()> check) { stop_check_ = std::move(check); }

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
  IntegratorStats stats() const { return integ_.stats(); }
  double t_reached() const { return t_reached_; }   ///< time of the last output row
  double wall_time_s() const { return wall_s_; }    ///< spent in advance()

  /// run.json's "control" value ("null" without a controller).
  std::string control_json() const;
  std::string run_json(const RunSource& source) const;

 private:
  void emit_row(double t, const double* y);
  void full_state(std::vector<double>* q, std::vector<double>* qd) const;

  SimulationSettings settings_;
  IntegratorOptions options_;
  StateForm form_;
  Model model_;
  Plant plant_;
  OutputRows rows_;
  std::optional<Controller> controller_;
  Integrator integ_;
  RowCallback on_row_;
  bool keep_rows_ = true;
  std::vector<std::vector<double>> kept_;
  std::atomic<bool> stop_requested_{false};
  std::function<bool()> stop_check_;
  RunStatus status_ = RunStatus::Running;
  std::string failure_;
  long next_output_ = 0;   // k of the next output time t_k
  double t_reached_ = 0, wall_s_ = 0;
};

/// A run's folder: DIR/timeseries.csv, written row by row to timeseries.csv.partial and
/// renamed by finish(), then DIR/run.json.  The constructor creates DIR and removes a stale
/// run.json (it must not describe this run).  Nothing is renamed if finish() is not called.
class RunFolder {
 public:
  RunFolder(const std::string& dir, const std::vector<std::string>& columns);
  void write_row(const std::vector<double>& row);   ///< "%.15g", comma-separated
  void finish(const std::string& run_json);

 private:
  std::string json_path_;
  AtomicFile csv_;
};

/// Writes a run's kept rows and run.json into DIR (RunFolder).
void write_run_folder(const std::string& dir, const Simulation& run, const RunSource& source);

}  // namespace flexsim
