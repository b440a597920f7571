// Random systems and states for the algorithm tests: chains of units of every kernel variant
// with random properties and random free / specified / actuated patterns.
#pragma once

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "flexsim/kinematics.hpp"
#include "flexsim/model.hpp"
#include "flexsim/workspace.hpp"

namespace flexsim::testing {

inline double uni(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}
inline int pick(std::mt19937& rng, int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); }

inline CoordMode random_mode(std::mt19937& rng) {
  switch (pick(rng, 0, 3)) {
    case 0:
      return CoordMode::Free;
    case 1:
      return CoordMode::Locked;
    case 2:
      return CoordMode::Ramps;
    default:
      return CoordMode::Actuated;
  }
}

inline Segment random_segment(std::mt19937& rng, double Llo, double Lhi) {
  Segment s;
  s.m = uni(rng, 50, 400);
  s.L = uni(rng, Llo, Lhi);
  s.EI = uni(rng, 1e4, 1e7);
  s.EA = uni(rng, 1e6, 1e9);
  return s;
}

/// `stiffening`: each flexible member also takes the foreshortening (MODEL.md §2a) at random,
/// drawn after everything else, so that the systems without it are the same as before.
inline SystemDesc random_system(std::mt19937& rng, int n_units, bool orbit, bool stiffening = false) {
  SystemDesc d;
  d.env.type = orbit ? EnvType::Orbit : EnvType::Ground;
  d.env.gravity = orbit ? GravityModel::Gradient : (pick(rng, 0, 1) ? GravityModel::Uniform : GravityModel::None);
  if (orbit) {
    PlatformDesc p;
    p.beam = random_segment(rng, 60, 120);
    p.beam.m *= 300;
    p.modes = pick(rng, 0, 4);
    p.longitudinal_modes = pick(rng, 0, 3) == 0 ? 1 : 0;
    p.pitch.mode = random_mode(rng);
    d.platform = p;
    d.base.s.mode = random_mode(rng);
    d.base.mass = uni(rng, 0, 30);
  }
  for (int k = 0; k < n_units; ++k) {
    UnitDesc u;
    u.slewing = random_segment(rng, 4, 10);
    if (pick(rng, 0, 1)) u.deployable = random_segment(rng, 4, 10);
    u.modes = pick(rng, 0, 4);
    u.longitudinal_modes = pick(rng, 0, 4) == 0 ? 1 : 0;
    u.joint.mass = uni(rng, 0, 30);
    u.joint.rotor_inertia = uni(rng, 1, 15);
    u.joint.rigid = pick(rng, 0, 1);
    if (!u.joint.rigid) {
      u.joint.stiffness = uni(rng, 1e3, 1e5);
      u.joint.damping = pick(rng, 0, 1) ? uni(rng, 0, 50) : 0;
    }
    if (pick(rng, 0, 2) == 0) u.payload = Payload{uni(rng, 1, 300), uni(rng, 0, 20)};
    u.alpha.mode = random_mode(rng);
    u.length.mode = random_mode(rng);
    if (u.deployable) u.length.initial = 0.5 * (std::max(u.slewing.L, u.deployable->L) + u.slewing.L + u.deployable->L);
    u.modal_damping.assign(u.modes, 0.0);
    if (pick(rng, 0, 3) == 0) {
      for (double& c : u.modal_damping) c = uni(rng, 0, 20);
    }
    d.units.push_back(u);
  }
  if (stiffening) {
    // every member with bending modes at random; at least one of each stiffened unit's
    if (d.platform && d.platform->modes > 0) d.platform->beam.stiffening = pick(rng, 0, 1);
    for (UnitDesc& u : d.units) {
      if (u.modes == 0) continue;
      u.slewing.stiffening = pick(rng, 0, 1);
      if (u.deployable) u.deployable->stiffening = pick(rng, 0, 1);
    }
  }
  return d;
}

/// A random admissible state of all coordinates (specified ones at random profile values),
/// random accelerations of the specified ones and random actuator forces.
struct RandomState {
  std::vector<double> q, qd, Q, qdd_spec;
};

inline RandomState random_state(const Model& m, std::mt19937& rng) {
  RandomState s;
  s.q.assign(m.n, 0);
  s.qd.assign(m.n, 0);
  s.Q.assign(m.n, 0);
  for (int i = 0; i < m.n; ++i) {
    const Coordinate& c = m.coords[i];
    double& q = s.q[i];
    double& v = s.qd[i];
    switch (c.kind) {
      case CoordKind::R:
        q = m.r0 + uni(rng, -50, 50);
        v = uni(rng, -1e-2, 1e-2);
        break;
      case CoordKind::Theta:
        q = uni(rng, -3, 3);
        v = m.n0 * (1 + uni(rng, -1e-6, 1e-6));
        break;
      case CoordKind::PlatformPsi:
        q = uni(rng, -3, 3);
        v = uni(rng, -0.05, 0.05);
        break;
      case CoordKind::Delta: {
        // a stiffened body's mass block stays positive only for moderate deflections (the
        // foreshortening's terms are second order: docs/accuracy.md), the more so with more
        // modes: its states stay in the small-slope range
        const double a = m.bodies[c.body].stiffening ? 0.03 : 0.3;
        q = uni(rng, -a, a);
        v = uni(rng, -0.5, 0.5);
        break;
      }
      case CoordKind::Eps:
        q = uni(rng, -0.01, 0.01);
        v = uni(rng, -0.05, 0.05);
        break;
      case CoordKind::Dx:
        if (c.name == "s") {
          const double L = m.desc.platform->beam.L;
          q = uni(rng, -0.45 * L, 0.45 * L);
          v = uni(rng, -0.5, 0.5);
        }
        break;   // other offsets are specified at 0
      case CoordKind::Dy:
        break;
      case CoordKind::Alpha:
      case CoordKind::UnitPsi:
        q = uni(rng, -3, 3);
        v = uni(rng, -0.5, 0.5);
        break;
      case CoordKind::Length: {
        const UnitDesc& u = m.desc.units[c.unit];
        const double lo = std::max(u.slewing.L, u.deployable->L), hi = u.slewing.L + u.deployable->L;
        q = uni(rng, lo, hi);
        v = uni(rng, -0.5, 0.5);
        break;
      }
    }
    if (c.mode == CoordMode::Actuated) s.Q[i] = uni(rng, -500, 500);
    if ((c.kind == CoordKind::Dx && c.name != "s") || c.kind == CoordKind::Dy) v = 0;
  }
  // flexible joints: a moderate deflection beta = psi - eta (eta from the kinematics)
  Workspace ws(m);
  for (const Body& b : m.bodies) {
    if (b.unit < 0 || b.psi_local != 3) continue;
    kinematics(m, ws, s.q.data(), s.qd.data());
    const BodyWork& w = ws.bodies[&b - m.bodies.data()];
    s.q[b.offset + 3] = w.qt[2] + uni(rng, -0.1, 0.1);
    s.qd[b.offset + 3] = w.qtd[2] + uni(rng, -0.2, 0.2);
  }
  for (int i : m.specified) {
    const Coordinate& c = m.coords[i];
    const bool offset = (c.kind == CoordKind::Dx && c.name != "s") || c.kind == CoordKind::Dy;
    s.qdd_spec.push_back(offset ? 0.0 : uni(rng, -0.5, 0.5));
  }
  return s;
}

}   // namespace flexsim::testing
