// What the spatial dynamics and reference tests' random chains share (spatial_reference_test,
// spatial_dynamics_test, spatial_platform_reference_test, spatial_platform_dynamics_test,
// spatial_tele_reference_test, spatial_tele_dynamics_test): a coordinate's random mode, a joint's
// random point mass, rotor and spring, the four joint axes, the ground or free scene a chain stands
// on, a state's four vectors and the dense long-double reference's solve of it.  The draws are
// random_systems.hpp's; each helper draws in the order its callers did, so their seeds give the
// same chains.
#pragma once

#include <array>
#include <random>
#include <string>
#include <vector>

#include "flexsim/dense_dynamics.hpp"
#include "flexsim/spatial/dynamics.hpp"
#include "flexsim/spatial/reference.hpp"
#include "random_systems.hpp"

namespace flexsim::spatial::chains {

using flexsim::testing::pick;
using flexsim::testing::uni;

/// Free, locked, ramped or actuated, one in four.
inline CoordSpec random_mode(std::mt19937& rng) {
  CoordSpec c;
  const CoordMode modes[] = {CoordMode::Free, CoordMode::Locked, CoordMode::Ramps, CoordMode::Actuated};
  c.mode = modes[pick(rng, 0, 3)];
  return c;
}

/// A joint's point mass m_J and rotor J_R (alpha's inertia about any axis: line masses have none
/// about their own), rigid or, one in two, flexible with a random K and c.
inline void random_joint(std::mt19937& rng, JointDesc& joint) {
  joint.mass = uni(rng, 0, 50);
  joint.rotor_inertia = uni(rng, 1, 20);
  if (pick(rng, 0, 1)) {
    joint.rigid = false;
    joint.stiffness = uni(rng, 1e2, 1e4);
    joint.damping = uni(rng, 0, 50);
  }
}

/// One of four joint axes a_k: z, y, the x-y diagonal, a skew one (not normalised: build does it).
inline std::array<double, 3> random_joint_axis(std::mt19937& rng) {
  const std::array<double, 3> axes[] = {{0, 0, 1}, {0, 1, 0}, {1, 1, 0}, {0.3, -0.5, 1.2}};
  return axes[pick(rng, 0, 3)];
}

/// A fixed-length flexible unit: bending in one or both planes (up to max_modes in each: the dense
/// reference takes any number; the beam tables hold four), twist, stiffening, dampers, a payload
/// with three inertias, a rigid or flexible joint about a random axis; with `rigid_too` the body
/// is, one in two, rigid instead.
inline UnitDesc random_flexible_unit(std::mt19937& rng, int max_modes, bool rigid_too = false) {
  UnitDesc u;
  u.slewing = Segment{uni(rng, 20, 300), uni(rng, 2, 10), uni(rng, 1e4, 1e6), 0, 0};
  if (!rigid_too || pick(rng, 0, 1)) {
    u.slewing_w = SegmentW{uni(rng, 1e4, 1e6), uni(rng, 1e3, 1e5), uni(rng, 0.01, 1)};
    do {
      u.modes = pick(rng, 0, max_modes);
      u.modes_w = pick(rng, 0, max_modes);
      u.torsion_modes = pick(rng, 0, kMaxTorsionModes);
    } while (u.modes + u.modes_w + u.torsion_modes == 0);
    u.slewing.stiffening = u.modes + u.modes_w > 0 ? pick(rng, 0, 1) : 0;
    for (int j = 0; j < u.modes; ++j) u.modal_damping.push_back(uni(rng, 0, 5));
    for (int j = 0; j < u.modes_w; ++j) u.modal_damping_w.push_back(uni(rng, 0, 5));
  }
  random_joint(rng, u.joint);
  u.joint.axis = random_joint_axis(rng);
  if (pick(rng, 0, 1)) u.payload = Payload{uni(rng, 1, 300), uni(rng, 0, 20), uni(rng, 0, 20), uni(rng, 0, 20)};
  u.alpha = random_mode(rng);
  return u;
}

/// d's platform (already there) a random hub and its pitch, roll, yaw in random modes; the base s
/// a random mode and mass.
inline void random_hub_and_modes(std::mt19937& rng, SystemDesc& d) {
  PlatformDesc& p = *d.platform;
  p.hub = Hub{uni(rng, 0, 1e3), {uni(rng, 10, 1e4), uni(rng, 0, 1e4), uni(rng, 0, 1e4)}};
  p.pitch = random_mode(rng);
  p.roll = random_mode(rng);
  p.yaw = random_mode(rng);
  d.base.s = random_mode(rng);
  d.base.mass = uni(rng, 0, 100);
}

enum class Scene { Ground, GroundGravity, Free };

/// A spatial system without units on a ground (uniform g or none) or, free, on a rigid platform
/// with a hub, its pitch, roll, yaw and the base s in random modes.
inline SystemDesc scene_system(std::mt19937& rng, Scene scene) {
  SystemDesc d;
  d.model = ModelKind::Spatial;
  d.env.type = scene == Scene::Free ? EnvType::Free : EnvType::Ground;
  d.env.gravity = scene == Scene::GroundGravity ? GravityModel::Uniform : GravityModel::None;
  if (scene == Scene::Free) {
    PlatformDesc p;
    p.beam = Segment{uni(rng, 1e3, 1e5), uni(rng, 10, 120), 1e9, 0, 0};
    d.platform = p;
    random_hub_and_modes(rng, d);
  }
  return d;
}

/// A free platform alone, flexible in both planes (nv = nw = 2, EI != EI_w), a hub, its six free.
inline SystemDesc free_free_platform() {
  SystemDesc d;
  d.model = ModelKind::Spatial;
  d.env.type = EnvType::Free;
  d.env.gravity = GravityModel::None;
  PlatformDesc p;
  p.beam = Segment{4.2e4, 108, 5.5e8, 0, 0};
  p.EI_w = 2.1e8;
  p.modes = p.modes_w = 2;
  p.hub = Hub{3e3, {1e5, 2e5, 3e5}};
  p.pitch.mode = p.roll.mode = p.yaw.mode = CoordMode::Free;
  d.platform = p;
  return d;
}

/// q, q', the generalized forces Q and the specified coordinates' q''.
struct State {
  std::vector<double> q, qd, Q, qdd_spec;
};

/// The state's vectors sized for m, zero.
inline State zero_state(const Model& m) {
  return State{std::vector<double>(m.n), std::vector<double>(m.n), std::vector<double>(m.n),
               std::vector<double>(m.specified.size())};
}

/// A random state's draws coordinate by coordinate: q in [-3, 3], q' in [-0.5, 0.5], Q in [-100,
/// 100]; then roll within 1.2 (short of the z-y-x angles' pole), a flexible joint's beta (with
/// `twist` also a unit's tau) within 0.3, the base s within 0.45 of the platform's length, and
/// more(i, s) what the caller's other coordinates take (at most one of these matches a name, so
/// their order leaves the draws alike).  The specified accelerations are the caller's.
template <class More>
State random_coordinates(const Model& m, std::mt19937& rng, bool twist, More more) {
  State s = zero_state(m);
  for (int i = 0; i < m.n; ++i) {
    const std::string& name = m.coords[i].name;
    s.q[i] = uni(rng, -3, 3);
    s.qd[i] = uni(rng, -0.5, 0.5);
    s.Q[i] = uni(rng, -100, 100);
    if (name == "roll") s.q[i] = uni(rng, -1.2, 1.2);
    if (name.rfind("beta_", 0) == 0 || (twist && name.rfind("tau_", 0) == 0)) s.q[i] = uni(rng, -0.3, 0.3);
    if (name == "s") s.q[i] = uni(rng, -0.45, 0.45) * m.desc.platform->beam.L;
    more(i, s);
  }
  return s;
}

/// The dense reference's q'', multipliers Lambda and mass matrix M, in long double.
struct Solved {
  std::vector<long double> qdd, lambda;
  reference::MatX M;
};

inline Solved dense(const Model& m, const State& s) {
  Solved r{std::vector<long double>(m.n), std::vector<long double>(m.specified.size()), reference::MatX(m.n, m.n)};
  dense_forward_dynamics(m, s.q.data(), s.qd.data(), s.Q.data(), s.qdd_spec.data(), r.qdd.data(), r.lambda.data(),
                         r.M.data());
  return r;
}

}   // namespace flexsim::spatial::chains
