// The flexible telescopic spatial unit in the O(N) recursion (flexible_body.cpp, issue 25): the
// planar reduction, a planar chain written as a spatial one (every axis z, nothing out of the
// plane: modes_w and twist 0) against the planar model's accelerations and multipliers, with
// flexible telescopic units whose length is free, locked, ramped or actuated, stiffened or not,
// beside rigid and fixed-length flexible units; and random out-of-plane chains against the dense
// long-double reference (reference.cpp, its own kinematics of the unit).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <cstdio>
#include <random>
#include <string>

#include "flexsim/forward_dynamics.hpp"
#include "flexsim/scene.hpp"
#include "flexsim/spatial/dynamics.hpp"
#include "flexsim/spatial/geometry.hpp"
#include "flexsim/spatial_kernels.hpp"
#include "spatial_chains.hpp"
#include "spatial_dense_errors.hpp"
#include "spatial_planar.hpp"

namespace flexsim::spatial {
namespace {

using namespace chains;

/// A planar unit: rigid, flexible of fixed length or flexible telescopic (nv = 1, 2 bending modes along y).
UnitDesc planar_unit(std::mt19937& rng, bool tele, int modes) {
  UnitDesc u;
  u.slewing = Segment{uni(rng, 20, 300), uni(rng, 2, 10), uni(rng, 1e4, 1e6), 0, 0};
  if (tele) {
    u.deployable = Segment{uni(rng, 10, 200), uni(rng, 0.5, 1) * u.slewing.L, uni(rng, 1e4, 1e6), 0, 0};
    u.length = random_mode(rng);
    u.length.initial = u.slewing.L + u.deployable->L / 2;
  }
  u.modes = modes;
  if (modes > 0) {
    u.slewing.stiffening = pick(rng, 0, 1);
    if (tele) u.deployable->stiffening = pick(rng, 0, 1);
    for (int j = 0; j < modes; ++j) u.modal_damping.push_back(uni(rng, 0, 5));
  }
  random_joint(rng, u.joint);
  if (pick(rng, 0, 1)) u.payload = Payload{uni(rng, 1, 300), uni(rng, 0, 20)};
  u.alpha = random_mode(rng);
  return u;
}

/// Ground (with or without uniform g) or free (the planar orbit model without gravity) chains
/// in which every unit after the first few is one of the three kinds, a telescopic flexible unit
/// at least once.
SystemDesc planar_chain(std::mt19937& rng, int scene, int units) {
  SystemDesc d;
  d.model = ModelKind::Spatial;
  d.env.type = scene == 2 ? EnvType::Free : EnvType::Ground;
  d.env.gravity = scene == 1 ? GravityModel::Uniform : GravityModel::None;
  if (scene == 2) {
    PlatformDesc p;
    p.beam = Segment{uni(rng, 1e3, 1e5), uni(rng, 10, 120), 1e9, 0, 0};
    const double J = uni(rng, 10, 1e4);   // a massless hub diag(J, J, 0): roll and yaw free, the planar
    p.hub.inertia = {J, J, 0};   // motion unchanged (SPATIAL.md S7); the planar model has none
    p.pitch = random_mode(rng);
    p.roll.mode = p.yaw.mode = CoordMode::Free;
    d.platform = p;
    d.base.s = random_mode(rng);
    d.base.mass = uni(rng, 0, 100);
  }
  const int tele_at = pick(rng, 0, units - 1);
  for (int k = 0; k < units; ++k) {
    const int kind = k == tele_at ? 2 : pick(rng, 0, 2);   // rigid, fixed-length flexible, telescopic flexible
    const bool tele = kind == 2 || (kind == 0 && pick(rng, 0, 1));
    d.units.push_back(planar_unit(rng, tele, kind == 0 ? 0 : pick(rng, 1, 2)));
  }
  return d;
}

/// A state within the small-deflection range: deflections 2 % of the unit's length over lambda_j^2.
State planar_state(const Model& m, std::mt19937& rng) {
  State s = zero_state(m);
  for (int i = 0; i < m.n; ++i) {
    const Coordinate& c = m.coords[i];
    s.q[i] = uni(rng, -3, 3);
    s.qd[i] = uni(rng, -0.5, 0.5);
    s.Q[i] = uni(rng, -100, 100);
    if (c.name.rfind("beta_", 0) == 0) s.q[i] = uni(rng, -0.3, 0.3);
    if (c.name == "s") s.q[i] = uni(rng, -0.45, 0.45) * m.desc.platform->beam.L;
    if (c.name == "x_1" || c.name == "y_1") s.q[i] = uni(rng, -10, 10);
    if (c.name == "z_1" || c.name == "roll" || c.name == "yaw") s.q[i] = s.qd[i] = 0;
    const bool forced =
        c.name == "pitch" || c.name == "s" || c.name.rfind("alpha_", 0) == 0 || c.name.rfind("length_", 0) == 0;
    if (!forced) s.Q[i] = 0;   // no force on beta (psi) nor the modes: the same virtual work in both
    if (c.kind == CoordKind::Delta) {
      const int j = std::stoi(c.name.substr(c.name.rfind('_') + 1));
      const double lambda = (2 * j - 1) * M_PI / 2;
      s.q[i] = uni(rng, -0.02, 0.02) * m.desc.units[c.unit].slewing.L / (lambda * lambda);
      s.qd[i] = uni(rng, -0.05, 0.05);
    }
  }
  for (std::size_t k = 0; k < m.desc.units.size(); ++k) {
    const UnitDesc& u = m.desc.units[k];
    if (m.length(k) < 0) continue;
    s.q[m.length(k)] = uni(rng, std::max(u.slewing.L, u.deployable->L), u.slewing.L + u.deployable->L);
    s.qd[m.length(k)] = uni(rng, -0.1, 0.1);
  }
  for (double& a : s.qdd_spec) a = uni(rng, -0.3, 0.3);
  return s;
}

/// Unit k's tip slope angle theta_0 = v'(l) (the planar attachment's theta_rel), its rate and its
/// acceleration at z'': the kernel's tip (linear in eta on a fixed-length unit; d^2 theta/dz^2 on a
/// telescopic one).
void tip_slope(const Model& m, int k, const double* q, const double* qd, const double* qdd, double& th, double& thd,
               double& thdd) {
  th = thd = thdd = 0;
  if (m.unit_flex[k] < 0) return;
  const Flex& f = m.flex[m.unit_flex[k]];
  const int n = f.nz();
  double r[3], J[3 * Workspace::kMaxEta], rdd[3], theta[3], dtheta[3 * Workspace::kMaxEta], tdd[3] = {};
  if (f.tele)
    f.tele->tip(f.tele_params, f.tele_params.k_d, q + f.z0, qd + f.z0, r, J, rdd, theta, dtheta, tdd);
  else
    f.kernel->tip(f.params, f.stiffening, q + f.z0, qd + f.z0, r, J, rdd, theta, dtheta);
  th = theta[0];
  thdd = tdd[0];
  for (int j = 0; j < n; ++j) {
    thd += dtheta[3 * j] * qd[f.z0 + j];
    thdd += dtheta[3 * j] * qdd[f.z0 + j];
  }
}

double worst_qdd = 0, worst_lambda = 0, worst_kappa = 0;   // errors in sqrt(kappa) eps

/// The mass matrix's diagonal w_i = sqrt(M_ii) and kappa = cond(E M E), E = diag(w)^-1: M^-1 by the
/// recursion at rest on the scene with every coordinate free (q'' = M^-1 (e_j - h), one call a
/// column, the first without e_j).
double mass_weights(const SystemDesc& d, const State& s, Eigen::VectorXd& w) {
  SystemDesc all = d;
  const auto free = [](CoordSpec& c) {
    c.mode = CoordMode::Free;
    c.ramps.clear(), c.rate_ramps.clear();
    c.lo = -INFINITY, c.hi = INFINITY;
  };
  for (UnitDesc& u : all.units) free(u.alpha), free(u.length);
  if (all.platform) free(all.platform->pitch), free(all.base.s);
  const Model m = Model::build(all);
  Workspace ws(m);
  const int n = m.n;
  std::vector<double> qd(n, 0), Q(n, 0), base(n), qdd(n);
  forward_dynamics(m, ws, s.q.data(), qd.data(), Q.data(), nullptr, base.data(), nullptr);
  Eigen::MatrixXd Minv(n, n);
  for (int c = 0; c < n; ++c) {
    Q[c] = 1;
    forward_dynamics(m, ws, s.q.data(), qd.data(), Q.data(), nullptr, qdd.data(), nullptr);
    Q[c] = 0;
    for (int r = 0; r < n; ++r) Minv(r, c) = qdd[r] - base[r];
  }
  const Eigen::MatrixXd M = Minv.inverse();
  w = M.diagonal().cwiseSqrt();
  const Eigen::MatrixXd Ms = w.cwiseInverse().asDiagonal() * ((M + M.transpose()) / 2) * w.cwiseInverse().asDiagonal();
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Ms, Eigen::EigenvaluesOnly).eigenvalues();
  return ev.maxCoeff() / ev.minCoeff();
}

/// The spatial accelerations and multipliers against the planar model's, in planar coordinates:
/// psi_k = psi_1 + sum_j<=k (alpha_j + beta_j) + sum_j<k theta_0(tip of j) (a flexible joint's
/// inertial unit angle), x = r cos theta, y = r sin theta; the errors weighted by sqrt(M_ii) (the
/// multipliers' by its inverse; psi_k by beta_k's, r and theta by x_1's and r x_1's): each side within
/// spatial_dynamics_test's bound of a double solve against the exact one, 30 sqrt(kappa) eps of the
/// largest, so their difference within twice that.
void expect_planar_reduction(const SystemDesc& d, std::mt19937& rng) {
  const flexsim::Model pm = flexsim::Model::build(planar_description(d));
  const Model sm = Model::build(d);
  State s = planar_state(sm, rng);
  Eigen::VectorXd w;
  const double kap = mass_weights(d, s, w), unit = kappa_unit(kap), tol = 2 * 30 * unit;
  ASSERT_TRUE(kap >= 1 && std::isfinite(kap));
  worst_kappa = std::max(worst_kappa, kap);
  Workspace ws(sm);
  std::vector<double> qdd(sm.n), lambda(sm.specified.size());
  forward_dynamics(sm, ws, s.q.data(), s.qd.data(), s.Q.data(), s.qdd_spec.data(), qdd.data(), lambda.data());
  const int n = pm.n;
  std::vector<double> q(n, 0), qd(n, 0), Q(n, 0), spec(pm.specified.size(), 0), pqdd(n), plambda(pm.specified.size());
  const Polar p = sm.free_root ? Polar(s.q.data(), s.qd.data()) : Polar();
  const int units = static_cast<int>(sm.desc.units.size());
  std::vector<double> psi(units), psid(units), psidd(units);   // each unit's inertial angle
  double a = sm.free_root ? s.q[3] : 0, ad = sm.free_root ? s.qd[3] : 0, add = sm.free_root ? qdd[3] : 0;
  for (int k = 0; k < units; ++k) {
    for (const int c : {sm.alpha(k), sm.beta(k)}) {
      if (c < 0) continue;
      a += s.q[c], ad += s.qd[c], add += qdd[c];
    }
    psi[k] = a, psid[k] = ad, psidd[k] = add;
    double t, td, tdd;
    tip_slope(sm, k, s.q.data(), s.qd.data(), qdd.data(), t, td, tdd);
    a += t, ad += td, add += tdd;
  }
  for (int i = 0; i < n; ++i) {
    const std::string& c = pm.coords[i].name;
    if (c == "r") q[i] = p.r, qd[i] = p.rd;
    if (c == "theta") q[i] = p.th, qd[i] = p.thd;
    if (c.rfind("psi_", 0) == 0) {
      const int k = std::stoi(c.substr(4)) - 1;
      q[i] = psi[k], qd[i] = psid[k];
    }
    const int j = sm.find(c);
    if (j >= 0) q[i] = s.q[j], qd[i] = s.qd[j], Q[i] = s.Q[j];
  }
  for (std::size_t k = 0; k < pm.specified.size(); ++k) {
    const int j = sm.find(pm.coords[pm.specified[k]].name);
    if (j >= 0) spec[k] = s.qdd_spec[sm.slot[j]];
  }
  flexsim::Workspace pws(pm);
  flexsim::forward_dynamics(pm, pws, q.data(), qd.data(), Q.data(), spec.data(), pqdd.data(), plambda.data());
  std::vector<double> mapped(n, 0), wp(n, 0);
  double scale = 0;
  for (int i = 0; i < n; ++i) {
    const std::string& c = pm.coords[i].name;
    double x = 0;
    if (sm.free_root && (c == "r" || c == "theta")) {
      x = p.acceleration(c, qdd[0], qdd[1]);
      wp[i] = w[0] * (c == "r" ? 1 : p.r);
    } else if (c.rfind("psi_", 0) == 0) {
      const int k = std::stoi(c.substr(4)) - 1;
      x = psidd[k];
      wp[i] = w[sm.beta(k)];
    } else if (sm.find(c) >= 0) {
      x = qdd[sm.find(c)];
      wp[i] = w[sm.find(c)];
    }
    mapped[i] = x;
    scale = std::max(scale, std::fabs(pqdd[i]) * wp[i]);
  }
  double err = 0;
  for (int i = 0; i < n; ++i) {
    EXPECT_LT(std::fabs(mapped[i] - pqdd[i]) * wp[i], tol * scale) << pm.coords[i].name << ", kappa " << kap;
    err = std::max(err, std::fabs(mapped[i] - pqdd[i]) * wp[i] / scale);
  }
  for (const char* c : {"z_1", "roll", "yaw"}) {
    if (sm.find(c) >= 0) EXPECT_EQ(qdd[sm.find(c)], 0) << c;
  }
  for (int i = 0; i < sm.n; ++i) {
    if (sm.coords[i].name.rfind("delta_w_", 0) == 0) EXPECT_EQ(qdd[i], 0) << sm.coords[i].name;
  }
  double lscale = 0, lerr = 0;
  for (std::size_t r = 0; r < pm.specified.size(); ++r) {
    const int j = sm.find(pm.coords[pm.specified[r]].name);
    if (j >= 0) lscale = std::max(lscale, std::fabs(plambda[r]) / w[j]);
  }
  for (std::size_t r = 0; r < pm.specified.size(); ++r) {
    const int j = sm.find(pm.coords[pm.specified[r]].name);
    if (j < 0) continue;
    const double e = std::fabs(lambda[sm.slot[j]] - plambda[r]) / w[j];
    EXPECT_LT(e, tol * lscale) << pm.coords[pm.specified[r]].name << ", kappa " << kap;
    lerr = std::max(lerr, e / lscale);
  }
  worst_qdd = std::max(worst_qdd, err / unit);
  worst_lambda = std::max(worst_lambda, lerr / unit);
}

TEST(SpatialTelescopicPlanarReductionTest, RandomPlanarChainsGiveThePlanarAccelerationsAndMultipliers) {
  std::mt19937 rng(25);
  int tele = 0, specified = 0;
  for (int scene = 0; scene < 3; ++scene) {
    for (int trial = 0; trial < 40; ++trial) {
      const SystemDesc d = planar_chain(rng, scene, pick(rng, 1, 5));
      for (const UnitDesc& u : d.units) {
        if (!u.deployable || u.modes == 0) continue;
        ++tele;
        if (u.length.mode == CoordMode::Locked || u.length.mode == CoordMode::Ramps) ++specified;
      }
      SCOPED_TRACE("scene " + std::to_string(scene) + " trial " + std::to_string(trial));
      expect_planar_reduction(d, rng);
    }
  }
  std::printf(
      "%d flexible telescopic units (%d with l specified), kappa up to %.1e: worst q'' %.2f, Lambda %.2f sqrt(kappa) "
      "eps of the largest\n",
      tele, specified, worst_kappa, worst_qdd, worst_lambda);
}

/// The paper's units (scenes/case1..4.yaml, fig8.yaml: their segments, one mode, payloads, joints and
// the length locked, ramped, actuated or free as the scenes give it) as `model: spatial` on a
// ground, with and without gravity (their orbit is spatial_tele_reference_test's, through the dense
// reference; this recursion's orbit field is the check below).
TEST(SpatialTelescopicPlanarReductionTest, ThePapersUnitsGiveThePlanarAccelerationsAndMultipliers) {
  std::mt19937 rng(8);
  worst_qdd = worst_lambda = worst_kappa = 0;
  for (const char* name : {"case1", "case2", "case3", "case4", "fig8"}) {
    const flexsim::Scene scene = load_scene(std::string(FLEXSIM_SOURCE_DIR "/scenes/") + name + ".yaml");
    for (GravityModel g : {GravityModel::None, GravityModel::Uniform}) {
      SystemDesc d;
      d.model = ModelKind::Spatial;
      d.env.type = EnvType::Ground;
      d.env.gravity = g;
      d.units = scene.system.units;
      for (UnitDesc& u : d.units) {
        u.modes_w = u.torsion_modes = 0;
        u.deflection_w.clear(), u.deflection_w_rate.clear(), u.modal_damping_w.clear();
        u.alpha.initial = 0;   // unit 1's alpha is inertial on the ground
      }
      ASSERT_TRUE(d.units[0].deployable && d.units[0].modes == 1) << name;
      for (int trial = 0; trial < 4; ++trial) {
        SCOPED_TRACE(std::string(name) + " trial " + std::to_string(trial));
        expect_planar_reduction(d, rng);
      }
    }
  }
  std::printf("the paper's units, kappa up to %.1e: worst q'' %.2f, Lambda %.2f sqrt(kappa) eps of the largest\n",
              worst_kappa, worst_qdd, worst_lambda);
}

// An out-of-plane flexible telescopic unit: any axis, bending in both planes and twist from the
/// catalogue, either segment stiffened, dampers, a payload with three inertias.
UnitDesc spatial_tele_unit(std::mt19937& rng) {
  UnitDesc u = planar_unit(rng, true, 0);
  do {
    u.modes = pick(rng, 0, generated::kMaxSpatialTeleModes);
    u.modes_w = pick(rng, 0, generated::kMaxSpatialTeleModesW);
    u.torsion_modes = pick(rng, 0, generated::kMaxSpatialTeleTorsionModes);
  } while (u.modes + u.modes_w + u.torsion_modes == 0);
  u.slewing_w = SegmentW{uni(rng, 1e4, 1e6), uni(rng, 1e3, 1e5), uni(rng, 0.01, 1)};
  u.deployable_w = SegmentW{uni(rng, 1e4, 1e6), uni(rng, 1e3, 1e5), uni(rng, 0.01, 1)};
  const bool bends = u.modes + u.modes_w > 0;
  u.slewing.stiffening = bends ? pick(rng, 0, 1) : 0;
  u.deployable->stiffening = bends ? pick(rng, 0, 1) : 0;
  for (int j = 0; j < u.modes; ++j) u.modal_damping.push_back(uni(rng, 0, 5));
  for (int j = 0; j < u.modes_w; ++j) u.modal_damping_w.push_back(uni(rng, 0, 5));
  u.joint.axis = random_joint_axis(rng);
  if (u.payload) u.payload->inertia_x = uni(rng, 0, 20), u.payload->inertia_y = uni(rng, 0, 20);
  return u;
}

// The recursion against the dense long-double reference (spatial_dynamics_test's check of flexible
// bodies: errors weighted by sqrt(M_ii), bound max(30 sqrt(kappa) eps, kappa eps) + kappa eps_ld) on random out-of-plane chains
// of flexible telescopic units and others, on the ground (g or none), free and in orbit (the
// gradient field on the unit's moments).
TEST(SpatialTelescopicDynamicsTest, RecursionMatchesDenseReference) {
  std::mt19937 rng(2025);
  double worst = 0, worst_k = 0;
  int chains = 0, over = 0;
  for (int scene = 0; scene < 4; ++scene) {
    for (int trial = 0; trial < 25; ++trial) {
      SystemDesc d = planar_chain(rng, std::min(scene, 2), pick(rng, 1, 4));
      for (UnitDesc& u : d.units)
        if (u.deployable && u.modes > 0) u = spatial_tele_unit(rng);
      if (scene == 3) {   // orbit: the platform's attitude free in three angles
        d.env.type = EnvType::Orbit;
        d.env.gravity = GravityModel::Gradient;
        d.platform->hub.mass = uni(rng, 0, 1e3);
        d.platform->hub.inertia[2] = uni(rng, 10, 1e4);
      }
      const Model m = Model::build(d);
      State s = planar_state(m, rng);
      for (int i = 0; i < m.n; ++i) {
        const std::string& c = m.coords[i].name;
        if (c == "roll" || c == "yaw" || c == "z_1") s.q[i] = uni(rng, -0.5, 0.5), s.qd[i] = uni(rng, -0.1, 0.1);
        if (c.rfind("tau_", 0) == 0) s.q[i] = uni(rng, -0.1, 0.1);
        if (c.rfind("delta_w_", 0) == 0) s.q[i] /= 2;
        if (c == "r") s.q[i] = m.r0 + uni(rng, -1e3, 1e3), s.qd[i] = uni(rng, -1, 1);
        if (c == "theta") s.q[i] = uni(rng, -3, 3), s.qd[i] = m.n0 * uni(rng, 0.9, 1.1);
        if (m.orbit && c == "s") s.Q[i] = uni(rng, -100, 100);
      }
      const DenseErrors e = dense_errors(m, s);
      const double kap = e.kappa;
      ASSERT_TRUE(std::isfinite(kap));
      const double unit = kappa_unit(kap), tol = dense_bound(kap, true), err = std::max(e.qdd, e.lambda);
      EXPECT_LT(err, tol) << "scene " << scene << " trial " << trial << ", kappa " << kap;
      if (err > dense_bound(kap)) ++over;
      worst = std::max(worst, err / unit);
      worst_k = std::max(worst_k, kap);
      ++chains;
    }
  }
  std::printf("%d out-of-plane chains, kappa up to %.1e: worst %.2f sqrt(kappa) eps; %d beyond 30 sqrt(kappa) eps\n",
              chains, worst_k, worst, over);
}

// geometry.bin's points of a flexible telescopic unit (one body, l internal): its slewing member from
// the joint, its deployable member ending at the deflected tip the kinematics give (joint_points:
// the kernel's r(z), its foreshortening c(l) in closed form, against the members' quadrature of c),
// the next unit's joint there, on random out-of-plane chains with a stiffened unit.
TEST(SpatialTelescopicDynamicsTest, GeometryFollowsTheDeflectedUnit) {
  std::mt19937 rng(26);
  for (int trial = 0; trial < 20; ++trial) {
    SystemDesc d = planar_chain(rng, 0, 2);
    d.units[0] = spatial_tele_unit(rng);
    d.units[0].slewing.stiffening = d.units[0].deployable->stiffening = d.units[0].modes + d.units[0].modes_w > 0;
    const Model m = Model::build(d);
    const State s = planar_state(m, rng);
    const std::vector<Member> members = geometry_members(m, 9);
    int points = 0;
    for (const Member& mb : members) points += mb.points;
    std::vector<double> xyz(3 * points);
    sample_geometry(m, members, s.q.data(), xyz.data());
    std::vector<Vec3> joints;
    Vec3 tip;
    joint_points(m, s.q.data(), joints, tip);
    int at = 0;
    for (const Member& mb : members) {
      const Vec3 first(&xyz[3 * at]), last(&xyz[3 * (at + mb.points - 1)]);
      if (mb.name == "slewing_1") EXPECT_LT((first - joints[0]).norm(), 1e-14) << trial;
      if (mb.name == "deployable_1") EXPECT_LT((last - joints[1]).norm(), 1e-12 * s.q[m.length(0)]) << trial;
      at += mb.points;
    }
    (void)tip;
  }
}

// A workspace keeps a telescopic body's integrals J(l) by l (the planar unit's rule): a second call
// at another length gives a fresh workspace's accelerations and multipliers, bit for bit.  Failed
// with the integrals kept whatever l.
TEST(SpatialTelescopicDynamicsTest, AReusedWorkspaceFollowsTheLength) {
  std::mt19937 rng(27);
  int flexible = 0;
  for (int trial = 0; trial < 10; ++trial) {
    SystemDesc d = planar_chain(rng, 0, 2);
    d.units[0] = spatial_tele_unit(rng);
    const Model m = Model::build(d);
    if (m.unit_flex[0] < 0) continue;
    ++flexible;
    State s = planar_state(m, rng);
    const std::size_t ns = m.specified.size();
    std::vector<double> qdd(m.n), lambda(ns), fresh_qdd(m.n), fresh_lambda(ns);
    Workspace ws(m);
    forward_dynamics(m, ws, s.q.data(), s.qd.data(), s.Q.data(), s.qdd_spec.data(), qdd.data(), lambda.data());
    s.q[m.length(0)] *= 1.1;
    forward_dynamics(m, ws, s.q.data(), s.qd.data(), s.Q.data(), s.qdd_spec.data(), qdd.data(), lambda.data());
    Workspace fresh(m);
    forward_dynamics(m, fresh, s.q.data(), s.qd.data(), s.Q.data(), s.qdd_spec.data(), fresh_qdd.data(),
                     fresh_lambda.data());
    EXPECT_EQ(qdd, fresh_qdd) << trial;
    EXPECT_EQ(lambda, fresh_lambda) << trial;
  }
  EXPECT_GT(flexible, 0);
}

}   // namespace
}   // namespace flexsim::spatial
