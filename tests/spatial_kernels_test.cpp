// The generated spatial unit kernels (generated/include/flexsim/spatial_kernels.hpp, codegen/spatial.py)
// against an independent long-double evaluation of the same body (SPATIAL.md S3, S4; MODEL.md §2a):
// its own clamped-free shapes (MODEL.md's lambda refined by Newton on cos l cosh l = -1), the twist
// shapes sin((2j - 1) pi xi / 2), Gauss-Legendre quadrature (kNodes points, nested for the
// foreshortening c(x) = 1/2 int_0^x (v'^2 + w'^2)).  The kinetic energy T(u) is a quadratic form
// in u: M by polarization, dM/deta by central differences (M is quadratic in eta: exact up to
// round-off), the bias by the contract's Boltzmann-Hamel formula from those; the tip and the
// moments likewise by differences of their quadratic forms; the moments' truncation to second
// order in eta from the polynomial in a scale of eta (degree 4, five points).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "flexsim/kernels.hpp"
#include "flexsim/spatial_kernels.hpp"
#include "spatial_quadrature.hpp"

namespace gen = flexsim::generated;
using namespace flexsim::spatial_quadrature;
using Vec = std::vector<Real>;

namespace {

/// Bending mode j (1-based) normalised to 1 at xi = 1: phi and its derivatives to the third in xi;
/// clamped-free (a unit's) or free-free (the platform's, SPATIAL.md S2), lambda refined by Newton on
/// cos l cosh l = -1 or +1, phi written a e^{lam (xi - 1)} + b e^{-lam xi} + kc cos + ks sin so that
/// no term exceeds O(1) (cosh 14.1 = 7e5 would cost the free-free fourth mode 1e-13 of its values).
struct Mode {
  Real lam, a, b, kc, ks, norm;
  Mode(int j, bool free_free) {
    lam = beam_lambda(j, free_free);
    const Real ch = std::cosh(lam), sh = std::sinh(lam), c = std::cos(lam), s = std::sin(lam), e = std::exp(-lam);
    // cf: cosh - cos - sigma (sinh - sin), sigma = (ch + c) / (sh + s), 1 - sigma = (s - c - e) / (sh + s);
    // ff: cosh + cos - sigma (sinh + sin), sigma = (ch - c) / (sh - s), 1 - sigma = (c - s - e) / (sh - s)
    const Real sigma = free_free ? (ch - c) / (sh - s) : (ch + c) / (sh + s);
    const Real one_minus = free_free ? (c - s - e) / (sh - s) : (s - c - e) / (sh + s);
    a = one_minus / (2 * e);   // (1 - sigma) e^lam / 2
    b = (1 + sigma) / 2;
    kc = free_free ? 1 : -1;
    ks = free_free ? -sigma : sigma;
    norm = 1;
    norm = d(1, 0);
  }
  Real d(Real xi, int order) const {
    const Real x = lam * xi, c = std::cos(x), s = std::sin(x), l = std::pow(lam, order);
    const Real dc[] = {c, -s, -c, s}, ds[] = {s, c, -s, -c};   // cos and sin differentiated
    return l * (a * std::exp(x - lam) + (order % 2 ? -b : b) * std::exp(-x) + kc * dc[order] + ks * ds[order]) / norm;
  }
};

/// The body's shapes tabulated at the quadrature nodes xi_0..xi_{kNodes-1} and at the point of
/// index kNodes (a unit's tip xi = 1, the platform's runtime point xi_s), and the foreshortening's
/// inner integrals there, G_ab(xi) = int_x0^xi phi_a' phi_b' (x0 = 0 on a unit, 1/2 on the platform).
/// A material point's abscissa is L (xi - x0).
struct Body {
  gen::SpatialUnitParams p;
  int nv, nw, nt, n;
  Real x0, xi_point;
  std::vector<std::array<std::array<Real, kNodes + 1>, 4>> phi_t;   // [j][order][node]
  std::vector<std::array<std::array<Real, kNodes + 1>, 2>> psi_t;
  // G[node][i][j] = int_x0^xi phi_i' phi_j' dxi' (Gauss-Legendre on [x0, xi])
  std::vector<std::vector<std::vector<Real>>> G;
  Real lam_max = 0;   // the largest lambda of the shapes

