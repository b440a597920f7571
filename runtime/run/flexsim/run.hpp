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
//                       Its file is state.txt (state_file.hpp).
//   run_json()          the run.json text of `flexsim run` (docs/outputs.md), with the scene's
//                       path and YAML text, which the run does not know, passed in.
//   observers           a RowObserver the caller installs (the error estimate, error_estimate.hpp)
//                       sees every row and adds its warning and its record to run.json's.
// The run's folder (writer) is run_folder.hpp, its reader run_files.hpp.
// Either model (SystemDesc::model), the controller on either (control.hpp); a spatial run has no
// validity checks (validity.hpp is the planar model's; run.json says they were not run).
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

#include "flexsim/json.hpp"

#include "flexsim/control.hpp"
#include "flexsim/control_loop.hpp"
#include "flexsim/vibration.hpp"
#include "flexsim/integrator.hpp"
#include "flexsim/output_rows.hpp"
#include "flexsim/plant.hpp"
#include "flexsim/run_summary.hpp"
#include "flexsim/spatial/dynamics.hpp"
#include "flexsim/state_file.hpp"
#include "flexsim/stiffness.hpp"
#include "flexsim/validity.hpp"

namespace flexsim {

enum class RunStatus { Running, Completed, Failed, Refused, Interrupted };
/// "running", "completed", "failed", "refused", "interrupted" (run.json's status).
const char* status_name(RunStatus s);
/// "SIGINT", "SIGTERM", ... ("signal N" for others).
std::string signal_name(int sig);

/// What watches a run's rows from beside it, installed by the caller (Simulation::observe; the
/// error estimate, error_estimate.hpp, which integrates a second run in lockstep): it is told
/// the state a continued run starts from and every row, and adds its warning to the run's and
/// its record to run.json's "error_estimate".
class RowObserver {
 public:
  virtual ~RowObserver() = default;
  virtual void resume(const RunState& state) = 0;
  virtual void at_row(const std::vector<double>& row) = 0;
  virtual std::optional<Warning> warning() const = 0;
  virtual Json json() const = 0;   ///< run.json's "error_estimate"
  virtual std::string message() const = 0;   ///< one line for stderr
};

/// What run.json echoes of the scene file.
struct RunSource {
  std::string scene_path;   ///< the file ("<string>" for a scene given as text)
  std::string scene_yaml;   ///< its text
  std::string resumed_from = {};   ///< the folder whose state the run continued, if any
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

  /// The planar model; throws std::logic_error on a spatial run (spatial_model()).
  const Model& model() const;
  /// The spatial model (`model: spatial`), nullptr on a planar run.
  const spatial::Model* spatial_model() const { return spatial_.get(); }
  const SystemDesc& desc() const { return spatial_ ? spatial_->desc : planar_->desc; }
  const Coordinates& coordinates() const { return plant_.coordinates(); }
  Plant& plant() { return plant_; }
  const Plant& plant() const { return plant_; }
  const Controller* controller() const { return controller_.get(); }
  /// control.vibration's LQR (vibration.hpp), or null.
  const VibrationControl* vibration() const { return vibration_.get(); }
  const std::optional<ControlDesc>& control_desc() const { return control_desc_; }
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
  double wall_time_s() const { return wall_s_; }   ///< spent in advance()

  RunState run_state() const;
  /// Continues from `state` (of a run of the same scene): the integrator restarts at state.t
  /// from state.y, the rows at output time state.rows.  Before any advance() only; throws
  /// std::invalid_argument when the state does not fit (other coordinates, state form or
  /// output interval, or t_end not beyond state.t).
  void resume(const RunState& state);

  /// The validity checks (validity.hpp) at every output row, and the warnings so far: theirs and
  /// the error estimate's; either model's (a spatial run's: validity.hpp's top).
  const ValidityGuards& validity() const;
  std::vector<Warning> warnings() const;
  /// The run's key figures (run_summary.hpp) over the rows so far; nullptr before the first row.
  const RunSummary* summary() const { return summary_ ? &*summary_ : nullptr; }
  /// Installs the observer of the rows (estimate_error(), error_estimate.hpp): before any
  /// advance(), after resume() if the run continues one (the observer resumes from its state).
  void observe(std::unique_ptr<RowObserver> observer);
  const RowObserver* observer() const { return observer_.get(); }

  /// run.json's "control" value (null without a controller).
  Json control_json() const;
  std::string run_json(const RunSource& source) const;

 private:
  void emit_row(double t, const double* y);
  /// run.json's "local_error_estimate": exp-adams' largest local error estimate
  /// (IntegratorStats::local_error), its time and component; null for the other methods.
  Json local_error_json(const IntegratorStats& st) const;
  Json final_state_json() const;   ///< run.json's "final_state"
  void full_state(std::vector<double>* q, std::vector<double>* qd) const;
  void end(RunStatus status, const std::string& why, double t);
  void take_sample();   // the sampled loop's sample at integ_.t(), and the integrator's restart
  Json loop_json() const;   ///< run.json's control.loop

  Plant& controlled_plant(const std::optional<ControlDesc>& control);

  SimulationSettings settings_;
  StateForm form_;
  std::unique_ptr<const Model> planar_;   // the scene's model, one of the two
  std::unique_ptr<const spatial::Model> spatial_;
  Plant plant_;
  OutputRows rows_;
  std::unique_ptr<const Model> control_planar_;   // control.model's, when given (the controller's own), one of the two
  std::unique_ptr<const spatial::Model> control_spatial_;
  std::unique_ptr<Plant> control_plant_;   // its plant: the controller's, shaping auto's and the vibration design's
  std::unique_ptr<Controller> controller_;
  std::unique_ptr<ControlLoop> loop_;   // a sampled loop (control.sample_period); null: continuous
  std::unique_ptr<VibrationControl> vibration_;   // control.vibration's LQR, after the controller
  std::string refusal_;   // before options_: the controller may refuse while auto measures rho
  MethodChoice choice_;   // what `auto` stood for (choice_.rho = 0: a method was named)
  IntegratorOptions options_;   // after controlled_plant(): auto sees the closed loop
  Integrator integ_;
  std::optional<ControlDesc> control_desc_;
  std::unique_ptr<ValidityGuards> guards_;
  std::unique_ptr<RowObserver> observer_;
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
  std::string digest_;   // system_digest() of the model and the controller
  IntegratorStats prior_;   // counts of the runs this one continues
};

}   // namespace flexsim
