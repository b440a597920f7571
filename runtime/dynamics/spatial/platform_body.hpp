// A flexible platform's blocks in the spatial recursion (platform_body.cpp; articulated.cpp calls them).
#pragma once

#include "flexsim/spatial/dynamics.hpp"

namespace flexsim::spatial {

/// Pass 1, after the root's velocity: the platform's speeds u and the base body (nodes[0], when
/// there are units) at the platform's point s (SPATIAL.md S3): its frame E, r, its velocity,
/// Psi and its velocity-product term c_b (nodes[0].cw, cv).
void platform_base_velocity(const Model& m, Workspace& ws, const double* q, const double* qd);

/// The root's equations over (q_0..5, eta_p, s) with the chain's articulated inertia at the base
/// (Workspace::PlatformWork::base), the specified coordinates eliminated, solved densely: their
/// accelerations in qdd, the multipliers of the specified ones in lambda (may be nullptr), the
/// root's (ws.root.aw, av) and the base's (ws.nodes[0].aw, av) spatial accelerations.  False if the
/// free coordinates' inertia is not positive definite.
bool platform_root_acceleration(const Model& m, Workspace& ws, const double* q, const double* qd, const double* Q,
                                const double* qdd_spec, double* qdd, double* lambda);

}   // namespace flexsim::spatial