  Body(const gen::SpatialUnitParams& params, int nv_, int nw_, int nt_, bool platform = false, Real xi_s = 1)
      : p(params), nv(nv_), nw(nw_), nt(nt_), n(6 + nv_ + nw_ + nt_), x0(platform ? 0.5L : 0), xi_point(xi_s) {
    const int nb = std::max(nv, nw);
    std::vector<Mode> modes;
    for (int j = 1; j <= nb; ++j) modes.emplace_back(j, platform), lam_max = modes.back().lam;
    phi_t.resize(nb);
    psi_t.resize(nt);
    for (int i = 0; i <= kNodes; ++i) {
      for (int j = 0; j < nb; ++j)
        for (int o = 0; o < 4; ++o) phi_t[j][o][i] = modes[j].d(xi(i), o);
      for (int j = 0; j < nt; ++j) {
        const Real a = (2 * j + 1) * std::acos(Real(-1)) / 2;
        psi_t[j][0][i] = std::sin(a * xi(i));
        psi_t[j][1][i] = a * std::cos(a * xi(i));
      }
    }
    G.assign(kNodes + 1, std::vector<std::vector<Real>>(nb, std::vector<Real>(nb, 0)));
    for (int i = 0; i <= kNodes; ++i)
      for (int q = 0; q < kNodes; ++q) {
        const Real s = x0 + rule().x[q] * (xi(i) - x0), dxi = rule().w[q] * (xi(i) - x0);
        for (int a = 0; a < nb; ++a)
          for (int b = 0; b < nb; ++b) G[i][a][b] += dxi * modes[a].d(s, 1) * modes[b].d(s, 1);
      }
  }
  Real xi(int i) const { return i < kNodes ? rule().x[i] : xi_point; }
  Real x(int i) const { return p.L * (xi(i) - x0); }
  // v, w (order o in x) of the modal amplitudes q = eta or eta' at node i
  Real v(const Vec& q, int i, int o = 0) const {
    Real s = 0;
    for (int j = 0; j < nv; ++j) s += phi_t[j][o][i] * q[j];
    return s / std::pow(Real(p.L), o);
  }
  Real w(const Vec& q, int i, int o = 0) const {
    Real s = 0;
    for (int j = 0; j < nw; ++j) s += phi_t[j][o][i] * q[nv + j];
    return s / std::pow(Real(p.L), o);
  }
  Real tau(const Vec& q, int i) const {
    Real s = 0;
    for (int j = 0; j < nt; ++j) s += psi_t[j][0][i] * q[nv + nw + j];
    return s;
  }
  // c(x) = 1/2 int_0^x (v'^2 + w'^2) dx' = 1/(2L) sum eta_a eta_b G_ab, and its rate
  std::array<Real, 2> c(const Vec& eta, const Vec& etad, int i) const {
    Real c = 0, cd = 0;
    for (const auto [off, len] : {std::array<int, 2>{0, nv}, {nv, nw}}) {
      for (int a = 0; a < len; ++a)
        for (int b = 0; b < len; ++b) {
          c += G[i][a][b] * eta[off + a] * eta[off + b] / (2 * p.L);
          cd += G[i][a][b] * eta[off + a] * etad[off + b] / p.L;
        }
    }
    return {c, cd};
  }
};

using Vec3 = std::array<Real, 3>;

/// int f dm over the line mass (m d xi) plus the tip's point mass, f of the node (kNodes: the tip).
Real over_body(const Body& b, const std::function<Real(int)>& f) {
  Real s = 0;
  for (int i = 0; i < kNodes; ++i) s += rule().w[i] * f(i);
  return b.p.m * s + b.p.m_tip * f(kNodes);
}

/// T0 (stiffening = false) or T_c (true) at eta for the speeds u = (omega, v, eta').
Real kinetic(const Body& b, const Vec& eta, const Vec& u, bool stiffening) {
  const Vec3 om{u[0], u[1], u[2]}, vel{u[3], u[4], u[5]};
  const Vec etad(u.begin() + 6, u.end());
  const Real L = b.p.L;
  if (stiffening) {   // T_c = - int (v + omega x x e_x) . (omega x c e_x + c' e_x) dm
    return -over_body(b, [&](int i) {
      const auto [c, cd] = b.c(eta, etad, i);
      const Vec3 om_x = cross(om, {b.x(i), 0, 0}), om_c = cross(om, {c, 0, 0});
      return dot(Vec3{vel[0] + om_x[0], vel[1] + om_x[1], vel[2] + om_x[2]}, {om_c[0] + cd, om_c[1], om_c[2]});
    });
  }
  Real T = over_body(b, [&](int i) {
    const Vec3 r = cross(om, {b.x(i), b.v(eta, i), b.w(eta, i)});
    const Vec3 V{vel[0] + r[0], vel[1] + r[1] + b.v(etad, i), vel[2] + r[2] + b.w(etad, i)};
    return dot(V, V) / 2;
  });
  for (int i = 0; i < kNodes && b.nt; ++i) {   // 1/2 int iota (omega_x + tau')^2 dx
    const Real rate = om[0] + b.tau(etad, i);
    T += rule().w[i] * L * b.p.iota * rate * rate / 2;
  }
  return T;
}

/// M(eta) by polarization of the quadratic form T.
std::vector<Real> mass(const Body& b, const Vec& eta, bool stiffening) {
  const int n = b.n;
  std::vector<Real> M(n * n), Ti(n);
  auto T = [&](int i, int j) {
    Vec u(n, 0);
    u[i] += 1;
    u[j] += 1;
    return kinetic(b, eta, u, stiffening);
  };
  for (int i = 0; i < n; ++i) Ti[i] = T(i, i) / 4;   // T(2 e_i) = 4 T(e_i)
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) M[i + n * j] = i == j ? 2 * Ti[i] : T(i, j) - Ti[i] - Ti[j];
  return M;
}

/// Central differences in eta_k of a function quadratic in eta (exact up to round-off).
template <class F>
auto d_eta(const Vec& eta, int k, F f) {
  Vec a = eta, b = eta;
  a[k] += 1;
  b[k] -= 1;
  auto fa = f(a), fb = f(b);
  for (size_t i = 0; i < fa.size(); ++i) fa[i] = (fa[i] - fb[i]) / 2;
  return fa;
}

