// The validity checks on spatial runs (validity.hpp, spatial_validity.cpp): each plane's first
// bending frequency against the closed form and the planar model's, the slope, deflection and spin
// of a unit bent out of the plane against its planar twin's in the plane, a base driven off a
// flexible platform in both models, a twisting unit, a quiet scene, and the records across a restart.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "flexsim/json.hpp"
#include "flexsim/run.hpp"
#include "flexsim/scene.hpp"
#include "flexsim/state_file.hpp"
#include "flexsim/validity.hpp"

namespace {

using namespace flexsim;

constexpr double kLambda1 = 1.8751040687119611;   // cos λ cosh λ = -1

const Warning* find(const std::vector<Warning>& ws, const std::string& kind) {
  for (const Warning& w : ws) {
    if (w.kind == kind) return &w;
  }
  return nullptr;
}

std::vector<Warning> run_warnings(const Scene& s) {
  Simulation run(s.system, s.control, s.simulation);
  EXPECT_EQ(run.run_to_end(), RunStatus::Completed);
  return run.warnings();
}

/// A ground scene of one 15 m unit (400 kg, EI 5.5e5, one mode a plane), its joint about `axis`,
/// slewed by 90 deg in `T` s; `model` planar or spatial, `extra` appended to the unit's map.
Scene slewed_unit(const std::string& model, const std::string& axis, double T, const std::string& extra = "") {
  const bool spatial = model == "spatial";
  return parse_scene("model: " + model +
                     "\nenvironment: {type: ground, gravity: none}\nunits:\n"
                     "  - joint: {" +
                     (spatial ? "axis: " + axis + ", " : std::string()) +
                     "mass: 20, rotor_inertia: 10}\n"
                     "    slewing: {mass: 400, length: 15, EI: 5.5e5}\n"
                     "    modes: 1\n" +
                     (spatial ? "    modes_w: 1\n" : "") + extra +
                     "    alpha: {initial_deg: 0, mode: ramps, ramps: [[0, " + std::to_string(T) +
                     ", 90]]}\n"
                     "simulation: {t_end: " +
                     std::to_string(T + 1) + ", output_dt: 0.05, integrator: bdf, rtol: 1e-10}\n");
}

// The uniform clamped-free beam in each plane, lambda_1^2 sqrt(EI / (rho L^4)), from the kernel's
// modal mass and stiffness (the shapes are the closed forms': round-off, bound 1e-13); with a
// payload (mass and rotary inertia) and at a telescopic unit's length, the v plane against the
// planar model's first_bending_frequency of the same unit (the same integrals: bound 1e-12).
TEST(SpatialFirstBendingFrequencies, ClosedFormsInEachPlaneAndThePlanarUnits) {
  const Scene s = parse_scene(
      "model: spatial\nenvironment: {type: ground, gravity: none}\nunits:\n"
      "  - slewing: {mass: 200, length: 7.5, EI: 5.5e5, EI_w: 2e5}\n    modes: 1\n    modes_w: 1\n"
      "    alpha: {initial_deg: 0, mode: locked}\n"
      "simulation: {t_end: 1, output_dt: 0.1}\n");
  const spatial::Model m = spatial::Model::build(s.system);
  const std::vector<double> q(m.n, 0.0);
  const std::array<double, 2> w = first_bending_frequencies(m, 0, q.data());
  const double rho = 200 / 7.5;
  EXPECT_NEAR(w[0] / (kLambda1 * kLambda1 * std::sqrt(5.5e5 / (rho * std::pow(7.5, 4)))), 1, 1e-13);
  EXPECT_NEAR(w[1] / (kLambda1 * kLambda1 * std::sqrt(2e5 / (rho * std::pow(7.5, 4)))), 1, 1e-13);

  for (const std::string deployable : {"", "    deployable: {mass: 200, length: 7.5, EI: 5.5e5}\n"}) {
    const std::string unit =
        "  - joint: {mass: 20, rotor_inertia: 10, stiffness: rigid}\n"
        "    slewing: {mass: 200, length: 7.5, EI: 5.5e5}\n" +
        deployable + "    modes: 2\n    payload: {mass: 400, inertia: 50}\n" +
        (deployable.empty() ? "" : "    length: {initial: 11, mode: locked}\n");
    const std::string rest = "    alpha: {initial_deg: 0, mode: locked}\nsimulation: {t_end: 1, output_dt: 0.1}\n";
    const Scene planar = parse_scene("environment: {type: ground, gravity: none}\nunits:\n" + unit + rest);
    const Scene spat =
        parse_scene("model: spatial\nenvironment: {type: ground, gravity: none}\nunits:\n" + unit + rest);
    const Model pm = Model::build(planar.system);
    Plant p(pm);
    const std::vector<double> y = p.initial_state();
    p.energy(0, y.data());   // the kinematics into the workspace
    const spatial::Model sm = spatial::Model::build(spat.system);
    Plant sp(sm);
    sp.energy(0, sp.initial_state().data());
    const std::array<double, 2> ws = first_bending_frequencies(sm, 0, sp.q().data());
    EXPECT_NEAR(ws[0] / first_bending_frequency(pm, p.workspace(), 0), 1, 1e-12) << deployable;
    EXPECT_NEAR(ws[1] / ws[0], 1, 1e-12);   // modes_w and EI_w default to modes and EI, the payload's J to every axis
  }
}

// A 15 m unit slewed by 90 deg in 2.5 s: its tip bends beyond 0.1 rad and it spins beyond
// 0.3 omega_1 (peak rate pi/2.5 = 1.26 rad/s against omega_1 = 2.24).  About y it bends out of
// the plane (w); about z in it (v), as the planar model's twin: the three warn alike, the spatial
// runs' values the planar's to the runs' tolerance (rtol 1e-10: bound 1e-6 of the value).
TEST(SpatialSlopeAndSpin, OutOfThePlaneAsThePlanarTwinInThePlane) {
  const std::vector<Warning> planar = run_warnings(slewed_unit("planar", "z", 2.5));
  for (const char* axis : {"z", "y"}) {
    const std::vector<Warning> spat = run_warnings(slewed_unit("spatial", axis, 2.5));
    for (const char* kind : {"slope", "deflection", "spin"}) {
      const Warning* a = find(planar, kind);
      const Warning* b = find(spat, kind);
      ASSERT_NE(a, nullptr) << kind;
      if (!b) {
        ADD_FAILURE() << "no " << kind << " warning about " << axis;
        continue;
      }
      EXPECT_EQ(b->subject, "unit_1");
      EXPECT_EQ(a->first_t, b->first_t) << kind << " about " << axis;
      EXPECT_EQ(a->rows, b->rows) << kind << " about " << axis;
      EXPECT_NEAR(b->worst / a->worst, 1, 1e-6) << kind << " about " << axis;
      EXPECT_EQ(a->worst_t, b->worst_t) << kind << " about " << axis;
    }
  }
}

// The same unit slewed in 20 s (peak rate 0.079 rad/s, 0.035 omega_1; tip slope ~1e-3 rad) is quiet.
TEST(SpatialValidity, AQuietSceneDoesNotWarnAndListsItsChecks) {
  Scene s = slewed_unit("spatial", "y", 20);
  Simulation run(s.system, s.control, s.simulation);
  ASSERT_EQ(run.run_to_end(), RunStatus::Completed);
  EXPECT_TRUE(run.warnings().empty());
  std::vector<std::string> kinds;
  for (const Warning& w : run.validity().checks()) kinds.push_back(w.kind);
  EXPECT_EQ(kinds, (std::vector<std::string>{"spin", "slope", "deflection"}));
  const Json j = run.validity().checks_json(run.t_reached());
  ASSERT_EQ(j.size(), 3u);
  EXPECT_LT(j[0]["extreme"].get<double>(), 0.3);
  EXPECT_GT(j[0]["extreme"].get<double>(), 0.02);   // evaluated: the slew's rate
}

// The base of case 1's arm pushed along the 120 m flexible platform by a constant force from
// s = 50 m: it leaves the platform's [-60, 60] in both models at the same row.
TEST(SpatialRangeCheck, ABaseDrivenOffAFlexiblePlatformWarnsInBothModels) {
  std::vector<Warning> found[2];
  for (int spatial = 0; spatial < 2; ++spatial) {
    const Scene s = parse_scene(std::string(spatial ? "model: spatial\n" : "") +
                                "environment: {type: orbit, altitude: 400e3, gravity: gradient}\n"
                                "platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1, "
                                "pitch: {initial_deg: 0, mode: locked}" +
                                (spatial ? ", roll: {mode: locked}, yaw: {mode: locked}" : "") +
                                "}\n"
                                "base: {s: {initial: 50, mode: actuated, force: 2000}, mass: 0}\n"
                                "units:\n  - joint: {mass: 20, rotor_inertia: 10}\n"
                                "    slewing: {mass: 200, length: 7.5, EI: 5.5e5}\n    modes: 0\n"
                                "    alpha: {initial_deg: 90, mode: locked}\n"
                                "simulation: {t_end: 5, output_dt: 0.1, integrator: bdf, rtol: 1e-10}\n");
    found[spatial] = run_warnings(s);
  }
  const Warning* a = find(found[0], "range");
  const Warning* b = find(found[1], "range");
  ASSERT_NE(a, nullptr);
  ASSERT_NE(b, nullptr);
  EXPECT_EQ(a->subject, "s");
  EXPECT_EQ(b->subject, "s");
  EXPECT_EQ(a->first_t, b->first_t);
  EXPECT_NEAR(b->worst / a->worst, 1, 1e-3);   // the platform's rotary terms differ between the models
  // 220 kg (joint and link) pushed by 2000 N: s = 50 + (F / m) t^2 / 2 reaches 60 at 1.483 s (the
  // platform's recoil, 220 / 120220 of it, moves that by 1.4 ms): the first row past it 1.5 s, and
  // 103.6 m beyond at 5 s (the recoil: 0.2 m less)
  EXPECT_EQ(a->first_t, 1.5);
  EXPECT_EQ(a->worst_t, 5);
  EXPECT_NEAR(a->worst, 2000.0 / 220 * 12.5 - 10, 0.5);
}

// A twisting unit: a tip torque-free but twisted initially by 0.2 rad of its one twist mode
// warns of twist; the bending checks stay quiet.
TEST(SpatialTwistCheck, ATwistedUnitWarns) {
  for (const double tau : {0.2, 0.05}) {
    const Scene s = parse_scene(
        "model: spatial\nenvironment: {type: ground, gravity: none}\nunits:\n"
        "  - slewing: {mass: 200, length: 7.5, EI: 5.5e5, GJ: 1e4, torsional_inertia: 0.5}\n"
        "    modes: 1\n    torsion_modes: 1\n    twist: {initial: [" +
        std::to_string(tau) +
        "]}\n"
        "    alpha: {initial_deg: 0, mode: locked}\n"
        "simulation: {t_end: 2, output_dt: 0.05, integrator: bdf, rtol: 1e-10}\n");
    const std::vector<Warning> ws = run_warnings(s);
    const Warning* w = find(ws, "twist");
    if (tau > 0.1) {
      ASSERT_NE(w, nullptr);
      EXPECT_EQ(w->subject, "unit_1");
      EXPECT_EQ(w->first_t, 0);
      EXPECT_NEAR(w->worst, tau, 1e-6 * tau);   // tau(L) = sin(pi / 2) tau_1, undamped: its amplitude
    } else {
      EXPECT_EQ(w, nullptr);
    }
    EXPECT_EQ(find(ws, "slope"), nullptr);
  }
}

// Fig. 8 over 8 s with length_1's input limited to 20 N, planar and written as spatial (roll and
// yaw locked: the planar configuration): control_bandwidth (the controlled configuration locked in
// each model) and saturation warn alike, every check's record the planar one's (range: length_1 actuated).
TEST(SpatialControlChecks, Fig8WarnsAsThePlanarRun) {
  Scene s = load_scene(std::string(FLEXSIM_SOURCE_DIR) + "/scenes/fig8.yaml");
  s.simulation.t_end = 8;
  for (ControlTarget& t : s.control->targets) {
    if (t.coordinate == "length_1") t.u_max = 20;
  }
  Simulation planar(s.system, s.control, s.simulation);
  ASSERT_EQ(planar.run_to_end(), RunStatus::Completed);
  SystemDesc d = s.system;
  d.model = ModelKind::Spatial;
  d.platform->roll.mode = d.platform->yaw.mode = CoordMode::Locked;
  Simulation spat(d, s.control, s.simulation);
  ASSERT_EQ(spat.run_to_end(), RunStatus::Completed) << spat.failure();
  std::vector<std::string> kinds;
  for (const Warning& b : spat.validity().checks()) {
    kinds.push_back(b.kind);
    const Warning* a = find(planar.validity().checks(), b.kind);
    ASSERT_NE(a, nullptr) << b.kind;
    EXPECT_EQ(a->rows, b.rows) << b.kind;
    EXPECT_EQ(a->first_t, b.first_t) << b.kind;
    EXPECT_EQ(a->subject, b.subject) << b.kind;
    EXPECT_NEAR(b.extreme, a->extreme, 1e-6 * std::fabs(a->extreme)) << b.kind;
  }
  // the planar run's, but for contact (not a spatial check yet)
  EXPECT_EQ(kinds,
            (std::vector<std::string>{"spin", "slope", "deflection", "range", "control_bandwidth", "saturation"}));
  for (const char* kind : {"control_bandwidth", "saturation"}) EXPECT_NE(find(spat.warnings(), kind), nullptr) << kind;
}

// A restart (state.txt) carries the records: a spatial run continued from 1.5 s warns as one run.
TEST(SpatialValidity, RecordsContinueAcrossAResume) {
  const Scene s = slewed_unit("spatial", "y", 2.5);
  Simulation whole(s.system, s.control, s.simulation);
  ASSERT_EQ(whole.run_to_end(), RunStatus::Completed);
  Simulation first(s.system, s.control, s.simulation);
  first.advance(1.5);
  const RunState st = parse_state(state_text(first.run_state()), "state.txt");
  ASSERT_EQ(st.validity.size(), 3u);
  Simulation second(s.system, s.control, s.simulation);
  second.resume(st);
  ASSERT_EQ(second.run_to_end(), RunStatus::Completed);
  const std::vector<Warning> a = whole.warnings(), b = second.warnings();
  ASSERT_EQ(a.size(), 3u);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].kind, b[i].kind);
    EXPECT_EQ(a[i].rows, b[i].rows);
    EXPECT_EQ(a[i].first_t, b[i].first_t);
    EXPECT_EQ(a[i].checked, b[i].checked);
    EXPECT_NEAR(a[i].duration, b[i].duration, 1e-12);
    EXPECT_NEAR(a[i].worst, b[i].worst, 1e-6 * std::fabs(a[i].worst));   // rows after a restart: within the tolerance
  }
}

}   // namespace
