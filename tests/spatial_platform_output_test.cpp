// The flexible spatial platform in the chain's frames, the output columns and the geometry (issue
// 25/26): the base hangs at the deflected axis D = r(s) = (s - c(s), v(s), w(s)) with the axes
// R_z(v'(s)) R_y(-w'(s)) (SPATIAL.md S3), every frame after it follows, the columns
// platform_defl_plus, _minus, _base and _w_plus, _w_minus, _w_base are v and w at +L/2, -L/2, s
// (S6), and geometry.bin's platform lies on the deformed axis.  The shapes here are the free-free
// beam's closed form (MODEL.md §1), evaluated in the test, not the generated kernel's.
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <random>
#include <string>
#include <vector>

#include "flexsim/geometry.hpp"
#include "flexsim/output_rows.hpp"
#include "flexsim/plant.hpp"
#include "flexsim/scene.hpp"
#include "flexsim/spatial/dynamics.hpp"
#include "flexsim/spatial/geometry.hpp"
#include "flexsim/spatial/reference.hpp"

namespace flexsim {
namespace {

using spatial::Mat3;
using spatial::Vec3;

/// The free-free beam's roots cos(l) cosh(l) = 1 (MODEL.md §1), the first four elastic modes.
constexpr double kLambda[4] = {4.730040744862704, 7.853204624095838, 10.995607838001671, 14.137165491257464};

/// Mode j of the free-free beam on xi in [0, 1] normalised to 1 at xi = 1, and its d/dxi:
/// phi = cosh(l xi) + cos(l xi) - sigma (sinh(l xi) + sin(l xi)), sigma = (cosh l - cos l) / (sinh l - sin l).
void free_free(int j, double xi, double& phi, double& dphi) {
  const double l = kLambda[j];
  const double sigma = (std::cosh(l) - std::cos(l)) / (std::sinh(l) - std::sin(l));
  auto f = [&](double x) { return std::cosh(l * x) + std::cos(l * x) - sigma * (std::sinh(l * x) + std::sin(l * x)); };
  const double end = f(1.0);
  phi = f(xi) / end;
  dphi = l * (std::sinh(l * xi) - std::sin(l * xi) - sigma * (std::cosh(l * xi) + std::cos(l * xi))) / end;
}

/// The platform's axis point at x (no stiffening) and its attachment axes, from the closed form.
void axis_point(const spatial::Model& m, const std::vector<double>& q, double x, Vec3& r, Mat3& E) {
  const spatial::PlatformFlex& f = m.platform;
  const double L = f.params.L, xi = x / L + 0.5;
  double v = 0, w = 0, dv = 0, dw = 0;
  for (int j = 0; j < f.nv + f.nw; ++j) {
    double phi, dphi;
    free_free(j < f.nv ? j : j - f.nv, xi, phi, dphi);
    const double eta = q[f.eta0 + j];
    (j < f.nv ? v : w) += phi * eta;
    (j < f.nv ? dv : dw) += dphi / L * eta;
  }
  r = Vec3(x, v, w);
  E = Eigen::AngleAxisd(dv, Vec3::UnitZ()).toRotationMatrix() *
      Eigen::AngleAxisd(-dw, Vec3::UnitY()).toRotationMatrix();
}

/// A free platform of 2 + 1 modes (v, w), with two units behind it: a flexible one about z and a
/// rigid one about y with a payload; every coordinate free, so a state is any q.
const char* kScene = R"(
name: platform_output
model: spatial
environment: {type: free}
platform:
  mass: 5000
  length: 40
  EI: 2e8
  EI_w: 3e8
  modes: 2
  modes_w: 1
  pitch: {mode: free}
  hub: {mass: 500, inertia: [800, 600, 600]}
base:
  s: {initial: 7, mode: free}
units:
  - joint: {axis: z, mass: 20, rotor_inertia: 10}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    modes: 1
    modes_w: 1
    alpha: {mode: free}
  - joint: {axis: y, mass: 10}
    slewing: {mass: 100, length: 5, EI: 5e4}
    payload: {mass: 30}
    alpha: {mode: free}
simulation: {t_end: 2, output_dt: 0.5}
)";

/// A random state: angles and modal coordinates of a few tenths, s within the platform.
std::vector<double> random_q(const spatial::Model& m, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-0.4, 0.4);
  std::vector<double> q(m.n);
  for (double& x : q) x = u(rng);
  q[m.find("s")] = 40 * u(rng);
  return q;
}

