#include "flexsim/control_loop.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "flexsim/control.hpp"

namespace flexsim {

void check_loop(const ControlDesc& control) {
  const ControlLoopDesc& d = control.loop;
  const auto fail = [](const std::string& key, const std::string& why) { throw ControlError("control." + key, why); };
  if (!(d.sample_period >= 0)) fail("sample_period", "must be > 0 (s)");
  if (!(d.delay >= 0)) fail("delay", "must be >= 0 (s)");
  if (d.sampled()) {
    const double k = d.delay / d.sample_period;   // a whole number of samples
    if (std::fabs(k - std::round(k)) > 1e-9 * std::max(1.0, k)) {
      std::ostringstream os;
      os << "must be a multiple of sample_period = " << d.sample_period << " s";
      fail("delay", os.str());
    }
  }
  if (d.noise) {
    if (!d.sampled()) fail("noise", "needs control.sample_period (the state is measured at the samples)");
    const std::pair<const char*, double> sigmas[] = {{"angle_deg", d.noise->angle},
                                                     {"rate_deg", d.noise->rate_angle},
                                                     {"length", d.noise->length},
                                                     {"rate_length", d.noise->rate_length}};
    for (const auto& [key, sigma] : sigmas) {
      if (!(sigma >= 0)) fail(std::string("noise.") + key, "must be >= 0 (a standard deviation)");
    }
  }
  for (std::size_t j = 0; j < d.rate_max.size() && j < control.targets.size(); ++j) {
    if (std::isinf(d.rate_max[j]) && d.rate_max[j] > 0) continue;   // none
    const std::string key = "coordinates." + control.targets[j].coordinate + ".rate_max";
    if (!(d.rate_max[j] > 0)) fail(key, "must be > 0 (N m/s or N/s)");
    if (!d.sampled()) fail(key, "needs control.sample_period (the input changes at the samples)");
  }
}

void check_controller_model(const Coordinates& plant, const Coordinates& model) {
  for (int i = 0; i < std::max(plant.n, model.n); ++i) {
    if (i >= plant.n || i >= model.n || plant.coords[i].name != model.coords[i].name) {
      throw ControlError("control.model", "changes the coordinates (the model has " +
                                              (i < model.n ? model.coords[i].name : "none") + " where the scene has " +
                                              (i < plant.n ? plant.coords[i].name : "none") +
                                              "): the controller's model may change the scene's numbers, not its coordinates");
    }
  }
}

// ---- StateHistory -----------------------------------------------------------------------------

StateHistory::StateHistory(double span, std::vector<double> q0, std::vector<double> qd0)
    : span_(span), q0_(std::move(q0)), qd0_(std::move(qd0)) {}

void StateHistory::add(double t, const double* q, const double* qd, const double* qdd) {
  const std::size_t n = q0_.size();
  nodes_.push_back({t, std::vector<double>(q, q + n), std::vector<double>(qd, qd + n), std::vector<double>(qdd, qdd + n)});
  while (nodes_.size() > 2 && nodes_[1].t < t - span_) nodes_.pop_front();
}

bool StateHistory::at(double tau, double* q, double* qd) const {
  const std::size_t n = q0_.size();
  if (tau <= 0 || nodes_.empty()) {
    if (tau > 0) return false;
    std::copy(q0_.begin(), q0_.end(), q);
    std::copy(qd0_.begin(), qd0_.end(), qd);
    return true;
  }
  if (tau > nodes_.back().t) return false;
  // the first node after tau, and the one before it
  const auto after = std::lower_bound(nodes_.begin(), nodes_.end(), tau, [](const Node& a, double t) { return a.t < t; });
  if (after == nodes_.begin()) return false;   // dropped: older than span
  const Node &a = *(after - 1), &b = *after;
  // p(s) = h00 p0 + h10 h p0' + h01 p1 + h11 h p1',  s = (tau - t0) / h
  const double h = b.t - a.t, s = (tau - a.t) / h;
  const double h00 = (2 * s - 3) * s * s + 1, h10 = ((s - 2) * s + 1) * s, h01 = (3 - 2 * s) * s * s, h11 = (s - 1) * s * s;
  for (std::size_t i = 0; i < n; ++i) {
    q[i] = h00 * a.q[i] + h10 * h * a.qd[i] + h01 * b.q[i] + h11 * h * b.qd[i];
    qd[i] = h00 * a.qd[i] + h10 * h * a.qdd[i] + h01 * b.qd[i] + h11 * h * b.qdd[i];
  }
  return true;
}

// ---- ControlLoop ------------------------------------------------------------------------------

ControlLoop::ControlLoop(Controller& controller, const ControlLoopDesc& desc, const Coordinates& plant,
                         const std::vector<double>& q0, const std::vector<double>& qd0)
    : ctl_(controller),
      h_(desc.sample_period),
      d_(desc.delay),
      spacing_(desc.delay / 4),
      q_delayed_(plant.n),
      qd_delayed_(plant.n),
      m_(desc.sampled() ? static_cast<std::size_t>(std::llround(desc.delay / desc.sample_period)) : 0),
      rate_max_(desc.rate_max),
      noise_(desc.noise),
      rng_(desc.noise ? desc.noise->seed : 0),
      u_(controller.n_targets(), 0.0),
      Q_(plant.n, 0.0),
      at_u_max_(controller.n_targets(), 0),
      at_rate_max_(controller.n_targets(), 0) {
  rate_max_.resize(controller.n_targets(), std::numeric_limits<double>::infinity());
  for (int j = 0; j < controller.n_targets(); ++j) {
    angle_.push_back(is_angle_coordinate(plant.coords[controller.plant_index(j)].name));
  }
  if (!desc.sampled() && desc.delay > 0) history_.emplace(desc.delay + 2 * spacing_, q0, qd0);
}

void ControlLoop::record(double t, const double* q, const double* qd, const double* qdd) {
  history_->add(t, q, qd, qdd);
  ++k_;
}

void ControlLoop::apply_delayed(double t, double* Q) {
  if (!history_->at(t - d_, q_delayed_.data(), qd_delayed_.data())) {
    throw ControlError("control.delay", "the state of t - d = " + std::to_string(t - d_) +
                                            " s is beyond the recorded history (a step longer than d/4)");
  }
  demand(t, q_delayed_.data(), qd_delayed_.data());
  for (int j = 0; j < ctl_.n_targets(); ++j) {
    u_[j] = Q_[ctl_.plant_index(j)];
    Q[ctl_.plant_index(j)] += u_[j];
  }
}

void ControlLoop::demand(double t, const double* q, const double* qd) {
  std::fill(Q_.begin(), Q_.end(), 0.0);
  ctl_.apply(t, q, qd, Q_.data());
}

void ControlLoop::add_noise(Measurement* m) {
  // one draw for each controlled coordinate and then its rate, in the targets' order
  for (int j = 0; j < ctl_.n_targets(); ++j) {
    const int i = ctl_.plant_index(j);
    const bool angle = angle_[j];
    m->q[i] += (angle ? noise_->angle : noise_->length) * normal_(rng_);
    m->qd[i] += (angle ? noise_->rate_angle : noise_->rate_length) * normal_(rng_);
  }
}

void ControlLoop::sample(double t, const double* q, const double* qd) {
  const int n = static_cast<int>(Q_.size());
  Measurement now{std::vector<double>(q, q + n), std::vector<double>(qd, qd + n)};
  if (noise_) add_noise(&now);
  past_.push_back(std::move(now));
  if (past_.size() > m_ + 1) past_.pop_front();
  const Measurement& seen = past_.front();   // of t - d, or of t = 0 while t < d
  demand(t, seen.q.data(), seen.qd.data());
  for (int j = 0; j < ctl_.n_targets(); ++j) {
    const double u = Q_[ctl_.plant_index(j)];   // clip_{u_max}(u_fl + v), the controller's
    if (std::fabs(ctl_.demanded(j)) >= ctl_.u_max(j)) ++at_u_max_[j];
    // |u_k - u_{k-1}| <= rate_max h
    const double du = rate_max_[j] * h_, step = u - u_[j];
    if (std::fabs(step) > du) ++at_rate_max_[j];
    u_[j] = std::fabs(step) > du ? u_[j] + std::copysign(du, step) : u;
  }
  ++k_;
}

void ControlLoop::add_held(double* Q) const {
  for (int j = 0; j < ctl_.n_targets(); ++j) Q[ctl_.plant_index(j)] += u_[j];
}

}   // namespace flexsim
