// The integrator driver: integrates a Plant's first-order system y' = f(t, y) (plant.hpp) by
// one of the methods of kMethodNames, each of a family behind one interface (method_family.hpp:
// CVODE, ARKODE, the fixed-step tables, exp-adams).
//
// Methods: CVODE BDF (the paper's Gear method) with a dense direct or a matrix-free SPGMR
// linear solver, CVODE Adams with a Newton corrector on a dense difference-quotient Jacobian
// (adams) or a fixed-point corrector, no Jacobian and no linear solve (adams-fp), ARKODE explicit Dormand-Prince 5(4) and Fehlberg 8(7);
// the exponential Adams method of order kExpAdamsOrder at a fixed step of at most max_step
// (exp-adams, exponential_adams.hpp: no step size control, a local error estimate that ends the
// run beyond max_local_error, for long runs of oscillating systems at tight accuracy,
// docs/numerics.md); and two
// more explicit ARKODE tables, reference-only (the work-precision study's references):
// Kennedy-Carpenter ARK5(4)8L[2]SAb (ark548) and Cash-Karp 5(4) (cashkarp5).
//
// Output times t_k = min(t_end, k output_dt), k = 0, 1, ...  The integrator takes its steps
// one at a time towards the next output time: CVODE steps past it and interpolates there with
// its own order; the explicit methods step exactly onto it (ARKODE's Hermite interpolant is of
// lower order than Fehlberg 8, and at tight tolerances its error, ~1e-8 here, would hide
// theirs).  So the steps, hence the output, do not depend on where a caller pauses.
#pragma once

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "flexsim/plant.hpp"

