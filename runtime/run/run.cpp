#include "flexsim/run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <sstream>

#include "flexsim/files.hpp"

namespace flexsim {

const char* status_name(RunStatus s) {
  switch (s) {
    case RunStatus::Running: return "running";
    case RunStatus::Completed: return "completed";
    case RunStatus::Failed: return "failed";
    case RunStatus::Refused: return "refused";
    case RunStatus::Interrupted: return "interrupted";
  }
  return "?";
}

std::string signal_name(int sig) {
  switch (sig) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    case SIGHUP: return "SIGHUP";
    case SIGQUIT: return "SIGQUIT";
  }
  return "signal " + std::to_string(sig);
}

Simulation::Simulation(const SystemDesc& system, const std::optional<ControlDesc>& control,
                       const SimulationSettings& settings, StateForm form)
    : Simulation(system, control, settings, form, flexsim::integrator_options(settings)) {}

Simulation::Simulation(const SystemDesc& system, const std::optional<ControlDesc>& control,
                       const SimulationSettings& settings, StateForm form, const IntegratorOptions& options)
    : settings_(settings),
      form_(form),
      model_(Model::build(system)),
      plant_(model_, form),
      rows_(model_),
      options_(resolve_method(options, controlled_plant(control), settings.output_dt, &choice_)),
      integ_(plant_, options_),
      control_desc_(control),
      resumed_at_(NAN),
      digest_(system_digest(model_, control)) {
  if (controller_) {
    rows_.add_columns(controller_->column_names());
    // the controller must act at the initial state, or the scene is refused before any output
    std::vector<double> q, qd, Q(model_.n, 0.0);
    full_state(&q, &qd);
    controller_->apply(0.0, q.data(), qd.data(), Q.data());
  }
  guards_ = std::make_unique<ValidityGuards>(model_, controller(), settings_.t_end, settings_.output_dt);
}

Plant& Simulation::controlled_plant(const std::optional<ControlDesc>& control) {
  if (control) {
    controller_.emplace(model_, *control);
    Controller* c = &*controller_;
    // a refusal inside the right-hand side reaches advance() as an integrator failure: keep its reason
    plant_.extra_forces = [c, this](double t, const double* q, const double* qd, double* Q) {
      try {
        c->apply(t, q, qd, Q);
      } catch (const ControlError& e) {
        refusal_ = e.what();
        throw;
      }
    };
  }
  return plant_;
}

Simulation::~Simulation() = default;

void Simulation::emit_row(double t, const double* y) {
  std::vector<double> extra;
  if (controller_) {
    std::vector<double> q(model_.n), qd(model_.n);
    plant_.full_state(t, y, q.data(), qd.data());
    extra = controller_->column_values(t, q.data(), qd.data());
  }
  const std::vector<double> row = rows_.row(plant_, t, y, extra);
  guards_->at_row(plant_, t, controller());   // on the kinematics the row has just run
  if (!summary_) {   // the columns are final at the first row
    std::vector<std::string> controlled, control_columns;
    for (int j = 0; controller_ && j < controller_->n_targets(); ++j) {
      controlled.push_back(model_.coords[controller_->plant_index(j)].name);
    }
    if (controller_) control_columns = controller_->column_names();
    summary_.emplace(rows_.columns(), controlled, control_columns);
  }
  summary_->at_row(row);
  if (observer_) observer_->at_row(row);
  t_reached_ = t;
  if (keep_rows_) {
    kept_.push_back(row);
    const std::vector<float>& frame = rows_.geometry();
    kept_geometry_.insert(kept_geometry_.end(), frame.begin(), frame.end());
  }
  if (on_row_) on_row_(row);
}

void Simulation::end(RunStatus status, const std::string& why, double t) {
  status_ = status;
  failure_ = why;
  failure_t_ = t;
}

