// The validity guards (validity.hpp) and the error estimate (error_estimate.hpp): each check on a
// scene that triggers it and on one that does not, its numbers against closed forms or an
// independent computation, and the estimate against the true error of a run; exp-adams' local
// error estimate (exponential_adams.hpp) against the true error of one step of case 1, and what
// it does to a run.
#include "flexsim/validity.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "flexsim/error_estimate.hpp"
#include "flexsim/exponential_adams.hpp"
#include "flexsim/json.hpp"
#include "flexsim/modes.hpp"
#include "flexsim/run.hpp"
#include "flexsim/scene.hpp"

namespace {

namespace fs = std::filesystem;
using namespace flexsim;
using Json = nlohmann::ordered_json;

constexpr double kPi = 3.14159265358979323846;
constexpr double kLambda1 = 1.8751040687119611;   // cos λ cosh λ = -1

Scene scene_file(const std::string& file) {
  return load_scene((fs::path(FLEXSIM_SOURCE_DIR) / "scenes" / file).string());
}

/// A ground scene of one telescopic 200 + 200 kg, 7.5 + 7.5 m unit (EI 5.5e5), rigid joint, alpha
/// locked or slewed by `alpha`, at length l, with `extra` appended to the unit's map.
Scene ground_unit(double l, const std::string& alpha, const std::string& extra = "", double t_end = 1, double dt = 0.01,
                  int modes = 1) {
  const std::string text =
      "name: unit\nenvironment: {type: ground, gravity: none}\nunits:\n"
      "  - joint: {mass: 20, rotor_inertia: 10, stiffness: rigid}\n"
      "    slewing: {mass: 200, length: 7.5, EI: 5.5e5}\n"
      "    deployable: {mass: 200, length: 7.5, EI: 5.5e5}\n"
      "    modes: " +
      std::to_string(modes) + "\n    alpha: " + alpha + "\n    length: {initial: " + std::to_string(l) +
      ", mode: locked}\n" + extra + "simulation: {t_end: " + std::to_string(t_end) +
      ", output_dt: " + std::to_string(dt) + ", integrator: bdf, rtol: 1e-10}\n";
  return parse_scene(text);
}

double first_frequency_at_start(const SystemDesc& d, int body) {
  const Model m = Model::build(d);
  Plant p(m);
  const std::vector<double> y = p.initial_state();
  p.energy(0, y.data());   // the kinematics into the workspace
  return first_bending_frequency(m, p.workspace(), body);
}

/// The warning of a kind in ws (a list that outlives the pointer), or nullptr.
const Warning* find(const std::vector<Warning>& ws, const std::string& kind) {
  for (const Warning& w : ws) {
    if (w.kind == kind) return &w;
  }
  return nullptr;
}

// ---- omega_1 ----------------------------------------------------------------------------------

TEST(FirstBendingFrequency, ClosedFormsOfTheUniformCantileverAndTheFreeFreePlatform) {
  // Each from the model's own modal mass and stiffness of a uniform beam, whose mode shapes are
  // the closed forms': what is left is round-off (measured 2.2e-16 to 4.4e-16; bound 1e-14, 50 eps).
  // 15 m: the two segments end to end, a uniform cantilever: lambda_1^2 sqrt(EI / (rho l^4))
  const double rho = 200 / 7.5, EI = 5.5e5;
  const double w15 = kLambda1 * kLambda1 * std::sqrt(EI / (rho * std::pow(15.0, 4)));
  EXPECT_NEAR(first_frequency_at_start(ground_unit(15, "{initial_deg: 0, mode: locked}").system, 0) / w15, 1, 1e-14);
  EXPECT_NEAR(w15, 2.2443, 1e-4);   // docs/stress.md
  // the 7.5 m fixed-length cantilever (MODEL.md §8: 8.977 rad/s)
  const double w75 = kLambda1 * kLambda1 * std::sqrt(EI / (rho * std::pow(7.5, 4)));
  EXPECT_NEAR(first_frequency_at_start(scene_file("cantilever.yaml").system, 0) / w75, 1, 1e-14);
  EXPECT_NEAR(w75, 8.977, 5e-4);   // MODEL.md §8
  // the platform's first free-free mode, lambda = 4.730040745 (MODEL.md §8: 1.1523 rad/s)
  const double lp = 4.730040744862704;
  const double wp = lp * lp * std::sqrt(5.5e8 / (120000.0 / 120 * std::pow(120.0, 4)));
  EXPECT_NEAR(first_frequency_at_start(scene_file("case1.yaml").system, 0) / wp, 1, 1e-14);
}

// With overlapping segments, a payload (and its inertia) and several modes: the clamped unit's
// lowest mode from the linearized dynamics of the whole run (natural_modes, finite differences of
// the forward dynamics), a path that shares only the kernels with first_bending_frequency.
TEST(FirstBendingFrequency, EqualsTheLowestModeOfTheLinearizedClampedUnit) {
  for (int modes : {1, 3}) {
    for (double l : {7.5, 10.0, 13.0}) {
      const Scene s =
          ground_unit(l, "{initial_deg: 0, mode: locked}", "    payload: {mass: 400, inertia: 50}\n", 1, 0.01, modes);
      const Model m = Model::build(s.system);
      Plant p(m);
      const double w = natural_frequencies(p).front();
      // the linearization's differences are O(h^4) with one Richardson step: 1e-9 measured on the cantilever
      EXPECT_NEAR(first_frequency_at_start(s.system, 0) / w, 1, 1e-8) << "modes " << modes << " l " << l;
    }
  }
}

// The reasons validity.hpp gives for its bounds, by Gauss-Legendre quadrature over the uniform
// cantilever's first mode phi (normalized to 1 at the tip, on [0, 1], rho = l = 1): the
// Southwell coefficient kappa = int N phi'^2 / int phi^2 with the centrifugal tension
// N = int_x^1 xi dxi = (1 - x^2)/2 (1.193), and the tip's foreshortening 1/2 int phi'^2 (0.58).
TEST(ValidityBounds, TheStatedReasonsHold) {
  const double L = kLambda1, sg = (std::cosh(L) + std::cos(L)) / (std::sinh(L) + std::sin(L));
  const auto phi = [&](double x) {
    return std::cosh(L * x) - std::cos(L * x) - sg * (std::sinh(L * x) - std::sin(L * x));
  };
  const auto dphi = [&](double x) {
    return L * (std::sinh(L * x) + std::sin(L * x) - sg * (std::cosh(L * x) - std::cos(L * x)));
  };
  // 10-point Gauss-Legendre on [0, 1], applied on 8 panels (the integrands are smooth: exact to 1e-15)
  const double xg[5] = {0.1488743389816312, 0.4333953941292472, 0.6794095682990244, 0.8650633666889845,
                        0.9739065285171717};
  const double wg[5] = {0.2955242247147529, 0.2692667193099963, 0.2190863625159820, 0.1494513491505806,
                        0.0666713443086881};
  double m = 0, g = 0, c = 0;
  const double n1 = phi(1);
  for (int p = 0; p < 8; ++p) {
    for (int i = 0; i < 5; ++i) {
      for (double sgn : {-1.0, 1.0}) {
        const double x = (p + 0.5 + 0.5 * sgn * xg[i]) / 8, w = wg[i] / 16;
        m += w * std::pow(phi(x) / n1, 2);
        g += w * 0.5 * (1 - x * x) * std::pow(dphi(x) / n1, 2);
        c += w * 0.5 * std::pow(dphi(x) / n1, 2);
      }
    }
  }
  EXPECT_NEAR(m, 0.25, 1e-13);   // the modal mass of the tip-normalized mode: a check of the rule
  EXPECT_NEAR(g / m, 1.1933, 1e-4);   // kappa: 0.3^2 kappa = 10.7 % of omega_1^2 at the spin bound
  EXPECT_NEAR(c, 0.5810, 1e-4);   // c = 0.581 e^2 / l
  const double slope_ratio = dphi(1) / n1;   // v'(l) = 1.3765 e / l
  EXPECT_NEAR(c * 0.1 / slope_ratio, 0.042, 5e-4);   // at |v'| = 0.1: c / e = 4.2 %
  EXPECT_NEAR(c * 0.1, 0.058, 5e-4);   // at e = 0.1 l: 5.8 %
  EXPECT_NEAR(std::pow(1 + 0.01, 1.5) - 1, 0.015, 1e-4);
}

// ---- spin -------------------------------------------------------------------------------------

// A full slew in T s by one sine ramp peaks at the rate 2 (2 pi) / T at T/2 (an output time).
double peak_ratio(double T) {
  const double w15 = kLambda1 * kLambda1 * std::sqrt(5.5e5 / (200 / 7.5 * std::pow(15.0, 4)));
  return 4 * kPi / T / w15;
}

std::vector<Warning> run_warnings(const Scene& s) {
  Simulation run(s.system, s.control, s.simulation);
  EXPECT_EQ(run.run_to_end(), RunStatus::Completed);
  return run.warnings();
}

TEST(SpinCheck, WarnsAboveThreeTenthsOfTheBendingFrequencyAndNotBelow) {
  // T = 17.5 s: peak 0.32 omega_1; T = 20 s: 0.28 omega_1
  for (double T : {17.5, 20.0}) {
    const std::string alpha = "{initial_deg: 0, mode: ramps, ramps: [[0, " + std::to_string(T) + ", 360]]}";
    Scene s = ground_unit(15, alpha, "", T, 0.25);
    Simulation run(s.system, s.control, s.simulation);
    ASSERT_EQ(run.run_to_end(), RunStatus::Completed);
    const std::vector<Warning> ws = run.warnings();
    const Warning* w = find(ws, "spin");
    if (peak_ratio(T) > 0.3) {
      ASSERT_NE(w, nullptr) << "T = " << T;
      EXPECT_NEAR(w->worst / peak_ratio(T), 1, 1e-12);
      EXPECT_EQ(w->worst_t, T / 2);
      EXPECT_EQ(w->subject, "unit_1");
      // the rate (4 pi / T) sin^2 (pi t / T) exceeds 0.3 omega_1 on an interval about T/2
      const double half = std::asin(std::sqrt(0.3 / peak_ratio(T))) * T / kPi;
      EXPECT_NEAR(w->duration, T - 2 * half, 2 * 0.25);   // sampled at the 0.25 s rows
    } else {
      EXPECT_EQ(w, nullptr) << "T = " << T;
    }
  }
}

TEST(SpinCheck, TheStressScenes) {
  // fast_slew_3s (tip at 1.3 km) warns of the spin, the slope and the deflection; slew_30s does not
  const std::vector<Warning> fast = run_warnings(scene_file("stress/fast_slew_3s.yaml"));
  for (const char* k : {"spin", "slope", "deflection"}) EXPECT_NE(find(fast, k), nullptr) << k;
  EXPECT_NEAR(find(fast, "spin")->worst / peak_ratio(3), 1, 1e-12);
  EXPECT_TRUE(run_warnings(scene_file("stress/slew_30s.yaml")).empty());
}

TEST(SpinCheck, SkipsAStiffenedMember) {
  // the spin-up beam reaches 1.6 omega_1.  Stiffened (the scene): no spin warning, and none
  // other (its tip dips to 5.7 % of the length, slope 0.08 rad: inside both bounds).  The same
  // scene unstiffened warns of the spin before its tip runs away.
  Scene s = scene_file("spinup_beam.yaml");
  Simulation stiff(s.system, s.control, s.simulation);
  ASSERT_EQ(stiff.run_to_end(), RunStatus::Completed);
  EXPECT_TRUE(stiff.warnings().empty());
  s.system.units[0].slewing.stiffening = 0;
  s.simulation.t_end = 12;   // before the unstiffened tip runs away
  Simulation plain(s.system, s.control, s.simulation);
  ASSERT_EQ(plain.run_to_end(), RunStatus::Completed);
  EXPECT_NE(find(plain.warnings(), "spin"), nullptr);
}

// ---- slope and deflection -----------------------------------------------------------------------

// The first clamped-free mode at rest, deflected by delta at the tip of the 15 m unit: the slope at
// the tip is delta phi'(1) / l (closed form), the deflection delta / l; free vibration keeps both at
// or below their initial values.
TEST(SlopeAndDeflectionChecks, TheirValuesAgainstTheClampedFreeModeAndTheirBounds) {
  const double L = kLambda1, sg = (std::cosh(L) + std::cos(L)) / (std::sinh(L) + std::sin(L));
  const double phi1 = std::cosh(L) - std::cos(L) - sg * (std::sinh(L) - std::sin(L));
  const double dphi1 = L * (std::sinh(L) + std::sin(L) - sg * (std::cosh(L) - std::cos(L)));
  for (double delta : {1.0, 1.4, 1.6}) {
    const Scene s = ground_unit(15, "{initial_deg: 0, mode: locked}",
                                "    deflection: {initial: [" + std::to_string(delta) + "]}\n", 1, 0.01);
    Simulation run(s.system, s.control, s.simulation);
    ASSERT_EQ(run.run_to_end(), RunStatus::Completed);
    const std::vector<Warning> ws = run.warnings();
    const double slope = delta * dphi1 / phi1 / 15, defl = delta / 15;
    const Warning* ws_slope = find(ws, "slope");
    const Warning* ws_defl = find(ws, "deflection");
    EXPECT_EQ(ws_slope != nullptr, slope > 0.1) << delta;   // 0.092, 0.128, 0.147
    EXPECT_EQ(ws_defl != nullptr, defl > 0.1) << delta;   // 0.067, 0.093, 0.107
    if (ws_slope) {
      EXPECT_EQ(ws_slope->first_t, 0);
      EXPECT_NEAR(ws_slope->worst / slope, 1, 1e-9);
    }
    if (ws_defl) EXPECT_NEAR(ws_defl->worst / defl, 1, 1e-9);
  }
}

// ---- control bandwidth and saturation ---------------------------------------------------------

/// Fig. 8 with a given settling time and, optionally, a limit on length_1's force.
Scene fig8(double settling_time, double t_end, const std::string& u_max = "") {
  Scene s = scene_file("fig8.yaml");
  s.control->settling_time = settling_time;
  if (!u_max.empty()) {
    for (ControlTarget& t : s.control->targets) {
      if (t.coordinate == "length_1") t.u_max = std::stod(u_max);
    }
  }
  s.simulation.t_end = t_end;
  return s;
}

TEST(ControlBandwidthCheck, Fig8WarnsAndASlowerControllerDoesNot) {
  // omega_f at t = 0: the lowest flexible mode of Fig. 8 with its three controlled coordinates
  // locked where they start, from a scene file written for it (the map of the current state
  // to a locked scene is the check's own; this is the scene parser's)
  Scene locked = scene_file("fig8.yaml");
  locked.system.platform->pitch.mode = CoordMode::Locked;
  locked.system.units[0].alpha.mode = CoordMode::Locked;
  locked.system.units[0].length.mode = CoordMode::Locked;
  const Model m = Model::build(locked.system);
  Plant p(m);
  double omega_f = INFINITY;
  for (const NaturalMode& mode : natural_modes(p)) {
    const std::string role = coordinate_role(m, mode.dominant[0].first);
    if (role != "orbit radius" && role != "orbit angle" && role != "libration") omega_f = std::min(omega_f, mode.omega);
  }
  const double omega_c = 5.8335 / 22.22;   // critically damped gains: the double pole at omega
  // the joint mode: sqrt(K / I) with the unit's inertia about its root at l = 10 m,
  // I = 200 7.5^2 / 3 + (200 / 7.5)(10^3 - 2.5^3) / 3 = 12500 kg m^2: 0.894 rad/s (the platform's
  // coupling moves it a little)
  EXPECT_NEAR(omega_f, std::sqrt(1e4 / 12500.0), 0.03);
  const Scene s = fig8(22.22, 10);
  Simulation run(s.system, s.control, s.simulation);
  run.advance(0);   // the first row: the check's first evaluation
  for (const Warning& c : run.validity().checks()) {
    if (c.kind == "control_bandwidth") EXPECT_NEAR(c.extreme / (omega_f / omega_c), 1, 1e-9);
  }
  ASSERT_EQ(run.run_to_end(), RunStatus::Completed);
  const std::vector<Warning> ws = run.warnings();
  const Warning* w = find(ws, "control_bandwidth");
  ASSERT_NE(w, nullptr);
  EXPECT_EQ(w->first_t, 0);
  EXPECT_NEAR(w->duration, 10, 1e-12);   // it holds at every evaluation, the first at t = 0
  // the deployment to 12 m lowers omega_f afterwards
  EXPECT_LE(w->worst, omega_f / omega_c * (1 + 1e-9));
  // 100 s settling: omega_c = 0.058 rad/s, more than 5 below every flexible mode
  const Scene slow = fig8(100, 10);
  EXPECT_EQ(find(run_warnings(slow), "control_bandwidth"), nullptr);
}

TEST(SaturationCheck, DurationAndShareFromTheRowsOfTheClippedInput) {
  const Scene s = fig8(22.22, 20, "20");   // the demand peaks at 27.5 N at t = 0
  Simulation run(s.system, s.control, s.simulation);
  ASSERT_EQ(run.run_to_end(), RunStatus::Completed);
  const std::vector<Warning> ws = run.warnings();
  const Warning* w = find(ws, "saturation");
  ASSERT_NE(w, nullptr);
  EXPECT_EQ(w->subject, "length_1");
  // from the CSV column u_length_1: the output intervals ending at a row where |u| = u_max
  const std::vector<std::string>& cols = run.columns();
  const int iu = static_cast<int>(std::find(cols.begin(), cols.end(), "u_length_1") - cols.begin());
  double duration = 0, first = -1;
  long rows = 0;
  for (std::size_t k = 0; k < run.rows().size(); ++k) {
    if (std::fabs(run.rows()[k][iu]) == 20) {
      if (first < 0) first = run.rows()[k][0];
      if (k > 0) duration += run.rows()[k][0] - run.rows()[k - 1][0];
      ++rows;
    }
  }
  ASSERT_GT(rows, 1);
  EXPECT_EQ(w->rows, rows);
  EXPECT_EQ(w->first_t, first);
  EXPECT_NEAR(w->duration, duration, 1e-9);
  EXPECT_GT(w->worst, 1);
  EXPECT_EQ(w->rows, run.controller()->saturated_count(2));
  int in_run_json = 0;   // run.json's entry: the share of the run's 20 s
  const Json run_json = Json::parse(run.run_json({"fig8", ""}));
  for (const Json& entry : run_json["warnings"]) {
    if (entry["kind"] != "saturation") continue;
    ++in_run_json;
    EXPECT_EQ(entry["share"].get<double>(), duration / 20);
  }
  EXPECT_EQ(in_run_json, 1);
  // a limit far above the demand: no warning
  EXPECT_EQ(find(run_warnings(fig8(22.22, 20, "1e9")), "saturation"), nullptr);
}

// A run continued from its state keeps the records: the warnings of one run.
// Issue 23: a free angle that leaves its limits_deg is a warning with its time.  A rigid unit
// in no field turns at its initial rate: alpha = 10 deg/s t passes 44 deg at t = 4.4 s.
TEST(LimitsCheck, AFreeAngleBeyondItsLimitsWarnsFromTheFirstRowPastThem) {
  const auto scene = [](int hi) {
    return parse_scene(
        "environment: {type: ground, gravity: none}\nunits:\n"
        "  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}\n"
        "    alpha: {mode: free, rate_deg: 10, limits_deg: [-90, " +
        std::to_string(hi) +
        "]}\n"
        "simulation: {t_end: 6, output_dt: 0.25, integrator: bdf, rtol: 1e-10}\n");
  };
  const std::vector<Warning> ws = run_warnings(scene(44));
  const Warning* w = find(ws, "limits");
  ASSERT_NE(w, nullptr);
  EXPECT_EQ(w->subject, "alpha_1");
  EXPECT_EQ(w->first_t, 4.5);   // the first row past 4.4 s
  EXPECT_EQ(w->worst_t, 6);
  EXPECT_NEAR(w->worst, 60 - 44, 1e-6);   // degrees beyond
  EXPECT_NEAR(w->duration, 7 * 0.25, 1e-12);   // the intervals ending at the rows 4.5 .. 6 s
  EXPECT_EQ(find(run_warnings(scene(61)), "limits"), nullptr);   // it reaches 60 deg
}

// Issue 23: a slew drove the end effector through the platform without a word.  A rigid 7.5 m
// unit at the platform's centre, slewed from 90 deg by a sine ramp over 10 s: by 100 deg it
// passes through the platform when alpha = 180 deg, where the ramp's share
// tau - sin(2 pi tau) / (2 pi) is 0.9; by 89 deg it stops 7.5 sin(1 deg) = 0.131 m short.
TEST(ContactCheck, ASlewThroughThePlatformWarnsAndANarrowMissDoesNot) {
  const auto scene = [](double delta) {
    return parse_scene(
        "platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 0}\nunits:\n"
        "  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}\n"
        "    alpha: {initial_deg: 90, mode: ramps, ramps: [[0, 10, " +
        std::to_string(delta) +
        "]]}\n"
        "simulation: {t_end: 12, output_dt: 0.1, integrator: bdf, rtol: 1e-10}\n");
  };
  // through by more than the touch, 1e-3 of the platform's 120 m: alpha = 180 deg + asin(0.12 / 7.5)
  const double touch = ContactWatch::kTouch * 120,
               through = (kPi + std::asin(touch / 7.5) - kPi / 2) / (100 * kPi / 180);
  double lo = 0, hi = 1;   // tau of the crossing, by bisection
  for (int i = 0; i < 100; ++i) {
    const double tau = 0.5 * (lo + hi);
    (tau - std::sin(2 * kPi * tau) / (2 * kPi) < through ? lo : hi) = tau;
  }
  const double t_cross = 10 * hi;
  const std::vector<Warning> ws = run_warnings(scene(100));
  const Warning* w = find(ws, "contact");
  ASSERT_NE(w, nullptr);
  EXPECT_EQ(w->subject, "platform+unit_1");
  EXPECT_GT(w->first_t, t_cross);
  EXPECT_LE(w->first_t, t_cross + 0.1 + 1e-9);   // the first row past the crossing
  EXPECT_NEAR(w->worst, -7.5 * std::sin(10 * kPi / 180), 1e-6);   // through it by the tip's depth
  EXPECT_GE(w->worst_t, 10);
  EXPECT_NEAR(w->duration, std::round((12 - w->first_t) / 0.1 + 1) * 0.1, 1e-9);
  // the narrow miss: no warning, and the record says how close it came
  const Scene miss = scene(89);
  Simulation run(miss.system, miss.control, miss.simulation);
  ASSERT_EQ(run.run_to_end(), RunStatus::Completed);
  EXPECT_EQ(find(run.warnings(), "contact"), nullptr);
  for (const Warning& c : run.validity().checks()) {
    if (c.kind == "contact") EXPECT_NEAR(c.extreme, 7.5 * std::sin(kPi / 180), 1e-6);
  }
  // nothing to watch on a ground arm of one or two units: no check at all
  const Scene ground = ground_unit(15, "{initial_deg: 0, mode: locked}");
  const Model m = Model::build(ground.system);
  const ValidityGuards g(m, nullptr, 1, 0.1);
  for (const Warning& c : g.checks()) EXPECT_NE(c.kind, "contact");
}

// Members apart: unit 2 (10 m) on the tip of unit 1 (7.5 m, upright on the platform) folds back by
// alpha_2; its tip is 7.5 + 10 cos(alpha_2) above the platform, through it past 138.59 deg, and
// by more than the touch (0.12 m) past acos(-0.762).  (The polylines' depth is the least an end
// of their crossing segments must move to uncross them: near the crossing, the tip's.)
TEST(ContactCheck, ALinkFoldedBackThroughThePlatformWarnsAndANarrowMissDoesNot) {
  const auto scene = [](double delta) {
    return parse_scene(
        "platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 0}\nunits:\n"
        "  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}\n    alpha: {initial_deg: 90}\n"
        "  - slewing: {mass: 100, length: 10, EI: 5.5e5}\n"
        "    alpha: {mode: ramps, ramps: [[0, 10, " +
        std::to_string(delta) +
        "]]}\n"
        "simulation: {t_end: 11, output_dt: 0.1, integrator: bdf, rtol: 1e-10}\n");
  };
  const double crossing =
      std::acos(-(7.5 + ContactWatch::kTouch * 120) / 10);   // alpha_2 (rad): the tip 0.12 m through
  double lo = 0, hi = 1;
  for (int i = 0; i < 100; ++i) {
    const double tau = 0.5 * (lo + hi);
    ((160 * kPi / 180) * (tau - std::sin(2 * kPi * tau) / (2 * kPi)) < crossing ? lo : hi) = tau;
  }
  const std::vector<Warning> ws = run_warnings(scene(160));
  const Warning* w = find(ws, "contact");
  ASSERT_NE(w, nullptr);
  EXPECT_EQ(w->subject, "platform+slewing_2");
  // through by at most the tip's 1.90 m (the least an end must move: here the platform's point at x = 0)
  EXPECT_LT(w->worst, -ContactWatch::kTouch * 120);
  EXPECT_GE(w->worst, 7.5 + 10 * std::cos(160 * kPi / 180) - 1e-9);
  EXPECT_GT(w->first_t, 10 * hi);
  EXPECT_LE(w->first_t, 10 * hi + 0.1 + 1e-9);
  const Scene miss = scene(138);
  Simulation run(miss.system, miss.control, miss.simulation);
  ASSERT_EQ(run.run_to_end(), RunStatus::Completed);
  EXPECT_EQ(find(run.warnings(), "contact"), nullptr);
  for (const Warning& c : run.validity().checks()) {
    if (c.kind == "contact") EXPECT_NEAR(c.extreme, 7.5 + 10 * std::cos(138 * kPi / 180), 1e-6);
  }
}

TEST(ValidityRecords, ContinueAcrossAResume) {
  const Scene s = fig8(22.22, 8, "20");
  Simulation whole(s.system, s.control, s.simulation);
  ASSERT_EQ(whole.run_to_end(), RunStatus::Completed);
  Simulation first(s.system, s.control, s.simulation);
  first.advance(3);
  const RunState st = parse_state(state_text(first.run_state()), "state.txt");
  Simulation second(s.system, s.control, s.simulation);
  second.resume(st);
  ASSERT_EQ(second.run_to_end(), RunStatus::Completed);
  const std::vector<Warning> a = whole.warnings(), b = second.warnings();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].kind, b[i].kind);
    EXPECT_EQ(a[i].rows, b[i].rows);
    EXPECT_EQ(a[i].first_t, b[i].first_t);
    EXPECT_NEAR(a[i].duration, b[i].duration, 1e-12);
    EXPECT_NEAR(a[i].worst, b[i].worst, 1e-6 * std::fabs(a[i].worst));   // rows after a restart: within the tolerance
  }
}

