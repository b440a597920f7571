// The flexible spatial platform in the O(N) recursion (platform_body.cpp; docs/spatial.md, "The
// recursion"): planar scenes on a flexible platform written as spatial ones against the planar
// model's accelerations and multipliers, free and in orbit, the base locked, ramped or free;
// random spatial chains on flexible platforms against the dense long-double reference; a free
// platform's free-free frequencies through the plant's linearization.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "flexsim/forward_dynamics.hpp"
#include "flexsim/modes.hpp"
#include "flexsim/plant.hpp"
#include "flexsim/spatial/dynamics.hpp"
#include "flexsim/spatial/reference.hpp"
#include "spatial_chains.hpp"
#include "spatial_dense_errors.hpp"
#include "spatial_planar.hpp"

namespace flexsim::spatial {
namespace {

using namespace chains;

/// A planar unit (joint about z, rigid: the planar model's coordinates are then the alphas):
/// rigid, rigid telescopic, or flexible of fixed length with 1..2 modes, stiffened or not.
UnitDesc planar_unit(std::mt19937& rng, int stiffening) {
  UnitDesc u;
  u.slewing = Segment{uni(rng, 20, 300), uni(rng, 2, 10), uni(rng, 1e4, 1e6), 0, 0};
  u.joint.mass = uni(rng, 0, 50);
  u.joint.rotor_inertia = uni(rng, 1, 20);
  switch (pick(rng, 0, 2)) {
    case 0:
      break;
    case 1:
      u.deployable = Segment{uni(rng, 10, 200), uni(rng, 0.5, 1) * u.slewing.L, 1e6, 0, 0};
      u.length = random_mode(rng);
      u.length.initial = u.slewing.L + u.deployable->L / 2;
      break;
    default:
      u.modes = pick(rng, 1, 2);
      u.modal_damping.assign(u.modes, uni(rng, 0, 5));
      u.slewing.stiffening = stiffening;
  }
  if (pick(rng, 0, 1)) u.payload = Payload{uni(rng, 1, 300), 0};
  u.alpha = random_mode(rng);
  return u;
}

/// A free or orbit (gradient) scene on a flexible platform of 1..2 modes along y_1 (and up to
/// one along z_1, which the plane leaves at rest), roll and yaw free with a hub diag(J, J, 0).
SystemDesc planar_system(std::mt19937& rng, bool orbit, int units, int stiffening, CoordMode s_mode) {
  SystemDesc d;
  d.model = ModelKind::Spatial;
  d.env.type = orbit ? EnvType::Orbit : EnvType::Free;
  d.env.gravity = orbit ? GravityModel::Gradient : GravityModel::None;
  d.env.altitude = uni(rng, 300e3, 2000e3);
  PlatformDesc p;
  p.beam = Segment{uni(rng, 1e3, 1e5), uni(rng, 10, 120), uni(rng, 1e6, 1e9), 0, static_cast<double>(stiffening)};
  p.EI_w = uni(rng, 1e6, 1e9);
  p.modes = pick(rng, 1, 2);
  p.modes_w = pick(rng, 0, 1);
  p.modal_damping.assign(p.modes, uni(rng, 0, 5));
  const double J = uni(rng, 10, 1e4);
  p.hub = Hub{0, {J, J, 0}};   // the planar model has no hub
  p.pitch = random_mode(rng);
  p.roll.mode = p.yaw.mode = CoordMode::Free;
  d.platform = p;
  d.base.s.mode = s_mode;
  d.base.mass = uni(rng, 0, 100);
  for (int k = 0; k < units; ++k) d.units.push_back(planar_unit(rng, stiffening));
  return d;
}

/// Rates of 0.5, forces of 100, specified accelerations of 0.3 (free); in orbit near the
/// reference circular orbit with rates and forces of the field's order.  Modal coordinates with
/// slopes lambda_j^2 delta_j / L up to 0.03; nothing out of the plane.
State planar_state(const Model& m, std::mt19937& rng) {
  State s = zero_state(m);
  const bool quiet = m.orbit && pick(rng, 0, 1);
  const double rate = quiet ? 1e-3 : 0.5, force = quiet ? 1e-3 : 100, acc = quiet ? 1e-6 : 0.3;
  for (int i = 0; i < m.n; ++i) {
    s.q[i] = uni(rng, -3, 3);
    s.qd[i] = uni(rng, -rate, rate);
    s.Q[i] = uni(rng, -force, force);
  }
  auto modal = [&](int i0, int n, double L, double lambda0) {
    for (int j = 0; j < n; ++j) {
      const double lambda = lambda0 + j * M_PI;
      s.q[i0 + j] = uni(rng, -0.03, 0.03) * L / (lambda * lambda);
      s.qd[i0 + j] = uni(rng, -rate, rate) * L / (lambda * lambda);
    }
  };
  modal(m.platform.eta0, m.platform.size(), m.platform.params.L, 4.73);
  for (const Flex& f : m.flex) modal(f.eta0, f.size(), f.params.L, 1.875);
  for (std::size_t k = 0; k < m.desc.units.size(); ++k) {
    const UnitDesc& u = m.desc.units[k];
    if (m.length(k) < 0) continue;
    s.q[m.length(k)] = uni(rng, std::max(u.slewing.L, u.deployable->L), u.slewing.L + u.deployable->L);
    s.qd[m.length(k)] = uni(rng, -0.1, 0.1);
  }
  for (double& a : s.qdd_spec) a = uni(rng, -acc, acc);
  if (m.orbit) {
    s.q[0] = m.r0 + uni(rng, -1e3, 1e3);
    s.qd[0] = uni(rng, -1, 1);
    s.qd[1] = std::sqrt(m.mu / (s.q[0] * s.q[0] * s.q[0])) * (1 + uni(rng, -1e-6, 1e-6));
  } else {
    for (int i = 0; i < 3; ++i) s.q[i] = uni(rng, -10, 10);
  }
  for (int i = 0; i < m.n; ++i) {
    const std::string& c = m.coords[i].name;
    if (c == "s") s.q[i] = uni(rng, -0.45, 0.45) * m.platform.params.L;
    const bool forced = c == "pitch" || c == "s" || c.rfind("alpha_", 0) == 0 || c.rfind("length_", 0) == 0;
    if (!forced) s.Q[i] = 0;
    if (c == "z_1" || c == "roll" || c == "yaw" || c.rfind("platform_delta_w_", 0) == 0) {
      s.q[i] = s.qd[i] = 0;
      if (m.slot[i] >= 0) s.qdd_spec[m.slot[i]] = 0;
    }
  }
  return s;
}

/// cond(E W E) of the free coordinates' inverse mass matrix W = d q''_f / d Q_f (the recursion is
/// linear in Q: its columns by unit forces), E = diag(W_jj)^-1/2: the conditioning of the solve.
double free_condition(const Model& m, const State& s) {
  Workspace ws(m);
  std::vector<int> free;
  for (int i = 0; i < m.n; ++i)
    if (m.slot[i] < 0) free.push_back(i);
  const int nf = static_cast<int>(free.size());
  std::vector<double> a0(m.n), a1(m.n), Q(s.Q);
  forward_dynamics(m, ws, s.q.data(), s.qd.data(), Q.data(), s.qdd_spec.data(), a0.data(), nullptr);
  Eigen::MatrixXd W(nf, nf);
  for (int c = 0; c < nf; ++c) {
    Q[free[c]] += 1;
    forward_dynamics(m, ws, s.q.data(), s.qd.data(), Q.data(), s.qdd_spec.data(), a1.data(), nullptr);
    Q[free[c]] -= 1;
    for (int r = 0; r < nf; ++r) W(r, c) = a1[free[r]] - a0[free[r]];
  }
  const Eigen::VectorXd e = W.diagonal().cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd Ws = e.asDiagonal() * (W + W.transpose()) / 2 * e.asDiagonal();
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Ws, Eigen::EigenvaluesOnly).eigenvalues();
  return ev.maxCoeff() / ev.minCoeff();
}

/// The spatial recursion against the planar model (free scenes: the planar orbit model with
/// gravity none, polar r, theta of D_1 as tests/spatial_dynamics_test.cpp's): every planar
/// coordinate's acceleration to tol of the largest (in orbit also of mu / r^2, the pull both are
/// differences of), the specified ones' multipliers to tol of the largest, the out-of-plane
/// accelerations to tol of the same scale (the plane is a symmetry of both).
void expect_planar_reduction(const SystemDesc& d, std::mt19937& rng) {
  SystemDesc dp = d;
  dp.model = ModelKind::Planar;
  dp.platform->hub = Hub{};
  dp.platform->roll = dp.platform->yaw = CoordSpec{};
  dp.platform->modes_w = 0;
  dp.platform->EI_w = 0;
  if (d.env.type == EnvType::Free) dp.env.type = EnvType::Orbit;
  const flexsim::Model pm = flexsim::Model::build(dp);
  const Model sm = Model::build(d);
  const State s = planar_state(sm, rng);
  Workspace ws(sm);
  std::vector<double> qdd(sm.n), lambda(sm.specified.size());
  forward_dynamics(sm, ws, s.q.data(), s.qd.data(), s.Q.data(), s.qdd_spec.data(), qdd.data(), lambda.data());
  const int n = pm.n;
  std::vector<double> q(n, 0), qd(n, 0), Q(n, 0), spec(pm.specified.size(), 0), pqdd(n), plambda(pm.specified.size());
  const Polar p = sm.orbit ? Polar() : Polar(s.q.data(), s.qd.data());
  for (int i = 0; i < n; ++i) {
    const std::string& c = pm.coords[i].name;
    const int j = sm.find(c);
    if (j >= 0) q[i] = s.q[j], qd[i] = s.qd[j], Q[i] = s.Q[j];
    if (c == "psi_1" || c == "pitch") q[i] = s.q[3], qd[i] = s.qd[3], Q[i] = s.Q[3];
    if (!sm.orbit && c == "r") q[i] = p.r, qd[i] = p.rd, Q[i] = 0;
    if (!sm.orbit && c == "theta") q[i] = p.th, qd[i] = p.thd, Q[i] = 0;
  }
  for (std::size_t k = 0; k < pm.specified.size(); ++k) {
    const int j = sm.find(pm.coords[pm.specified[k]].name);
    if (j >= 0) spec[k] = s.qdd_spec[sm.slot[j]];
  }
  flexsim::Workspace pws(pm);
  flexsim::forward_dynamics(pm, pws, q.data(), qd.data(), Q.data(), spec.data(), pqdd.data(), plambda.data());
  // 1e-12, or the articulated solve's 30 sqrt(kappa) eps where the scene's conditioning exceeds it
  // (tests/spatial_dynamics_test.cpp's bound: a stiff unit's mode on a light body, kappa 5.6e4 here)
  const double tol = std::max(1e-12, 30 * std::sqrt(free_condition(sm, s)) * std::numeric_limits<double>::epsilon());
  double scale = sm.orbit ? sm.mu / (s.q[0] * s.q[0]) : 0;
  for (double a : pqdd) scale = std::max(scale, std::fabs(a));
  for (int i = 0; i < n; ++i) {
    const std::string& c = pm.coords[i].name;
    double a = sm.find(c) >= 0 ? qdd[sm.find(c)] : 0;
    if (!sm.orbit && (c == "r" || c == "theta")) {
      a = p.acceleration(c, qdd[0], qdd[1]);
    }
    if (c == "psi_1" || c == "pitch") a = qdd[3];
    EXPECT_NEAR(a, pqdd[i], tol * scale) << c;
  }
  for (int i = 0; i < sm.n; ++i) {
    const std::string& c = sm.coords[i].name;
    if (c == "z_1" || c == "roll" || c == "yaw" || c.rfind("platform_delta_w_", 0) == 0)
      EXPECT_NEAR(qdd[i], 0, tol * scale) << c;
  }
  double lscale = 0;
  for (double l : plambda) lscale = std::max(lscale, std::fabs(l));
  for (std::size_t k = 0; k < pm.specified.size(); ++k) {
    const std::string& c = pm.coords[pm.specified[k]].name;
    const int j = c == "psi_1" ? 3 : sm.find(c);
    if (j >= 0) EXPECT_NEAR(lambda[sm.slot[j]], plambda[k], tol * lscale) << c;
  }
}

TEST(SpatialPlatformDynamicsTest, PlanarScenesOnAFlexiblePlatformGiveThePlanarAccelerations) {
  std::mt19937 rng(25);
  const CoordMode s_modes[] = {CoordMode::Locked, CoordMode::Ramps, CoordMode::Free, CoordMode::Actuated};
  for (int trial = 0; trial < 64; ++trial) {
    const bool orbit = trial % 2;
    const int stiffening = (trial / 2) % 2;
    const CoordMode s_mode = s_modes[(trial / 4) % 4];
    const SystemDesc d = planar_system(rng, orbit, pick(rng, 1, 4), stiffening, s_mode);
    SCOPED_TRACE("trial " + std::to_string(trial) + (orbit ? " orbit" : " free") +
                 (stiffening ? " stiffened" : "") + " s mode " + std::to_string(static_cast<int>(s_mode)));
    expect_planar_reduction(d, rng);
  }
}


// ---------------------------------------------------------------------------------------------
// Random spatial chains on flexible platforms against the dense long-double reference
// (dense_forward_dynamics, platref's): nv, nw in 0..2 (not both 0), stiffened or not, a hub, the
// platform's six and s in every mode, one to three units out of the plane (rigid joints or
// flexible, any axis, rigid or flexible fixed-length bodies, payloads); free scenes and orbit
// scenes in the gradient field.  The bound is tests/spatial_dynamics_test.cpp's and
// spatial_orbit_test.cpp's: q'' and Lambda mass-normalised (in orbit relative to the Earth's pull
// where it is larger) to 30 sqrt(kappa) eps + kappa eps_ld, kappa = cond(E M E).
SystemDesc random_platform_system(std::mt19937& rng, bool orbit) {
  SystemDesc d;
  d.model = ModelKind::Spatial;
  d.env.type = orbit ? EnvType::Orbit : EnvType::Free;
  d.env.gravity = orbit ? GravityModel::Gradient : GravityModel::None;
  d.env.altitude = uni(rng, 300e3, 2000e3);
  PlatformDesc p;
  p.beam = Segment{uni(rng, 1e3, 1e5), uni(rng, 10, 120), uni(rng, 1e6, 1e9), 0, static_cast<double>(pick(rng, 0, 1))};
  p.EI_w = uni(rng, 1e6, 1e9);
  do {
    p.modes = pick(rng, 0, 2), p.modes_w = pick(rng, 0, 2);
  } while (p.modes + p.modes_w == 0);
  for (int j = 0; j < p.modes; ++j) p.modal_damping.push_back(uni(rng, 0, 50));
  for (int j = 0; j < p.modes_w; ++j) p.modal_damping_w.push_back(uni(rng, 0, 50));
  d.platform = p;
  random_hub_and_modes(rng, d);
  for (int k = pick(rng, 1, 3); k > 0; --k) d.units.push_back(random_flexible_unit(rng, 2, true));
  return d;
}

/// Angles, rates 0.5, forces 100, specified accelerations 0.3; slopes lambda_j^2 delta_j / L to
/// 0.02 (a stiffened member's truncated M stays definite); in orbit near the reference circle.
State random_platform_state(const Model& m, std::mt19937& rng) {
  State s = random_coordinates(m, rng, true, [](int, State&) {});
  auto modal = [&](int i0, int nv, int nw, double L, double lambda0) {
    for (int j = 0; j < nv + nw; ++j) {
      const double lambda = lambda0 + (j < nv ? j : j - nv) * M_PI;
      s.q[i0 + j] = uni(rng, -0.02, 0.02) * L / (lambda * lambda);
    }
  };
  modal(m.platform.eta0, m.platform.nv, m.platform.nw, m.platform.params.L, 4.73);
  for (const Flex& f : m.flex) modal(f.eta0, f.nv, f.nw, f.params.L, 1.875);
  for (double& a : s.qdd_spec) a = uni(rng, -0.3, 0.3);
  if (m.orbit) {
    s.q[0] = m.r0 + uni(rng, -1e3, 1e3);
    s.qd[0] = uni(rng, -1, 1);
    s.q[2] = uni(rng, -100, 100);
    s.qd[1] = std::sqrt(m.mu / (s.q[0] * s.q[0] * s.q[0])) * (1 + uni(rng, -1e-6, 1e-6));
  }
  return s;
}

TEST(SpatialPlatformDynamicsTest, RecursionMatchesDenseReference) {
  std::mt19937 rng(2525);
  double worst_qdd = 0, worst_lambda = 0, worst_kappa = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const Model m = Model::build(random_platform_system(rng, trial % 2));
    const State s = random_platform_state(m, rng);
    SCOPED_TRACE("trial " + std::to_string(trial));
    const AgainstDense a = against_dense(m, s);
    ASSERT_TRUE(std::isfinite(a.kappa));
    const double kappa = a.kappa, unit = kappa_unit(kappa), tol = dense_bound(kappa);
    // the norms' floor: in orbit the Earth's pull in the same units, max_j |Q_j| / w_j
    // (spatial_orbit_test.cpp's field_scale: the accelerations are what is left of some 9 m/s^2,
    // rounded to eps of that); the multipliers' also the accelerations' norm
    double pull = 0;
    if (m.orbit) {
      reference::Real V;
      Eigen::Matrix<reference::Real, Eigen::Dynamic, 1> Qf;
      reference::earth_field(m, s.q.data(), V, Qf);
      for (int j = 0; j < m.n; ++j) pull = std::max(pull, std::fabs(static_cast<double>(Qf[j])) / a.w[j]);
    }
    const double e_qdd = weighted_error(a.qdd, a.ref, a.w, pull);
    const double e_lambda = weighted_error(a.lambda, a.ref_lambda, a.w_lambda,
                                           std::max(pull, a.ref.cwiseAbs().cwiseProduct(a.w).maxCoeff()));
    EXPECT_LT(e_qdd, tol) << "cond " << kappa;
    EXPECT_LT(e_lambda, tol) << "cond " << kappa;
    worst_qdd = std::max(worst_qdd, e_qdd / unit);
    worst_lambda = std::max(worst_lambda, e_lambda / unit);
    worst_kappa = std::max(worst_kappa, kappa);
  }
  std::printf("60 flexible-platform chains (kappa up to %.1e): worst q'' %.2f, Lambda %.2f sqrt(kappa) eps\n",
              worst_kappa, worst_qdd, worst_lambda);
}

