// The scene's stiffness and the integrator `auto` chooses from it (docs/numerics.md, "Stiffness").
//
// Stiff, after Hairer & Wanner (Solving ODEs II, IV.1): an explicit method's step is bounded by
// its stability, not by the accuracy the solution needs.  Both bounds come from the eigenvalues
// lambda of the Jacobian J = df/dy of the first-order system (plant.hpp) at t = 0 and the
// initial state, computed densely (n right-hand sides by forward differences in the nominal
// sizes of the state, Plant::state_scale, then Eigen's EigenSolver):
//   stability: an Adams step h needs h lambda inside a bounded region for every lambda, so
//              h <= s / rho with rho = max |lambda|, whatever the eigenvalue's direction;
//   accuracy:  a component that persists (decays by less than e^kDecayPerRow between two output
//              rows: -Re(lambda) output_dt <= kDecayPerRow) must be followed by any method, an
//              implicit one included, so h <= a / omega_resolve with omega_resolve the largest
//              |lambda| among them, at least 1 / output_dt (the output's own time scale).  A
//              component that decays faster is gone after a few rows; BDF steps over it.
//   stiff  <=>  rho / omega_resolve > kStiffRatio.
// An undamped fast oscillation (lambda near +-i omega) is persistent: ratio 1, non-stiff, every
// method resolves it (the 100-unit arm with 1e12 N m/rad joints).  A fast decay (large negative
// real part, Fig. 8's closed loop, a stiff damper) is not: ratio up to rho output_dt.
// kStiffRatio = 30: BDF (order <= 5) needs h omega ~ 0.03-0.07 for rtol 1e-10-1e-8 where
// Adams's stability allows h rho ~ 1.5, so BDF wins beyond a ratio of 20-45; measured
// break-even between 23 (Fig. 8: Adams 1.5 times faster at error 1e-7) and 40 (a damped joint:
// BDF 1.0-1.7 times faster).  kDecayPerRow = 1: a factor e a row (below 1e-10 in 23 rows).
// Beyond kSpectrumStates = 200 the dense eigenvalues cost too much (O(n^3): 0.1 s at 209 states,
// 0.4-0.65 s at 409, 16 s at 1209): rho and the dominant eigenvalue come from power iteration on
// J^2 and a Rayleigh-Ritz step (2 right-hand sides an iteration); a persistent dominant
// eigenvalue gives ratio 1, a decaying one the upper bound rho output_dt.
// Method: stiff -> BDF, non-stiff -> Adams; up to kDenseStates states with a dense Jacobian
// (bdf, adams), beyond without one (bdf-spgmr: matrix-free Krylov; adams-fp: fixed-point
// corrector).  One exception, measured: a persistent motion that turns more than kUnfollowedTurn
// rad between two rows (omega_resolve output_dt; joint_1e12's undamped rotor, 3978) is not
// followed in phase by either method at any rtol in reach (20 s of joint_1e12: 1-2 % error in
// beta at rtol 1e-10, 0.15-0.26 % at 1e-12, Adams and BDF alike); dense BDF damps it and
// lengthens its steps (1.7 times less CPU than Adams), so up to kDenseStates it gets bdf.
// Without a dense Jacobian BDF's Krylov solves fail on such a motion (bdf-spgmr 5.1 times
// slower than adams-fp on the 100-unit arm with 1e12 N m/rad joints): adams-fp.
#pragma once

#include <complex>
#include <string>
#include <vector>

#include "flexsim/integrator.hpp"
#include "flexsim/plant.hpp"

namespace flexsim {

inline constexpr double kStiffRatio = 30;
inline constexpr double kDecayPerRow = 1;
inline constexpr int kSpectrumStates = 200;
inline constexpr double kUnfollowedTurn = 1000;
inline constexpr int kPowerIterations = 40;
inline constexpr int kDenseStates = 60;

/// rho(J) at t = 0, the initial state (1/s), by `iterations` power steps on J^2 (2 right-hand sides each).
double spectral_radius(Plant& plant, int iterations = kPowerIterations);

/// The eigenvalue of J of largest modulus (the one with Im >= 0 of a pair), by the power
/// iteration of spectral_radius() and a Rayleigh-Ritz step on its last iterate (2 more right-hand sides).
std::complex<double> dominant_eigenvalue(Plant& plant, int iterations = kPowerIterations);

/// The eigenvalues of J at t = 0, the initial state (1/s): n right-hand sides and a dense eigensolve.
std::vector<std::complex<double>> jacobian_spectrum(Plant& plant);

struct Stiffness {
  double rho = 0;   ///< max |lambda|, 1/s
  std::complex<double> fastest;   ///< the eigenvalue of that modulus
  double omega_resolve = 0;   ///< max(|lambda| of the persistent eigenvalues, 1 / output_dt)
  double ratio = 0;   ///< rho / omega_resolve
  bool stiff = false;   ///< ratio > kStiffRatio
};

/// The rule above on all eigenvalues of J.
Stiffness classify_spectrum(const std::vector<std::complex<double>>& eigenvalues, double output_dt);
/// The rule on the dominant eigenvalue alone (beyond kSpectrumStates): omega_resolve = rho if it
/// persists, else 1 / output_dt (the persistent ones unknown: the ratio is an upper bound).
Stiffness classify_dominant(std::complex<double> dominant, double output_dt);

struct MethodChoice {
  Method method;
  double rho = 0;   ///< max |lambda|, 1/s (0: no choice made, a method was named)
  double ratio = 0;   ///< rho / omega_resolve
  std::string reason;   ///< one line for run.json and the command line
};

/// The method `auto` stands for on this plant at this output step.
MethodChoice choose_method(Plant& plant, double output_dt);

/// `options` with Method::Auto replaced by choose_method()'s; other methods unchanged (and
/// `choice`, if given, says so with rho = 0).
IntegratorOptions resolve_method(const IntegratorOptions& options, Plant& plant, double output_dt,
                                 MethodChoice* choice = nullptr);

}   // namespace flexsim
