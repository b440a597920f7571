// Physical invariants over time and closed-form frequencies (MODEL.md §7, §8).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "flexsim/modes.hpp"
#include "flexsim/integrator.hpp"

namespace flexsim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180;

// The paper's data (Section IV): platform, joint, links.
Segment paper_link() { return {200, 7.5, 5.5e5, 0}; }

SystemDesc case1(CoordMode length_mode) {
  SystemDesc d;
  d.env.type = EnvType::Orbit;
  PlatformDesc p;
  p.beam = {120000, 120, 5.5e8, 0};
  p.modes = 1;
  p.pitch.mode = CoordMode::Free;
  p.pitch.initial = 30 * kDeg;
  p.deflection = {1.0};
  d.platform = p;
  d.base.s.mode = CoordMode::Locked;
  d.base.s.initial = 60;
  UnitDesc u;
  u.joint = {20, 10, false, 1e4, 0};
  u.slewing = paper_link();
  u.deployable = paper_link();
  u.modes = 1;
  u.payload = Payload{400, 0};
  u.alpha.mode = CoordMode::Locked;
  u.alpha.initial = 50 * kDeg;
  u.length.mode = length_mode;
  u.length.initial = 10;
  d.units.push_back(u);
  return d;
}

struct EnergyRun {
  double max_rel = 0;   // max |E - E0| / |E0|
  double max_residual = 0;   // max |E - E0 - W| (J)
  IntegratorStats stats;
};

EnergyRun run_energy(const SystemDesc& d, double t_end, double rtol) {
  const Model m = Model::build(d);
  Plant plant(m);
  IntegratorOptions opt;
  opt.rtol = rtol;
  EnergyRun out;
  double E0_rel = 0, E0 = 0;
  bool first = true;
  out.stats = integrate(plant, t_end, 1.0, opt, [&](double t, const double* y) {
    const EnergyTerms e = plant.energy(t, y);
    if (first) {
      E0_rel = e.E_rel;
      E0 = e.E();
      first = false;
    }
    const double W = y[plant.size() - 1];
    out.max_rel = std::max(out.max_rel, std::fabs(e.E_rel - E0_rel) / std::fabs(E0));
    out.max_residual = std::max(out.max_residual, std::fabs(e.E_rel - E0_rel - W));
  });
  return out;
}

// E - E0 - W of case 1 is the integrators' global error: it falls in proportion to rtol, at
// 0.8-1.1e8 J x rtol from rtol 1e-8 to 1e-12 with the joints locked and 2-6e7 J x rtol in the
// ramped maneuver below (E_rel ~ 7.7e5 J, V_e up to 2e4 J; the round-off of E_rel is 1e-10 J).
// Bound: 1e9 J x rtol, 10x over the worst.  A wrong energy or power term leaves a floor that
// does not fall with rtol.
constexpr double kResidualPerRtol = 1e9;   // J

TEST(EnergyConservation, Case1JointsLocked) {
  const EnergyRun r = run_energy(case1(CoordMode::Locked), 200, 1e-12);
  EXPECT_LE(r.max_residual, kResidualPerRtol * 1e-12) << "|E - E0 - W| = " << r.max_residual << " J";
  EXPECT_LE(r.max_rel, 1e-14) << "|dE/E0| = " << r.max_rel * 100 << " %";   // the paper's 1e-12 %
  // integration error: 100 times the tolerance, about 100 times the residual (measured 72)
  const EnergyRun coarse = run_energy(case1(CoordMode::Locked), 200, 1e-10);
  EXPECT_GE(coarse.max_residual, 20 * r.max_residual) << "the residual does not fall with rtol";
  std::printf(
      "case 1, 200 s, rtol 1e-12: max |dE/E0| = %.3g %%, max |E - E0 - W| = %.3g J (%.3g J at rtol 1e-10), "
      "%ld steps\n",
      r.max_rel * 100, r.max_residual, coarse.max_residual, r.stats.steps);
}

