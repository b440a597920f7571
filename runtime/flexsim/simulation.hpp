// The system as a first-order ODE for the integrators, and the integrators themselves.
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
#include <string>
#include <vector>

#include "flexsim/energy.hpp"
#include "flexsim/model.hpp"
#include "flexsim/workspace.hpp"

namespace flexsim {

/// How the integrator carries the orbit: as deviations from the reference circular orbit
/// (Encke's method, the default) or as the absolute r, theta, psi_1 (to measure the difference).
enum class StateForm { Encke, Absolute };

class Plant {
 public:
  explicit Plant(const Model& m, StateForm form = StateForm::Encke);

  const Model& model() const { return m_; }
  int size() const { return 2 * static_cast<int>(m_.integrated.size()) + 1; }
  int n_integrated() const { return static_cast<int>(m_.integrated.size()); }

  /// The initial state of MODEL.md §9 (beta(0) from the scene, W = 0).
  std::vector<double> initial_state() const;
  /// All coordinates and rates at (t, y): integrated ones from y, specified ones from profiles;
  /// and the specified coordinates' accelerations (Model::specified order) unless qdd_spec is null.
  void full_state(double t, const double* y, double* q, double* qd, double* qdd_spec = nullptr) const;
  /// y' = f(t, y).  Also leaves q'' and the multipliers in qdd() and lambda().
  void rhs(double t, const double* y, double* ydot);
  /// Energy at (t, y), with the orbit deviations taken from y.
  EnergyTerms energy(double t, const double* y);

  const std::vector<double>& q() const { return q_; }
  const std::vector<double>& qd() const { return qd_; }
  const std::vector<double>& qdd() const { return qdd_; }
  const std::vector<double>& lambda() const { return lambda_; }
  Workspace& workspace() { return ws_; }
  /// Nominal magnitude of each state component, for absolute tolerances (atol = rtol * scale).
  std::vector<double> state_scale() const;
  /// Name of state component i, for diagnostics ("y_q:alpha_1", "y_v:delta_1_1", "W").
  std::string state_name(int i) const;

  /// Optional generalized forces Q(t, q, q') added to the constant actuator forces (controller).
  std::function<void(double t, const double* q, const double* qd, double* Q)> extra_forces;

 private:
  const Model& m_;
  StateForm form_;
  Workspace ws_;
  std::vector<double> ref0_, ref_rate_;   // per integrated coordinate
  std::vector<double> q_, qd_, qdd_, Q_, qdd_spec_, lambda_;
  void generalized_forces(double t);
  double power() const;
};

/// Integrator choice (SUNDIALS): CVODE BDF (the paper's Gear method) with a dense direct or a
/// matrix-free SPGMR linear solver, CVODE Adams, ARKODE explicit Dormand-Prince 5(4) and
/// Fehlberg 8(7).  Scene and command-line names: bdf, bdf-spgmr, adams, dopri5, rk8.
/// Two more explicit ARKODE tables serve as references for the work-precision study:
/// Kennedy-Carpenter ARK5(4)8L[2]SAb (ark548) and Cash-Karp 5(4) (cashkarp5).
enum class Method { BdfDense, BdfSpgmr, Adams, DormandPrince, Fehlberg8, Ark548, CashKarp5 };

/// The method of a scene/command-line name; false if unknown.
bool method_from_name(const std::string& name, Method* out);
const char* method_name(Method m);

struct IntegratorOptions {
  Method method = Method::BdfDense;
  double rtol = 1e-8;
  double atol_factor = 1.0;   ///< atol_i = rtol * atol_factor * scale_i
  double max_step = 0;        ///< 0: no limit
  long max_steps = 1000000;   ///< per output interval
};

struct IntegratorStats {
  long steps = 0, rhs_evals = 0, jac_evals = 0, lin_iters = 0, err_test_fails = 0, nonlin_fails = 0;
  double last_step = 0;
};

/// A failure of the integrator, with the time, the last step size and the state component
/// that dominated the local error.
class IntegratorError : public std::runtime_error {
 public:
  IntegratorError(const std::string& what, double t, IntegratorStats stats)
      : std::runtime_error(what), t(t), stats(stats) {}
  double t;
  IntegratorStats stats;   ///< up to the failure
};

/// Integrates from t = 0 to t_end; `output(t, y)` is called at t = 0, every output_dt and at t_end.
/// Throws IntegratorError on failure (after output() has seen every step up to it).
IntegratorStats integrate(Plant& plant, double t_end, double output_dt, const IntegratorOptions& opt,
                          const std::function<void(double, const double*)>& output);

}  // namespace flexsim
