// Vibration suppression (control.vibration, flexsim/vibration.hpp) and the closed-loop linear
// model: the Riccati solver against its residual and a closed form, the LQR's damping on Fig. 8
// in the linear model and the nonlinear run's decay against it, and the feedback linearization's
// roots in the closed loop of a rigid scene.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "flexsim/geometry.hpp"
#include "flexsim/riccati.hpp"
#include "flexsim/run.hpp"
#include "flexsim/scene.hpp"
#include "flexsim/vibration.hpp"
#include "peak_decay.hpp"

namespace fs = std::filesystem;
using namespace flexsim;

namespace {

Scene scene(const std::string& relative) { return load_scene((fs::path(FLEXSIM_SOURCE_DIR) / relative).string()); }

/// A^T P + P A - P B R^-1 B^T P + Q, entry by entry relative to the sum of its terms' sizes
/// (|A|^T |P| + |P| |A| + |P B| |R^-1| |B^T P| + |Q|): unchanged by a diagonal scaling of the
/// states, whatever their units.
double care_residual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                     const Eigen::MatrixXd& R, const Eigen::MatrixXd& P) {
  const Eigen::MatrixXd PB = P * B, Ri = R.inverse();
  const Eigen::MatrixXd res = A.transpose() * P + P * A - PB * Ri * PB.transpose() + Q;
  const Eigen::MatrixXd size = A.cwiseAbs().transpose() * P.cwiseAbs() + P.cwiseAbs() * A.cwiseAbs() +
                               PB.cwiseAbs() * Ri.cwiseAbs() * PB.cwiseAbs().transpose() + Q.cwiseAbs();
  double worst = 0;
  for (int i = 0; i < res.rows(); ++i) {
    for (int j = 0; j < res.cols(); ++j) worst = std::max(worst, std::fabs(res(i, j)) / size(i, j));
  }
  return worst;
}

/// The scene at `relative` with control.vibration: {type: rate_feedback, gain: G}.
Scene with_rate_feedback(const std::string& relative, double gain) {
  Scene s = scene(relative);
  VibrationDesc v;
  v.type = VibrationDesc::Type::RateFeedback;
  v.gain = gain;
  s.control->vibration = v;
  return s;
}

/// tests/scenes/shaping/slew.yaml (a one-mode ground arm, tracked tightly) with rate feedback.
Scene slew_with_rate_feedback(double gain) { return with_rate_feedback("tests/scenes/shaping/slew.yaml", gain); }

/// Both scenes' runs complete with the same rows bit for bit (energy_var_pct may be nan: E0 = 0).
void expect_same_rows(const Scene& a_scene, const Scene& b_scene) {
  Simulation a(a_scene.system, a_scene.control, a_scene.simulation);
  Simulation b(b_scene.system, b_scene.control, b_scene.simulation);
  ASSERT_EQ(a.run_to_end(), RunStatus::Completed);
  ASSERT_EQ(b.run_to_end(), RunStatus::Completed);
  ASSERT_NE(b.vibration(), nullptr);
  ASSERT_EQ(a.rows().size(), b.rows().size());
  for (std::size_t i = 0; i < a.rows().size(); ++i) {
    ASSERT_EQ(a.rows()[i].size(), b.rows()[i].size());
    EXPECT_EQ(std::memcmp(a.rows()[i].data(), b.rows()[i].data(), a.rows()[i].size() * sizeof(double)), 0)
        << "row " << i;
  }
}

}   // namespace

// A random stabilizable system (A with unstable roots, full B): the residual at round-off, P
// symmetric positive definite and A - B K stable.
TEST(Riccati, ResidualOfARandomSystemIsRoundOff) {
  std::srand(7);
  const int n = 8, m = 3;
  const Eigen::MatrixXd A = Eigen::MatrixXd::Random(n, n), B = Eigen::MatrixXd::Random(n, m);
  const Eigen::MatrixXd L = Eigen::MatrixXd::Random(n, n);
  const Eigen::MatrixXd Q = L * L.transpose(), R = Eigen::MatrixXd::Identity(m, m) * 0.5;
  const Eigen::MatrixXd P = solve_care(A, B, Q, R);
  EXPECT_LT(care_residual(A, B, Q, R, P), 1e-13);
  EXPECT_LT((P - P.transpose()).norm(), 1e-14 * P.norm());
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(P).eigenvalues().minCoeff(), 0);
  const Eigen::MatrixXd K = R.inverse() * B.transpose() * P;
  EXPECT_LT(Eigen::EigenSolver<Eigen::MatrixXd>(A - B * K).eigenvalues().real().maxCoeff(), 0);
}

