// The spatial rigid model in orbit (SPATIAL.md S2, S4; docs/spatial.md, "Orbit scenes"): the
// recursion against the dense long-double reference on random orbit chains in every field, the
// planar orbit model's accelerations on planar scenes written as spatial ones, the classical
// gravity-gradient libration of a rigid platform, and the gradient expansion against the exact
// potential within a bound on its remainder.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <cstdio>
#include <limits>
#include <random>

#include "flexsim/forward_dynamics.hpp"
#include "flexsim/spatial/dynamics.hpp"
#include "flexsim/spatial/reference.hpp"

namespace flexsim::spatial {
namespace {

using VecX = Eigen::VectorXd;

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
    case 0:
      return {0, 0, 1};
    case 1:
      return {0, 1, 0};
    case 2:
      return {1, 0, 0};
    default:
      return {uni(rng, -1, 1), uni(rng, -1, 1), uni(rng, -1, 1) + 1.5};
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
  u.joint.mass = uni(rng, 0, 50);
  u.joint.rotor_inertia = uni(rng, 1, 20);   // keeps alpha's row of M nonzero about any axis
  if (pick(rng, 0, 1)) {
    u.joint.rigid = false;
    u.joint.stiffness = uni(rng, 1e2, 1e4);
    u.joint.damping = uni(rng, 0, 50);
  }
  if (!planar) u.joint.axis = random_axis(rng);
  if (!u.joint.rigid && u.joint.axis[0] == 1) u.joint.axis = {1, 1, 0};
  if (pick(rng, 0, 1)) {
    Payload p{uni(rng, 1, 300), planar ? 0 : uni(rng, 0, 20)};
    if (!planar) p.inertia_x = uni(rng, 0, 20), p.inertia_y = uni(rng, 0, 20);
    u.payload = p;
  }
  u.alpha = random_mode(rng);
  return u;
}

SystemDesc random_orbit_system(std::mt19937& rng, GravityModel field, int units, bool planar) {
  SystemDesc d;
  d.model = ModelKind::Spatial;
  d.env.type = EnvType::Orbit;
  d.env.gravity = field;
  d.env.altitude = uni(rng, 300e3, 2000e3);
  PlatformDesc p;
  p.beam = Segment{uni(rng, 1e3, 1e5), uni(rng, 10, 120), 1e9, 0, 0};
  p.hub.mass = uni(rng, 0, 1e3);
  p.hub.inertia = {uni(rng, 10, 1e4), uni(rng, 0, 1e4), uni(rng, 0, 1e4)};
  p.pitch = random_mode(rng);
  p.roll = random_mode(rng);
  p.yaw = random_mode(rng);
  d.platform = p;
  d.base.s = random_mode(rng);
  d.base.mass = uni(rng, 0, 100);
  for (int k = 0; k < units; ++k) d.units.push_back(random_unit(rng, planar));
  return d;
}

struct State {
  std::vector<double> q, qd, Q, qdd_spec;
};

/// Near the reference circular orbit; `quiet`: every rate, force and specified acceleration of
/// the field's order (n^2), so that the tidal terms are the accelerations' larger part.
State orbit_state(const Model& m, std::mt19937& rng, bool quiet) {
  State s{std::vector<double>(m.n), std::vector<double>(m.n), std::vector<double>(m.n),
          std::vector<double>(m.specified.size())};
  const double rate = quiet ? 1e-3 : 0.5, force = quiet ? 1e-3 : 100, acc = quiet ? 1e-6 : 0.3;
  for (int i = 0; i < m.n; ++i) {
    const std::string& name = m.coords[i].name;
    s.q[i] = uni(rng, -3, 3);
    s.qd[i] = uni(rng, -rate, rate);
    s.Q[i] = uni(rng, -force, force);
    if (name == "roll") s.q[i] = uni(rng, -1.2, 1.2);
    if (name.rfind("beta_", 0) == 0) s.q[i] = uni(rng, -0.3, 0.3);
    if (name == "s") s.q[i] = uni(rng, -0.45, 0.45) * m.desc.platform->beam.L;
  }
  s.q[0] = m.r0 + uni(rng, -1e3, 1e3);
  s.qd[0] = uni(rng, -1, 1);
  s.q[2] = uni(rng, -100, 100);
  s.qd[2] = uni(rng, -1, 1);
  s.qd[1] = std::sqrt(m.mu / (s.q[0] * s.q[0] * s.q[0])) * (1 + uni(rng, -1e-6, 1e-6));
  for (std::size_t k = 0; k < m.desc.units.size(); ++k) {
    const UnitDesc& u = m.desc.units[k];
    if (m.length(k) >= 0) {
      s.q[m.length(k)] = uni(rng, std::max(u.slewing.L, u.deployable->L), u.slewing.L + u.deployable->L);
      s.qd[m.length(k)] = uni(rng, -0.1, 0.1) * rate;
    }
  }
  for (double& a : s.qdd_spec) a = uni(rng, -acc, acc);
  return s;
}

// max_j |a_j - b_j| w_j / max(max_j |b_j| w_j, floor) (w = sqrt(M_jj)), as spatial_dynamics_test.cpp
double weighted_error(const VecX& a, const VecX& b, const VecX& w, double floor = 0) {
  const double norm = std::max((b.cwiseAbs().cwiseProduct(w)).maxCoeff(), floor);
  return ((a - b).cwiseAbs().cwiseProduct(w)).maxCoeff() / (norm > 0 ? norm : 1);
}

/// The Earth's generalized forces in mass-normalised units, max_j |Q_j| / w_j: the accelerations
/// are what is left of the orbit's gravity (some 9 m/s^2 on every body) against its inertial
/// terms, tidal differences of 1e-6 of it, so the recursion rounds to eps of that pull, not of q''.
double field_scale(const Model& m, const State& s, const VecX& w) {
  reference::Real V;
  Eigen::Matrix<reference::Real, Eigen::Dynamic, 1> Q;
  reference::earth_field(m, s.q.data(), V, Q);
  double scale = 0;
  for (int j = 0; j < m.n; ++j) scale = std::max(scale, std::fabs(static_cast<double>(Q[j])) / w[j]);
  return scale;
}

Eigen::MatrixXd dense_M(const Model& m, const State& s) {
  std::vector<long double> qdd(m.n), M_l(m.n * m.n);
  dense_forward_dynamics(m, s.q.data(), s.qd.data(), nullptr, nullptr, qdd.data(), nullptr, M_l.data());
  Eigen::MatrixXd M(m.n, m.n);
  for (int i = 0; i < m.n * m.n; ++i) M.data()[i] = static_cast<double>(M_l[i]);
  return M;
}

VecX recursion(const Model& m, const State& s, VecX* lambda = nullptr) {
  Workspace ws(m);
  VecX qdd(m.n), lam(m.specified.size());
  forward_dynamics(m, ws, s.q.data(), s.qd.data(), s.Q.data(), s.qdd_spec.data(), qdd.data(), lam.data());
  if (lambda) *lambda = lam;
  return qdd;
}

double worst_qdd = 0, worst_lambda = 0, worst_kappa = 0;
int over_bound = 0;   // chains over the bound whose field-free twin is as far over

// The bound of spatial_dynamics_test.cpp: 30 sqrt(kappa) eps + kappa eps_ld in mass-normalised
// units, kappa = cond(E M E), E = diag(M_jj^-1/2), relative to q'' or to the Earth's pull
// (field_scale) in the same units, whichever is larger; the multipliers relative to theirs or
// to these (the platform's acceleration D_1'' = (r'' - r theta'^2) e_r + ... is the difference of
// two 9 m/s^2 and carries eps of them into every multiplier).
/// Returns the q'' error in sqrt(kappa) eps (the field-free twin's, the same chain and state, where
/// the error exceeds the bound).
double expect_matches_dense(const Model& m, const State& s, bool twin = true) {
  VecX lambda;
  const VecX qdd = recursion(m, s, &lambda);
  std::vector<long double> qdd_l(m.n), lambda_l(m.specified.size());
  dense_forward_dynamics(m, s.q.data(), s.qd.data(), s.Q.data(), s.qdd_spec.data(), qdd_l.data(), lambda_l.data());
  const Eigen::MatrixXd M = dense_M(m, s);
  const VecX w = M.diagonal().cwiseSqrt();
  const Eigen::MatrixXd Ms = w.cwiseInverse().asDiagonal() * M * w.cwiseInverse().asDiagonal();
  const VecX ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Ms, Eigen::EigenvaluesOnly).eigenvalues();
  EXPECT_GT(ev.minCoeff(), 0);
  if (!(ev.minCoeff() > 0)) return INFINITY;
  const double kappa = ev.maxCoeff() / ev.minCoeff();
  worst_kappa = std::max(worst_kappa, kappa);
  const double eps = std::numeric_limits<double>::epsilon(), eps_ld = std::numeric_limits<long double>::epsilon();
  const double unit = std::sqrt(kappa) * eps, tol = 30 * unit + kappa * eps_ld;
  VecX ref(m.n), ref_l(m.specified.size());
  for (int i = 0; i < m.n; ++i) ref[i] = static_cast<double>(qdd_l[i]);
  for (std::size_t r = 0; r < m.specified.size(); ++r) ref_l[r] = static_cast<double>(lambda_l[r]);
  const double pull = field_scale(m, s, w);
  const double e_qdd = weighted_error(qdd, ref, w, pull);
  if (!twin) return e_qdd / unit;
  if (e_qdd > tol && m.field != GravityModel::None) {
    // the recursion's own error on an ill-conditioned chain (a light rotor under a flexible joint:
    // alpha'' and beta'' large and opposite) is that of the chain without the field: the field
    // must not add to it
    SystemDesc d = m.desc;
    d.env.gravity = GravityModel::None;
    const double e_none = expect_matches_dense(Model::build(d), s, false);
    EXPECT_LT(e_qdd / unit - e_none, 30) << "cond " << kappa << ": the field adds to the recursion's error";
    ++over_bound;
  } else {
    EXPECT_LT(e_qdd, tol) << "cond " << kappa;
  }
  worst_qdd = std::max(worst_qdd, e_qdd / unit);
  if (!m.specified.empty()) {
    VecX wl(m.specified.size());
    for (std::size_t r = 0; r < m.specified.size(); ++r) wl[r] = 1 / w[m.specified[r]];
    const double e_lam = weighted_error(lambda, ref_l, wl, std::max(pull, (ref.cwiseAbs().cwiseProduct(w)).maxCoeff()));
    EXPECT_LT(e_lam, tol) << "cond " << kappa;
    worst_lambda = std::max(worst_lambda, e_lam / unit);
  }
  return e_qdd / unit;
}