/// The contract's b = (sum_k dM/deta_k eta'_k) u + [omega x p_w + v x p_v; omega x p_v; -u^T dM/deta u / 2].
Vec bias(const Body& b, const Vec& eta, const Vec& u, bool stiffening) {
  const int n = b.n;
  const auto M = mass(b, eta, stiffening);
  Vec out(n, 0), p(n, 0);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) p[i] += M[i + n * j] * u[j];
  for (int k = 0; k < n - 6; ++k) {
    const auto dM = d_eta(eta, k, [&](const Vec& e) { return mass(b, e, stiffening); });
    Real quad = 0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        out[i] += dM[i + n * j] * u[6 + k] * u[j];
        quad += u[i] * dM[i + n * j] * u[j];
      }
    out[6 + k] -= quad / 2;
  }
  const Vec3 om{u[0], u[1], u[2]}, vel{u[3], u[4], u[5]}, pw{p[0], p[1], p[2]}, pv{p[3], p[4], p[5]};
  const Vec3 a = cross(om, pw), c = cross(vel, pv), d = cross(om, pv);
  for (int i = 0; i < 3; ++i) {
    out[i] += a[i] + c[i];
    out[3 + i] += d[i];
  }
  return out;
}

/// h (3) and S (9, column-major) of rho = (x - s c, v, w), untruncated.
Vec moments_full(const Body& b, const Vec& eta, Real s) {
  Vec out(12, 0);
  const Vec zero(eta.size(), 0);
  for (int i = 0; i < 12; ++i) {
    out[i] = over_body(b, [&](int q) {
      const Vec3 r{b.x(q) - s * b.c(eta, zero, q)[0], b.v(eta, q), b.w(eta, q)};
      return i < 3 ? r[i] : r[(i - 3) % 3] * r[(i - 3) / 3];
    });
  }
  return out;
}

/// (h, S) to second order in eta: the coefficients of e^0..e^2 of the degree-4 polynomial
/// f(e) = moments_full(e eta), from f at e = 0, +-1, +-2.
Vec moments(const Body& b, const Vec& eta, bool stiffening) {
  auto at = [&](Real e) {
    Vec x = eta;
    for (auto& v : x) v *= e;
    return moments_full(b, x, stiffening ? 1 : 0);
  };
  const Vec f0 = at(0), f1 = at(1), fm1 = at(-1), f2 = at(2), fm2 = at(-2);
  Vec out(12);
  for (int i = 0; i < 12; ++i) {
    const Real a1 = (8 * (f1[i] - fm1[i]) - (f2[i] - fm2[i])) / 12;   // e^1
    const Real a2 = (16 * (f1[i] + fm1[i]) - (f2[i] + fm2[i]) - 30 * f0[i]) / 24;   // e^2
    out[i] = f0[i] + a1 + a2;
  }
  if (stiffening) {   // the foreshortening's additions alone
    const Vec plain = moments(b, eta, false);
    for (int i = 0; i < 12; ++i) out[i] -= plain[i];
  }
  return out;
}

/// (r, theta) of the tip.
Vec tip(const Body& b, const Vec& eta, Real k) {
  const Vec zero(eta.size(), 0);
  const int t = kNodes;
  return {b.p.L - k * b.c(eta, zero, t)[0], b.v(eta, t), b.w(eta, t), b.v(eta, t, 1), b.w(eta, t, 1), b.tau(eta, t)};
}

static_assert(gen::kMaxSpatialModes <= kBeamModes && gen::kMaxSpatialModesW <= kBeamModes,
              "beam_lambda's guesses cover the catalogue");

/// A body's mass, bias and moments kernels (k->mass, ...; with stiffening k->stiffening_mass, ...
/// where the kernel has them) at (eta, u) against the reference of the body b.
template <class Kernel, class Params>
void check_blocks(const Kernel* k, const Params& params, const Body& b, const std::vector<double>& eta,
                  const std::vector<double>& u, const std::string& at) {
  const int n = k->n, m = n - 6;
  const Vec eta_l(eta.begin(), eta.end()), u_l(u.begin(), u.end());
  for (bool stiff : {false, true}) {
    if (stiff && !k->stiffening_mass) continue;
    const std::string w = at + (stiff ? "stiffening_" : "");
    // added, not written: each output starts at 1 and the 1 is taken off
    std::vector<double> M(n * n, 1.0), bb(n, 1.0), h(3, 1.0), S(9, 1.0), dh(3 * m, 1.0), dS(9 * m, 1.0);
    (stiff ? k->stiffening_mass : k->mass)(params, eta.data(), M.data());
    (stiff ? k->stiffening_bias : k->bias)(params, eta.data(), u.data(), bb.data());
    (stiff ? k->stiffening_moments : k->moments)(params, eta.data(), h.data(), S.data(), dh.data(), dS.data());
    expect_near(w + "mass", M.data(), mass(b, eta_l, stiff), 1.0);
    expect_near(w + "bias", bb.data(), bias(b, eta_l, u_l, stiff), 1.0);
    const Vec hS = moments(b, eta_l, stiff);
    expect_near(w + "h", h.data(), Vec(hS.begin(), hS.begin() + 3), 1.0);
    expect_near(w + "S", S.data(), Vec(hS.begin() + 3, hS.end()), 1.0);
    std::vector<Real> dh_ref, dS_ref;
    for (int q = 0; q < m; ++q) {
      const Vec d = d_eta(eta_l, q, [&](const Vec& e) { return moments(b, e, stiff); });
      dh_ref.insert(dh_ref.end(), d.begin(), d.begin() + 3);
      dS_ref.insert(dS_ref.end(), d.begin() + 3, d.end());
    }
    expect_near(w + "dh", dh.data(), dh_ref, 1.0);
    expect_near(w + "dS", dS.data(), dS_ref, 1.0);
  }
}

class SpatialKernels : public ::testing::TestWithParam<Shape> {};