class PlatformOutput : public ::testing::Test {
 protected:
  Scene sc = parse_scene(kScene);
  spatial::Model m = spatial::Model::build(sc.system);
  std::mt19937 rng{2026};
};

// The base's frame is the attachment frame at s, joint 1 its origin, and every frame after it
// the rigid platform's chain carried by it: D_i = r(s) + E (D_i^rigid - s e_x), C_i = E C_i^rigid.
TEST_F(PlatformOutput, TheChainHangsAtTheDeflectedPlatform) {
  ASSERT_NE(m.platform.kernel, nullptr);
  ASSERT_EQ(m.platform.size(), 3);
  for (int trial = 0; trial < 20; ++trial) {
    const std::vector<double> q = random_q(m, rng);
    const double s = q[m.find("s")];
    Vec3 r;
    Mat3 E;
    axis_point(m, q, s, r, E);
    std::vector<double> q0 = q;   // the platform straight: the rigid chain's frames
    for (int j = 0; j < m.platform.size(); ++j) q0[m.platform.eta0 + j] = 0;
    std::vector<Mat3> C, C0;
    std::vector<Vec3> D, D0;
    Vec3 end, end0;
    spatial::node_frames(m, q.data(), C, D, &end);
    spatial::node_frames(m, q0.data(), C0, D0, &end0);
    for (std::size_t i = 0; i < D.size(); ++i) {
      EXPECT_LT((D[i] - (r + E * (D0[i] - s * Vec3::UnitX()))).norm(), 1e-12) << "node " << i;
      EXPECT_LT((C[i] - E * C0[i]).norm(), 1e-13) << "node " << i;
    }
    EXPECT_LT((D[0] - r).norm(), 1e-12);
    EXPECT_LT((C[0] - E).norm(), 1e-13);
    std::vector<Vec3> joints, joints0;
    Vec3 tip, tip0;
    spatial::joint_points(m, q.data(), joints, tip);
    spatial::joint_points(m, q0.data(), joints0, tip0);
    EXPECT_LT((joints[0] - r).norm(), 1e-12);
    EXPECT_LT((joints[1] - (r + E * (joints0[1] - s * Vec3::UnitX()))).norm(), 1e-12);
    EXPECT_LT((tip - (r + E * (tip0 - s * Vec3::UnitX()))).norm(), 1e-12);
    EXPECT_GT((tip - tip0).norm(), 1e-3);   // the platform's deflection moves the tip
  }
}

