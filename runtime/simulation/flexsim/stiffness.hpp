// The scene's stiffness and the integrator `auto` chooses from it.
//
// rho = the spectral radius of the Jacobian J = df/dy of the first-order system (plant.hpp) at
// t = 0 and the initial state: the highest natural frequency of an undamped scene, or the
// fastest decay of a damped or controlled one (Fig. 8's closed loop: a real eigenvalue near
// -654 1/s).  Computed by power iteration on J^2 in the nominal sizes of the state
// (Plant::state_scale), J v by a forward difference of the right-hand side: 2 right-hand sides an
// iteration, O(N) each, where the natural modes (modes.hpp) need the dense linear model and its
// O(n^3) eigenvalues (19 s of CPU for the 100-unit arm).  For an eigenvalue pair +-i omega, J^2
// has -omega^2 on the pair's plane exactly, so the iteration's growth converges to omega^2 even
// though J itself only rotates there.
//
// The rule (docs/accuracy.md, "integrator: auto"):
//   stiff  <=>  rho * output_dt > kStiffOutputRatio: the fastest motion turns through more than
//              kStiffOutputRatio radians (160 periods) between two output rows, so the output cannot
//              show it and a method that may step over it (BDF) pays for its Newton iteration;
//   non-stiff: an Adams method, which must follow the fastest motion anyway, at high order;
//   size: up to kDenseStates states a dense Jacobian is cheap (adams, bdf); beyond, no dense
//              matrix: adams-fp (fixed-point corrector) or bdf-spgmr (matrix-free Krylov).
#pragma once

#include <string>

#include "flexsim/integrator.hpp"
#include "flexsim/plant.hpp"

namespace flexsim {

inline constexpr double kStiffOutputRatio = 1000;
inline constexpr int kDenseStates = 60;

/// rho(J) at t = 0, the initial state (1/s); `iterations` power steps on J^2 (2 right-hand sides each).
double spectral_radius(Plant& plant, int iterations = 40);

struct MethodChoice {
  Method method;
  double rho = 0;            ///< spectral_radius(), 1/s
  double rho_output_dt = 0;  ///< rho * output_dt
  std::string reason;        ///< one line for run.json and the command line
};

/// The method `auto` stands for on this plant at this output step.
MethodChoice choose_method(Plant& plant, double output_dt);

/// `options` with Method::Auto replaced by choose_method()'s; other methods unchanged (and
/// `choice`, if given, says so with rho = 0).
IntegratorOptions resolve_method(const IntegratorOptions& options, Plant& plant, double output_dt,
                                 MethodChoice* choice = nullptr);

}  // namespace flexsim