// ---- the error estimate ---------------------------------------------------------------------------

/// The compared columns of a run's rows: the largest relative difference against `ref` in the
/// estimate's norm (error_estimate.hpp), written out here once more.
double relative_difference(const Simulation& a, const Simulation& ref) {
  const std::vector<std::string>& cols = a.columns();
  double worst = 0;
  for (std::size_t c = 0; c < cols.size(); ++c) {
    if (cols[c] == "t" || cols[c] == "orbits" || cols[c] == "r" || cols[c] == "theta" ||
        cols[c].rfind("energy", 0) == 0) {
      continue;
    }
    double diff = 0, amp = 0;
    for (std::size_t k = 0; k < ref.rows().size(); ++k) {
      diff = std::max(diff, std::fabs(a.rows()[k][c] - ref.rows()[k][c]));
      amp = std::max(amp, std::fabs(ref.rows()[k][c]));
    }
    if (amp > 0) worst = std::max(worst, diff / amp);
  }
  return worst;
}

// Case 1 over 20 s at rtol 1e-6: the estimate against the true error, measured against Cash-Karp
// 5(4) at rtol 1e-13 (the work-precision study's reference).  The estimate differs from the true
// error by the second run's own error; at a hundredth of the tolerance that is a few per cent, and
// the bound allows a factor 2 either way (BDF's error does not follow the tolerance exactly).
// exp-adams at 16 ms, whose second run takes 8 ms: measured 7.554e-8 against 7.554e-8 (ratio
// 1.0000: the second run's error is 2^-12 of the first's and more, docs/numerics.md); bound 10 %.
TEST(ErrorEstimate, IsWithinAFactorTwoOfTheTrueError) {
  Scene s = scene_file("case1.yaml");
  s.simulation.t_end = 20;
  s.simulation.output_dt = 0.5;
  IntegratorOptions tight;
  tight.method = Method::CashKarp5;
  tight.rtol = 1e-13;
  tight.max_steps = 100000000;
  Simulation ref(s.system, s.control, s.simulation, StateForm::Encke, tight);
  ASSERT_EQ(ref.run_to_end(), RunStatus::Completed);
  for (const char* method : {"bdf", "dopri5", "exp-adams"}) {
    const bool fixed = fixed_step_method(method);
    s.simulation.integrator = method;
    s.simulation.rtol = 1e-6;
    s.simulation.max_step = fixed ? 0.016 : 0;
    Simulation run(s.system, s.control, s.simulation);
    const ErrorEstimator& e = estimate_error(run);
    ASSERT_EQ(run.run_to_end(), RunStatus::Completed);
    EXPECT_EQ(e.status(), "completed");
    EXPECT_EQ(e.rtol(), fixed ? 1e-6 : 1e-8);
    EXPECT_EQ(e.max_step(), fixed ? 0.008 : 0);
    const double truth = relative_difference(run, ref);
    std::printf("%s %s: estimate %.4g, true error %.4g (ratio %.4f)\n", method, fixed ? "max_step 0.016" : "rtol 1e-6",
                e.largest(), truth, e.largest() / truth);
    ASSERT_GT(truth, 1e-8) << method;   // an error well above the reference's own
    EXPECT_GT(e.largest(), (fixed ? 0.9 : 0.5) * truth) << method;
    EXPECT_LT(e.largest(), (fixed ? 1.1 : 2) * truth) << method;
    EXPECT_EQ(Json::parse(run.run_json({"case1", ""}))["error_estimate"]["largest_relative_difference"], e.largest());
  }
}

}   // namespace

