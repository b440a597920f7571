// A flexible body's blocks in the spatial recursion (flexible_body.cpp; articulated.cpp calls them).
#pragma once

#include "flexsim/spatial/dynamics.hpp"

namespace flexsim::spatial {

/// Throws the recursion's error for `what` (a subject: "the articulated inertia of alpha_2") not
/// positive definite, naming the stiffened members at or outboard of node `from_node` (-1: the
/// root, the platform too), whose foreshortening's limit may be the cause (articulated.cpp).
[[noreturn]] void not_definite(const Model& m, const std::string& what, int from_node);

/// Pass 1: the body's speeds u = (omega, v, z') (z = eta, or (l, eta) on a telescopic body) and its
/// tip frame (SPATIAL.md S3): r(z),
/// E^T = (R_z(theta_0) R_y(-theta_1) R_x(theta_2))^T, Phi and the tip's velocity and its velocity-product term.
void flex_velocity(const Flex& f, Workspace::FlexWork& fw, const Workspace::NodeWork& body, const double* q,
                   const double* qd);

/// Pass 2, the children: their articulated inertia P and bias p at the tip (tip frame) give
/// p += P c and the coupling through Phi, X^T P Phi, Phi^T P Phi, Phi^T p (FlexWork's Y, Mhat, b);
/// X^T P X and X^T p are the caller's (the rigid congruence).
void flex_coupling(const Flex& f, Workspace::FlexWork& fw, Workspace::Articulated& tip);

/// Pass 2, the body: `a` holds its rigid part and the children's X^T P X, X^T p; adds the kernel's
/// M and bias, the coupling (with_tip), Q_z = Q + Q_field - dV_e/dz - c z', and eliminates the
/// internal coordinates (a specified l's acceleration, from qdd_spec, moved to the right-hand side):
/// `a` becomes the body's 6 x 6 articulated inertia and bias at its origin.
void flex_articulated(const Model& m, const Flex& f, Workspace::FlexWork& fw, const double* q, const double* qd,
                      const double* Q, const double* qdd_spec, bool with_tip, Workspace::Articulated& a);

/// Pass 3: z'' = Mhat^-1 (u_z - Yhat^T a) from the body's acceleration a, a specified l's multiplier
/// (the l row's residual, into lambda when not nullptr), and the tip's acceleration X a + Phi z'' + c.
void flex_acceleration(const Model& m, const Flex& f, Workspace::FlexWork& fw, const Vec3& aw, const Vec3& av,
                       double* qdd, double* lambda);

}   // namespace flexsim::spatial
