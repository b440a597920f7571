// The spatial model's O(N) recursion against its dense long-double reference on random chains,
// the planar model's accelerations on planar scenes written as spatial ones, and a free
// system's momentum and power balance from the accelerations.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <unsupported/Eigen/AutoDiff>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "flexsim/forward_dynamics.hpp"
#include "flexsim/spatial/dynamics.hpp"
#include "flexsim/spatial/reference.hpp"
#include "spatial_chains.hpp"
#include "spatial_dense_errors.hpp"
#include "spatial_planar.hpp"

namespace flexsim::spatial {
namespace {

using namespace chains;

std::array<double, 3> random_axis(std::mt19937& rng) {
  switch (pick(rng, 0, 3)) {
    case 0:
      return {0, 0, 1};
    case 1:
      return {0, 1, 0};
    case 2:
      return {1, 0, 0};
    default:
      return {uni(rng, -1, 1), uni(rng, -1, 1), uni(rng, -1, 1) + 1.5};   // not normalised: build does it
  }
}

UnitDesc random_unit(std::mt19937& rng, bool planar) {
  UnitDesc u;
  u.slewing = Segment{uni(rng, 20, 300), uni(rng, 2, 10), 1e6, 0, 0};
  if (pick(rng, 0, 1)) {
    u.deployable = Segment{uni(rng, 10, 200), uni(rng, 0.5, 1) * u.slewing.L, 1e6, 0, 0};
    u.length = random_mode(rng);
    u.length.initial = u.slewing.L + u.deployable->L / 2;   // within [max(L_s, L_d), L_s + L_d]
  }
  // line masses have no inertia about their axes: the rotor's keeps alpha's row of M nonzero
  // where the joint turns about x, and a flexible joint's beta turns the unit about an axis
  // that is not its own (below)
  random_joint(rng, u.joint);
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

SystemDesc random_system(std::mt19937& rng, Scene scene, int units) {
  SystemDesc d = scene_system(rng, scene);
  for (int k = 0; k < units; ++k) d.units.push_back(random_unit(rng, false));
  return d;
}

State random_state(const Model& m, std::mt19937& rng) {
  State s = random_coordinates(m, rng, false, [&](int i, State& s) {
    const std::string& name = m.coords[i].name;
    if (name.rfind("x_1", 0) == 0 || name == "y_1" || name == "z_1") s.q[i] = uni(rng, -10, 10);
  });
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

double worst_qdd = 0, worst_lambda = 0, worst_kappa = 0;   // errors in sqrt(kappa) eps

// The recursion against the dense reference with the bound of forward_dynamics_test.cpp's
// articulated solve: 30 sqrt(kappa) eps + kappa eps_ld.
void expect_matches_dense(const Model& m, const State& s) {
  const DenseErrors e = dense_errors(m, s);
  ASSERT_TRUE(std::isfinite(e.kappa));
  worst_kappa = std::max(worst_kappa, e.kappa);
  const double unit = kappa_unit(e.kappa), tol = dense_bound(e.kappa);
  EXPECT_LT(e.qdd, tol) << "cond " << e.kappa;
  EXPECT_LT(e.lambda, tol) << "cond " << e.kappa;
  worst_qdd = std::max(worst_qdd, e.qdd / unit);
  worst_lambda = std::max(worst_lambda, e.lambda / unit);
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
  std::printf("%d chains (kappa up to %.1e): worst q'' %.2f, Lambda %.2f sqrt(kappa) eps\n", solved, worst_kappa,
              worst_qdd, worst_lambda);
}

// The bound of RecursionMatchesDenseReference carried to a quantity linear in q'', G q'' + g:
// with w = sqrt(diag M) and max_j w_j |dq''_j| <= 30 sqrt(kappa) eps max_j w_j |q''_j|,
// |G dq''| <= sum_j |G_j| / w_j 30 sqrt(kappa) eps max_j w_j |q''_j|.
struct Bound {
  Eigen::MatrixXd M;
  double kappa;
  VecX w;
  explicit Bound(const Model& m, const State& s) : M(m.n, m.n) {
    std::vector<long double> qdd(m.n), M_l(m.n * m.n);
    dense_forward_dynamics(m, s.q.data(), s.qd.data(), nullptr, nullptr, qdd.data(), nullptr, M_l.data());
    for (int i = 0; i < m.n * m.n; ++i) M.data()[i] = static_cast<double>(M_l[i]);
    w = M.diagonal().cwiseSqrt();
    const Eigen::MatrixXd Ms = w.cwiseInverse().asDiagonal() * M * w.cwiseInverse().asDiagonal();
    const VecX ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Ms, Eigen::EigenvaluesOnly).eigenvalues();
    kappa = ev.maxCoeff() / ev.minCoeff();
  }
  /// the bound on |G dq''| for a row G (size n), in units of sqrt(kappa) eps
  double unit(const VecX& G, const std::vector<long double>& qdd) const {
    double norm = 0;
    for (int j = 0; j < w.size(); ++j) norm = std::max(norm, w[j] * std::fabs(static_cast<double>(qdd[j])));
    return G.cwiseAbs().cwiseQuotient(w).sum() * norm * std::sqrt(kappa) * std::numeric_limits<double>::epsilon();
  }
};

std::vector<long double> recursion_qdd(const Model& m, const State& s, std::vector<double>* lambda = nullptr) {
  Workspace ws(m);
  std::vector<double> qdd(m.n), lam(m.specified.size());
  forward_dynamics(m, ws, s.q.data(), s.qd.data(), s.Q.data(), s.qdd_spec.data(), qdd.data(), lam.data());
  if (lambda) *lambda = lam;
  return std::vector<long double>(qdd.begin(), qdd.end());
}

// A free system with no external force (the platform's six coordinates free and unforced; the
// joints' torques, dampers, springs and multipliers act between bodies): dH/dt = 0 and dP/dt = 0,
// computed in long double from the recursion's q'' (reference::momentum_rates), within the
// recursion's error bound carried through dH/dt = G_H q'' + ..., dP/dt = G_P q'' + ...
// (G_H = sum I Jw + m (x - x_c) x Jx, G_P = sum m Jx, from the elements' Jacobians).
TEST(SpatialFreeSystemTest, MomentumRatesVanish) {
  std::mt19937 rng(11);
  double worst = 0;
  for (int trial = 0; trial < 40; ++trial) {
    SystemDesc d = random_system(rng, Scene::Free, pick(rng, 1, 8));
    d.platform->pitch.mode = d.platform->roll.mode = d.platform->yaw.mode = CoordMode::Free;
    const Model m = Model::build(d);
    State s = random_state(m, rng);
    for (int j = 0; j < 6; ++j) s.Q[j] = 0;
    const std::vector<long double> qdd = recursion_qdd(m, s);
    reference::V3 dH, dP;
    reference::momentum_rates(m, s.q.data(), s.qd.data(), qdd.data(), dH, dP);
    const std::vector<reference::Mass> es = reference::masses(m, s.q.data(), s.qd.data(), nullptr, true);
    reference::V3 xc = reference::V3::Zero();
    long double M = 0;
    for (const reference::Mass& e : es) xc += e.m * e.x, M += e.m;
    xc /= M;
    reference::MatX GH = reference::MatX::Zero(3, m.n), GP = GH;
    for (const reference::Mass& e : es) {
      GH += e.I * e.Jw;
      for (int j = 0; j < m.n; ++j) GH.col(j) += e.m * (e.x - xc).cross(reference::V3(e.Jx.col(j)));
      GP += e.m * e.Jx;
    }
    const Bound bound(m, s);
    for (int i = 0; i < 3; ++i) {
      const double uH = bound.unit(GH.row(i).cast<double>().transpose(), qdd);
      const double uP = bound.unit(GP.row(i).cast<double>().transpose(), qdd);
      EXPECT_LT(std::fabs(static_cast<double>(dH[i])), 30 * uH) << "trial " << trial << " H_" << i;
      EXPECT_LT(std::fabs(static_cast<double>(dP[i])), 30 * uP) << "trial " << trial << " P_" << i;
      worst = std::max({worst, std::fabs(static_cast<double>(dH[i])) / uH, std::fabs(static_cast<double>(dP[i])) / uP});
    }
  }
  std::printf("momentum rates: worst %.3f of the bound's sqrt(kappa) eps\n", worst);
}

// The power balance dE/dt = Q.q' + Lambda.q'_s - sum c beta'^2 (the multipliers' power on the
// specified coordinates), the energy's rate from the recursion's q'' in long double
// (reference::energy_rate), on ground, gravity and free scenes with every pattern; the bound
// carried through dE/dt = q'^T M q'' + ... (G = q'^T M).
TEST(SpatialChainTest, PowerBalance) {
  std::mt19937 rng(13);
  double worst = 0;
  for (Scene scene : {Scene::Ground, Scene::GroundGravity, Scene::Free}) {
    for (int trial = 0; trial < 30; ++trial) {
      const Model m = Model::build(random_system(rng, scene, pick(rng, 1, 8)));
      const State s = random_state(m, rng);
      std::vector<double> lambda;
      const std::vector<long double> qdd = recursion_qdd(m, s, &lambda);
      long double power = 0;
      for (int j = 0; j < m.n; ++j) power += static_cast<long double>(s.Q[j]) * s.qd[j];
      for (std::size_t r = 0; r < m.specified.size(); ++r)
        power += static_cast<long double>(lambda[r]) * s.qd[m.specified[r]];
      for (std::size_t k = 0; k < m.desc.units.size(); ++k) {
        const int b = m.beta(k);
        if (b >= 0) power -= static_cast<long double>(m.desc.units[k].joint.damping) * s.qd[b] * s.qd[b];
      }
      const long double rate = reference::energy_rate(m, s.q.data(), s.qd.data(), qdd.data());
      const Bound bound(m, s);
      const double unit = bound.unit(bound.M * Eigen::Map<const VecX>(s.qd.data(), m.n), qdd);
      // the multipliers' power carries their error too, bounded as RecursionMatchesDenseReference's:
      // |dLambda_r| <= w_r 30 sqrt(kappa) eps max_r' |Lambda_r'| / w_r'
      double lam_norm = 0, lam_unit = 0;
      for (std::size_t r = 0; r < m.specified.size(); ++r)
        lam_norm = std::max(lam_norm, std::fabs(lambda[r]) / bound.w[m.specified[r]]);
      for (std::size_t r = 0; r < m.specified.size(); ++r)
        lam_unit += std::fabs(s.qd[m.specified[r]]) * bound.w[m.specified[r]];
      lam_unit *= lam_norm * std::sqrt(bound.kappa) * std::numeric_limits<double>::epsilon();
      const double err = static_cast<double>(std::fabs(rate - power));
      EXPECT_LT(err, 30 * (unit + lam_unit)) << "scene " << static_cast<int>(scene) << " trial " << trial;
      worst = std::max(worst, err / (unit + lam_unit));
    }
  }
  std::printf("power balance: worst %.3f of the bound's sqrt(kappa) eps\n", worst);
}

// The API's energies and momentum: T = 1/2 q'^T M q' with the dense reference's M (assembled from
// the Jacobians, not from the elements' velocities) on random chains; closed forms for a spinning
// platform (T, H) and a rod and payload in the field (V).
TEST(SpatialEnergyTest, KineticEnergyIsTheMassMatrixForm) {
  std::mt19937 rng(17);
  for (Scene scene : {Scene::Ground, Scene::Free}) {
    for (int trial = 0; trial < 20; ++trial) {
      const Model m = Model::build(random_system(rng, scene, pick(rng, 1, 8)));
      const State s = random_state(m, rng);
      std::vector<long double> qdd(m.n), M(m.n * m.n);
      dense_forward_dynamics(m, s.q.data(), s.qd.data(), nullptr, nullptr, qdd.data(), nullptr, M.data());
      long double T = 0;
      for (int i = 0; i < m.n; ++i) {
        for (int j = 0; j < m.n; ++j) T += 0.5L * s.qd[i] * M[i + j * m.n] * s.qd[j];
      }
      EXPECT_NEAR(kinetic_energy(m, s.q.data(), s.qd.data()), static_cast<double>(T), 1e-13 * static_cast<double>(T));
    }
  }
}

TEST(SpatialEnergyTest, ClosedForms) {
  // a free platform alone, pitching at p' and drifting at D': T and H about its centre
  SystemDesc d;
  d.model = ModelKind::Spatial;
  d.env.type = EnvType::Free;
  d.env.gravity = GravityModel::None;
  PlatformDesc p;
  p.beam = Segment{1200, 30, 1e9, 0, 0};
  p.hub = Hub{300, {50, 60, 70}};
  p.pitch.mode = p.roll.mode = p.yaw.mode = CoordMode::Free;
  d.platform = p;
  const Model m = Model::build(d);
  const std::vector<double> q = {1, 2, 3, 0.4, 0, 0}, qd = {0.1, -0.2, 0.3, 0.05, 0, 0};
  const double J = 70 + 1200.0 * 30 * 30 / 12, mass = 1500;
  EXPECT_NEAR(kinetic_energy(m, q.data(), qd.data()), 0.5 * J * 0.05 * 0.05 + 0.5 * mass * 0.14, 1e-12 * mass);
  const std::array<double, 3> H = angular_momentum(m, q.data(), qd.data());
  EXPECT_NEAR(H[0], 0, 1e-12 * J);
  EXPECT_NEAR(H[1], 0, 1e-12 * J);
  EXPECT_NEAR(H[2], J * 0.05, 1e-12 * J);
  // a ground rod (200 kg, 6 m) with a 50 kg payload at alpha about z, in g; a flexible joint's spring
  SystemDesc g;
  g.model = ModelKind::Spatial;
  g.env.type = EnvType::Ground;
  g.env.gravity = GravityModel::Uniform;
  g.env.g = 9.81;
  UnitDesc u;
  u.slewing = Segment{200, 6, 1e6, 0, 0};
  u.payload = Payload{50, 1};
  u.joint.rigid = false;
  u.joint.stiffness = 400;
  u.joint.rotor_inertia = 1;
  g.units = {u};
  const Model mg = Model::build(g);
  const std::vector<double> qg = {0.3, 0.1};   // alpha, beta
  const double V = 9.81 * (200 * 3 + 50 * 6) * std::sin(0.4) + 0.5 * 400 * 0.01;
  EXPECT_NEAR(potential_energy(mg, qg.data()), V, 1e-12 * V);
}

// Planar reduction: a planar scene (every axis z, nothing out of the plane) as a spatial one.
// Ground scenes against the planar ground model; free scenes against the planar orbit model
// with gravity: none (a free-floating platform, polar r, theta of D_1, psi_1 the inertial pitch),
// the free scene's roll and yaw free with a hub diag(J, J, 0) (SPATIAL.md S7).  The planar
// coordinates from the spatial ones: psi_k = sum_j<=k (alpha_j + beta_j) (+ psi_1), x = r cos theta,
// y = r sin theta; generalized forces on alpha, l, s and pitch only (the same virtual motions in
// both), so the multipliers of the specified alpha, l, s and pitch are the same.
void expect_planar_reduction(const SystemDesc& d, std::mt19937& rng) {
  const flexsim::Model pm = flexsim::Model::build(planar_description(d));
  const Model sm = Model::build(d);
  State s = random_state(sm, rng);
  for (int i = 0; i < sm.n; ++i) {
    const std::string& c = sm.coords[i].name;
    const bool forced = c == "pitch" || c == "s" || c.rfind("alpha_", 0) == 0 || c.rfind("length_", 0) == 0;
    if (!forced) s.Q[i] = 0;
    if (c == "z_1" || c == "roll" || c == "yaw") s.q[i] = s.qd[i] = 0;
  }
  Workspace ws(sm);
  std::vector<double> qdd(sm.n), lambda(sm.specified.size());
  forward_dynamics(sm, ws, s.q.data(), s.qd.data(), s.Q.data(), s.qdd_spec.data(), qdd.data(), lambda.data());
  // the planar state
  const int n = pm.n;
  std::vector<double> q(n, 0), qd(n, 0), Q(n, 0), spec(pm.specified.size(), 0), pqdd(n), plambda(pm.specified.size());
  double psi = 0, psid = 0;
  Polar p;
  if (sm.free_root) {
    p = Polar(s.q.data(), s.qd.data());
    psi = s.q[3];
    psid = s.qd[3];
  }
  for (int i = 0; i < n; ++i) {
    const std::string& c = pm.coords[i].name;
    if (c == "r") q[i] = p.r, qd[i] = p.rd;
    if (c == "theta") q[i] = p.th, qd[i] = p.thd;
    if (c.rfind("psi_", 0) == 0) {   // a flexible joint's unit angle: after the previous units'
      const int k = std::stoi(c.substr(4)) - 1;
      double a = psi, ad = psid;
      for (int j = 0; j <= k; ++j) {
        a += s.q[sm.alpha(j)] + (sm.beta(j) >= 0 ? s.q[sm.beta(j)] : 0);
        ad += s.qd[sm.alpha(j)] + (sm.beta(j) >= 0 ? s.qd[sm.beta(j)] : 0);
      }
      q[i] = a, qd[i] = ad;
    }
    const int j = sm.find(c);
    if (j >= 0) q[i] = s.q[j], qd[i] = s.qd[j], Q[i] = s.Q[j];
  }
  for (std::size_t r = 0; r < pm.specified.size(); ++r) {
    const int j = sm.find(pm.coords[pm.specified[r]].name);
    if (j >= 0) spec[r] = s.qdd_spec[sm.slot[j]];
  }
  flexsim::Workspace pws(pm);
  flexsim::forward_dynamics(pm, pws, q.data(), qd.data(), Q.data(), spec.data(), pqdd.data(), plambda.data());
  // the spatial accelerations in planar coordinates
  std::vector<double> mapped(n, 0);
  double scale = 0;
  for (int i = 0; i < n; ++i) {
    const std::string& c = pm.coords[i].name;
    double a = 0;
    if (sm.free_root && (c == "r" || c == "theta")) {
      a = p.acceleration(c, qdd[0], qdd[1]);
    } else if (c.rfind("psi_", 0) == 0) {
      const int k = std::stoi(c.substr(4)) - 1;
      a = sm.free_root ? qdd[3] : 0;
      for (int j = 0; j <= k; ++j) a += qdd[sm.alpha(j)] + (sm.beta(j) >= 0 ? qdd[sm.beta(j)] : 0);
    } else if (sm.find(c) >= 0) {
      a = qdd[sm.find(c)];
    }
    mapped[i] = a;
    scale = std::max(scale, std::fabs(pqdd[i]));
  }
  for (int i = 0; i < n; ++i) EXPECT_NEAR(mapped[i], pqdd[i], 1e-12 * scale) << pm.coords[i].name;
  for (const char* c : {"z_1", "roll", "yaw"}) {
    if (sm.find(c) >= 0) EXPECT_EQ(qdd[sm.find(c)], 0) << c;
  }
  double lscale = 0;
  for (double l : plambda) lscale = std::max(lscale, std::fabs(l));
  for (std::size_t r = 0; r < pm.specified.size(); ++r) {
    const int j = sm.find(pm.coords[pm.specified[r]].name);
    if (j >= 0) EXPECT_NEAR(lambda[sm.slot[j]], plambda[r], 1e-12 * lscale) << pm.coords[pm.specified[r]].name;
  }
}

TEST(SpatialPlanarReductionTest, GroundAndFreeScenesGiveThePlanarAccelerations) {
  std::mt19937 rng(7);
  for (Scene scene : {Scene::Ground, Scene::GroundGravity, Scene::Free}) {
    for (int trial = 0; trial < 30; ++trial) {
      SystemDesc d = random_system(rng, scene, pick(rng, 1, 6));
      for (UnitDesc& u : d.units) {
        u.joint.axis = {0, 0, 1};
        if (u.payload) u.payload->inertia_x = u.payload->inertia_y = 0;
      }
      if (d.platform) {
        const double J = d.platform->hub.inertia[0];
        d.platform->hub = Hub{0, {J, J, 0}};
        d.platform->roll.mode = d.platform->yaw.mode = CoordMode::Free;
      }
      SCOPED_TRACE("scene " + std::to_string(static_cast<int>(scene)) + " trial " + std::to_string(trial));
      expect_planar_reduction(d, rng);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// A flexible body's blocks (flexible_body.cpp) against the rigid recursion: a test kernel whose
// four "modal" coordinates eta = (s, theta_0, theta_1, theta_2) are joints in disguise (the tip
// r = (L + s, 0, 0), its frame R_z(theta_0) R_y(-theta_1) R_x(theta_2)), carrying a rigid body at
// the tip (mass m_tip at d in the tip frame, inertia J_T about its centre) beside the body's line
// mass on [0, L].  Its T = u^T M(eta) u / 2 is that system's, M from the tip frame's velocity in
// its own axes (the rates of the z-y-x angles there, not the recursion's body-axes form), b from
// the header's Boltzmann-Hamel form with dM/deta by automatic differentiation.  The same system
// is a rigid chain: the unit's body with the line mass, then a prismatic joint along x at L and
// revolute joints about z, -y and x carrying the tip body (and the payload's rotary inertia, the
// flexible model's Fixed node there), the next unit hanging from the last.
namespace disguise {

using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 4, 1>>;
Vec3 d_tip(0.3, -0.2, 0.1);
double m_T = 10;   // the tip body's mass beyond the payload's m_tip (the slide s has inertia on a last unit)
Mat3 J_T = Vec3(2.0, 3.0, 1.5).asDiagonal();
double K_eta[4] = {50, 80, 120, 60};

template <class T>
using M3 = Eigen::Matrix<T, 3, 3>;
template <class T>
M3<T> rot(int axis, T a) {
  using std::cos;
  using std::sin;
  const T c = cos(a), s = sin(a);
  M3<T> R = M3<T>::Identity();
  const int j = (axis + 1) % 3, k = (axis + 2) % 3;
  R(j, j) = c, R(j, k) = -s, R(k, j) = s, R(k, k) = c;
  return R;
}
template <class T>
M3<T> cross(const Eigen::Matrix<T, 3, 1>& r) {
  M3<T> R;
  R << T(0), -r.z(), r.y(), r.z(), T(0), -r.x(), -r.y(), r.x(), T(0);
  return R;
}

/// M(eta) (10 x 10) over u = (omega, v, eta') of the disguised body.
template <class T>
Eigen::Matrix<T, 10, 10> mass(const generated::SpatialUnitParams& p, const T* eta) {
  using V3T = Eigen::Matrix<T, 3, 1>;
  const M3<T> Rx = rot<T>(0, eta[3]), Ry = rot<T>(1, -eta[2]), Rz = rot<T>(2, eta[1]);
  const M3<T> Et = (Rz * Ry * Rx).transpose();
  const V3T r(T(p.L) + eta[0], T(0), T(0));
  Eigen::Matrix<T, 6, 10> Psi = Eigen::Matrix<T, 6, 10>::Zero();   // tip frame's velocity, tip axes
  Psi.template block<3, 3>(0, 0) = Et;
  Psi.template block<3, 3>(3, 3) = Et;
  Psi.template block<3, 3>(3, 0) = -Et * cross<T>(r);
  Psi.template block<3, 1>(3, 6) = Et.col(0);
  Psi.template block<3, 1>(0, 7) = Rx.transpose() * Ry.transpose() * V3T::UnitZ();
  Psi.template block<3, 1>(0, 8) = -(Rx.transpose() * V3T::UnitY());
  Psi.template block<3, 1>(0, 9) = V3T::UnitX();
  const V3T d = d_tip.cast<T>();
  const T mt(p.m_tip + m_T);
  Eigen::Matrix<T, 6, 6> I;
  I << J_T.cast<T>() + mt * (d.squaredNorm() * M3<T>::Identity() - d * d.transpose()), mt * cross<T>(d),
      mt * cross<T>(d).transpose(), mt * M3<T>::Identity();
  Eigen::Matrix<T, 10, 10> M = Psi.transpose() * I * Psi;
  const double m = p.m, L = p.L;   // the line mass, constant in the body's frame
  M(1, 1) += T(m * L * L / 3), M(2, 2) += T(m * L * L / 3);
  for (int i = 3; i < 6; ++i) M(i, i) += T(m);
  const M3<T> H = cross<T>(V3T(T(m * L / 2), T(0), T(0)));
  M.template block<3, 3>(0, 3) += H;
  M.template block<3, 3>(3, 0) += H.transpose();
  return M;
}

void kernel_mass(const generated::SpatialUnitParams& p, const double* eta, double* out) {
  Eigen::Map<Eigen::Matrix<double, 10, 10>>(out) += mass<double>(p, eta);
}

void kernel_bias(const generated::SpatialUnitParams& p, const double* eta, const double* u, double* out) {
  AD e[4];
  for (int k = 0; k < 4; ++k) e[k] = AD(eta[k], 4, k);
  const Eigen::Matrix<AD, 10, 10> Ma = mass<AD>(p, e);
  const Eigen::Map<const Eigen::Matrix<double, 10, 1>> U(u);
  Eigen::Matrix<double, 10, 1> b = Eigen::Matrix<double, 10, 1>::Zero(), P = mass<double>(p, eta) * U;
  for (int k = 0; k < 4; ++k) {
    Eigen::Matrix<double, 10, 10> dM;
    for (int i = 0; i < 100; ++i) dM.data()[i] = Ma.data()[i].derivatives()[k];
    b += dM * U * u[6 + k];
    b[6 + k] -= U.dot(dM * U) / 2;
  }
  const Vec3 w = U.head<3>(), v = U.segment<3>(3), pw = P.head<3>(), pv = P.segment<3>(3);
  b.head<3>() += w.cross(pw) + v.cross(pv);
  b.segment<3>(3) += w.cross(pv);
  Eigen::Map<Eigen::Matrix<double, 10, 1>>(out) += b;
}

void kernel_stiffness(const generated::SpatialUnitParams&, double* K) {
  for (int k = 0; k < 4; ++k) K[k] = K_eta[k];
}

void kernel_tip(const generated::SpatialUnitParams& p, double, const double* eta, const double*, double* r, double* J,
                double* rdd, double* theta, double* dtheta) {
  r[0] = p.L + eta[0], r[1] = r[2] = 0;
  for (int i = 0; i < 12; ++i) J[i] = dtheta[i] = 0;
  J[0] = 1;
  for (int i = 0; i < 3; ++i) {
    rdd[i] = 0;
    theta[i] = eta[1 + i];
    dtheta[3 * (1 + i) + i] = 1;
  }
}

const generated::SpatialUnitKernel kernel = [] {
  generated::SpatialUnitKernel k{};
  k.name = "disguise";
  k.nv = 2, k.nw = 2, k.nt = 0, k.n = 10;   // nv + nw = 4 modal coordinates, as its model's unit has
  k.mass = kernel_mass;
  k.bias = kernel_bias;
  k.stiffness = kernel_stiffness;
  k.tip = kernel_tip;
  return k;
}();

/// The flexible model of `d` (its flexible units' kernels the test's) and the same system as a rigid chain.
void models(const SystemDesc& d, Model& flex, Model& rigid) {
  flex = Model::build(d);
  for (Flex& f : flex.flex) f.kernel = &kernel;
  rigid = flex;
  rigid.flex.clear();
  std::vector<Node> nodes;
  for (std::size_t i = 0; i < flex.nodes.size(); ++i) {
    Node b = flex.nodes[i];
    if (b.type == Node::Fixed) {   // the payload's rotary inertia: on the tip body, same frame
      nodes.back().I += b.I;
      continue;
    }
    if (b.flex < 0) {
      nodes.push_back(b);
      continue;
    }
    const Flex& f = flex.flex[b.flex];
    const double m = f.params.m, L = f.params.L, mt = f.params.m_tip + m_T;
    b.flex = -1;
    b.mass += m;
    b.h.x() += m * L / 2;
    b.I(1, 1) += m * L * L / 3, b.I(2, 2) += m * L * L / 3;
    nodes.push_back(b);
    Node slide;
    slide.type = Node::Prismatic;
    slide.axis = Vec3::UnitX();
    slide.axis_index = 0;
    slide.coord = f.eta0;
    slide.offset = Vec3(L, 0, 0);
    const Vec3 axes[3] = {Vec3::UnitZ(), -Vec3::UnitY(), Vec3::UnitX()};
    const int index[3] = {2, -1, 0};
    for (int j = 0; j < 4; ++j) {
      Node n = slide;
      if (j > 0) n.type = Node::Revolute, n.axis = axes[j - 1], n.axis_index = index[j - 1], n.offset.setZero();
      n.coord = f.eta0 + j;
      n.K = K_eta[j];
      n.c = f.damping[j];
      nodes.push_back(n);
    }
    Node& t = nodes.back();
    t.mass = mt;
    t.h = mt * d_tip;
    t.I = J_T + mt * (d_tip.squaredNorm() * Mat3::Identity() - d_tip * d_tip.transpose());
  }
  rigid.nodes = nodes;
}

/// M of a rigid chain from the recursion's responses to unit forces at rest (every coordinate
/// free, no springs, no gravity: the response is M^-1 e_j alone, not a difference).
Eigen::MatrixXd mass_matrix(Model m, const std::vector<double>& q) {
  m.slot.assign(m.n, -1);
  m.specified.clear();
  m.gravity.setZero();
  for (Node& b : m.nodes) b.K = 0;
  Workspace ws(m);
  const std::vector<double> zero(m.n, 0.0);
  std::vector<double> Q(m.n, 0.0), base(m.n), col(m.n);
  forward_dynamics(m, ws, q.data(), zero.data(), Q.data(), nullptr, base.data(), nullptr);
  Eigen::MatrixXd Minv(m.n, m.n);
  for (int j = 0; j < m.n; ++j) {
    Q[j] = 1;
    forward_dynamics(m, ws, q.data(), zero.data(), Q.data(), nullptr, col.data(), nullptr);
    Q[j] = 0;
    for (int i = 0; i < m.n; ++i) Minv(i, j) = col[i] - base[i];
  }
  return Minv.inverse();
}

}   // namespace disguise

// Random chains of every kind above with some fixed-length units flexible (the disguised kernel):
// q'' and Lambda of the flexible recursion against the rigid one's, each within 30 sqrt(kappa) eps
// of the exact solution, so within 60 sqrt(kappa) eps of each other (kappa of M from the rigid
// recursion's responses).
TEST(SpatialFlexibleBodyTest, DisguisedJointsMatchTheRigidRecursion) {
  std::mt19937 rng(29);
  double worst_q = 0, worst_l = 0;
  int flexible = 0;
  for (Scene scene : {Scene::Ground, Scene::GroundGravity, Scene::Free}) {
    for (int trial = 0; trial < 30; ++trial) {
      SystemDesc d = random_system(rng, scene, pick(rng, 1, 6));
      for (UnitDesc& u : d.units) {
        if (u.deployable || pick(rng, 0, 2) == 0) continue;
        u.modes = 2, u.modes_w = 2;
        u.slewing_w.EI_w = u.slewing.EI;
        u.modal_damping = {uni(rng, 0, 5), uni(rng, 0, 5)};
        u.modal_damping_w = {uni(rng, 0, 5), uni(rng, 0, 5)};
        ++flexible;
      }
      Model mf, mr;
      disguise::models(d, mf, mr);
      State s = random_state(mf, rng);
      for (const Flex& f : mf.flex)   // deflections as beta's in random_state: s (r = L + s) and the tip's angles
        for (int j = 0; j < 4; ++j) s.q[f.eta0 + j] = uni(rng, -0.3, 0.3);
      Workspace wf(mf), wr(mr);
      VecX qf(mf.n), qr(mf.n), lf(mf.specified.size()), lr(mf.specified.size());
      forward_dynamics(mf, wf, s.q.data(), s.qd.data(), s.Q.data(), s.qdd_spec.data(), qf.data(), lf.data());
      forward_dynamics(mr, wr, s.q.data(), s.qd.data(), s.Q.data(), s.qdd_spec.data(), qr.data(), lr.data());
      // the joints' points and the tip through the deflected tips (points.cpp): the rigid chain's
      // frames; its last unit's tip is the last node's origin when that unit is flexible
      std::vector<Vec3> jf, jr;
      Vec3 tf, tr;
      joint_points(mf, s.q.data(), jf, tf);
      if (mf.unit_flex.back() >= 0) mr.desc.units.back().slewing.L = 0;
      joint_points(mr, s.q.data(), jr, tr);
      double size = 0;
      for (const UnitDesc& u : d.units) size += u.slewing.L + (u.deployable ? u.deployable->L : 0);
      for (std::size_t k = 0; k < jf.size(); ++k) EXPECT_LT((jf[k] - jr[k]).norm(), 1e-13 * size) << "joint " << k;
      EXPECT_LT((tf - tr).norm(), 1e-13 * size);
      const Eigen::MatrixXd M = disguise::mass_matrix(mr, s.q);
      const VecX w = M.diagonal().cwiseSqrt();
      const Eigen::MatrixXd Ms = w.cwiseInverse().asDiagonal() * M * w.cwiseInverse().asDiagonal();
      const VecX ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Ms, Eigen::EigenvaluesOnly).eigenvalues();
      const double unit = std::sqrt(ev.maxCoeff() / ev.minCoeff()) * std::numeric_limits<double>::epsilon();
      const double e = weighted_error(qf, qr, w);
      EXPECT_LT(e, 60 * unit) << "scene " << static_cast<int>(scene) << " trial " << trial;
      worst_q = std::max(worst_q, e / unit);
      if (!mf.specified.empty()) {
        VecX wl(mf.specified.size());
        for (std::size_t r = 0; r < mf.specified.size(); ++r) wl[r] = 1 / w[mf.specified[r]];
        const double el = weighted_error(lf, lr, wl);
        EXPECT_LT(el, 60 * unit) << "scene " << static_cast<int>(scene) << " trial " << trial;
        worst_l = std::max(worst_l, el / unit);
      }
    }
  }
  std::printf("disguised flexible bodies (%d): worst q'' %.2f, Lambda %.2f sqrt(kappa) eps\n", flexible, worst_q,
              worst_l);
}

// Model::build takes each flexible unit's kernel from the catalogue, and names units[k].modes
// where the catalogue has none for its set (the first set past it, found from the catalogue
// itself) or where the unit would run in the Earth's field (its modes' field terms are not there).
TEST(SpatialFlexibleBodyTest, TheCatalogueGivesTheKernelOrTheKeyIsRefused) {
  std::mt19937 rng(3);
  SystemDesc d = random_system(rng, Scene::Ground, 2);
  for (UnitDesc& u : d.units) u.deployable.reset(), u.length = CoordSpec{};
  UnitDesc& u = d.units[1];
  u.modes = 1, u.modes_w = 1, u.torsion_modes = 1;
  u.slewing_w = SegmentW{3e5, 2e5, 0.5};
  const Model m = Model::build(d);
  ASSERT_EQ(m.flex.size(), 1u);
  EXPECT_EQ(m.flex[0].kernel, generated::find_spatial_unit_kernel(1, 1, 1));
  ASSERT_NE(m.flex[0].kernel, nullptr);
  int past = 1;
  while (generated::find_spatial_unit_kernel(past, 0, 0)) ++past;
  u.modes = past, u.modes_w = 0, u.torsion_modes = 0;
  try {
    Model::build(d);
    ADD_FAILURE() << "modes " << past << " not refused";
  } catch (const ModelError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("units[1].modes: ", 0), 0u) << e.what();
  }
  u.modes = 1;
  d.env.type = EnvType::Orbit;
  d.env.gravity = GravityModel::Gradient;
  d.platform = PlatformDesc{};
  d.platform->beam = Segment{1e4, 50, 1e9, 0, 0};
  EXPECT_NO_THROW(Model::build(d));   // the gradient field on a flexible unit (spatial_orbit_test)
  d.env.gravity = GravityModel::Exact;
  try {
    Model::build(d);
    ADD_FAILURE() << "exact on a flexible unit not refused";
  } catch (const ModelError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("environment.gravity: ", 0), 0u) << e.what();
  }
}

// The recursion with the generated kernels against the dense reference's own flexible units
// (its shapes and Gauss points, reference_shapes.cpp), the bound of RecursionMatchesDenseReference:
// random chains of the kinds above with fixed-length units flexible by a random set of the
// catalogue (bending along y, z, twist; stiffening; modal dampers; payloads with three inertias),
// small deflections as the reference's own tests take them (lambda_j^2 delta_j / L < 0.02: the
// truncated foreshortening's M stays definite) and random rates.
TEST(SpatialFlexibleBodyTest, RecursionMatchesDenseReference) {
  std::mt19937 rng(31);
  worst_qdd = worst_lambda = worst_kappa = 0;
  int flexible = 0, chains = 0, over = 0;
  for (Scene scene : {Scene::Ground, Scene::GroundGravity, Scene::Free}) {
    for (int trial = 0; trial < 30; ++trial) {
      SystemDesc d = random_system(rng, scene, trial < 25 ? pick(rng, 1, 5) : pick(rng, 10, 14));
      for (UnitDesc& u : d.units) {
        if (pick(rng, 0, 3) == 0) continue;
        u.deployable.reset();
        u.length = CoordSpec{};
        do {
          u.modes = pick(rng, 0, 2), u.modes_w = pick(rng, 0, 2), u.torsion_modes = pick(rng, 0, kMaxTorsionModes);
        } while (u.modes + u.modes_w + u.torsion_modes == 0 ||
                 !generated::find_spatial_unit_kernel(u.modes, u.modes_w, u.torsion_modes));
        u.slewing.EI = uni(rng, 1e4, 1e6);
        u.slewing_w = SegmentW{uni(rng, 1e4, 1e6), uni(rng, 1e3, 1e5), uni(rng, 0.01, 1)};
        u.slewing.stiffening = u.modes + u.modes_w > 0 ? pick(rng, 0, 1) : 0;
        for (int j = 0; j < u.modes; ++j) u.modal_damping.push_back(uni(rng, 0, 5));
        for (int j = 0; j < u.modes_w; ++j) u.modal_damping_w.push_back(uni(rng, 0, 5));
        ++flexible;
      }
      const Model m = Model::build(d);
      State s = random_state(m, rng);
      for (int i = 0; i < m.n; ++i) {
        const Coordinate& c = m.coords[i];
        if (c.kind == CoordKind::Twist) s.q[i] = uni(rng, -0.3, 0.3);
        if (c.kind != CoordKind::Delta) continue;
        const int j = std::stoi(c.name.substr(c.name.rfind('_') + 1));
        const double lambda = (2 * j - 1) * M_PI / 2;
        s.q[i] = uni(rng, -0.02, 0.02) * m.desc.units[c.unit].slewing.L / (lambda * lambda);
      }
      const DenseErrors e = dense_errors(m, s);
      ASSERT_TRUE(std::isfinite(e.kappa));
      const double unit = kappa_unit(e.kappa), worst = std::max(e.qdd, e.lambda);
      EXPECT_LT(worst, dense_bound(e.kappa, true))
          << "scene " << static_cast<int>(scene) << " trial " << trial;
      if (worst > dense_bound(e.kappa)) ++over;
      worst_kappa = std::max(worst_kappa, e.kappa);
      worst_qdd = std::max(worst_qdd, e.qdd / unit);
      worst_lambda = std::max(worst_lambda, e.lambda / unit);
      ++chains;
    }
  }
  std::printf(
      "%d chains, %d flexible units (kappa up to %.1e): worst q'' %.2f, Lambda %.2f sqrt(kappa) eps; "
      "%d beyond 30 sqrt(kappa) eps\n",
      chains, flexible, worst_kappa, worst_qdd, worst_lambda, over);
}

}   // namespace
}   // namespace flexsim::spatial