RunStatus Simulation::advance(double t_target) {
  if (status_ != RunStatus::Running && status_ != RunStatus::Interrupted) return status_;
  status_ = RunStatus::Running;
  interrupted_by_.clear();
  const auto start = std::chrono::steady_clock::now();
  const auto stop = [this] { return stop_requested_.load() || (stop_check_ && stop_check_()); };
  const double t_end = settings_.t_end, until = std::min(t_target, t_end);
  try {
    if (next_output_ == 0) {
      emit_row(0.0, integ_.y());
      next_output_ = 1;
    }
    while (integ_.t() < until) {
      const double tout = std::min(t_end, next_output_ * settings_.output_dt);
      // A target within rounding of the output time is that output time: a caller's sums
      // t + h (0.25 + 0.05) land an ulp beside k output_dt, and after an input change the
      // integrator could not restart there (CVODE: tout too close to t0).
      const double t = tout - until <= 1e-9 * settings_.output_dt ? tout : std::min(until, tout);
      if (!integ_.advance_to(t, tout, stop)) {
        status_ = RunStatus::Interrupted;
        const int sig = stop_signal_.load();
        interrupted_by_ = sig ? signal_name(sig) : stop_requested_ ? "request" : "stop check";
        stop_requested_ = false;   // consumed by this stop; a request between advance() calls waits for the next
        stop_signal_ = 0;
        break;
      }
      if (t == tout) {
        emit_row(t, integ_.y());
        ++next_output_;
      }
    }
    if (status_ == RunStatus::Running && integ_.t() >= t_end) status_ = RunStatus::Completed;
  } catch (const IntegratorError& e) {
    if (refusal_.empty()) {
      end(RunStatus::Failed, e.what(), e.t);
    } else {
      end(RunStatus::Refused, "the controller refused at t = " + json_number(e.t) + " s: " + refusal_, e.t);
    }
  } catch (const ControlError& e) {   // at an output row
    end(RunStatus::Refused, std::string("the controller refused: ") + e.what(), integ_.t());   // the row's time
  } catch (const std::exception& e) {   // anything else during the run (a row's file, a check) ends it too
    end(RunStatus::Failed, "at t = " + json_number(integ_.t()) + " s: " + e.what(), integ_.t());
  }
  wall_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return status_;
}

IntegratorStats Simulation::stats() const {
  IntegratorStats s = integ_.stats();
  s += prior_;
  return s;
}

std::vector<double> Simulation::y() const {
  const double* y = integ_.y();
  return std::vector<double>(y, y + plant_.size());
}

void Simulation::full_state(std::vector<double>* q, std::vector<double>* qd) const {
  q->assign(model_.n, 0.0);
  qd->assign(model_.n, 0.0);
  plant_.full_state(t(), integ_.y(), q->data(), qd->data());
}

std::vector<double> Simulation::q() const {
  std::vector<double> q, qd;
  full_state(&q, &qd);
  return q;
}

std::vector<double> Simulation::qd() const {
  std::vector<double> q, qd;
  full_state(&q, &qd);
  return qd;
}

void Simulation::reinit() { reinit(y()); }

void Simulation::reinit(const std::vector<double>& y) {
  if (static_cast<int>(y.size()) != plant_.size()) {
    throw std::invalid_argument("Simulation::reinit: state of size " + std::to_string(y.size()) + ", expected " +
                                std::to_string(plant_.size()));
  }
  integ_.reinit(t(), y.data());
}

namespace {
const char* form_name(StateForm f) { return f == StateForm::Absolute ? "absolute" : "encke"; }
}  // namespace

RunState Simulation::run_state() const {
  RunState s;
  s.scene_name = model_.desc.name;
  s.system_digest = digest_;
  s.state_form = form_name(form_);
  s.integrator = method_name(options_.method);
  s.rtol = options_.rtol;
  s.atol_factor = options_.atol_factor;
  s.max_step = options_.max_step;
  s.max_local_error = options_.max_local_error;
  s.output_dt = settings_.output_dt;
  s.t_end = settings_.t_end;
  s.t = t();
  s.rows = next_output_;
  s.t_reached = t_reached_;
  s.y = y();
  for (int i = 0; i < plant_.size(); ++i) s.names.push_back(plant_.state_name(i));
  s.energy = rows_.energy_record();
  if (controller_) {
    for (int j = 0; j < controller_->n_targets(); ++j) {
      s.saturated_rows.push_back(controller_->saturated_count(j));
      s.first_saturation_t.push_back(controller_->first_saturation(j));
    }
  }
  s.stats = stats();
  s.wall_time_s = wall_s_;
  s.validity = guards_->state_lines();
  return s;
}