namespace {

// Above 1 % the estimate is also a warning: case 1 over 20 s at rtol 1e-3 (estimate 0.067 of the
// tip deflection's amplitude) warns, at 1e-6 (3.4e-4) it does not.
TEST(ErrorEstimate, AWarningAboveOnePerCent) {
  Scene s = scene_file("case1.yaml");
  s.simulation.t_end = 20;
  for (double rtol : {1e-3, 1e-6}) {
    s.simulation.rtol = rtol;
    Simulation run(s.system, s.control, s.simulation);
    const ErrorEstimator& e = estimate_error(run);
    ASSERT_EQ(run.run_to_end(), RunStatus::Completed);
    const std::vector<Warning> ws = run.warnings();
    const Warning* w = find(ws, "error_estimate");
    EXPECT_EQ(w != nullptr, e.largest() > 0.01) << rtol;
    EXPECT_EQ(w != nullptr, rtol == 1e-3);
    if (w) {
      EXPECT_EQ(w->subject, "tip_defl_1");
      EXPECT_EQ(w->worst, e.largest());
      const Json warnings = Json::parse(run.run_json({"case1", ""}))["warnings"];
      EXPECT_TRUE(
          std::any_of(warnings.begin(), warnings.end(), [](const Json& j) { return j["kind"] == "error_estimate"; }));
    }
  }
}

}   // namespace

