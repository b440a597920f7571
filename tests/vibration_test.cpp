// Vibration suppression (control.vibration, flexsim/vibration.hpp) and the closed-loop linear
// model: the Riccati solver against its residual and a closed form, the LQR's damping on Fig. 8
// in the linear model and the nonlinear run's decay against it, and the feedback linearization's
// roots in the closed loop of a rigid scene.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "flexsim/riccati.hpp"
#include "flexsim/run.hpp"
#include "flexsim/scene.hpp"
#include "flexsim/vibration.hpp"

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
TEST(Vibration, TipDeflectionDecaysAsTheLinearModelSays) {
  const Scene s = scene("tests/scenes/vibration/fig8_after.yaml");
  Simulation run(s.system, s.control, s.simulation);
  ASSERT_EQ(run.run_to_end(), RunStatus::Completed);
  const std::vector<std::string>& cols = run.columns();
  const int tip = static_cast<int>(std::find(cols.begin(), cols.end(), "tip_defl_1") - cols.begin());
  std::vector<double> t, y;
  for (const auto& row : run.rows()) t.push_back(row[0]), y.push_back(std::fabs(row[tip]));
  // the local maxima of |tip_defl_1| (two a period) and the least-squares line through log y
  std::vector<double> tp, ly;
  for (std::size_t i = 1; i + 1 < y.size(); ++i) {
    if (y[i] > y[i - 1] && y[i] >= y[i + 1]) tp.push_back(t[i]), ly.push_back(std::log(y[i]));
  }
  ASSERT_GE(tp.size(), 20u);
  const int n = static_cast<int>(tp.size());
  double st = 0, sl = 0, stt = 0, stl = 0;
  for (int i = 0; i < n; ++i) st += tp[i], sl += ly[i], stt += tp[i] * tp[i], stl += tp[i] * ly[i];
  const double slope = (n * stl - st * sl) / (n * stt - st * st);
  const double omega = 3.14159265358979323846 * (n - 1) / (tp.back() - tp.front());
  const NaturalMode* mode = nullptr;
  for (const auto& [before, after] : run.vibration()->lightly_damped()) {
    if (std::fabs(after->omega - omega) < 0.05 * omega) mode = after;
  }
  ASSERT_NE(mode, nullptr) << "no root of the design at the measured " << omega << " rad/s";
  EXPECT_NEAR(slope, mode->sigma, 0.05 * std::fabs(mode->sigma)) << "omega " << omega;
  std::printf("tip_defl_1's peaks: sigma %.5f 1/s at %.4f rad/s; the design's root %.5f + %.4f i\n", slope, omega,
              mode->sigma, mode->omega);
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
