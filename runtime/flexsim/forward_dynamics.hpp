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

/// Accelerations of all coordinates and the multipliers of the specified ones.
///   q, qd      all n coordinates and rates (specified ones at their profile values)
///   Q          applied generalized forces (size n; nullptr for none)
///   qdd_spec   accelerations of the specified coordinates, in Model::specified order
///   qdd        out: n accelerations; lambda: out, Model::specified order (may be nullptr)
/// Calls kinematics() and body_terms(); the workspace keeps their results.
void forward_dynamics(const Model& m, Workspace& ws, const double* q, const double* qd, const double* Q,
                      const double* qdd_spec, double* qdd, double* lambda);

}  // namespace flexsim
