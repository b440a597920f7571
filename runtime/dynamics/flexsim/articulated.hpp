// O(N) forward dynamics that eliminates the specified coordinates instead of enforcing them by
// multipliers: the articulated-body recursion on the paper's blocks (MODEL.md §4, "A rigid
// joint's offset d_i ... may instead be left out").  Same equations, same outputs as the
// multiplier form (forward_dynamics.hpp): q'' and Lambda = (M q'' + F - Q)_s.
//
// With x_i = q~''_i - c_i (the workspace's x), the kinematics is x_i = R_i q''_i + R^C_i x_{i-1}
// (R^C_i x_{i-1} in rows 0:3), and the equations of motion are R^T (I - R^C)^{-T} (M~ x + w~) =
// Q + P^c Lambda.  Split body i's columns of R_i into the free (R_f) and specified (R_s)
// coordinates.  Then g_i = ((I - R^C)^{-T} (M~ x + w~))_i = I^A_i x_i + p_i, with, from the tip
// inward (I^A_N = M~_N, p_N = w~_N):
//
//   U = I^A R_f,  D = R_f^T U  (positive definite: the free coordinates' pivot block),
//   p' = p + I^A R_s q''_s,    nu = D^{-1} (Q_f - R_f^T p'),   G = D^{-1} U_3^T
//   I^a_3 = I^A_3 - U_3 G,     p^a_3 = p'_3 + U_3 nu
//   I^A_{i-1} = M~_{i-1} + R^C_i^T I^a R^C_i,   p_{i-1} = w~_{i-1} + R^C_i^T p^a
//
// where _3 is rows 0:3 (and I^A_3, I^a_3 the top 3 x 3 blocks): R^C_i touches rows 0:3 only,
// so the rest of I^a = I^A - U D^{-1} U^T and p^a is never needed.  Then outward
//
//   y = R^C_i x_{i-1},   q''_f = nu - G y,   x_i = y + R_s q''_s + R_f q''_f,
//   Lambda_i = R_s^T (I^A_i x_i + p_i) - Q_s = R_s^T (I^A_i y + p' + U q''_f) - Q_s.
//
// Only the D blocks are factored: the mass matrix's block of the free coordinates must be
// positive definite, M~_i need not be (the foreshortening's second-order terms make it
// indefinite at moderate modal amplitudes, through the coupling of D_i and the modal rates;
// with a prescribed hub the free block is the constant modal one).  D is the body's pivot of an
// LDL^T of that free block, so the recursion refuses exactly where the free block is not
// positive definite.  A body with every coordinate specified has no D; the rigid joint's
// offsets d (specified at 0) cost nothing beyond the recursion.
#pragma once

#include "flexsim/model.hpp"
#include "flexsim/workspace.hpp"

namespace flexsim::articulated {

/// The parts that depend on the configuration only: I^A_i, U, the LDL^T factors of D and G of
/// every body, inward.  After kinematics() and body_terms().  Throws MassBlockError (naming the
/// body) if a D is not positive definite.
void factor(const Model& m, Workspace& ws);

/// With the factors in the workspace: q'' and Lambda, the contract of
/// multipliers::solve_accelerations() (forward_dynamics.hpp).
void solve_accelerations(const Model& m, Workspace& ws, const double* Q, bool with_bias, const double* qdd_spec,
                         double* qdd, double* lambda);

/// factor() and solve_accelerations(with_bias = true) in one inward pass instead of two (the
/// same arithmetic, the same results bit for bit): forward_dynamics() takes it.
void factor_and_solve(const Model& m, Workspace& ws, const double* Q, const double* qdd_spec, double* qdd,
                      double* lambda);

}   // namespace flexsim::articulated
