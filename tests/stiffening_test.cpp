// Geometric stiffening and spin-up profiles (MODEL.md §2a, §4): the rate-ramp profile against
// its closed form, the energy balance of a stiffened maneuver, and the Kane-Ryan-Banerjee spin-up
// beam (scenes/spinup_beam.yaml): bounded with stiffening, its tip minimum near the nonlinear
// beam references, converging in the mode count; diverging without.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "flexsim/integrator.hpp"
#include "flexsim/scene.hpp"

namespace flexsim {
namespace {

constexpr double kPi = 3.14159265358979323846;

// ---- the rate profile ------------------------------------------------------------------------

TEST(RateRamps, ProfileIsTheSineRampOfTheRateAndItsIntegral) {
  // Omega(t) = (Omega_s/T)(t - (T/2 pi) sin(2 pi t/T)) for t in [t0, t0 + T], then Omega_s; q its
  // integral (closed form: (Omega_s/T)(t^2/2 - (T/2 pi)^2 (1 - cos(2 pi t/T)))), q'' zero at both
  // ends of the phase.  A second phase brings the rate back down.
  Profile p;
  p.q0 = 0.3;
  p.rate_ramps = {{2, 15, 6.0}, {20, 5, -2.0}};
  const double T = 15, W = 6, t0 = 2;
  auto omega = [&](double tau) { return W / T * (tau - T / (2 * kPi) * std::sin(2 * kPi * tau / T)); };
  auto angle = [&](double tau) {
    const double c = T / (2 * kPi);
    return W / T * (tau * tau / 2 - c * c * (1 - std::cos(2 * kPi * tau / T)));
  };
  for (double t = 0; t <= 30; t += 0.37) {
    double q = 0, qd = 0, qdd = 0;
    p.eval(t, &q, &qd, &qdd);
    double eq = 0.3, er = 0, ea = 0;
    const double tau = std::clamp(t - t0, 0.0, T);
    eq += angle(tau) + (t > t0 + T ? W * (t - t0 - T) : 0.0);
    er += omega(tau);
    ea += (t > t0 && t < t0 + T) ? W / T * (1 - std::cos(2 * kPi * tau / T)) : 0.0;
    if (t > 20) {   // the second phase: 2 rad/s down over 5 s
      const double s = std::min(t - 20, 5.0), k = -2.0 / 5, w = 2 * kPi / 5;
      eq += k * (s * s / 2 - (1 - std::cos(w * s)) / (w * w)) + (t > 25 ? -2.0 * (t - 25) : 0.0);
      er += k * (s - std::sin(w * s) / w);
      ea += t < 25 ? k * (1 - std::cos(w * s)) : 0.0;
    }
    EXPECT_NEAR(q, eq, 1e-12 * (1 + std::fabs(eq))) << "t = " << t;
    EXPECT_NEAR(qd, er, 1e-13 * (1 + std::fabs(er))) << "t = " << t;
    EXPECT_NEAR(qdd, ea, 1e-13) << "t = " << t;
  }
  // zero acceleration and continuous rate at the ends of each phase
  for (double te : {2.0, 17.0, 20.0, 25.0}) {
    double qdd = 1;
    p.eval(te, nullptr, nullptr, &qdd);
    EXPECT_NEAR(qdd, 0, 1e-14) << "t = " << te;
    double qm = 0, qp = 0, rm = 0, rp = 0;
    p.eval(te - 1e-9, &qm, &rm, nullptr);
    p.eval(te + 1e-9, &qp, &rp, nullptr);
    EXPECT_NEAR(rm, rp, 1e-8) << "t = " << te;
  }
  // the rate's integral by quadrature (Simpson on 3000 intervals) equals q
  double integral = 0;
  const int N = 3000;
  for (int i = 0; i <= N; ++i) {
    double r = 0;
    p.eval(30.0 * i / N, nullptr, &r, nullptr);
    integral += (i == 0 || i == N ? 1 : (i % 2 ? 4 : 2)) * r;
  }
  integral *= 30.0 / N / 3;
  double q30 = 0;
  p.eval(30, &q30, nullptr, nullptr);
  EXPECT_NEAR(q30 - 0.3, integral, 1e-9);
}

TEST(RateRamps, CheckProfileKeepsTheRampRulesInOnePlace) {
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const ModelError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message([] {
              check_profile(0, {}, "x.initial", "x.ramps", -INFINITY, INFINITY, {{-1, 2, 1}}, "x.rate_ramps");
            }).find("x.rate_ramps[0]"),
            std::string::npos);
  EXPECT_NE(message([] {
              check_profile(0, {}, "x.initial", "x.ramps", -INFINITY, INFINITY, {{0, 2, 1}, {1, 2, 1}}, "x.rate_ramps");
            }).find("overlaps"),
            std::string::npos);
  EXPECT_NE(message([] {
              check_profile(0, {{0, 1, 1}}, "x.initial", "x.ramps", -INFINITY, INFINITY, {{2, 2, 1}}, "x.rate_ramps");
            }).find("not both"),
            std::string::npos);
  // a bounded coordinate: it must come to rest, and inside its range (here [0, 10])
  EXPECT_NE(message([] {
              check_profile(5, {}, "l.initial", "l.ramps", 0, 10, {{0, 2, 1}}, "l.rate_ramps");
            }).find("come to rest"),
            std::string::npos);
  // 1 m/s over 2 s and back over 2 s: q rises by 1 + 1 = 2 m, from 9 m past 10
  EXPECT_NE(message([] {
              check_profile(9, {}, "l.initial", "l.ramps", 0, 10, {{0, 2, 1}, {2, 2, -1}}, "l.rate_ramps");
            }).find("l.rate_ramps[1]"),
            std::string::npos);
  EXPECT_EQ(message([] {
              check_profile(5, {}, "l.initial", "l.ramps", 0, 10, {{0, 2, 1}, {2, 2, -1}}, "l.rate_ramps");
            }),
            "");
  // a reversal inside a phase: +1 m/s, then -2 m/s of change (the rate crosses zero halfway, where
  // q peaks at 1 + 1/2 + 2/pi^2 = 1.70 m above its start), then +1 back to rest.  The phases' ends
  // are at 8.5 + (1, 1, 0) m, inside [0, 10]; the peak, 10.2 m, is not.
  EXPECT_NE(message([] {
              check_profile(8.5, {}, "l.initial", "l.ramps", 0, 10, {{0, 2, 1}, {2, 2, -2}, {4, 2, 1}}, "l.rate_ramps");
            }).find("l.rate_ramps[1]"),
            std::string::npos);
  EXPECT_EQ(message([] {
              check_profile(8.2, {}, "l.initial", "l.ramps", 0, 10, {{0, 2, 1}, {2, 2, -2}, {4, 2, 1}}, "l.rate_ramps");
            }),
            "");
}

// ---- the spin-up beam ------------------------------------------------------------------------

std::string scene_path() { return std::string(FLEXSIM_SOURCE_DIR) + "/scenes/spinup_beam.yaml"; }

struct SpinRun {
  double t_min = 0, tip_min = 0, tip_max_abs = 0, tip_after = 0;   // tip_after: max |tip| over t >= 20 s
  double max_residual = 0, E_scale = 0;
  bool diverged = false;
};

SpinRun spin_up(int modes, bool stiffening, double t_end, double rtol = 1e-10) {
  Scene s = load_scene(scene_path());
  s.system.units[0].modes = modes;
  s.system.units[0].slewing.stiffening = stiffening ? 1 : 0;
  const Model m = Model::build(s.system);
  Plant plant(m);
  IntegratorOptions opt;
  opt.rtol = rtol;
  SpinRun out;
  std::vector<double> q(m.n), qd(m.n);
  const int d0 = m.find("delta_1_1");
  double E0 = 0;
  bool first = true;
  try {
    integrate(plant, t_end, 0.05, opt, [&](double t, const double* y) {
      plant.full_state(t, y, q.data(), qd.data());
      double tip = 0;
      for (int j = 0; j < modes; ++j) tip += q[d0 + j];   // phi_j(1) = 1: v(l) in the rotating frame
      if (tip < out.tip_min) {
        out.tip_min = tip;
        out.t_min = t;
      }
      out.tip_max_abs = std::max(out.tip_max_abs, std::fabs(tip));
      if (t >= 20) out.tip_after = std::max(out.tip_after, std::fabs(tip));
      const EnergyTerms e = plant.energy(t, y);
      if (first) E0 = e.E_rel, first = false;
      out.E_scale = std::max(out.E_scale, std::fabs(e.E_rel));
      out.max_residual = std::max(out.max_residual, std::fabs(e.E_rel - E0 - y[plant.size() - 1]));
      if (std::fabs(tip) > 100) throw std::runtime_error("diverged");
    });
  } catch (const std::exception&) {
    out.diverged = true;
  }
  return out;
}

TEST(SpinUpBeam, StiffenedTipDipsToTheReferenceAndReturns) {
  // Kane, Ryan, Banerjee (1987): tip minimum about -0.574 m (nonlinear beam elements: -0.5752 m
  // with 10, -0.5724 m with 20); the assumed-mode model with 4 modes gives it within 3 %.  (With
  // 4 modes the second-order terms turn M~ indefinite at a tip deflection of 0.37 m, t = 4.44 s:
  // the multiplier solver stops there; the articulated one, which the model chooses for a
  // stiffened member, needs only the constant modal block definite: docs/accuracy.md.)
  const SpinRun r = spin_up(4, true, 30);
  ASSERT_FALSE(r.diverged);
  std::printf(
      "spin-up beam, 4 modes, stiffened: tip minimum %.5f m at t = %.2f s, max |tip| after 20 s %.4f m, "
      "max |E - E0 - W| = %.3g J of %.3g J\n",
      r.tip_min, r.t_min, r.tip_after, r.max_residual, r.E_scale);
  EXPECT_NEAR(r.tip_min, -0.574, 0.03 * 0.574);
  EXPECT_GT(r.t_min, 5);
  EXPECT_LT(r.t_min, 15);   // during the spin-up
  // after the spin-up (constant 6 rad/s from 15 s) the beam oscillates about the small static
  // deflection of the rotating cantilever: well under a tenth of the dip
  EXPECT_LT(r.tip_after, 0.1 * 0.574);
  // the work of the hub's constraint torque balances the energy: E - E0 - W is integration error,
  // measured 1.7e-9 J here (4 modes; 3.8e-8 J with 1 mode) at rtol 1e-10 on E ~ 7e3 J; bound
  // 1e3 J x rtol, 2.6x over the 1-mode run
  EXPECT_LT(r.max_residual, 1e3 * 1e-10);
}

TEST(SpinUpBeam, ConvergesWithTheModeCount) {
  std::vector<double> minima;
  for (int s = 1; s <= 4; ++s) {
    const SpinRun r = spin_up(s, true, 15);
    ASSERT_FALSE(r.diverged) << s << " modes";
    minima.push_back(r.tip_min);
    std::printf("spin-up beam, %d mode(s): tip minimum %.6f m at t = %.2f s\n", s, r.tip_min, r.t_min);
  }
  // the change from 2 to 3 modes is well below that from 1 to 2, and below 0.5 % of the dip, and
  // that from 3 to 4 well below that from 2 to 3 (measured: 4.7e-3 m, 8.9e-4 m, then 1.06e-4 m:
  // ratios 0.19 and 0.12); each minimum within the 3 % band of -0.574 m.  The 4-mode run needs
  // the articulated solver (its M~ turns indefinite at t = 4.44 s: docs/accuracy.md).
  EXPECT_LT(std::fabs(minima[2] - minima[1]), 0.25 * std::fabs(minima[1] - minima[0]));
  EXPECT_LT(std::fabs(minima[2] - minima[1]), 0.005 * 0.574);
  EXPECT_LT(std::fabs(minima[3] - minima[2]), 0.25 * std::fabs(minima[2] - minima[1]));
  for (double t : minima) EXPECT_NEAR(t, -0.574, 0.03 * 0.574);
}

TEST(SpinUpBeam, DivergesWithoutStiffening) {
  // The paper's small-slope model: the spin softens the beam by Omega^2 and nothing stiffens it;
  // past the first bending frequency (3.8 rad/s, reached at t = 10.7 s) the tip runs away.
  const SpinRun r = spin_up(1, false, 30);
  std::printf("spin-up beam, 1 mode, unstiffened: max |tip| %.3g m%s\n", r.tip_max_abs,
              r.diverged ? " (stopped at 100 m)" : "");
  EXPECT_GT(r.tip_max_abs, 100 * 0.574);
}

}   // namespace
}   // namespace flexsim
