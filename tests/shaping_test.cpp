// Input shaping of the desired profiles (runtime/plant/shaping.cpp; docs/control.md, "Input
// shaping"): the impulses against their closed forms and against the residual vibration they are
// designed to cancel, the convolution of a profile, `auto`'s mode, and the residual vibration of a
// rest-to-rest slew of a flexible arm with and without a shaper.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <filesystem>
#include <string>
#include <vector>

#include "flexsim/modes.hpp"
#include "flexsim/run.hpp"
#include "flexsim/scene.hpp"
#include "flexsim/shaping.hpp"
#include "flexsim/state_file.hpp"

namespace flexsim {
namespace {

constexpr double kPi = 3.14159265358979323846;

ShapingDesc shaper(ShaperType type, double f, double zeta, double vtol = 0.05) {
  ShapingDesc s;
  s.type = type;
  s.frequency_hz = f;
  s.damping = zeta;
  s.vtol = vtol;
  return s;
}

/// Singer & Seering's residual vibration of a mode (omega_n, zeta) after the last impulse, relative
/// to a single unit impulse's: V = exp(-zeta omega_n t_N) |sum A_i exp(zeta omega_n t_i) exp(i omega_d t_i)|.
double residual(const std::vector<Impulse>& impulses, double omega_n, double zeta) {
  const double omega_d = omega_n * std::sqrt(1 - zeta * zeta);
  std::complex<double> sum = 0;
  for (const Impulse& p : impulses) {
    sum += p.amplitude * std::exp(zeta * omega_n * p.t) * std::polar(1.0, omega_d * p.t);
  }
  return std::exp(-zeta * omega_n * impulses.back().t) * std::abs(sum);
}

void expect_impulses(const std::vector<Impulse>& got, const std::vector<double>& a, const std::vector<double>& t) {
  ASSERT_EQ(got.size(), a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(got[i].amplitude, a[i], 1e-15) << i;
    EXPECT_NEAR(got[i].t, t[i], 1e-15) << i;
  }
}

TEST(Shaping, ImpulsesAreTheClosedForms) {
  const double f = 1.3, V = 0.05;
  for (double zeta : {0.0, 0.05, 0.3}) {
    SCOPED_TRACE(zeta);
    const double K = std::exp(-zeta * kPi / std::sqrt(1 - zeta * zeta)), Td = 1 / (f * std::sqrt(1 - zeta * zeta));
    expect_impulses(shaper_impulses(shaper(ShaperType::ZV, f, zeta)), {1 / (1 + K), K / (1 + K)}, {0, Td / 2});
    const double D = (1 + K) * (1 + K);
    expect_impulses(shaper_impulses(shaper(ShaperType::ZVD, f, zeta)), {1 / D, 2 * K / D, K * K / D},
                    {0, Td / 2, Td});
    const double S = (1 + V) / 4 * (1 + K * K) + (1 - V) / 2 * K;
    expect_impulses(shaper_impulses(shaper(ShaperType::EI, f, zeta, V)),
                    {(1 + V) / 4 / S, (1 - V) / 2 * K / S, (1 + V) / 4 * K * K / S}, {0, Td / 2, Td});
  }
  // undamped EI: Singhose, Seering and Singer's [(1+V)/4, (1-V)/2, (1+V)/4] at [0, T/2, T]
  expect_impulses(shaper_impulses(shaper(ShaperType::EI, 2.0, 0, 0.1)), {0.275, 0.45, 0.275}, {0, 0.25, 0.5});
}

// What each shaper is designed for, from the residual's definition: ZV and ZVD leave no vibration
// at their mode, ZVD none to first order in a frequency error either; EI leaves V at its mode, a
// maximum there, and no more than V over the band between its two zeros (+-14 % for V = 5 %).
TEST(Shaping, ShapersCancelTheVibrationOfTheirMode) {
  const double f = 0.7, w = 2 * kPi * f, h = 1e-5 * w;
  for (double zeta : {0.0, 0.05, 0.2}) {
    SCOPED_TRACE(zeta);
    const auto zv = shaper_impulses(shaper(ShaperType::ZV, f, zeta));
    const auto zvd = shaper_impulses(shaper(ShaperType::ZVD, f, zeta));
    EXPECT_LT(residual(zv, w, zeta), 1e-15);
    EXPECT_LT(residual(zvd, w, zeta), 1e-15);
    EXPECT_LT(residual(zvd, w + h, zeta) / (h / w), 1e-4);   // dV/d(omega) = 0: V = O(error^2)
    EXPECT_GT(residual(zv, w + h, zeta) / (h / w), 0.5);   // (ZV's is first order)
    const auto ei = shaper_impulses(shaper(ShaperType::EI, f, zeta));
    double top = 0;
    for (double r = 0.86; r <= 1.14; r += 0.001) top = std::max(top, residual(ei, r * w, zeta));
    EXPECT_LE(top, 0.05 * (1 + 1e-12));
    if (zeta == 0) {
      EXPECT_NEAR(residual(ei, w, 0), 0.05, 1e-15);
      EXPECT_LT(std::fabs(residual(ei, w + h, 0) - residual(ei, w - h, 0)) / (2 * h / w), 1e-9);
      EXPECT_LT(residual(ei, 0.8598 * w, 0), 1e-3);   // its zeros: cos(pi r) = -(1 - V)/(1 + V)
      EXPECT_LT(residual(ei, 1.1402 * w, 0), 1e-3);
    }
  }
}

// The shaped profile is the convolution sum_i A_i q_d(t - t_i) of the profile's ramps.
TEST(Shaping, ShapedRampsAreTheConvolutionOfTheProfile) {
  Profile p;
  p.q0 = 0.3;
  p.ramps = {{0.5, 1.0, 0.2}, {2.0, 0.4, -0.1}};
  for (ShaperType type : {ShaperType::ZV, ShaperType::ZVD, ShaperType::EI}) {
    const std::vector<Impulse> imp = shaper_impulses(shaper(type, 1.7, 0.1));
    Profile s = p;
    s.ramps = shaped_ramps(p.ramps, imp);
    for (double t = 0; t < 4; t += 0.013) {
      double q = 0, qd = 0, qdd = 0, want[3] = {0, 0, 0};
      s.eval(t, &q, &qd, &qdd);
      for (const Impulse& i : imp) {
        double v[3];
        p.eval(t - i.t, &v[0], &v[1], &v[2]);
        for (int k = 0; k < 3; ++k) want[k] += i.amplitude * v[k];
      }
      EXPECT_NEAR(q, want[0], 1e-15) << t;
      EXPECT_NEAR(qd, want[1], 1e-14) << t;
      EXPECT_NEAR(qdd, want[2], 1e-13) << t;
    }
  }
  EXPECT_EQ(shaped_ramps(p.ramps, {}).size(), p.ramps.size());   // no shaper: the ramps themselves
}

// ---- the slew of tests/scenes/shaping/slew.yaml -----------------------------------------------

Scene slew_scene() {
  return load_scene((std::filesystem::path(FLEXSIM_SOURCE_DIR) / "tests" / "scenes" / "shaping" / "slew.yaml").string());
}

/// The largest |tip_defl_1| from t_after on: the residual vibration's amplitude (no damping).
double residual_tip(const Scene& scene, const std::optional<ShapingDesc>& shaping, double t_after) {
  ControlDesc control = *scene.control;
  control.shaping = shaping;
  Simulation run(scene.system, control, scene.simulation);
  EXPECT_EQ(run.run_to_end(), RunStatus::Completed) << run.failure();
  const auto& cols = run.columns();
  const std::size_t c = std::find(cols.begin(), cols.end(), "tip_defl_1") - cols.begin();
  double amp = 0;
  for (const std::vector<double>& row : run.rows()) {
    if (row[0] >= t_after) amp = std::max(amp, std::fabs(row[c]));
  }
  return amp;
}

/// The closed loop's first flexible mode at t = 0: the plant with the controller's inputs.
NaturalMode closed_loop_mode(const Scene& scene) {
  Simulation run(scene.system, scene.control, scene.simulation);
  const std::optional<NaturalMode> m = first_flexible_mode(run.plant());
  EXPECT_TRUE(m.has_value());
  return m.value_or(NaturalMode{});
}

// The residual vibration after the maneuver (from 3 s on: every shaped maneuver has ended by 1.9 s
// and the controller settled) is cut by >= 90 % by ZV at the closed loop's frequency and damping,
// and by >= 70 % by ZVD at a frequency 20 % off, against the unshaped slew.
TEST(ShapingSlew, ResidualVibrationIsCutByZvAtTheModeAndZvdTwentyPercentOff) {
  const Scene scene = slew_scene();
  const NaturalMode mode = closed_loop_mode(scene);
  const double f = mode.omega_n / (2 * kPi), zeta = mode.zeta;
  EXPECT_NEAR(f, 1.43, 0.05);   // near the held arm's 1.429 Hz (the scene's comment)
  const double unshaped = residual_tip(scene, std::nullopt, 3.0);
  const double zv = residual_tip(scene, shaper(ShaperType::ZV, f, zeta), 3.0);
  const double zvd_high = residual_tip(scene, shaper(ShaperType::ZVD, 1.2 * f, zeta), 3.0);
  const double zvd_low = residual_tip(scene, shaper(ShaperType::ZVD, 0.8 * f, zeta), 3.0);
  std::printf("closed loop %.5g Hz, zeta %.3g; residual |tip_defl_1|: unshaped %.4g m, ZV at %.5g Hz %.4g m (%.1f %% cut), ZVD at 1.2 f %.4g m "
              "(%.1f %%), at 0.8 f %.4g m (%.1f %%)\n",
              f, zeta, unshaped, f, zv, 100 * (1 - zv / unshaped), zvd_high, 100 * (1 - zvd_high / unshaped), zvd_low,
              100 * (1 - zvd_low / unshaped));
  EXPECT_GT(unshaped, 0.05);   // the unshaped slew leaves the arm ringing
  EXPECT_LE(zv, 0.1 * unshaped);
  EXPECT_LE(zvd_high, 0.3 * unshaped);
  EXPECT_LE(zvd_low, 0.3 * unshaped);
}

// auto: the first flexible mode of the open-loop plant (`flexsim modes`: alpha_1 free), its
// frequency |lambda| / 2 pi and damping ratio, into the controller's impulses.
TEST(ShapingSlew, AutoIsTheFirstFlexibleModeOfTheOpenLoop) {
  const Scene scene = slew_scene();
  const Model m = Model::build(scene.system);
  Plant open_loop(m);
  const ModeReport rep = mode_report(open_loop);
  const auto first = std::find_if(rep.modes.begin(), rep.modes.end(), [](const NaturalMode& n) { return n.oscillatory; });
  ASSERT_NE(first, rep.modes.end());
  EXPECT_EQ(first->dominant.front().first, "delta_1_1");
  ControlDesc control = *scene.control;
  control.shaping = ShapingDesc{ShaperType::ZVD, std::nullopt, std::nullopt, 0.05};
  const ControlDesc resolved = resolve_shaping(open_loop, control);
  EXPECT_EQ(*resolved.shaping->frequency_hz, first->omega_n / (2 * kPi));
  EXPECT_EQ(*resolved.shaping->damping, 0.0);
  EXPECT_NEAR(*resolved.shaping->frequency_hz, 1.55264, 1e-5);   // the scene's comment
  Simulation run(scene.system, control, scene.simulation);
  ASSERT_EQ(run.controller()->shaper().size(), 3u);
  EXPECT_DOUBLE_EQ(run.controller()->shaper().back().t, 1 / *resolved.shaping->frequency_hz);
}

// A state belongs to its maneuver: a shaped run's digest is not the unshaped one's, nor another
// shaper's, so `flexsim run --from` refuses to continue one with the other.
TEST(ShapingSlew, TheShaperIsPartOfTheSystemDigest) {
  const Scene scene = slew_scene();
  const Model m = Model::build(scene.system);
  ControlDesc zv = *scene.control, zvd = *scene.control, slower = *scene.control;
  zv.shaping = shaper(ShaperType::ZV, 1.4, 0);
  zvd.shaping = shaper(ShaperType::ZVD, 1.4, 0);
  slower.shaping = shaper(ShaperType::ZV, 1.3, 0);
  const std::string plain = system_digest(m, scene.control);
  EXPECT_NE(system_digest(m, zv), plain);
  EXPECT_NE(system_digest(m, zv), system_digest(m, zvd));
  EXPECT_NE(system_digest(m, zv), system_digest(m, slower));
}

TEST(ShapingSlew, AutoWithoutAFlexibleModeIsRefused) {
  Scene scene = slew_scene();
  scene.system.units[0].modes = 0;
  const Model m = Model::build(scene.system);
  Plant open_loop(m);
  ControlDesc control = *scene.control;
  control.shaping = ShapingDesc{};
  try {
    resolve_shaping(open_loop, control);
    FAIL() << "auto on a rigid arm was accepted";
  } catch (const ControlError& e) {
    EXPECT_EQ(e.key, "control.shaping.mode");
  }
}

}   // namespace
}   // namespace flexsim
