// What `flexsim modes` reports (mode_report, modes.hpp) on either model's plant: the roots of the
// linearization with their damping, real and growing roots, whether the state is an equilibrium;
// and linearize on the spatial plant (issue 26).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "flexsim/linearize.hpp"
#include "flexsim/modes.hpp"
#include "flexsim/spatial/dynamics.hpp"

namespace flexsim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180;

/// A rigid platform in a circular orbit, pitch free at pitch0, no units (the planar model's).
SystemDesc rigid_platform(double pitch0) {
  SystemDesc d;
  d.env.type = EnvType::Orbit;
  PlatformDesc p;
  p.beam = {1.2e5, 120, 5.5e8, 0};
  p.pitch.mode = CoordMode::Free;
  p.pitch.initial = pitch0;
  d.platform = p;
  return d;
}

/// The root of `rep` whose eigenvector is led by `coordinate`, the one with the largest |lambda|.
const NaturalMode* led_by(const ModeReport& rep, const std::string& coordinate) {
  const NaturalMode* found = nullptr;
  for (const NaturalMode& m : rep.modes) {
    if (m.dominant.front().first == coordinate) found = &m;
  }
  return found;
}

// The classical gravity-gradient libration of a rigid body on a circular orbit (Hughes, Spacecraft
// Attitude Dynamics, 9.2), through the spatial plant's own Jacobian (linearize: r, theta, z_1
// held).  Hughes' roll axis 1 is along track, pitch axis 2 the orbit normal, yaw axis 3 the
// local vertical: here y_1, z_1 and x_1 (the platform axis, the local vertical at zero pitch),
// so with the principal inertia J = (J_x, J_y, J_z) in F_1 (the line mass's m L^2 / 12 about
// y_1 and z_1, a hub's three different J):
//   pitch:     omega^2 = 3 n^2 (J_y - J_x) / J_z
//   roll-yaw:  omega^4 - n^2 (1 + 3 k_1 + k_1 k_3) omega^2 + 4 k_1 k_3 n^4 = 0,
//              k_1 = (J_z - J_x) / J_y, k_3 = (J_z - J_y) / J_x.
// The differences' step is 1e-4 x 1e-2 rad: truncation O(h^4), rounding eps / h of the
// accelerations, some 1e-10 of omega^2; bound 1e-9 of omega.  Undamped, stable, an equilibrium.
TEST(Modes, SpatialRigidPlatformLibratesAtTheClassicalFrequencies) {
  SystemDesc d = rigid_platform(0);
  d.model = ModelKind::Spatial;
  d.env.gravity = GravityModel::Gradient;
  d.platform->hub = Hub{0, {1e6, 2e6, 4e6}};
  d.platform->roll.mode = d.platform->yaw.mode = CoordMode::Free;
  const spatial::Model m = spatial::Model::build(d);
  Plant plant(m);
  const ModeReport rep = mode_report(plant);
  const double across = 1.2e5 * 120.0 * 120 / 12, Jx = 1e6, Jy = 2e6 + across, Jz = 4e6 + across, n = m.n0;
  const double pitch = n * std::sqrt(3 * (Jy - Jx) / Jz);
  const double k1 = (Jz - Jx) / Jy, k3 = (Jz - Jy) / Jx, b = 1 + 3 * k1 + k1 * k3, c = 4 * k1 * k3;
  const double root = std::sqrt(b * b - 4 * c);
  const double slow = n * std::sqrt((b - root) / 2), fast = n * std::sqrt((b + root) / 2);
  ASSERT_EQ(rep.modes.size(), 3u);   // pitch, roll, yaw and their rates: three pairs
  EXPECT_TRUE(rep.equilibrium) << rep.residual;
  std::vector<double> omega;
  for (const NaturalMode& mode : rep.modes) {
    EXPECT_TRUE(mode.oscillatory);
    EXPECT_FALSE(mode.unstable);
    EXPECT_LT(std::fabs(mode.zeta), 1e-9);
    omega.push_back(mode.omega);
  }
  const NaturalMode* p = led_by(rep, "pitch");
  ASSERT_NE(p, nullptr);
  EXPECT_NEAR(p->omega, pitch, 1e-9 * pitch);
  EXPECT_EQ(p->dominant.size(), 1u);   // pitch decouples from roll and yaw
  EXPECT_STREQ(coordinate_role(m, "pitch"), "libration");
  EXPECT_EQ(mode_label(*p, m, d), "pitch");
  std::vector<double> roll_yaw;
  for (const NaturalMode& mode : rep.modes) {
    if (&mode != p) roll_yaw.push_back(mode.omega);
    if (&mode != p) EXPECT_NE(mode.dominant.front().first, "pitch");
    if (&mode != p) EXPECT_EQ(mode_label(mode, m, d), "roll-yaw");
  }
  std::sort(roll_yaw.begin(), roll_yaw.end());
  EXPECT_NEAR(roll_yaw[0], slow, 1e-9 * slow);
  EXPECT_NEAR(roll_yaw[1], fast, 1e-9 * fast);
  std::printf("pitch %.3e, roll-yaw %.3e, %.3e relative; residual %.3g\n", std::fabs(p->omega / pitch - 1),
              std::fabs(roll_yaw[0] / slow - 1), std::fabs(roll_yaw[1] / fast - 1), rep.residual);
}

