// The scene's stiffness and `integrator: auto` (runtime/simulation/stiffness.cpp): the spectral
// radius by power iteration against a closed form and against the eigenvalues of a dense
// Jacobian built here by central differences, and the four branches of the rule.
#include "flexsim/stiffness.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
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

// The four branches: non-stiff small (case 1: adams), stiff small (joint_1e12: bdf), non-stiff
// large (the 100-unit arm, 409 states: adams-fp), stiff large (the same arm asked for a row
// only every 50 s: its 41 rad/s would turn 2000 rad between rows: bdf-spgmr).
TEST(ChooseMethod, TheRuleOfStiffnessAndSize) {
  const auto choose = [](const char* file, double output_dt) {
    const Scene s = scene(file);
    ScenePlant p(s);
    return choose_method(p.plant, output_dt > 0 ? output_dt : s.simulation.output_dt);
  };
  const MethodChoice c1 = choose("case1.yaml", 0);
  EXPECT_EQ(c1.method, Method::Adams) << c1.reason;
  EXPECT_NEAR(c1.rho_output_dt, 2 * c1.rho, 1e-12 * c1.rho);
  EXPECT_EQ(choose("stress/joint_1e12.yaml", 0).method, Method::BdfDense);
  const MethodChoice arm = choose("stress/arm_100.yaml", 0);
  EXPECT_EQ(arm.method, Method::AdamsFixedPoint) << arm.reason;
  EXPECT_EQ(choose("stress/arm_100.yaml", 50).method, Method::BdfSpgmr);
  EXPECT_NE(arm.reason.find("non-stiff"), std::string::npos) << arm.reason;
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
  EXPECT_NE(j.find("\"integrator_auto\": \"rho * output_dt = 39."), std::string::npos) << j.substr(0, 800);
  // a named method: no choice recorded
  s.simulation.integrator = "bdf";
  Simulation named(s.system, s.control, s.simulation);
  EXPECT_EQ(named.method_choice().rho, 0);
  EXPECT_NE(named.run_json(RunSource{}).find("\"integrator_auto\": null"), std::string::npos);
}

}  // namespace
