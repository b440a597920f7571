// The spatial model's geometry for geometry.bin (dims 3): the members of flexsim/geometry.hpp
// (platform, base, joint_k, slewing_k, deployable_k, payload_k, in that order) sampled along
// their bodies' axes from the chain's own frames (node_frames, points.cpp):
//
//   R(x) = C_1 (D_i + C_i r_i(x))        r_i(x) = (x, 0, 0) for a rigid body
//
// relative to D_1, in inertial axes (ground scenes: F_I itself); a flexible body's (Model::Flex)
// r_i(x) = (x - c(x), v(x), w(x)) from its modal coordinates (SPATIAL.md S3).  body_points() is
// the one place that knows a body's material.
#pragma once

#include <vector>

#include "flexsim/geometry.hpp"
#include "flexsim/spatial/dynamics.hpp"

namespace flexsim::spatial {

/// The members of the chain, beams at k >= 2 points; Member::body is the node the points are
/// given in (-1: the platform, in F_1).  As the planar model's: the platform and the base in free
/// and orbit scenes (the base with units), per unit its joint, slewing material, deployable
/// material (telescopic units) and payload (a payload mass or inertia).
std::vector<Member> geometry_members(const Model& m, int k);

/// Member mb's points r(x) in its body's own frame at the coordinates q, mb.points of them, evenly
/// spaced along its material, ends included: the platform x = -L_p/2 .. L_p/2, the base and a
/// joint their node's origin, slewing x = 0 .. L_s, deployable x = -L_d .. 0 (its body's origin
/// is the tip), a payload the tip; a flexible unit's slewing material deflected, (x - c(x), v(x),
/// w(x)) with the clamped-free shapes of geometry.hpp (c with stiffening only), its payload at the
/// kernel's deflected tip r(eta).
void body_points(const Model& m, const Member& mb, const double* q, Vec3* r);

/// Every member's points relative to D_1 in inertial axes (F_I's origin on the ground), 3 values
/// a point in the order of `members`: xyz holds 3 geometry_points(members).
void sample_geometry(const Model& m, const std::vector<Member>& members, const double* q, double* xyz);

}   // namespace flexsim::spatial
