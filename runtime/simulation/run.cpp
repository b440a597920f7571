#include "flexsim/run.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <sstream>

namespace flexsim {

const char* status_name(RunStatus s) {
  switch (s) {
    case RunStatus::Running: return "running";
    case RunStatus::Completed: return "completed";
    case RunStatus::Failed: return "failed";
    case RunStatus::Stopped: return "stopped";
  }
  return "?";
}

Simulation::Simulation(const SystemDesc& system, const std::optional<ControlDesc>& control,
                       const SimulationSettings& settings, StateForm form)
    : Simulation(system, control, settings, form, flexsim::integrator_options(settings)) {}

Simulation::Simulation(const SystemDesc& system, const std::optional<ControlDesc>& control,
                       const SimulationSettings& settings, StateForm form, const IntegratorOptions& options)
    : settings_(settings),
      options_(options),
      form_(form),
      model_(Model::build(system)),
      plant_(model_, form),
      rows_(model_),
      integ_(plant_, options) {
  if (control) {
    controller_.emplace(model_, *control);
    Controller* c = &*controller_;
    plant_.extra_forces = [c](double t, const double* q, const double* qd, double* Q) { c->apply(t, q, qd, Q); };
    rows_.add_columns(controller_->column_names());
  }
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
  t_reached_ = t;
  if (keep_rows_) kept_.push_back(row);
  if (on_row_) on_row_(row);
}

RunStatus Simulation::advance(double t_target) {
  if (status_ == RunStatus::Completed || status_ == RunStatus::Failed) return status_;
  status_ = RunStatus::Running;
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
        status_ = RunStatus::Stopped;
        break;
      }
      if (t == tout) {
        emit_row(t, integ_.y());
        ++next_output_;
      }
    }
    if (status_ == RunStatus::Running && integ_.t() >= t_end) status_ = RunStatus::Completed;
  } catch (const IntegratorError& e) {
    status_ = RunStatus::Failed;
    failure_ = e.what();
  }
  stop_requested_ = false;
  wall_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return status_;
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
  j << "  \"t_end\": " << json_number(settings_.t_end) << ",\n";
  j << "  \"t_reached\": " << json_number(t_reached_) << ",\n";
  j << "  \"output_dt\": " << json_number(settings_.output_dt) << ",\n";
  j << "  \"integrator\": " << json_string(method_name(options_.method)) << ",\n";
  j << "  \"rtol\": " << json_number(options_.rtol) << ",\n";
  j << "  \"atol_factor\": " << json_number(options_.atol_factor) << ",\n";
  j << "  \"max_step\": " << json_number(options_.max_step) << ",\n";
  j << "  \"state\": " << json_string(form_ == StateForm::Absolute ? "absolute" : "encke") << ",\n";
  j << "  \"steps\": " << st.steps << ",\n";
  j << "  \"rhs_evaluations\": " << st.rhs_evals << ",\n";
  j << "  \"jacobian_evaluations\": " << st.jac_evals << ",\n";
  j << "  \"linear_iterations\": " << st.lin_iters << ",\n";
  j << "  \"error_test_failures\": " << st.err_test_fails << ",\n";
  j << "  \"last_step\": " << json_number(st.last_step) << ",\n";
  j << "  \"wall_time_s\": " << json_number(wall) << ",\n";
  j << "  \"real_time_factor\": " << json_number(wall > 0 ? t_reached_ / wall : 0) << ",\n";
  j << "  \"max_abs_energy_var_pct\": " << json_number(obs.max_abs_energy_var_pct()) << ",\n";
  j << "  \"max_abs_energy_residual_J\": " << json_number(obs.max_abs_energy_residual()) << ",\n";
  j << "  \"bodies\": " << model_.bodies.size() << ",\n";
  j << "  \"coordinates\": " << model_.n << ",\n";
  j << "  \"integrated_coordinates\": " << model_.integrated.size() << ",\n";
  j << "  \"specified_coordinates\": " << model_.specified.size() << ",\n";
  j << "  \"columns\": [";
  for (std::size_t i = 0; i < obs.columns().size(); ++i) j << (i ? ", " : "") << json_string(obs.columns()[i]);
  j << "],\n";
  j << "  \"control\": " << control_json() << ",\n";
  j << "  \"scene_yaml\": " << json_string(source.scene_yaml) << "\n";
  j << "}\n";
  return j.str();
}

// ---- the run folder ---------------------------------------------------------------------------

namespace {
std::string in_dir(const std::string& dir, const char* name) {
  std::filesystem::create_directories(dir);
  return (std::filesystem::path(dir) / name).string();
}
}  // namespace

RunFolder::RunFolder(const std::string& dir, const std::vector<std::string>& columns)
    : json_path_(in_dir(dir, "run.json")), csv_(in_dir(dir, "timeseries.csv")) {
  std::filesystem::remove(json_path_);
  for (std::size_t i = 0; i < columns.size(); ++i) std::fprintf(csv_.get(), "%s%s", i ? "," : "", columns[i].c_str());
  std::fputc('\n', csv_.get());
}

void RunFolder::write_row(const std::vector<double>& row) {
  for (std::size_t i = 0; i < row.size(); ++i) std::fprintf(csv_.get(), "%s%.15g", i ? "," : "", row[i]);
  std::fputc('\n', csv_.get());
}

void RunFolder::finish(const std::string& run_json) {
  csv_.commit();
  write_file_atomic(json_path_, run_json);
}

void write_run_folder(const std::string& dir, const Simulation& run, const RunSource& source) {
  RunFolder folder(dir, run.columns());
  for (const std::vector<double>& row : run.rows()) folder.write_row(row);
  folder.finish(run.run_json(source));
}

}  // namespace flexsim
