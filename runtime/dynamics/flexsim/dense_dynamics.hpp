// The dense reference path, O(n^3): the same equations as forward_dynamics.hpp, assembled and
// solved with full matrices, for tests and as the benchmark's baseline.
//
//   R^V = (I - R^C)^{-1} R,   M = R^V^T M~ R^V,   F = R^V^T w~
//   [ M      -P^c ] [q''   ]   [Q - F ]
//   [ P^c^T   0   ] [Lambda] = [q''_s ]      solved by a Cholesky factor of the
//                                            equilibrated M and the Schur complement.
#pragma once

#include <Eigen/Core>

#include "flexsim/model.hpp"
#include "flexsim/workspace.hpp"

namespace flexsim {

struct DenseSystem {
  Eigen::MatrixXd R, RC, RV, Mt, M;   ///< R, R^C, R^V, M~ (block diagonal), M
  Eigen::VectorXd w, F;   ///< w~ and F = R^V^T w~
};

/// Assembles the dense matrices at (q, q'); runs kinematics() and body_terms().
void dense_system(const Model& m, Workspace& ws, const double* q, const double* qd, DenseSystem& out);

enum class DensePrecision { Double, Extended, Eliminated };

/// Same contract as forward_dynamics().  Extended solves the assembled system in long double
/// (the tests' reference); Double is the O(n^3) baseline of the benchmark.  Eliminated, also in
/// long double, eliminates the specified coordinates instead of the KKT system:
/// M_ff q''_f = (Q - F)_f - M_fs q''_s, Lambda = (M q'' + F - Q)_s, which needs only M_ff
/// positive definite (the articulated recursion's condition; M itself may be indefinite).
void dense_forward_dynamics(const Model& m, Workspace& ws, const double* q, const double* qd, const double* Q,
                            const double* qdd_spec, double* qdd, double* lambda,
                            DensePrecision precision = DensePrecision::Double);

}   // namespace flexsim
