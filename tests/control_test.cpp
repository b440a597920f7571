// Feedback-linearization control (the paper's Section V): exact on the rigid plant, effective on
// the flexible one (Fig. 8), and energy-consistent.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "flexsim/control.hpp"
#include "flexsim/integrator.hpp"
#include "flexsim/run.hpp"
#include "flexsim/spatial/dynamics.hpp"
#include "flexsim/vibration.hpp"

// Counting the heap allocations of a call: malloc interposed in this test program, forwarding
// to glibc's (Eigen allocates through malloc, not operator new).  Not under AddressSanitizer,
// which interposes malloc itself.
#if defined(__SANITIZE_ADDRESS__)
#define FLEXSIM_COUNT_MALLOC 0
#else
#define FLEXSIM_COUNT_MALLOC 1
extern "C" void* __libc_malloc(std::size_t n);
extern "C" void* __libc_calloc(std::size_t n, std::size_t size);
extern "C" void* __libc_realloc(void* p, std::size_t n);
namespace {
thread_local long g_mallocs = -1;   // counting when >= 0
}
extern "C" void* malloc(std::size_t n) {
  if (g_mallocs >= 0) ++g_mallocs;
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t n, std::size_t size) {
  if (g_mallocs >= 0) ++g_mallocs;
  return __libc_calloc(n, size);
}
extern "C" void* realloc(void* p, std::size_t n) {
  if (g_mallocs >= 0) ++g_mallocs;
  return __libc_realloc(p, n);
}
#endif

namespace flexsim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180;

// Fig. 8: pitch -90 deg (local horizontal) disturbed by 1 deg, one unit slewing 10 deg and
// deploying 2 m; the same choices as scenes/fig8.yaml.
SystemDesc fig8(bool flexible) {
  SystemDesc d;
  d.env.type = EnvType::Orbit;
  PlatformDesc p;
  p.beam = {120000, 120, 5.5e8, 0};
  p.modes = flexible ? 1 : 0;
  p.pitch.mode = CoordMode::Actuated;
  p.pitch.initial = -89 * kDeg;
  d.platform = p;
  d.base.s.mode = CoordMode::Locked;
  d.base.s.initial = 0;
  UnitDesc u;
  u.joint = {20, 10, !flexible, flexible ? 1e4 : 0, 0};
  u.slewing = {200, 7.5, 5.5e5, 0};
  u.deployable = Segment{200, 7.5, 5.5e5, 0};
  u.modes = flexible ? 1 : 0;
  u.alpha.mode = CoordMode::Actuated;
  u.alpha.initial = 90 * kDeg;
  u.length.mode = CoordMode::Actuated;
  u.length.initial = 10;
  d.units.push_back(u);
  return d;
}

ControlDesc fig8_control(double settling_time) {
  ControlDesc c;
  c.settling_time = settling_time;
  ControlTarget pitch, alpha, length;
  pitch.coordinate = "pitch";
  pitch.desired.initial = -90 * kDeg;
  alpha.coordinate = "alpha_1";
  alpha.desired.initial = 100 * kDeg;
  length.coordinate = "length_1";
  length.desired.initial = 12;
  c.targets = {pitch, alpha, length};
  return c;
}

struct Trace {
  std::vector<double> t;
  std::vector<std::vector<double>> err;   // per target
  double max_residual = 0;
};

Trace run(const Model& m, Controller* ctl, double t_end, double dt, double rtol) {
  Plant plant(m);
  if (ctl)
    plant.extra_forces = [ctl](double t, const double* q, const double* qd, double* Q) { ctl->apply(t, q, qd, Q); };
  IntegratorOptions opt;
  opt.rtol = rtol;
  Trace tr;
  const int nt = ctl ? ctl->n_targets() : 0;
  tr.err.resize(nt);
  double E0 = 0;
  bool first = true;
  std::vector<double> q(m.n), qd(m.n);
  integrate(plant, t_end, dt, opt, [&](double t, const double* y) {
    plant.full_state(t, y, q.data(), qd.data());
    tr.t.push_back(t);
    for (int j = 0; j < nt; ++j) {
      double qd_ = 0;
      ctl->desired(j, t, &qd_, nullptr, nullptr);
      tr.err[j].push_back(qd_ - q[ctl->plant_index(j)]);
    }
    const EnergyTerms e = plant.energy(t, y);
    if (first) {
      E0 = e.E_rel;
      first = false;
    }
    tr.max_residual = std::max(tr.max_residual, std::fabs(e.E_rel - E0 - y[plant.size() - 1]));
  });
  return tr;
}