/// A rigid platform with a rigid unit at its +x end, alpha_1 actuated at 0 (along the local
/// vertical: an equilibrium), in the planar model and written as spatial.
SystemDesc platform_and_rod() {
  SystemDesc d = rigid_platform(0);
  d.env.gravity = GravityModel::Gradient;
  d.base.s.initial = 60;
  d.base.s.mode = CoordMode::Locked;
  UnitDesc u;
  u.slewing = Segment{200, 7.5, 1e6, 0, 0};
  u.joint.mass = 20;
  u.joint.rotor_inertia = 1;
  u.alpha.mode = CoordMode::Actuated;
  d.units = {u};
  return d;
}

/// A against B's entries on the states both name (the spatial's roll and yaw left out).
void expect_same_block(const LinearModel& planar, const LinearModel& spatial) {
  double scale = 0;
  for (int i = 0; i < planar.A.size(); ++i) scale = std::max(scale, std::fabs(planar.A.data()[i]));
  ASSERT_GT(scale, 0);
  for (std::size_t r = 0; r < planar.states.size(); ++r) {
    const auto sr = std::find(spatial.states.begin(), spatial.states.end(), planar.states[r]);
    ASSERT_NE(sr, spatial.states.end()) << planar.states[r];
    for (std::size_t c = 0; c < planar.states.size(); ++c) {
      const auto sc = std::find(spatial.states.begin(), spatial.states.end(), planar.states[c]);
      EXPECT_NEAR(spatial.A(sr - spatial.states.begin(), sc - spatial.states.begin()), planar.A(r, c), 1e-9 * scale)
          << planar.states[r] << " / " << planar.states[c];
    }
    ASSERT_EQ(planar.inputs, spatial.inputs);
    for (std::size_t j = 0; j < planar.inputs.size(); ++j) {
      EXPECT_NEAR(spatial.B(sr - spatial.states.begin(), j), planar.B(r, j), 1e-9 * planar.B.cwiseAbs().maxCoeff())
          << planar.states[r];
    }
  }
}

// A planar scene written as spatial (SPATIAL.md S7): roll and yaw locked, or free with a hub
// diag(J, J, 0) (no pitch inertia, no pitch torque), gives the planar model's linearization on
// the planar states (A and B to 1e-9 of their largest: the two models' rounding through the
// difference quotients) and the planar modes' frequencies among its own, to 1e-9.  The hub's
// MacCullagh term pulls the platform radially, 3 mu J / (2 r^4), where the planar model has none
// (docs/spatial.md, "A choice where SPATIAL.md S7 is silent"): with J = 3e5 kg m^2 alpha_1's
// frequency moves by 1.4e-9, with 3e3 by 1.9e-11 (in proportion): J = 3e3 keeps it below 1e-9.
TEST(Modes, PlanarSceneAsSpatialGivesThePlanarModes) {
  const SystemDesc d = platform_and_rod();
  const Model pm = Model::build(d);
  Plant pp(pm);
  const LinearModel pl = linearize(pp, 0, pp.initial_state());
  const ModeReport prep = mode_report(pp);
  ASSERT_EQ(prep.modes.size(), 2u);   // pitch and alpha_1 librate together
  for (bool free_roll_yaw : {false, true}) {
    SCOPED_TRACE(free_roll_yaw ? "roll, yaw free, hub diag(J, J, 0)" : "roll, yaw locked");
    SystemDesc ds = d;
    ds.model = ModelKind::Spatial;
    if (free_roll_yaw) {
      ds.platform->hub = Hub{0, {3e3, 3e3, 0}};
      ds.platform->roll.mode = ds.platform->yaw.mode = CoordMode::Free;
    } else {
      ds.platform->roll.mode = ds.platform->yaw.mode = CoordMode::Locked;
    }
    const spatial::Model sm = spatial::Model::build(ds);
    Plant sp(sm);
    const LinearModel sl = linearize(sp, 0, sp.initial_state());
    EXPECT_EQ(sl.states.size(), pl.states.size() + (free_roll_yaw ? 4 : 0));
    expect_same_block(pl, sl);
    const ModeReport srep = mode_report(sp);
    EXPECT_TRUE(srep.equilibrium);
    for (const NaturalMode& planar : prep.modes) {
      double nearest = INFINITY;
      for (const NaturalMode& s : srep.modes) nearest = std::min(nearest, std::fabs(s.omega - planar.omega));
      EXPECT_LE(nearest, 1e-9 * planar.omega) << planar.dominant.front().first;
    }
    int roots = 0;   // eigenvalues: a pair counts two
    for (const NaturalMode& s : srep.modes) roots += s.oscillatory ? 2 : 1;
    EXPECT_EQ(roots, 2 * static_cast<int>(prep.modes.size()) + (free_roll_yaw ? 4 : 0));
  }
}

