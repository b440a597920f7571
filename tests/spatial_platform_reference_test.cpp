// The dense reference with a flexible platform (reference.cpp, SPATIAL.md S2, S3; MODEL.md §2a;
// issue 25): the planar model's accelerations on planar free and orbit scenes with a flexible
// platform, the free-free frequencies of a platform alone in both planes, the attachment frame at
// s, the elements' rates, the power balance and momentum of flexible-platform chains with units out
// of the plane, and in orbit the field's forces as its potential's gradient.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "flexsim/dense_dynamics.hpp"
#include "flexsim/spatial/dynamics.hpp"
#include "flexsim/spatial/reference.hpp"
#include "spatial_chains.hpp"
#include "spatial_invariants.hpp"
#include "spatial_planar.hpp"

namespace flexsim::spatial {
namespace {

using namespace chains;

/// A flexible platform (modes nv along y_1, nw along z_1), stiffened or not, with modal dampers.
PlatformDesc flexible_platform(std::mt19937& rng, int nv, int nw, bool stiffening) {
  PlatformDesc p;
  p.beam = Segment{uni(rng, 1e3, 1e5), uni(rng, 10, 120), uni(rng, 1e6, 1e9), 0, stiffening ? 1.0 : 0.0};
  p.EI_w = uni(rng, 1e6, 1e9);
  p.modes = nv;
  p.modes_w = nw;
  for (int j = 0; j < nv; ++j) p.modal_damping.push_back(uni(rng, 0, 50));
  for (int j = 0; j < nw; ++j) p.modal_damping_w.push_back(uni(rng, 0, 50));
  return p;
}

/// Small deflections, lambda_j^2 delta_j / L below 0.02 (the truncated foreshortening's M is positive
/// only for small ones, MODEL.md §2a), lambda_j = (2j -+ 1) pi / 2 for the platform's and the units'.
void small_deflections(const Model& m, std::vector<double>& q, std::mt19937& rng) {
  for (int i = 0; i < m.n; ++i) {
    const std::string& name = m.coords[i].name;
    const bool platform = name.rfind("platform_delta_", 0) == 0;
    if (!platform && name.rfind("delta_", 0) != 0) continue;
    const int j = std::stoi(name.substr(name.rfind('_') + 1));
    const double lambda = (2 * j + (platform ? 1 : -1)) * M_PI / 2;
    const double L = platform ? m.desc.platform->beam.L : m.desc.units[m.coords[i].unit].slewing.L;
    q[i] = uni(rng, -0.02, 0.02) * L / (lambda * lambda);
  }
}

// ---------------------------------------------------------------------------------------------
// SPATIAL.md S7's planar reduction with a flexible platform: planar free scenes (against the planar
// orbit model with gravity: none, its r, theta from x_1, y_1) and orbit scenes under the gradient
// (the same coordinates), the platform bending along y_1 only (modes 1..2, modes_w 0), stiffened or
// not, the base s free or specified, one to three units along z (rigid joints), each rigid or a
// flexible fixed-length unit (modes 1..2, stiffened with the platform), roll and yaw locked (no
// hub). The dense spatial solve against the planar dense solve in long double
// (DensePrecision::Eliminated), mass-normalised: |a_j - b_j| w_j / max_j |b_j| w_j (w = sqrt(M_jj),
// in orbit the pull mu / r^2 of r's among the b_j, both models' accelerations being differences
// of it) to 1e-12; the multipliers of the specified coordinates (pitch, s) to 1e-12 of the largest.
// Generalized forces on pitch, s, alpha and the modal coordinates only (the same virtual motions).
void expect_planar(std::mt19937& rng, bool orbit, bool stiffening, bool s_free, double& worst) {
  SystemDesc d;
  d.model = ModelKind::Spatial;
  d.env.type = orbit ? EnvType::Orbit : EnvType::Free;
  d.env.gravity = orbit ? GravityModel::Gradient : GravityModel::None;
  d.env.altitude = uni(rng, 300e3, 2000e3);
  d.platform = flexible_platform(rng, pick(rng, 1, 2), 0, stiffening);
  d.platform->pitch = random_mode(rng);
  d.base.s.mode = s_free ? CoordMode::Free : CoordMode::Ramps;
  d.base.mass = uni(rng, 0, 100);
  for (int k = pick(rng, 1, 3); k > 0; --k) {
    UnitDesc u;
    u.slewing = Segment{uni(rng, 20, 300), uni(rng, 2, 10), uni(rng, 1e4, 1e6), 0, 0};
    u.joint.mass = uni(rng, 0, 50);
    u.joint.rotor_inertia = uni(rng, 1, 20);
    if (pick(rng, 0, 2)) {
      u.modes = pick(rng, 1, 2);
      u.modal_damping.assign(u.modes, uni(rng, 0, 5));
      u.slewing.stiffening = stiffening;
    }
    if (pick(rng, 0, 1)) u.payload = Payload{uni(rng, 1, 300), 0};
    u.alpha = random_mode(rng);
    d.units.push_back(u);
  }
  SystemDesc dp = d;
  dp.model = ModelKind::Planar;
  dp.env.type = EnvType::Orbit;
  dp.platform->EI_w = 0;   // the planar model has no w
  const flexsim::Model pm = flexsim::Model::build(dp);
  const Model sm = Model::build(d);

  State s{std::vector<double>(sm.n), std::vector<double>(sm.n), std::vector<double>(sm.n),
          std::vector<double>(sm.specified.size())};
  for (int i = 0; i < sm.n; ++i) {
    const std::string& c = sm.coords[i].name;
    s.q[i] = uni(rng, -3, 3);
    s.qd[i] = uni(rng, -0.5, 0.5);
    const bool forced = c == "pitch" || c == "s" || c.rfind("alpha_", 0) == 0 || c.find("delta_") != std::string::npos;
    s.Q[i] = forced ? uni(rng, -100, 100) : 0;
    if (c == "s") s.q[i] = uni(rng, -0.45, 0.45) * d.platform->beam.L;
    if (c == "x_1" || c == "y_1") s.q[i] = uni(rng, -10, 10);
    if (c == "z_1" || c == "roll" || c == "yaw") s.q[i] = s.qd[i] = 0;
  }
  small_deflections(sm, s.q, rng);
  if (orbit) {   // near the reference circular orbit
    s.q[0] = sm.r0 + uni(rng, -1e3, 1e3);
    s.qd[0] = uni(rng, -1, 1);
    s.qd[1] = std::sqrt(sm.mu / (s.q[0] * s.q[0] * s.q[0])) * (1 + uni(rng, -1e-6, 1e-6));
  }
  for (std::size_t r = 0; r < sm.specified.size(); ++r) {
    const std::string& c = sm.coords[sm.specified[r]].name;
    s.qdd_spec[r] = c == "roll" || c == "yaw" ? 0 : uni(rng, -0.3, 0.3);
  }
  const Solved r = dense(sm, s);

  // the planar state: by name, and in a free scene r, theta from x_1, y_1
  const int n = pm.n;
  std::vector<double> q(n, 0), qd(n, 0), Q(n, 0), spec(pm.specified.size(), 0), pqdd(n), plambda(pm.specified.size());
  const Polar p(s.q.data(), s.qd.data());
  for (int i = 0; i < n; ++i) {
    const std::string& c = pm.coords[i].name;
    const int j = sm.find(c);
    if (j >= 0) {
      q[i] = s.q[j], qd[i] = s.qd[j], Q[i] = s.Q[j];
    } else if (c == "r") {
      q[i] = p.r, qd[i] = p.rd;
    } else if (c.rfind("d_", 0) != 0) {   // the planar joints' offsets d_x, d_y: specified to zero
      ASSERT_EQ(c, "theta");
      q[i] = p.th, qd[i] = p.thd;
    }
  }
  for (std::size_t k = 0; k < pm.specified.size(); ++k) {
    const int j = sm.find(pm.coords[pm.specified[k]].name);
    if (j >= 0) spec[k] = s.qdd_spec[sm.slot[j]];
  }
  flexsim::Workspace ws(pm);
  flexsim::dense_forward_dynamics(pm, ws, q.data(), qd.data(), Q.data(), spec.data(), pqdd.data(), plambda.data(),
                                  DensePrecision::Eliminated);

  // the spatial accelerations in the planar coordinates, with their weights sqrt(M_jj)
  std::vector<double> a(n), w(n);
  for (int i = 0; i < n; ++i) {
    const std::string& c = pm.coords[i].name;
    const int j = sm.find(c);
    if (c.rfind("d_", 0) == 0) continue;
    if (j >= 0) {
      a[i] = static_cast<double>(r.qdd[j]);
      w[i] = std::sqrt(static_cast<double>(r.M(j, j)));
      continue;
    }
    const double w0 = std::sqrt(static_cast<double>(r.M(0, 0)));
    a[i] = p.acceleration(c, static_cast<double>(r.qdd[0]), static_cast<double>(r.qdd[1]));
    w[i] = c == "r" ? w0 : p.r * w0;
  }
  double scale = orbit ? std::sqrt(static_cast<double>(r.M(0, 0))) * sm.mu / (s.q[0] * s.q[0]) : 0;
  for (int i = 0; i < n; ++i) scale = std::max(scale, std::fabs(pqdd[i]) * w[i]);
  for (int i = 0; i < n; ++i) {
    const double err = std::fabs(a[i] - pqdd[i]) * w[i] / scale;
    EXPECT_LT(err, 1e-12) << pm.coords[i].name << ": " << a[i] << " against " << pqdd[i];
    worst = std::max(worst, err);
  }
  EXPECT_LT(std::fabs(static_cast<double>(r.qdd[2])) * std::sqrt(static_cast<double>(r.M(2, 2))), 1e-12 * scale)
      << "z_1";
  double lscale = 0;
  for (double l : plambda) lscale = std::max(lscale, std::fabs(l));
  for (std::size_t k = 0; k < pm.specified.size(); ++k) {
    const int j = sm.find(pm.coords[pm.specified[k]].name);
    if (j < 0) continue;
    EXPECT_NEAR(static_cast<double>(r.lambda[sm.slot[j]]), plambda[k], 1e-12 * lscale) << sm.coords[j].name;
  }
}

TEST(SpatialPlatformReferenceTest, PlanarScenesGiveThePlanarAccelerations) {
  std::mt19937 rng(25);
  double worst = 0;
  for (int trial = 0; trial < 48; ++trial) {
    const bool orbit = trial % 2, stiffening = trial % 4 >= 2, s_free = trial % 8 >= 4;
    SCOPED_TRACE("trial " + std::to_string(trial) + (orbit ? " orbit" : " free") + (stiffening ? " stiffened" : "") +
                 (s_free ? " s free" : " s specified"));
    expect_planar(rng, orbit, stiffening, s_free, worst);
  }
  std::printf("planar flexible platform: worst %.3g of max |q''_j| sqrt(M_jj)\n", worst);
}

// ---------------------------------------------------------------------------------------------
// A free platform alone (no units, no s), two modes in each plane, EI_w != EI, a hub for its three
// angles: the generalized eigenvalues of K and M of the dense reference at rest are six zeros (the
// rigid motion) and the free-free frequencies (MODEL.md §1, SPATIAL.md S2)
//   omega_j = (lambda_j)^2 sqrt(EI / (m / L L^4)),   lambda_1,2 = 4.730040744862704, 7.853204624095838,
// along y_1 with EI and along z_1 with EI_w, to 1e-10 (the roots to 16 digits; K from the springs'
// gradient at the unit vectors, exact: V_s is quadratic).
TEST(SpatialPlatformReferenceTest, FreeFreeFrequenciesInBothPlanes) {
  const SystemDesc d = free_free_platform();
  const PlatformDesc& p = *d.platform;
  const Model m = Model::build(d);
  ASSERT_EQ(m.n, 10);
  State s{std::vector<double>(m.n, 0.0), std::vector<double>(m.n, 0.0), std::vector<double>(m.n, 0.0), {}};
  const Solved r = dense(m, s);
  reference::MatX K(m.n, m.n);
  for (int i = 0; i < m.n; ++i) {
    std::vector<double> e(m.n, 0.0);
    e[i] = 1;
    VecL grad;
    reference::springs(m, e.data(), &grad);
    K.col(i) = grad;
  }
  const Eigen::GeneralizedSelfAdjointEigenSolver<reference::MatX> eig(K, r.M);
  ASSERT_EQ(eig.info(), Eigen::Success);
  const Real rho = p.beam.m / p.beam.L, L4 = std::pow(Real(p.beam.L), 4);
  const Real lambda[2] = {4.730040744862704L, 7.853204624095838L};
  std::vector<Real> expected = {0, 0, 0, 0, 0, 0};
  for (double EI : {p.beam.EI, p.EI_w})
    for (Real l : lambda) expected.push_back(l * l * std::sqrt(EI / (rho * L4)));
  std::sort(expected.begin(), expected.end());
  const Real top = expected.back();
  for (int i = 0; i < m.n; ++i) {
    const Real omega2 = eig.eigenvalues()[i], omega = std::sqrt(std::max(omega2, Real(0)));
    if (i < 6) {
      EXPECT_LT(std::fabs(omega2), 1e-20 * top * top) << i;   // the rigid motion's zeros
      continue;
    }
    EXPECT_NEAR(static_cast<double>(omega / expected[i]), 1.0, 1e-10) << i;
    std::printf("omega_%d = %.12Lf rad/s (%.2Le relative)\n", i - 5, omega, std::fabs(omega / expected[i] - 1));
  }
}

// SPATIAL.md S3's attachment frame C_a = C_1 R_z(v'(s)) R_y(-w'(s)): its x axis, the direction of
// a rigid unit at alpha = 0 about z (its line mass's centre from the base, over L_s / 2), is the
// deformed platform axis' tangent at s, the central difference (step 1 mm) of the base's point
// D(s) (the base mass) normalised: to O(slope^3) = 1e-9 at slopes 1e-3, the difference's h^2 far below.
TEST(SpatialPlatformReferenceTest, AttachmentFrameIsTheDeformedAxisTangent) {
  std::mt19937 rng(3);
  double worst = 0;
  for (int trial = 0; trial < 8; ++trial) {
    SystemDesc d;
    d.model = ModelKind::Spatial;
    d.env.type = EnvType::Free;
    d.env.gravity = GravityModel::None;
    d.platform = flexible_platform(rng, pick(rng, 1, 2), pick(rng, 1, 2), false);
    d.base.mass = 7;
    UnitDesc u;
    u.slewing = Segment{33, 5, 1e6, 0, 0};
    d.units.push_back(u);
    const Model m = Model::build(d);
    std::vector<double> q(m.n, 0.0), qd(m.n, 0.0);
    for (int i = 3; i < 6; ++i) q[i] = uni(rng, -1, 1);
    for (int j = 0; j < m.platform.size(); ++j)
      q[m.platform.eta0 + j] = uni(rng, -1e-3, 1e-3) * d.platform->beam.L / 20;
    const int is = m.find("s");
    q[is] = uni(rng, -0.45, 0.45) * d.platform->beam.L;
    auto element = [&](const std::vector<double>& at, double mass) {
      for (const reference::Mass& e : reference::masses(m, at.data(), qd.data(), nullptr, false))
        if (e.m == mass) return e.x;
      throw std::logic_error("no element of mass " + std::to_string(mass));
    };
    const double h = 1e-3;
    std::vector<double> plus = q, minus = q;
    plus[is] += h;
    minus[is] -= h;
    const reference::V3 tangent = (element(plus, 7) - element(minus, 7)).normalized();
    const reference::V3 axis = (element(q, 33) - element(q, 7)) / 2.5;
    EXPECT_LT((axis - tangent).norm(), 1e-8)
        << "trial " << trial << ": " << axis.transpose() << " against " << tangent.transpose();
    worst = std::max(worst, static_cast<double>((axis - tangent).norm()));
  }
  std::printf("attachment frame: worst %.3g from the tangent\n", worst);
}

// ---------------------------------------------------------------------------------------------
/// A free scene of a flexible platform (nv, nw in 0..2, not both 0, stiffened or not, a hub, the
/// base s in every mode) with one to three flexible units out of the plane; `unforced`: its six free.
SystemDesc random_platform_system(std::mt19937& rng, bool unforced) {
  SystemDesc d;
  d.model = ModelKind::Spatial;
  d.env.type = EnvType::Free;
  d.env.gravity = GravityModel::None;
  int nv, nw;
  do {
    nv = pick(rng, 0, 2), nw = pick(rng, 0, 2);
  } while (nv + nw == 0);
  d.platform = flexible_platform(rng, nv, nw, pick(rng, 0, 1));
  random_hub_and_modes(rng, d);
  if (unforced) d.platform->pitch.mode = d.platform->roll.mode = d.platform->yaw.mode = CoordMode::Free;
  for (int k = pick(rng, 1, 3); k > 0; --k) d.units.push_back(random_flexible_unit(rng, 2));
  return d;
}

State random_platform_state(const Model& m, std::mt19937& rng) {
  State s = random_coordinates(m, rng, true, [](int, State&) {});
  small_deflections(m, s.q, rng);
  for (double& a : s.qdd_spec) a = uni(rng, -0.3, 0.3);
  return s;
}

// The kinematics the power balance takes on trust (it holds for any kinematics consistent with
// their Jacobians), as spatial_reference_test's ElementRatesAreTheDerivativesOfTheirPositions: along
// q(t) = q + t q' + t^2/2 q'' (q'' random), every element's and pair's velocity and acceleration
// (masses() at (q, q', q'')) are the central differences (h = 1e-4 s) of its position and velocity,
// to 1e-6 (1 + |x'| + |x''|), and x' = J q': the platform's points and the frames hanging at s.
TEST(SpatialPlatformReferenceTest, ElementRatesAreTheDerivativesOfTheirPositions) {
  std::mt19937 rng(31);
  for (int trial = 0; trial < 20; ++trial) {
    const Model m = Model::build(random_platform_system(rng, false));
    const State s = random_platform_state(m, rng);
    expect_element_rates(m, s, rng, "trial " + std::to_string(trial));
  }
}

// The power balance dE/dt = Q.q' + Lambda.q'_s - sum c q'^2 (the joints' and the modal dampers',
// the platform's among them, from the description) at the dense reference's own q'' on free
// scenes of a flexible platform (nv, nw in 0..2, not both 0, stiffened or not, the base s in every
// mode) with one to three units out of the plane; T = 1/2 q'^T M q'; with the platform's six
// unforced dH/dt = dP/dt = 0 (reference::momentum_rates). (In orbit, at the rates of these states,
// the balance misses this bound on rigid platforms too: the field's sums are not among its terms.) The bounds of
// spatial_reference_test's PowerBalanceAndMomentumOfFlexibleChains: 1e3 eps_ld of the sums' terms.
TEST(SpatialPlatformReferenceTest, PowerBalanceAndMomentumOfFlexiblePlatformChains) {
  std::mt19937 rng(2025);
  BalanceWorst worst;
  for (int trial = 0; trial < 40; ++trial) {
    const bool unforced = trial % 2 == 0;
    const SystemDesc d = random_platform_system(rng, unforced);
    const Model m = Model::build(d);
    State s = random_platform_state(m, rng);
    if (unforced)
      for (int j = 0; j < 6; ++j) s.Q[j] = 0;
    expect_balance(d, m, s, unforced, "trial " + std::to_string(trial), worst);
  }
  std::printf(
      "flexible platform: power balance worst %.3g eps_ld of its products; 2T against q'Mq': %.3g; "
      "dH/dt: %.3g eps_ld\n",
      worst.power, worst.T, worst.H);
}

// In orbit (400 km) the field's generalized forces of a flexible platform's chain are -dV/dq of its
// potential, by central differences in long double as spatial_reference_test's (steps 1 m for r
// and z_1, 1e-4 otherwise; within 1e-7 of the largest |Q| plus V's rounding 4 eps_ld |V| / h): the
// platform's points about D_1 and their foreshortening pairs in the gradient expansion, and in the
// exact field (Model::build refuses exact on a flexible platform's modes: the model is built as
// gradient and its field set after, as there).
TEST(SpatialPlatformReferenceTest, OrbitFieldForcesAreThePotentialsGradient) {
  std::mt19937 rng(41);
  for (GravityModel field : {GravityModel::Gradient, GravityModel::Exact}) {
    for (int trial = 0; trial < 8; ++trial) {
      SystemDesc d = random_platform_system(rng, false);
      d.env = Environment{};
      Model m = Model::build(d);
      m.field = field;
      State s = random_platform_state(m, rng);
      s.q[0] = m.r0 + uni(rng, -1e3, 1e3);
      s.q[2] = uni(rng, -100, 100);
      expect_field_is_gradient(m, s.q,
                               "field " + std::to_string(static_cast<int>(field)) + " trial " + std::to_string(trial));
    }
  }
}

}   // namespace
}   // namespace flexsim::spatial