TEST(SpatialOrbitTest, RecursionMatchesDenseReference) {
  std::mt19937 rng(2026);
  int solved = 0;
  for (GravityModel field : {GravityModel::Gradient, GravityModel::Exact, GravityModel::None}) {
    for (int trial = 0; trial < 40; ++trial) {
      const int units = trial < 30 ? pick(rng, 0, 6) : pick(rng, 10, 20);
      const Model m = Model::build(random_orbit_system(rng, field, units, false));
      SCOPED_TRACE("field " + std::to_string(static_cast<int>(field)) + " trial " + std::to_string(trial));
      expect_matches_dense(m, orbit_state(m, rng, trial % 2 == 0));
      ++solved;
    }
  }
  std::printf(
      "%d orbit chains (kappa up to %.1e): worst q'' %.2f, Lambda %.2f sqrt(kappa) eps; %d over 30 with "
      "their field-free twin as far over\n",
      solved, worst_kappa, worst_qdd, worst_lambda, over_bound);
}

// Flexible fixed-length units in orbit (the gradient field; exact is refused on them): the
// kernel's moments h(eta), S(eta) about D_k give the body's pull and Q_eta, stiffening on and off,
// a payload's rotary inertia at the deflected tip; the bound of RecursionMatchesDenseReference.
TEST(SpatialOrbitTest, FlexibleUnitsMatchDenseReference) {
  std::mt19937 rng(2027);
  worst_qdd = worst_lambda = worst_kappa = 0;
  over_bound = 0;
  int solved = 0;
  for (int trial = 0; trial < 40; ++trial) {
    SystemDesc d = random_orbit_system(rng, GravityModel::Gradient, pick(rng, 1, 4), false);
    for (UnitDesc& u : d.units) {
      if (pick(rng, 0, 3) == 0) continue;   // some rigid units between
      u.deployable.reset();
      u.length = CoordSpec{};
      u.slewing.EI = uni(rng, 1e4, 1e6);
      u.slewing_w = SegmentW{uni(rng, 1e4, 1e6), uni(rng, 1e3, 1e5), uni(rng, 0.01, 1)};
      do {
        u.modes = pick(rng, 0, 2);
        u.modes_w = pick(rng, 0, 2);
        u.torsion_modes = pick(rng, 0, 1);
      } while (u.modes + u.modes_w + u.torsion_modes == 0);
      u.slewing.stiffening = u.modes + u.modes_w > 0 ? trial % 2 : 0;
      const std::array<double, 3> axes[] = {{0, 0, 1}, {0, 1, 0}, {1, 1, 0}, {0.3, -0.5, 1.2}};
      u.joint.axis = axes[pick(rng, 0, 3)];   // not e_x: a line on its axis has no inertia about it
    }
    const Model m = Model::build(d);
    State s = orbit_state(m, rng, trial % 4 < 2);
    for (const Flex& f : m.flex) {   // slopes lambda_j^2 delta_j / L to 0.03 (the truncated T of a stiffened unit stays definite)
      for (int j = 0; j < f.size(); ++j) {
        const int mode = j < f.nv ? j + 1 : j - f.nv + 1;
        const double lambda = (2 * mode - 1) * M_PI / 2;
        s.q[f.eta0 + j] = uni(rng, -0.03, 0.03) * (j < f.nv + f.nw ? f.params.L / (lambda * lambda) : 1);
      }
    }
    SCOPED_TRACE("trial " + std::to_string(trial));
    expect_matches_dense(m, s);
    ++solved;
  }
  std::printf("%d flexible orbit chains (kappa up to %.1e): worst q'' %.2f, Lambda %.2f sqrt(kappa) eps; %d over 30\n",
              solved, worst_kappa, worst_qdd, worst_lambda, over_bound);
}