// One undamped mode x'' = -w^2 x + u with Q = diag(q1, q2), R = r: P = [a b; b c] with
// b = -r w^2 + sqrt(r^2 w^4 + r q1), c = sqrt(r (2 b + q2)) (the CARE's (1,1) and (2,2) entries),
// a = (c b + r w^2 c) / r... from (1,2): a = w^2 c + b c / r, and K = [b, c] / r.
TEST(Riccati, SingleUndampedModeHasTheClosedForm) {
  for (const auto& [w, q1, q2, r] :
       {std::tuple{1.0, 1.0, 1.0, 1.0}, std::tuple{20.0, 1e4, 3.0, 1e-2}, std::tuple{0.05, 1e-3, 1e2, 7.0}}) {
    Eigen::MatrixXd A(2, 2), B(2, 1), Q = Eigen::Vector2d(q1, q2).asDiagonal(), R(1, 1);
    A << 0, 1, -w * w, 0;
    B << 0, 1;
    R << r;
    const double b = -r * w * w + std::sqrt(r * r * w * w * w * w + r * q1), c = std::sqrt(r * (2 * b + q2));
    const double a = w * w * c + b * c / r;
    const Eigen::MatrixXd P = solve_care(A, B, Q, R);
    EXPECT_NEAR(P(0, 1), b, 1e-12 * (std::fabs(b) + q1 / (w * w)));
    EXPECT_NEAR(P(1, 1), c, 1e-12 * c);
    EXPECT_NEAR(P(0, 0), a, 1e-12 * a);
    EXPECT_LT(care_residual(A, B, Q, R, P), 1e-14);
  }
}

TEST(Riccati, AnUncontrollableUnweightedModeOnTheAxisIsRefused) {
  Eigen::MatrixXd A(2, 2), B(2, 1), Q = Eigen::MatrixXd::Zero(2, 2), R = Eigen::MatrixXd::Identity(1, 1);
  A << 0, 1, -1, 0;   // an undamped mode the input cannot reach and Q does not see
  B << 0, 0;
  EXPECT_THROW(solve_care(A, B, Q, R), RiccatiError);
}

// Fig. 8 with control.vibration at its default weights: the first flexible mode (the platform's
// bending, 1.15 rad/s, zeta 5e-4 under the feedback linearization alone) has zeta >= 0.1 with
// the LQR in the linear model it was designed on, and every root of that loop decays.
TEST(Vibration, Fig8FirstFlexibleModeIsDampedInTheLinearModel) {
  Scene s = scene("scenes/fig8.yaml");
  s.control->vibration = VibrationDesc{};
  const Simulation run(s.system, s.control, s.simulation);
  ASSERT_NE(run.vibration(), nullptr);
  const auto light = run.vibration()->lightly_damped();
  ASSERT_FALSE(light.empty());
  const NaturalMode& before = *light.front().first;
  const NaturalMode& after = *light.front().second;
  EXPECT_EQ(before.dominant.front().first, "platform_delta_1");
  EXPECT_LT(before.zeta, 0.01);
  EXPECT_GE(after.zeta, 0.1);
  EXPECT_NEAR(after.omega, before.omega, 0.1 * before.omega);   // the same mode, damped
  for (const NaturalMode& m : run.vibration()->closed_modes().modes) EXPECT_LT(m.sigma, 0);
  // K = R^-1 B^T P and P solves the design's CARE
  const LinearModel& lm = run.vibration()->model();
  const VibrationControl& v = *run.vibration();
  EXPECT_LT(care_residual(lm.A, lm.B, v.Q(), v.R(), v.riccati()), 1e-9);   // 1e-3 of a rate (12 states)
}