// A rigid platform along track (pitch 90 deg) is an unstable equilibrium of
// psi'' = -(3/2) n^2 sin 2 psi: the roots +-sqrt(3) n, real, the growing one flagged (issue 26's
// trial found them silently dropped).
TEST(Modes, UnstableEquilibriumListsItsGrowingRoot) {
  const Model m = Model::build(rigid_platform(90 * kDeg));
  Plant plant(m);
  const ModeReport rep = mode_report(plant);
  EXPECT_TRUE(rep.equilibrium) << rep.residual;
  ASSERT_EQ(rep.modes.size(), 2u);
  const double lambda = std::sqrt(3.0) * m.n0;
  int growing = 0;
  for (const NaturalMode& mode : rep.modes) {
    EXPECT_FALSE(mode.oscillatory);
    EXPECT_EQ(mode.omega, 0);
    EXPECT_NEAR(std::fabs(mode.sigma), lambda, 1e-9 * lambda);
    EXPECT_NEAR(mode.omega_n, lambda, 1e-9 * lambda);
    EXPECT_EQ(mode.zeta, mode.sigma > 0 ? -1 : 1);
    EXPECT_EQ(mode.unstable, mode.sigma > 0);
    EXPECT_EQ(mode.dominant.front().first, "pitch");
    growing += mode.unstable;
  }
  EXPECT_EQ(growing, 1);
  EXPECT_TRUE(natural_modes(plant).empty());   // no oscillation: natural_frequencies' list is empty
}

// At pitch -88 deg the platform is not at an equilibrium: pitch'' = -(3/2) n^2 sin 2 psi0 != 0.
// The residual is the acceleration over the linear model's (rate rows, nominal sizes s = 1e-2
// rad, 1e-2 rad/s): (3/2 |sin 2 psi0| / s) / (3 |cos 2 psi0|) = |tan 2 psi0| / (2 s); the roots
// +-n sqrt(-3 cos 2 psi0) (growing: close to the along-track position).
TEST(Modes, NonEquilibriumStateIsSaid) {
  const double psi0 = -88 * kDeg;
  const Model m = Model::build(rigid_platform(psi0));
  Plant plant(m);
  const ModeReport rep = mode_report(plant);
  EXPECT_FALSE(rep.equilibrium);
  EXPECT_EQ(rep.residual_coordinate, "pitch");
  const double rho = std::fabs(std::tan(2 * psi0)) / (2 * 1e-2);
  EXPECT_NEAR(rep.residual, rho, 1e-9 * rho);
  ASSERT_EQ(rep.modes.size(), 2u);
  const double lambda = m.n0 * std::sqrt(-3 * std::cos(2 * psi0));
  ASSERT_EQ(rep.modes[0].unstable + rep.modes[1].unstable, 1);
  EXPECT_NEAR((rep.modes[0].unstable ? rep.modes[0] : rep.modes[1]).sigma, lambda, 1e-9 * lambda);
  // at 0 it is one: the residual is round-off
  const Model m0 = Model::build(rigid_platform(0));
  Plant level(m0);
  const ModeReport at0 = mode_report(level);
  EXPECT_TRUE(at0.equilibrium);
  EXPECT_LT(at0.residual, 1e-12);
}

// Every coordinate of a spatial scene has a role to read a mode by (coordinate_role): the free
// platform's position and angles, the base, a rigid and a flexible joint's unit.
TEST(Modes, EverySpatialCoordinateHasARole) {
  SystemDesc d;
  d.model = ModelKind::Spatial;
  d.env.type = EnvType::Free;
  d.env.gravity = GravityModel::None;
  PlatformDesc p;
  p.beam = Segment{1e4, 50, 1e9, 0, 0};
  p.hub.inertia = {500, 0, 0};
  p.pitch.mode = p.roll.mode = p.yaw.mode = CoordMode::Free;
  d.platform = p;
  d.base.s.mode = CoordMode::Free;
  UnitDesc u;
  u.slewing = Segment{200, 7.5, 1e6, 0, 0};
  u.alpha.mode = CoordMode::Free;
  UnitDesc flexible = u;
  flexible.joint.rigid = false;
  flexible.joint.stiffness = 1e3;
  d.units = {u, flexible};
  const spatial::Model m = spatial::Model::build(d);
  const std::vector<std::pair<std::string, std::string>> expected = {
      {"x_1", "platform position"}, {"y_1", "platform position"}, {"z_1", "platform position"},
      {"pitch", "libration"},       {"roll", "libration"},        {"yaw", "libration"},
      {"s", "base position"},       {"alpha_1", "slew angle"},    {"alpha_2", "slew angle"},
      {"beta_2", "joint"}};
  ASSERT_EQ(m.coords.size(), expected.size());
  for (const auto& [name, role] : expected) EXPECT_EQ(coordinate_role(m, name), role) << name;
  EXPECT_TRUE(elastic_coordinate(m, "beta_2"));
  EXPECT_FALSE(elastic_coordinate(m, "roll"));
}

}   // namespace
}   // namespace flexsim
