// Feedback-linearization control (the paper's Section V): exact on the rigid plant, effective on
// the flexible one (Fig. 8), and energy-consistent.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "flexsim/control.hpp"
#include "flexsim/integrator.hpp"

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
  if (ctl) plant.extra_forces = [ctl](double t, const double* q, const double* qd, double* Q) { ctl->apply(t, q, qd, Q); };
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

TEST(Control, OnTheRigidPlantTheErrorsAreExactlyCriticallyDamped) {
  const Model m = Model::build(fig8(false));
  const double ts = 0.004 * 2 * kPi / m.n0;
  Controller ctl(m, fig8_control(ts));
  const Trace tr = run(m, &ctl, 3 * ts, ts / 50, 1e-12);
  for (int j = 0; j < ctl.n_targets(); ++j) {
    const double w = ctl.omega(j), e0 = tr.err[j].front();
    ASSERT_NE(e0, 0.0);
    double worst = 0;
    for (std::size_t k = 0; k < tr.t.size(); ++k) {
      const double expect = e0 * (1 + w * tr.t[k]) * std::exp(-w * tr.t[k]);
      worst = std::max(worst, std::fabs(tr.err[j][k] - expect) / std::fabs(e0));
    }
    EXPECT_LT(worst, 1e-6) << "target " << j;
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

TEST(Control, OnTheFlexiblePlantTheErrorsSettleWithinAHundredthOfAnOrbit) {
  const Model m = Model::build(fig8(true));
  const double T_orbit = 2 * kPi / m.n0, ts = 0.004 * T_orbit;
  Controller ctl(m, fig8_control(ts));
  const Trace tr = run(m, &ctl, 0.03 * T_orbit, 0.5, 1e-10);
  for (int j = 0; j < ctl.n_targets(); ++j) {
    const double e0 = std::fabs(tr.err[j].front());
    double worst_after = 0;
    for (std::size_t k = 0; k < tr.t.size(); ++k) {
      if (tr.t[k] >= 0.01 * T_orbit) worst_after = std::max(worst_after, std::fabs(tr.err[j][k]));
    }
    EXPECT_LT(worst_after, 0.02 * e0) << "target " << j;
    std::printf("flexible plant, target %d: max |e| after 0.01 orbit = %.3g of |e0|\n", j, worst_after / e0);
  }
  EXPECT_LE(tr.max_residual, 0.02) << "energy residual with the controller on";
  std::printf("flexible plant with control: max |E - E0 - W| = %.3g J\n", tr.max_residual);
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
  EXPECT_GT(ctl.saturated_count(0), 0);
  EXPECT_EQ(ctl.first_saturation(0), 0.0);
  EXPECT_EQ(ctl.saturated_count(1), 0);
}

TEST(Control, GainsFromSettlingTime) {
  double kp, kv;
  critically_damped_gains(22.2, &kp, &kv);
  const double w = 5.8335 / 22.2;
  EXPECT_DOUBLE_EQ(kp, w * w);
  EXPECT_DOUBLE_EQ(kv, 2 * w);
  // (1 + x) exp(-x) = 0.02 at x = 5.8335: the 2 % settling time
  EXPECT_NEAR((1 + 5.8335) * std::exp(-5.8335), 0.02, 1e-5);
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

TEST(Control, ControlledCoordinatesMustBeActuated) {
  SystemDesc d = fig8(true);
  d.units[0].length.mode = CoordMode::Locked;
  const Model m = Model::build(d);
  EXPECT_THROW(Controller(m, fig8_control(20)), ControlError);
}

}  // namespace
}  // namespace flexsim