// The nonlinear run's free decay after the maneuver (tests/scenes/vibration/fig8_after.yaml: the
// maneuver's end state with the link deflected by 1 mm): the peaks of |tip_defl_1| fall as
// exp(sigma t), sigma = -zeta omega of the design's root at their frequency.  The linear model
// leaves out terms of the deflection's size relative to the link (1e-4): 5 % is far above them
// and far below the LQR's change of sigma (0.02 -> 0.64 1/s).
/// Runs `s` to its end and checks that the peaks of |tip_defl_1| fall as exp(sigma t) with the
/// sigma of the design's lightly damped root at their frequency, within 5 %; returns that root's
/// sigma (NaN, with a failure, when the run has none at the measured frequency).
double expect_decay_as_designed(const Scene& s) {
  Simulation run(s.system, s.control, s.simulation);
  EXPECT_EQ(run.run_to_end(), RunStatus::Completed);
  double slope = 0, omega = 0;
  if (!peak_decay(run, "tip_defl_1", 0, 20, &slope, &omega)) {
    ADD_FAILURE() << "fewer than 20 peaks of tip_defl_1";
    return std::nan("");
  }
  const NaturalMode* mode = nullptr;
  for (const auto& [before, after] : run.vibration()->lightly_damped()) {
    if (std::fabs(after->omega - omega) < 0.05 * omega) mode = after;
  }
  if (mode == nullptr) {
    ADD_FAILURE() << "no root of the design at the measured " << omega << " rad/s";
    return std::nan("");
  }
  EXPECT_NEAR(slope, mode->sigma, 0.05 * std::fabs(mode->sigma)) << "omega " << omega;
  std::printf("tip_defl_1's peaks: sigma %.5f 1/s at %.4f rad/s; the design's root %.5f + %.4f i\n", slope, omega,
              mode->sigma, mode->omega);
  return mode->sigma;
}

TEST(Vibration, TipDeflectionDecaysAsTheLinearModelSays) {
  expect_decay_as_designed(scene("tests/scenes/vibration/fig8_after.yaml"));
}

// The closed loop's linear model of a rigid scene: the feedback linearization is exact on the
// rigid model, so A is the error dynamics e'' = -K_p e - K_v e' of every controlled coordinate,
// [0 I; -omega^2 I, -2 omega I] with the critically damped gains (a double root -omega each), to
// the differences' accuracy (linearize.hpp: 1e-12 of each term at an equilibrium; this state is
// not one, its accelerations are 20 times omega^2 e: 1e-8 of omega^2 leaves that room and more).
TEST(Vibration, ClosedLoopOfARigidSceneIsTheDesignedErrorDynamics) {
  const Scene s = scene("tests/scenes/vibration/fig8_rigid.yaml");
  const Model m = Model::build(s.system);
  Plant plant(m);
  const ClosedLoop loop = close_loop(plant, *s.control);
  const LinearModel lm = linearize(plant, 0.0, plant.initial_state());
  ASSERT_EQ(lm.states,
            (std::vector<std::string>{"pitch", "alpha_1", "length_1", "pitch_rate", "alpha_1_rate", "length_1_rate"}));
  const double w = 5.8335 / 22.22;   // critically_damped_gains of the scene's settling time
  Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(6, 6);
  expected.topRightCorner(3, 3).setIdentity();
  expected.bottomLeftCorner(3, 3) = -w * w * Eigen::Matrix3d::Identity();
  expected.bottomRightCorner(3, 3) = -2 * w * Eigen::Matrix3d::Identity();
  EXPECT_LT((lm.A - expected).cwiseAbs().maxCoeff(), 1e-8 * w * w) << lm.A;
  const ModeReport rep = mode_report(lm, plant.state_scale());
  for (const NaturalMode& mode : rep.modes) EXPECT_NEAR(mode.sigma, -w, 1e-4 * w);   // a double root splits
  Plant open(m);   // without the controller: the open-loop plant's A is nothing like it
  EXPECT_GT((linearize(open, 0.0, open.initial_state()).A - expected).cwiseAbs().maxCoeff(), 0.1 * w * w);
}