// On the rigid plant the control law is exact: what is left of e - e0 (1 + wt) exp(-wt) is the
// integrator's global error, 1-4 rtol (1e-8 at rtol 1e-8 ... 3.7e-12 at 1e-12).  Bound 30 rtol.
TEST(Control, OnTheRigidPlantTheErrorsAreExactlyCriticallyDamped) {
  const Model m = Model::build(fig8(false));
  const double ts = 0.004 * 2 * kPi / m.n0, rtol = 1e-12;
  Controller ctl(m, fig8_control(ts));
  const Trace tr = run(m, &ctl, 3 * ts, ts / 50, rtol);
  for (int j = 0; j < ctl.n_targets(); ++j) {
    const double w = ctl.omega(j), e0 = tr.err[j].front();
    ASSERT_NE(e0, 0.0);
    double worst = 0;
    for (std::size_t k = 0; k < tr.t.size(); ++k) {
      const double expect = e0 * (1 + w * tr.t[k]) * std::exp(-w * tr.t[k]);
      worst = std::max(worst, std::fabs(tr.err[j][k] - expect) / std::fabs(e0));
    }
    EXPECT_LT(worst, 30 * rtol) << "target " << j;
    std::printf("rigid plant, target %d: max |e - e0 (1 + wt) exp(-wt)| / |e0| = %.2g\n", j, worst);
  }
}

// apply() runs in every evaluation of the right-hand side: it must not allocate.
TEST(Control, ApplyAllocatesNothing) {
#if FLEXSIM_COUNT_MALLOC
  const Model m = Model::build(fig8(true));
  Controller ctl(m, fig8_control(100));
  Plant plant(m);
  const std::vector<double> y = plant.initial_state();
  std::vector<double> q(m.n), qd(m.n), Q(m.n, 0.0);
  plant.full_state(0, y.data(), q.data(), qd.data());
  ctl.apply(0, q.data(), qd.data(), Q.data());   // warm
  g_mallocs = 0;
  void* volatile probe = std::malloc(8);   // the counter itself works (volatile: not elided)
  std::free(probe);
  const long probe_count = g_mallocs;
  g_mallocs = 0;
  for (int k = 0; k < 3; ++k) ctl.apply(0.1 * k, q.data(), qd.data(), Q.data());
  const long n = g_mallocs;
  g_mallocs = -1;
  EXPECT_EQ(probe_count, 1);
  EXPECT_EQ(n, 0) << "heap allocations in three calls of Controller::apply";
#else
  GTEST_SKIP() << "malloc is AddressSanitizer's in this build";
#endif
}

// control.vibration's LQR (vibration.hpp) runs in every evaluation too, after the controller.
TEST(Control, VibrationApplyAllocatesNothing) {
#if FLEXSIM_COUNT_MALLOC
  const Model m = Model::build(fig8(true));
  ControlDesc desc = fig8_control(100);
  desc.vibration = VibrationDesc{};
  Plant plant(m);
  const ClosedLoop loop = close_loop(plant, desc);
  ASSERT_NE(loop.vibration, nullptr);
  const std::vector<double> y = plant.initial_state();
  std::vector<double> q(m.n), qd(m.n), Q(m.n, 0.0);
  plant.full_state(0, y.data(), q.data(), qd.data());
  loop.vibration->apply(0, q.data(), qd.data(), Q.data());   // warm
  g_mallocs = 0;
  for (int k = 0; k < 3; ++k) loop.vibration->apply(0.1 * k, q.data(), qd.data(), Q.data());
  const long n = g_mallocs;
  g_mallocs = -1;
  EXPECT_EQ(n, 0) << "heap allocations in three calls of VibrationControl::apply";
  double moved = 0;
  for (double v : Q) moved += std::fabs(v);
  EXPECT_GT(moved, 0);   // it acted (the initial state is off the design point)
#else
  GTEST_SKIP() << "malloc is AddressSanitizer's in this build";
#endif
}