// Planar reduction (SPATIAL.md S7): a planar orbit scene (every axis z, nothing out of the plane,
// rigid platform and units) as a spatial one against the planar orbit model with the same field,
// both in r, theta, psi_1 (the planar "pitch" is psi_1 = theta + pitch; the spatial one the same).
// With roll and yaw free the hub diag(J, J, 0) they need adds no planar inertia and no tidal
// moment; MacCullagh's term -mu (tr J - 3 e.J e) / (2 R^3) = mu J / (2 r^3) in the plane pulls the
// orbit out by 3 mu J / (2 r^4), 1.5 J / (m r^2) <= 4e-13 of the pull here, below the tolerance.
// A payload's planar J_z has no gravity term in the planar model (MODEL.md's payload is a point in
// the field) and is left out here.  The dense long-double solve to 1e-12 of the largest
// acceleration of the state or of the orbit's gravity mu / r^2 (both models' accelerations are
// differences of that pull), the recursion against the dense solve as RecursionMatchesDenseReference
// (a light rotor under a flexible joint makes alpha'' and beta'' large and opposite, which the
// planar psi_k avoids: the recursion alone can miss 1e-12 there, by 7e-12 on one scene of 60),
// the out-of-plane accelerations of both exactly zero.
void expect_planar_reduction(const SystemDesc& d, std::mt19937& rng, bool quiet) {
  SystemDesc dp = d;
  dp.model = ModelKind::Planar;
  dp.platform->hub = Hub{};
  dp.platform->roll = dp.platform->yaw = CoordSpec{};
  const flexsim::Model pm = flexsim::Model::build(dp);
  const Model sm = Model::build(d);
  State s = orbit_state(sm, rng, quiet);
  for (const Flex& f : sm.flex) {   // slopes lambda_j^2 delta_j / L to 0.03, as FlexibleUnitsMatchDenseReference
    for (int j = 0; j < f.size(); ++j) {
      const double lambda = (2 * j + 1) * M_PI / 2;
      s.q[f.eta0 + j] = uni(rng, -0.03, 0.03) * f.params.L / (lambda * lambda);
    }
  }
  for (int i = 0; i < sm.n; ++i) {
    const std::string& c = sm.coords[i].name;
    const bool forced = c == "pitch" || c == "s" || c.rfind("alpha_", 0) == 0 || c.rfind("length_", 0) == 0;
    if (!forced) s.Q[i] = 0;
    if (c == "z_1" || c == "roll" || c == "yaw") {
      s.q[i] = s.qd[i] = 0;
      if (sm.slot[i] >= 0) s.qdd_spec[sm.slot[i]] = 0;
    }
  }
  const VecX qdd = recursion(sm, s);
  auto index = [&](const std::string& name) {
    for (int i = 0; i < sm.n; ++i)
      if (sm.coords[i].name == name) return i;
    return -1;
  };
  // psi_k, a flexible joint's unit angle: pitch + the alphas and betas to k + the tip slopes v'(L)
  // of the flexible units before k (the kernel's dtheta_0), as (coordinate, weight) terms
  auto psi_terms = [&](int k) {
    std::vector<std::pair<int, double>> terms = {{3, 1.0}};
    for (int j = 0; j <= k; ++j) {
      terms.emplace_back(sm.alpha(j), 1.0);
      if (sm.beta(j) >= 0) terms.emplace_back(sm.beta(j), 1.0);
      if (j == k || sm.unit_flex[j] < 0) continue;
      const Flex& f = sm.flex[sm.unit_flex[j]];
      double r[3], J[3 * Workspace::kMaxEta], rdd[3], theta[3], dtheta[3 * Workspace::kMaxEta];
      const std::vector<double> zero(f.size(), 0.0);
      f.kernel->tip(f.params, 0, zero.data(), zero.data(), r, J, rdd, theta, dtheta);
      for (int e = 0; e < f.size(); ++e) terms.emplace_back(f.eta0 + e, dtheta[3 * e]);
    }
    return terms;
  };
  const int n = pm.n;
  std::vector<double> q(n, 0), qd(n, 0), Q(n, 0), spec(pm.specified.size(), 0), pqdd(n);
  for (int i = 0; i < n; ++i) {
    const std::string& c = pm.coords[i].name;
    if (c.rfind("psi_", 0) == 0) {
      for (const auto& [j, w] : psi_terms(std::stoi(c.substr(4)) - 1)) q[i] += w * s.q[j], qd[i] += w * s.qd[j];
    }
    const int j = index(c);
    if (j >= 0) q[i] = s.q[j], qd[i] = s.qd[j], Q[i] = s.Q[j];
  }
  for (std::size_t r = 0; r < pm.specified.size(); ++r) {
    const int j = index(pm.coords[pm.specified[r]].name);
    if (j >= 0) spec[r] = s.qdd_spec[sm.slot[j]];
  }
  flexsim::Workspace pws(pm);
  flexsim::forward_dynamics(pm, pws, q.data(), qd.data(), Q.data(), spec.data(), pqdd.data(), nullptr);
  double scale = sm.mu / (s.q[0] * s.q[0]);
  for (double a : pqdd) scale = std::max(scale, std::fabs(a));
  std::vector<long double> dense(sm.n);
  dense_forward_dynamics(sm, s.q.data(), s.qd.data(), s.Q.data(), s.qdd_spec.data(), dense.data(), nullptr);
  expect_matches_dense(sm, s);   // the recursion against the dense solve, as RecursionMatchesDenseReference
  for (int i = 0; i < n; ++i) {
    const std::string& c = pm.coords[i].name;
    std::vector<std::pair<int, double>> terms;   // the spatial coordinates whose accelerations sum to this one
    if (c.rfind("psi_", 0) == 0) {
      terms = psi_terms(std::stoi(c.substr(4)) - 1);
    } else if (index(c) >= 0) {
      terms.emplace_back(index(c), 1.0);
    }
    long double a = 0;
    for (const auto& [j, w] : terms) a += w * dense[j];
    EXPECT_NEAR(static_cast<double>(a), pqdd[i], 1e-12 * scale) << c;
  }
  for (const char* c : {"z_1", "roll", "yaw"}) {
    EXPECT_EQ(qdd[index(c)], 0) << c;
    EXPECT_EQ(static_cast<double>(dense[index(c)]), 0) << c << " (dense)";
  }
}