// A continuous run's u_alpha_1 is the actuator's whole input (docs/control.md "The actuator's
// input is the whole input"): at every row's state (its q_NAME and qd_NAME columns) the feedback
// linearization's u_fl (a controller of its own, nothing beside it) plus the law's v (the same
// design, on the same plant) is the row's u, to rounding; and v matters, u_fl and v nearly
// cancel on the slew (|u_fl| reaches 1.5e5 N m, |u_fl + v| 1.46e4).
TEST(RateFeedback, ContinuousInputColumnIsTheFeedbackLinearizationsPlusTheLaws) {
  Scene s = slew_with_rate_feedback(4.0);
  s.simulation.t_end = 3;
  Simulation run(s.system, s.control, s.simulation);
  OutputSettings full;
  full.full = true;
  run.configure_outputs(full);
  ASSERT_EQ(run.run_to_end(), RunStatus::Completed) << run.failure();
  ASSERT_EQ(run.rows().size(), 301u);
  const Model m = Model::build(s.system);
  Plant plant(m);
  const ClosedLoop loop = close_loop(plant, *s.control);   // the law, designed as the run's
  const std::unique_ptr<Controller> fl = make_controller(plant, *s.control);
  const std::vector<std::string>& columns = run.columns();
  const auto at = [&](const std::string& name) {
    const auto it = std::find(columns.begin(), columns.end(), name);
    EXPECT_NE(it, columns.end()) << name;
    return static_cast<std::size_t>(it - columns.begin());
  };
  const std::size_t u_col = at("u_alpha_1"), t_col = at("t");
  const int alpha = m.find("alpha_1");
  double v_peak = 0;
  for (const std::vector<double>& row : run.rows()) {
    std::vector<double> q(m.n), qd(m.n), u_fl(m.n, 0.0), v(m.n, 0.0);
    for (int i = 0; i < m.n; ++i) {
      q[i] = row[at("q_" + m.coords[i].name)];
      qd[i] = row[at("qd_" + m.coords[i].name)];
    }
    fl->apply(row[t_col], q.data(), qd.data(), u_fl.data());
    loop.vibration->apply(row[t_col], q.data(), qd.data(), v.data());
    const double sum = u_fl[alpha] + v[alpha];
    EXPECT_NEAR(row[u_col], sum, 1e-12 * (std::fabs(u_fl[alpha]) + std::fabs(v[alpha]))) << "t = " << row[t_col];
    v_peak = std::max(v_peak, std::fabs(v[alpha]));
  }
  EXPECT_GT(v_peak, 1e4);
}

// Rate feedback of the root bending moment (docs/control.md "Rate feedback") on the slew's arm,
// whose held-arm mode (8.96 rad/s, zeta 5e-4 under the feedback linearization alone) the
// tracking servo (omega_c = 58 rad/s) holds: in the linear model its damping ratio rises with G,
// and G = 4 s damps it to zeta >= 0.05 (a hundred times the feedback linearization's) with every
// root decaying.
TEST(RateFeedback, FirstFlexibleModeDampingRisesWithTheGainInTheLinearModel) {
  double last = -1;
  for (const double gain : {0.0, 1.0, 2.0, 4.0}) {
    const Scene s = slew_with_rate_feedback(gain);
    const Simulation run(s.system, s.control, s.simulation);
    ASSERT_NE(run.vibration(), nullptr);
    const auto light = run.vibration()->lightly_damped();
    ASSERT_EQ(light.size(), 1u);
    const NaturalMode& before = *light.front().first;
    const NaturalMode& after = *light.front().second;
    EXPECT_EQ(before.dominant.front().first, "delta_1_1");
    EXPECT_LT(before.zeta, 0.001);
    EXPECT_NEAR(after.omega, before.omega, 0.05 * before.omega) << "G " << gain;   // the same mode
    EXPECT_GT(after.zeta, last) << "G " << gain;
    last = after.zeta;
    for (const NaturalMode& m : run.vibration()->closed_modes().modes) EXPECT_LT(m.sigma, 0) << "G " << gain;
    std::printf("G = %g s: zeta %.4f at %.4f rad/s\n", gain, after.zeta, after.omega);
  }
  EXPECT_GE(last, 0.05);
}