// Every (nv, nw, nt) up to the catalogue's largest counts but the rigid set, each once, found by
// find_spatial_unit_kernel as listed; none past them.
TEST(SpatialKernelCatalogue, HoldsTheShapeSetsAndNoOthers) {
  const int Nv = gen::kMaxSpatialModes, Nw = gen::kMaxSpatialModesW, Nt = gen::kMaxSpatialTorsionModes;
  EXPECT_EQ(static_cast<int>(gen::spatial_unit_kernels().size), (Nv + 1) * (Nw + 1) * (Nt + 1) - 1);
  for (int nv = 0; nv <= Nv + 1; ++nv)
    for (int nw = 0; nw <= Nw + 1; ++nw)
      for (int nt = 0; nt <= Nt + 1; ++nt) {
        const gen::SpatialUnitKernel* k = gen::find_spatial_unit_kernel(nv, nw, nt);
        const bool held = nv <= Nv && nw <= Nw && nt <= Nt && nv + nw + nt > 0;
        ASSERT_EQ(k != nullptr, held) << nv << nw << nt;
        if (!k) continue;
        EXPECT_EQ(std::count(gen::spatial_unit_kernels().begin(), gen::spatial_unit_kernels().end(), k), 1);
        EXPECT_EQ(k->nv, nv);
        EXPECT_EQ(k->nw, nw);
        EXPECT_EQ(k->nt, nt);
        EXPECT_EQ(k->n, 6 + nv + nw + nt);
        EXPECT_EQ(k->stiffening_mass == nullptr, nv + nw == 0);
      }
}

TEST_P(SpatialKernels, AgainstQuadrature) {
  const Shape s = GetParam();
  const gen::SpatialUnitKernel* k = gen::find_spatial_unit_kernel(s.nv, s.nw, s.nt);
  ASSERT_NE(k, nullptr);
  std::mt19937 rng(1000 * s.nv + 100 * s.nw + 10 * s.nt);
  std::uniform_real_distribution<double> pos(0.5, 2.0), sym(-1.0, 1.0);
  const int n = k->n, m = n - 6;
  g_worst = 0;
  for (int trial = 0; trial < 3; ++trial) {
    gen::SpatialUnitParams p;
    p.m = pos(rng), p.L = pos(rng), p.EI = pos(rng), p.EI_w = pos(rng), p.GJ = pos(rng), p.iota = pos(rng);
    p.m_tip = trial == 0 ? 0.0 : pos(rng);   // the first trial without a tip mass
    const Body b(p, s.nv, s.nw, s.nt);
    std::vector<double> eta(m), etad(m), u(n);
    for (auto& x : eta) x = 0.3 * sym(rng);
    for (auto& x : etad) x = sym(rng);
    for (auto& x : u) x = sym(rng);
    const Vec eta_l(eta.begin(), eta.end()), etad_l(etad.begin(), etad.end()), u_l(u.begin(), u.end());
    const std::string at = "(" + std::to_string(s.nv) + "," + std::to_string(s.nw) + "," + std::to_string(s.nt) +
                           ") trial " + std::to_string(trial) + " ";
    check_blocks(k, b.p, b, eta, u, at);
    std::vector<double> K(m, 7.0);   // written
    k->stiffness(b.p, K.data());
    std::vector<Real> K_ref;
    for (int q = 0; q < m; ++q) {
      Real integral = 0;
      for (int i = 0; i < kNodes; ++i) {
        const Real f = q < s.nv + s.nw ? b.phi_t[q < s.nv ? q : q - s.nv][2][i] : b.psi_t[q - s.nv - s.nw][1][i];
        integral += rule().w[i] * f * f;
      }
      const Real L = b.p.L;
      K_ref.push_back(q < s.nv          ? b.p.EI * integral / (L * L * L)
                      : q < s.nv + s.nw ? b.p.EI_w * integral / (L * L * L)
                                        : b.p.GJ * integral / L);
    }
    expect_near(at + "stiffness", K.data(), K_ref);
    for (double flag : {0.0, 1.0}) {
      std::vector<double> r(3, 7.0), J(3 * m, 7.0), rdd(3, 7.0), th(3, 7.0), dth(3 * m, 7.0);   // written
      k->tip(b.p, flag, eta.data(), etad.data(), r.data(), J.data(), rdd.data(), th.data(), dth.data());
      const Vec ref = tip(b, eta_l, flag);
      std::vector<Real> J_ref, dth_ref, rdd_ref(3);
      for (int q = 0; q < m; ++q) {
        const Vec d = d_eta(eta_l, q, [&](const Vec& e) { return tip(b, e, flag); });
        J_ref.insert(J_ref.end(), d.begin(), d.begin() + 3);
        dth_ref.insert(dth_ref.end(), d.begin() + 3, d.end());
      }
      Vec ep = eta_l, em = eta_l;   // d^2 r (eta', eta'): second difference along eta' (r quadratic)
      for (int q = 0; q < m; ++q) {
        ep[q] += etad_l[q];
        em[q] -= etad_l[q];
      }
      const Vec rp = tip(b, ep, flag), rm = tip(b, em, flag);
      for (int i = 0; i < 3; ++i) rdd_ref[i] = rp[i] - 2 * ref[i] + rm[i];
      const std::string w = at + "tip k=" + std::to_string(int(flag)) + " ";
      expect_near(w + "r", r.data(), Vec(ref.begin(), ref.begin() + 3));
      expect_near(w + "theta", th.data(), Vec(ref.begin() + 3, ref.end()));
      expect_near(w + "J", J.data(), J_ref);
      expect_near(w + "dtheta", dth.data(), dth_ref);
      expect_near(w + "rdd", rdd.data(), rdd_ref);
    }
  }
  std::printf("(%d, %d, %d): largest error %.2g of the output's scale (bound %.0e)\n", s.nv, s.nw, s.nt, g_worst, kTol);
}