namespace {

// ---- exp-adams' local error estimate (exponential_adams.hpp, fixed_step_family.cpp) -----------

/// One exp-adams step of case 1 to T from the exact history at T - k h, ..., T - h (rk8 at a
/// fixed step of h/32 from a Fehlberg 8(7) run at rtol 1e-13 to T - k h), J the central
/// differences at T - k h: the true local error and the estimate, each as its largest component
/// relative to |y_i| + scale_i (the run's norm at atol_factor 1), and that component's name.
struct OneStep {
  double truth = 0, estimate = 0;
  std::string truth_in, estimate_in;
};
OneStep one_exp_adams_step(const Model& m, double T, double h) {
  const int k = kExpAdamsOrder;
  Plant plant(m);
  const int n = plant.size();
  const std::vector<double> scale = plant.state_scale();
  const double t0 = T - k * h;
  IntegratorOptions tight;
  tight.method = Method::Fehlberg8;
  tight.rtol = 1e-13;
  tight.max_steps = 100000000;
  Integrator to_t0(plant, tight);
  if (t0 > 0) to_t0.advance_to(t0, t0);
  IntegratorOptions fine;
  fine.method = Method::Fehlberg8;
  fine.fixed_step = h / 32;
  Plant history_plant(m);
  Integrator history(history_plant, fine);
  history.reinit(t0, to_t0.y());
  std::vector<std::vector<double>> Y{std::vector<double>(to_t0.y(), to_t0.y() + n)};
  for (int i = 1; i <= k; ++i) {
    history.advance_to(t0 + i * h, t0 + i * h);
    Y.emplace_back(history.y(), history.y() + n);
  }
  Eigen::MatrixXd J(n, n);
  std::vector<double> f(n), fp(n), fm(n);
  for (int j = 0; j < n; ++j) {
    const double d = 1e-5 * std::max(std::fabs(Y[0][j]), scale[j]);
    std::vector<double> yp = Y[0];
    yp[j] += d;
    plant.rhs(t0, yp.data(), fp.data());
    yp[j] -= 2 * d;
    plant.rhs(t0, yp.data(), fm.data());
    for (int i = 0; i < n; ++i) J(i, j) = (fp[i] - fm[i]) / (2 * d);
  }
  ExponentialAdams ea(J, h, k);
  for (int i = 0; i < k; ++i) {
    plant.rhs(t0 + i * h, Y[i].data(), f.data());
    ea.push(Y[i].data(), f.data());
  }
  std::vector<double> y(n);
  ea.advance(y.data());
  plant.rhs(T, y.data(), f.data());
  ea.push(y.data(), f.data());
  const Eigen::VectorXd& le = ea.local_error();
  OneStep o;
  for (int i = 0; i < n; ++i) {
    const double size = std::fabs(Y[k][i]) + scale[i];
    const double truth = std::fabs(Y[k][i] - y[i]) / size, estimate = std::fabs(le[i]) / size;
    if (truth > o.truth) o.truth = truth, o.truth_in = plant.state_name(i);
    if (estimate > o.estimate) o.estimate = estimate, o.estimate_in = plant.state_name(i);
  }
  return o;
}

// Case 1 (the system exp-adams is for: J off df/dy by the librating, vibrating motion): the
// estimate of one step against its true local error, at steps ending at t = 0.2, 20 and 50 s,
// h = 16 ms and 8 ms (case 1's setting).  Measured: estimate / true 0.996, 0.975, 0.997 at 16 ms
// and 1.001, 0.992, 1.006 at 8 ms, always largest in delta_1_1_rate (the 19.6 rad/s mode's rate),
// true errors 1.25e-10 to 1.1e-5 of |y| + scale.  Bound: 0.8-1.25 (the estimate's own error is
// O(h) times how fast N^(12) moves, and N carries the modes' harmonics, up to 3 x 19.6 rad/s;
// at 32 ms the ratio reached 1.2, at t = 3052 s).  On halving h the true error falls by 6400,
// 4000 and 5400 (2^13 = 8192): h^13 short of its asymptote, which would need 6 h 60 rad/s << 1,
// where the rhs's round-off (1e-12 of |y| + scale, at 4 ms) is already reached; the closed form
// in integrator_test shows the h^13.
TEST(ExpAdamsLocalError, IsTheTrueLocalErrorOfAStepOfCase1) {
  const Scene s = scene_file("case1.yaml");
  const Model m = Model::build(s.system);
  for (double T : {0.2, 20.0, 50.0}) {
    for (double h : {0.016, 0.008}) {
      const OneStep o = one_exp_adams_step(m, T, h);
      std::printf("case 1, one step to t = %g s at h = %g s: true %.3g (%s), estimate %.3g (%s), ratio %.3f\n", T, h,
                  o.truth, o.truth_in.c_str(), o.estimate, o.estimate_in.c_str(), o.estimate / o.truth);
      ASSERT_GT(o.truth, 1e-11) << T << " " << h;   // above the rhs's round-off
      EXPECT_EQ(o.estimate_in, o.truth_in) << T << " " << h;
      EXPECT_GT(o.estimate / o.truth, 0.8) << T << " " << h;
      EXPECT_LT(o.estimate / o.truth, 1.25) << T << " " << h;
    }
  }
}

// A run that goes unstable is stopped by the estimate, with the reason recorded: case 2 at 4 ms
// (docs/numerics.md: it blows up), whose estimate passes the bound 1e-2 at 2.63 s (at 2.68 s
// at af34454, before the relative_angle kernels and the batched cos and sin: the blow-up's times
// move with round-off).
// Without a bound (1e300) the same run ends at 3.01 s as before the estimate, on a right-hand
// side that is not finite, and its rows up to the stop are the stopped run's, bit for bit: the
// estimate only observes.
TEST(ExpAdamsLocalError, AnUnstableRunIsStoppedWithTheReason) {
  Scene s = scene_file("case2.yaml");
  s.simulation.integrator = "exp-adams";
  s.simulation.max_step = 0.004;
  Simulation run(s.system, s.control, s.simulation);
  ASSERT_EQ(run.run_to_end(), RunStatus::Failed);
  const IntegratorStats st = run.stats();
  std::printf("case 2 at 4 ms: stopped at t = %g s, %s\n", run.t_reached(), run.failure().c_str());
  EXPECT_GT(st.local_error, kExpAdamsMaxLocalError);
  EXPECT_NE(run.failure().find("local error estimate"), std::string::npos) << run.failure();
  EXPECT_NE(run.failure().find("over max_local_error 0.01"), std::string::npos) << run.failure();
  EXPECT_NE(run.failure().find("largest weighted local error in " + run.plant().state_name(st.local_error_in)),
            std::string::npos)
      << run.failure();
  const std::string json = run.run_json({"case2", ""});
  EXPECT_NE(json.find("\"status\": \"failed\""), std::string::npos);
  EXPECT_EQ(Json::parse(json)["local_error_estimate"]["largest"], st.local_error);

  s.simulation.max_local_error = 1e300;
  Simulation unbounded(s.system, s.control, s.simulation);
  ASSERT_EQ(unbounded.run_to_end(), RunStatus::Failed);
  std::printf("  without a bound: at t = %g s, %s\n", unbounded.t_reached(), unbounded.failure().c_str());
  EXPECT_NE(unbounded.failure().find("not finite"), std::string::npos) << unbounded.failure();
  EXPECT_GT(unbounded.t_reached(), run.t_reached());
  ASSERT_GE(unbounded.rows().size(), run.rows().size());
  for (std::size_t i = 0; i < run.rows().size(); ++i) ASSERT_EQ(unbounded.rows()[i], run.rows()[i]) << i;
}

// A stable run records its largest estimate (case 1 at 8 ms over 10 s: 1.25e-8 of
// delta_1_1_rate's size), in run.json, state.txt and across a continued run (to 20 s), whose
// largest is the larger of its two parts'.
TEST(ExpAdamsLocalError, IsRecordedInRunJsonAndTheStateAndContinues) {
  Scene s = scene_file("case1.yaml");
  s.simulation.integrator = "exp-adams";
  s.simulation.max_step = 0.008;
  s.simulation.t_end = 10;
  Simulation a(s.system, s.control, s.simulation);
  ASSERT_EQ(a.run_to_end(), RunStatus::Completed);
  const IntegratorStats sa = a.stats();
  std::printf("case 1 at 8 ms, 10 s: largest local error estimate %.3g (%s at t = %g s)\n", sa.local_error,
              a.plant().state_name(sa.local_error_in).c_str(), sa.local_error_t);
  EXPECT_GT(sa.local_error, 0);
  EXPECT_LT(sa.local_error, kExpAdamsMaxLocalError);
  EXPECT_NE(a.run_json({"case1", ""}).find("\"component\": \"" + a.plant().state_name(sa.local_error_in) + "\""),
            std::string::npos);
  const RunState state = parse_state(state_text(a.run_state()), "state.txt");
  EXPECT_EQ(state.stats.local_error, sa.local_error);
  EXPECT_EQ(state.stats.local_error_t, sa.local_error_t);
  EXPECT_EQ(state.stats.local_error_in, sa.local_error_in);
  EXPECT_EQ(state.max_local_error, kExpAdamsMaxLocalError);
  s.simulation.t_end = 20;
  Simulation b(s.system, s.control, continued_settings(s.simulation, state));
  b.resume(state);
  ASSERT_EQ(b.run_to_end(), RunStatus::Completed);
  EXPECT_GE(b.stats().local_error, sa.local_error);
  // a method with its own error control has none of this
  s.simulation.integrator = "bdf";
  Simulation c(s.system, s.control, s.simulation);
  EXPECT_NE(c.run_json({"case1", ""}).find("\"local_error_estimate\": null"), std::string::npos);
}

}   // namespace