// The same against the dense reference's own kinematics (reference.cpp, its shapes and
// foreshortening of its own): its expansion points D_1, the base at s and each unit's D_k, and
// the payload's element at the tip, in F_I; with the platform's foreshortening and without.
TEST_F(PlatformOutput, TheJointPointsAreTheReferencesElements) {
  for (const bool stiffening : {false, true}) {
    Scene st = parse_scene(kScene);
    st.system.platform->beam.stiffening = stiffening;
    const spatial::Model ms = spatial::Model::build(st.system);
    for (int trial = 0; trial < 10; ++trial) {
      const std::vector<double> q = random_q(ms, rng), qd(ms.n, 0.0);
      std::vector<spatial::reference::Anchor> anchors;
      std::vector<spatial::reference::Pair> pairs;
      const std::vector<spatial::reference::Mass> es =
          spatial::reference::masses(ms, q.data(), qd.data(), nullptr, false, &anchors, &pairs);
      ASSERT_EQ(anchors.size(), 4u);
      const Vec3 D1(q[0], q[1], q[2]);
      const Mat3 C1 = spatial::platform_attitude(q.data());
      auto inertial = [&](const Vec3& x) { return Vec3(D1 + C1 * x); };
      std::vector<Mat3> C;
      std::vector<Vec3> D;
      spatial::node_frames(ms, q.data(), C, D);
      std::vector<Vec3> joints;
      Vec3 tip;
      spatial::joint_points(ms, q.data(), joints, tip);
      EXPECT_LT((inertial(D[0]) - anchors[1].x.cast<double>()).norm(), 1e-12) << "base, stiffening " << stiffening;
      for (int k = 0; k < 2; ++k)
        EXPECT_LT((inertial(joints[k]) - anchors[2 + k].x.cast<double>()).norm(), 1e-12) << "joint " << k + 1;
      EXPECT_LT((inertial(tip) - es.back().x.cast<double>()).norm(), 1e-12) << "tip, stiffening " << stiffening;
    }
  }
}

// The columns: v and w of the axis at +L/2, -L/2 and s, after the attitude; the rest of the row
// as the rigid platform's names it.
TEST_F(PlatformOutput, TheColumnsAreTheAxisDeflections) {
  OutputRows rows(m);
  const std::vector<std::string>& names = rows.columns();
  const std::vector<std::string> platform = {"platform_defl_plus",   "platform_defl_minus",   "platform_defl_base",
                                             "platform_defl_w_plus", "platform_defl_w_minus", "platform_defl_w_base"};
  ASSERT_GE(names.size(), 4 + platform.size());
  EXPECT_EQ(std::vector<std::string>(names.begin() + 4, names.begin() + 10), platform);
  for (const std::string& c : platform) EXPECT_EQ(column_unit(c), "m") << c;
  Plant plant(m);
  for (int trial = 0; trial < 10; ++trial) {
    const std::vector<double> q = random_q(m, rng), qd(m.n, 0.0);
    const std::vector<double> y = plant.state_of(0, q.data(), qd.data());
    const std::vector<double> v = rows.row(plant, 0, y.data(), {});
    ASSERT_EQ(v.size(), names.size());
    const double L = m.platform.params.L;
    int c = 4;
    for (int axis : {1, 2}) {
      for (double x : {L / 2, -L / 2, q[m.find("s")]}) {
        Vec3 r;
        Mat3 E;
        axis_point(m, q, x, r, E);
        EXPECT_NEAR(v[c], r[axis], 1e-12) << names[c];
        ++c;
      }
    }
  }
  // with no units there is no base: plus and minus only
  Scene bare = parse_scene(kScene);
  bare.system.units.clear();
  const spatial::Model mb = spatial::Model::build(bare.system);
  const std::vector<std::string> nb = OutputRows(mb).columns();
  EXPECT_EQ(std::vector<std::string>(nb.begin() + 4, nb.begin() + 8),
            (std::vector<std::string>{"platform_defl_plus", "platform_defl_minus", "platform_defl_w_plus",
                                      "platform_defl_w_minus"}));
}

// A rigid platform writes none of them (the columns of before, unchanged).
TEST_F(PlatformOutput, ARigidPlatformWritesNoPlatformColumns) {
  Scene rigid = parse_scene(kScene);
  rigid.system.platform->modes = 0;
  rigid.system.platform->modes_w = 0;
  const spatial::Model mr = spatial::Model::build(rigid.system);
  std::vector<std::string> expected = OutputRows(m).columns();
  expected.erase(expected.begin() + 4, expected.begin() + 10);
  EXPECT_EQ(OutputRows(mr).columns(), expected);
}

