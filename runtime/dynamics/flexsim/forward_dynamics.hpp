// O(N) forward dynamics with specified coordinates (the paper's Eqs. 28, 33-37).
//
//   M q'' + F = Q + P^c Lambda,     M = R^V^T M~ R^V,    P^c^T q'' = q''_s
//
// With A = (R^V)^{-1} = R^{-1}(I - R^C), the inverse mass matrix factors as
// M^{-1} = A M~^{-1} A^T (Eq. 28) and the generalized forces as F = R^V^T w~, so
//
//   q'' = A x,    x = M~^{-1} (A^T (Q + P^c Lambda) - w~)          (x = q~'' - R^V' q')
//
// A and A^T are block bidiagonal, M~ block diagonal.  The multipliers solve
// (P^c^T A M~^{-1} A^T P^c) Lambda = q''_s - P^c^T q''_0, whose matrix is block tridiagonal
// over the bodies (a specified coordinate's row of A touches blocks i-1 and i); a block
// Thomas sweep solves it.  Every pass is a loop over the bodies: O(N) in time and memory,
// no n x n matrix is ever formed.
#pragma once

#include "flexsim/model.hpp"
#include "flexsim/workspace.hpp"

namespace flexsim {

namespace multipliers {

/// The parts that depend on the configuration only: the joint blocks' inverses B_i^{-1}, the
/// LDL^T factors of the mass blocks M~_i (factor_mass_block, body_terms.hpp; throws
/// MassBlockError if one is not positive definite),
/// the constraint rows and the block Thomas factorization of P^c^T M^{-1} P^c.  After
/// kinematics() and body_terms().
void factor(const Model& m, Workspace& ws);

/// With the factors in the workspace: q'' and Lambda for forces Q (nullptr: none) and specified
/// accelerations qdd_spec (nullptr: zero); with_bias = false leaves out w~ (velocity, gravity,
/// elastic and damping terms), which gives the response to Q alone: column j of M^{-1}-with-
/// constraints for Q = e_j, at O(N) per column (the controller's Q-bar').
void solve_accelerations(const Model& m, Workspace& ws, const double* Q, bool with_bias, const double* qdd_spec,
                         double* qdd, double* lambda);

}   // namespace multipliers

// The model's solver (Model::solver: the multipliers above, or the articulated-body recursion
// of articulated.hpp, which gives the same q'' and Lambda): every consumer calls these.

/// The configuration's factors, after kinematics() and body_terms().
void factor(const Model& m, Workspace& ws);

/// q'' and Lambda from the factors, as multipliers::solve_accelerations() describes.
void solve_accelerations(const Model& m, Workspace& ws, const double* Q, bool with_bias, const double* qdd_spec,
                         double* qdd, double* lambda);

/// Accelerations of all coordinates and the multipliers of the specified ones.
///   q, qd      all n coordinates and rates (specified ones at their profile values)
///   Q          applied generalized forces (size n; nullptr for none)
///   qdd_spec   accelerations of the specified coordinates, in Model::specified order (nullptr: zero)
///   qdd        out: n accelerations; lambda: out, Model::specified order (may be nullptr):
///              Lambda = (M q'' + F - Q)_s, the generalized force that keeps q_s on its profile
/// kinematics(), body_terms(), factor(), then solve_accelerations().
void forward_dynamics(const Model& m, Workspace& ws, const double* q, const double* qd, const double* Q,
                      const double* qdd_spec, double* qdd, double* lambda);

}   // namespace flexsim
