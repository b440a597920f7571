#include "flexsim/error_estimate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "flexsim/json.hpp"

namespace flexsim {

namespace {

bool compared_column(const std::string& c) {
  for (const char* skip : {"t", "orbits", "r", "theta", "energy", "energy_var_pct", "energy_residual"}) {
    if (c == skip) return false;
  }
  return true;
}

}   // namespace

ErrorEstimator::ErrorEstimator(const SystemDesc& system, const std::optional<ControlDesc>& control,
                               const SimulationSettings& settings, StateForm form, const IntegratorOptions& first)
    : fixed_(fixed_step_method(first.method)),
      rtol_(fixed_ ? first.rtol : std::max(first.rtol * kErrorEstimateRtolFactor, kErrorEstimateMinRtol)),
      max_step_(fixed_ ? first.max_step * kErrorEstimateStepFactor : first.max_step),
      method_(method_name(first.method)) {
  IntegratorOptions o = first;
  o.rtol = rtol_;
  o.max_step = max_step_;
  o.max_steps = std::max(o.max_steps, 100 * first.max_steps);   // a hundredfold tighter tolerance: more steps
  second_ = std::make_unique<Simulation>(system, control, settings, form, o);
  second_->keep_rows(false);
  second_->on_row([this](const std::vector<double>& row) { last_ = row; });
  const std::vector<std::string>& cols = second_->columns();
  for (std::size_t i = 0; i < cols.size(); ++i) {
    if (compared_column(cols[i])) {
      cols_.push_back(static_cast<int>(i));
      names_.push_back(cols[i]);
    }
  }
  max_diff_.assign(cols_.size(), 0);
  max_ref_.assign(cols_.size(), 0);
  diff_t_.assign(cols_.size(), 0);
}

ErrorEstimator::~ErrorEstimator() = default;

void ErrorEstimator::resume(const RunState& state) { second_->resume(state); }

void ErrorEstimator::at_row(const std::vector<double>& row) {
  if (status_ != "running") return;
  const double t = row[0];
  const RunStatus s = second_->advance(t);
  if (s == RunStatus::Failed || s == RunStatus::Refused) {
    status_ = "the second run " + std::string(status_name(s)) + ": " + second_->failure();
    return;
  }
  if (last_.empty() || last_[0] != t) return;   // (an interrupted second run: compare at the next row)
  for (std::size_t k = 0; k < cols_.size(); ++k) {
    const double d = std::fabs(row[cols_[k]] - last_[cols_[k]]);
    if (d > max_diff_[k] || std::isnan(d)) {
      max_diff_[k] = d;
      diff_t_[k] = t;
    }
    max_ref_[k] = std::max(max_ref_[k], std::fabs(last_[cols_[k]]));
  }
  ++compared_;
  t_compared_ = t;
  if (s == RunStatus::Completed) status_ = "completed";
}

namespace {
double relative(double diff, double ref) { return ref > 0 ? diff / ref : diff > 0 ? INFINITY : 0.0; }
}   // namespace

int ErrorEstimator::largest_index() const {
  int best = -1;
  double e = -1;   // the first column of the largest d_c (a NaN d_c is never the largest)
  for (std::size_t k = 0; k < cols_.size(); ++k) {
    if (relative(max_diff_[k], max_ref_[k]) > e) e = relative(max_diff_[k], max_ref_[k]), best = static_cast<int>(k);
  }
  return best;
}

double ErrorEstimator::largest() const {
  const int k = largest_index();
  return k < 0 ? 0 : relative(max_diff_[k], max_ref_[k]);
}

std::string ErrorEstimator::largest_column() const {
  const int k = largest_index();
  return k < 0 ? "" : names_[k];
}

double ErrorEstimator::largest_t() const {
  const int k = largest_index();
  return k < 0 ? 0 : diff_t_[k];
}

std::optional<Warning> ErrorEstimator::warning() const {
  if (!(largest() > kErrorEstimateWarning)) return std::nullopt;
  Warning w;
  w.kind = "error_estimate";
  w.subject = largest_column();
  w.subjects = {w.subject};
  w.quantity = "max |y - y_second| / max |y_second|";
  w.bound = kErrorEstimateWarning;
  char r[32];
  std::snprintf(r, sizeof r, "%.3g", fixed_ ? max_step_ : rtol_);
  w.why = std::string("the second integration at ") + (fixed_ ? "max_step " : "rtol ") + r +
          " differs by more than 1 % of the column's amplitude";
  w.rows = compared_;
  w.first_t = w.worst_t = largest_t();
  w.worst = largest();
  return w;
}

Json ErrorEstimator::json() const {
  Json columns = Json::object();
  for (std::size_t k = 0; k < cols_.size(); ++k) {
    if (max_ref_[k] != 0 || max_diff_[k] != 0) columns[names_[k]] = relative(max_diff_[k], max_ref_[k]);
  }
  return {{"method", method_},
          {"rtol", rtol_},
          {"max_step", max_step_},
          {"status", status_},
          {"rows_compared", compared_},
          {"t_compared", t_compared_},
          {"largest_relative_difference", largest()},
          {"column", largest_column()},
          {"t", largest_t()},
          {"normalization", "per column: max over the rows of |y - y_second| / max over the rows of |y_second|"},
          {"columns", columns}};
}

ErrorEstimator& estimate_error(Simulation& run) {
  auto e = std::make_unique<ErrorEstimator>(run.desc(), run.control_desc(), run.settings(), run.state_form(),
                                            run.integrator_options());
  ErrorEstimator& estimator = *e;
  run.observe(std::move(e));
  return estimator;
}

std::string ErrorEstimator::message() const {
  char b[512];
  std::snprintf(b, sizeof b,
                "error estimate: the outputs differ from a second %s run at %s %.3g by at most %.3g of a column's "
                "amplitude (%s at t = %.6g s; %ld rows compared, second run %s)",
                method_.c_str(), fixed_ ? "max_step" : "rtol", fixed_ ? max_step_ : rtol_, largest(),
                largest_column().c_str(), largest_t(), compared_, status_.c_str());
  return b;
}

}   // namespace flexsim