// SPATIAL.md S7: a uniform cantilever spinning at Omega about z (normal to it), one mode: the
// velocity terms' stiffness d b_eta / d eta at eta = eta' = 0 over the modal mass is, with
// stiffening, 1.1933 Omega^2 out of the plane (flap, w) and 0.1933 Omega^2 in it (lag, v), without
// it 0 and -1 (Southwell, to S7's four decimals).
double southwell(int nv, int nw, bool stiffening) {
  const gen::SpatialUnitKernel* k = gen::find_spatial_unit_kernel(nv, nw, 0);
  gen::SpatialUnitParams p;
  p.m = 3.0, p.L = 2.5, p.EI = 1.0, p.EI_w = 1.0;
  const double Omega = 0.7, eta = 1.0;   // b_eta is linear in eta at eta' = 0
  std::vector<double> M(49, 0.0), b(7, 0.0), u{0, 0, Omega, 0, 0, 0, 0};
  k->mass(p, &eta, M.data());
  k->bias(p, &eta, u.data(), b.data());
  if (stiffening) k->stiffening_bias(p, &eta, u.data(), b.data());
  return b[6] / eta / (M[6 + 7 * 6] * Omega * Omega);
}

TEST(SpatialUnitPhysics, SouthwellSpinningCantilever) {
  EXPECT_NEAR(southwell(0, 1, true), 1.1933, 5e-5);
  EXPECT_NEAR(southwell(1, 0, true), 0.1933, 5e-5);
  EXPECT_NEAR(southwell(0, 1, false), 0.0, 1e-14);
  EXPECT_NEAR(southwell(1, 0, false), -1.0, 1e-14);
}

// SPATIAL.md S7: uniform clamped-free twist, omega = (pi / 2L) sqrt(GJ / iota): K / M of the one twist mode.
TEST(SpatialUnitPhysics, TwistFrequency) {
  const gen::SpatialUnitKernel* k = gen::find_spatial_unit_kernel(0, 0, 1);
  gen::SpatialUnitParams p;
  p.m = 3.0, p.L = 2.5, p.GJ = 1.7, p.iota = 0.4, p.m_tip = 0.9;   // twist moves no mass
  const double eta = 0.2, pi = std::acos(-1.0);
  std::vector<double> M(49, 0.0), K(1);
  k->mass(p, &eta, M.data());
  k->stiffness(p, K.data());
  const double expected = std::pow(pi / (2 * p.L), 2) * p.GJ / p.iota;
  EXPECT_NEAR(K[0] / M[6 + 7 * 6], expected, 1e-14 * expected);
}

INSTANTIATE_TEST_SUITE_P(Catalogue, SpatialKernels, ::testing::ValuesIn(shapes(gen::spatial_unit_kernels())),
                         [](const ::testing::TestParamInfo<Shape>& i) {
                           return "v" + std::to_string(i.param.nv) + "_w" + std::to_string(i.param.nw) + "_t" +
                                  std::to_string(i.param.nt);
                         });

// ----- the flexible platform (SPATIAL.md S2) ---------------------------------------------------
// Its body is the same reference Body with the free-free shapes, x = L (xi - 1/2), no tip mass and no
// twist; its runtime point of index kNodes at xi_s = s/L + 1/2.

/// The platform's point at x = s (the Body's point): r = (s - k c(s), v, w), theta = (v', w', 0) and,
/// from the beam's own derivatives in x, r_s = (1 - k (v'^2 + w'^2) / 2, v', w'),
/// r_ss = (-k (v' v'' + w' w''), v'', w''), theta_s = (v'', w'', 0), theta_ss = (v''', w''', 0).
Vec platform_point(const Body& b, const Vec& eta, Real k) {
  const int t = kNodes;
  const Vec zero(eta.size(), 0);
  Real d[4][2];   // d[o] = (v, w) differentiated o times in x
  for (int o = 0; o < 4; ++o) d[o][0] = b.v(eta, t, o), d[o][1] = b.w(eta, t, o);
  return {b.x(t) - k * b.c(eta, zero, t)[0],
          d[0][0],
          d[0][1],
          d[1][0],
          d[1][1],
          0,
          1 - k * (d[1][0] * d[1][0] + d[1][1] * d[1][1]) / 2,
          d[1][0],
          d[1][1],
          -k * (d[1][0] * d[2][0] + d[1][1] * d[2][1]),
          d[2][0],
          d[2][1],
          d[2][0],
          d[2][1],
          0,
          d[3][0],
          d[3][1],
          0};
}

struct PlatformShape {
  int nv, nw;
};
std::vector<PlatformShape> platform_catalogue() {
  std::vector<PlatformShape> out;
  for (const gen::SpatialPlatformKernel* k : gen::spatial_platform_kernels()) out.push_back({k->nv, k->nw});
  return out;
}
static_assert(gen::kMaxSpatialPlatformModes <= kBeamModes && gen::kMaxSpatialPlatformModesW <= kBeamModes,
              "beam_lambda's guesses cover the platform catalogue");

