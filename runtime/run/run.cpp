#include "flexsim/run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>

#include "flexsim/json.hpp"
#include "flexsim/modes.hpp"

namespace flexsim {

namespace {
std::unique_ptr<const Model> build_planar(const SystemDesc& system) {
  if (system.model == ModelKind::Spatial) return nullptr;
  return std::make_unique<const Model>(Model::build(system));
}

std::unique_ptr<const spatial::Model> build_spatial(const SystemDesc& system) {
  if (system.model != ModelKind::Spatial) return nullptr;
  return std::make_unique<const spatial::Model>(spatial::Model::build(system));
}

/// A continuous delay d asks the history for the state of t - d: steps of at most d/4, with
/// nodes every d/4, keep every evaluation's t - d before the last node (ControlLoop).
IntegratorOptions delay_steps(IntegratorOptions o, const std::optional<ControlDesc>& control) {
  if (control && !control->loop.sampled() && control->loop.delay > 0) {
    const double cap = control->loop.delay / 4;
    o.max_step = o.max_step > 0 ? std::min(o.max_step, cap) : cap;
  }
  return o;
}

/// A time or interval in a message, as %.17g: the double itself
std::string exact(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
}   // namespace

const char* status_name(RunStatus s) {
  switch (s) {
    case RunStatus::Running:
      return "running";
    case RunStatus::Completed:
      return "completed";
    case RunStatus::Failed:
      return "failed";
    case RunStatus::Refused:
      return "refused";
    case RunStatus::Interrupted:
      return "interrupted";
  }
  return "?";
}

std::string signal_name(int sig) {
  switch (sig) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    case SIGHUP:
      return "SIGHUP";
    case SIGQUIT:
      return "SIGQUIT";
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
      planar_(build_planar(system)),
      spatial_(build_spatial(system)),
      plant_(spatial_ ? Plant(*spatial_, form) : Plant(*planar_, form)),
      rows_(spatial_ ? OutputRows(*spatial_) : OutputRows(*planar_)),
      options_(resolve_method(delay_steps(options, control), controlled_plant(control), settings.output_dt, &choice_)),
      integ_(plant_, options_),
      control_desc_(control),
      resumed_at_(NAN),
      digest_(spatial_ ? system_digest(*spatial_, control) : system_digest(*planar_, control)) {
  if (controller_) {
    rows_.add_columns(controller_->column_names());
    // the controller must act at the initial state, or the scene is refused before any output
    if (loop_) {
      take_sample();   // sample 0, before the first row
    } else {
      std::vector<double> q, qd, Q(coordinates().n, 0.0);
      full_state(&q, &qd);
      controller_->apply(0.0, q.data(), qd.data(), Q.data());
    }
  }
  guards_ = spatial_ ? std::make_unique<ValidityGuards>(*spatial_, controller(), settings_.t_end, settings_.output_dt)
                     : std::make_unique<ValidityGuards>(*planar_, controller(), settings_.t_end, settings_.output_dt);
}

const Model& Simulation::model() const {
  if (!planar_) throw std::logic_error("Simulation::model(): a spatial run has no planar model (spatial_model())");
  return *planar_;
}

const ValidityGuards& Simulation::validity() const { return *guards_; }

Plant& Simulation::controlled_plant(const std::optional<ControlDesc>& control) {
  if (control) check_loop(*control);   // (a scene's were checked as it loaded; one made otherwise meets them here)
  if (control && control->loop.model) {   // the controller's own model (the scene's check: the same coordinates)
    control_planar_ = build_planar(*control->loop.model);
    control_spatial_ = build_spatial(*control->loop.model);
    control_plant_ = control_spatial_ ? std::make_unique<Plant>(*control_spatial_, form_)
                                      : std::make_unique<Plant>(*control_planar_, form_);
    check_controller_model(plant_.coordinates(), control_plant_->coordinates());
  }
  if (control) {
    // shaping's auto: the first flexible mode of the open loop the controller is designed on
    Plant& own = control_plant_ ? *control_plant_ : plant_;
    controller_ = make_controller(plant_, resolve_shaping(own, *control), control_plant_.get());
  }
  if (control && (control->loop.sampled() || control->loop.delay > 0)) {
    std::vector<double> q0(coordinates().n), qd0(coordinates().n);
    const std::vector<double> y0 = plant_.initial_state();
    plant_.full_state(0.0, y0.data(), q0.data(), qd0.data());
    loop_ = std::make_unique<ControlLoop>(*controller_, control->loop, coordinates(), q0, qd0);
    ControlLoop* l = loop_.get();
    if (control->vibration) {   // designed on the continuous loop's model (control.model's if given), in u
      Controller* c = controller_.get();
      plant_.extra_forces = [c](double t, const double* q, const double* qd, double* Q) { c->apply(t, q, qd, Q); };
      vibration_ = add_vibration(plant_, *controller_, *control->vibration, control_plant_.get());
    }
    if (l->continuous_delay()) {
      plant_.extra_forces = [l, this](double t, const double*, const double*, double* Q) {
        try {
          l->apply_delayed(t, Q);
        } catch (const ControlError& e) {
          refusal_ = e.what();
          throw;
        }
      };
    } else {
      plant_.extra_forces = [l](double, const double*, const double*, double* Q) { l->add_held(Q); };
    }
  } else if (control) {
    Controller* c = controller_.get();
    // a refusal inside the right-hand side reaches advance() as an integrator failure: keep its reason
    plant_.extra_forces = [c, this](double t, const double* q, const double* qd, double* Q) {
      try {
        c->apply(t, q, qd, Q);
      } catch (const ControlError& e) {
        refusal_ = e.what();
        throw;
      }
    };
    if (control->vibration) vibration_ = add_vibration(plant_, *controller_, *control->vibration, control_plant_.get());
  }
  return plant_;
}

Simulation::~Simulation() = default;

void Simulation::take_sample() {
  std::vector<double> q, qd;
  full_state(&q, &qd);
  if (loop_->continuous_delay()) {   // a node of the delay's history: the state and its accelerations
    std::vector<double> qdd(q.size()), lambda(coordinates().specified.size());
    plant_.accelerations(t(), q.data(), qd.data(), qdd.data(), lambda.data());
    loop_->record(t(), q.data(), qd.data(), qdd.data());
    return;
  }
  loop_->sample(t(), q.data(), qd.data());
  reinit();   // u jumps here: no step across it
}

void Simulation::emit_row(double t, const double* y) {
  std::vector<double> extra;
  if (controller_) {
    std::vector<double> q(coordinates().n), qd(coordinates().n);
    plant_.full_state(t, y, q.data(), qd.data());
    extra = controller_->column_values(t, q.data(), qd.data());
  }
  if (loop_ && loop_->continuous_delay()) {
    std::vector<double> Q(coordinates().n, 0.0);
    loop_->apply_delayed(t, Q.data());   // u of this row's time, from the state of t - d
  }
  for (int j = 0; loop_ && j < controller_->n_targets(); ++j) {
    // the loop's input, not the law's at this state without delay (which column_values counted)
    const long count = controller_->saturated_count(j) - (std::fabs(extra[j]) >= controller_->u_max(j) ? 1 : 0);
    extra[j] = loop_->held(j);
    const bool saturated = std::fabs(extra[j]) >= controller_->u_max(j);
    const double first = count == 0 ? (saturated ? t : NAN) : controller_->first_saturation(j);
    controller_->restore_saturation(j, count + (saturated ? 1 : 0), first);
  }
  const std::vector<double> row = rows_.row(plant_, t, y, extra);
  guards_->at_row(plant_, t, controller());   // on the kinematics the row has just run
  if (!summary_) {   // the columns are final at the first row
    std::vector<std::string> controlled, control_columns;
    for (int j = 0; controller_ && j < controller_->n_targets(); ++j) {
      controlled.push_back(coordinates().coords[controller_->plant_index(j)].name);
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
      // A sampled loop's next sample ends a stretch of held inputs: the steps go to it, and one
      // within rounding of the output time is at the output time.
      const double ts = !loop_ ? INFINITY
                        : std::fabs(loop_->next_sample() - tout) <= 1e-9 * settings_.output_dt ? tout
                                                                                                : loop_->next_sample();
      const double tstop = std::min(tout, ts);
      // A target within rounding of the output time is that output time: a caller's sums
      // t + h (0.25 + 0.05) land an ulp beside k output_dt, and after an input change the
      // integrator could not restart there (CVODE: tout too close to t0).
      const double t = tstop - until <= 1e-9 * settings_.output_dt ? tstop : std::min(until, tstop);
      if (!integ_.advance_to(t, tstop, stop)) {
        status_ = RunStatus::Interrupted;
        const int sig = stop_signal_.load();
        interrupted_by_ = sig ? signal_name(sig) : stop_requested_ ? "request" : "stop check";
        stop_requested_ = false;   // consumed by this stop; a request between advance() calls waits for the next
        stop_signal_ = 0;
        break;
      }
      if (t == ts) take_sample();   // before the row of its time: the row shows u of [t_k, t_k+1)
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
      end(RunStatus::Refused, "the controller refused at t = " + exact(e.t) + " s: " + refusal_, e.t);
    }
  } catch (const ControlError& e) {   // at an output row
    end(RunStatus::Refused, std::string("the controller refused: ") + e.what(), integ_.t());   // the row's time
  } catch (const std::exception& e) {   // anything else during the run (a row's file, a check) ends it too
    end(RunStatus::Failed, "at t = " + exact(integ_.t()) + " s: " + e.what(), integ_.t());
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
  q->assign(coordinates().n, 0.0);
  qd->assign(coordinates().n, 0.0);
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
}   // namespace

RunState Simulation::run_state() const {
  RunState s;
  s.scene_name = desc().name;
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
    refuse("the state's output_dt is " + exact(s.output_dt) + " s, this run's " + exact(settings_.output_dt) +
           " s: the output times would not continue");
  }
  const int n_targets = controller_ ? controller_->n_targets() : 0;
  if (static_cast<int>(s.saturated_rows.size()) != n_targets) refuse("the state's control targets do not match");
  if (loop_ || control_plant_) {
    refuse("resume: a state file does not hold the control loop's state (held inputs, delayed measurements, "
           "noise, a delay's history) nor the controller's model: a run with control.sample_period, delay or model "
           "starts at t = 0");
  }
  if (!(s.t < settings_.t_end)) {
    refuse("the state is at t = " + exact(s.t) + " s, not before t_end = " + exact(settings_.t_end) + " s (--t-end)");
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

namespace {
/// run.json's control.shaping: the shaper as resolved, its impulses and the time it adds.
Json shaping_json(const Controller& ctl, const std::optional<ControlDesc>& written) {
  if (!ctl.shaping()) return nullptr;   // (written: the scene's, its frequency none for auto)
  const ShapingDesc& s = *ctl.shaping();
  Json impulses = Json::array();
  for (const Impulse& p : ctl.shaper()) impulses.push_back({{"t", p.t}, {"amplitude", p.amplitude}});
  return {{"type", shaper_name(s.type)},
          {"mode", written->shaping->frequency_hz ? "frequency" : "auto"},
          {"frequency_hz", *s.frequency_hz},
          {"damping", s.damping.value_or(0)},
          {"vtol", s.type == ShaperType::EI ? Json(s.vtol) : Json(nullptr)},
          {"impulses", impulses},
          {"added_time_s", ctl.shaper().back().t}};
}
}   // namespace

Json Simulation::control_json() const {
  if (!controller_) return nullptr;
  const Controller& ctl = *controller_;
  Json targets = Json::array();
  for (int j = 0; j < ctl.n_targets(); ++j) {
    targets.push_back({{"coordinate", coordinates().coords[ctl.plant_index(j)].name},
                       {"omega", ctl.omega(j)},
                       {"saturated_rows", ctl.saturated_count(j)},
                       {"first_saturation_t", ctl.first_saturation(j)}});
  }
  Json out = {{"targets", targets}, {"shaping", shaping_json(ctl, control_desc_)}, {"loop", loop_json()}};
  if (vibration_) {   // vibration.json has the design; here its gist
    out["vibration"] = vibration_->gist();
  }
  return out;
}

Json Simulation::loop_json() const {
  const ControlLoopDesc& d = control_desc_->loop;
  Json j = {{"sampled", d.sampled()},
            {"sample_period", d.sample_period},
            {"delay", d.delay},
            {"noise", nullptr},
            {"model_changed", d.model.has_value()},
            {"samples", loop_ && !loop_->continuous_delay() ? loop_->samples() : 0},
            {"delay_history", nullptr},
            {"holds", Json::array()}};
  if (loop_) {   // what the loop samples, holds and delays: the controller's input and the vibration part
    j["holds"].push_back("feedback_linearization");
    if (vibration_) j["holds"].push_back(vibration_->gist()["type"]);
  }
  if (loop_ && loop_->continuous_delay()) {
    j["delay_history"] = {{"node_spacing", loop_->node_spacing()},
                          {"nodes", loop_->samples()},
                          {"interpolation", "cubic Hermite: q from (q, q'), q' from (q', q'') at the nodes"}};
  }
  if (d.noise) {
    j["noise"] = {{"seed", d.noise->seed},
                  {"angle_deg", d.noise->angle * 180 / 3.14159265358979323846},
                  {"rate_deg", d.noise->rate_angle * 180 / 3.14159265358979323846},
                  {"length", d.noise->length},
                  {"rate_length", d.noise->rate_length}};
  }
  Json targets = Json::array();
  for (int j2 = 0; loop_ && j2 < controller_->n_targets(); ++j2) {
    const double rate_max = j2 < static_cast<int>(d.rate_max.size()) ? d.rate_max[j2] : INFINITY;
    targets.push_back({{"coordinate", coordinates().coords[controller_->plant_index(j2)].name},
                       {"rate_max", std::isfinite(rate_max) ? Json(rate_max) : Json(nullptr)},
                       {"samples_at_u_max", loop_->at_u_max(j2)},
                       {"samples_at_rate_max", loop_->at_rate_max(j2)}});
  }
  j["targets"] = targets;
  return j;
}

Json Simulation::local_error_json(const IntegratorStats& st) const {
  if (options_.method != Method::ExponentialAdams) return nullptr;
  return {{"largest", st.local_error},
          {"t", st.local_error_t},
          {"component", st.local_error_in < 0 ? Json(nullptr) : Json(plant_.state_name(st.local_error_in))},
          {"norm",
           "max over the steps and the state's components i of |le_i| / (|y_i| + atol_factor scale_i), "
           "le = h g_k(hJ) nabla^k N the step's estimated local error (docs/numerics.md)"}};
}

Json Simulation::final_state_json() const {
  // the state at t(): all coordinates and rates (state.txt holds the integrated state itself)
  std::vector<double> q, qd;
  full_state(&q, &qd);
  Json jq = Json::object(), jqd = Json::object();
  const Coordinates& c = coordinates();
  for (int i = 0; i < c.n; ++i) jq[c.coords[i].name] = q[i], jqd[c.coords[i].name] = qd[i];
  return {{"t", t()}, {"state_file", "state.txt"}, {"W", integ_.y()[plant_.size() - 1]}, {"q", jq}, {"qd", jqd}};
}

std::string Simulation::run_json(const RunSource& source) const {
  const IntegratorStats st = stats();
  const OutputRows::EnergyRecord& er = rows_.energy_record();
  const auto text_or_null = [](const std::string& s) { return s.empty() ? Json(nullptr) : Json(s); };
  Json j;
  j["scene_name"] = desc().name;
  j["scene_path"] = source.scene_path;
  j["status"] = status_name(status_);
  j["failure"] = text_or_null(failure_);
  j["interrupted_by"] = text_or_null(interrupted_by_);
  j["resumed_from"] =
      std::isnan(resumed_at_) ? Json(nullptr) : Json{{"folder", source.resumed_from}, {"t", resumed_at_}};
  j["t_end"] = settings_.t_end;
  j["t_reached"] = t_reached_;
  j["output_dt"] = settings_.output_dt;
  j["integrator"] = method_name(options_.method);
  j["integrator_auto"] = choice_.rho > 0 ? Json(choice_.reason) : Json(nullptr);
  j["solver"] = solver_name(spatial_ ? Solver::Articulated : planar_->solver);   // the spatial model's only one
  j["rtol"] = options_.rtol;
  j["atol_factor"] = options_.atol_factor;
  j["max_step"] = options_.max_step;
  j["max_local_error"] = options_.max_local_error;
  j["state"] = form_name(form_);
  j["steps"] = st.steps;
  j["rhs_evaluations"] = st.rhs_evals;
  j["jacobian_evaluations"] = st.jac_evals;
  j["linear_iterations"] = st.lin_iters;
  j["error_test_failures"] = st.err_test_fails;
  j["last_step"] = st.last_step;
  j["local_error_estimate"] = local_error_json(st);
  j["wall_time_s"] = wall_s_;
  j["real_time_factor"] = wall_s_ > 0 ? t_reached_ / wall_s_ : 0;
  j["energy_reference"] = er.reference_name();
  j["energy_reference_J"] = er.reference();
  j["max_abs_energy_var_pct"] = rows_.max_abs_energy_var_pct();
  j["max_abs_energy_residual_J"] = rows_.max_abs_energy_residual();
  j["max_abs_energy_residual_pct"] = er.reference() > 0 ? 100 * rows_.max_abs_energy_residual() / er.reference() : 0;
  const Coordinates& c = coordinates();
  j["bodies"] = spatial_ ? spatial_->nodes.size() + (spatial_->free_root ? 1 : 0) : planar_->bodies.size();
  j["coordinates"] = c.n;
  j["integrated_coordinates"] = c.integrated.size();
  j["specified_coordinates"] = c.specified.size();
  j["columns"] = rows_.columns();
  j["control"] = control_json();
  j["warnings"] = Json::array();
  for (const Warning& w : warnings()) j["warnings"].push_back(w.json(t_reached_));
  j["validity_checks"] = guards_->checks_json(t_reached_);
  j["summary"] = summary_ ? summary_->json() : Json(nullptr);
  j["error_estimate"] = observer_ ? observer_->json() : Json(nullptr);
  j["final_state"] = final_state_json();
  j["scene_yaml"] = source.scene_yaml;
  // a scene's text that is not UTF-8 is written with U+FFFD in place of its invalid bytes
  return json_text(j);
}

}   // namespace flexsim
