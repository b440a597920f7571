// Vibration suppression (control.vibration, flexsim/vibration.hpp) on the spatial model: rate
// feedback and the LQR on scenes/spatial/arm_vibration.yaml (a joint about y, the arm ringing in
// its w plane), each the design's root in the closed loop's linear model and in the nonlinear
// run's free decay; a planar vibration scene run as `model: spatial` gives the planar run; the
// free platform's translation is left out of the design (free_arm_control).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "flexsim/run.hpp"
#include "flexsim/scene.hpp"
#include "flexsim/spatial/dynamics.hpp"
#include "flexsim/vibration.hpp"
#include "peak_decay.hpp"
#include "run_rows.hpp"

using namespace flexsim;

namespace {

Scene scene(const std::string& relative) { return load_scene(std::string(FLEXSIM_SOURCE_DIR "/") + relative); }

/// scenes/spatial/arm_vibration.yaml (its rate feedback, G = 4 s), or with the LQR at its default
/// weights on the w plane alone (modes: 0, modes_w: 1: the joint about y does not reach the v
/// plane, whose undamped mode the LQR's weights would see and its inputs not).
Scene arm(bool lqr) {
  Scene s = scene("scenes/spatial/arm_vibration.yaml");
  if (lqr) {
    s.system.units[0].modes = 0;
    s.control->vibration = VibrationDesc{};
  }
  return s;
}

/// The oscillatory root dominated by COORDINATE of the feedback linearization's loop and of the
/// design's, the lowest in frequency (not lightly_damped()'s nearest root: the v plane's undamped
/// mode at 8.977 rad/s is nearer the w plane's 8.962 than its damped root is).
std::pair<const NaturalMode*, const NaturalMode*> mode_of(const VibrationControl& v, const std::string& coordinate) {
  const auto lowest = [&](const ModeReport& rep) {
    const NaturalMode* out = nullptr;
    for (const NaturalMode& m : rep.modes) {
      if (m.oscillatory && m.dominant.front().first == coordinate && (!out || m.omega < out->omega)) out = &m;
    }
    return out;
  };
  return {lowest(v.open_modes()), lowest(v.closed_modes())};
}

}   // namespace

// The w plane's mode (the held arm's 8.96 rad/s, zeta 5e-4 under the feedback linearization)
// damped as on the planar slew (docs/control.md: G = 4 s, zeta 0.065; the LQR's defaults 0.35),
// every root decaying; the v plane's mode, not reached by a joint about y, keeps its zeta 0 under
// rate feedback.
TEST(SpatialVibration, OutOfPlaneModeIsDampedInTheLinearModel) {
  for (const bool lqr : {false, true}) {
    const Scene s = arm(lqr);
    const Simulation run(s.system, s.control, s.simulation);
    ASSERT_NE(run.vibration(), nullptr);
    const auto [before, after] = mode_of(*run.vibration(), "delta_w_1_1");
    ASSERT_NE(before, nullptr) << "lqr " << lqr;
    EXPECT_LT(before->zeta, 0.001);
    EXPECT_NEAR(after->omega, before->omega, 0.5 * before->omega);   // the same mode
    EXPECT_GE(after->zeta, lqr ? 0.1 : 0.05) << "lqr " << lqr;
    for (const NaturalMode& m : run.vibration()->closed_modes().modes) {
      EXPECT_LT(m.sigma, 1e-12 * std::fabs(m.omega)) << "lqr " << lqr;   // the v plane's: 0 up to round-off
    }
    // vibration.json's pairing (lightly_damped) takes the root of the same dominant coordinate
    for (const auto& [b, a] : run.vibration()->lightly_damped()) {
      if (b->dominant.front().first == "delta_w_1_1") EXPECT_EQ(a, after) << "lqr " << lqr;
    }
    std::printf("%s: delta_w_1_1's mode zeta %.4f -> %.4f at %.4f rad/s\n", lqr ? "lqr" : "rate feedback", before->zeta,
                after->zeta, after->omega);
  }
}

// The nonlinear run's free decay after the slew (from 1.5 s, the maneuver over at 1 s): the peaks
// of |tip_defl_w_1| fall as exp(sigma t) with the design's root, within 5 % (on the ground without
// gravity the linear model is the same at every alpha); the v plane is never excited.
TEST(SpatialVibration, TipDeflectionDecaysAsTheLinearModelSays) {
  for (const bool lqr : {false, true}) {
    const Scene s = arm(lqr);
    Simulation run(s.system, s.control, s.simulation);
    ASSERT_EQ(run.run_to_end(), RunStatus::Completed);
    double slope = 0, omega = 0;
    ASSERT_TRUE(peak_decay(run, "tip_defl_w_1", 1.5, 6, &slope, &omega)) << "lqr " << lqr;
    const NaturalMode& mode = *mode_of(*run.vibration(), "delta_w_1_1").second;
    EXPECT_NEAR(omega, mode.omega, 0.05 * mode.omega) << "lqr " << lqr;
    EXPECT_NEAR(slope, mode.sigma, 0.05 * std::fabs(mode.sigma)) << "lqr " << lqr;
    std::printf("%s: tip_defl_w_1's peaks sigma %.5f 1/s at %.4f rad/s; the design's root %.5f + %.4f i\n",
                lqr ? "lqr" : "rate feedback", slope, omega, mode.sigma, mode.omega);
  }
}

