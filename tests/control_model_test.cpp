// The controller's own model (control.model, docs/control.md "The control loop"): on spatial
// scenes (the spatial rigid model of the changed description), and as the model the vibration
// design (control.vibration) linearizes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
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

std::string file_text(const std::string& relative) {
  std::ifstream in(std::string(FLEXSIM_SOURCE_DIR) + "/" + relative);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

/// The scene's text with `extra` after the line `at` (which must be there).
std::string with(std::string text, const std::string& at, const std::string& extra) {
  const std::size_t i = text.find(at);
  EXPECT_NE(i, std::string::npos) << at;
  return i == std::string::npos ? text : text.insert(i + at.size(), extra);
}

using Rows = TextRun;

Rows run(const std::string& text) { return run_text(text, "model.yaml"); }

// Spatial: scenes/spatial/free_arm_control.yaml with `model: {}` or with changes to the scene's
// own values (a payload mass, a hub inertia given by index) is the scene's run bit for bit; a
// heavier payload in the model changes it.
TEST(SpatialControlModel, NoMismatchIsTheSceneRunBitForBit) {
  const std::string scene = file_text("scenes/spatial/free_arm_control.yaml"), at = "  settling_time: 4\n";
  const Rows plain = run(scene);
  EXPECT_TRUE(same_bits(run(with(scene, at, "  model: {}\n")), plain));
  EXPECT_TRUE(same_bits(
      run(with(scene, at, "  model:\n    units[2].payload.mass: 30\n    platform.hub.inertia[0]: 800\n")), plain));
  const Rows heavier = run(with(scene, at, "  model:\n    units[2].payload.mass: 45\n"));
  const std::vector<double> a = heavier.column("alpha_deg_3"), b = plain.column("alpha_deg_3");
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::fabs(a[i] - b[i]));
  EXPECT_GT(d, 1e-3);   // deg
}

// A spatial scene's control.model is read and built as a spatial scene: a KEY_PATH it does not
// take, or a change only the planar model runs (longitudinal modes), is refused at its key with
// the reason (tests/scenes/bad/control_model_spatial_*.yaml; scene_test and cli_test check the
// key, the line, exit 2 and that nothing is written).
TEST(SpatialControlModel, AChangeTheSpatialSceneDoesNotTakeIsRefusedWithItsReason) {
  const auto refusal = [](const std::string& file) -> std::string {
    try {
      load_scene(std::string(FLEXSIM_SOURCE_DIR) + "/tests/scenes/bad/" + file);
    } catch (const SceneError& e) {
      return e.key + ": " + e.reason;
    }
    return "loaded";
  };
  EXPECT_EQ(refusal("control_model_spatial_not_a_key.yaml"),
            "control.model.platform.hub.masss: unknown key (did you mean `mass`?)");
  EXPECT_EQ(refusal("control_model_spatial_planar_only.yaml"),
            "control.model: the controller's model: units[0].longitudinal_modes: the spatial model has no "
            "longitudinal modes so far");
}

/// A rigid spatial ground arm without gravity turning about z (one unit, no modes: M constant,
/// no Coriolis term), its payload `payload` kg, the controller's model's `model` kg, alpha_1
/// from 10 deg to 0 with K_p = K_v = 4.
std::string rigid_arm(double payload, double model) {
  return "model: spatial\n"
         "environment: {type: ground}\n"
         "units:\n"
         "  - joint: {axis: z}\n"
         "    slewing: {mass: 20, length: 2, EI: 1e4}\n"
         "    payload: {mass: " +
         std::to_string(payload) +
         "}\n"
         "    alpha: {initial_deg: 10, mode: actuated}\n"
         "control:\n"
         "  model:\n"
         "    units[0].payload.mass: " +
         std::to_string(model) +
         "\n"
         "  coordinates:\n"
         "    alpha_1: {desired_deg: 0, kp: 4, kv: 4}\n"
         "simulation: {t_end: 6, output_dt: 0.05, integrator: dopri5, rtol: 1e-10}\n";
}

