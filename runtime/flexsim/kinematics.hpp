// The outward pass shared by every algorithm: from the coupled coordinates q, q' to the
// decoupled ones and the blocks of the velocity transformation (MODEL.md §4),
//
//   q~'_i = R_i q'_i + R^C_{i-1} q~'_{i-1}                 (q~' = R^V q' = (I - R^C)^{-1} R q')
//   c_i   = gamma_i  + R^C_{i-1} c_{i-1},   c = R^V' q'     (q~'' = R^V q'' + c)
//
// R_i is the identity except its 3x3 joint block B_i; gamma_i holds the second-order velocity
// terms of the attachment map.  Then the per-body terms M~_i, w~_i from the generated kernels.
// Both passes cost O(N).
#pragma once

#include "flexsim/model.hpp"
#include "flexsim/workspace.hpp"

namespace flexsim {

/// Fills qt, qtd, D_rel, B, Binv, RC, c, att of every body.
void kinematics(const Model& m, Workspace& ws, const double* q, const double* qd);

/// After kinematics(): M~_i (and its LDL^T factors), h_i, dV_i and w~_i of every body.
/// Throws std::runtime_error if some M~_i is not positive definite.
void body_terms(const Model& m, Workspace& ws);

}  // namespace flexsim
