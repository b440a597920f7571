// The deformed geometry of the system: every member sampled at points along its axis, from the
// outward pass (kinematics.hpp) of the same coordinates, for the viewer and the animations.
//
//   R(x) = D_i + T(psi_i) [x + u_i(x), v_i(x)]^T                      (MODEL.md §2)
//
// with the platform's v_p, u_p from its generated attachment blocks (the kernels that place the
// base, evaluated at x), and a unit's v_k(x) = sum_j phi^cf_j(x / l) delta_kj and
// u_k(x) = sum_j sin((2j - 1) pi x / (2 l)) eps_kj from the mode shapes of MODEL.md §1.
// Positions are relative to the root's frame origin D_1 (the platform's centre of mass on an
// orbit, the ground point), in inertial axes: metres, free of the orbit radius.
#pragma once

#include <string>
#include <vector>

#include "flexsim/model.hpp"
#include "flexsim/workspace.hpp"

namespace flexsim {

enum class MemberKind { Platform, Base, Joint, Slewing, Deployable, Payload };
/// "platform", "base", "joint", "slewing", "deployable", "payload".
const char* member_kind_name(MemberKind k);

/// One drawn member and its points.  A beam (platform, slewing, deployable) has k points evenly
/// spaced along its material, ends included; a point member (base, joint, payload) has one.
///   platform    x = -L_p/2 .. L_p/2
///   base        the attachment point x = s on the platform (orbit scenes with units)
///   joint k     the root of unit k, D_{k+1}
///   slewing k   x = 0 .. L_s in unit k's frame
///   deployable  x = l - L_d .. l (telescopic units)
///   payload k   the tip x = l (units with m_tip or J_tip > 0)
struct Member {
  std::string name;   ///< "platform", "base", "joint_1", "slewing_1", "deployable_1", "payload_1"
  MemberKind kind;
  int body = 0;   ///< body index
  int unit = -1;   ///< unit number (0-based), -1 for the platform and the base
  int points = 1;
};

/// The members of a model, beams sampled at k >= 2 points.
std::vector<Member> geometry_members(const Model& m, int k);
/// Total points of the members.
int geometry_points(const std::vector<Member>& members);

/// The points of every member, in the order of `members`, as (x, y) pairs relative to D_1 in
/// inertial axes, from the workspace of kinematics(m, ws, q, q').  xy holds 2 geometry_points().
void sample_geometry(const Model& m, const Workspace& ws, const std::vector<Member>& members, double* xy);

/// The clamped-free (free-free) eigenfunction j (0-based) of MODEL.md §1 at xi in [0, 1],
/// normalised to 1 at xi = 1, in a form without the cancellation of cosh against sinh.
double clamped_free_mode(int j, double xi);
/// d/dxi of clamped_free_mode(j, xi).
double clamped_free_slope(int j, double xi);
/// d^2/dxi^2 of clamped_free_mode(j, xi) at the clamped end xi = 0: 2 lambda_j^2 / phi_raw(1).
double clamped_free_root_curvature(int j);
double free_free_mode(int j, double xi);

}   // namespace flexsim