// The nonlinear run's free decay after the slew (from t = 1.5 s, the maneuver over at 1 s): the
// peaks of |tip_defl_1| fall as exp(sigma t) with the design's root at their frequency, within
// 5 % (on the ground without gravity the arm's linear model is the same at every alpha, so the
// design at t = 0 holds after the maneuver).
TEST(RateFeedback, TipDeflectionDecaysAsTheLinearModelSays) {
  const Scene s = slew_with_rate_feedback(4.0);
  Simulation run(s.system, s.control, s.simulation);
  ASSERT_EQ(run.run_to_end(), RunStatus::Completed);
  double slope = 0, omega = 0;
  ASSERT_TRUE(peak_decay(run, "tip_defl_1", 1.5, 10, &slope, &omega));
  const NaturalMode& mode = *run.vibration()->lightly_damped().front().second;
  EXPECT_NEAR(omega, mode.omega, 0.05 * mode.omega);
  EXPECT_NEAR(slope, mode.sigma, 0.05 * std::fabs(mode.sigma));
  std::printf("tip_defl_1's peaks: sigma %.5f 1/s at %.4f rad/s; the design's root %.5f + %.4f i\n", slope, omega,
              mode.sigma, mode.omega);
}

// Gain 0 leaves the plain run bit for bit (the law adds -0 x to the controller's input).
TEST(RateFeedback, GainZeroIsThePlainRun) {
  Scene plain = scene("tests/scenes/shaping/slew.yaml");
  Scene zero = slew_with_rate_feedback(0.0);
  plain.simulation.t_end = zero.simulation.t_end = 2;
  expect_same_rows(plain, zero);
}

// Fig. 8 (its joint flexible, K = 1e4 N m/rad) with rate feedback of the spring's moment rate
// K_1 beta_1' (docs/control.md "Rate feedback"): in the linear model the design's closed loop
// damps the link's mode (20.07 rad/s, zeta 0.0011 under the feedback linearization alone) more
// as G rises, and G = 0.8 s gives zeta >= 0.015 (0.0206 designed) with every root decaying; the
// gain is bounded by the rotor's loop (b = M K_v about the rotor: G K_1 < b, near 0.96 s).
TEST(RateFeedback, Fig8FlexibleJointLinkModeDampingRisesWithTheGain) {
  double last = -1;
  for (const double gain : {0.0, 0.4, 0.8}) {
    const Scene s = with_rate_feedback("scenes/fig8.yaml", gain);
    const Simulation run(s.system, s.control, s.simulation);
    ASSERT_NE(run.vibration(), nullptr);
    const NaturalMode* link = nullptr;   // the link's mode after: the lightly damped one of delta_1_1
    for (const auto& [before, after] : run.vibration()->lightly_damped()) {
      if (before->dominant.front().first == "delta_1_1") link = after;
    }
    ASSERT_NE(link, nullptr) << "G " << gain;
    EXPECT_GT(link->zeta, last) << "G " << gain;
    last = link->zeta;
    for (const NaturalMode& m : run.vibration()->closed_modes().modes) EXPECT_LT(m.sigma, 0) << "G " << gain;
    std::printf("fig8, G = %g s: the link's zeta %.4f at %.4f rad/s\n", gain, link->zeta, link->omega);
  }
  EXPECT_GE(last, 0.015);
}

// Fig. 8's free decay after its maneuver (tests/scenes/vibration/fig8_after.yaml, its design
// point: the end state, the link deflected by 1 mm) with rate feedback at G = 0.8 s: the peaks of
// |tip_defl_1| fall as the design's root at their frequency says, within 5 % (the LQR's check).
TEST(RateFeedback, Fig8FlexibleJointTipDeflectionDecaysAsTheLinearModelSays) {
  const double sigma = expect_decay_as_designed(with_rate_feedback("tests/scenes/vibration/fig8_after.yaml", 0.8));
  EXPECT_LT(sigma, -0.2);   // the law's, not the feedback linearization's -0.0215
}

// Gain 0 on the flexible joint leaves Fig. 8's plain run bit for bit.
TEST(RateFeedback, Fig8GainZeroIsThePlainRun) {
  Scene plain = scene("scenes/fig8.yaml");
  Scene zero = with_rate_feedback("scenes/fig8.yaml", 0.0);
  plain.simulation.t_end = zero.simulation.t_end = 2;
  expect_same_rows(plain, zero);
}