// A free platform alone (nv = nw = 2, EI != EI_w, a hub, its six free) through the plant's
// linearization (mode_report, as `flexsim modes`): the free-free beam's frequencies in both planes,
//   omega_j = (lambda_j L)^2 sqrt(EI / (rho L^4)),  cos(lambda L) cosh(lambda L) = 1,
// the hub on F_1 unmoved by them (the free-free shapes keep the beam's mass centre and axis: its
// modes are orthogonal to the rigid motion).  Differences of step O(1e-4) of the coordinates' sizes,
// truncation O(h^4), rounding eps / h: 1e-9 of omega.
TEST(SpatialPlatformDynamicsTest, FreeFreeFrequenciesThroughTheLinearization) {
  const SystemDesc d = free_free_platform();
  const PlatformDesc& p = *d.platform;
  const Model m = Model::build(d);
  Plant plant(m);
  const ModeReport rep = mode_report(plant);
  const double rho = p.beam.m / p.beam.L, L4 = std::pow(p.beam.L, 4);
  const double lambda[2] = {4.730040744862704, 7.853204624095838};
  std::vector<double> expected, omega;
  for (double EI : {p.beam.EI, p.EI_w})
    for (double l : lambda) expected.push_back(l * l * std::sqrt(EI / (rho * L4)));
  std::sort(expected.begin(), expected.end());
  for (const NaturalMode& mode : rep.modes)
    if (mode.oscillatory) omega.push_back(mode.omega);
  std::sort(omega.begin(), omega.end());
  ASSERT_EQ(omega.size(), expected.size());
  for (std::size_t i = 0; i < omega.size(); ++i) {
    EXPECT_NEAR(omega[i] / expected[i], 1.0, 1e-9) << i;
    std::printf("omega_%zu = %.12f rad/s (%.2e relative)\n", i + 1, omega[i], std::fabs(omega[i] / expected[i] - 1));
  }
}

