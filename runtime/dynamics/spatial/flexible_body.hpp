// A flexible body's blocks in the spatial recursion (flexible_body.cpp; articulated.cpp calls them).
#pragma once

#include "flexsim/spatial/dynamics.hpp"

namespace flexsim::spatial {

/// Pass 1: the body's speeds u = (omega, v, eta') and its tip frame (SPATIAL.md S3): r(eta),
/// E = R_z(theta_0) R_y(-theta_1) R_x(theta_2), Phi and the tip's velocity and its velocity-product term.
void flex_velocity(const Flex& f, Workspace::FlexWork& fw, const Workspace::NodeWork& body, const double* q,
                   const double* qd);

/// Pass 2: the body's (6 + m) inertia and bias (kernel, its rigid part `a`, the children's `tip` in
/// the tip frame by [X, Phi], Q_eta = Q - K eta - c eta'), the modal coordinates eliminated: `a`
/// becomes the body's 6 x 6 articulated inertia and bias at its origin.
void flex_articulated(const Model& m, const Flex& f, Workspace::FlexWork& fw, const double* q, const double* qd,
                      const double* Q, const Workspace::Articulated* tip, Workspace::Articulated& a);

/// Pass 3: eta'' = Mhat^-1 (u_eta - Yhat^T a) from the body's acceleration a, and the tip's
/// acceleration X a + Phi eta'' + c.
void flex_acceleration(const Flex& f, Workspace::FlexWork& fw, const Vec3& aw, const Vec3& av, double* qdd);

}   // namespace flexsim::spatial
