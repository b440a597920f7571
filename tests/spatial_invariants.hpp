// The dense reference's invariants on a random chain, as spatial_reference_test,
// spatial_platform_reference_test and spatial_tele_reference_test hold them.  The power balance
// at the reference's own q'', dE/dt = Q.q' + Lambda.q'_s - sum c q'^2 (the joints' and the modal dampers', the units' and
// a flexible platform's, from the description), dE/dt from the elements' velocities and
// accelerations (reference::energy_rate); 2T = q'^T M q' (kinetic_energy against the assembled M);
// with the platform's six unforced dH/dt = dP/dt = 0 (reference::momentum_rates).  Each side is a
// long-double sum of the products q'_j (M q'')_j, q'_j h_j and q'_j Q_j (h = Q + P Lambda - M q''),
// so they agree to some eps_ld times the sum of those products' sizes: 1e3 eps_ld of it (a margin
// for the sums' length, some hundred elements); the momentum's rates against |G| |q''| likewise.
// The kinematics the balance takes on trust: every element's and pair's rates against central
// differences of its position.  In orbit, the field's generalized forces are -dV/dq of its
// potential by central differences.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "spatial_chains.hpp"

namespace flexsim::spatial::chains {

using reference::Real;
using VecL = Eigen::Matrix<Real, Eigen::Dynamic, 1>;
constexpr Real kEpsLd = std::numeric_limits<long double>::epsilon();

/// The worst errors, in eps_ld of the products (power, dH/dt) and relative (2T).
struct BalanceWorst {
  double power = 0, T = 0, H = 0;
};

/// power -= c q'^2 of each of the description's dampers: flexible joints', the units' and the
/// platform's modes (one term at a time, as the tests summed them).
inline void subtract_damper_power(const SystemDesc& d, const Model& m, const Eigen::Map<const Eigen::VectorXd>& qd,
                                  Real& power) {
  for (std::size_t k = 0; k < d.units.size(); ++k) {
    const UnitDesc& u = d.units[k];
    if (m.beta(k) >= 0) power -= u.joint.damping * qd[m.beta(k)] * qd[m.beta(k)];
    const Flex& f = m.flex[m.unit_flex[k]];
    for (int j = 0; j < u.modes; ++j) power -= u.modal_damping[j] * qd[f.eta0 + j] * qd[f.eta0 + j];
    for (int j = 0; j < u.modes_w; ++j)
      power -= u.modal_damping_w[j] * qd[f.eta0 + u.modes + j] * qd[f.eta0 + u.modes + j];
  }
  if (!d.platform) return;
  const int p0 = m.platform.eta0, nv = d.platform->modes, nw = d.platform->modes_w;
  for (int j = 0; j < nv; ++j) power -= d.platform->modal_damping[j] * qd[p0 + j] * qd[p0 + j];
  for (int j = 0; j < nw; ++j) power -= d.platform->modal_damping_w[j] * qd[p0 + nv + j] * qd[p0 + nv + j];
}

/// dH/dt = dP/dt = 0 against the rates' size |G| |q''|, G = dH/dq' (and dP/dq').
inline void expect_momentum_kept(const Model& m, const State& s, const Solved& r, const std::string& where,
                                 BalanceWorst& worst) {
  const VecL qdd = Eigen::Map<const VecL>(r.qdd.data(), m.n);
  reference::V3 dH, dP;
  reference::momentum_rates(m, s.q.data(), s.qd.data(), r.qdd.data(), dH, dP);
  std::vector<reference::Pair> pairs;
  const std::vector<reference::Mass> es = reference::masses(m, s.q.data(), s.qd.data(), nullptr, true, nullptr, &pairs);
  reference::MatX GH = reference::MatX::Zero(3, m.n), GP = GH;
  for (const reference::Mass& e : es) {
    GH += e.I * e.Jw;
    for (int j = 0; j < m.n; ++j) GH.col(j) += e.m * e.x.cross(reference::V3(e.Jx.col(j)));
    GP += e.m * e.Jx;
  }
  const reference::V3 sH = GH.cwiseAbs() * qdd.cwiseAbs(), sP = GP.cwiseAbs() * qdd.cwiseAbs();
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(std::fabs(dH[i]), 1e3 * kEpsLd * sH.norm()) << where << " H_" << i;
    EXPECT_LT(std::fabs(dP[i]), 1e3 * kEpsLd * sP.norm()) << where << " P_" << i;
    worst.H = std::max(worst.H, static_cast<double>(std::fabs(dH[i]) / (kEpsLd * sH.norm())));
  }
}

/// The power balance and 2T of the chain d (built as m) at s, and with `unforced` its momentum.
inline void expect_balance(const SystemDesc& d, const Model& m, const State& s, bool unforced, const std::string& where,
                           BalanceWorst& worst) {
  const Solved r = dense(m, s);
  const Eigen::Map<const Eigen::VectorXd> qd(s.qd.data(), m.n);
  const VecL qdd = Eigen::Map<const VecL>(r.qdd.data(), m.n);
  VecL force = VecL::Zero(m.n);   // Q + P Lambda
  for (int j = 0; j < m.n; ++j) force[j] = s.Q[j];
  for (std::size_t k = 0; k < m.specified.size(); ++k) force[m.specified[k]] += r.lambda[k];
  const VecL h = force - r.M * qdd;
  Real power = 0, scale = 0;
  for (int j = 0; j < m.n; ++j) {
    power += force[j] * qd[j];
    scale += std::fabs(qd[j]) * ((r.M.row(j).cwiseAbs() * qdd.cwiseAbs())(0) + std::fabs(h[j]) + std::fabs(force[j]));
  }
  subtract_damper_power(d, m, qd, power);
  const Real rate = reference::energy_rate(m, s.q.data(), s.qd.data(), r.qdd.data());
  EXPECT_LT(std::fabs(rate - power), 1e3 * kEpsLd * scale) << where;
  worst.power = std::max(worst.power, static_cast<double>(std::fabs(rate - power) / (kEpsLd * scale)));
  const Real T2 = qd.cast<Real>().dot(r.M * qd.cast<Real>());
  const Real T = kinetic_energy(m, s.q.data(), s.qd.data());
  EXPECT_LT(std::fabs(2 * T - T2), 1e3 * std::numeric_limits<double>::epsilon() * T2) << where;
  worst.T = std::max(worst.T, static_cast<double>(std::fabs(2 * T - T2) / T2));
  if (unforced) expect_momentum_kept(m, s, r, where, worst);
}