TEST(EnergyConservation, Case1WithFreeLength) {
  // The deployable segment slides freely: no mass is created or lost.  With the full 1 m
  // platform deflection it is thrown to its end stop (15 m) within 25 s, where the run
  // stops with a diagnostic (0.1 m: at 181 s); 0.01 m keeps it inside its range for 200 s.
  SystemDesc d = case1(CoordMode::Free);
  d.platform->deflection = {0.01};
  const EnergyRun r = run_energy(d, 200, 1e-12);
  EXPECT_LE(r.max_rel, 1e-12) << "|dE/E0| = " << r.max_rel * 100 << " %";
  // E - E0 - W (|dE/E0| above is of the orbit's energy, 3.5e12 J: it would let 3.5 J through)
  // falls with rtol to 8.6e-8 J at 1e-10 (2.8e-5 J at 1e-7), then rises with the steps'
  // round-off: 4.1e-8, 6.2e-8 and 1.6e-7 J at rtol 1e-11, 1e-12 and 1e-13 (1.4e5 to 3e5 steps).
  // Bound 5e-7 J, 8x over the 6.2e-8 J measured here: a wrong energy or power term of the
  // sliding segment larger than that fails it.
  EXPECT_LE(r.max_residual, 5e-7) << "|E - E0 - W| = " << r.max_residual << " J";
  std::printf("case 1 with a free length: max |dE/E0| = %.3g %%, max |E - E0 - W| = %.3g J\n", r.max_rel * 100,
              r.max_residual);
}

TEST(EnergyBalance, RampedSlewAndDeploymentBalancesTheConstraintWork) {
  SystemDesc d = case1(CoordMode::Ramps);
  d.units[0].alpha.mode = CoordMode::Ramps;
  d.units[0].alpha.ramps = {{10, 40, 30 * kDeg}};
  d.units[0].length.ramps = {{20, 30, 4.0}};
  const EnergyRun r = run_energy(d, 100, 1e-12);
  EXPECT_LE(r.max_residual, kResidualPerRtol * 1e-12) << "|E - E0 - W| = " << r.max_residual << " J";
  std::printf("ramped slew and deployment: max |E - E0 - W| = %.3g J\n", r.max_residual);
}

TEST(Profiles, SpecifiedCoordinatesFollowTheirProfilesExactly) {
  SystemDesc d = case1(CoordMode::Ramps);
  d.units[0].length.ramps = {{5, 10, 3.0}};
  const Model m = Model::build(d);
  Plant plant(m);
  IntegratorOptions opt;
  opt.rtol = 1e-8;
  const int il = m.find("length_1");
  ASSERT_GE(il, 0);
  std::vector<double> q(m.n), qd(m.n);
  integrate(plant, 20, 0.5, opt, [&](double t, const double* y) {
    plant.full_state(t, y, q.data(), qd.data());
    double expect = 10;
    const double tau = t - 5;
    if (tau >= 10) {
      expect = 13;
    } else if (tau > 0) {
      expect = 10 + 0.3 * (tau - 10 / (2 * kPi) * std::sin(2 * kPi * tau / 10));
    }
    EXPECT_NEAR(q[il], expect, 1e-12) << "t = " << t;
  });
}

// ---- closed-form frequencies (MODEL.md §8) ----------------------------------------------------

TEST(Frequencies, CantileverFirstMode) {
  SystemDesc d;
  d.env.type = EnvType::Ground;
  d.env.gravity = GravityModel::None;
  UnitDesc u;
  u.slewing = paper_link();
  u.modes = 1;
  u.alpha.mode = CoordMode::Locked;
  d.units.push_back(u);
  const Model m = Model::build(d);
  Plant plant(m);
  const std::vector<double> f = natural_frequencies(plant);
  ASSERT_EQ(f.size(), 1u);
  const double lam = 1.87510406871196116645;
  const double exact = lam * lam * std::sqrt(5.5e5 / (200 / 7.5 * std::pow(7.5, 4)));
  // the linear modal dynamics: the difference-quotient Jacobian of natural_frequencies() is exact
  // up to round-off (measured 2.2e-16; bound 1e-14, 50 eps, as the free-free mode's below)
  EXPECT_NEAR(f[0], exact, 1e-14 * exact);
  EXPECT_NEAR(f[0], 8.977, 8.977e-4);   // MODEL.md §8, within 0.01 %
}

