// The sampled control loop (control_loop.hpp, docs/control.md): the zero-order hold, the delay
// against the closed form of a delayed double integrator, the noise's seed, the controller's own
// model, and the actuator limits.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "flexsim/json.hpp"
#include "flexsim/run.hpp"
#include "flexsim/scene.hpp"
#include "flexsim/vibration.hpp"
#include "text_run.hpp"

namespace flexsim {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// A one-unit ground arm without gravity, alpha_1 controlled from 10 deg to 0 (or along `desired`),
/// with the control keys `loop` and the unit keys `unit` added.
std::string arm(const std::string& loop, const std::string& target = "kp: 4, kv: 2",
                const std::string& unit = "", double t_end = 6, double output_dt = 0.05) {
  return "environment: {type: ground}\n"
         "units:\n"
         "  - slewing: {mass: 20, length: 2, EI: 1e4}\n"
         "    alpha: {initial_deg: 10, mode: actuated}\n" +
         unit +
         "control:\n" + loop +
         "  coordinates:\n"
         "    alpha_1: {desired_deg: 0, " + target + "}\n"
         "simulation: {t_end: " + std::to_string(t_end) + ", output_dt: " + std::to_string(output_dt) +
         ", integrator: dopri5, rtol: 1e-10}\n";
}

using LoopRun = TextRun;

LoopRun run(const std::string& text) { return run_text(text, "loop.yaml"); }

/// Column `name` of a run sampled at period h: expects it constant within every period
/// [t_k, t_k+1) and returns how often it changes at a period's start.
int held_changes(const LoopRun& r, const std::string& name, double h) {
  const std::vector<double> u = r.column(name), t = r.column("t");
  int changes = 0;
  for (std::size_t i = 1; i < u.size(); ++i) {
    const bool new_period = std::fabs(t[i] / h - std::round(t[i] / h)) < 1e-9;
    if (!new_period) EXPECT_EQ(u[i], u[i - 1]) << name << " at t = " << t[i];
    if (new_period && u[i] != u[i - 1]) ++changes;
  }
  return changes;
}

double max_abs_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::fabs(a[i] - b[i]));
  return d;
}

// Zero-order hold: with rows four times a sample period, the rows of one period [t_k, t_k+1)
// show one u; u changes from one period to the next.
TEST(ControlLoop, InputIsHeldWithinEverySamplePeriod) {
  const LoopRun r = run(arm("  sample_period: 0.2\n", "kp: 4, kv: 2", "", 4, 0.05));
  ASSERT_EQ(r.rows.size(), 81u);
  EXPECT_EQ(held_changes(r, "u_alpha_1", 0.2), 20);
  EXPECT_EQ(r.json["control"]["loop"]["samples"], 21);   // t = 0, 0.2, ..., 4
}

