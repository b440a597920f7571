#include "flexsim/control_loop.hpp"

#include <algorithm>
#include <cmath>

#include "flexsim/control.hpp"

namespace flexsim {

ControlLoop::ControlLoop(Controller& controller, const ControlLoopDesc& desc, const Model& plant)
    : ctl_(controller),
      h_(desc.sample_period),
      m_(static_cast<std::size_t>(std::llround(desc.delay / desc.sample_period))),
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
  std::fill(Q_.begin(), Q_.end(), 0.0);
  ctl_.apply(t, seen.q.data(), seen.qd.data(), Q_.data());
  for (int j = 0; j < ctl_.n_targets(); ++j) {
    const double u = Q_[ctl_.plant_index(j)];   // clipped at u_max by the controller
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
