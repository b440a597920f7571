// The outward pass shared by every algorithm: from the coupled coordinates q, q' to the
// decoupled ones and the blocks of the velocity transformation (MODEL.md §4),
//
//   q~'_i = R_i q'_i + R^C_{i-1} q~'_{i-1}                 (q~' = R^V q' = (I - R^C)^{-1} R q')
//   c_i   = gamma_i  + R^C_{i-1} c_{i-1},   c = R^V' q'     (q~'' = R^V q'' + c)
//
// R_i is the identity except its 3x3 joint block B_i; gamma_i holds the second-order velocity
// terms of the attachment map.  The pass costs O(N); the per-body terms follow (body_terms.hpp).
#pragma once

#include "flexsim/model.hpp"
#include "flexsim/small.hpp"
#include "flexsim/workspace.hpp"

namespace flexsim {

/// Products with R^C_{i-1} (BodyWork::RC, 3 x np, column-major).  Its first two columns are
/// [I; 0] (D_i - D_{i-1} and the joint angle do not depend on D_{i-1}; codegen/attach.py asserts
/// it), so only the other np - 2 columns are multiplied.  NP: np at compile time, or 0.
///   y += alpha RC x (x of size np, y of size 3)
template <int NP>
inline void rc_gemv(int np, double alpha, const double* __restrict RC, const double* __restrict x,
                    double* __restrict y) {
  y[0] += alpha * x[0];
  y[1] += alpha * x[1];
  small::gemv<3, (NP > 0 ? NP - 2 : 0)>(3, np - 2, alpha, RC + 6, x + 2, y);
}

///   y += alpha RC^T x (x of size 3, y of size np)
template <int NP>
inline void rc_gemv_t(int np, double alpha, const double* __restrict RC, const double* __restrict x,
                      double* __restrict y) {
  y[0] += alpha * x[0];
  y[1] += alpha * x[1];
  small::gemv_t<3, (NP > 0 ? NP - 2 : 0)>(3, np - 2, alpha, RC + 6, x, y + 2);
}

/// Fills qt, qtd, D_rel, Dd_rel, cs, ploc, B, RC, c of every body (B^{-1} only the multiplier
/// solver needs: its factor() forms it).
void kinematics(const Model& m, Workspace& ws, const double* q, const double* qd);

}   // namespace flexsim