// The same on the spatial model (its rigid model's two recursions a call): a free platform's
// pitch, roll and yaw and a joint about y controlled.
TEST(Control, ApplyAllocatesNothingOnTheSpatialModel) {
#if FLEXSIM_COUNT_MALLOC
  SystemDesc d;
  d.model = ModelKind::Spatial;
  d.env.type = EnvType::Free;
  d.env.gravity = GravityModel::None;
  PlatformDesc p;
  p.beam = {2000, 10, 5.5e8, 0};
  p.hub.inertia = {800, 600, 600};
  for (CoordSpec* c : {&p.pitch, &p.roll, &p.yaw}) c->mode = CoordMode::Actuated;
  d.platform = p;
  UnitDesc u;
  u.joint.axis = {0, 1, 0};
  u.slewing = {200, 7.5, 5.5e5, 0};
  u.modes = 1;   // the plant flexible, the controller's model rigid
  u.alpha.mode = CoordMode::Actuated;
  d.units.push_back(u);
  const spatial::Model m = spatial::Model::build(d);
  ControlDesc c;
  c.settling_time = 10;
  for (const char* name : {"pitch", "roll", "yaw", "alpha_1"}) {
    ControlTarget t;
    t.coordinate = name;
    t.desired.initial = 0.1;
    c.targets.push_back(t);
  }
  Controller ctl(m, c);
  Plant plant(m);
  const std::vector<double> y = plant.initial_state();
  std::vector<double> q(m.n), qd(m.n), Q(m.n, 0.0);
  plant.full_state(0, y.data(), q.data(), qd.data());
  ctl.apply(0, q.data(), qd.data(), Q.data());   // warm
  g_mallocs = 0;
  for (int k = 0; k < 3; ++k) ctl.apply(0.1 * k, q.data(), qd.data(), Q.data());
  const long n = g_mallocs;
  g_mallocs = -1;
  EXPECT_EQ(n, 0) << "heap allocations in three calls of Controller::apply";
#else
  GTEST_SKIP() << "malloc is AddressSanitizer's in this build";
#endif
}

// On the flexible plant, at 0.01 orbit = 2.5 t_s the rigid design's error has fallen to
// (1 + x) exp(-x) = 7.2e-6 of e0 (x = 2.5 x 5.8335).  The pitch, turned by the platform's own
// torque, follows it (6.5e-6 measured at the first output after 0.01 orbit): bound 2x the
// rigid decay.  The arm's joint and bending flexibility, which the rigid design does not see,
// leaves alpha_1 and length_1 at 3.6e-5 and 1.1e-4 of e0: bound 1e-3 (9x over the worst; the
// paper's 2 % settling would allow 2e-2).  The energy residual is integration error, in
// proportion to rtol (5.1e-5, 5.0e-6, 6.5e-7 J at rtol 1e-8, 1e-9, 1e-10): bound 1e5 J x rtol.
TEST(Control, OnTheFlexiblePlantTheErrorsSettleWithinAHundredthOfAnOrbit) {
  const Model m = Model::build(fig8(true));
  const double T_orbit = 2 * kPi / m.n0, ts = 0.004 * T_orbit, rtol = 1e-10;
  Controller ctl(m, fig8_control(ts));
  const Trace tr = run(m, &ctl, 0.03 * T_orbit, 0.5, rtol);
  const double x = 5.8335 * 0.01 * T_orbit / ts, rigid_decay = (1 + x) * std::exp(-x);
  for (int j = 0; j < ctl.n_targets(); ++j) {
    const double e0 = std::fabs(tr.err[j].front());
    double worst_after = 0;
    for (std::size_t k = 0; k < tr.t.size(); ++k) {
      if (tr.t[k] >= 0.01 * T_orbit) worst_after = std::max(worst_after, std::fabs(tr.err[j][k]));
    }
    EXPECT_LT(worst_after, (j == 0 ? 2 * rigid_decay : 1e-3) * e0) << "target " << j;
    std::printf("flexible plant, target %d: max |e| after 0.01 orbit = %.3g of |e0| (rigid design: %.3g)\n", j,
                worst_after / e0, rigid_decay);
  }
  EXPECT_LE(tr.max_residual, 1e5 * rtol) << "energy residual with the controller on";
  std::printf("flexible plant with control: max |E - E0 - W| = %.3g J\n", tr.max_residual);
}