TEST(SpatialOrbitTest, PlanarOrbitScenesGiveThePlanarAccelerations) {
  std::mt19937 rng(8);
  for (int trial = 0; trial < 60; ++trial) {
    SystemDesc d = random_orbit_system(rng, GravityModel::Gradient, pick(rng, 1, 6), true);
    if (trial % 3 == 0) {   // roll and yaw free, with the hub they need
      const double J = d.platform->hub.inertia[0];
      d.platform->hub = Hub{0, {J, J, 0}};
      d.platform->roll.mode = d.platform->yaw.mode = CoordMode::Free;
    } else {
      d.platform->hub = Hub{};
      d.platform->roll = d.platform->yaw = CoordSpec{};
    }
    SCOPED_TRACE("trial " + std::to_string(trial));
    expect_planar_reduction(d, rng, trial % 2 == 0);
  }
}

// The same with fixed-length flexible units (v modes, the planar model's), stiffening on and off:
// the planar model's field on its flexible links against the kernel's moments about D_k.
TEST(SpatialOrbitTest, PlanarFlexibleOrbitScenesGiveThePlanarAccelerations) {
  std::mt19937 rng(9);
  for (int trial = 0; trial < 30; ++trial) {
    SystemDesc d = random_orbit_system(rng, GravityModel::Gradient, pick(rng, 1, 4), true);
    d.platform->hub = Hub{};
    d.platform->roll = d.platform->yaw = CoordSpec{};
    for (UnitDesc& u : d.units) {
      if (pick(rng, 0, 3) == 0) continue;   // some rigid units between
      u.deployable.reset();
      u.length = CoordSpec{};
      u.slewing.EI = uni(rng, 1e4, 1e6);
      u.modes = pick(rng, 1, 2);
      u.modal_damping.assign(u.modes, uni(rng, 0, 5));
      u.slewing.stiffening = trial % 2;
    }
    SCOPED_TRACE("trial " + std::to_string(trial));
    expect_planar_reduction(d, rng, trial % 4 < 2);
  }
}

