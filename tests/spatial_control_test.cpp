// The feedback-linearization controller (MODEL.md §5) on the spatial model: designed on the
// spatial rigid model (control.hpp's RigidModel), it gives the planar controller's run on a
// planar scene written as spatial, and on a rigid plant out of the plane its errors are the
// critically damped closed form.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "flexsim/control.hpp"
#include "flexsim/integrator.hpp"
#include "flexsim/run.hpp"
#include "flexsim/scene.hpp"
#include "run_rows.hpp"
#include "flexsim/spatial/dynamics.hpp"
#include "flexsim/state_file.hpp"

namespace flexsim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180;

ControlTarget target(const std::string& coordinate, double desired) {
  ControlTarget t;
  t.coordinate = coordinate;
  t.desired.initial = desired;
  return t;
}

// Fig. 8's maneuver (scenes/fig8.yaml) on what the spatial model runs: a rigid platform at the
// local horizontal disturbed by 1 deg (roll and yaw locked at 0), unit 1 of fixed length with a flexible joint and a
// bending mode, unit 2 rigid and telescopic; pitch, alpha_1, alpha_2 and length_2 controlled.
SystemDesc fig8_like(ModelKind model) {
  SystemDesc d;
  d.model = model;
  d.env.type = EnvType::Orbit;
  PlatformDesc p;
  p.beam = {120000, 120, 5.5e8, 0};
  p.pitch.mode = CoordMode::Actuated;
  p.pitch.initial = -89 * kDeg;
  d.platform = p;
  d.base.s.mode = CoordMode::Locked;
  UnitDesc u1;
  u1.joint = {20, 10, false, 1e4, 0};
  u1.slewing = {200, 7.5, 5.5e5, 0};
  u1.modes = 1;
  u1.alpha.mode = CoordMode::Actuated;
  u1.alpha.initial = 90 * kDeg;
  UnitDesc u2;
  u2.joint = {20, 10, true, 0, 0};
  u2.slewing = {200, 7.5, 5.5e5, 0};
  u2.deployable = Segment{200, 7.5, 5.5e5, 0};
  u2.alpha.mode = CoordMode::Actuated;
  u2.alpha.initial = -20 * kDeg;
  u2.length.mode = CoordMode::Actuated;
  u2.length.initial = 10;
  d.units = {u1, u2};
  return d;
}

ControlDesc fig8_like_control() {
  ControlDesc c;
  c.settling_time = 22.22;
  c.targets = {target("pitch", -90 * kDeg), target("alpha_1", 100 * kDeg), target("alpha_2", -10 * kDeg),
               target("length_2", 12)};
  return c;
}



// The planar reduction: the fig8-like scene as `model: spatial` gives the planar run's rows, the
// controller's u_ and err_ columns among them, every column both have (but the energies, below) to 1e-8 of its range over 30 s at rtol 1e-12 (a locked or fixed one, range
// 0, to the bit).  The planar rigid model
// eliminates with the factors of the planar solver, the spatial with its recursion; the two
// rigid models agree to round-off, the runs to the integrator's error.
TEST(SpatialControl, APlanarSceneAsSpatialRunsAsThePlanarController) {
  SimulationSettings s;
  s.t_end = 30;
  s.output_dt = 0.5;
  s.integrator = "bdf";
  s.rtol = 1e-12;
  const Series planar = run_rows(fig8_like(ModelKind::Planar), fig8_like_control(), s);
  const Series spatial = run_rows(fig8_like(ModelKind::Spatial), fig8_like_control(), s);
  // The energies are the orbit's total, -3.5e12 J, whose rounding (eps |E| = 8e-4 J) is not 1e-8
  // of the arm's 85 J range (spatial_runs_test holds a spatial orbit run's E - E0 - W to E_ref).
  // pitch_deg is compared: psi_1 - theta in both (the spatial rows wrote psi_1 itself until that
  // was found here, 1.9 deg apart after 30 s).
  const std::set<std::string> not_compared = {"energy", "energy_residual", "energy_var_pct"};
  int compared = 0;
  for (const auto& [name, p] : planar) {
    if (!spatial.count(name) || not_compared.count(name)) continue;
    const std::vector<double>& q = spatial.at(name);
    ASSERT_EQ(p.size(), q.size()) << name;
    double lo = INFINITY, hi = -INFINITY, worst = 0;
    for (double x : p) {
      if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
    }
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (std::isnan(p[i]) != std::isnan(q[i])) ADD_FAILURE() << name << " NaN in one model only at row " << i;
      if (!std::isnan(p[i])) worst = std::max(worst, std::fabs(q[i] - p[i]));
    }
    EXPECT_LE(worst, 1e-8 * (hi - lo)) << name;
    if (hi > lo)
      std::printf("%-16s range %-12.6g worst difference %.3g of it\n", name.c_str(), hi - lo, worst / (hi - lo));
    ++compared;
  }
  for (const char* c : {"pitch_deg", "u_pitch", "u_alpha_1", "u_alpha_2", "u_length_2", "err_pitch_deg", "err_alpha_deg_1",
                        "err_alpha_deg_2", "err_length_2", "alpha_deg_1", "beta_deg_1", "tip_defl_1", "x_e"}) {
    EXPECT_TRUE(planar.count(c) && spatial.count(c)) << c;
  }
  EXPECT_GE(compared, 20);
}