// The same on a spatial scene (the free arm of scenes/spatial/free_arm_control.yaml: pitch, roll,
// yaw and three joints), h = 1 ms, a row every 0.25 ms: every u_* column is held.
TEST(ControlLoop, InputIsHeldOnASpatialSceneToo) {
  std::ifstream in(std::string(FLEXSIM_SOURCE_DIR) + "/scenes/spatial/free_arm_control.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string at = "  settling_time: 4\n", sim = "simulation: {t_end: 40, output_dt: 0.1,";
  ASSERT_NE(text.find(at), std::string::npos);
  ASSERT_NE(text.find(sim), std::string::npos);
  text.replace(text.find(at), at.size(), at + "  sample_period: 0.001\n");
  text.replace(text.find(sim), sim.size(), "simulation: {t_end: 0.02, output_dt: 0.00025,");
  const LoopRun r = run(text);
  ASSERT_EQ(r.rows.size(), 81u);
  for (const char* c : {"u_pitch", "u_roll", "u_yaw", "u_alpha_1", "u_alpha_2", "u_alpha_3"}) held_changes(r, c, 0.001);
  EXPECT_EQ(r.json["control"]["loop"]["samples"], 21);
}

/// tests/scenes/shaping/slew.yaml (a one-mode ground arm, tracked at omega_c = 58 rad/s) with the
/// control keys `keys` added, run for t_end with rows every output_dt.
std::string slew(const std::string& keys, double t_end, double output_dt) {
  std::ifstream in(std::string(FLEXSIM_SOURCE_DIR) + "/tests/scenes/shaping/slew.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string at = "  settling_time: 0.1\n", sim = "simulation: {t_end: 8, output_dt: 0.01,";
  EXPECT_NE(text.find(at), std::string::npos);
  EXPECT_NE(text.find(sim), std::string::npos);
  text.replace(text.find(at), at.size(), at + keys);
  text.replace(text.find(sim), sim.size(),
               "simulation: {t_end: " + std::to_string(t_end) + ", output_dt: " + std::to_string(output_dt) + ",");
  return text;
}

// control.vibration in the sampled loop: the rate feedback is sampled and held with the
// controller's input (the loop holds their sum), h = 2 ms with rows every h/4: u_alpha_1 is the
// same in every row of a period, changes at each sample, and is not the sampled run's without
// the law (which it differs from by up to 4100 N m of 14600); run.json's loop holds both.
TEST(ControlLoop, VibrationPartIsHeldWithTheControllersInput) {
  const std::string law = "  vibration: {type: rate_feedback, gain: 4}\n", hold = "  sample_period: 0.002\n";
  const LoopRun r = run(slew(law + hold, 0.5, 0.0005)), plain = run(slew(hold, 0.5, 0.0005));
  ASSERT_EQ(r.rows.size(), 1001u);
  EXPECT_EQ(held_changes(r, "u_alpha_1", 0.002), 250);
  const std::vector<double> u = r.column("u_alpha_1");
  const std::vector<double> u_plain = plain.column("u_alpha_1");
  double largest = 0;
  for (double x : u_plain) largest = std::max(largest, std::fabs(x));
  EXPECT_GT(max_abs_difference(u, u_plain), 0.1 * largest);   // the law's part is in the held u
  EXPECT_EQ(r.json["control"]["loop"]["holds"], Json::array({"feedback_linearization", "rate_feedback"}));
  EXPECT_EQ(plain.json["control"]["loop"]["holds"], Json::array({"feedback_linearization"}));
  EXPECT_EQ(r.json["control"]["loop"]["samples"], 251);
}

// As h -> 0 the sampled loop with the rate feedback approaches the continuous one with it, to
// first order in h: the largest difference of tip_defl_1 over the slew's 3 s halves with h
// (4.24e-5, 2.16e-5, 1.09e-5 m at h = 4, 2, 1 ms), while the continuous run without the law is
// 0.117 m away (the residual vibration the law damps).
TEST(ControlLoop, SampledVibrationApproachesTheContinuousOneAsThePeriodShrinks) {
  const std::string law = "  vibration: {type: rate_feedback, gain: 4}\n";
  const LoopRun with = run(slew(law, 3, 0.01));
  const std::vector<double> continuous = with.column("tip_defl_1"), u = with.column("u_alpha_1");
  const double without = max_abs_difference(run(slew("", 3, 0.01)).column("tip_defl_1"), continuous);
  double u_peak = 0;
  for (double x : u) u_peak = std::max(u_peak, std::fabs(x));
  std::vector<double> e, eu;
  for (const char* h : {"0.004", "0.002", "0.001"}) {
    const LoopRun sampled = run(slew(law + "  sample_period: " + h + "\n", 3, 0.01));
    e.push_back(max_abs_difference(sampled.column("tip_defl_1"), continuous));
    eu.push_back(max_abs_difference(sampled.column("u_alpha_1"), u));   // both the whole input u_fl + v
  }
  EXPECT_LT(e[2], 1e-3 * without);
  EXPECT_LT(eu[2], 0.02 * u_peak);
  for (int i = 0; i < 2; ++i) {
    EXPECT_GT(e[i] / e[i + 1], 1.7) << e[i] << " " << e[i + 1];
    EXPECT_LT(e[i] / e[i + 1], 2.3) << e[i] << " " << e[i + 1];
    EXPECT_GT(eu[i] / eu[i + 1], 1.7) << eu[i] << " " << eu[i + 1];
    EXPECT_LT(eu[i] / eu[i + 1], 2.3) << eu[i] << " " << eu[i + 1];
  }
  std::printf("tip_defl_1 from the continuous loop: %.3g %.3g %.3g m at h = 4, 2, 1 ms; without the law %.3g m\n", e[0],
              e[1], e[2], without);
  std::printf("u_alpha_1 from the continuous loop's: %.4g %.4g %.4g N m (of %.4g)\n", eu[0], eu[1], eu[2], u_peak);
}

// The law is delayed with the controller's input: a continuous delay d = 2 ms (the state of
// t - d from the history) and the sampled loop's (h = d/16, 16 samples; its hold adds h/2, 3 %
// of d) give the same run within a tenth of what the delay itself moves tip_defl_1 from the
// undelayed law's run.
TEST(ControlLoop, VibrationPartIsDelayedWithTheControllersInput) {
  const std::string law = "  vibration: {type: rate_feedback, gain: 4}\n", delay = "  delay: 0.002\n";
  const std::vector<double> now = run(slew(law, 3, 0.01)).column("tip_defl_1");
  const std::vector<double> continuous = run(slew(law + delay, 3, 0.01)).column("tip_defl_1");
  const std::vector<double> sampled =
      run(slew(law + delay + "  sample_period: 0.000125\n", 3, 0.01)).column("tip_defl_1");
  const double by_delay = max_abs_difference(continuous, now), apart = max_abs_difference(sampled, continuous);
  EXPECT_LT(apart, 0.1 * by_delay);
  std::printf("tip_defl_1: the delay moves it %.3g m, the sampled delay from the continuous one %.3g m\n", by_delay,
              apart);
}

// The sampled loop's law is designed on the controller's own model (control.model), as the
// continuous loop's: the same gains as the continuous run with that model, and vibration.json's
// design_model says so.
TEST(ControlLoop, SampledVibrationIsDesignedOnTheControllersModel) {
  const std::string law = "  vibration: {type: rate_feedback, gain: 4}\n  model:\n    units[0].slewing.EI: 8e5\n";
  const Scene sampled = parse_scene(slew(law + "  sample_period: 0.002\n", 1, 0.01), "loop.yaml");
  const Scene continuous = parse_scene(slew(law, 1, 0.01), "loop.yaml");
  const Simulation a(sampled.system, sampled.control, sampled.simulation);
  const Simulation b(continuous.system, continuous.control, continuous.simulation);
  ASSERT_NE(a.vibration(), nullptr);
  ASSERT_NE(b.vibration(), nullptr);
  EXPECT_EQ(a.vibration()->json()["design_model"], "control.model");
  EXPECT_EQ((a.vibration()->gain() - b.vibration()->gain()).cwiseAbs().maxCoeff(), 0.0);
}

/// slew() with alpha_1's actuator limited at u_max (N m).
std::string limited(std::string text, const std::string& u_max) {
  const std::string at = "ramps: [[0, 1.0, 5]]}";
  EXPECT_NE(text.find(at), std::string::npos);
  return text.replace(text.find(at), at.size(), "ramps: [[0, 1.0, 5]], u_max: " + u_max + "}");
}

bool warns_of(const Json& run_json, const std::string& kind) {
  for (const Json& w : run_json["warnings"]) {
    if (w["kind"] == kind) return true;
  }
  return false;
}

// u_max limits the actuator's whole input, u = clip(u_fl + v): with the rate feedback (G = 4 s),
// whose v and the feedback linearization's u_fl oppose each other (|u_fl| up to 1.5e5 N m, their
// sum up to 1.46e4), a limit of 1e4 N m holds |u_alpha_1| <= 1e4 in every row, continuous and
// sampled, and the rows at the limit are the saturated ones run.json counts.  (Clipped before v
// was added, the sampled loop held up to 2.7e9 N m.)
TEST(ControlLoop, TheLimitClipsTheWholeInput) {
  const std::string law = "  vibration: {type: rate_feedback, gain: 4}\n";
  for (const std::string hold : {"", "  sample_period: 0.002\n"}) {
    const LoopRun r = run(limited(slew(law + hold, 3, 0.01), "1e4"));
    long at_limit = 0;
    for (double u : r.column("u_alpha_1")) {
      EXPECT_LE(std::fabs(u), 1e4) << hold;
      if (std::fabs(u) >= 1e4) ++at_limit;
    }
    EXPECT_GT(at_limit, 0) << hold;
    EXPECT_EQ(r.json["control"]["targets"][0]["saturated_rows"], at_limit) << hold;
    EXPECT_TRUE(warns_of(r.json, "saturation")) << hold;
    if (!hold.empty()) EXPECT_GT(r.json["control"]["loop"]["targets"][0]["samples_at_u_max"].get<long>(), 0);
  }
}

// A limit of 2e4 N m, above the sum's 1.46e4 and below the feedback linearization's own 1.5e5,
// never acts: the runs are those without a limit bit for bit, continuous and sampled, with no
// saturated row and no saturation warning.
TEST(ControlLoop, ALimitTheWholeInputNeverReachesChangesNothing) {
  const std::string law = "  vibration: {type: rate_feedback, gain: 4}\n";
  for (const std::string hold : {"", "  sample_period: 0.002\n"}) {
    const LoopRun free = run(slew(law + hold, 3, 0.01)), r = run(limited(slew(law + hold, 3, 0.01), "2e4"));
    EXPECT_TRUE(same_bits(r, free)) << hold;
    EXPECT_EQ(r.json["control"]["targets"][0]["saturated_rows"], 0) << hold;
    EXPECT_FALSE(warns_of(r.json, "saturation")) << hold;
  }
}

// As h -> 0 the sampled run approaches the continuous one, to first order in h (the hold lags
// the continuous input by h/2 on average): halving h halves the largest difference of alpha.
TEST(ControlLoop, SampledRunApproachesTheContinuousOneAsThePeriodShrinks) {
  const LoopRun continuous = run(arm("", "settling_time: 3"));
  std::vector<double> e;
  for (const char* h : {"0.04", "0.02", "0.01"}) {
    const LoopRun sampled = run(arm(std::string("  sample_period: ") + h + "\n", "settling_time: 3"));
    e.push_back(max_abs_difference(sampled.column("alpha_deg_1"), continuous.column("alpha_deg_1")));
  }
  EXPECT_LT(e[2], 0.01 * 10);   // 1 % of the 10 deg step at h = 0.01 s
  for (int i = 0; i < 2; ++i) {
    EXPECT_GT(e[i] / e[i + 1], 1.7) << e[i] << " " << e[i + 1];
    EXPECT_LT(e[i] / e[i + 1], 2.3) << e[i] << " " << e[i + 1];
  }
}

/// The delay at which s^2 + (K_v s + K_p) e^{-s d} = 0 first has a root s = i omega:
/// omega^4 = K_p^2 + K_v^2 omega^2 (the moduli) and omega d = arg(K_p + i K_v omega) (the phases).
double critical_delay(double kp, double kv) {
  const double omega = std::sqrt((kv * kv + std::sqrt(kv * kv * kv * kv + 4 * kp * kp)) / 2);
  return std::atan2(kv * omega, kp) / omega;
}

/// The largest |err| in [t0, t1] of a run.
double peak_error(const LoopRun& r, double t0, double t1) {
  const std::vector<double> t = r.column("t"), err = r.column("err_alpha_deg_1");
  double m = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] >= t0 && t[i] <= t1) m = std::max(m, std::fabs(err[i]));
  }
  return m;
}

// The rigid ground arm without gravity under the feedback linearization is an exact double
// integrator: with the measurement of t - d the loop is s^2 + (K_v s + K_p) e^{-s d} = 0, stable
// below the critical delay and unstable above it.  At 0.9 and 1.1 of it (h = d*/200: the hold's
// h/2 is 0.25 % more delay) the error's envelope shrinks and grows.
TEST(ControlLoop, DelayDestabilizesWhereTheLinearAnalysisSays) {
  const double kp = 4, kv = 2, d_star = critical_delay(kp, kv), h = d_star / 200;
  EXPECT_NEAR(d_star, 0.3556, 1e-4);   // omega = 2.544 rad/s
  const double period = 2 * kPi / std::sqrt((kv * kv + std::sqrt(kv * kv * kv * kv + 4 * kp * kp)) / 2);
  for (const int m : {180, 220}) {
    char loop[128];
    std::snprintf(loop, sizeof loop, "  sample_period: %.17g\n  delay: %.17g\n", h, m * h);
    const LoopRun r = run(arm(loop, "kp: 4, kv: 2", "", 40, 0.01));
    const double early = peak_error(r, 5, 5 + period), late = peak_error(r, 40 - period, 40);
    if (m < 200) {
      EXPECT_LT(late, 0.5 * early) << "d = 0.9 d*: " << early << " -> " << late;
    } else {
      EXPECT_GT(late, 2 * early) << "d = 1.1 d*: " << early << " -> " << late;
    }
  }
}

// The same without sampling: the state of t - d from the history of the run's states every d/4
// (cubic Hermite between them; steps of at most d/4), at 0.9 and 1.1 of the critical delay.
TEST(ControlLoop, ContinuousDelayDestabilizesWhereTheLinearAnalysisSays) {
  const double d_star = critical_delay(4, 2);
  const double period = 2 * kPi / 2.5440;
  for (const double f : {0.9, 1.1}) {
    char loop[64];
    std::snprintf(loop, sizeof loop, "  delay: %.17g\n", f * d_star);
    const LoopRun r = run(arm(loop, "kp: 4, kv: 2", "", 40, 0.01));
    const double early = peak_error(r, 5, 5 + period), late = peak_error(r, 40 - period, 40);
    if (f < 1) {
      EXPECT_LT(late, 0.5 * early) << "d = 0.9 d*: " << early << " -> " << late;
    } else {
      EXPECT_GT(late, 2 * early) << "d = 1.1 d*: " << early << " -> " << late;
    }
    EXPECT_EQ(r.json["max_step"], f * d_star / 4);
    EXPECT_GT(r.json["control"]["loop"]["delay_history"]["nodes"].get<long>(), 40 / (f * d_star / 4));
  }
}

// The same seed: the same run, bit for bit; another seed: another run; and the noise is there.
TEST(ControlLoop, NoiseIsReproducibleFromItsSeed) {
  const auto noisy = [](int seed) {
    return run(arm("  sample_period: 0.01\n  noise: {seed: " + std::to_string(seed) + ", angle_deg: 0.1, rate_deg: 0.5}\n"));
  };
  const LoopRun a = noisy(7), b = noisy(7), c = noisy(8), quiet = run(arm("  sample_period: 0.01\n"));
  EXPECT_TRUE(same_bits(a, b));
  EXPECT_FALSE(same_bits(a, c));
  const double d = max_abs_difference(a.column("u_alpha_1"), quiet.column("u_alpha_1"));
  // u = I (K_p dq + K_v dq'): of the order of I (4 * 0.1 deg + 2 * 0.5 deg/s), I = m L^2 / 3
  EXPECT_GT(d, 0.1 * (20 * 4.0 / 3) * (4 * 0.1 + 2 * 0.5) * kPi / 180);
}

// The controller's own model: a heavier link changes the run; no change, or a change to the
// scene's own value, is the run without it, bit for bit (the continuous loop).
TEST(ControlLoop, ModelMismatchChangesTheRunAndNoMismatchIsTheSceneRun) {
  const LoopRun plain = run(arm("", "settling_time: 2"));
  EXPECT_TRUE(same_bits(run(arm("  model: {}\n", "settling_time: 2")), plain));
  EXPECT_TRUE(same_bits(run(arm("  model:\n    units[0].slewing.mass: 20\n", "settling_time: 2")), plain));
  const LoopRun heavier = run(arm("  model:\n    units[0].slewing.mass: 30\n", "settling_time: 2"));
  // the controller's inputs are 1.5 times the exact ones at the same state
  EXPECT_GT(max_abs_difference(heavier.column("alpha_deg_1"), plain.column("alpha_deg_1")), 0.01);
  EXPECT_EQ(heavier.json["control"]["loop"]["model_changed"], true);
}

// |u| <= u_max and |u_k - u_k-1| <= rate_max h at every sample (a row at every sample), both
// reached, and run.json counts the samples at each limit.
TEST(ControlLoop, LimitsAreNeverExceeded) {
  const double h = 0.02, u_max = 3, rate_max = 20;
  const LoopRun r = run(arm("  sample_period: 0.02\n", "kp: 16, kv: 8, u_max: 3, rate_max: 20", "", 6, h));
  const std::vector<double> u = r.column("u_alpha_1");
  double largest = 0, fastest = std::fabs(u[0]) / h;   // u_-1 = 0
  for (std::size_t i = 0; i < u.size(); ++i) {
    largest = std::max(largest, std::fabs(u[i]));
    if (i > 0) fastest = std::max(fastest, std::fabs(u[i] - u[i - 1]) / h);
  }
  EXPECT_LE(largest, u_max);
  EXPECT_LE(fastest, rate_max * (1 + 1e-12));   // (u_k-1 + rate_max h) - u_k-1: a rounding of u
  EXPECT_EQ(largest, u_max);
  EXPECT_GT(fastest, rate_max * (1 - 1e-9));
  const Json& t = r.json["control"]["loop"]["targets"][0];
  EXPECT_GT(t["samples_at_u_max"].get<long>(), 0);
  EXPECT_GT(t["samples_at_rate_max"].get<long>(), 0);
  EXPECT_GT(r.json["control"]["targets"][0]["saturated_rows"].get<long>(), 0);   // of the held u
}

// A description made without a scene file meets the scene's rules (check_loop) when the run is
// built: a delay of 1.5 samples, a negative sigma, rate_max without sampling, a controller model
// with other coordinates.
TEST(ControlLoop, ADescriptionMadeInCodeMeetsTheScenesRules) {
  const Scene s = parse_scene(arm("  sample_period: 0.01\n"), "loop.yaml");
  const auto refused = [&](const ControlLoopDesc& loop, const std::string& key) {
    ControlDesc c = *s.control;
    c.loop = loop;
    try {
      Simulation sim(s.system, c, s.simulation);
      ADD_FAILURE() << "built, expected a refusal at " << key;
    } catch (const ControlError& e) {
      EXPECT_EQ(e.key, key) << e.what();
    }
  };
  ControlLoopDesc delay = s.control->loop, noise = delay, rate = delay;
  delay.delay = 0.015;
  noise.noise = MeasurementNoise{1, -0.1, 0, 0, 0};
  rate.sample_period = 0;
  rate.rate_max = {5};
  refused(delay, "control.delay");
  refused(noise, "control.noise.angle_deg");
  refused(rate, "control.coordinates.alpha_1.rate_max");
  ControlLoopDesc model = s.control->loop;   // a controller model with a modal coordinate more
  model.model = s.system;
  model.model->units[0].modes = 1;
  refused(model, "control.model");
}

// A state file holds neither the loop's held inputs, delayed measurements, noise and history nor
// the controller's model: a run with sample_period, delay or model is not continued from it.
TEST(ControlLoop, ARunWithTheLoopIsNotContinuedFromItsState) {
  for (const char* loop : {"  sample_period: 0.01\n", "  delay: 0.1\n", "  model:\n    units[0].slewing.mass: 30\n"}) {
    const Scene s = parse_scene(arm(loop, "settling_time: 2"), "loop.yaml");
    Simulation first(s.system, s.control, s.simulation);
    first.advance(1);
    Simulation second(s.system, s.control, s.simulation);
    try {
      second.resume(first.run_state());
      ADD_FAILURE() << "resumed with " << loop;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("control loop"), std::string::npos) << e.what();
    }
  }
}

}   // namespace
}   // namespace flexsim