namespace flexsim {

enum class Method {
  BdfDense,
  BdfSpgmr,
  Adams,
  AdamsFixedPoint,
  DormandPrince,
  Fehlberg8,
  ExponentialAdams,
  Ark548,
  CashKarp5,
  Auto
};

/// exp-adams' order: 12 (docs/numerics.md, "exp-adams": over one orbit of case 1 ...).
inline constexpr int kExpAdamsOrder = 12;
/// exp-adams' largest state: its start forms the n x n matrix functions phi_j(hJ) in long double,
/// O(n^3), and again at every restart (their cost: docs/numerics.md, "exp-adams").
inline constexpr int kExpAdamsMaxStates = 1000;
/// exp-adams' default bound on its local error estimate (IntegratorStats::local_error), from what
/// the paper scenes' stable and unstable runs make (docs/numerics.md, "Its local error").
inline constexpr double kExpAdamsMaxLocalError = 1e-2;

/// The one table of integrator names: name, method, and whether scenes and the command line
/// may choose it (the reference-only methods are run by the work-precision study itself).
/// Method::Auto ("auto") is not a method: resolve_method() (stiffness.hpp) replaces it by one
/// chosen from the scene's stiffness before an Integrator is made.
struct MethodName {
  const char* name;
  Method method;
  bool user_facing;
};
inline constexpr MethodName kMethodNames[] = {{"bdf", Method::BdfDense, true},
                                              {"bdf-spgmr", Method::BdfSpgmr, true},
                                              {"adams", Method::Adams, true},
                                              {"adams-fp", Method::AdamsFixedPoint, true},
                                              {"dopri5", Method::DormandPrince, true},
                                              {"rk8", Method::Fehlberg8, true},
                                              {"exp-adams", Method::ExponentialAdams, true},
                                              {"ark548", Method::Ark548, false},
                                              {"cashkarp5", Method::CashKarp5, false},
                                              {"auto", Method::Auto, true}};

/// The method of a name; false if unknown, or reference-only and `user_facing_only`.
bool method_from_name(const std::string& name, Method* out, bool user_facing_only = true);
const char* method_name(Method m);
/// The user-facing names of kMethodNames, in its order: for "did you mean", Python's INTEGRATORS.
std::vector<std::string> user_facing_methods();
/// The same between separators ("bdf | bdf-spgmr | ... | auto"), for messages and usage text.
std::string user_facing_method_names(const char* separator = " | ");

/// What a run integrates and how, as a scene's `simulation:` section gives it.
struct SimulationSettings {
  double t_end = 100;   ///< s
  double output_dt = 1;   ///< s between output rows
  std::string integrator = "auto";   ///< a user-facing name of kMethodNames (auto: stiffness.hpp)
  double rtol = 1e-8;
  double atol_factor = 1;   ///< atol_i = rtol * atol_factor * nominal size of component i
  double max_step = 0;   ///< s; 0: none
  /// exp-adams: the bound on its local error estimate (IntegratorStats::local_error), > 0
  double max_local_error = kExpAdamsMaxLocalError;
};

/// The rules of SimulationSettings' values, one place for the scene parser and the command line.
bool valid_rtol(double rtol);   ///< rtol in (0, 0.1]
/// Whether the integrator of this name takes fixed steps of max_step (exp-adams), which it then
/// needs > 0; it has no step size control and ignores rtol (its local error estimate is weighted
/// with atol_factor, and bounded by max_local_error).
bool fixed_step_method(Method method);
bool fixed_step_method(const std::string& integrator);   ///< of a name (false if unknown)
inline constexpr const char* kRtolRange = "(0, 0.1]";
bool valid_max_local_error(double e);   ///< > 0 (and not NaN)

struct IntegratorOptions {
  Method method = Method::BdfDense;
  double rtol = 1e-8;
  double atol_factor = 1.0;   ///< atol_i = rtol * atol_factor * scale_i
  double max_step = 0;   ///< 0: no limit
  double max_local_error = kExpAdamsMaxLocalError;   ///< exp-adams: a step's estimate beyond it fails the run
  /// s; > 0: the explicit methods take fixed steps, no error control (rtol and atol_factor have
  /// no effect): each output interval in the fewest equal steps of at most this size; for the
  /// work-precision reference, which checks itself against twice the step.  Such a run stops
  /// only at output times (advance_to's t = tout).  0: adaptive.  Refused for the CVODE methods.
  double fixed_step = 0;
  long max_steps = 1000000;   ///< per output interval (exp-adams steps at fixed_step = max_step, which it needs > 0)
  /// SUNDIALS' own serial vector, dense matrix and LU operations instead of the compiled ones
  /// (serial_ops.hpp): the
  /// same results bit for bit, slower; for the test that says so.
  bool library_vector_ops = false;
};

/// The options of a settings' integrator, rtol, atol_factor, max_step and max_local_error; throws
/// std::invalid_argument for an integrator name that is not user-facing.
IntegratorOptions integrator_options(const SimulationSettings& s);

struct IntegratorStats {
  long steps = 0, rhs_evals = 0, jac_evals = 0, lin_iters = 0, err_test_fails = 0, nonlin_fails = 0;
  double last_step = 0;
  /// exp-adams: the largest local error estimate of a step relative to the state's size,
  /// max_i |le_i| / (|y_i| + atol_factor scale_i) (scale: Plant::state_scale; docs/numerics.md:
  /// the rtol at which CVODE's error test, in the max norm, would just have passed the step;
  /// above max_local_error the run fails), the time at the end of that step and the state
  /// component i (Plant::state_name); -1 before any estimate (other methods: always).
  double local_error = 0, local_error_t = 0;
  int local_error_in = -1;
  /// Adds another stretch's counts (a restarted integrator, a continued run); last_step stays,
  /// the largest local error estimate is the larger one.
  IntegratorStats& operator+=(const IntegratorStats& o) {
    steps += o.steps, rhs_evals += o.rhs_evals, jac_evals += o.jac_evals, lin_iters += o.lin_iters;
    err_test_fails += o.err_test_fails, nonlin_fails += o.nonlin_fails;
    if (o.local_error_in >= 0 && (local_error_in < 0 || o.local_error > local_error)) {
      local_error = o.local_error, local_error_t = o.local_error_t, local_error_in = o.local_error_in;
    }
    return *this;
  }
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

class MethodFamily;   // method_family.hpp: CVODE, ARKODE, the fixed-step tables, exp-adams

/// One integrator on a plant, from t = 0 and the plant's initial state: the family of its
/// method (method_family.hpp) and the steps towards the output times.
class Integrator {
 public:
  Integrator(Plant& plant, const IntegratorOptions& opt);
  ~Integrator();
  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;

  /// Takes steps towards the output time tout until the solution reaches t (t() < t <= tout),
  /// then leaves y(t) in y() and returns true; or returns false at the first step boundary
  /// at which `stop` (may be empty) says true, with t() and y() that step's.  The steps
  /// depend on tout, not on t.  Throws IntegratorError on failure, or after
  /// IntegratorOptions::max_steps steps in one call.
  bool advance_to(double t, double tout, const std::function<bool()>& stop = {});
  /// The time and state of the last advance_to().
  double t() const { return t_; }
  const double* y() const;
  /// Restarts the integrator at (t, y): after a change of the plant's inputs.
  void reinit(double t, const double* y);
  IntegratorStats stats() const;

 private:
  std::unique_ptr<MethodFamily> f_;
  double t_ = 0;
};

/// Integrates from t = 0 to t_end; `output(t, y)` is called at every output time.
/// Throws IntegratorError on failure (after output() has seen every output time up to it).
IntegratorStats integrate(Plant& plant, double t_end, double output_dt, const IntegratorOptions& opt,
                          const std::function<void(double, const double*)>& output);

}   // namespace flexsim