// Issue 23: Fig. 8 with its base sliding by ramps of its rate (s: mode ramps, rate_ramps) died at
// its first row, where the validity guard's locked copy of the controlled configuration kept the
// rate ramps of the coordinate it had locked, and Model::build refused that copy.  The run
// completes, the guard's check ran, and every target is within the paper's 2 % settling of its
// initial error after 2.5 t_s (the base's slide of 1 m is specified, so the rigid design feeds it
// forward; the errors' own bounds are the test above's).
TEST(Control, AControlledSceneWithARateRampedBaseRunsAndIsControlled) {
  SystemDesc d = fig8(true);
  d.base.s.mode = CoordMode::Ramps;
  d.base.s.rate_ramps = {{0, 10, 0.1}, {10, 10, -0.1}};
  const double T_orbit = 2 * kPi / Model::build(d).n0, ts = 0.004 * T_orbit;
  SimulationSettings sim;
  sim.t_end = 0.012 * T_orbit;
  sim.output_dt = 0.5;
  sim.integrator = "bdf";
  Simulation run(d, fig8_control(ts), sim);
  ASSERT_EQ(run.run_to_end(), RunStatus::Completed) << run.failure();
  long bandwidth_checks = 0;   // the locked copy was built: the guard's control check ran
  for (const Warning& w : run.validity().checks()) {
    if (w.kind == "control_bandwidth") bandwidth_checks = w.checked;
  }
  EXPECT_GT(bandwidth_checks, 0);
  const std::vector<std::string>& cols = run.columns();
  for (const char* name : {"err_pitch_deg", "err_alpha_deg_1", "err_length_1"}) {
    const std::size_t c = std::find(cols.begin(), cols.end(), name) - cols.begin();
    ASSERT_LT(c, cols.size()) << name;
    const double e0 = std::fabs(run.rows().front()[c]);
    double worst_after = 0;
    for (const std::vector<double>& row : run.rows()) {
      if (row[0] >= 2.5 * ts) worst_after = std::max(worst_after, std::fabs(row[c]));
    }
    EXPECT_LT(worst_after, 0.02 * e0) << name;
    std::printf("fig8 with a rate-ramped base, %s: max |e| after 2.5 t_s = %.3g of |e0|\n", name, worst_after / e0);
  }
  const double s_end = run.q()[run.model().find("s")];
  EXPECT_NEAR(s_end, 1.0, 1e-9);   // the integral of the two sine ramps of the rate: 0.1 m/s x 10 s
}

TEST(Control, WithoutControlThePitchAtTheLocalHorizontalDiverges) {
  SystemDesc d = fig8(true);
  d.platform->pitch.mode = CoordMode::Free;
  d.units[0].alpha.mode = CoordMode::Locked;
  d.units[0].length.mode = CoordMode::Locked;
  const Model m = Model::build(d);
  const double T_orbit = 2 * kPi / m.n0;
  Plant plant(m);
  IntegratorOptions opt;
  opt.rtol = 1e-9;
  double max_dev = 0;
  std::vector<double> q(m.n), qd(m.n);
  integrate(plant, 0.5 * T_orbit, 10, opt, [&](double t, const double* y) {
    plant.full_state(t, y, q.data(), qd.data());
    max_dev = std::max(max_dev, std::fabs((q[2] - q[1]) / kDeg + 90));
  });
  EXPECT_GT(max_dev, 20.0) << "the 1 deg disturbance should grow (unstable equilibrium)";
  std::printf("uncontrolled: pitch departs %.1f deg from -90 within half an orbit\n", max_dev);
}

TEST(Control, SaturatedActuatorsAreLimitedAndCounted) {
  const Model m = Model::build(fig8(true));
  ControlDesc desc = fig8_control(0.004 * 2 * kPi / m.n0);
  desc.targets[0].u_max = 1e4;   // the pitch needs 1.7e5 N m at first
  Controller ctl(m, desc);
  Plant plant(m);
  plant.extra_forces = [&ctl](double t, const double* q, const double* qd, double* Q) { ctl.apply(t, q, qd, Q); };
  IntegratorOptions opt;
  opt.rtol = 1e-9;
  std::vector<double> q(m.n), qd(m.n);
  double max_u = 0;
  integrate(plant, 30, 0.5, opt, [&](double t, const double* y) {
    plant.full_state(t, y, q.data(), qd.data());
    max_u = std::max(max_u, std::fabs(ctl.column_values(t, q.data(), qd.data())[0]));
  });
  EXPECT_LE(max_u, 1e4);
  // the force that reaches the plant, against the same controller without a limit at t = 0:
  // the pitch torque clamped to the limit with its sign, the other inputs unchanged
  Controller free_ctl(m, fig8_control(0.004 * 2 * kPi / m.n0));
  const std::vector<double> y0 = plant.initial_state();
  plant.full_state(0, y0.data(), q.data(), qd.data());
  std::vector<double> Q_sat(m.n, 0.0), Q_free(m.n, 0.0);
  ctl.apply(0, q.data(), qd.data(), Q_sat.data());
  free_ctl.apply(0, q.data(), qd.data(), Q_free.data());
  const int ip = ctl.plant_index(0);
  ASSERT_GT(std::fabs(Q_free[ip]), 1e4);
  EXPECT_EQ(Q_sat[ip], std::copysign(1e4, Q_free[ip]));
  for (int j = 1; j < ctl.n_targets(); ++j) EXPECT_EQ(Q_sat[ctl.plant_index(j)], Q_free[ctl.plant_index(j)]);
  EXPECT_GT(ctl.saturated_count(0), 0);
  EXPECT_EQ(ctl.first_saturation(0), 0.0);
  EXPECT_EQ(ctl.saturated_count(1), 0);
}