void Simulation::resume(const RunState& s) {
  const auto refuse = [](const std::string& why) { throw std::invalid_argument(why); };
  if (next_output_ != 0) refuse("resume: the run has already advanced");
  if (s.system_digest != digest_) {
    refuse("the state is of another system or maneuver (digest " + s.system_digest + ", this scene's " + digest_ +
           "): only the simulation settings of a run may change when it continues");
  }
  if (s.state_form != form_name(form_)) {
    refuse("the state is in the " + s.state_form + " form, this run's in the " + form_name(form_) + " form (--state)");
  }
  std::vector<std::string> names;
  for (int i = 0; i < plant_.size(); ++i) names.push_back(plant_.state_name(i));
  if (s.names != names || s.y.size() != names.size()) {
    refuse("the state's components do not match this scene's (" + std::to_string(s.names.size()) + " against " +
           std::to_string(names.size()) + "): is it a state of another scene?");
  }
  if (s.output_dt != settings_.output_dt) {
    refuse("the state's output_dt is " + json_number(s.output_dt) + " s, this run's " +
           json_number(settings_.output_dt) + " s: the output times would not continue");
  }
  const int n_targets = controller_ ? controller_->n_targets() : 0;
  if (static_cast<int>(s.saturated_rows.size()) != n_targets) refuse("the state's control targets do not match");
  if (!(s.t < settings_.t_end)) {
    refuse("the state is at t = " + json_number(s.t) + " s, not before t_end = " + json_number(settings_.t_end) +
           " s (--t-end)");
  }
  if (s.rows < 1) refuse("the state has no output row");
  integ_.reinit(s.t, s.y.data());
  next_output_ = s.rows;
  t_reached_ = s.t_reached;
  rows_.restore(s.energy);
  for (int j = 0; j < n_targets; ++j) controller_->restore_saturation(j, s.saturated_rows[j], s.first_saturation_t[j]);
  if (!s.validity.empty()) guards_->restore(s.validity, s.rows);   // (none in older states)
  prior_ = s.stats;   // the integrator has taken no step yet
  wall_s_ = s.wall_time_s;
  resumed_at_ = s.t;
}

std::vector<Warning> Simulation::warnings() const {
  std::vector<Warning> w = guards_->warnings();
  if (observer_) {
    if (const std::optional<Warning> e = observer_->warning()) w.push_back(*e);
  }
  return w;
}

void Simulation::observe(std::unique_ptr<RowObserver> observer) {
  if (next_output_ != 0 && std::isnan(resumed_at_)) throw std::logic_error("observe: the run has already advanced");
  observer_ = std::move(observer);
  if (!std::isnan(resumed_at_)) observer_->resume(run_state());
}

std::string Simulation::control_json() const {
  if (!controller_) return "null";
  const Controller& ctl = *controller_;
  std::ostringstream cj;
  cj << "{\"targets\": [";
  for (int j = 0; j < ctl.n_targets(); ++j) {
    const std::string name = model_.coords[ctl.plant_index(j)].name;
    cj << (j ? ", " : "") << "{\"coordinate\": " << json_string(name) << ", \"omega\": " << json_number(ctl.omega(j))
       << ", \"saturated_rows\": " << ctl.saturated_count(j)
       << ", \"first_saturation_t\": " << json_number(ctl.first_saturation(j)) << "}";
  }
  cj << "]}";
  return cj.str();
}

std::string Simulation::local_error_json(const IntegratorStats& st) const {
  if (options_.method != Method::ExponentialAdams) return "null";
  std::ostringstream o;
  o << "{\"largest\": " << json_number(st.local_error) << ", \"t\": " << json_number(st.local_error_t)
    << ", \"component\": " << (st.local_error_in < 0 ? "null" : json_string(plant_.state_name(st.local_error_in)))
    << ",\n    \"norm\": \"max over the steps and the state's components i of |le_i| / (|y_i| + atol_factor scale_i), "
       "le = h g_k(hJ) nabla^k N the step's estimated local error (docs/numerics.md)\"}";
  return o.str();
}

