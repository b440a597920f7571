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

namespace flexsim::spatial {
namespace {

using reference::Real;
using VecL = Eigen::Matrix<Real, Eigen::Dynamic, 1>;
constexpr Real kEpsLd = std::numeric_limits<long double>::epsilon();

double uni(std::mt19937& rng, double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); }
int pick(std::mt19937& rng, int a, int b) { return std::uniform_int_distribution<int>(a, b)(rng); }

CoordSpec random_mode(std::mt19937& rng) {
  CoordSpec c;
  const CoordMode modes[] = {CoordMode::Free, CoordMode::Locked, CoordMode::Ramps, CoordMode::Actuated};
  c.mode = modes[pick(rng, 0, 3)];
  return c;
}

/// A flexible telescopic unit; planar: bending along y only about a z joint (the planar model's
/// unit), otherwise w modes, twist and a random joint axis too.
UnitDesc random_tele_unit(std::mt19937& rng, bool planar) {
  UnitDesc u;
  const bool stiff = pick(rng, 0, 1), stiff_d = pick(rng, 0, 1);
  u.slewing = Segment{uni(rng, 20, 300), uni(rng, 2, 10), uni(rng, 1e4, 1e6), 0, stiff ? 1.0 : 0.0};
  u.deployable = Segment{uni(rng, 20, 300), uni(rng, 2, 10), uni(rng, 1e4, 1e6), 0, stiff_d ? 1.0 : 0.0};
  u.modes = pick(rng, planar ? 1 : 0, 3);
  if (!planar) {
    u.slewing_w = SegmentW{uni(rng, 1e4, 1e6), uni(rng, 1e3, 1e5), uni(rng, 0.01, 1)};
    u.deployable_w = SegmentW{uni(rng, 1e4, 1e6), uni(rng, 1e3, 1e5), uni(rng, 0.01, 1)};
    u.modes_w = pick(rng, 0, 3);
    u.torsion_modes = pick(rng, 0, kMaxTorsionModes);
    if (u.modes + u.modes_w + u.torsion_modes == 0) u.modes = 1;
    const std::array<double, 3> axes[] = {{0, 0, 1}, {0, 1, 0}, {1, 1, 0}, {0.3, -0.5, 1.2}};
    u.joint.axis = axes[pick(rng, 0, 3)];
  }
  if (u.modes + u.modes_w == 0) u.slewing.stiffening = u.deployable->stiffening = 0;
  for (int j = 0; j < u.modes; ++j) u.modal_damping.push_back(uni(rng, 0, 5));
  for (int j = 0; j < u.modes_w; ++j) u.modal_damping_w.push_back(uni(rng, 0, 5));
  u.joint.mass = uni(rng, 0, 50);
  u.joint.rotor_inertia = uni(rng, 1, 20);
  if (pick(rng, 0, 1)) {
    u.joint.rigid = false;
    u.joint.stiffness = uni(rng, 1e2, 1e4);
    u.joint.damping = uni(rng, 0, 50);
  }
  if (pick(rng, 0, 2)) {
    u.payload = Payload{uni(rng, 1, 300), uni(rng, 0, 20)};
    if (!planar) u.payload->inertia_x = uni(rng, 0, 20), u.payload->inertia_y = uni(rng, 0, 20);
  }
  u.alpha = random_mode(rng);
  u.length = random_mode(rng);
  u.length.initial = std::max(u.slewing.L, u.deployable->L);
  return u;
}

struct State {
  std::vector<double> q, qd, Q, qdd_spec;
};

/// A random state: l inside [max(L_s, L_d), L_s + L_d], small deflections (lambda_j^2 delta_j / l
/// < 0.02: the truncated foreshortening's M stays positive, docs/spatial.md).
State random_state(const Model& m, std::mt19937& rng) {
  State s{std::vector<double>(m.n), std::vector<double>(m.n), std::vector<double>(m.n),
          std::vector<double>(m.specified.size())};
  for (int i = 0; i < m.n; ++i) {
    const std::string& name = m.coords[i].name;
    s.q[i] = uni(rng, -3, 3);
    s.qd[i] = uni(rng, -0.5, 0.5);
    s.Q[i] = uni(rng, -100, 100);
    const UnitDesc* u = m.coords[i].unit >= 0 ? &m.desc.units[m.coords[i].unit] : nullptr;
    if (name == "roll") s.q[i] = uni(rng, -1.2, 1.2);
    if (name.rfind("beta_", 0) == 0 || name.rfind("tau_", 0) == 0) s.q[i] = uni(rng, -0.3, 0.3);
    if (name.rfind("length_", 0) == 0) {
      const double lo = std::max(u->slewing.L, u->deployable->L), hi = u->slewing.L + u->deployable->L;
      s.q[i] = uni(rng, lo, hi);
    }
    if (name.rfind("delta_", 0) == 0) {
      const int j = std::stoi(name.substr(name.rfind('_') + 1));
      const double lambda = (2 * j - 1) * M_PI / 2, L = u->slewing.L + (u->deployable ? u->deployable->L : 0);
      s.q[i] = uni(rng, -0.02, 0.02) * L / (2 * lambda * lambda);
    }
    if (name == "s") s.q[i] = uni(rng, -0.45, 0.45) * m.desc.platform->beam.L;
  }
  for (double& a : s.qdd_spec) a = uni(rng, -0.3, 0.3);
  return s;
}

struct Solved {
  std::vector<long double> qdd, lambda;
  reference::MatX M;
};

Solved dense(const Model& m, const State& s) {
  Solved r{std::vector<long double>(m.n), std::vector<long double>(m.specified.size()), reference::MatX(m.n, m.n)};
  dense_forward_dynamics(m, s.q.data(), s.qd.data(), s.Q.data(), s.qdd_spec.data(), r.qdd.data(), r.lambda.data(),
                         r.M.data());
  return r;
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
// actuated or free as the scenes give it) on a ground, with and without gravity, and random planar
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
    const Scene scene = load_scene(std::string(FLEXSIM_SOURCE_DIR "/scenes/") + name + ".yaml");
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

}   // namespace
}   // namespace flexsim::spatial
