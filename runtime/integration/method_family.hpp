// The integrator's method families behind one interface (private to the simulation library):
// an Integrator (flexsim/integrator.hpp) holds one MethodFamily, made by make_method_family()
// from its options:
//
//   CvodeFamily       bdf, bdf-spgmr, adams, adams-fp     cvode_family.cpp
//   ArkodeFamily      dopri5, rk8, ark548, cashkarp5      arkode_family.cpp
//   FixedStepFamily   the same tables at IntegratorOptions::fixed_step, no error control
//   ExpAdamsFamily    exp-adams at max_step               fixed_step_family.cpp
//
// Each takes one step at a time towards an output time, says y there, restarts and counts.
#pragma once

#include <cstdio>   // before arkode_butcher.h, which uses FILE without it

#include <arkode/arkode_butcher_erk.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <memory>
#include <string>

#include "flexsim/integrator.hpp"

namespace flexsim {

/// The right-hand side's user data: the plant, and the last failure's reason.
struct Callback {
  Plant* plant;
  std::string error;
};

/// f(t, y) into ydot: 0, 1 (recoverable: a RecoverableRhsError or a value that is not finite;
/// the adaptive methods retry with a smaller step) or -1, with the reason in the Callback.
int rhs_cb(realtype t, N_Vector y, N_Vector ydot, void* data);
/// SUNDIALS' error messages, appended to the Callback's reason.
void err_cb(int, const char* module, const char* function, char* msg, void* data);

class MethodFamily {
 public:
  /// SUNDIALS' context and the state y at t = 0, the plant's initial state.
  MethodFamily(Plant& plant, const IntegratorOptions& opt);
  virtual ~MethodFamily();
  MethodFamily(const MethodFamily&) = delete;
  MethodFamily& operator=(const MethodFamily&) = delete;

  /// One step towards tout (the explicit methods: never past it), y and tn at its end; false
  /// on failure, with the reason in cb.error.
  virtual bool step(double tout) = 0;
  /// y(t) for t <= tn into yout (exactly y when t = tn).
  void interpolate(double t);
  /// Restarts at (t, y): after a change of the plant's inputs.
  void reinit(double t, const double* y);
  /// Counts since the start, over every restart.
  IntegratorStats stats() const;
  /// The failure diagnostic at t: the last step and the component with the largest weighted
  /// local error, then cb.error.
  std::string diagnose(double t) const;

  Plant& plant;
  const IntegratorOptions opt;
  Callback cb;
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;   // the state at tn (its clones do the compiled operations, serial_ops.hpp)
  N_Vector yout = nullptr;   // at the last output
  double tn = 0;   // the time of the last step

 protected:
  static void check(bool ok, const char* what);
  /// atol_i = rtol atol_factor scale_i, for the adaptive methods (the caller destroys it).
  N_Vector new_atol() const;
  /// y(t), t inside the last step, by the method's interpolant; false: the method has none.
  virtual bool dense_output(double t, N_Vector out) const = 0;
  /// The method's own restart at (tn, y).
  virtual void restart() = 0;
  /// Counts since the last restart.
  virtual IntegratorStats stretch_stats() const = 0;
  /// The component with the largest weighted local error of the last step; -1: not known.
  virtual int worst_component() const = 0;

 private:
  IntegratorStats base_;   // counts before the last restart
};

/// The component i with the largest |ele_i ewt_i|: SUNDIALS' local error estimate and weights.
int weighted_worst(N_Vector ele, N_Vector ewt);

/// The explicit table of an ARKODE method (dopri5, rk8, ark548, cashkarp5; exp-adams' start: rk8).
ARKODE_ERKTableID explicit_table(Method method);
/// Whether a method is one of the explicit tables (a fixed step may be given).
bool explicit_table_method(Method method);

/// The family of opt.method, after the checks of its options (std::invalid_argument; Auto:
/// std::logic_error, resolve_method() first).
std::unique_ptr<MethodFamily> make_method_family(Plant& plant, const IntegratorOptions& opt);

std::unique_ptr<MethodFamily> make_cvode_family(Plant& plant, const IntegratorOptions& opt);
std::unique_ptr<MethodFamily> make_arkode_family(Plant& plant, const IntegratorOptions& opt);
/// opt.fixed_step > 0, an explicit table's method.
std::unique_ptr<MethodFamily> make_fixed_step_family(Plant& plant, const IntegratorOptions& opt);
/// opt.fixed_step = opt.max_step > 0.
std::unique_ptr<MethodFamily> make_exp_adams_family(Plant& plant, const IntegratorOptions& opt);

}   // namespace flexsim
