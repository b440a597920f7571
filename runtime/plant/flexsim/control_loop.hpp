// The sampled control loop around the Controller (issue 27): zero-order hold, measurement
// delay, measurement noise and the actuators' slew-rate limits (docs/control.md).
//
// At t_k = k h the loop measures the plant's state, adds Gaussian noise to the controlled
// coordinates and rates, keeps the measurement, and asks the Controller for u from the
// measurement of t_k - d (d = m h: the one of sample k - m, or of sample 0 while k < m: before
// the start the system rests in its initial state).  Each input then moves from its held value
// by at most rate_max h (u_{-1} = 0) and is held on [t_k, t_{k+1}); the run restarts the
// integrator at every sample, so no step straddles a jump of u.  What acts beside the feedback
// linearization (control.vibration, Controller::set_beside) is in the Controller's u, computed
// from the same measurement, clipped at u_max with it and held in the same u.
//
// Without sampling, a delay d is continuous: u(t) = u(t, state of t - d), the state of t - d from
// a StateHistory of the run's states every d/4 s, between them cubic Hermite interpolants; the
// run caps the integrator's step at d/4, so that no evaluation asks beyond the last node.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "flexsim/control.hpp"

namespace flexsim {

/// The rules of a loop's options (h > 0; d >= 0 and a whole number of samples when sampled;
/// noise and rate_max only with sampling; sigma >= 0; rate_max > 0), for the scene parser and
/// the run alike: throws ControlError with the scene key (`control.delay`,
/// `control.coordinates.NAME.rate_max`).
void check_loop(const ControlDesc& control);

/// control.model's rule: the controller's model has the plant's coordinates, in order (it may
/// change numbers only; the Controller indexes the plant's q by its own model's).  Throws
/// ControlError at `control.model`.
void check_controller_model(const Coordinates& plant, const Coordinates& model);

/// The plant's past states for a continuous delay: nodes (t_i, q, q', q'') added in time order,
/// between two nodes the cubic Hermite interpolants of q (from q, q') and of q' (from q', q''),
/// before the first node the state at rest before the start (q0, 0 acceleration: q0 + q0' tau
/// would leave the rest; the initial state itself, as the sampled loop's sample 0).
class StateHistory {
 public:
  /// Nodes older than `span` before the last one are dropped.
  StateHistory(double span, std::vector<double> q0, std::vector<double> qd0);
  void add(double t, const double* q, const double* qd, const double* qdd);
  /// q(tau) and q'(tau); false beyond the last node.
  bool at(double tau, double* q, double* qd) const;

 private:
  struct Node {
    double t;
    std::vector<double> q, qd, qdd;
  };
  double span_;
  std::vector<double> q0_, qd0_;
  std::deque<Node> nodes_;
};

class ControlLoop {
 public:
  /// The Controller of the run on the plant's model (whose coordinates the Controller's indices
  /// name: a mismatched controller model has the same coordinates); (q0, q0') the initial state.
  ControlLoop(Controller& controller, const ControlLoopDesc& desc, const Coordinates& plant,
              const std::vector<double>& q0, const std::vector<double>& qd0);

  /// The time of the next sample, k h.
  double next_sample() const { return static_cast<double>(k_) * (history_ ? spacing_ : h_); }
  /// Sample k at t = k h from the plant's state (q, q'): measure, delay, compute, limit, hold.
  /// Throws ControlError as Controller::apply.
  void sample(double t, const double* q, const double* qd);
  /// Q += the held inputs (the plant's extra forces between samples).
  void add_held(double* Q) const;
  double held(int j) const { return u_[j]; }

  /// A continuous delay (no sample_period): next_sample() is then the next node of the history,
  /// every node_spacing() = d/4, which the run adds (record) with the plant's accelerations.
  bool continuous_delay() const { return history_.has_value(); }
  double node_spacing() const { return spacing_; }
  void record(double t, const double* q, const double* qd, const double* qdd);
  /// Q += u(t, state of t - d) (the plant's extra forces); held() is then this u.  Throws
  /// ControlError as Controller::apply, and beyond the history (a step longer than d/4).
  void apply_delayed(double t, double* Q);

  long samples() const { return k_; }
  /// Samples at which target j's demanded input was clipped at u_max, or its change at rate_max h.
  long at_u_max(int j) const { return at_u_max_[j]; }
  long at_rate_max(int j) const { return at_rate_max_[j]; }

 private:
  struct Measurement {
    std::vector<double> q, qd;
  };
  Controller& ctl_;
  double h_, d_, spacing_;
  std::optional<StateHistory> history_;
  std::vector<double> q_delayed_, qd_delayed_;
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
  void demand(double t, const double* q, const double* qd);   // Q_ = the controller's u
};

}   // namespace flexsim
