// The dense reference's flexible telescopic unit (reference.cpp, SPATIAL.md S3-S5, MODEL.md §1-§4):
// its planar reduction against the planar model's telescopic units (the paper's units of
// scenes/case1..4.yaml and fig8.yaml, and random planar chains), and its power balance and
// momentum at random out-of-plane states.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>

#include "flexsim/dense_dynamics.hpp"
#include "flexsim/scene.hpp"
#include "flexsim/spatial/dynamics.hpp"
#include "flexsim/spatial/reference.hpp"
#include "spatial_chains.hpp"
#include "spatial_invariants.hpp"

namespace flexsim::spatial {
namespace {

using namespace chains;

/// A flexible telescopic unit; planar: bending along y only about a z joint (the planar model's
/// unit), otherwise w modes, twist and a random joint axis too.
UnitDesc random_tele_unit(std::mt19937& rng, bool planar) {
  UnitDesc u;
  const bool stiff = pick(rng, 0, 1), stiff_d = pick(rng, 0, 1);
  u.slewing = Segment{uni(rng, 20, 300), uni(rng, 2, 10), uni(rng, 1e4, 1e6), 0, stiff ? 1.0 : 0.0};
  u.deployable = Segment{uni(rng, 20, 300), uni(rng, 2, 10), uni(rng, 1e4, 1e6), 0, stiff_d ? 1.0 : 0.0};
  // the sets Model::build takes: the telescopic kernel catalogue's, which the recursion runs on
  u.modes = pick(rng, planar ? 1 : 0, generated::kMaxSpatialTeleModes);
  if (!planar) {
    u.slewing_w = SegmentW{uni(rng, 1e4, 1e6), uni(rng, 1e3, 1e5), uni(rng, 0.01, 1)};
    u.deployable_w = SegmentW{uni(rng, 1e4, 1e6), uni(rng, 1e3, 1e5), uni(rng, 0.01, 1)};
    u.modes_w = pick(rng, 0, generated::kMaxSpatialTeleModesW);
    u.torsion_modes = pick(rng, 0, kMaxTorsionModes);
    if (u.modes + u.modes_w + u.torsion_modes == 0) u.modes = 1;
    u.joint.axis = random_joint_axis(rng);
  }
  if (u.modes + u.modes_w == 0) u.slewing.stiffening = u.deployable->stiffening = 0;
  for (int j = 0; j < u.modes; ++j) u.modal_damping.push_back(uni(rng, 0, 5));
  for (int j = 0; j < u.modes_w; ++j) u.modal_damping_w.push_back(uni(rng, 0, 5));
  random_joint(rng, u.joint);
  if (pick(rng, 0, 2)) {
    u.payload = Payload{uni(rng, 1, 300), uni(rng, 0, 20)};
    if (!planar) u.payload->inertia_x = uni(rng, 0, 20), u.payload->inertia_y = uni(rng, 0, 20);
  }
  u.alpha = random_mode(rng);
  u.length = random_mode(rng);
  u.length.initial = std::max(u.slewing.L, u.deployable->L);
  return u;
}

/// A random state: l inside [max(L_s, L_d), L_s + L_d], small deflections (lambda_j^2 delta_j / l
/// < 0.02: the truncated foreshortening's M stays positive, docs/spatial.md).
State random_state(const Model& m, std::mt19937& rng) {
  State s = random_coordinates(m, rng, true, [&](int i, State& s) {
    const std::string& name = m.coords[i].name;
    const UnitDesc* u = m.coords[i].unit >= 0 ? &m.desc.units[m.coords[i].unit] : nullptr;
    if (name.rfind("length_", 0) == 0) {
      const double lo = std::max(u->slewing.L, u->deployable->L), hi = u->slewing.L + u->deployable->L;
      s.q[i] = uni(rng, lo, hi);
    }
    if (name.rfind("delta_", 0) == 0) {
      const int j = std::stoi(name.substr(name.rfind('_') + 1));
      const double lambda = (2 * j - 1) * M_PI / 2, L = u->slewing.L + (u->deployable ? u->deployable->L : 0);
      s.q[i] = uni(rng, -0.02, 0.02) * L / (2 * lambda * lambda);
    }
  });
  for (double& a : s.qdd_spec) a = uni(rng, -0.3, 0.3);
  return s;
}

/// Unit k's tip slope v'(l) = S / l, S = sum_j phi_j'(1) delta_j, and its first two rates from q,
/// q', q'' (the planar psi_k+1 adds it: MODEL.md §1, psi_k = psi_parent + xi_k + alpha_k + beta_k).
std::array<double, 3> tip_slope(const Model& m, int k, const double* q, const double* qd, const long double* qdd) {
  const Flex& f = m.flex[m.unit_flex[k]];
  const int il = m.length(k);
  double S = 0, Sd = 0, Sdd = 0;
  for (int j = 0; j < f.nv; ++j) {
    const double p = static_cast<double>(reference::clamped_free(j + 1, 1, 1));
    S += p * q[f.eta0 + j], Sd += p * qd[f.eta0 + j], Sdd += p * static_cast<double>(qdd[f.eta0 + j]);
  }
  const double l = q[il], ld = qd[il], ldd = static_cast<double>(qdd[il]);
  return {S / l, Sd / l - S * ld / (l * l), Sdd / l - 2 * Sd * ld / (l * l) - S * ldd / (l * l) + 2 * S * ld * ld / (l * l * l)};
}

/// The planar model's dense solve (long double) of the same scene at the same state, coordinates by
/// name (the planar joints' offsets d_x, d_y specified to zero): the spatial accelerations and
/// the specified coordinates' multipliers against it, mass-normalised (|a_j - b_j| w_j / max |b| w,
/// w = sqrt(M_jj); the multipliers over max |Lambda_j| / w_j); returns the larger error and its bound.
std::pair<double, double> planar_error(const SystemDesc& d, std::mt19937& rng, const std::string& where) {
  SystemDesc dp = d;
  dp.model = ModelKind::Planar;
  const flexsim::Model pm = flexsim::Model::build(dp);
  const Model sm = Model::build(d);
  State s = random_state(sm, rng);
  for (std::size_t k = 0; k < d.units.size(); ++k)
    if (sm.beta(k) >= 0) s.Q[sm.beta(k)] = 0;
  if (sm.orbit) {   // near the reference orbit, in its plane: r0, n0 (MODEL.md §9)
    s.q[0] = sm.r0 * (1 + uni(rng, -1e-4, 1e-4)), s.qd[0] = uni(rng, -1, 1);
    s.qd[1] = sm.n0 * (1 + uni(rng, -1e-3, 1e-3));
    for (int i : {2, 4, 5}) {   // z_1, roll, yaw
      s.q[i] = s.qd[i] = s.Q[i] = 0;
      if (sm.slot[i] >= 0) s.qdd_spec[sm.slot[i]] = 0;
    }
  }
  const Solved r = dense(sm, s);
  std::vector<double> q(pm.n, 0.0), qd(pm.n, 0.0), Q(pm.n, 0.0), pqdd(pm.n), spec(pm.specified.size(), 0.0);
  std::vector<double> plambda(pm.specified.size());
  std::vector<int> index(pm.n, -1), pslot(pm.n, -1);
  for (std::size_t r = 0; r < pm.specified.size(); ++r) pslot[pm.specified[r]] = static_cast<int>(r);
  // a flexible joint's planar coordinate psi_k = sum_j<=k (alpha_j + beta_j) + sum_j<k v_j'(l_j), its
  // acceleration compared in that form; no force on beta (nor on psi)
  std::vector<std::array<double, 3>> psi(pm.n, {0, 0, 0});
  const auto psi_of = [&](int k, const double* x, const double* xd, const long double* xdd) {
    std::array<double, 3> a{0, 0, 0};
    if (sm.orbit) a = {x[3], xd[3], static_cast<double>(xdd[3])};   // psi_1 = theta + pitch, the spatial pitch
    for (int j = 0; j <= k; ++j) {
      a[0] += x[sm.alpha(j)] + (sm.beta(j) >= 0 ? x[sm.beta(j)] : 0);
      a[1] += xd[sm.alpha(j)] + (sm.beta(j) >= 0 ? xd[sm.beta(j)] : 0);
      a[2] += static_cast<double>(xdd[sm.alpha(j)] + (sm.beta(j) >= 0 ? xdd[sm.beta(j)] : 0));
      if (j == k) break;
      const std::array<double, 3> xi = tip_slope(sm, j, x, xd, xdd);
      for (int o = 0; o < 3; ++o) a[o] += xi[o];
    }
    return a;
  };
  for (int i = 0; i < pm.n; ++i) {
    for (int j = 0; j < sm.n; ++j)
      if (sm.coords[j].name == pm.coords[i].name) index[i] = j;
    if (pm.coords[i].name.rfind("psi_", 0) == 0) {
      const int k = std::stoi(pm.coords[i].name.substr(4)) - 1;
      psi[i] = psi_of(k, s.q.data(), s.qd.data(), r.qdd.data());
      q[i] = psi[i][0], qd[i] = psi[i][1];
      continue;
    }
    if (index[i] < 0) {
      EXPECT_TRUE(pm.coords[i].name.rfind("d_", 0) == 0) << pm.coords[i].name;
      continue;
    }
    q[i] = s.q[index[i]], qd[i] = s.qd[index[i]], Q[i] = s.Q[index[i]];
    EXPECT_EQ(pslot[i] >= 0, sm.slot[index[i]] >= 0) << where << " " << pm.coords[i].name;
    if (pslot[i] >= 0) spec[pslot[i]] = s.qdd_spec[sm.slot[index[i]]];
  }
  flexsim::Workspace ws(pm);
  flexsim::dense_forward_dynamics(pm, ws, q.data(), qd.data(), Q.data(), spec.data(), pqdd.data(), plambda.data(),
                                  DensePrecision::Eliminated);
  // 1e-12, or the planar kernels' double round-off 30 sqrt(kappa) eps where that is larger
  // (forward_dynamics_test's, spatial_reference_test's planar bound)
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(r.M.cast<double>());
  const double kappa = eig.eigenvalues().maxCoeff() / eig.eigenvalues().minCoeff();
  const double bound = std::max(1e-12, 30 * std::sqrt(kappa) * std::numeric_limits<double>::epsilon());
  double scale = 0, lscale = 0, worst = 0;
  const auto w = [&](int i) { return std::sqrt(static_cast<double>(r.M(index[i], index[i]))); };
  // in orbit both models' r'' are differences of the pull mu / r^2 (spatial_orbit_test's scale)
  if (sm.orbit) scale = sm.mu / (s.q[0] * s.q[0]) * std::sqrt(static_cast<double>(r.M(0, 0)));
  for (int i = 0; i < pm.n; ++i) {
    if (index[i] < 0) continue;
    scale = std::max(scale, std::fabs(pqdd[i]) * w(i));
    if (pslot[i] >= 0) lscale = std::max(lscale, std::fabs(plambda[pslot[i]]) / w(i));
  }
  for (int i = 0; i < pm.n; ++i) {
    if (pm.coords[i].name.rfind("psi_", 0) == 0) {
      const int a = sm.alpha(std::stoi(pm.coords[i].name.substr(4)) - 1);
      const double err = std::fabs(psi[i][2] - pqdd[i]) * std::sqrt(static_cast<double>(r.M(a, a))) / scale;
      EXPECT_LT(err, bound) << where << " " << pm.coords[i].name << ": " << psi[i][2] << " against " << pqdd[i];
      worst = std::max(worst, err);
    }
    if (index[i] < 0) continue;
    const double a = static_cast<double>(r.qdd[index[i]]), err = std::fabs(a - pqdd[i]) * w(i) / scale;
    EXPECT_LT(err, bound) << where << " " << pm.coords[i].name << ": " << a << " against " << pqdd[i];
    worst = std::max(worst, err);
    if (pslot[i] < 0) continue;
    const double l = static_cast<double>(r.lambda[sm.slot[index[i]]]), pl = plambda[pslot[i]];
    const double lerr = std::fabs(l - pl) / w(i) / lscale;
    EXPECT_LT(lerr, bound) << where << " multiplier of " << pm.coords[i].name << ": " << l << " against " << pl;
    worst = std::max(worst, lerr);
  }
  return {worst, bound};
}

// The paper's units (their segments, one mode, payloads, joints, and the length locked, ramped,
// actuated or free as the scenes give it) on a ground, with and without gravity, and in the
// scene's own orbit (gravity gradient, its platform rigid: the spatial one's is so far), and random planar
// chains of 1-3 flexible telescopic units (1-3 modes, stiffening on either segment) as `model:
// spatial`: the planar model's dense accelerations and multipliers to 1e-12 (or the planar kernels'
// double round-off 30 sqrt(kappa) eps where larger).
TEST(SpatialTeleReference, PlanarUnitsGiveThePlanarAccelerationsAndMultipliers) {
  std::mt19937 rng(53);
  double worst = 0, ratio = 0;
  const auto keep = [&](std::pair<double, double> e) {
    worst = std::max(worst, e.first);
    ratio = std::max(ratio, e.first / e.second);
  };
  for (const char* name : {"case1", "case2", "case3", "case4", "fig8"}) {
    const flexsim::Scene scene = load_scene(std::string(FLEXSIM_SOURCE_DIR "/scenes/") + name + ".yaml");
    for (GravityModel g : {GravityModel::None, GravityModel::Uniform, GravityModel::Gradient}) {
      SystemDesc d;
      if (g == GravityModel::Gradient) {   // the scene itself in orbit, its platform rigid
        d = scene.system;
        d.platform->modes = 0;
        d.platform->deflection.clear(), d.platform->deflection_rate.clear(), d.platform->modal_damping.clear();
      }
      d.model = ModelKind::Spatial;
      d.env.type = g == GravityModel::Gradient ? EnvType::Orbit : EnvType::Ground;
      d.env.gravity = g;
      d.units = scene.system.units;
      for (UnitDesc& u : d.units) {
        u.modes_w = u.torsion_modes = 0;
        u.deflection_w.clear(), u.deflection_w_rate.clear(), u.modal_damping_w.clear();
        if (g != GravityModel::Gradient) u.alpha.initial = 0;   // unit 1's alpha is inertial on the ground
      }
      ASSERT_TRUE(d.units[0].deployable && d.units[0].modes == 1) << name;
      for (int trial = 0; trial < 4; ++trial)
        keep(planar_error(d, rng, std::string(name) + " trial " + std::to_string(trial)));
    }
  }
  for (int trial = 0; trial < 24; ++trial) {
    SystemDesc d;
    d.model = ModelKind::Spatial;
    d.env.type = EnvType::Ground;
    d.env.gravity = trial % 2 ? GravityModel::Uniform : GravityModel::None;
    for (int k = pick(rng, 1, 3); k > 0; --k) d.units.push_back(random_tele_unit(rng, true));
    keep(planar_error(d, rng, "random trial " + std::to_string(trial)));
  }
  std::printf("planar telescopic units: worst %.3g (mass-normalised), %.3g of its bound\n", worst, ratio);
}


/// A chain of 1-3 out-of-plane flexible telescopic units on a ground (with or without gravity) or
/// a free platform, every coordinate pattern.
SystemDesc random_tele_system(std::mt19937& rng, Scene where) {
  SystemDesc d = scene_system(rng, where);
  for (int k = pick(rng, 1, 3); k > 0; --k) d.units.push_back(random_tele_unit(rng, false));
  return d;
}

// The power balance dE/dt = Q.q' + Lambda.q'_s - sum c q'^2 (joint and modal dampers; Q on a free
// or actuated l its force) from the elements' velocities and accelerations at the reference's own
// q'' (reference::energy_rate, the springs' K(l) by its gradient), 2T = q'^T M q', and in free
// scenes with the platform unforced dH/dt = dP/dt = 0: spatial_reference_test's bounds (1e3
// eps_ld of the sums of the products' sizes).  The kinematics this takes on trust is the next test's.
TEST(SpatialTeleReference, PowerBalanceAndMomentum) {
  std::mt19937 rng(59);
  BalanceWorst worst;
  for (Scene where : {Scene::Ground, Scene::GroundGravity, Scene::Free}) {
    for (int trial = 0; trial < 20; ++trial) {
      SystemDesc d = random_tele_system(rng, where);
      const bool unforced = where == Scene::Free && trial % 2 == 0;
      if (unforced) d.platform->pitch.mode = d.platform->roll.mode = d.platform->yaw.mode = CoordMode::Free;
      const Model m = Model::build(d);
      State s = random_state(m, rng);
      if (unforced)
        for (int j = 0; j < 6; ++j) s.Q[j] = 0;
      const std::string at = "scene " + std::to_string(static_cast<int>(where)) + " trial " + std::to_string(trial);
      expect_balance(d, m, s, unforced, at, worst);
    }
  }
  std::printf("telescopic power balance: worst %.3g eps_ld of its products; 2T against q'Mq': %.3g; "
              "dH/dt: %.3g eps_ld\n",
              worst.power, worst.T, worst.H);
}

// What the power balance takes on trust, on the same chains: along q(t) = q + t q' + t^2/2 q''
// (q'' random) every element's and pair's velocity and acceleration are the central differences
// of its position and velocity at t = +-h, x' = J q' (l's column and the sliding terms), and the
// springs' gradient is the central difference of V (its l entry: K(l)).  h = 1e-4 s, as
// spatial_reference_test's: truncation h^2/6 |x'''| below 1e-7, round-off eps |x| / h below 1e-9,
// within 1e-6 (1 + |x'| + |x''|); the springs' likewise within 1e-6 (1 + |grad V|).
TEST(SpatialTeleReference, ElementRatesAndSpringForcesAreTheDerivatives) {
  std::mt19937 rng(61);
  for (Scene where : {Scene::Ground, Scene::Free}) {
    for (int trial = 0; trial < 15; ++trial) {
      const Model m = Model::build(random_tele_system(rng, where));
      const State s = random_state(m, rng);
      const std::string at = "scene " + std::to_string(static_cast<int>(where)) + " trial " + std::to_string(trial);
      expect_element_rates(m, s, rng, at);
      const double h = kRateStep;
      VecL grad;
      reference::springs(m, s.q.data(), &grad);
      for (int j = 0; j < m.n; ++j) {
        std::vector<double> a = s.q, b = s.q;
        a[j] -= h, b[j] += h;
        const Real diff = (reference::springs(m, b.data(), nullptr) - reference::springs(m, a.data(), nullptr)) / (2 * h);
        EXPECT_LT(std::fabs(diff - grad[j]), 1e-6 * (1 + grad.norm())) << at << " dV/d" << m.coords[j].name;
      }
    }
  }
}

// Model::build's layout of a flexible telescopic unit: alpha_k, [beta_k], length_k, then its modal
// coordinates delta_k_j, delta_w_k_j, tau_k_1 (the Flex's eta0, as a fixed unit's follow its joint).
TEST(SpatialTeleReference, ModalCoordinatesFollowTheLength) {
  std::mt19937 rng(67);
  UnitDesc u = random_tele_unit(rng, false);
  u.modes = 2, u.modes_w = 1, u.torsion_modes = 1;
  u.modal_damping = {1, 2}, u.modal_damping_w = {3};
  u.joint.rigid = false, u.joint.stiffness = 1e3;
  SystemDesc d;
  d.model = ModelKind::Spatial;
  d.env.type = EnvType::Ground;
  d.env.gravity = GravityModel::None;
  d.units = {u, u};
  const Model m = Model::build(d);
  std::vector<std::string> names;
  for (const Coordinate& c : m.coords) names.push_back(c.name);
  const std::vector<std::string> expected = {"alpha_1", "beta_1", "length_1", "delta_1_1", "delta_1_2", "delta_w_1_1",
                                             "tau_1_1", "alpha_2", "beta_2", "length_2", "delta_2_1", "delta_2_2",
                                             "delta_w_2_1", "tau_2_1"};
  EXPECT_EQ(names, expected);
  ASSERT_EQ(m.flex.size(), 2u);
  EXPECT_EQ(m.flex[1].eta0, 10);
  EXPECT_EQ(m.flex[1].damping, (std::vector<double>{1, 2, 3, 0}));
  EXPECT_EQ(m.length(1), 9);
}

// At l = L_s with a massless deployable without rigidity, l locked, a telescopic unit is the
// fixed-length unit of length L_s (the kernels' consistency check, spatial_tele_kernels_test, on
// the reference): out-of-plane chains with w modes, twist, payloads and stiffening (the tip's
// flag the slewing segment's), the accelerations of the common coordinates and the multipliers of
// the common specified ones to 1e-12 mass-normalised, two long-double computations of one thing
// (the fixed unit's tabulated Gram matrices, the telescopic one's per point).
TEST(SpatialTeleReference, AtTheSlewingLengthWithoutDeployableItIsTheFixedUnit) {
  std::mt19937 rng(71);
  double worst = 0;
  for (int trial = 0; trial < 20; ++trial) {
    SystemDesc tele = random_tele_system(rng, trial % 2 ? Scene::Free : Scene::GroundGravity), fixed = tele;
    for (std::size_t k = 0; k < tele.units.size(); ++k) {
      UnitDesc& u = tele.units[k];
      u.deployable->m = u.deployable->EI = 0;
      u.deployable_w = SegmentW{};
      u.deployable->stiffening = u.slewing.stiffening;
      u.deployable->L = u.slewing.L * uni(rng, 0.3, 1);
      u.length = CoordSpec{};
      u.length.initial = u.slewing.L;
      fixed.units[k] = u;
      fixed.units[k].deployable.reset();
      fixed.units[k].length = CoordSpec{};
    }
    const Model mt = Model::build(tele), mf = Model::build(fixed);
    const State sf = random_state(mf, rng);
    State st{std::vector<double>(mt.n), std::vector<double>(mt.n), std::vector<double>(mt.n),
             std::vector<double>(mt.specified.size(), 0.0)};
    std::vector<int> index(mt.n, -1);   // the fixed model's coordinate of each telescopic one
    for (int i = 0; i < mt.n; ++i) {
      for (int j = 0; j < mf.n; ++j)
        if (mf.coords[j].name == mt.coords[i].name) index[i] = j;
      if (index[i] < 0) {   // length_k, locked at L_s
        ASSERT_EQ(mt.coords[i].name.rfind("length_", 0), 0u);
        st.q[i] = mt.desc.units[mt.coords[i].unit].slewing.L;
        continue;
      }
      st.q[i] = sf.q[index[i]], st.qd[i] = sf.qd[index[i]], st.Q[i] = sf.Q[index[i]];
      if (mt.slot[i] >= 0) st.qdd_spec[mt.slot[i]] = sf.qdd_spec[mf.slot[index[i]]];
    }
    const Solved rt = dense(mt, st), rf = dense(mf, sf);
    double scale = 0, lscale = 0;
    const auto w = [&](int j) { return std::sqrt(static_cast<double>(rf.M(j, j))); };
    for (int j = 0; j < mf.n; ++j) {
      scale = std::max(scale, std::fabs(static_cast<double>(rf.qdd[j])) * w(j));
      if (mf.slot[j] >= 0) lscale = std::max(lscale, std::fabs(static_cast<double>(rf.lambda[mf.slot[j]])) / w(j));
    }
    for (int i = 0; i < mt.n; ++i) {
      const int j = index[i];
      if (j < 0) continue;
      const double err = std::fabs(static_cast<double>(rt.qdd[i] - rf.qdd[j])) * w(j) / scale;
      EXPECT_LT(err, 1e-12) << "trial " << trial << " " << mt.coords[i].name;
      worst = std::max(worst, err);
      if (mf.slot[j] < 0) continue;
      const double lerr = std::fabs(static_cast<double>(rt.lambda[mt.slot[i]] - rf.lambda[mf.slot[j]])) / w(j) / lscale;
      EXPECT_LT(lerr, 1e-12) << "trial " << trial << " multiplier of " << mt.coords[i].name;
      worst = std::max(worst, lerr);
    }
  }
  std::printf("telescopic at l = L_s against the fixed unit: worst %.3g (mass-normalised)\n", worst);
}

// In orbit (400 km, gradient and exact fields) out-of-plane chains of telescopic units: the
// reference's generalized forces of the Earth's field are -dV/dq of its potential (l's entry: the
// deployable's points and the payload moving with l), by central differences as
// spatial_reference_test's (steps 1 m for r and z_1, 1e-4 otherwise; within 1e-7 of the largest |Q|
// plus V's rounding 4 eps_ld |V| / h).
TEST(SpatialTeleReference, OrbitFieldForcesAreThePotentialsGradient) {
  std::mt19937 rng(73);
  for (GravityModel field : {GravityModel::Gradient, GravityModel::Exact}) {
    for (int trial = 0; trial < 8; ++trial) {
      SystemDesc d = random_tele_system(rng, Scene::Free);
      d.env = Environment{};   // orbit at 400 km; built with the gradient field, which the recursion
      Model m = Model::build(d);   // runs on a flexible unit (exact refused there), the reference's field set after
      m.field = field;
      State s = random_state(m, rng);
      s.q[0] = m.r0 + uni(rng, -1e3, 1e3);
      s.q[2] = uni(rng, -100, 100);
      expect_field_is_gradient(m, s.q,
                               "field " + std::to_string(static_cast<int>(field)) + " trial " + std::to_string(trial));
    }
  }
}

}   // namespace
}   // namespace flexsim::spatial
