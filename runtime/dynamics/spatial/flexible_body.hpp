// A flexible body's blocks in the spatial recursion (flexible_body.cpp; articulated.cpp calls them).
#pragma once

#include "flexsim/spatial/dynamics.hpp"

namespace flexsim::spatial {

/// The tip frame at q: its origin r(eta) and axes E in the body's (the kernel's tip kinematics).
void flex_tip_frame(const Flex& f, const double* q, Vec3& r, Mat3& E);

/// Pass 1: the body's speeds u = (omega, v, eta') and its tip frame (SPATIAL.md S3): r(eta),
/// E^T = (R_z(theta_0) R_y(-theta_1) R_x(theta_2))^T, Phi and the tip's velocity and its velocity-product term.
void flex_velocity(const Flex& f, Workspace::FlexWork& fw, const Workspace::NodeWork& body, const double* q,
                   const double* qd);

/// Pass 2, the children: their articulated inertia P and bias p at the tip (tip frame) give
/// p += P c and the coupling through Phi, X^T P Phi, Phi^T P Phi, Phi^T p (FlexWork's Y, Mhat, b);
/// X^T P X and X^T p are the caller's (the rigid congruence).
void flex_coupling(const Flex& f, Workspace::FlexWork& fw, Workspace::Articulated& tip);

/// Pass 2, the body: `a` holds its rigid part and the children's X^T P X, X^T p; adds the kernel's
/// M and bias, the coupling (with_tip), Q_eta = Q + Q_field - K eta - c eta', and eliminates the modal
/// coordinates: `a` becomes the body's 6 x 6 articulated inertia and bias at its origin.
void flex_articulated(const Model& m, const Flex& f, Workspace::FlexWork& fw, const double* q, const double* qd,
                      const double* Q, bool with_tip, Workspace::Articulated& a);

/// Pass 3: eta'' = Mhat^-1 (u_eta - Yhat^T a) from the body's acceleration a, and the tip's
/// acceleration X a + Phi eta'' + c.
void flex_acceleration(const Flex& f, Workspace::FlexWork& fw, const Vec3& aw, const Vec3& av, double* qdd);

}   // namespace flexsim::spatial