/// The step of the rates' central differences, h = 1e-4 s: with rates of one and lengths below
/// some 300 m the truncation h^2/6 |x'''| stays below 1e-7 m/s and the round-off eps |x| / h below
/// 1e-9 m/s.
constexpr double kRateStep = 1e-4;

/// Along q(t) = q + t q' + t^2/2 q'' (q'' drawn in [-0.5, 0.5]) every element's and pair's velocity
/// and acceleration (masses() at (q, q', q'')) are the central differences of its position and
/// velocity at t = +-h, to 1e-6 (1 + |x'| + |x''|), and x' = J q' to 1e3 eps_ld (1 + |x'|).
inline void expect_element_rates(const Model& m, const State& s, std::mt19937& rng, const std::string& where) {
  std::vector<long double> qdd(m.n);
  for (auto& a : qdd) a = uni(rng, -0.5, 0.5);
  const double h = kRateStep;
  std::vector<double> q[2], qd[2];
  for (int side = 0; side < 2; ++side) {
    const double t = side ? h : -h;
    for (int j = 0; j < m.n; ++j) {
      q[side].push_back(s.q[j] + t * s.qd[j] + t * t / 2 * static_cast<double>(qdd[j]));
      qd[side].push_back(s.qd[j] + t * static_cast<double>(qdd[j]));
    }
  }
  std::vector<reference::Pair> p0, p1, p2;
  const auto e0 = reference::masses(m, s.q.data(), s.qd.data(), qdd.data(), true, nullptr, &p0);
  const auto e1 = reference::masses(m, q[0].data(), qd[0].data(), nullptr, false, nullptr, &p1);
  const auto e2 = reference::masses(m, q[1].data(), qd[1].data(), nullptr, false, nullptr, &p2);
  const VecL qdot = Eigen::Map<const Eigen::VectorXd>(s.qd.data(), m.n).cast<Real>();
  using reference::V3;
  auto expect_rates = [&](const V3* x, const V3& v1, const V3& v2, const V3& v, const V3& a, const reference::MatX& J,
                          const std::string& what) {
    const Real tol = 1e-6 * (1 + v.norm() + a.norm());
    if (x) EXPECT_LT(((x[1] - x[0]) / (2 * h) - v).norm(), tol) << where << what << " x'";
    EXPECT_LT(((v2 - v1) / (2 * h) - a).norm(), tol) << where << what << " x''";
    EXPECT_LT((J * qdot - v).norm(), 1e3 * kEpsLd * (1 + v.norm())) << where << what << " J q'";
  };
  ASSERT_EQ(e0.size(), e1.size());
  for (std::size_t i = 0; i < e0.size(); ++i) {
    const V3 x[2] = {e1[i].x, e2[i].x};
    expect_rates(x, e1[i].v, e2[i].v, e0[i].v, e0[i].a, e0[i].Jx, " element " + std::to_string(i));
    expect_rates(nullptr, e1[i].w, e2[i].w, e0[i].w, e0[i].dw, e0[i].Jw, " rotation " + std::to_string(i));
  }
  for (std::size_t i = 0; i < p0.size(); ++i) {
    const V3 r[2] = {p1[i].xr, p2[i].xr}, c[2] = {p1[i].xc, p2[i].xc};
    expect_rates(r, p1[i].vr, p2[i].vr, p0[i].vr, p0[i].ar, p0[i].Jr, " P_r " + std::to_string(i));
    expect_rates(c, p1[i].vc, p2[i].vc, p0[i].vc, p0[i].ac, p0[i].Jc, " P_c " + std::to_string(i));
  }
}

/// The Earth field's generalized forces at q against -dV/dq by central differences in long double
/// (steps 1 m for r and z_1, 1e-4 otherwise): within 1e-7 of the largest |Q| plus V's rounding
/// 4 eps_ld |V| / h.
inline void expect_field_is_gradient(const Model& m, const std::vector<double>& q, const std::string& where) {
  Real V;
  VecL Q, unused;
  reference::earth_field(m, q.data(), V, Q);
  const Real Qmax = Q.cwiseAbs().maxCoeff();
  for (int j = 0; j < m.n; ++j) {
    const double h = j == 0 || j == 2 ? 1 : 1e-4;
    std::vector<double> a = q, b = q;
    a[j] += h;
    b[j] -= h;
    Real Va, Vb;
    reference::earth_field(m, a.data(), Va, unused);
    reference::earth_field(m, b.data(), Vb, unused);
    const Real fd = -(Va - Vb) / (2 * h), tol = 1e-7L * Qmax + 4 * kEpsLd * std::fabs(V) / h;
    EXPECT_LE(std::fabs(fd - Q[j]), tol) << where << " " << m.coords[j].name;
  }
}

}   // namespace flexsim::spatial::chains