// The free-free platform stiffened (platform.stiffening) and bent far outside the small-slope
// range, 30 in each of its four modal coordinates: its truncated M(eta) is indefinite there, and
// the error names the platform's stiffening as the cause (docs/spatial.md, "A limit"), as the
// planar model names a stiffened body; the same state unstiffened is definite and runs.
TEST(SpatialPlatformDynamicsTest, AStiffenedPlatformPastItsReachIsNamed) {
  for (int stiffening : {1, 0}) {
    SystemDesc d = free_free_platform();
    d.platform->beam.stiffening = stiffening;
    const Model m = Model::build(d);
    State s = zero_state(m);
    for (int i = 0; i < m.platform.size(); ++i) s.q[m.platform.eta0 + i] = 30;
    Workspace ws(m);
    std::vector<double> qdd(m.n);
    const auto call = [&] {
      forward_dynamics(m, ws, s.q.data(), s.qd.data(), s.Q.data(), nullptr, qdd.data(), nullptr);
    };
    if (!stiffening) {
      EXPECT_NO_THROW(call());
      continue;
    }
    try {
      call();
      ADD_FAILURE() << "the stiffened platform's M(eta) at eta = 30 was taken as definite";
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("the articulated inertia of the platform's free coordinates is not positive definite (a "
                          "stiffened member (the platform) deflected beyond the reach of its second-order "
                          "foreshortening"),
                std::string::npos)
          << what;
      EXPECT_NE(what.find("run that member with stiffening: false"), std::string::npos) << what;
    }
  }
}