// A mis-modelled inertia on a rigid plant: the law asks u = M^ (q''_d + K_v e' + K_p e) of the
// model's inertia M^, the plant answers q'' = u / M, so the error e = q_d - q obeys
// e'' + r K_v e' + r K_p e = 0 with r = M^ / M (M = m L^2 / 3 + m_p L^2 about the joint):
// a heavier model (r > 1) overdamps the critically damped loop, a lighter one (r < 1) overshoots.
// The err column against that closed form, from e(0) = -10 deg, e'(0) = 0.
TEST(SpatialControlModel, AMisModelledPayloadGivesTheErrorOfItsInertiaRatio) {
  const double m = 20, L = 2, mp = 10, kp = 4, kv = 4, e0 = -10;
  for (double model : {15.0, 5.0}) {
    const double r = (m * L * L / 3 + model * L * L) / (m * L * L / 3 + mp * L * L);
    // roots of s^2 + r K_v s + r K_p: e(t) = e0 (s2 e^{s1 t} - s1 e^{s2 t}) / (s2 - s1)
    const std::complex<double> root = std::sqrt(std::complex<double>(r * r * kv * kv - 4 * r * kp, 0));
    const std::complex<double> s1 = (-r * kv + root) / 2.0, s2 = (-r * kv - root) / 2.0;
    const Rows rows = run(rigid_arm(mp, model));
    const std::vector<double> t = rows.column("t"), err = rows.column("err_alpha_deg_1");
    double worst = 0, most = e0;   // most: the largest err, > 0 past q_d
    for (std::size_t i = 0; i < t.size(); ++i) {
      const double e = (e0 * (s2 * std::exp(s1 * t[i]) - s1 * std::exp(s2 * t[i])) / (s2 - s1)).real();
      worst = std::max(worst, std::fabs(err[i] - e));
      most = std::max(most, err[i]);
    }
    std::printf("model %g kg: r = %.3f, largest |err - closed form| %.3g deg, largest err %.4g deg\n", model, r, worst,
                most);
    EXPECT_LT(worst, 1e3 * 1e-10 * std::fabs(e0)) << "model " << model << " kg, r = " << r;   // 1e3 rtol of e0
    if (r < 1) {
      EXPECT_GT(most, 0) << "a lighter model overshoots";   // (by 0.82 % of e0 at r = 0.7: zeta 0.84)
    } else {
      EXPECT_LE(most, 0) << "a heavier model does not";
    }
  }
}

/// tests/scenes/shaping/slew.yaml with control.vibration `vibration` and control.model `model`
/// (empty: none), over 1 s.
Simulation* vibration_run(const std::string& vibration, const std::string& model, Scene* keep) {
  std::string text = with(file_text("tests/scenes/shaping/slew.yaml"), "  settling_time: 0.1\n",
                          "  vibration: " + vibration + "\n" + model);
  text = text.replace(text.find("t_end: 8"), 8, "t_end: 1");
  *keep = parse_scene(text, "slew.yaml");
  return new Simulation(keep->system, keep->control, keep->simulation);
}

bool same_bits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

// The vibration design (LQR, rate feedback) on the controller's model: with no mismatch the
// gains and the run are the plant's bit for bit; with a stiffer link in the model (which the
// feedback linearization, designed on the rigid model, does not see) the gains differ, and
// vibration.json says which model the design was on.
TEST(VibrationOnControlModel, TheDesignIsTheControllersModel) {
  for (const std::string v : {"{type: lqr}", "{type: rate_feedback, gain: 4}"}) {
    Scene a, b, c;
    std::unique_ptr<Simulation> plant(vibration_run(v, "", &a));
    std::unique_ptr<Simulation> same(vibration_run(v, "  model:\n    units[0].slewing.EI: 5.5e5\n", &b));
    std::unique_ptr<Simulation> stiffer(vibration_run(v, "  model:\n    units[0].slewing.EI: 8e5\n", &c));
    ASSERT_TRUE(plant->vibration() && same->vibration() && stiffer->vibration()) << v;
    EXPECT_EQ(plant->vibration()->json()["design_model"], "plant");
    EXPECT_EQ(same->vibration()->json()["design_model"], "control.model");
    EXPECT_EQ(stiffer->vibration()->json()["design_model"], "control.model");
    EXPECT_TRUE(same_bits(plant->vibration()->gain(), same->vibration()->gain())) << v;
    EXPECT_FALSE(same_bits(plant->vibration()->gain(), stiffer->vibration()->gain())) << v;
    // the model's first elastic root is the stiffer link's: its frequency higher than the plant's
    const double w_plant = plant->vibration()->lightly_damped().at(0).first->omega;
    const double w_model = stiffer->vibration()->lightly_damped().at(0).first->omega;
    EXPECT_GT(w_model, w_plant * 1.1) << v;
    for (Simulation* s : {plant.get(), same.get()}) EXPECT_EQ(s->run_to_end(), RunStatus::Completed) << s->failure();
    EXPECT_TRUE(same_bits(Rows{plant->rows(), plant->columns()}, Rows{same->rows(), same->columns()})) << v;
  }
}

}   // namespace
}   // namespace flexsim
