// The scene's stiffness and `integrator: auto` (runtime/integration/stiffness.cpp): the spectral
// radius by power iteration against a closed form and against the eigenvalues of a dense
// Jacobian built here by central differences; the rule on closed-form spectra (a damped
// oscillator); the dense spectrum against a damped cantilever's closed form; the dominant
// eigenvalue of the large-system rule against the dense spectrum; and the choices the
// measurements of docs/numerics.md ("Stiffness") call for.
#include "flexsim/stiffness.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <filesystem>
#include <string>
#include <vector>

#include "flexsim/run.hpp"
#include "flexsim/scene.hpp"

namespace {

namespace fs = std::filesystem;
using namespace flexsim;

Scene scene(const char* file) { return load_scene((fs::path(FLEXSIM_SOURCE_DIR) / "scenes" / file).string()); }

// The plant of a scene with its controller's forces, as a run sees it.
struct ScenePlant {
  explicit ScenePlant(const Scene& s) : model(Model::build(s.system)), plant(model) {
    if (s.control) {
      controller.emplace(model, *s.control);
      plant.extra_forces = [this](double t, const double* q, const double* qd, double* Q) {
        controller->apply(t, q, qd, Q);
      };
    }
  }
  Model model;
  Plant plant;
  std::optional<Controller> controller;
};

// max |eig(J)| of the Jacobian at t = 0, J by central differences column by column (the
// independent computation: no power iteration, Eigen's dense eigenvalue solver).
double dense_spectral_radius(Plant& plant) {
  const int n = plant.size();
  const std::vector<double> y0 = plant.initial_state(), D = plant.state_scale();
  Eigen::MatrixXd J(n, n);
  std::vector<double> y(y0), fp(n), fm(n);
  for (int j = 0; j < n; ++j) {
    const double h = 1e-5 * D[j];
    y[j] = y0[j] + h;
    plant.rhs(0, y.data(), fp.data());
    y[j] = y0[j] - h;
    plant.rhs(0, y.data(), fm.data());
    y[j] = y0[j];
    for (int i = 0; i < n; ++i) J(i, j) = (fp[i] - fm[i]) / (2 * h);
  }
  return J.eigenvalues().cwiseAbs().maxCoeff();
}

// The cantilever of MODEL.md §8 (one mode, the exact shape): J has +-i omega and 0, J^2 is
// -omega^2 on the mode's plane, so the iteration gives omega to the forward difference's error
// (eps = 1e-6 of the nominal sizes; measured 2.1e-8 relative): bound 1e-6 relative, 50x.
TEST(SpectralRadius, CantileverClosedForm) {
  const Scene s = scene("cantilever.yaml");
  ScenePlant p(s);
  const double lam = 1.87510406871196116645;
  const double exact = lam * lam * std::sqrt(5.5e5 / (200 / 7.5 * std::pow(7.5, 4)));
  const double rho = spectral_radius(p.plant);
  EXPECT_NEAR(rho, exact, 1e-6 * exact);
  std::printf("cantilever: rho %.10g, closed form %.10g\n", rho, exact);
}

// Case 1 (undamped, 13 states), Fig. 8 (the controller's closed loop: a real eigenvalue near
// -654 1/s, not a natural frequency) and the 1e12 N m/rad joint (4e4 rad/s).  The power
// iteration's growth converges as (|lambda_2| / |lambda_1|)^2 per iteration, so what is left
// is the forward difference's error (measured 2.5e-8, 1.9e-9 and 1.6e-6: the 1e12 joint's
// stiffness against a perturbation of 1e-6 of the nominal sizes).  Bound 1e-4, 60x over the
// worst; the rule itself needs far less (a factor 25 separates its threshold from the nearest
// scene on either side: joint_1e8 at 40, joint_1e12 at 4000).  A planted bug (J u without the
// D^-1 of the nominal sizes) gives 0.045 for case 1 and fails both tests.
TEST(SpectralRadius, AgreesWithTheEigenvaluesOfADenseJacobian) {
  for (const char* file : {"case1.yaml", "fig8.yaml", "stress/joint_1e12.yaml"}) {
    const Scene s = scene(file);
    ScenePlant p(s);
    const double rho = spectral_radius(p.plant), dense = dense_spectral_radius(p.plant);
    EXPECT_NEAR(rho, dense, 1e-4 * dense) << file;
    std::printf("%-24s rho %.8g, dense Jacobian %.8g (%.1e apart)\n", file, rho, dense, std::fabs(rho / dense - 1));
  }
}

// The rule on the closed-form eigenvalues of x'' + 2 zeta w x' + w^2 x = 0,
// lambda = w (-zeta +- sqrt(zeta^2 - 1)), w = 1e4 rad/s, rows every 0.1 s (w * output_dt = 1000,
// where the old rule rho * output_dt > 1000 sat).  Undamped: +-i w persists, every method must
// resolve it: ratio 1, non-stiff.  Lightly damped (zeta = 1e-4: -Re(lambda) output_dt = 0.1 < 1)
// still persists.  Heavily damped (zeta = 10): -2e5 and -500 1/s both gone within a row, so
// nothing faster than the output's 10 1/s needs resolving: ratio 1.9990e4, stiff.
// Overdamped but slow (zeta = 10, w = 1 rad/s): -20 and -0.05 1/s, ratio 2, non-stiff.
TEST(StiffnessRule, DampedOscillatorClosedForm) {
  const auto pair = [](double w, double zeta) {
    const std::complex<double> root = std::sqrt(std::complex<double>(zeta * zeta - 1));
    return std::vector<std::complex<double>>{w * (-zeta + root), w * (-zeta - root), 0.0};
  };
  const double dt = 0.1;
  const Stiffness undamped = classify_spectrum(pair(1e4, 0), dt);
  EXPECT_NEAR(undamped.rho, 1e4, 1e-12 * 1e4);
  EXPECT_NEAR(undamped.ratio, 1, 1e-12);
  EXPECT_FALSE(undamped.stiff);
  const Stiffness light = classify_spectrum(pair(1e4, 1e-4), dt);
  EXPECT_NEAR(light.omega_resolve, 1e4, 1e-9);
  EXPECT_FALSE(light.stiff);
  const Stiffness heavy = classify_spectrum(pair(1e4, 10), dt);
  const double fast = 1e4 * (10 + std::sqrt(99.0));
  EXPECT_NEAR(heavy.rho, fast, 1e-12 * fast);
  EXPECT_NEAR(heavy.omega_resolve, 1 / dt, 1e-12);
  EXPECT_NEAR(heavy.ratio, fast * dt, 1e-9 * fast * dt);
  EXPECT_TRUE(heavy.stiff);
  const Stiffness slow = classify_spectrum(pair(1, 10), dt);
  EXPECT_NEAR(slow.ratio, (10 + std::sqrt(99.0)) * dt, 1e-12);
  EXPECT_FALSE(slow.stiff);
  // the dominant eigenvalue alone (the large-system rule): the same verdicts
  EXPECT_FALSE(classify_dominant({0, 1e4}, dt).stiff);
  EXPECT_FALSE(classify_dominant({-1, 1e4}, dt).stiff);
  EXPECT_TRUE(classify_dominant(-fast, dt).stiff);
  EXPECT_NEAR(classify_dominant(-fast, dt).ratio, fast * dt, 1e-9 * fast * dt);
}

// The cantilever (one exact clamped-free mode, w = 8.977 rad/s, MODEL.md §8) with a modal damper
// c = 2 zeta w m_q, m_q = m / 4 (the clamped-free shape cosh - cos - sigma (sinh - sin) has
// the integral of phi^2 over the unit length 1 and phi(1) = 2; the model's is 1 at the tip):
// jacobian_spectrum() against the closed-form pair, and `auto` on it.  What is left is the
// forward difference's error (eps = 1e-6 of the nominal sizes; the model is not linear in delta):
// measured 3.3e-8 of rho at zeta = 0.1, 4e-9 undamped, 3e-11 at zeta = 1000; bound 1e-6 of
// rho, 30x.  Undamped: ratio 1, non-stiff at any output step; with rows every 100 s (898 rad a
// row) adams, every 1000 s (8977 rad a row, more than kUnfollowedTurn) dense bdf.  zeta = 1000 (-17954 and -0.0045 1/s) at the scene's 0.01 s: ratio 179.5, bdf.
TEST(JacobianSpectrum, DampedCantileverClosedForm) {
  const double lam = 1.87510406871196116645, m = 200, mq = m / 4;
  const double w = lam * lam * std::sqrt(5.5e5 / (m / 7.5 * std::pow(7.5, 4)));
  for (double zeta : {0.0, 0.1, 1000.0}) {
    Scene s = scene("cantilever.yaml");
    s.system.units[0].modal_damping = {2 * zeta * w * mq};
    ScenePlant p(s);
    std::vector<std::complex<double>> ev = jacobian_spectrum(p.plant);
    ASSERT_EQ(ev.size(), 3u);
    std::sort(ev.begin(), ev.end(), [](auto x, auto y) { return std::abs(x) > std::abs(y); });
    const std::complex<double> root = std::sqrt(std::complex<double>(zeta * zeta - 1));
    std::vector<std::complex<double>> exact{w * (-zeta + root), w * (-zeta - root)};
    std::sort(exact.begin(), exact.end(), [](auto x, auto y) { return std::abs(x) > std::abs(y); });
    const double rho = std::abs(exact[0]);
    for (int k = 0; k < 2; ++k) {
      // a pair: match either member
      const double d = std::min(std::abs(ev[k] - exact[k]), std::abs(ev[k] - std::conj(exact[k])));
      EXPECT_LT(d, 1e-6 * rho) << "zeta " << zeta << " eigenvalue " << k;
      std::printf("zeta %-6g eigenvalue %.10g %+.10gi, closed form %.10g %+.10gi (%.1e of rho)\n", zeta, ev[k].real(),
                  ev[k].imag(), exact[k].real(), exact[k].imag(), d / rho);
    }
    EXPECT_LT(std::abs(ev[2]), 1e-6 * rho);   // the work W: no dynamics
    if (zeta == 0) {
      // ratio 1 at any output step; the motion's turn between rows decides Adams or BDF
      const MethodChoice c100 = choose_method(p.plant, 100), c1000 = choose_method(p.plant, 1000);
      EXPECT_NEAR(c1000.ratio, 1, 1e-9);
      EXPECT_EQ(c100.method, Method::Adams) << c100.reason;   // 898 rad a row
      EXPECT_EQ(c1000.method, Method::BdfDense) << c1000.reason;   // 8977 rad a row
      EXPECT_NE(c1000.reason.find("non-stiff"), std::string::npos) << c1000.reason;
    }
    if (zeta == 1000) {
      const MethodChoice c = choose_method(p.plant, s.simulation.output_dt);
      EXPECT_EQ(c.method, Method::BdfDense) << c.reason;
      EXPECT_NEAR(c.ratio, 2 * zeta * w * s.simulation.output_dt, 1e-3 * c.ratio);
    }
  }
}

// The dominant eigenvalue of the large-system rule (power iteration and a Rayleigh-Ritz step)
// against the dense spectrum (all eigenvalues, the other path of this file: its own check is the
// closed form above): an undamped pair (joint_1e12's rotor, 4e4 rad/s) and real decays (Fig. 8's
// closed loop, -653 1/s; joint_1e8 with a 2.5e6 N m s/rad damper, -3916 1/s).  Power iteration
// on J^2 converges as (|lambda_2| / |lambda_1|)^2 per iteration (these scenes: 1e-3 or less
// after 40), so what is left is the differences' error, amplified for the damped joint's
// nearly parallel eigenvectors: measured 4.0e-6, 1.5e-9 and 4.0e-5 of rho (the undamped pair's
// real part 6e-8 of rho).  Bound 1e-3 of rho, 25x over the worst; the rule needs far less (its
// decisions on the measured scenes sit a factor 4 or more from its thresholds).
TEST(DominantEigenvalue, AgreesWithTheDenseSpectrum) {
  for (const char* file : {"stress/joint_1e12.yaml", "fig8.yaml", "stress/joint_1e8.yaml"}) {
    Scene s = scene(file);
    if (std::string(file) == "stress/joint_1e8.yaml") s.system.units[0].joint.damping = 2.5e6;
    ScenePlant p(s);
    const std::complex<double> dom = dominant_eigenvalue(p.plant);
    std::vector<std::complex<double>> ev = jacobian_spectrum(p.plant);
    const auto top = *std::max_element(ev.begin(), ev.end(), [](auto x, auto y) {
      return std::abs(x) < std::abs(y) || (std::abs(x) == std::abs(y) && x.imag() < y.imag());
    });
    EXPECT_LT(std::abs(dom - top), 1e-3 * std::abs(top)) << file;
    std::printf("%-24s dominant %.8g %+.8gi, dense %.8g %+.8gi (%.1e of rho)\n", file, dom.real(), dom.imag(),
                top.real(), top.imag(), std::abs(dom - top) / std::abs(top));
  }
}

// What `auto` picks, as measured (docs/numerics.md, "Stiffness": CPU time and error from
// `flexsim wp`): case 1 adams; joint_1e8 with a 2.5e6 N m s/rad damper (ratio 392) bdf (6.6 ms
// against Adams' 30.6 ms over 20 s for error 1e-7) and with 7e5 (ratio 94) bdf (6.1 against
// 14.4 ms); Fig. 8 adams (ratio 22.9: Adams 1.5 times faster at error 1e-7); joint_1e12 bdf
// (ratio 1, but its rotor turns 3978 rad a row: over 20 s at rtol 1e-10 bdf 4.6 s, error 1.4e-2,
// adams 7.8 s, 1.9e-2); the 100-unit arm adams-fp; the stiff test arm (the 100-unit arm with
// every joint at 1e12 N m/rad, docs/stress.md) adams-fp by the large-system rule (its fastest
// eigenvalue persists; the old rule chose bdf-spgmr, 5.1 times slower over 0.2 s); the same
// arm with 1e8 N m/rad joints and 2.5e6 N m s/rad dampers bdf-spgmr (a decay of -3.4e4 1/s
// dominates; 8.3 times faster than adams-fp over 0.5 s at rtol 1e-8).
TEST(ChooseMethod, TheMeasuredScenes) {
  const auto choose = [](const char* file, double stiffness, double damping) {
    Scene s = scene(file);
    for (UnitDesc& u : s.system.units) {
      if (stiffness > 0) u.joint.stiffness = stiffness;
      if (damping > 0) u.joint.damping = damping;
    }
    ScenePlant p(s);
    return choose_method(p.plant, s.simulation.output_dt);
  };
  const MethodChoice c1 = choose("case1.yaml", 0, 0);
  EXPECT_EQ(c1.method, Method::Adams) << c1.reason;
  const MethodChoice j12 = choose("stress/joint_1e12.yaml", 0, 0);
  EXPECT_EQ(j12.method, Method::BdfDense) << j12.reason;
  EXPECT_NE(j12.reason.find("persistent"), std::string::npos) << j12.reason;
  EXPECT_NE(j12.reason.find("phase not followed"), std::string::npos) << j12.reason;
  const MethodChoice damped = choose("stress/joint_1e8.yaml", 0, 2.5e6);
  EXPECT_EQ(damped.method, Method::BdfDense) << damped.reason;
  EXPECT_EQ(choose("stress/joint_1e8.yaml", 0, 7e5).method, Method::BdfDense);
  const MethodChoice fig8 = choose("fig8.yaml", 0, 0);
  EXPECT_EQ(fig8.method, Method::Adams) << fig8.reason;
  const MethodChoice arm = choose("stress/arm_100.yaml", 0, 0);
  EXPECT_EQ(arm.method, Method::AdamsFixedPoint) << arm.reason;
  const MethodChoice stiff_arm = choose("stress/arm_100.yaml", 1e12, 0);
  EXPECT_EQ(stiff_arm.method, Method::AdamsFixedPoint) << stiff_arm.reason;
  EXPECT_NE(stiff_arm.reason.find("power iteration only"), std::string::npos) << stiff_arm.reason;
  EXPECT_NE(stiff_arm.reason.find("phase not followed"), std::string::npos) << stiff_arm.reason;
  const MethodChoice damped_arm = choose("stress/arm_100.yaml", 1e8, 2.5e6);
  EXPECT_EQ(damped_arm.method, Method::BdfSpgmr) << damped_arm.reason;
  std::printf("%s\n%s\n%s\n%s\n", j12.reason.c_str(), damped.reason.c_str(), stiff_arm.reason.c_str(),
              damped_arm.reason.c_str());
}

// A run asked for `auto` integrates with the chosen method, says so in run.json, and keeps
// the choice when it continues (its state names the method, not `auto`).
TEST(ChooseMethod, ARunWithAutoRecordsTheChoice) {
  Scene s = scene("case1.yaml");
  s.simulation.t_end = 4;
  s.simulation.integrator = "auto";
  Simulation run(s.system, s.control, s.simulation);
  EXPECT_EQ(run.integrator_options().method, Method::Adams);
  EXPECT_GT(run.method_choice().rho, 19);
  ASSERT_EQ(run.run_to_end(), RunStatus::Completed);
  EXPECT_EQ(run.run_state().integrator, "adams");
  const std::string j = run.run_json(RunSource{});
  EXPECT_NE(j.find("\"integrator\": \"adams\""), std::string::npos);
  EXPECT_NE(j.find("\"integrator_auto\": \"rho / omega_resolve = 19.5"), std::string::npos) << j.substr(0, 800);
  // a named method: no choice recorded
  s.simulation.integrator = "bdf";
  Simulation named(s.system, s.control, s.simulation);
  EXPECT_EQ(named.method_choice().rho, 0);
  EXPECT_NE(named.run_json(RunSource{}).find("\"integrator_auto\": null"), std::string::npos);
}

}   // namespace