// geometry.bin's platform: its K points on the deformed axis C_1 r(x_j), x_j even on [-L/2, L/2],
// and the base at C_1 r(s).
TEST_F(PlatformOutput, TheGeometryDrawsTheDeformedAxis) {
  const int K = 24;
  const std::vector<Member> members = spatial::geometry_members(m, K);
  ASSERT_EQ(members[0].kind, MemberKind::Platform);
  ASSERT_EQ(members[1].kind, MemberKind::Base);
  std::vector<double> xyz(3 * geometry_points(members));
  const double L = m.platform.params.L;
  for (int trial = 0; trial < 10; ++trial) {
    const std::vector<double> q = random_q(m, rng);
    spatial::sample_geometry(m, members, q.data(), xyz.data());
    const Mat3 C1 = spatial::platform_attitude(q.data());
    Vec3 r;
    Mat3 E;
    for (int j = 0; j < K; ++j) {
      axis_point(m, q, -L / 2 + L * j / (K - 1), r, E);
      EXPECT_LT((Vec3(xyz[3 * j], xyz[3 * j + 1], xyz[3 * j + 2]) - C1 * r).norm(), 1e-12) << "point " << j;
    }
    axis_point(m, q, q[m.find("s")], r, E);
    EXPECT_LT((Vec3(xyz[3 * K], xyz[3 * K + 1], xyz[3 * K + 2]) - C1 * r).norm(), 1e-12);
  }
}

// A short run through `flexsim run --full`: it completes, and every row's six columns are the
// closed form at the row's own q (the CSV's q_platform_delta_*, q_s: "%.15g"), the platform ringing
// from its initial deflection.
TEST_F(PlatformOutput, AFlexsimRunWritesThePlatformColumns) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("flexsim_platout_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string text = kScene;
  const std::string from = "  modes_w: 1\n  pitch:";
  text.replace(text.find(from), from.size(),
               "  modes_w: 1\n  deflection: {initial: [0.01, 0.005]}\n  deflection_w: {initial: [0.008]}\n  pitch:");
  const std::string times = "output_dt: 0.5";
  text.replace(text.find(times), times.size(), "output_dt: 0.05");
  std::ofstream(dir / "scene.yaml") << text;
  const std::string cmd = std::string(FLEXSIM_BINARY) + " run " + (dir / "scene.yaml").string() + " --out " +
                          (dir / "out").string() + " --full > " + (dir / "log").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << std::ifstream(dir / "log").rdbuf();
  std::ifstream in(dir / "out" / "timeseries.csv");
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) names.push_back(c);
  std::vector<std::string> want = OutputRows(m).columns();
  for (const char* prefix : {"q_", "qd_"}) {
    for (const Coordinate& c : m.coords) want.push_back(prefix + c.name);
  }
  ASSERT_EQ(names, want);
  auto col = [&](const std::string& n) { return std::find(names.begin(), names.end(), n) - names.begin(); };
  const double L = m.platform.params.L;
  int rows = 0;
  double lo = 1, hi = -1;
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) v.push_back(std::stod(c));
    std::vector<double> q(m.n);
    for (int i = 0; i < m.n; ++i) q[i] = v[col("q_" + m.coords[i].name)];
    int c = 0;
    for (const char* family : {"platform_defl_", "platform_defl_w_"}) {
      for (const char* at : {"plus", "minus", "base"}) {
        const double x = at[0] == 'p' ? L / 2 : at[0] == 'm' ? -L / 2 : q[m.find("s")];
        Vec3 r;
        Mat3 E;
        axis_point(m, q, x, r, E);
        EXPECT_NEAR(v[col(std::string(family) + at)], r[c < 3 ? 1 : 2], 1e-12) << family << at << " row " << rows;
        ++c;
      }
    }
    lo = std::min(lo, v[col("platform_defl_plus")]);
    hi = std::max(hi, v[col("platform_defl_plus")]);
    ++rows;
  }
  EXPECT_EQ(rows, 41);
  EXPECT_GT(hi - lo, 1e-2);   // it rings: from +15 mm (phi_j(1) = 1) through the other side
  fs::remove_all(dir);
}

}   // namespace
}   // namespace flexsim