// The classical gravity-gradient libration of a rigid body on a circular orbit (Hughes, Spacecraft
// Attitude Dynamics, 9.2), principal inertia J = (J_x, J_y, J_z) in F_1 (x_1 the local vertical,
// y_1 along track, z_1 the orbit normal at zero attitude):
//   pitch:     omega^2 = 3 n^2 (J_y - J_x) / J_z
//   roll-yaw:  omega^4 - n^2 (1 + 3 k_1 + k_1 k_3) omega^2 + 4 k_1 k_3 n^4 = 0,
//              k_1 = (J_z - J_x) / J_y, k_3 = (J_z - J_y) / J_x,
// against the eigenvalues of the model's linearisation about the orbit (x = pitch, roll, yaw
// relative to the local vertical, x'' from q'' by central differences of step h, orbit held at
// the reference): the differences' error is O(h^2) = 1e-10 relative, rounding eps / h of the
// moments, 1e-11: tolerance 1e-8.
TEST(SpatialOrbitTest, RigidPlatformLibratesAtTheClassicalFrequencies) {
  SystemDesc d;
  d.model = ModelKind::Spatial;
  d.env.type = EnvType::Orbit;
  d.env.gravity = GravityModel::Gradient;
  PlatformDesc p;
  p.beam = Segment{1.2e5, 120, 5.5e8, 0, 0};
  p.hub = Hub{0, {1e6, 2e6, 4e6}};
  p.pitch.mode = p.roll.mode = p.yaw.mode = CoordMode::Free;
  d.platform = p;
  const Model m = Model::build(d);
  const double across = 1.2e5 * 120.0 * 120 / 12, Jx = 1e6, Jy = 2e6 + across, Jz = 4e6 + across;
  const double n = m.n0, h = 1e-5;
  const std::vector<double> q0 = {m.r0, 0, 0, 0, 0, 0}, qd0 = {0, n, 0, n, 0, 0};
  auto attitude_qdd = [&](const std::vector<double>& q, const std::vector<double>& qd) {
    std::vector<double> qdd(6);
    Workspace ws(m);
    forward_dynamics(m, ws, q.data(), qd.data(), nullptr, nullptr, qdd.data(), nullptr);
    return Eigen::Vector3d(qdd[3] - qdd[1], qdd[4], qdd[5]);   // pitch'' = psi_1'' - theta''
  };
  Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
  A.topRightCorner<3, 3>().setIdentity();
  for (int j = 0; j < 6; ++j) {
    std::vector<double> qa = q0, qb = q0, va = qd0, vb = qd0;
    (j < 3 ? qa : va)[3 + j % 3] += h;
    (j < 3 ? qb : vb)[3 + j % 3] -= h;
    A.block<3, 1>(3, j) = (attitude_qdd(qa, va) - attitude_qdd(qb, vb)) / (2 * h);
  }
  std::vector<double> omega;
  for (const std::complex<double>& l : Eigen::EigenSolver<Eigen::Matrix<double, 6, 6>>(A).eigenvalues()) {
    EXPECT_LT(std::fabs(l.real()), 1e-8 * n);
    if (l.imag() > 0) omega.push_back(l.imag());
  }
  ASSERT_EQ(omega.size(), 3u);
  const double pitch = n * std::sqrt(3 * (Jy - Jx) / Jz);
  const double k1 = (Jz - Jx) / Jy, k3 = (Jz - Jy) / Jx, b = 1 + 3 * k1 + k1 * k3, c = 4 * k1 * k3;
  const double root = std::sqrt(b * b - 4 * c);
  std::vector<double> expected = {pitch, n * std::sqrt((b - root) / 2), n * std::sqrt((b + root) / 2)};
  std::sort(omega.begin(), omega.end());
  std::sort(expected.begin(), expected.end());
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(omega[i], expected[i], 1e-8 * expected[i]);
    std::printf("libration %d: %.12g rad/s (closed form %.12g, %.1e relative)\n", i, omega[i], expected[i],
                std::fabs(omega[i] / expected[i] - 1));
  }
}

