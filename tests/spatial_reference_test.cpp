// The spatial dense reference with flexible fixed-length units (reference.cpp, SPATIAL.md S3, S4,
// MODEL.md §2a) on its own: its power balance and momentum on random flexible chains, its elements'
// rates against differences of their positions, Southwell's spinning cantilever, the uniform
// twist's frequency, the planar model's accelerations for units bending in the plane only
// (SPATIAL.md S7), and in orbit its field's forces and its gradient field against the exact one.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "flexsim/dense_dynamics.hpp"
#include "flexsim/spatial/dynamics.hpp"
#include "flexsim/spatial/reference.hpp"
#include "spatial_chains.hpp"
#include "spatial_invariants.hpp"

namespace flexsim::spatial {
namespace {

using namespace chains;

SystemDesc random_flexible_system(std::mt19937& rng, Scene scene, int units) {
  SystemDesc d = scene_system(rng, scene);
  for (int k = 0; k < units; ++k) d.units.push_back(random_flexible_unit(rng, 4));
  return d;
}

State random_state(const Model& m, std::mt19937& rng) {
  State s = random_coordinates(m, rng, true, [&](int i, State& s) {
    const std::string& name = m.coords[i].name;
    // small deflections, lambda_j^2 delta_j / L < 0.02: the truncated foreshortening's M (MODEL.md
    // §2a) is positive only while its O(eta^2) change stays below the modes' own inertia, which a
    // free joint with a light rotor leaves small (the first mode then nearly the unit's rotation)
    if (name.rfind("delta_", 0) == 0) {
      const int j = std::stoi(name.substr(name.rfind('_') + 1));
      const double lambda = (2 * j - 1) * M_PI / 2;
      s.q[i] = uni(rng, -0.02, 0.02) * m.desc.units[m.coords[i].unit].slewing.L / (lambda * lambda);
    }
  });
  for (double& a : s.qdd_spec) a = uni(rng, -0.3, 0.3);
  return s;
}

// The power balance dE/dt = Q.q' + Lambda.q'_s - sum c q'^2 (joint and modal dampers, from the
// description), dE/dt from the elements' velocities and accelerations at the reference's own q''
// (reference::energy_rate); T = 1/2 q'^T M q' (kinetic_energy against the assembled M); in free
// scenes with the platform unforced dH/dt = dP/dt = 0 (momentum_rates) and H = sum of the
// momentum's two forms.  Each side is a long-double sum of the products q'_j (M q'')_j, q'_j h_j and
// q'_j Q_j (h = Q + P Lambda - M q''), so they agree to some eps_ld times the sum of those
// products' sizes: 1e3 eps_ld of it (a margin for the sums' length, some hundred elements).
TEST(SpatialReferenceTest, PowerBalanceAndMomentumOfFlexibleChains) {
  std::mt19937 rng(29);
  BalanceWorst worst;
  for (Scene scene : {Scene::Ground, Scene::GroundGravity, Scene::Free}) {
    for (int trial = 0; trial < 30; ++trial) {
      SystemDesc d = random_flexible_system(rng, scene, pick(rng, 1, 4));
      const bool unforced = scene == Scene::Free && trial % 2 == 0;
      if (unforced) d.platform->pitch.mode = d.platform->roll.mode = d.platform->yaw.mode = CoordMode::Free;
      const Model m = Model::build(d);
      State s = random_state(m, rng);
      if (unforced)
        for (int j = 0; j < 6; ++j) s.Q[j] = 0;
      const std::string where = "scene " + std::to_string(static_cast<int>(scene)) + " trial " + std::to_string(trial);
      expect_balance(d, m, s, unforced, where, worst);
    }
  }
  std::printf("power balance: worst %.3g eps_ld of its products; 2T against q'Mq': %.3g; dH/dt: %.3g eps_ld\n",
              worst.power, worst.T, worst.H);
}

// The foreshortening of every stiffened point, c = 1/2 int_0^x (v'^2 + w'^2) dx' and its rate
// c' = int_0^x (v' v'^. + w' w'^.) dx', by the rule on [0, x] from the shapes themselves, against
// the pairs' P_c = C_k c e_x (|P_c| = c, P_c . P_c' = c c': the frame's turn is normal to P_c) that
// masses() builds from its tabulated Gram matrices (axis_points()). The same long-double sums in
// another order: 1e3 eps_ld of the sum of the terms' sizes.
TEST(SpatialReferenceTest, TabulatedForeshorteningIsItsQuadrature) {
  std::mt19937 rng(41);
  const reference::Quadrature& g = reference::gauss_legendre();
  int checked = 0;
  for (Scene scene : {Scene::Ground, Scene::Free}) {
    for (int trial = 0; trial < 10; ++trial) {
      SystemDesc d = random_flexible_system(rng, scene, pick(rng, 1, 3));
      for (UnitDesc& u : d.units) u.slewing.stiffening = u.modes + u.modes_w > 0;
      const Model m = Model::build(d);
      const State s = random_state(m, rng);
      std::vector<reference::Pair> pairs;
      reference::masses(m, s.q.data(), s.qd.data(), nullptr, false, nullptr, &pairs);
      std::size_t next = 0;
      for (std::size_t u = 0; u < d.units.size(); ++u) {
        if (!d.units[u].slewing.stiffening) continue;
        const Flex& f = m.flex[m.unit_flex[u]];
        const Real L = d.units[u].slewing.L;
        for (int r = 0; r <= reference::kGaussPoints; ++r, ++next) {
          const Real x = (r < reference::kGaussPoints ? g.x[r] : 1) * L;
          Real c = 0, cd = 0, size = 0, size_d = 0;
          for (int p = 0; p < reference::kGaussPoints; ++p) {
            for (int plane = 0; plane < 2; ++plane) {
              const int first = f.eta0 + (plane ? f.nv : 0), count = plane ? f.nw : f.nv;
              Real sl = 0, sld = 0, abs_sl = 0, abs_sld = 0;   // the slope at x' = g.x[p] x and its rate
              for (int j = 0; j < count; ++j) {
                const Real phi1 = reference::clamped_free(j + 1, g.x[p] * x / L, 1) / L;
                sl += phi1 * s.q[first + j];
                sld += phi1 * s.qd[first + j];
                abs_sl += std::fabs(phi1 * s.q[first + j]);
                abs_sld += std::fabs(phi1 * s.qd[first + j]);
              }
              c += g.w[p] * x * sl * sl / 2;
              cd += g.w[p] * x * sl * sld;
              size += g.w[p] * x * abs_sl * abs_sl;
              size_d += g.w[p] * x * abs_sl * abs_sld;
            }
          }
          ASSERT_LT(next, pairs.size());
          const reference::Pair& P = pairs[next];
          const std::string where = "trial " + std::to_string(trial) + " unit " + std::to_string(u) + " point " +
                                    std::to_string(r);
          EXPECT_LE(std::fabs(P.xc.norm() - c), 1e3 * kEpsLd * size) << where;
          EXPECT_LE(std::fabs(P.xc.dot(P.vc) - c * cd), 1e3 * kEpsLd * (size * size_d + P.xc.norm() * P.vc.norm()))
              << where;
          ++checked;
        }
      }
      EXPECT_EQ(next, pairs.size());
    }
  }
  EXPECT_GT(checked, 100);
}

// An output row's {T, V} (energies: one set of elements at q, q') are kinetic_energy's and
// potential_energy's (their own sets, V's at rest) to the bit: the elements' positions do not
// depend on the rates.
TEST(SpatialReferenceTest, RowEnergiesAreKineticAndPotential) {
  std::mt19937 rng(43);
  for (Scene scene : {Scene::Ground, Scene::GroundGravity, Scene::Free}) {
    for (int trial = 0; trial < 10; ++trial) {
      const Model m = Model::build(random_flexible_system(rng, scene, pick(rng, 1, 3)));
      const State s = random_state(m, rng);
      const std::array<double, 2> TV = energies(m, s.q.data(), s.qd.data());
      EXPECT_EQ(TV[0], kinetic_energy(m, s.q.data(), s.qd.data())) << "trial " << trial;
      EXPECT_EQ(TV[1], potential_energy(m, s.q.data())) << "trial " << trial;
    }
  }
}

// The kinematics the power balance takes on trust (it holds for any kinematics consistent with
// their Jacobians): along the path q(t) = q + t q' + t^2/2 q'' (any q'', here random), every
// element's and pair's velocity and acceleration (masses() at (q, q', q'')) are the central
// differences of its position and velocity at t = +-h, and x' = J q'.  h = 1e-4 s with rates below
// one and lengths below some 300 m: the differences' truncation h^2/6 |x'''| stays below 1e-7 m/s
// and their round-off eps |x| / h below 1e-9 m/s, so 1e-6 (1 + |x'| + |x''|) holds them with a margin.
TEST(SpatialReferenceTest, ElementRatesAreTheDerivativesOfTheirPositions) {
  std::mt19937 rng(31);
  for (Scene scene : {Scene::Ground, Scene::Free}) {
    for (int trial = 0; trial < 20; ++trial) {
      const Model m = Model::build(random_flexible_system(rng, scene, pick(rng, 1, 3)));
      const State s = random_state(m, rng);
      expect_element_rates(m, s, rng,
                           "scene " + std::to_string(static_cast<int>(scene)) + " trial " + std::to_string(trial));
    }
  }
}

/// A ground unit of the spatial model, alpha specified (its rate given, q''_alpha = 0).
SystemDesc ground_unit(double L, double m, double EI, int nv, int nw, int nt, bool stiffening) {
  SystemDesc d;
  d.model = ModelKind::Spatial;
  d.env.type = EnvType::Ground;
  d.env.gravity = GravityModel::None;
  UnitDesc u;
  u.slewing = Segment{m, L, EI, 0, stiffening ? 1.0 : 0.0};
  u.slewing_w = SegmentW{EI, 3e5, 0.2};
  u.modes = nv;
  u.modes_w = nw;
  u.torsion_modes = nt;
  u.joint.rotor_inertia = 10;
  u.alpha.mode = CoordMode::Locked;
  d.units.push_back(u);
  return d;
}

/// The linearization of the reference's modal accelerations at eta = 0, alpha' = Omega:
/// K = -d eta'' / d eta and D = -d eta'' / d eta' by central differences (step 1e-7: the
/// accelerations' cubic terms then 1e-14 of the linear ones, long-double round-off far below).
void linearize(const Model& m, double Omega, reference::MatX& K, reference::MatX& D) {
  const int e0 = m.flex[0].eta0, ne = m.flex[0].size();
  K.resize(ne, ne);
  D.resize(ne, ne);
  for (int j = 0; j < ne; ++j) {
    for (int rate = 0; rate < 2; ++rate) {
      std::vector<long double> a[2];
      double step[2];
      for (int side = 0; side < 2; ++side) {
        std::vector<double> q(m.n, 0.0), qd(m.n, 0.0), Q(m.n, 0.0), spec(m.specified.size(), 0.0);
        qd[m.alpha(0)] = Omega;
        (rate ? qd : q)[e0 + j] = side ? 1e-7 : -1e-7;
        step[side] = (rate ? qd : q)[e0 + j];
        a[side].resize(m.n);
        dense_forward_dynamics(m, q.data(), qd.data(), Q.data(), spec.data(), a[side].data(), nullptr);
      }
      for (int i = 0; i < ne; ++i) (rate ? D : K)(i, j) = -(a[1][e0 + i] - a[0][e0 + i]) / (step[1] - step[0]);
    }
  }
}

/// The test's own first clamped-free mode (cosh - cos - sigma (sinh - sin), MODEL.md §1, its root
/// by Newton) and Simpson's rule on 4000 intervals (error some 1e-15 here), ratios that do not
/// depend on the mode's normalisation: Southwell's
/// coefficient kappa = 1/2 int (1 - xi^2) phi'^2 / int phi^2 and w0^2 = EI int phi''^2 / (rho L^4 int phi^2).
struct FirstMode {
  Real kappa, w0;
};
FirstMode first_mode(double L, double m, double EI) {
  Real l = 1.875;
  for (int it = 0; it < 50; ++it)
    l -= (std::cos(l) * std::cosh(l) + 1) / (std::cos(l) * std::sinh(l) - std::sin(l) * std::cosh(l));
  const Real sigma = (std::cosh(l) + std::cos(l)) / (std::sinh(l) + std::sin(l));
  auto phi = [&](Real x, int order) {   // d^order of cosh - cos - sigma (sinh - sin), order 0, 1, 2
    const Real ch = std::cosh(l * x), sh = std::sinh(l * x), c = std::cos(l * x), s = std::sin(l * x);
    const Real v[3] = {ch - c - sigma * (sh - s), l * (sh + s - sigma * (ch - c)), l * l * (ch + c - sigma * (sh + s))};
    return v[order];
  };
  const int N = 4000;
  Real mass = 0, geo = 0, stiff = 0;
  for (int i = 0; i <= N; ++i) {
    const Real x = Real(i) / N, w = (i == 0 || i == N ? 1 : i % 2 ? 4 : 2) / (3 * Real(N));
    mass += w * phi(x, 0) * phi(x, 0);
    geo += w * (1 - x * x) * phi(x, 1) * phi(x, 1) / 2;
    stiff += w * phi(x, 2) * phi(x, 2);
  }
  return {geo / mass, std::sqrt(EI * stiff / (m / L * std::pow(Real(L), 4) * mass))};
}

// SPATIAL.md S7, Southwell: a 7.5 m, 200 kg, EI 5.5e5 cantilever with one mode in each plane on a
// joint about z spinning at Omega: with stiffening flap^2 = w0^2 + kappa Omega^2 (w along z) and lag^2 =
// w0^2 + (kappa - 1) Omega^2 (v in the spin plane), kappa = 1.1933; without, flap = w0 and lag^2 =
// w0^2 - Omega^2.  The reference's linearized frequencies against the test's own kappa and w0 to
// 1e-9; kappa to Southwell's four digits and w0 to MODEL.md §8's 8.977 rad/s.
TEST(SpatialReferenceTest, SouthwellSpinningCantilever) {
  const double L = 7.5, mass = 200, EI = 5.5e5;
  const FirstMode mode = first_mode(L, mass, EI);
  EXPECT_NEAR(static_cast<double>(mode.kappa), 1.1933, 5e-5);
  EXPECT_NEAR(static_cast<double>(mode.w0), 8.977, 5e-4);
  Real worst = 0;
  for (bool stiffening : {true, false}) {
    const Model m = Model::build(ground_unit(L, mass, EI, 1, 1, 0, stiffening));
    for (double Omega : {1.0, 3.0, 6.0}) {
      reference::MatX K, D;
      linearize(m, Omega, K, D);
      const Real w02 = mode.w0 * mode.w0, O2 = Omega * Omega;
      const Real flap2 = stiffening ? w02 + mode.kappa * O2 : w02,
                 lag2 = stiffening ? w02 + (mode.kappa - 1) * O2 : w02 - O2;
      SCOPED_TRACE("Omega " + std::to_string(Omega) + (stiffening ? " stiffened" : ""));
      EXPECT_NEAR(static_cast<double>(std::sqrt(K(0, 0))), static_cast<double>(std::sqrt(lag2)),
                  1e-9 * std::sqrt(lag2));
      EXPECT_NEAR(static_cast<double>(std::sqrt(K(1, 1))), static_cast<double>(std::sqrt(flap2)),
                  1e-9 * std::sqrt(flap2));
      // the two planes uncoupled and no gyroscopic terms at eta = 0
      EXPECT_LT(std::fabs(K(0, 1)) + std::fabs(K(1, 0)), 1e-9 * w02);
      EXPECT_LT(D.cwiseAbs().maxCoeff(), 1e-9 * mode.w0);
      worst = std::max({worst, std::fabs(std::sqrt(K(0, 0)) / std::sqrt(lag2) - 1),
                        std::fabs(std::sqrt(K(1, 1)) / std::sqrt(flap2) - 1)});
    }
  }
  std::printf("Southwell: kappa %.6Lf, w0 %.6Lf rad/s; lag and flap at worst %.2Le relative\n", mode.kappa, mode.w0,
              worst);
}

// SPATIAL.md S7: a uniform clamped-free twist, w = (pi / 2L) sqrt(GJ / iota), the single mode
// sin(pi x / 2L) exact, from the reference's linearized twist acceleration, also spinning at 3 rad/s
// about z (the twist's axis x_k normal to the spin: no stiffening of its own).
TEST(SpatialReferenceTest, UniformTwistFrequency) {
  const double L = 7.5;
  for (double Omega : {0.0, 3.0}) {
    SystemDesc d = ground_unit(L, 200, 5.5e5, 0, 0, 1, false);
    const double GJ = d.units[0].slewing_w.GJ, iota = d.units[0].slewing_w.torsional_inertia;
    const Model m = Model::build(d);
    reference::MatX K, D;
    linearize(m, Omega, K, D);
    const double w = M_PI / (2 * L) * std::sqrt(GJ / iota);
    EXPECT_NEAR(static_cast<double>(std::sqrt(K(0, 0))), w, 1e-10 * w) << "Omega " << Omega;
    std::printf("twist at Omega %g: %.3Le relative\n", Omega, std::fabs(std::sqrt(K(0, 0)) / w - 1));
  }
}

// SPATIAL.md S7's planar reduction for flexible units: ground scenes of one or two fixed-length
// units bending along y only (joint axes z, no w modes, no twist), payloads of mass and J_z, with
// and without gravity and stiffening, give the planar model's accelerations (its dense solve in
// long double, flexsim::dense_forward_dynamics) to 1e-12 (mass-normalised): the planar kernels' shapes, truncation
// and exact attachment (codegen/attach.py) against the reference's own.
TEST(SpatialReferenceTest, PlanarFlexibleUnitsGiveThePlanarAccelerations) {
  std::mt19937 rng(37);
  double worst = 0;
  for (int trial = 0; trial < 24; ++trial) {
    SystemDesc d;
    d.model = ModelKind::Spatial;
    d.env.type = EnvType::Ground;
    d.env.gravity = trial % 2 ? GravityModel::Uniform : GravityModel::None;
    const bool stiffening = trial % 4 >= 2;
    const int units = trial % 8 >= 4 ? 2 : 1;
    for (int k = 0; k < units; ++k) {
      UnitDesc u;
      u.slewing = Segment{uni(rng, 20, 300), uni(rng, 2, 10), uni(rng, 1e4, 1e6), 0, stiffening ? 1.0 : 0.0};
      u.modes = pick(rng, 1, 4);
      u.joint.mass = uni(rng, 0, 50);
      u.joint.rotor_inertia = uni(rng, 1, 20);
      u.payload = Payload{uni(rng, 1, 300), uni(rng, 0, 20)};
      u.alpha.mode = CoordMode::Free;
      d.units.push_back(u);
    }
    SystemDesc dp = d;
    dp.model = ModelKind::Planar;
    const flexsim::Model pm = flexsim::Model::build(dp);
    const Model sm = Model::build(d);
    const State s = random_state(sm, rng);
    // the planar coordinates by name; the planar joints' offsets d_x, d_y (no spatial coordinate)
    // specified to zero
    std::vector<double> q(pm.n, 0.0), qd(pm.n, 0.0), Q(pm.n, 0.0), pqdd(pm.n), spec(pm.specified.size(), 0.0);
    std::vector<int> index(pm.n, -1);
    for (int i = 0; i < pm.n; ++i) {
      for (int j = 0; j < sm.n; ++j)
        if (sm.coords[j].name == pm.coords[i].name) index[i] = j;
      if (index[i] < 0) {
        ASSERT_TRUE(pm.coords[i].name.rfind("d_", 0) == 0) << pm.coords[i].name;
        continue;
      }
      q[i] = s.q[index[i]], qd[i] = s.qd[index[i]], Q[i] = s.Q[index[i]];
    }
    flexsim::Workspace ws(pm);
    flexsim::dense_forward_dynamics(pm, ws, q.data(), qd.data(), Q.data(), spec.data(), pqdd.data(), nullptr,
                                    DensePrecision::Eliminated);
    std::vector<long double> qdd(sm.n);
    reference::MatX M(sm.n, sm.n);
    dense_forward_dynamics(sm, s.q.data(), s.qd.data(), s.Q.data(), nullptr, qdd.data(), nullptr, M.data());
    // mass-normalised, as the spatial and planar tests' bounds: |a_j - b_j| w_j / max_j |b_j| w_j, w = sqrt(M_jj);
    // 1e-12, or the planar kernels' double round-off 30 sqrt(kappa) eps where that is larger (forward_dynamics_test's)
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(M.cast<double>());
    const double kappa = eig.eigenvalues().maxCoeff() / eig.eigenvalues().minCoeff();
    const double bound = std::max(1e-12, 30 * std::sqrt(kappa) * std::numeric_limits<double>::epsilon());
    double scale = 0;
    for (int i = 0; i < pm.n; ++i)
      if (index[i] >= 0)
        scale = std::max(scale, std::fabs(pqdd[i]) * std::sqrt(static_cast<double>(M(index[i], index[i]))));
    for (int i = 0; i < pm.n; ++i) {
      if (index[i] < 0) continue;
      const double w = std::sqrt(static_cast<double>(M(index[i], index[i])));
      const double a = static_cast<double>(qdd[index[i]]), err = std::fabs(a - pqdd[i]) * w / scale;
      EXPECT_LT(err, bound) << "trial " << trial << " " << pm.coords[i].name << ": " << a << " against " << pqdd[i];
      worst = std::max(worst, err);
    }
  }
  std::printf("planar flexible units: worst %.3g of max |q''_j| sqrt(M_jj)\n", worst);
}

// The model of an orbit scene with the field `field`: the recursion refuses gravity: exact with a
// flexible unit (spatial::Model::build, its field has no modal terms for it yet) where the reference
// has them, so an exact model is built as gradient and its field set after.
Model orbit_model(SystemDesc d, GravityModel field) {
  d.env.gravity = GravityModel::Gradient;
  Model m = Model::build(d);
  m.field = field;
  return m;
}

// Orbit scenes with flexible units (gradient and exact fields, stiffening on and off): the
// reference's generalized forces of the field are -dV/dq of its potential, by central differences
// in long double as spatial_orbit_test's (steps 1 m for r and z_1, 1e-4 otherwise; within 1e-7 of
// the largest |Q| plus V's rounding 4 eps_ld |V| / h), so the stiffened points' P_0 - P_c enter
// the field through their pairs consistently.
TEST(SpatialReferenceTest, OrbitFieldForcesAreThePotentialsGradient) {
  std::mt19937 rng(41);
  for (GravityModel field : {GravityModel::Gradient, GravityModel::Exact}) {
    for (int trial = 0; trial < 10; ++trial) {
      SystemDesc d = random_flexible_system(rng, Scene::Free, pick(rng, 1, 3));
      d.env = Environment{};   // orbit at 400 km
      const Model m = orbit_model(d, field);
      State s = random_state(m, rng);
      s.q[0] = m.r0 + uni(rng, -1e3, 1e3);
      s.q[2] = uni(rng, -100, 100);
      Real V;
      VecL Q;
      reference::earth_field(m, s.q.data(), V, Q);
      EXPECT_NEAR(potential_energy(m, s.q.data()), static_cast<double>(V + reference::springs(m, s.q.data(), nullptr)),
                  4e-16 * std::fabs(static_cast<double>(V)));
      expect_field_is_gradient(m, s.q,
                               "field " + std::to_string(static_cast<int>(field)) + " trial " + std::to_string(trial));
    }
  }
}

// The gradient field against the exact one on the same orbit chains (larger deflections:
// lambda_j^2 delta_j / L up to 0.3, no solve here): their potentials differ by the expansion's
// remainder only, |f(P + rho) - T_2| <= |D^3 f| rho^3 / 6 <= mu m rho^3 / (R - rho)^4 per element
// (spatial_orbit_test's |D^3 f| <= 6 mu m / |x|^4; rho to the element's farthest point) and, per
// stiffened pair, its grad f taken to first order about the anchor, 3 mu m |P_c| rho_r^2 / (R - rho_r)^4;
// plus both sums' rounding, 4 eps_ld |V|.  The pairs' own field, m g.P_c at the pull's g = mu / r^2,
// is far larger than that here: leaving them out of either field fails.
TEST(SpatialReferenceTest, OrbitGradientFieldAgainstExactWithinItsRemainder) {
  std::mt19937 rng(43);
  double worst = 0;
  for (int trial = 0; trial < 20; ++trial) {
    SystemDesc d = random_flexible_system(rng, Scene::Free, pick(rng, 1, 3));
    for (UnitDesc& u : d.units) u.slewing.stiffening = u.modes + u.modes_w > 0;
    d.env = Environment{};
    Real V[2];
    State s;
    for (int f = 0; f < 2; ++f) {
      const Model m = orbit_model(d, f ? GravityModel::Exact : GravityModel::Gradient);
      if (f == 0) {
        s = random_state(m, rng);
        s.q[0] = m.r0 + uni(rng, -1e3, 1e3);
        s.q[2] = uni(rng, -100, 100);
        for (int i = 0; i < m.n; ++i) {
          const std::string& name = m.coords[i].name;
          if (name.rfind("delta_", 0) != 0) continue;
          const double lambda = (2 * std::stoi(name.substr(name.rfind('_') + 1)) - 1) * M_PI / 2;
          s.q[i] = uni(rng, -0.3, 0.3) * m.desc.units[m.coords[i].unit].slewing.L / (lambda * lambda);
        }
      }
      VecL Q;
      reference::earth_field(m, s.q.data(), V[f], Q);
    }
    const Model m = Model::build(d);
    std::vector<reference::Anchor> anchors;
    std::vector<reference::Pair> pairs;
    const std::vector<double> rest(m.n, 0.0);
    const auto es = reference::masses(m, s.q.data(), rest.data(), nullptr, false, &anchors, &pairs);
    Real bound = 4 * kEpsLd * std::fabs(V[0]), pair_field = 0;
    for (const reference::Mass& e : es) {
      if (e.anchor < 0) continue;
      const Real R = anchors[e.anchor].x.norm(), rho = (e.x - anchors[e.anchor].x).norm() + e.half.norm();
      bound += m.mu * e.m * rho * rho * rho / std::pow(R - rho, 4);
    }
    for (const reference::Pair& p : pairs) {
      const Real R = anchors[p.anchor].x.norm(), rho = (p.xr - anchors[p.anchor].x).norm();
      bound += 3 * m.mu * p.m * p.xc.norm() * rho * rho / std::pow(R - rho, 4);
      pair_field += m.mu / (R * R) * p.m * p.xc.norm();
    }
    EXPECT_LT(std::fabs(V[0] - V[1]), bound) << "trial " << trial;
    worst = std::max(worst, static_cast<double>(std::fabs(V[0] - V[1]) / bound));
    if (!pairs.empty()) EXPECT_GT(pair_field, 10 * bound) << "trial " << trial << ": the check would not see the pairs";
  }
  std::printf("gradient against exact: worst %.3g of the remainder's bound\n", worst);
}

}   // namespace
}   // namespace flexsim::spatial
