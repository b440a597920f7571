// The sampled control loop around the Controller (issue 27): zero-order hold, measurement
// delay, measurement noise and the actuators' slew-rate limits (docs/control.md).
//
// At t_k = k h the loop measures the plant's state, adds Gaussian noise to the controlled
// coordinates and rates, keeps the measurement, and asks the Controller for u from the
// measurement of t_k - d (d = m h: the one of sample k - m, or of sample 0 while k < m: before
// the start the system rests in its initial state).  Each input then moves from its held value
// by at most rate_max h (u_{-1} = 0) and is held on [t_k, t_{k+1}); the run restarts the
// integrator at every sample, so no step straddles a jump of u.
#pragma once

#include <cstdint>
#include <deque>
#include <random>
#include <vector>

#include "flexsim/control.hpp"

namespace flexsim {

class ControlLoop {
 public:
  /// The Controller of the run on the plant's model (whose coordinates the Controller's indices
  /// name: a mismatched controller model has the same coordinates).
  ControlLoop(Controller& controller, const ControlLoopDesc& desc, const Model& plant);

  /// The time of the next sample, k h.
  double next_sample() const { return static_cast<double>(k_) * h_; }
  /// Sample k at t = k h from the plant's state (q, q'): measure, delay, compute, limit, hold.
  /// Throws ControlError as Controller::apply.
  void sample(double t, const double* q, const double* qd);
  /// Q += the held inputs (the plant's extra forces between samples).
  void add_held(double* Q) const;
  double held(int j) const { return u_[j]; }

  long samples() const { return k_; }
  /// Samples at which target j's demanded input was clipped at u_max, or its change at rate_max h.
  long at_u_max(int j) const { return at_u_max_[j]; }
  long at_rate_max(int j) const { return at_rate_max_[j]; }

 private:
  struct Measurement {
    std::vector<double> q, qd;
  };
  Controller& ctl_;
  double h_;
  std::size_t m_;   // the delay in samples
  std::vector<double> rate_max_;
  std::optional<MeasurementNoise> noise_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_;
  std::deque<Measurement> past_;   // the last m + 1 measurements, the oldest first
  std::vector<bool> angle_;   // target j is an angle (its noise in radians)
  std::vector<double> u_, Q_;
  std::vector<long> at_u_max_, at_rate_max_;
  long k_ = 0;
  void add_noise(Measurement* m);
};

}   // namespace flexsim