/// A free platform (or one in orbit, in the gradient field) whose pitch, roll and yaw are
/// actuated, carrying a rigid arm out of the plane: joint 1 about y, joint 2 about x, joint 3
/// about z, each actuated.  On the ground: the arm alone, hanging in g.
SystemDesc out_of_plane_arm(EnvType env = EnvType::Free) {
  SystemDesc d;
  d.model = ModelKind::Spatial;
  d.env.type = env;
  d.env.gravity = env == EnvType::Orbit    ? GravityModel::Gradient
                  : env == EnvType::Ground ? GravityModel::Uniform
                                           : GravityModel::None;
  for (int k = 0; k < 3; ++k) {
    UnitDesc u;
    u.joint.axis = std::array<std::array<double, 3>, 3>{{{0, 1, 0}, {1, 0, 0}, {0, 0, 1}}}[k];
    u.joint.mass = 20;
    u.joint.rotor_inertia = 5;
    u.slewing = {200.0 - 60 * k, 7.5 - 2 * k, 5.5e5, 0};
    u.alpha.mode = CoordMode::Actuated;
    u.alpha.initial = (20 - 15 * k) * kDeg;
    d.units.push_back(u);
  }
  if (env == EnvType::Ground) return d;
  PlatformDesc p;
  p.beam = {2000, 10, 5.5e8, 0};
  p.hub.mass = 500;
  p.hub.inertia = {800, 600, 600};
  p.pitch = {CoordMode::Actuated, 5 * kDeg};
  p.roll = {CoordMode::Actuated, -3 * kDeg};
  p.yaw = {CoordMode::Actuated, 2 * kDeg};
  d.platform = p;
  d.base.s.mode = CoordMode::Locked;
  d.base.s.initial = 5;
  return d;
}

// Exact feedback linearization on its own model: the plant is the rigid model, so each error
// is e0 (1 + wt) exp(-wt) (the desired values constant, or the pitch's riding the orbit, and the
// plant at rest relative to them: e'(0) = 0) up to the integrator's global error.  Bound 30
// rtol, as the planar rigid plant's (control_test).  Free, in orbit and on the ground (the
// platform's angles then absent); and the cost of an apply() (1 recursion, and one per target
// for d q''_c / d u).
class OutOfThePlane : public ::testing::TestWithParam<EnvType> {};

TEST_P(OutOfThePlane, OnARigidPlantTheErrorsAreExactlyCriticallyDamped) {
  const spatial::Model m = spatial::Model::build(out_of_plane_arm(GetParam()));
  ControlDesc c;
  c.settling_time = 10;
  c.targets = {target("alpha_1", 50 * kDeg), target("alpha_2", -25 * kDeg), target("alpha_3", 30 * kDeg)};
  if (GetParam() != EnvType::Ground) {
    c.targets.insert(c.targets.begin(),
                     {target("pitch", 15 * kDeg), target("roll", 5 * kDeg), target("yaw", -8 * kDeg)});
  }
  Controller ctl(m, c);
  Plant plant(m);
  plant.extra_forces = [&ctl](double t, const double* q, const double* qd, double* Q) { ctl.apply(t, q, qd, Q); };
  IntegratorOptions opt;
  opt.rtol = 1e-12;
  const int nt = ctl.n_targets();
  std::vector<double> t_out, e0(nt);
  std::vector<double> worst(nt, 0.0), q(m.n), qd(m.n);
  integrate(plant, 30, 0.2, opt, [&](double t, const double* y) {
    plant.full_state(t, y, q.data(), qd.data());
    for (int j = 0; j < nt; ++j) {
      double q_d;
      ctl.desired(j, t, &q_d, nullptr, nullptr);
      const double e = q_d - q[ctl.plant_index(j)], w = ctl.omega(j);
      if (t == 0) e0[j] = e;
      worst[j] = std::max(worst[j], std::fabs(e - e0[j] * (1 + w * t) * std::exp(-w * t)) / std::fabs(e0[j]));
    }
  });
  for (int j = 0; j < nt; ++j) {
    EXPECT_NE(e0[j], 0.0);
    EXPECT_LT(worst[j], 30 * opt.rtol) << c.targets[j].coordinate;
    std::printf("%-8s max |e - e0 (1 + wt) exp(-wt)| / |e0| = %.2g\n", c.targets[j].coordinate.c_str(), worst[j]);
  }
  std::vector<double> Q(m.n, 0.0);
  const auto start = std::chrono::steady_clock::now();
  const int calls = 2000;
  for (int k = 0; k < calls; ++k) ctl.apply(1e-3 * k, q.data(), qd.data(), Q.data());
  const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  std::printf("apply(): %.2f us a call (%d targets, n = %d)\n", us / calls, nt, m.n);
}

