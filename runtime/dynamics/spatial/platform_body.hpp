// A flexible platform's blocks in the spatial recursion (platform_body.cpp; articulated.cpp calls them).
#pragma once

#include "flexsim/spatial/dynamics.hpp"

namespace flexsim::spatial {

/// A root's equations K x = rhs + Lambda over its n <= kMaxRoot coordinates idx (q indices), the
/// rigid platform's six or the flexible one's (6 + m_p, s): the specified ones given (qdd_spec, by
/// Model::slot), the free ones by a Cholesky factor of their block; their accelerations in qdd, the
/// specified ones' multipliers K x - rhs in lambda (may be nullptr), x returned in x.  False if the
/// free block is not positive definite.
constexpr int kMaxRoot = 7 + Workspace::kMaxEta;
using RootMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxRoot, kMaxRoot>;
using RootVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxRoot, 1>;
bool root_solve(const Model& m, const RootMatrix& K, const RootVector& rhs, const int* idx, const double* qdd_spec,
                double* qdd, double* lambda, RootVector& x);

/// Pass 1, after the root's velocity: the platform's speeds u and the base body (nodes[0], when
/// there are units) at the platform's point s (SPATIAL.md S3): its frame E, r, its velocity,
/// Psi and its velocity-product term c_b (nodes[0].cw, cv).
void platform_base_velocity(const Model& m, Workspace& ws, const double* q, const double* qd);

/// The root's equations over (q_0..5, eta_p, s) with the chain's articulated inertia at the base
/// (Workspace::PlatformWork::base), the specified coordinates eliminated, solved densely: their
/// accelerations in qdd, the multipliers of the specified ones in lambda (may be nullptr), the
/// root's (ws.root.aw, av) and the base's (ws.nodes[0].aw, av) spatial accelerations.  False if the
/// free coordinates' inertia is not positive definite (root_solve).
bool platform_root_acceleration(const Model& m, Workspace& ws, const double* q, const double* qd, const double* Q,
                                const double* qdd_spec, double* qdd, double* lambda);

}   // namespace flexsim::spatial