TEST(SpatialPlatformKernelCatalogue, HoldsTheShapeSetsAndNoOthers) {
  const int Nv = gen::kMaxSpatialPlatformModes, Nw = gen::kMaxSpatialPlatformModesW;
  EXPECT_EQ(static_cast<int>(gen::spatial_platform_kernels().size), (Nv + 1) * (Nw + 1) - 1);
  for (int nv = 0; nv <= Nv + 1; ++nv)
    for (int nw = 0; nw <= Nw + 1; ++nw) {
      const gen::SpatialPlatformKernel* k = gen::find_spatial_platform_kernel(nv, nw);
      ASSERT_EQ(k != nullptr, nv <= Nv && nw <= Nw && nv + nw > 0) << nv << nw;
      if (!k) continue;
      EXPECT_EQ(std::count(gen::spatial_platform_kernels().begin(), gen::spatial_platform_kernels().end(), k), 1);
      EXPECT_EQ(k->nv, nv);
      EXPECT_EQ(k->nw, nw);
      EXPECT_EQ(k->n, 6 + nv + nw);
    }
}

class SpatialPlatformKernels : public ::testing::TestWithParam<PlatformShape> {};

TEST_P(SpatialPlatformKernels, AgainstQuadrature) {
  const PlatformShape s = GetParam();
  const gen::SpatialPlatformKernel* k = gen::find_spatial_platform_kernel(s.nv, s.nw);
  ASSERT_NE(k, nullptr);
  std::mt19937 rng(1000 * s.nv + 100 * s.nw + 7);
  std::uniform_real_distribution<double> pos(0.5, 2.0), sym(-1.0, 1.0);
  const int n = k->n, m = n - 6;
  g_worst = 0;
  for (int trial = 0; trial < 3; ++trial) {
    gen::SpatialPlatformParams pp;
    pp.m = pos(rng), pp.L = pos(rng), pp.EI = pos(rng), pp.EI_w = pos(rng);
    gen::SpatialUnitParams p;
    p.m = pp.m, p.L = pp.L, p.EI = pp.EI, p.EI_w = pp.EI_w;
    // the point at the ends and inside
    const double s_at = trial == 0 ? pp.L / 2 : trial == 1 ? -pp.L / 2 : 0.5 * pp.L * sym(rng);
    const Body b(p, s.nv, s.nw, 0, true, Real(s_at) / pp.L + 0.5L);
    std::vector<double> eta(m), etad(m), u(n);
    for (auto& x : eta) x = 0.3 * sym(rng);
    for (auto& x : etad) x = sym(rng);
    for (auto& x : u) x = sym(rng);
    const Vec eta_l(eta.begin(), eta.end()), etad_l(etad.begin(), etad.end());
    const std::string at =
        "(" + std::to_string(s.nv) + "," + std::to_string(s.nw) + ") trial " + std::to_string(trial) + " ";
    check_blocks(k, pp, b, eta, u, at);
    std::vector<double> K(m, 7.0);   // written
    k->stiffness(pp, K.data());
    std::vector<Real> K_ref;
    for (int q = 0; q < m; ++q) {
      Real integral = 0;
      for (int i = 0; i < kNodes; ++i) integral += rule().w[i] * std::pow(b.phi_t[q < s.nv ? q : q - s.nv][2][i], 2);
      K_ref.push_back((q < s.nv ? p.EI : p.EI_w) * integral / std::pow(Real(p.L), 3));
    }
    expect_near(at + "stiffness", K.data(), K_ref);
    for (double flag : {0.0, 1.0}) {
      // written: each starts at 7
      std::vector<double> r(3, 7), J(3 * m, 7), rdd(3, 7), th(3, 7), dth(3 * m, 7), rs(3, 7), rss(3, 7), Js(3 * m, 7),
          ths(3, 7), thss(3, 7), dths(3 * m, 7);
      k->point(pp, flag, s_at, eta.data(), etad.data(), r.data(), J.data(), rdd.data(), th.data(), dth.data(),
               rs.data(), rss.data(), Js.data(), ths.data(), thss.data(), dths.data());
      const Vec ref = platform_point(b, eta_l, flag);
      auto part = [](const Vec& v, int at3) { return Vec(v.begin() + 3 * at3, v.begin() + 3 * at3 + 3); };
      // J, dtheta, J_s, dtheta_s: central differences in eta (r and r_s quadratic in eta, the angles linear)
      std::vector<Real> J_ref, dth_ref, Js_ref, dths_ref, rdd_ref(3);
      for (int q = 0; q < m; ++q) {
        const Vec d = d_eta(eta_l, q, [&](const Vec& e) { return platform_point(b, e, flag); });
        for (auto [out, at3] : {std::pair{&J_ref, 0}, {&dth_ref, 1}, {&Js_ref, 2}, {&dths_ref, 4}})
          out->insert(out->end(), d.begin() + 3 * at3, d.begin() + 3 * at3 + 3);
      }
      Vec ep = eta_l, em = eta_l;   // d^2 r (eta', eta'): second difference along eta'
      for (int q = 0; q < m; ++q) {
        ep[q] += etad_l[q];
        em[q] -= etad_l[q];
      }
      const Vec rp = platform_point(b, ep, flag), rm = platform_point(b, em, flag);
      for (int i = 0; i < 3; ++i) rdd_ref[i] = rp[i] - 2 * ref[i] + rm[i];
      const std::string w = at + "point k=" + std::to_string(int(flag)) + " ";
      // an o-th derivative in x of the shapes at s sums the closed form's terms of size (lambda / L)^o
      // (times the amplitudes, twice for c's products): at a free end, where the second and third
      // derivatives vanish, their round-off, not the value, is the output's scale
      const Real amp =
          1 + std::accumulate(eta_l.begin(), eta_l.end(), Real(0), [](Real a, Real e) { return a + std::fabs(e); });
      auto terms = [&](int o) { return amp * amp * std::pow(b.lam_max / p.L, o); };
      expect_near(w + "r", r.data(), part(ref, 0));
      expect_near(w + "theta", th.data(), part(ref, 1));
      expect_near(w + "r_s", rs.data(), part(ref, 2), 0, terms(1));
      expect_near(w + "r_ss", rss.data(), part(ref, 3), 0, terms(3));
      expect_near(w + "theta_s", ths.data(), part(ref, 4), 0, terms(2));
      expect_near(w + "theta_ss", thss.data(), part(ref, 5), 0, terms(3));
      expect_near(w + "J", J.data(), J_ref);
      expect_near(w + "dtheta", dth.data(), dth_ref);
      expect_near(w + "J_s", Js.data(), Js_ref, 0, terms(2));
      expect_near(w + "dtheta_s", dths.data(), dths_ref, 0, terms(2));
      expect_near(w + "rdd", rdd.data(), rdd_ref);
    }
  }
  std::printf("platform (%d, %d): largest error %.2g of the output's scale (bound %.0e)\n", s.nv, s.nw, g_worst, kTol);
}