INSTANTIATE_TEST_SUITE_P(SpatialControl, OutOfThePlane,
                         ::testing::Values(EnvType::Free, EnvType::Orbit, EnvType::Ground), [](const auto& info) {
                           return info.param == EnvType::Free    ? "Free"
                                  : info.param == EnvType::Orbit ? "Orbit"
                                                                 : "Ground";
                         });

// The spatial controller's design checks name the scene's key: a coordinate that is not
// actuated, and one that is not controllable (the platform's x_1).
TEST(SpatialControl, ItsControlledCoordinatesMustBeActuatedAndControllable) {
  SystemDesc d = out_of_plane_arm();
  d.platform->roll.mode = CoordMode::Free;
  const spatial::Model m = spatial::Model::build(d);
  ControlDesc c;
  c.settling_time = 10;
  c.targets = {target("roll", 0)};
  try {
    Controller ctl(m, c);
    ADD_FAILURE() << "built";
  } catch (const ControlError& e) {
    EXPECT_EQ(e.key, "control.coordinates.roll");
    EXPECT_NE(std::string(e.what()).find("actuated"), std::string::npos) << e.what();
  }
  c.targets = {target("x_1", 0)};
  try {
    Controller ctl(m, c);
    ADD_FAILURE() << "built";
  } catch (const ControlError& e) {
    EXPECT_EQ(e.key, "control.coordinates.x_1");
    EXPECT_NE(std::string(e.what()).find("pitch, roll, yaw, s, alpha_1"), std::string::npos) << e.what();
  }
}

// A state continues only the run of its own controller: the spatial digest holds the targets
// (an open-loop run's digest is the system's alone, so its older states still continue).
TEST(SpatialControl, TheDigestOfASpatialRunHoldsItsController) {
  const spatial::Model m = spatial::Model::build(out_of_plane_arm());
  ControlDesc c;
  c.settling_time = 10;
  c.targets = {target("roll", 5 * kDeg)};
  ControlDesc other = c;
  other.targets[0].desired.initial = 6 * kDeg;
  const std::string open = system_digest(m, std::nullopt), closed = system_digest(m, c);
  EXPECT_NE(open, closed);
  EXPECT_NE(closed, system_digest(m, other));
  EXPECT_EQ(closed, system_digest(m, c));
}

// A scene file's control of the spatial model: loaded and checked at load as a planar one's (the
// controller built), refused at FILE:LINE: KEY: REASON where it cannot be (tests/scenes/bad/;
// flexsim exits 2 with nothing written, cli_test's corpus check).
TEST(SpatialControl, SceneFilesAreLoadedOrRefusedAtTheirKey) {
  const Scene ok = load_scene(FLEXSIM_SOURCE_DIR "/scenes/spatial/free_arm_control.yaml");
  ASSERT_TRUE(ok.control.has_value());
  EXPECT_EQ(ok.control->targets.size(), 6u);
  const auto reason = [](const std::string& file) {
    try {
      load_scene(FLEXSIM_SOURCE_DIR "/tests/scenes/bad/" + file);
    } catch (const SceneError& e) {
      return e.key + ": " + e.reason;
    }
    return std::string("loaded");
  };
  EXPECT_EQ(reason("spatial_control_not_actuated.yaml"),
            "control.coordinates.roll: a controlled coordinate must have mode: actuated");
  EXPECT_EQ(reason("control_roll_in_planar.yaml"),
            "control.coordinates.roll: unknown key: a coordinate of the spatial model only (model: spatial)");
}

}   // namespace
}   // namespace flexsim