// close_loop (linearize and modes --closed-loop) on the spatial plant: about the design point (the
// scene's initial state) the closed loop's linear model has the design's root to 1e-6 of it.
TEST(SpatialVibration, ClosedLoopLinearModelHasTheDesignsRoot) {
  for (const bool lqr : {false, true}) {
    const Scene s = arm(lqr);
    const spatial::Model m = spatial::Model::build(s.system);
    Plant plant(m);
    const ClosedLoop loop = close_loop(plant, *s.control);
    ASSERT_NE(loop.vibration, nullptr);
    const NaturalMode& designed = *mode_of(*loop.vibration, "delta_w_1_1").second;
    const ModeReport rep = mode_report(linearize(plant, 0.0, plant.initial_state()), plant.state_scale());
    const NaturalMode* near = nullptr;
    for (const NaturalMode& r : rep.modes) {
      if (!near || std::hypot(r.sigma - designed.sigma, r.omega - designed.omega) <
                       std::hypot(near->sigma - designed.sigma, near->omega - designed.omega))
        near = &r;
    }
    ASSERT_NE(near, nullptr);
    EXPECT_NEAR(near->sigma, designed.sigma, 1e-6 * std::hypot(designed.sigma, designed.omega)) << "lqr " << lqr;
    EXPECT_NEAR(near->omega, designed.omega, 1e-6 * std::hypot(designed.sigma, designed.omega)) << "lqr " << lqr;
    EXPECT_LT(designed.sigma, -0.5);   // the design's, not the feedback linearization's -0.0047
  }
}

// The planar reduction: tests/scenes/shaping/slew.yaml with rate feedback (G = 4 s) and with the
// LQR, run as `model: spatial` (every axis z, no w modes: the same coordinates but none out of the
// plane), gives the planar run's rows, every column to 1e-8 of its range at rtol 1e-12 over the
// slew and 2 s of its decay (spatial_paper_runs_test's rule; bdf: the LQR's loop has a root at
// -860 1/s).
TEST(SpatialVibration, PlanarSceneRunAsSpatialIsThePlanarRun) {
  for (const bool lqr : {false, true}) {
    Scene s = scene("tests/scenes/shaping/slew.yaml");
    VibrationDesc v;
    if (!lqr) v.type = VibrationDesc::Type::RateFeedback, v.gain = 4;
    s.control->vibration = v;
    s.simulation.t_end = 3;
    s.simulation.rtol = 1e-12;
    SystemDesc spatial = s.system;
    spatial.model = ModelKind::Spatial;
    const Series a = run_rows(s.system, s.control, s.simulation), b = run_rows(spatial, s.control, s.simulation);
    int compared = 0;
    double worst = 0;
    for (const auto& [name, p] : a) {
      if (!b.count(name) || name.rfind("energy_var", 0) == 0) continue;   // E0 = 0: the percentage is nan
      const std::vector<double>& q = b.at(name);
      ASSERT_EQ(p.size(), q.size()) << name;
      // E - E0 - W is each run's integration error, of the energy's scale: held to 1e-8 of its range
      const std::vector<double>& of = name == "energy_residual" ? a.at("energy") : p;
      const auto [lo, hi] = std::minmax_element(of.begin(), of.end());
      double d = 0;
      for (std::size_t i = 0; i < p.size(); ++i) d = std::max(d, std::fabs(q[i] - p[i]));
      EXPECT_LE(d, 1e-8 * (*hi - *lo)) << (lqr ? "lqr " : "rate feedback ") << name << ", range " << *hi - *lo;
      if (*hi > *lo) worst = std::max(worst, d / (*hi - *lo));
      ++compared;
    }
    EXPECT_GE(compared, 8);
    EXPECT_TRUE(b.count("tip_defl_w_1") &&
                *std::max_element(b.at("tip_defl_w_1").begin(), b.at("tip_defl_w_1").end()) == 0);
    std::printf("%s: %d columns, worst %.2g of its range\n", lqr ? "lqr" : "rate feedback", compared, worst);
  }
}

// A free scene's platform translation (x_1, y_1, z_1 and their rates) is not in the design: its
// zero roots are out of the inputs' reach (the momentum is conserved) and unweighted, and the CARE
// had no stabilizing solution with them (scenes/spatial/free_arm_control.yaml).
TEST(SpatialVibration, FreePlatformTranslationIsLeftOutOfTheDesign) {
  Scene s = scene("scenes/spatial/free_arm_control.yaml");
  s.control->vibration = VibrationDesc{};
  const Simulation run(s.system, s.control, s.simulation);
  ASSERT_NE(run.vibration(), nullptr);
  const std::vector<std::string>& states = run.vibration()->model().states;
  for (const char* name : {"x_1", "y_1", "z_1", "x_1_rate", "y_1_rate", "z_1_rate"}) {
    EXPECT_EQ(std::find(states.begin(), states.end(), name), states.end()) << name;
  }
  EXPECT_EQ(states.size(), 20u);   // pitch, roll, yaw, three alphas, four deflections and their rates
  for (const NaturalMode& m : run.vibration()->closed_modes().modes) EXPECT_LT(m.sigma, 0);
}

// The LQR weighs both bending planes: on a joint about y the v plane's undamped mode is out of the
// inputs' reach, refused by name before the CARE (tests/scenes/bad/control_vibration_spatial_unreached_plane.yaml
// is the scene's refusal at its key).
TEST(SpatialVibration, AnUnreachedBendingPlaneIsRefusedByName) {
  Scene s = scene("scenes/spatial/arm_vibration.yaml");
  s.control->vibration = VibrationDesc{};
  try {
    const Simulation run(s.system, s.control, s.simulation);
    ADD_FAILURE() << "designed";
  } catch (const ControlError& e) {
    EXPECT_EQ(e.key, "control.vibration");
    EXPECT_NE(std::string(e.what()).find("delta_1_1's mode"), std::string::npos) << e.what();
  }
}