// The gradient expansion against the exact potential (SPATIAL.md S4): per mass point at rho from
// its expansion point P, R = |P|, the expansion of f = 1/|x| is Taylor's to second order, so with
// |D^3 f| <= 6 / |x|^4 (max over unit u of |-15 (u.e)^3 + 9 u.e|) the remainder's gradient in x at
// fixed P and in P at fixed x are both at most 3 rho^2 / (R - rho)^4.  Hence
//   |Q_exact - Q_gradient|_j <= B_j = 3 mu sum_e m_e rho_e^2 / (R_e - rho_e)^4 (|Jx_e,j| + |JP_j|)
// (a line mass: rho its farthest point, |Jx| + |half| |Jw| its points' Jacobian), of order
// (size / r)^2 of the pull, (size / r) of the tidal forces, and q''_exact - q''_gradient =
// M_ff^-1 (Q_exact - Q_gradient)_f within sum_j |M_ff^-1|_ij B_j, plus both solves' rounding.
TEST(SpatialOrbitTest, GradientExpansionAgainstExactPotentialWithinItsRemainder) {
  std::mt19937 rng(31);
  double worst = 0, smallest = 1;
  for (int trial = 0; trial < 30; ++trial) {
    SystemDesc d = random_orbit_system(rng, GravityModel::Gradient, pick(rng, 1, 3), false);
    d.env.altitude = 400e3;
    const Model mg = Model::build(d);
    d.env.gravity = GravityModel::Exact;
    const Model me = Model::build(d);
    const State s = orbit_state(mg, rng, true);
    const VecX dq = recursion(me, s) - recursion(mg, s);
    std::vector<reference::Anchor> anchors;
    const std::vector<double> rest(mg.n, 0.0);
    const std::vector<reference::Mass> es = reference::masses(mg, s.q.data(), rest.data(), nullptr, true, &anchors);
    VecX B = VecX::Zero(mg.n);
    for (const reference::Mass& e : es) {
      if (e.anchor < 0 || e.m == 0) continue;
      const reference::Anchor& P = anchors[e.anchor];
      const double rho = static_cast<double>((e.x - P.x).norm() + e.half.norm());
      const double R = static_cast<double>(P.x.norm());
      const double c = 3 * mg.mu * static_cast<double>(e.m) * rho * rho / std::pow(R - rho, 4);
      for (int j = 0; j < mg.n; ++j) {
        const double Jx = static_cast<double>(e.Jx.col(j).norm() + e.half.norm() * e.Jw.col(j).norm());
        B[j] += c * (Jx + static_cast<double>(P.Jx.col(j).norm()));
      }
    }
    const Eigen::MatrixXd M = dense_M(mg, s);
    const int nf = static_cast<int>(mg.integrated.size());
    Eigen::MatrixXd Mff(nf, nf);
    for (int r = 0; r < nf; ++r)
      for (int k = 0; k < nf; ++k) Mff(r, k) = M(mg.integrated[r], mg.integrated[k]);
    const Eigen::MatrixXd Minv = Mff.inverse();
    const VecX w = M.diagonal().cwiseSqrt();
    const Eigen::MatrixXd Ms = w.cwiseInverse().asDiagonal() * M * w.cwiseInverse().asDiagonal();
    const VecX ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Ms, Eigen::EigenvaluesOnly).eigenvalues();
    const double unit = std::sqrt(ev.maxCoeff() / ev.minCoeff()) * std::numeric_limits<double>::epsilon();
    const VecX qg = recursion(mg, s);
    const double floor = std::max(field_scale(mg, s, w), (qg.cwiseAbs().cwiseProduct(w)).maxCoeff());
    for (int r = 0; r < nf; ++r) {
      const int i = mg.integrated[r];
      double bound = 0;
      for (int k = 0; k < nf; ++k) bound += std::fabs(Minv(r, k)) * B[mg.integrated[k]];
      const double tol = bound + 2 * 30 * unit * floor / w[i];
      EXPECT_LE(std::fabs(dq[i]), tol) << "trial " << trial << " " << mg.coords[i].name;
      worst = std::max(worst, std::fabs(dq[i]) / tol);
      if (mg.coords[i].name.rfind("alpha_", 0) == 0 && std::fabs(qg[i]) > 0)
        smallest = std::min(smallest, bound / std::fabs(qg[i]));
    }
    for (int r : mg.specified) EXPECT_EQ(dq[r], 0);
  }
  std::printf("gradient against exact: worst %.3f of the bound; the bound as small as %.1e of a joint's q''\n", worst,
              smallest);
}