// SPATIAL.md S2 and S7's free-free check at the kernels: the elastic modes carry no momentum (M's
// rigid-elastic block vanishes at eta = 0: int phi = int x phi = 0) and are orthogonal (M_eta,eta
// diagonal), so the free platform's bending frequencies are sqrt(K_jj / M_jj) = (lambda_j / L)^2
// sqrt(EI L / m) along y_1 and the same with EI_w along z_1, lambda_j L the free-free roots
// 4.73004074, 7.85320462, ... (MODEL.md §1, refined by Newton in Mode).
TEST(SpatialPlatformPhysics, FreeFreeFrequenciesInBothPlanes) {
  const int nv = gen::kMaxSpatialPlatformModes, nw = gen::kMaxSpatialPlatformModesW, n = 6 + nv + nw;
  const gen::SpatialPlatformKernel* k = gen::find_spatial_platform_kernel(nv, nw);
  ASSERT_NE(k, nullptr);
  gen::SpatialPlatformParams p;
  p.m = 1.2e4, p.L = 120.0, p.EI = 3.0e9, p.EI_w = 7.5e8;   // EI_w a quarter of EI: the planes apart
  std::vector<double> M(n * n, 0.0), K(nv + nw), eta(nv + nw, 0.0);
  k->mass(p, eta.data(), M.data());
  k->stiffness(p, K.data());
  for (int j = 6; j < n; ++j)   // in the entries' own scale sqrt(M_ii M_jj) (a line mass has M_00 = 0)
    for (int i = 0; i < n; ++i)
      if (i != j)
        EXPECT_LE(std::fabs(M[i + n * j]), 1e-14 * std::sqrt(M[i * (n + 1)] * M[j * (n + 1)]))
            << "M(" << i << ", " << j << ")";
  for (int j = 0; j < nv + nw; ++j) {
    const bool w = j >= nv;
    const Real lam = Mode(w ? j - nv + 1 : j + 1, true).lam;
    const double expected = double(lam * lam / (p.L * p.L)) * std::sqrt((w ? p.EI_w : p.EI) * p.L / p.m);
    const double omega = std::sqrt(K[j] / M[(6 + j) * (n + 1)]);
    EXPECT_NEAR(omega, expected, 1e-14 * expected) << (w ? "w" : "v") << " mode " << (w ? j - nv + 1 : j + 1);
    std::printf("%s mode %d: omega %.15g rad/s, closed form %.15g\n", w ? "w" : "v", w ? j - nv + 1 : j + 1, omega,
                expected);
  }
}