TEST(Frequencies, PlatformFirstFreeFreeModeAndLibration) {
  SystemDesc d;
  d.env.type = EnvType::Orbit;
  PlatformDesc p;
  p.beam = {120000, 120, 5.5e8, 0};
  p.modes = 1;
  p.pitch.mode = CoordMode::Free;
  d.platform = p;
  const Model m = Model::build(d);
  Plant plant(m);
  const std::vector<double> f = natural_frequencies(plant);
  ASSERT_EQ(f.size(), 2u);
  // At pitch 0 the platform lies along the local vertical and bends along-track, where the
  // gravity gradient and the orbit's rotation together add no stiffness (Hill's equations) and
  // the Coriolis force is axial (an inextensible beam): the closed forms hold exactly for this
  // model, and what is left is the difference-quotient Jacobian of natural_frequencies().  On
  // the linear modal dynamics it is exact up to round-off (bound 1e-14, 50 eps; measured 2e-16);
  // on the tidal torque ~ sin 2 psi its central difference, step h = 1e-5 x 1e-2 rad, is short
  // by (2h)^2 / 6 in omega^2, i.e. 3.3e-15 in omega (measured 3.1e-15): bound 10x that.
  const double lam = 4.73004074486270402602, exact = lam * lam * std::sqrt(5.5e8 / (1000 * std::pow(120.0, 4)));
  EXPECT_NEAR(f[1], exact, 1e-14 * exact);
  EXPECT_NEAR(f[1], 1.1523, 1e-4);   // MODEL.md §8
  const double h = 1e-7, libration = std::sqrt(3.0) * m.n0;
  EXPECT_NEAR(f[0], libration, 10 * (2 * h) * (2 * h) / 12 * libration);
}

TEST(Frequencies, RigidPlatformLibrationPeriodIsOrbitOverRootThree) {
  // The rigid platform's pitch from the local vertical is a pendulum in 2 psi:
  // psi'' = -(3/2) n0^2 sin 2 psi, of small-amplitude period T0 = T_orbit / sqrt 3.
  SystemDesc d;
  d.env.type = EnvType::Orbit;
  PlatformDesc p;
  p.beam = {120000, 120, 5.5e8, 0};
  p.pitch.mode = CoordMode::Free;
  const double psi0 = 0.5 * kDeg;
  p.pitch.initial = psi0;
  d.platform = p;
  const Model m = Model::build(d);
  Plant plant(m);
  const std::vector<double> f = natural_frequencies(plant);
  ASSERT_EQ(f.size(), 1u);
  const double T_orbit = 2 * kPi / m.n0, T0 = T_orbit / std::sqrt(3.0), T_lib = 2 * kPi / f[0];
  // linearized at psi0: omega^2 = 3 n0^2 cos 2 psi0 (7.6e-5 off T0 at 0.5 deg).  Measured 8.3e-13
  // off that; not the difference quotient's truncation (3e-15, the free-free test above): the
  // model beyond the pendulum about a state that is not an equilibrium.  Bound 1e-11.
  EXPECT_NEAR(T_lib, T0 / std::sqrt(std::cos(2 * psi0)), 1e-11 * T0);
  EXPECT_NEAR(T_lib / 60, 53.4, 0.1);   // MODEL.md §8: 53.4 min
  // and in the time domain: a half period of the libration by zero crossings
  IntegratorOptions opt;
  opt.rtol = 1e-10;
  const double dt = 10;   // s between rows
  const int ip = m.find("pitch");
  std::vector<double> q(m.n), qd(m.n);
  double prev_t = 0, prev_pitch = 0, first_crossing = -1, second_crossing = -1;
  integrate(plant, 0.8 * T_lib, dt, opt, [&](double t, const double* y) {
    plant.full_state(t, y, q.data(), qd.data());
    const double pitch = q[ip] - q[1];
    if (t > 0 && prev_pitch > 0 && pitch <= 0 && first_crossing < 0) {
      first_crossing = prev_t + (t - prev_t) * prev_pitch / (prev_pitch - pitch);
    } else if (t > 0 && prev_pitch < 0 && pitch >= 0 && second_crossing < 0) {
      second_crossing = prev_t + (t - prev_t) * prev_pitch / (prev_pitch - pitch);
    }
    prev_t = t;
    prev_pitch = pitch;
  });
  ASSERT_GT(second_crossing, 0);
  // the pendulum's period at amplitude 2 psi0: T0 (2 / pi) K(sin psi0) = T0 / AGM(1, cos psi0)
  // (1.9e-5 over T0 at 0.5 deg)
  double a = 1, b = std::cos(psi0);
  for (int i = 0; i < 6; ++i) {
    const double an = (a + b) / 2;
    b = std::sqrt(a * b);
    a = an;
  }
  // what is left: each crossing's linear interpolation between rows, on sin(omega t) off by
  // omega^2 a b (b - a) / 6 at row distances a, b from the zero, at most omega^2 dt^3 / (36 sqrt 3);
  // twice the difference of two: 7.7e-8 T0 at most (measured 3.3e-8), and rtol 1e-10's error
  const double w = 2 * kPi / T0, interpolation = 4 * w * w * std::pow(dt, 3) / (36 * std::sqrt(3.0));
  EXPECT_NEAR(2 * (second_crossing - first_crossing), T0 / a, interpolation + 100 * opt.rtol * T0);
}

}   // namespace
}   // namespace flexsim