// The reference's generalized forces of the field are -dV/dq of its potential (the energies'
// V_earth, potential_energy): central differences of V in long double with steps h (1 m for r and
// z_1, 1e-4 otherwise: 1e-4 m at r), within h^2 of the third derivative (below 1e-7 |Q|, the
// potential's scale over r, or over a body, being at least 1e3 h) and the rounding of V,
// 4 eps_ld |V| / h; and potential_energy is that V (plus springs) to eps.
TEST(SpatialOrbitTest, FieldForcesAreThePotentialsGradient) {
  std::mt19937 rng(37);
  for (GravityModel field : {GravityModel::Gradient, GravityModel::Exact}) {
    for (int trial = 0; trial < 10; ++trial) {
      const Model m = Model::build(random_orbit_system(rng, field, pick(rng, 1, 4), false));
      const State s = orbit_state(m, rng, true);
      reference::Real V;
      Eigen::Matrix<reference::Real, Eigen::Dynamic, 1> Q, unused;
      reference::earth_field(m, s.q.data(), V, Q);
      long double springs = 0;
      for (std::size_t k = 0; k < m.desc.units.size(); ++k) {
        if (m.beta(k) >= 0) springs += 0.5L * m.desc.units[k].joint.stiffness * s.q[m.beta(k)] * s.q[m.beta(k)];
      }
      EXPECT_NEAR(potential_energy(m, s.q.data()), static_cast<double>(V + springs),
                  4e-16 * std::fabs(static_cast<double>(V)));
      const long double Qmax = Q.cwiseAbs().maxCoeff();
      for (int j = 0; j < m.n; ++j) {
        const double h = j == 0 || j == 2 ? 1 : 1e-4;
        std::vector<double> a = s.q, b = s.q;
        a[j] += h;
        b[j] -= h;
        reference::Real Va, Vb;
        reference::earth_field(m, a.data(), Va, unused);
        reference::earth_field(m, b.data(), Vb, unused);
        const long double fd = -(Va - Vb) / (2 * h);
        const long double tol = 1e-7L * Qmax + 4 * std::numeric_limits<long double>::epsilon() * std::fabs(V) / h;
        EXPECT_LE(std::fabs(fd - Q[j]), tol)
            << "field " << static_cast<int>(field) << " trial " << trial << " " << m.coords[j].name;
      }
    }
  }
}