std::string Simulation::run_json(const RunSource& source) const {
  const IntegratorStats st = stats();
  const OutputRows& obs = rows_;
  const double wall = wall_s_;
  std::ostringstream j;
  j << "{\n";
  j << "  \"scene_name\": " << json_string(model_.desc.name) << ",\n";
  j << "  \"scene_path\": " << json_string(source.scene_path) << ",\n";
  j << "  \"status\": " << json_string(status_name(status_)) << ",\n";
  j << "  \"failure\": " << (failure_.empty() ? "null" : json_string(failure_)) << ",\n";
  j << "  \"interrupted_by\": " << (interrupted_by_.empty() ? "null" : json_string(interrupted_by_)) << ",\n";
  j << "  \"resumed_from\": ";
  if (std::isnan(resumed_at_)) {
    j << "null,\n";
  } else {
    j << "{\"folder\": " << json_string(source.resumed_from) << ", \"t\": " << json_number(resumed_at_) << "},\n";
  }
  j << "  \"t_end\": " << json_number(settings_.t_end) << ",\n";
  j << "  \"t_reached\": " << json_number(t_reached_) << ",\n";
  j << "  \"output_dt\": " << json_number(settings_.output_dt) << ",\n";
  j << "  \"integrator\": " << json_string(method_name(options_.method)) << ",\n";
  j << "  \"integrator_auto\": " << (choice_.rho > 0 ? json_string(choice_.reason) : "null") << ",\n";
  j << "  \"solver\": " << json_string(solver_name(model_.solver)) << ",\n";
  j << "  \"rtol\": " << json_number(options_.rtol) << ",\n";
  j << "  \"atol_factor\": " << json_number(options_.atol_factor) << ",\n";
  j << "  \"max_step\": " << json_number(options_.max_step) << ",\n";
  j << "  \"max_local_error\": " << json_number(options_.max_local_error) << ",\n";
  j << "  \"state\": " << json_string(form_name(form_)) << ",\n";
  j << "  \"steps\": " << st.steps << ",\n";
  j << "  \"rhs_evaluations\": " << st.rhs_evals << ",\n";
  j << "  \"jacobian_evaluations\": " << st.jac_evals << ",\n";
  j << "  \"linear_iterations\": " << st.lin_iters << ",\n";
  j << "  \"error_test_failures\": " << st.err_test_fails << ",\n";
  j << "  \"last_step\": " << json_number(st.last_step) << ",\n";
  j << "  \"local_error_estimate\": " << local_error_json(st) << ",\n";
  j << "  \"wall_time_s\": " << json_number(wall) << ",\n";
  j << "  \"real_time_factor\": " << json_number(wall > 0 ? t_reached_ / wall : 0) << ",\n";
  const OutputRows::EnergyRecord& er = obs.energy_record();
  j << "  \"energy_reference\": " << json_string(er.reference_name()) << ",\n";
  j << "  \"energy_reference_J\": " << json_number(er.reference()) << ",\n";
  j << "  \"max_abs_energy_var_pct\": " << json_number(obs.max_abs_energy_var_pct()) << ",\n";
  j << "  \"max_abs_energy_residual_J\": " << json_number(obs.max_abs_energy_residual()) << ",\n";
  j << "  \"max_abs_energy_residual_pct\": "
    << json_number(er.reference() > 0 ? 100 * obs.max_abs_energy_residual() / er.reference() : 0) << ",\n";
  j << "  \"bodies\": " << model_.bodies.size() << ",\n";
  j << "  \"coordinates\": " << model_.n << ",\n";
  j << "  \"integrated_coordinates\": " << model_.integrated.size() << ",\n";
  j << "  \"specified_coordinates\": " << model_.specified.size() << ",\n";
  j << "  \"columns\": [";
  for (std::size_t i = 0; i < obs.columns().size(); ++i) j << (i ? ", " : "") << json_string(obs.columns()[i]);
  j << "],\n";
  j << "  \"control\": " << control_json() << ",\n";
  const std::vector<Warning> warns = warnings();
  j << "  \"warnings\": [";
  for (std::size_t i = 0; i < warns.size(); ++i) j << (i ? ",\n    " : "\n    ") << warns[i].json(t_reached_);
  j << (warns.empty() ? "],\n" : "\n  ],\n");
  j << "  \"validity_checks\": " << guards_->checks_json(t_reached_) << ",\n";
  j << "  \"summary\": " << (summary_ ? summary_->json() : "null") << ",\n";
  j << "  \"error_estimate\": " << (observer_ ? observer_->json() : "null") << ",\n";
  // the state at t(): all coordinates and rates (state.txt holds the integrated state itself)
  std::vector<double> q, qd;
  full_state(&q, &qd);
  j << "  \"final_state\": {\"t\": " << json_number(t()) << ", \"state_file\": \"state.txt\", \"W\": "
    << json_number(integ_.y()[plant_.size() - 1]) << ",\n    \"q\": {";
  for (int i = 0; i < model_.n; ++i) j << (i ? ", " : "") << json_string(model_.coords[i].name) << ": " << json_number(q[i]);
  j << "},\n    \"qd\": {";
  for (int i = 0; i < model_.n; ++i) j << (i ? ", " : "") << json_string(model_.coords[i].name) << ": " << json_number(qd[i]);
  j << "}},\n";
  j << "  \"scene_yaml\": " << json_string(source.scene_yaml) << "\n";
  j << "}\n";
  return j.str();
}

}  // namespace flexsim