// The root curvature the law reads, phi_j''(0) = 2 lambda_j^2 / phi_raw(1), against the shape
// itself: phi(xi) = a xi^2 + b xi^3 + c xi^4 ... at the clamped end, so
// (8 phi(h) - phi(2h)) / (2 h^2) = 2 a - 4 c h^2, off by O((lambda h)^2) = 1.2e-6 for mode 4 at
// h = 1e-4 (and round-off: 1e-16 of O(1) terms over phi(h) ~ 1e-8).
TEST(RateFeedback, RootCurvatureIsTheShapesSecondDerivative) {
  const double h = 1e-4;
  for (int j = 0; j < 4; ++j) {
    const double fd = (8 * clamped_free_mode(j, h) - clamped_free_mode(j, 2 * h)) / (2 * h * h);
    EXPECT_NEAR(clamped_free_root_curvature(j), fd, 1e-5 * std::fabs(fd)) << "mode " << j + 1;
  }
}

// linearize and modes --closed-loop (close_loop) carry the rate feedback: the plant with the
// controller and the law acting, linearized about the slew's initial state (its design point:
// alpha at its desired 0, at rest), has the design's root of A_cl - B K, to the differences'
// accuracy (1e-6 of it: linearize.hpp's 1e-12 of each term, ample room).
TEST(RateFeedback, ClosedLoopLinearModelHasTheDesignsRoot) {
  const Scene s = slew_with_rate_feedback(4.0);
  const Model m = Model::build(s.system);
  Plant plant(m);
  const ClosedLoop loop = close_loop(plant, *s.control);
  ASSERT_NE(loop.vibration, nullptr);
  const NaturalMode& designed = *loop.vibration->lightly_damped().front().second;
  const ModeReport rep = mode_report(linearize(plant, 0.0, plant.initial_state()), plant.state_scale());
  const NaturalMode* near = nullptr;
  for (const NaturalMode& r : rep.modes) {
    if (!near || std::fabs(r.omega - designed.omega) < std::fabs(near->omega - designed.omega)) near = &r;
  }
  ASSERT_NE(near, nullptr);
  EXPECT_NEAR(near->sigma, designed.sigma, 1e-6 * std::fabs(designed.omega));
  EXPECT_NEAR(near->omega, designed.omega, 1e-6 * designed.omega);
  EXPECT_LT(designed.sigma, -0.5);   // the law's, not the feedback linearization's -0.0047
}

// close_loop (linearize and modes --closed-loop) carries the spring's rate feedback: Fig. 8 at
// its design point (fig8_after.yaml undeflected: the end state at rest), the plant with the
// controller and the law acting, linearized, has the design's root of the link's mode to the
// differences' accuracy (1e-6 of it, as the rigid joint's check).
TEST(RateFeedback, Fig8FlexibleJointClosedLoopLinearModelHasTheDesignsRoot) {
  Scene s = with_rate_feedback("tests/scenes/vibration/fig8_after.yaml", 0.8);
  s.system.units[0].deflection.assign(s.system.units[0].deflection.size(), 0.0);
  const Model m = Model::build(s.system);
  Plant plant(m);
  const ClosedLoop loop = close_loop(plant, *s.control);
  ASSERT_NE(loop.vibration, nullptr);
  const NaturalMode* designed = nullptr;
  for (const auto& [before, after] : loop.vibration->lightly_damped()) {
    if (before->dominant.front().first == "delta_1_1") designed = after;
  }
  ASSERT_NE(designed, nullptr);
  const ModeReport rep = mode_report(linearize(plant, 0.0, plant.initial_state()), plant.state_scale());
  const NaturalMode* near = nullptr;
  for (const NaturalMode& r : rep.modes) {
    if (!near || std::hypot(r.sigma - designed->sigma, r.omega - designed->omega) <
                     std::hypot(near->sigma - designed->sigma, near->omega - designed->omega))
      near = &r;
  }
  ASSERT_NE(near, nullptr);
  EXPECT_NEAR(near->sigma, designed->sigma, 1e-6 * std::fabs(designed->omega));
  EXPECT_NEAR(near->omega, designed->omega, 1e-6 * designed->omega);
  EXPECT_LT(designed->sigma, -0.2);
}