// A joint with no inertia about its axis (unit 2, a rigid line mass turning about its own x) is
// not the stiffening's doing: the stiffened unit 1 inboard of it is not named (only the members
// at or outboard of the failing coordinate are), and the message says what it is.
TEST(SpatialPlatformDynamicsTest, AStiffenedUnitInboardOfTheFailingJointIsNotNamed) {
  SystemDesc d;
  d.model = ModelKind::Spatial;
  d.env.type = EnvType::Ground;
  d.env.gravity = GravityModel::None;
  UnitDesc u1, u2;
  u1.joint = JointDesc{5, 2};
  u1.slewing = Segment{20, 2, 1e4, 0, 0};
  u1.slewing.stiffening = 1;
  u1.modes = 1;
  u2.slewing = Segment{10, 1.5, 5e3, 0, 0};
  u2.joint.axis = {1, 0, 0};
  u1.alpha.mode = u2.alpha.mode = CoordMode::Free;
  d.units = {u1, u2};
  const Model m = Model::build(d);
  ASSERT_TRUE(m.flex.size() == 1 && m.flex[0].stiffening);
  State s = zero_state(m);
  Workspace ws(m);
  std::vector<double> qdd(m.n);
  try {
    forward_dynamics(m, ws, s.q.data(), s.qd.data(), s.Q.data(), nullptr, qdd.data(), nullptr);
    ADD_FAILURE() << "alpha_2 has no inertia about its axis";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()),
              "spatial forward dynamics: the articulated inertia of alpha_2 is not positive definite (no inertia "
              "about the axis, or a non-finite state)");
  }
}

}   // namespace
}   // namespace flexsim::spatial