// The gains' defining properties: e'' + kv e' + kp e = 0 has a double root (kv^2 = 4 kp), so
// e = e0 (1 + w t) exp(-w t) with w = sqrt(kp), and that falls to 2 % at t = t_s.  The root of
// (1 + x) exp(-x) = 0.02 is x* = 5.833922 (bisection below); MODEL.md's 5.8335 is 7.2e-5 below
// it (2.0007 % at t_s): bound 1e-4 on w t_s / x* - 1.
TEST(Control, GainsFromSettlingTime) {
  double lo = 1, hi = 20;   // (1 + x) exp(-x) decreases for x > 0
  for (int it = 0; it < 200; ++it) {
    const double x = 0.5 * (lo + hi);
    ((1 + x) * std::exp(-x) > 0.02 ? lo : hi) = x;
  }
  const double x_star = 0.5 * (lo + hi);
  for (double ts : {0.5, 22.2, 5000.0}) {
    double kp, kv;
    critically_damped_gains(ts, &kp, &kv);
    EXPECT_NEAR(kv * kv, 4 * kp, 1e-14 * 4 * kp) << "not critically damped at t_s = " << ts;
    EXPECT_NEAR(std::sqrt(kp) * ts / x_star, 1, 1e-4) << "not 2 % at t_s = " << ts;
  }
}

// A platform of negligible inertia under a heavy arm: the attitude torque and the joint motor
// torque both turn the platform and hardly anything else, so Q'_dr,c for (pitch, alpha_1) is
// nearly singular (eigenvalue ratio about J_platform / J_arm).  apply() must refuse with the
// time and both coordinates rather than return huge inputs; a well-proportioned platform passes.
TEST(Control, NearlySingularQbarIsRefusedWithTimeAndCoordinates) {
  for (double platform_mass : {1e-3, 120000.0}) {
    SystemDesc d = fig8(false);
    d.platform->beam.m = platform_mass;
    d.platform->beam.L = platform_mass < 1 ? 0.01 : 120;
    d.units[0].joint.rotor_inertia = 0;
    d.units[0].length.mode = CoordMode::Locked;
    const Model m = Model::build(d);
    ControlDesc c = fig8_control(100);
    c.targets.pop_back();   // pitch and alpha_1
    Controller ctl(m, c);
    Plant plant(m);
    const std::vector<double> y = plant.initial_state();
    std::vector<double> q(m.n), qd(m.n), Q(m.n, 0.0);
    plant.full_state(0, y.data(), q.data(), qd.data());
    if (platform_mass > 1) {
      EXPECT_NO_THROW(ctl.apply(12.5, q.data(), qd.data(), Q.data()));
      continue;
    }
    try {
      ctl.apply(12.5, q.data(), qd.data(), Q.data());
      ADD_FAILURE() << "no error for a nearly singular Q'_dr,c";
    } catch (const ControlError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("ill-conditioned at t = 12.5 s"), std::string::npos) << what;
      EXPECT_NE(what.find("pitch"), std::string::npos) << what;
      EXPECT_NE(what.find("alpha_1"), std::string::npos) << what;
      std::printf("%s\n", what.c_str());
    }
  }
}

TEST(Control, ExplicitGainsComeInPairs) {
  const Model m = Model::build(fig8(true));
  ControlDesc c = fig8_control(20);
  c.targets[1].kp = 4;   // kv left at 0: the settling time must not fill it in
  try {
    Controller ctl(m, c);
    ADD_FAILURE() << "kp without kv accepted";
  } catch (const ControlError& e) {
    EXPECT_EQ(e.key, "control.coordinates.alpha_1");
    EXPECT_NE(std::string(e.what()).find("both kp and kv"), std::string::npos) << e.what();
  }
  c.targets[1].kv = 4;   // both: accepted
  EXPECT_NO_THROW(Controller(m, c));
}

TEST(Control, ControlledCoordinatesMustBeActuated) {
  SystemDesc d = fig8(true);
  d.units[0].length.mode = CoordMode::Locked;
  const Model m = Model::build(d);
  EXPECT_THROW(Controller(m, fig8_control(20)), ControlError);
}

}   // namespace
}   // namespace flexsim
