#include "chains.hpp"

#include <array>

namespace flexsim::bench {

SystemDesc paper_chain(int n_units, int modes) {
  SystemDesc d;
  d.env.type = EnvType::Orbit;
  PlatformDesc p;
  p.beam = {120000, 120, 5.5e8, 0};
  p.modes = modes;
  p.pitch.mode = CoordMode::Free;
  p.deflection.assign(modes, 0.0);
  if (modes > 0) p.deflection[0] = 1.0;
  d.platform = p;
  d.base.s.mode = CoordMode::Locked;
  d.base.s.initial = 60;
  for (int k = 0; k < n_units; ++k) {
    UnitDesc u;
    u.joint = {20, 10, false, 1e4, 0};
    u.slewing = {200, 7.5, 5.5e5, 0};
    u.deployable = Segment{200, 7.5, 5.5e5, 0};
    u.modes = modes;
    u.alpha.mode = CoordMode::Actuated;
    u.alpha.initial = k == 0 ? 1.0 : 0.05;
    u.length.mode = CoordMode::Locked;
    u.length.initial = 10;
    d.units.push_back(u);
  }
  return d;
}

SystemDesc rigid_chain(int n, double m, double L) {
  SystemDesc d;
  d.name = "rigid_chain";
  d.env.type = EnvType::Ground;
  d.env.gravity = GravityModel::None;
  for (int k = 0; k < n; ++k) {
    UnitDesc u;
    u.slewing = {m, L, 5.5e5, 0};   // EI plays no part in a rigid unit
    u.modes = 0;
    u.joint.rigid = true;
    u.joint.mass = 0;
    u.joint.rotor_inertia = 0;
    u.alpha.mode = CoordMode::Actuated;
    d.units.push_back(u);
  }
  return d;
}

SystemDesc spatial_rigid_chain(int n, double m, double L) {
  SystemDesc d = rigid_chain(n, m, L);
  d.name = "spatial_rigid_chain";
  d.model = ModelKind::Spatial;
  for (int k = 0; k < n; ++k) {
    // unit k + 1: z for odd, y for even
    d.units[k].joint.axis = k % 2 == 0 ? std::array<double, 3>{0, 0, 1} : std::array<double, 3>{0, 1, 0};
  }
  return d;
}

}   // namespace flexsim::bench