// An orbit scene's coordinates and reference orbit, and what it refuses by key.
TEST(SpatialOrbitTest, CoordinatesAndRefusals) {
  std::mt19937 rng(41);
  const SystemDesc d = random_orbit_system(rng, GravityModel::Gradient, 1, false);
  const Model m = Model::build(d);
  const std::vector<std::string> head = {"r", "theta", "z_1", "pitch", "roll", "yaw", "s"};
  std::vector<std::string> names;
  for (int i = 0; i < 7; ++i) names.push_back(m.coords[i].name);
  EXPECT_EQ(names, head);
  EXPECT_TRUE(m.orbit && m.free_root);
  EXPECT_EQ(m.r0, d.env.earth_radius + d.env.altitude);
  EXPECT_EQ(m.n0, std::sqrt(d.env.mu / (m.r0 * m.r0 * m.r0)));
  const std::vector<std::pair<std::string, std::function<void(SystemDesc&)>>> cases = {
      {"environment.altitude", [](SystemDesc& o) { o.env.altitude = NAN; }},
      {"environment.earth_radius", [](SystemDesc& o) { o.env.earth_radius = 0; }},
      {"environment.theta0", [](SystemDesc& o) { o.env.theta0 = INFINITY; }},
      {"environment.gravity", [](SystemDesc& o) { o.env.gravity = GravityModel::Uniform; }},
      {"platform", [](SystemDesc& o) { o.platform.reset(); }},
      {"environment.gravity",   // exact on a flexible unit: not yet (gradient is)
       [](SystemDesc& o) {
         o.env.gravity = GravityModel::Exact;
         o.units[0].deployable.reset();
         o.units[0].length = CoordSpec{};
         o.units[0].slewing.EI = 1e5;
         o.units[0].modes = 1;
       }},
  };
  for (const auto& [key, change] : cases) {
    SystemDesc o = d;
    change(o);
    try {
      Model::build(o);
      ADD_FAILURE() << "not refused: " << key;
    } catch (const ModelError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(key + ": ", 0), 0u) << e.what();
    }
  }
}

}   // namespace
}   // namespace flexsim::spatial
