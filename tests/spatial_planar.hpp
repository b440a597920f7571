// The planar reduction (SPATIAL.md S7) as spatial_dynamics_test, spatial_platform_dynamics_test
// and spatial_tele_dynamics_test compare it: a free planar scene written as a spatial one is the
// planar orbit model without gravity, its r, theta the polar coordinates of D_1's x_1, y_1.
#pragma once

#include <cmath>
#include <string>

#include "flexsim/system.hpp"
#include "spatial_chains.hpp"

namespace flexsim::spatial::chains {

/// The planar model's description of a planar spatial scene on a ground or a rigid free platform:
/// the free one in orbit without gravity, no hub, roll or yaw (the planar model has none).
inline SystemDesc planar_description(const SystemDesc& d) {
  SystemDesc dp = d;
  dp.model = ModelKind::Planar;
  if (d.env.type == EnvType::Free) {
    dp.env.type = EnvType::Orbit;
    dp.env.gravity = GravityModel::None;
    dp.platform->hub = Hub{};
    dp.platform->roll = dp.platform->yaw = CoordSpec{};
  }
  return dp;
}

/// r = |(x, y)|, theta = atan2(y, x) of D_1 from the spatial x_1, y_1 (q[0], q[1]) and their rates.
struct Polar {
  double r = 0, th = 0, rd = 0, thd = 0;
  Polar() = default;
  Polar(const double* q, const double* qd)
      : r(std::hypot(q[0], q[1])),
        th(std::atan2(q[1], q[0])),
        rd((q[0] * qd[0] + q[1] * qd[1]) / r),
        thd((q[0] * qd[1] - q[1] * qd[0]) / (r * r)) {}
  /// r'' = x'' cos th + y'' sin th + r th'^2 (c "r") or th'' = (-x'' sin th + y'' cos th - 2 r' th') / r
  double acceleration(const std::string& c, double xdd, double ydd) const {
    const double cs = std::cos(th), sn = std::sin(th);
    return c == "r" ? xdd * cs + ydd * sn + r * thd * thd : (-xdd * sn + ydd * cs - 2 * rd * thd) / r;
  }
};

}   // namespace flexsim::spatial::chains
