// The system as a first-order ODE for the integrators (integrator.hpp).
//
// State y = [y_q, y_v, W]: for every integrated (free or actuated) coordinate its deviation
// from a reference motion, q = q_ref0 + q_ref_rate t + y_q and q' = q_ref_rate + y_v, then the
// work W of actuators, constraint forces and dampers (the energy balance E - E0 - W = 0).
// The reference motion is the circular orbit (r0, n0) for r and theta and the constant pitch
// for psi_1 (Encke's method): the integrator then carries metres, not the 6.8e6 m of the orbit
// radius, whose ulp alone is worth 1e-3 J.  Specified coordinates are not in the state: they
// come from their profiles.
#pragma once

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "flexsim/dynamics.hpp"
#include "flexsim/energy.hpp"
#include "flexsim/model.hpp"
#include "flexsim/workspace.hpp"

namespace flexsim {

/// How the integrator carries the orbit: as deviations from the reference circular orbit
/// (Encke's method, the default) or as the absolute r, theta, psi_1 (to measure the difference).
enum class StateForm { Encke, Absolute };

/// A state at which the right-hand side cannot be evaluated but a shorter step may avoid (a
/// length outside its range): the integrator retries with a smaller step instead of failing.
class RecoverableRhsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The plant of either model: it asks the model (Dynamics) once per evaluation.
class Plant {
 public:
  explicit Plant(const Model& m, StateForm form = StateForm::Encke);
  explicit Plant(const spatial::Model& m, StateForm form = StateForm::Encke);

  /// The planar model, for what still reads its bodies (output rows, controller, analyses);
  /// throws std::logic_error on the spatial model's plant (spatial()).
  const Model& model() const;
  const spatial::Model* spatial() const { return dyn_->spatial(); }
  const Coordinates& coordinates() const { return c_; }
  int size() const { return 2 * static_cast<int>(c_.integrated.size()) + 1; }
  int n_integrated() const { return static_cast<int>(c_.integrated.size()); }

  /// The initial state of MODEL.md §9 (beta(0) from the scene, W = 0).
  std::vector<double> initial_state() const;
  /// The state y of all coordinates and rates at t (the inverse of full_state; W = 0).
  std::vector<double> state_of(double t, const double* q, const double* qd) const;
  /// All coordinates and rates at (t, y): integrated ones from y, specified ones from profiles;
  /// and the specified coordinates' accelerations (Model::specified order) unless qdd_spec is null.
  void full_state(double t, const double* y, double* q, double* qd, double* qdd_spec = nullptr) const;
  /// y' = f(t, y).  Also leaves q'' and the multipliers in qdd() and lambda().  Throws
  /// RecoverableRhsError at a length outside its range.
  void rhs(double t, const double* y, double* ydot);
  /// q'' (all n coordinates) and the multipliers (Model::specified order) at (t, q, q') of all
  /// coordinates, with the plant's forces; the specified accelerations come from the profiles.
  void accelerations(double t, const double* q, const double* qd, double* qdd, double* lambda);
  /// The constant generalized force on actuated coordinate c (index in q): the scene's torque
  /// or force until set_input() changes it.  A controller's inputs add to it.
  double input(int c) const { return force_[c]; }
  void set_input(int c, double value) { force_[c] = value; }
  /// Energy at (t, y), with the orbit deviations taken from y.
  EnergyTerms energy(double t, const double* y);

  const std::vector<double>& q() const { return q_; }
  const std::vector<double>& qd() const { return qd_; }
  const std::vector<double>& qdd() const { return qdd_; }
  const std::vector<double>& lambda() const { return lambda_; }
  /// The planar model's workspace (as model()).
  Workspace& workspace();
  /// Nominal magnitude of each state component, for absolute tolerances (atol = rtol * scale).
  std::vector<double> state_scale() const;
  /// Name of state component i, for diagnostics ("y_q:alpha_1", "y_v:delta_1_1", "W").
  std::string state_name(int i) const;

  /// Optional generalized forces Q(t, q, q') added to the constant actuator forces (controller).
  std::function<void(double t, const double* q, const double* qd, double* Q)> extra_forces;

 private:
  std::unique_ptr<Dynamics> dyn_;
  const Coordinates& c_;
  StateForm form_;
  std::vector<int> lengths_;   // the telescopic units' l, checked against their ranges
  std::vector<double> ref0_, ref_rate_;   // per integrated coordinate
  std::vector<double> q_, qd_, qdd_, Q_, qdd_spec_, lambda_, force_;
  Plant(std::unique_ptr<Dynamics> dyn, StateForm form);
  void generalized_forces(double t);
  double power() const;
};

}   // namespace flexsim
