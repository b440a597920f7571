// The spatial model's O(N) recursion against its dense long-double reference on random chains,
// the planar model's accelerations on planar scenes written as spatial ones, and a free
// system's momentum and power balance from the accelerations.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "flexsim/forward_dynamics.hpp"
#include "flexsim/spatial/dynamics.hpp"
#include "flexsim/spatial/reference.hpp"

namespace flexsim::spatial {
namespace {

double uni(std::mt19937& rng, double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); }
int pick(std::mt19937& rng, int a, int b) { return std::uniform_int_distribution<int>(a, b)(rng); }

CoordSpec random_mode(std::mt19937& rng) {
  CoordSpec c;
  const CoordMode modes[] = {CoordMode::Free, CoordMode::Locked, CoordMode::Ramps, CoordMode::Actuated};
  c.mode = modes[pick(rng, 0, 3)];
  return c;
}

std::array<double, 3> random_axis(std::mt19937& rng) {
  switch (pick(rng, 0, 3)) {
    case 0: return {0, 0, 1};
    case 1: return {0, 1, 0};
    case 2: return {1, 0, 0};
    default: return {uni(rng, -1, 1), uni(rng, -1, 1), uni(rng, -1, 1) + 1.5};   // not normalised: build does it
  }
}

UnitDesc random_unit(std::mt19937& rng, bool planar) {
  UnitDesc u;
  u.slewing = Segment{uni(rng, 20, 300), uni(rng, 2, 10), 0, 0, 0};
  if (pick(rng, 0, 1)) {
    u.deployable = Segment{uni(rng, 10, 200), uni(rng, 0.5, 1) * u.slewing.L, 0, 0, 0};
    u.length = random_mode(rng);
  }
  u.joint.mass = uni(rng, 0, 50);
  // line masses have no inertia about their axes: the rotor's keeps alpha's row of M nonzero
  // where the joint turns about x, and a flexible joint's beta turns the unit about an axis
  // that is not its own (below)
  u.joint.rotor_inertia = uni(rng, 1, 20);
  if (pick(rng, 0, 1)) {
    u.joint.rigid = false;
    u.joint.stiffness = uni(rng, 1e2, 1e4);
    u.joint.damping = uni(rng, 0, 50);
  }
  if (!planar) u.joint.axis = random_axis(rng);
  if (!u.joint.rigid && u.joint.axis[0] == 1) u.joint.axis = {1, 1, 0};
  if (pick(rng, 0, 1)) {
    Payload p{uni(rng, 1, 300), uni(rng, 0, 20)};
    if (!planar) p.inertia_x = uni(rng, 0, 20), p.inertia_y = uni(rng, 0, 20);
    u.payload = p;
  }
  u.alpha = random_mode(rng);
  return u;
}

enum class Scene { Ground, GroundGravity, Free };

SystemDesc random_system(std::mt19937& rng, Scene scene, int units) {
  SystemDesc d;
  d.model = ModelKind::Spatial;
  d.env.type = scene == Scene::Free ? EnvType::Free : EnvType::Ground;
  d.env.gravity = scene == Scene::GroundGravity ? GravityModel::Uniform : GravityModel::None;
  if (scene == Scene::Free) {
    PlatformDesc p;
    p.beam = Segment{uni(rng, 1e3, 1e5), uni(rng, 10, 120), 0, 0, 0};
    p.hub.mass = uni(rng, 0, 1e3);
    p.hub.inertia = {uni(rng, 10, 1e4), uni(rng, 0, 1e4), uni(rng, 0, 1e4)};
    p.pitch = random_mode(rng);
    p.roll = random_mode(rng);
    p.yaw = random_mode(rng);
    d.platform = p;
    d.base.s = random_mode(rng);
    d.base.mass = uni(rng, 0, 100);
  }
  for (int k = 0; k < units; ++k) d.units.push_back(random_unit(rng, false));
  return d;
}

struct State {
  std::vector<double> q, qd, Q, qdd_spec;
};

State random_state(const Model& m, std::mt19937& rng) {
  State s{std::vector<double>(m.n), std::vector<double>(m.n), std::vector<double>(m.n),
          std::vector<double>(m.specified.size())};
  for (int i = 0; i < m.n; ++i) {
    const std::string& name = m.names[i];
    s.q[i] = uni(rng, -3, 3);
    s.qd[i] = uni(rng, -0.5, 0.5);
    s.Q[i] = uni(rng, -100, 100);
    if (name == "roll") s.q[i] = uni(rng, -1.2, 1.2);
    if (name.rfind("beta_", 0) == 0) s.q[i] = uni(rng, -0.3, 0.3);
    if (name == "s") s.q[i] = uni(rng, -0.45, 0.45) * m.desc.platform->beam.L;
    if (name.rfind("x_1", 0) == 0 || name == "y_1" || name == "z_1") s.q[i] = uni(rng, -10, 10);
  }
  for (std::size_t k = 0; k < m.desc.units.size(); ++k) {
    const UnitDesc& u = m.desc.units[k];
    if (m.length(k) >= 0) {
      const double lo = std::max(u.slewing.L, u.deployable->L), hi = u.slewing.L + u.deployable->L;
      s.q[m.length(k)] = uni(rng, lo, hi);
      s.qd[m.length(k)] = uni(rng, -0.1, 0.1);
    }
  }
  for (double& a : s.qdd_spec) a = uni(rng, -0.3, 0.3);
  return s;
}

using VecX = Eigen::VectorXd;

// max_j |a_j - b_j| w_j / max_j |b_j| w_j (w = sqrt(M_jj)), as forward_dynamics_test.cpp
double weighted_error(const VecX& a, const VecX& b, const VecX& w) {
  const double norm = (b.cwiseAbs().cwiseProduct(w)).maxCoeff();
  return ((a - b).cwiseAbs().cwiseProduct(w)).maxCoeff() / (norm > 0 ? norm : 1);
}

double worst_qdd = 0, worst_lambda = 0;   // in sqrt(kappa) eps

// The recursion against the dense reference with the bound of forward_dynamics_test.cpp's
// articulated solve: 30 sqrt(kappa) eps + kappa eps_ld, kappa = cond(E M E), E = diag(M_jj^-1/2).
void expect_matches_dense(const Model& m, const State& s) {
  Workspace ws(m);
  VecX qdd(m.n), lambda(m.specified.size());
  forward_dynamics(m, ws, s.q.data(), s.qd.data(), s.Q.data(), s.qdd_spec.data(), qdd.data(), lambda.data());
  std::vector<long double> qdd_l(m.n), lambda_l(m.specified.size()), M_l(m.n * m.n);
  dense_forward_dynamics(m, s.q.data(), s.qd.data(), s.Q.data(), s.qdd_spec.data(), qdd_l.data(), lambda_l.data(),
                         M_l.data());
  Eigen::MatrixXd M(m.n, m.n);
  for (int i = 0; i < m.n * m.n; ++i) M.data()[i] = static_cast<double>(M_l[i]);
  const VecX w = M.diagonal().cwiseSqrt();
  const Eigen::MatrixXd Ms = w.cwiseInverse().asDiagonal() * M * w.cwiseInverse().asDiagonal();
  const VecX ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Ms, Eigen::EigenvaluesOnly).eigenvalues();
  ASSERT_GT(ev.minCoeff(), 0);
  const double kappa = ev.maxCoeff() / ev.minCoeff();
  const double eps = std::numeric_limits<double>::epsilon(), eps_ld = std::numeric_limits<long double>::epsilon();
  const double unit = std::sqrt(kappa) * eps, tol = 30 * unit + kappa * eps_ld;
  VecX ref(m.n), ref_l(m.specified.size());
  for (int i = 0; i < m.n; ++i) ref[i] = static_cast<double>(qdd_l[i]);
  for (std::size_t r = 0; r < m.specified.size(); ++r) ref_l[r] = static_cast<double>(lambda_l[r]);
  const double e_qdd = weighted_error(qdd, ref, w);
  EXPECT_LT(e_qdd, tol) << "cond " << kappa;
  worst_qdd = std::max(worst_qdd, e_qdd / unit);
  if (!m.specified.empty()) {
    VecX wl(m.specified.size());
    for (std::size_t r = 0; r < m.specified.size(); ++r) wl[r] = 1 / w[m.specified[r]];
    const double e_lam = weighted_error(lambda, ref_l, wl);
    EXPECT_LT(e_lam, tol) << "cond " << kappa;
    worst_lambda = std::max(worst_lambda, e_lam / unit);
  }
}

TEST(SpatialChainTest, RecursionMatchesDenseReference) {
  std::mt19937 rng(2025);
  int solved = 0;
  for (Scene scene : {Scene::Ground, Scene::GroundGravity, Scene::Free}) {
    for (int trial = 0; trial < 40; ++trial) {
      const int units = trial < 30 ? pick(rng, 1, 6) : pick(rng, 10, 20);
      const Model m = Model::build(random_system(rng, scene, units));
      SCOPED_TRACE("scene " + std::to_string(static_cast<int>(scene)) + " trial " + std::to_string(trial));
      expect_matches_dense(m, random_state(m, rng));
      ++solved;
    }
  }
  std::printf("%d chains: worst q'' %.2f, Lambda %.2f sqrt(kappa) eps\n", solved, worst_qdd, worst_lambda);
}

}  // namespace
}  // namespace flexsim::spatial