// SPATIAL.md's planar case at the kernels: with no w modes and motion in the x_1-y_1 plane at
// psi = 0 (F_1 the inertial frame), the spatial platform's T = u^T M u / 2 (u = (0, 0, psi', D',
// 0, delta')) and V_e are the planar platform kernel's (codegen/bodies.py, derived apart:
// T = m |D'|^2 / 2 + D'.p_rel + T_int), and its point at s is the planar mobile base's attachment
// (codegen/attach.py): ploc = (r_0, r_1), theta_rel = theta_0, dploc/ddelta = J, B's d_x column
// = (r_s, theta_s), and gamma = d^2 (g, theta) (y', y') over y = (psi, delta, s) from the point's
// derivatives, with and without the foreshortening.
TEST(SpatialPlatformPlanar, IsThePlanarPlatformInItsPlane) {
  std::mt19937 rng(2025);
  g_worst = 0;
  std::uniform_real_distribution<double> pos(0.5, 2.0), sym(-1.0, 1.0);
  for (int nv = 1; nv <= std::min(gen::kMaxSpatialPlatformModes, gen::kMaxModes); ++nv) {
    const gen::SpatialPlatformKernel* k = gen::find_spatial_platform_kernel(nv, 0);
    const gen::BodyKernel* planar = gen::find_body_kernel(gen::BodyKind::Platform, nv, 0, false, false);
    const gen::StiffeningKernel* planar_c = gen::find_stiffening_kernel(gen::BodyKind::Platform, nv, 0, false, false);
    const gen::AttachKernel* attach = gen::find_attach_kernel(gen::BodyKind::Platform, nv, 0, false, false);
    ASSERT_TRUE(k && planar && planar_c && attach) << nv;
    const int n = k->n, np = planar->n;   // 6 + nv and 3 + nv
    for (int trial = 0; trial < 4; ++trial) {
      const bool stiff = trial % 2;
      gen::SpatialPlatformParams p;
      p.m = pos(rng), p.L = pos(rng), p.EI = pos(rng), p.EI_w = pos(rng);
      gen::BodyParams bp;
      bp.slewing.m = p.m, bp.slewing.L = p.L, bp.slewing.EI = p.EI, bp.slewing.stiffening = stiff;
      std::vector<double> eta(nv), etad(nv), D(2);
      for (auto& x : eta) x = 0.3 * sym(rng);
      for (auto& x : etad) x = sym(rng);
      for (auto& x : D) x = sym(rng);
      const double psid = sym(rng), s = 0.5 * p.L * sym(rng), sd = sym(rng);
      const std::string at = "nv " + std::to_string(nv) + (stiff ? " stiffened" : "") + " ";
      // the energies
      std::vector<double> M(n * n, 0.0), u(n, 0.0), K(nv);
      u[2] = psid, u[3] = D[0], u[4] = D[1];
      std::copy(etad.begin(), etad.end(), u.begin() + 6);
      k->mass(p, eta.data(), M.data());
      if (stiff) k->stiffening_mass(p, eta.data(), M.data());
      k->stiffness(p, K.data());
      Real T = 0, Ve = 0;
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) T += Real(u[i]) * M[i + n * j] * u[j] / 2;
      for (int j = 0; j < nv; ++j) Ve += Real(K[j]) * eta[j] * eta[j] / 2;
      std::vector<double> z(np - 2, 0.0), zd(np - 2, 0.0);   // (psi, delta), psi = 0
      std::copy(eta.begin(), eta.end(), z.begin() + 1);
      zd[0] = psid;
      std::copy(etad.begin(), etad.end(), zd.begin() + 1);
      const double cs[2] = {1.0, 0.0};
      gen::BodyEnergy e{};
      planar->energy(bp, nullptr, z.data(), cs, zd.data(), &e);
      if (stiff) planar_c->energy(bp, nullptr, z.data(), cs, zd.data(), &e);
      const Real T_planar =
          Real(e.m) * (D[0] * D[0] + D[1] * D[1]) / 2 + D[0] * e.p_rel[0] + D[1] * e.p_rel[1] + e.T_int;
      expect_near(at + "T", std::vector<double>{double(T)}.data(), {T_planar});
      expect_near(at + "V_e", std::vector<double>{double(Ve)}.data(), {Real(e.V_e)});
      // the point at s against the mobile base's attachment
      std::vector<double> r(3), J(3 * nv), rdd(3), th(3), dth(3 * nv), rs(3), rss(3), Js(3 * nv), ths(3), thss(3),
          dths(3 * nv);
      k->point(p, stiff, s, eta.data(), etad.data(), r.data(), J.data(), rdd.data(), th.data(), dth.data(), rs.data(),
               rss.data(), Js.data(), ths.data(), thss.data(), dths.data());
      const double jq[3] = {s, 0.0, 0.0}, jqd[3] = {sd, 0.0, 0.0};
      gen::Attachment a{};
      attach->attach(bp, z.data(), cs, zd.data(), jq, jqd, &a);
      if (stiff) planar_c->attach(bp, z.data(), cs, zd.data(), jq, jqd, &a);
      expect_near(at + "ploc", a.ploc, {Real(r[0]), Real(r[1])});
      expect_near(at + "theta_rel", &a.theta_rel, {Real(th[0])});
      std::vector<Real> RC, B0{Real(rs[0]), Real(rs[1]), Real(ths[0])}, RC_ref;
      for (int j = 0; j < nv; ++j)
        for (int i = 0; i < 3; ++i) {
          RC.push_back(a.RC[i + 3 * (3 + j)]);
          RC_ref.push_back(i < 2 ? J[i + 3 * j] : dth[3 * j]);
        }
      expect_near(at + "RC", std::vector<double>(RC.begin(), RC.end()).data(), RC_ref);
      expect_near(at + "B's d_x column", a.B, B0);
      // gamma at psi = 0: g = R(psi) ploc: -ploc psi'^2 + 2 psi' [-pd_y, pd_x] + pdd,
      // pd = J delta' + r_s s', pdd = rdd + 2 J_s delta' s' + r_ss s'^2; theta: 2 dtheta_s delta' s' + theta_ss s'^2
      Real pd[3] = {rs[0] * sd, rs[1] * sd, ths[0] * sd},
           pdd[3] = {rdd[0] + rss[0] * sd * sd, rdd[1] + rss[1] * sd * sd, thss[0] * sd * sd};
      for (int j = 0; j < nv; ++j)
        for (int i = 0; i < 3; ++i) {
          pd[i] += (i < 2 ? J[i + 3 * j] : dth[3 * j]) * etad[j];
          pdd[i] += 2 * (i < 2 ? Js[i + 3 * j] : dths[3 * j]) * etad[j] * sd;
        }
      const std::vector<Real> gamma{-r[0] * psid * psid - 2 * psid * pd[1] + pdd[0],
                                    -r[1] * psid * psid + 2 * psid * pd[0] + pdd[1], pdd[2]};
      expect_near(at + "gamma", a.gamma, gamma);
    }
  }
  std::printf("against the planar platform: largest error %.2g of the output's scale (bound %.0e)\n", g_worst, kTol);
}

INSTANTIATE_TEST_SUITE_P(Catalogue, SpatialPlatformKernels, ::testing::ValuesIn(platform_catalogue()),
                         [](const ::testing::TestParamInfo<PlatformShape>& i) {
                           return "v" + std::to_string(i.param.nv) + "_w" + std::to_string(i.param.nw);
                         });

}   // namespace
