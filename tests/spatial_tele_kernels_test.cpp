// The generated telescopic spatial unit kernels (generated/include/flexsim/spatial_kernels.hpp,
// codegen/spatial_tele.py) against an independent long-double evaluation of the same body
// (SPATIAL.md S3, S4; MODEL.md §1): the slewing material at fixed x on [0, L_s], the deployable at
// x = l - L_d + sigma, each segment's Gauss-Legendre rule on its own interval of xi = x/l (kNodes
// points, the nodes moving with l), the clamped-free shapes refined by Newton, the material rates
// d/dt of phi(x/l) at a fixed material point.  Derivatives along z = (l, eta) are exact: every
// quantity is computed in truncated Taylor series in one direction of z (Jet, to second order),
// the moving limits and nodes included.  M by polarization of T(u) (a quadratic form), the bias
// by the contract's Boltzmann-Hamel formula from M and dM/dz; K, the moments and the tip likewise.
// The foreshortening in x from the root: c(x_m) = 1/2 int_0^x_m (v_x^2 + w_x^2) dx' (a rule on [0, x_m]) and
// its rate at the material point x_m (x_m' = chi l'), 1/2 (v_x^2 + w_x^2)(x_m) x_m' + int_0^x_m (v_x v_x' + w_x w_x')
// dx', v_x' at a fixed x' (phi_j(x'/l) moving with l).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "flexsim/kernels.hpp"
#include "flexsim/spatial_kernels.hpp"
#include "spatial_quadrature.hpp"

namespace gen = flexsim::generated;
using namespace flexsim::spatial_quadrature;

namespace {

/// x(t) = v + d t + c t^2 truncated after t^2: a quantity along z0 + t dz.
struct Jet {
  Real v = 0, d = 0, c = 0;
  Jet(Real x = 0) : v(x) {}   // NOLINT: a constant
  Jet(Real a, Real b, Real e) : v(a), d(b), c(e) {}
};
Jet operator+(Jet a, Jet b) { return {a.v + b.v, a.d + b.d, a.c + b.c}; }
Jet operator-(Jet a, Jet b) { return {a.v - b.v, a.d - b.d, a.c - b.c}; }
Jet operator-(Jet a) { return {-a.v, -a.d, -a.c}; }
Jet operator*(Jet a, Jet b) { return {a.v * b.v, a.v * b.d + a.d * b.v, a.v * b.c + a.d * b.d + a.c * b.v}; }
Jet operator/(Jet a, Jet b) {
  const Real v = a.v / b.v, d = (a.d - v * b.d) / b.v;
  return {v, d, (a.c - v * b.c - d * b.d) / b.v};
}
Jet& operator+=(Jet& a, Jet b) { return a = a + b; }
/// f(x) from f(x.v), f'(x.v), f''(x.v).
Jet apply(Jet x, Real f, Real f1, Real f2) { return {f, f1 * x.d, f1 * x.c + f2 * x.d * x.d / 2}; }
Jet cos(Jet x) { return apply(x, std::cos(x.v), -std::sin(x.v), -std::cos(x.v)); }
Jet sin(Jet x) { return apply(x, std::sin(x.v), std::cos(x.v), -std::sin(x.v)); }
Jet cosh(Jet x) { return apply(x, std::cosh(x.v), std::sinh(x.v), std::cosh(x.v)); }
Jet sinh(Jet x) { return apply(x, std::sinh(x.v), std::cosh(x.v), std::sinh(x.v)); }

using Vec = std::vector<Jet>;
using Vec3 = std::array<Jet, 3>;

/// Clamped-free mode j (1-based), 1 at xi = 1: its xi-derivative of order 0..2 at a Jet xi.
struct Mode {
  Real lam, sigma, norm = 1;
  explicit Mode(int j) {
    lam = beam_lambda(j, false);
    sigma = (std::cosh(lam) + std::cos(lam)) / (std::sinh(lam) + std::sin(lam));
    norm = d(Jet(1), 0).v;
  }
  Jet d(Jet xi, int order) const {
    const Jet a = xi * Jet(lam), ch = cosh(a), sh = sinh(a), c = cos(a), s = sin(a);
    const Jet v[] = {ch - c - Jet(sigma) * (sh - s), Jet(lam) * (sh + s - Jet(sigma) * (ch - c)),
                     Jet(lam * lam) * (ch + c - Jet(sigma) * (sh + s))};
    return v[order] / Jet(norm);
  }
};

/// The unit at z = (l, eta) (Jets: one direction of z): its material points and their fields.
struct Body {
  gen::SpatialTelescopicParams p;
  int nv, nw, nt, m;
  std::vector<Mode> modes;
  Body(const gen::SpatialTelescopicParams& params, int nv_, int nw_, int nt_)
      : p(params), nv(nv_), nw(nw_), nt(nt_), m(nv_ + nw_ + nt_) {
    for (int j = 1; j <= std::max(nv, nw); ++j) modes.emplace_back(j);
  }
  /// A material point: xi = x/l, the quadrature weight of dx, chi (deployable), the segment's
  /// densities; or the payload (dm = m_tip).
  struct Point {
    Jet xi, dx;
    int chi;
    Real rho, iota;
    bool payload = false;
    Jet dm(Real m_tip) const { return payload ? Jet(m_tip) : dx * Jet(rho); }
  };
  /// The quadrature points of both segments at length l and the payload (dx = 0, last).
  std::vector<Point> points(Jet l) const {
    std::vector<Point> out;
    for (int s = 0; s < 2; ++s) {
      const Jet lo = s == 0 ? Jet(0) : l - Jet(p.L_d), hi = s == 0 ? Jet(p.L_s) : l;   // in x
      for (int i = 0; i < kNodes; ++i) {
        const Jet x = lo + (hi - lo) * Jet(rule().x[i]);
        out.push_back(
            {x / l, (hi - lo) * Jet(rule().w[i]), s, s ? p.m_d / p.L_d : p.m_s / p.L_s, s ? p.iota_d : p.iota_s});
      }
    }
    out.push_back({Jet(1), Jet(0), 1, 0, 0, true});
    return out;
  }
  /// Bending (family 0: v, 1: w) or twist (2) at xi: sum_j f_j^(o)(xi) q_j.
  Jet field(int family, const Vec& q, Jet xi, int o) const {
    const int off[] = {0, nv, nv + nw}, len[] = {nv, nw, nt};
    Jet s = 0;
    for (int j = 0; j < len[family]; ++j) {
      Jet f;
      if (family < 2) {
        f = modes[j].d(xi, o);
      } else {
        const Real a = (2 * j + 1) * std::acos(Real(-1)) / 2;
        f = o == 0 ? sin(xi * Jet(a)) : Jet(a) * cos(xi * Jet(a));
      }
      s += f * q[off[family] + j];
    }
    return s;
  }
};

/// c and c' at the material point x_m = l xi (its rate chi l') for z' = (l', eta').
std::array<Jet, 2> foreshortening(const Body& b, Jet l, const Vec& eta, Jet lt, const Vec& etad, Jet x, int chi) {
  // v_x, w_x at x' and their rates at fixed x': d/dt phi(x'/l) / l = -phi'' x' l' / l^3 - phi' l' / l^2
  auto slopes = [&](Jet xp, int f) {
    const Jet xi = xp / l;
    const Jet value = b.field(f, eta, xi, 1) / l;
    const Jet rate = b.field(f, etad, xi, 1) / l - b.field(f, eta, xi, 2) * xp * lt / (l * l * l) -
                     b.field(f, eta, xi, 1) * lt / (l * l);
    return std::array<Jet, 2>{value, rate};
  };
  Jet c = 0, cd = 0;
  for (int i = 0; i < kNodes; ++i) {
    const Jet xp = x * Jet(rule().x[i]), dx = x * Jet(rule().w[i]);
    for (int f = 0; f < 2; ++f) {
      const auto [g, gd] = slopes(xp, f);
      c += dx * g * g / Jet(2);
      cd += dx * g * gd;
    }
  }
  for (int f = 0; f < 2; ++f) {
    const Jet g = slopes(x, f)[0];
    cd += g * g / Jet(2) * Jet(chi) * lt;
  }
  return {c, cd};
}

/// T (stiffening = false) or the foreshortening's T_c = - int (v + omega x x e_x + chi l' e_x) .
/// (omega x c e_x + c' e_x) dm, each segment's share times its flag (true), at z = (l, eta) for the
/// speeds u = (omega, v, l', eta').
/// c at every material point of points(l) and c' for z' = e_k (c' is linear in z'): once for T_c's
/// polarization.
struct Shortening {
  std::vector<Jet> c;
  std::vector<std::vector<Jet>> rate;
};
Shortening shortening(const Body& b, Jet l, const Vec& eta) {
  Shortening out;
  for (const auto& pt : b.points(l)) {
    out.rate.emplace_back();
    for (int k = 0; k <= b.m; ++k) {
      Vec etad(b.m, Jet(0));
      if (k) etad[k - 1] = 1;
      const auto [c, cd] = foreshortening(b, l, eta, Jet(k == 0 ? 1 : 0), etad, l * pt.xi, pt.chi);
      if (k == 0) out.c.push_back(c);
      out.rate.back().push_back(cd);
    }
  }
  return out;
}

Jet kinetic(const Body& b, Jet l, const Vec& eta, const std::vector<Real>& u, const Shortening* stiffening) {
  const Vec3 om{u[0], u[1], u[2]}, vel{u[3], u[4], u[5]};
  const Jet lt = u[6];
  const Vec etad(u.begin() + 7, u.end());
  Jet T = 0;
  int index = 0;
  for (const auto& pt : b.points(l)) {
    if (stiffening) {
      const Jet x = l * pt.xi, flag = pt.chi ? b.p.k_d : b.p.k_s, c = stiffening->c[index];
      Jet cd = 0;
      for (int k = 0; k <= b.m; ++k) cd += stiffening->rate[index][k] * Jet(u[6 + k]);
      ++index;
      const Vec3 rigid{vel[0] + Jet(pt.chi) * lt, vel[1] + om[2] * x, vel[2] - om[1] * x};
      const Vec3 shift{cd, om[2] * c, -om[1] * c};   // omega x c e_x + c' e_x
      T += -flag * pt.dm(b.p.m_tip) * dot(rigid, shift);
      continue;
    }
    // a fixed material point's xi = x/l moves at (chi l' - xi l') / l
    const Jet xid = (Jet(pt.chi) * lt - pt.xi * lt) / l;
    auto rate = [&](int f) { return b.field(f, etad, pt.xi, 0) + b.field(f, eta, pt.xi, 1) * xid; };
    const Vec3 r = cross(om, {l * pt.xi, b.field(0, eta, pt.xi, 0), b.field(1, eta, pt.xi, 0)});
    const Vec3 V{vel[0] + r[0] + Jet(pt.chi) * lt, vel[1] + r[1] + rate(0), vel[2] + r[2] + rate(1)};
    T += pt.dm(b.p.m_tip) * dot(V, V) / Jet(2);
    if (b.nt && !pt.payload) {   // only twisting material has rotary inertia (SPATIAL.md S3)
      const Jet w = om[0] + rate(2);
      T += pt.dx * Jet(pt.iota) * w * w / Jet(2);
    }
  }
  return T;
}

/// The direction of z: l, eta moving along dz (length m + 1), from z0.
struct Along {
  Jet l;
  Vec eta;
};
Along along(const std::vector<Real>& z0, const std::vector<Real>& dz) {
  Along a{Jet(z0[0], dz[0], 0), {}};
  for (size_t i = 1; i < z0.size(); ++i) a.eta.push_back(Jet(z0[i], dz[i], 0));
  return a;
}
std::vector<Real> unit(size_t n, size_t k) {
  std::vector<Real> e(n, 0);
  e[k] = 1;
  return e;
}

/// M by polarization (Jets along dz).
std::vector<Jet> mass(const Body& b, const Along& a, bool stiffening) {
  const int n = 7 + b.m;
  std::vector<Jet> M(n * n), Ti(n);
  const Shortening table = stiffening ? shortening(b, a.l, a.eta) : Shortening{};
  auto T = [&](int i, int j) {
    std::vector<Real> u(n, 0);
    u[i] += 1;
    u[j] += 1;
    return kinetic(b, a.l, a.eta, u, stiffening ? &table : nullptr);
  };
  for (int i = 0; i < n; ++i) Ti[i] = T(i, i) / Jet(4);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) M[i + n * j] = i == j ? Jet(2) * Ti[i] : T(i, j) - Ti[i] - Ti[j];
  return M;
}

/// The contract's b = (sum_k dM/dz_k z'_k) u + [omega x p_w + v x p_v; omega x p_v; -u^T dM/dz u / 2].
std::vector<Real> bias(const Body& b, const std::vector<Real>& z, const std::vector<Real>& u, bool stiffening) {
  const int n = 7 + b.m;
  std::vector<Real> out(n, 0), p(n, 0);
  for (int k = 0; k <= b.m; ++k) {
    const auto M = mass(b, along(z, unit(z.size(), k)), stiffening);
    Real quad = 0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        if (k == 0) p[i] += M[i + n * j].v * u[j];
        out[i] += M[i + n * j].d * u[6 + k] * u[j];
        quad += u[i] * M[i + n * j].d * u[j];
      }
    out[6 + k] -= quad / 2;
  }
  const Real a[] = {u[1] * p[2] - u[2] * p[1], u[2] * p[0] - u[0] * p[2], u[0] * p[1] - u[1] * p[0]};
  const Real c[] = {u[4] * p[5] - u[5] * p[4], u[5] * p[3] - u[3] * p[5], u[3] * p[4] - u[4] * p[3]};
  const Real d[] = {u[1] * p[5] - u[2] * p[4], u[2] * p[3] - u[0] * p[5], u[0] * p[4] - u[1] * p[3]};
  for (int i = 0; i < 3; ++i) {
    out[i] += a[i] + c[i];
    out[3 + i] += d[i];
  }
  return out;
}

/// V_e = 1/2 int (EI v''^2 + EI_w w''^2 + GJ tau'^2) dx with the segments' rigidities.
Jet elastic(const Body& b, const Along& a) {
  Jet V = 0;
  const Jet l2 = a.l * a.l;
  for (const auto& pt : b.points(a.l)) {
    if (pt.payload) continue;
    const bool d = pt.chi == 1;
    const Jet vxx = b.field(0, a.eta, pt.xi, 2) / l2, wxx = b.field(1, a.eta, pt.xi, 2) / l2,
              tx = b.field(2, a.eta, pt.xi, 1) / a.l;
    const Real EI = d ? b.p.EI_d : b.p.EI_s, EIw = d ? b.p.EI_w_d : b.p.EI_w_s, GJ = d ? b.p.GJ_d : b.p.GJ_s;
    V += pt.dx * (Jet(EI) * vxx * vxx + Jet(EIw) * wxx * wxx + Jet(GJ) * tx * tx) / Jet(2);
  }
  return V;
}

/// h (3) and S (9, column-major) of rho = (x, v, w); stiffening: the foreshortening's additions
/// h_x -= int c dm, S_xx -= 2 int x c dm (second order), each segment's share times its flag.
std::vector<Jet> moments(const Body& b, const Along& a, bool stiffening) {
  std::vector<Jet> out(12);
  for (const auto& pt : b.points(a.l)) {
    const Jet dm = pt.dm(b.p.m_tip);
    if (stiffening) {
      const Jet x = a.l * pt.xi, flag = pt.chi ? b.p.k_d : b.p.k_s;
      const Jet c = foreshortening(b, a.l, a.eta, 0, Vec(a.eta.size()), x, pt.chi)[0];
      out[0] += -flag * dm * c;
      out[3] += -flag * dm * Jet(2) * x * c;
      continue;
    }
    const Jet r[] = {a.l * pt.xi, b.field(0, a.eta, pt.xi, 0), b.field(1, a.eta, pt.xi, 0)};
    for (int i = 0; i < 12; ++i) out[i] += dm * (i < 3 ? r[i] : r[(i - 3) % 3] * r[(i - 3) / 3]);
  }
  return out;
}

/// (r, theta) of the tip: r = (l - k c(l), v(l), w(l)), c(l) = 1/2 int_0^l (v'^2 + w'^2) dx (quadrature).
std::vector<Jet> tip(const Body& b, const Along& a, Real k) {
  Jet c = 0;
  for (int i = 0; i < kNodes; ++i) {
    const Jet xi = Jet(rule().x[i]), dx = a.l * Jet(rule().w[i]);
    const Jet vx = b.field(0, a.eta, xi, 1) / a.l, wx = b.field(1, a.eta, xi, 1) / a.l;
    c += dx * (vx * vx + wx * wx) / Jet(2);
  }
  const Jet one(1);
  return {a.l - Jet(k) * c,
          b.field(0, a.eta, one, 0),
          b.field(1, a.eta, one, 0),
          b.field(0, a.eta, one, 1) / a.l,
          b.field(1, a.eta, one, 1) / a.l,
          b.field(2, a.eta, one, 0)};
}

template <class F>
std::vector<Real> values(const std::vector<Jet>& x, F f) {
  std::vector<Real> out;
  for (const Jet& j : x) out.push_back(f(j));
  return out;
}
Real value(const Jet& j) { return j.v; }
Real slope(const Jet& j) { return j.d; }

static_assert(gen::kMaxSpatialTeleModes <= kBeamModes && gen::kMaxSpatialTeleModesW <= kBeamModes,
              "beam_lambda's guesses cover the catalogue");

// Every (nv, nw, nt) up to the catalogue's largest counts but the rigid set, each once; none past them.
TEST(SpatialTeleKernelCatalogue, HoldsTheShapeSetsAndNoOthers) {
  const int Nv = gen::kMaxSpatialTeleModes, Nw = gen::kMaxSpatialTeleModesW, Nt = gen::kMaxSpatialTeleTorsionModes;
  EXPECT_EQ(static_cast<int>(gen::spatial_telescopic_kernels().size), (Nv + 1) * (Nw + 1) * (Nt + 1) - 1);
  for (int nv = 0; nv <= Nv + 1; ++nv)
    for (int nw = 0; nw <= Nw + 1; ++nw)
      for (int nt = 0; nt <= Nt + 1; ++nt) {
        const gen::SpatialTelescopicKernel* k = gen::find_spatial_telescopic_kernel(nv, nw, nt);
        ASSERT_EQ(k != nullptr, nv <= Nv && nw <= Nw && nt <= Nt && nv + nw + nt > 0) << nv << nw << nt;
        if (!k) continue;
        EXPECT_EQ(k->n, 7 + nv + nw + nt);
        EXPECT_EQ(k->stiffening_mass == nullptr, nv + nw == 0);
        EXPECT_LE(k->n_integrals, gen::kMaxSpatialTeleIntegrals);
      }
}

class SpatialTeleKernels : public ::testing::TestWithParam<Shape> {};

TEST_P(SpatialTeleKernels, AgainstQuadrature) {
  const Shape s = GetParam();
  const gen::SpatialTelescopicKernel* k = gen::find_spatial_telescopic_kernel(s.nv, s.nw, s.nt);
  ASSERT_NE(k, nullptr);
  std::mt19937 rng(1000 * s.nv + 100 * s.nw + 10 * s.nt + 7);
  std::uniform_real_distribution<double> pos(0.5, 2.0), sym(-1.0, 1.0), frac(0.0, 1.0);
  const int n = k->n, m = n - 7;
  g_worst = 0;
  for (int trial = 0; trial < 3; ++trial) {
    gen::SpatialTelescopicParams p;
    p.m_s = pos(rng), p.L_s = pos(rng), p.EI_s = pos(rng), p.EI_w_s = pos(rng), p.GJ_s = pos(rng), p.iota_s = pos(rng);
    p.m_d = pos(rng), p.L_d = pos(rng), p.EI_d = pos(rng), p.EI_w_d = pos(rng), p.GJ_d = pos(rng), p.iota_d = pos(rng);
    p.m_tip = trial == 0 ? 0.0 : pos(rng);
    p.k_s = 1, p.k_d = trial == 1 ? 0 : 1;   // the flags' shares apart in trial 1
    const Body b(p, s.nv, s.nw, s.nt);
    // max(L_s, L_d) <= l <= L_s + L_d (MODEL.md §1)
    const double lo = std::max(p.L_s, p.L_d), l = lo + frac(rng) * (p.L_s + p.L_d - lo);
    std::vector<double> z{l}, zd(m + 1), u(n), J(k->n_integrals, 7.0), dJ(k->n_integrals, 7.0);
    for (int i = 0; i < m; ++i) z.push_back(0.3 * sym(rng));
    for (auto& x : u) x = sym(rng);
    for (int i = 0; i <= m; ++i) zd[i] = u[6 + i];
    const std::vector<Real> zl(z.begin(), z.end()), ul(u.begin(), u.end()), zdl(zd.begin(), zd.end());
    const std::string at = "(" + std::to_string(s.nv) + "," + std::to_string(s.nw) + "," + std::to_string(s.nt) +
                           ") trial " + std::to_string(trial) + " ";
    k->integrals(p, l, J.data(), dJ.data());
    for (bool stiff : {false, true}) {
      if (stiff && !k->stiffening_mass) continue;
      const std::string w = at + (stiff ? "stiffening_" : "");
      // added, not written: each output starts at 1 and the 1 is taken off
      std::vector<double> M(n * n, 1.0), bb(n, 1.0), h(3, 1.0), S(9, 1.0), dh(3 * (m + 1), 1.0), dS(9 * (m + 1), 1.0);
      (stiff ? k->stiffening_mass : k->mass)(p, z.data(), J.data(), M.data());
      (stiff ? k->stiffening_bias : k->bias)(p, z.data(), J.data(), dJ.data(), u.data(), bb.data());
      (stiff ? k->stiffening_moments : k->moments)(p, z.data(), J.data(), dJ.data(), h.data(), S.data(), dh.data(),
                                                   dS.data());
      expect_near(w + "mass", M.data(), values(mass(b, along(zl, unit(m + 1, 0)), stiff), value), 1.0);
      expect_near(w + "bias", bb.data(), bias(b, zl, ul, stiff), 1.0);
      const auto hS = values(moments(b, along(zl, unit(m + 1, 0)), stiff), value);
      expect_near(w + "h", h.data(), {hS.begin(), hS.begin() + 3}, 1.0);
      expect_near(w + "S", S.data(), {hS.begin() + 3, hS.end()}, 1.0);
      std::vector<Real> dh_ref, dS_ref;
      for (int q = 0; q <= m; ++q) {
        const auto d = values(moments(b, along(zl, unit(m + 1, q)), stiff), slope);
        dh_ref.insert(dh_ref.end(), d.begin(), d.begin() + 3);
        dS_ref.insert(dS_ref.end(), d.begin() + 3, d.end());
      }
      expect_near(w + "dh", dh.data(), dh_ref, 1.0);
      expect_near(w + "dS", dS.data(), dS_ref, 1.0);
    }
    // K_ab = d^2 V/deta_a deta_b: the Jet's second coefficient along e_a + e_b, polarized
    std::vector<double> K(m * m, 7.0), dK(m * m, 7.0);
    k->stiffness(p, z.data(), J.data(), dJ.data(), K.data(), dK.data());
    std::vector<Real> K_ref(m * m), dK_ref(m * m);
    auto second = [&](int a, int c) {   // d^2 V along e_a + e_c: 2 x Jet.c
      std::vector<Real> dz(m + 1, 0);
      dz[1 + a] += 1;
      dz[1 + c] += 1;
      return 2 * elastic(b, along(zl, dz)).c;
    };
    for (int a = 0; a < m; ++a)
      for (int c = 0; c < m; ++c) {
        // V is quadratic in eta: along e_a + e_c, d^2 V = K_aa + K_cc + 2 K_ac (a != c), 4 K_aa (a = c)
        const Real Kac = a == c ? second(a, a) / 4 : (second(a, c) - second(a, a) / 4 - second(c, c) / 4) / 2;
        K_ref[a + m * c] = Kac;
        // dK/dl: V(l, eta) = eta^T K(l) eta / 2 at this eta = e_a + e_c, its l-slope by a Jet in l
        std::vector<Real> e(m + 1, 0);
        e[0] = zl[0];
        auto dV = [&](int i, int j) {
          std::vector<Real> at_eta = e;
          at_eta[1 + i] += 1;
          at_eta[1 + j] += 1;
          return elastic(b, along(at_eta, unit(m + 1, 0))).d;   // (e_i + e_j)^T dK (e_i + e_j) / 2
        };
        dK_ref[a + m * c] = a == c ? dV(a, a) / 2 : (dV(a, c) - dV(a, a) / 4 - dV(c, c) / 4);
      }
    expect_near(at + "K", K.data(), K_ref);
    expect_near(at + "dK", dK.data(), dK_ref);
    for (double flag : {0.0, 1.0}) {
      std::vector<double> r(3, 7.0), Jr(3 * (m + 1), 7.0), rdd(3, 7.0), th(3, 7.0), dth(3 * (m + 1), 7.0), thdd(3, 7.0);
      k->tip(p, flag, z.data(), zd.data(), r.data(), Jr.data(), rdd.data(), th.data(), dth.data(), thdd.data());
      const auto ref = values(tip(b, along(zl, zdl), flag), value);
      const auto dd = values(tip(b, along(zl, zdl), flag), [](const Jet& j) { return 2 * j.c; });
      std::vector<Real> Jr_ref, dth_ref;
      for (int q = 0; q <= m; ++q) {
        const auto d = values(tip(b, along(zl, unit(m + 1, q)), flag), slope);
        Jr_ref.insert(Jr_ref.end(), d.begin(), d.begin() + 3);
        dth_ref.insert(dth_ref.end(), d.begin() + 3, d.end());
      }
      const std::string w = at + "tip k=" + std::to_string(int(flag)) + " ";
      expect_near(w + "r", r.data(), {ref.begin(), ref.begin() + 3});
      expect_near(w + "theta", th.data(), {ref.begin() + 3, ref.end()});
      expect_near(w + "Jr", Jr.data(), Jr_ref);
      expect_near(w + "dtheta", dth.data(), dth_ref);
      expect_near(w + "rdd", rdd.data(), {dd.begin(), dd.begin() + 3});
      expect_near(w + "thetadd", thdd.data(), {dd.begin() + 3, dd.end()});
    }
  }
  std::printf("(%d, %d, %d): largest error %.2g of the output's scale (bound %.0e)\n", s.nv, s.nw, s.nt, g_worst, kTol);
}

// A telescopic unit without its deployable segment's mass, stiffness and sliding (m_d = EI_d = GJ_d =
// iota_d = 0, l' = 0) at l = L_s is the fixed-length unit of length L_s: the same M, bias and K on
// (omega, v, eta) as that unit's kernel, and stiffened (k_s = k_d = 1) the same foreshortening blocks.
TEST_P(SpatialTeleKernels, WithoutDeployableMaterialIsTheFixedLengthUnit) {
  const Shape s = GetParam();
  const gen::SpatialTelescopicKernel* k = gen::find_spatial_telescopic_kernel(s.nv, s.nw, s.nt);
  const gen::SpatialUnitKernel* f = gen::find_spatial_unit_kernel(s.nv, s.nw, s.nt);
  ASSERT_NE(f, nullptr);
  gen::SpatialTelescopicParams p;
  p.m_s = 1.3, p.L_s = 1.7, p.EI_s = 0.9, p.EI_w_s = 1.1, p.GJ_s = 0.8, p.iota_s = 0.6, p.m_tip = 0.4, p.L_d = 0.6;
  p.k_s = p.k_d = 1;
  gen::SpatialUnitParams q;
  q.m = p.m_s, q.L = p.L_s, q.EI = p.EI_s, q.EI_w = p.EI_w_s, q.GJ = p.GJ_s, q.iota = p.iota_s, q.m_tip = p.m_tip;
  const int n = k->n, m = n - 7;
  std::vector<double> z{p.L_s}, u(n), J(k->n_integrals), dJ(k->n_integrals);
  for (int i = 0; i < m; ++i) z.push_back(0.1 * (i + 1) - 0.25);
  for (int i = 0; i < n; ++i) u[i] = std::sin(1.0 + i);
  u[6] = 0;
  std::vector<double> uf(u.begin(), u.begin() + 6);
  uf.insert(uf.end(), u.begin() + 7, u.end());
  k->integrals(p, p.L_s, J.data(), dJ.data());
  std::vector<double> M(n * n, 0.0), b(n, 0.0), Mf((n - 1) * (n - 1), 0.0), bf(n - 1, 0.0), K(m * m), dK(m * m), Kf(m);
  k->mass(p, z.data(), J.data(), M.data());
  k->bias(p, z.data(), J.data(), dJ.data(), u.data(), b.data());
  k->stiffness(p, z.data(), J.data(), dJ.data(), K.data(), dK.data());
  f->mass(q, z.data() + 1, Mf.data());
  f->bias(q, z.data() + 1, uf.data(), bf.data());
  f->stiffness(q, Kf.data());
  auto skip = [](int i) { return i < 6 ? i : i + 1; };   // the fixed unit's index in the telescopic's
  for (int i = 0; i < n - 1; ++i) {
    EXPECT_NEAR(b[skip(i)], bf[i], 1e-14 * (1 + std::fabs(bf[i]))) << i;
    for (int j = 0; j < n - 1; ++j) EXPECT_NEAR(M[skip(i) + n * skip(j)], Mf[i + (n - 1) * j], 1e-14) << i << "," << j;
  }
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) EXPECT_NEAR(K[i + m * j], i == j ? Kf[i] : 0.0, 1e-13 * (1 + std::fabs(Kf[i])));
  if (!k->stiffening_mass) return;
  std::fill(M.begin(), M.end(), 0.0), std::fill(b.begin(), b.end(), 0.0);
  std::fill(Mf.begin(), Mf.end(), 0.0), std::fill(bf.begin(), bf.end(), 0.0);
  k->stiffening_mass(p, z.data(), J.data(), M.data());
  k->stiffening_bias(p, z.data(), J.data(), dJ.data(), u.data(), b.data());
  f->stiffening_mass(q, z.data() + 1, Mf.data());
  f->stiffening_bias(q, z.data() + 1, uf.data(), bf.data());
  for (int i = 0; i < n - 1; ++i) {
    EXPECT_NEAR(b[skip(i)], bf[i], 1e-14 * (1 + std::fabs(bf[i]))) << "stiffening " << i;
    for (int j = 0; j < n - 1; ++j)
      EXPECT_NEAR(M[skip(i) + n * skip(j)], Mf[i + (n - 1) * j], 1e-14) << "stiffening " << i << "," << j;
  }
}

// The planar reduction of the kernels: a unit with bending in y_k only (nv = s, nw = nt = 0) moving
// in the x-y plane is the planar telescopic unit of the planar generator (codegen/bodies.py, an
// independent derivation in inertial D and psi, q~ = (D_x, D_y, psi, delta, l)).  For the same
// motion (random q~, its rates and accelerations) the generalized forces M q~'' + h of the planar
// kernel are the spatial body's M u' + b through u = (0, 0, psi', T(psi)^T D', 0, l', delta'),
// u' = (0, 0, psi'', T^T D'' - psi' e_z x v, 0, l'', delta''): the D rows are T(psi) (f_x, f_y), psi's
// n_z, delta's and l's their own, and n_x = n_y = f_z = 0 (the body's plane is one of symmetry);
// dV_e/dq~ is (K delta, delta^T dK/dl delta / 2).  With stiffening (trials 3..5: the slewing segment
// stiffened, the deployable in trials 3 and 5) the planar foreshortening kernel's additions against the
// spatial one's, the same way.
TEST(SpatialTeleKernelPhysics, PlanarMotionIsThePlanarTelescopicUnit) {
  std::mt19937 rng(25);
  std::uniform_real_distribution<double> pos(0.5, 2.0), sym(-1.0, 1.0), frac(0.0, 1.0);
  double worst = 0;   // the largest |spatial - planar| / scale, printed
  for (int s = 1; s <= gen::kMaxSpatialTeleModes; ++s) {
    const gen::SpatialTelescopicKernel* k = gen::find_spatial_telescopic_kernel(s, 0, 0);
    const gen::BodyKernel* planar = gen::find_body_kernel(gen::BodyKind::Unit, s, 0, true, false);
    ASSERT_NE(k, nullptr);
    ASSERT_NE(planar, nullptr);
    for (int trial = 0; trial < 6; ++trial) {
      const bool stiff = trial >= 3;
      gen::BodyParams bp;
      bp.slewing.m = pos(rng), bp.slewing.L = pos(rng), bp.slewing.EI = pos(rng);
      bp.deployable.m = pos(rng), bp.deployable.L = pos(rng), bp.deployable.EI = pos(rng);
      bp.m_tip = trial % 3 == 0 ? 0.0 : pos(rng);
      bp.slewing.stiffening = stiff ? 1 : 0;
      bp.deployable.stiffening = stiff && trial != 4 ? 1 : 0;
      gen::SpatialTelescopicParams p;
      p.k_s = bp.slewing.stiffening, p.k_d = bp.deployable.stiffening;
      p.m_s = bp.slewing.m, p.L_s = bp.slewing.L, p.EI_s = bp.slewing.EI;
      p.m_d = bp.deployable.m, p.L_d = bp.deployable.L, p.EI_d = bp.deployable.EI, p.m_tip = bp.m_tip;
      const double lo = std::max(p.L_s, p.L_d), l = lo + frac(rng) * (p.L_s + p.L_d - lo);
      const int n = 3 + s + 1, ns = k->n;   // planar q~ = (D_x, D_y, psi, delta, l)
      std::vector<double> q(n), qd(n), qdd(n);
      for (int i = 0; i < n; ++i) q[i] = 0.3 * sym(rng), qd[i] = sym(rng), qdd[i] = sym(rng);
      q[2] = 3 * sym(rng);
      q[n - 1] = l;
      std::vector<double> J(gen::kMaxIntegrals), dJ(gen::kMaxIntegrals), M(n * n, 0.0), h(n, 0.0), dVe(n, 0.0);
      const double cs[] = {std::cos(q[2]), std::sin(q[2])};
      planar->integrals(bp, l, J.data(), dJ.data());
      planar->dynamics(bp, J.data(), dJ.data(), q.data() + 2, cs, qd.data() + 2, M.data(), h.data(), dVe.data());
      planar->payload->dynamics(bp, q.data() + 2, cs, qd.data() + 2, M.data(), h.data());
      if (stiff) {
        const gen::StiffeningKernel* sk = gen::find_stiffening_kernel(gen::BodyKind::Unit, s, 0, true, false);
        ASSERT_NE(sk, nullptr);
        std::vector<double> SJ(gen::kMaxStiffeningIntegrals), SdJ(gen::kMaxStiffeningIntegrals);
        sk->integrals(bp, l, SJ.data(), SdJ.data());
        sk->dynamics(bp, SJ.data(), SdJ.data(), q.data() + 2, cs, qd.data() + 2, M.data(), h.data());
      }
      std::vector<double> Fp(n, 0.0);
      for (int i = 0; i < n; ++i) {
        Fp[i] = h[i];
        for (int j = 0; j < n; ++j) Fp[i] += M[i + n * j] * qdd[j];
      }
      // the spatial body: z = (l, delta), u, u'
      const double c = cs[0], sn = cs[1], w = qd[2];
      const double vx = c * qd[0] + sn * qd[1], vy = -sn * qd[0] + c * qd[1];
      std::vector<double> z{l}, u(ns, 0.0), ud(ns, 0.0), Js(k->n_integrals), dJs(k->n_integrals);
      z.insert(z.end(), q.begin() + 3, q.begin() + 3 + s);
      u[2] = w, u[3] = vx, u[4] = vy, u[6] = qd[n - 1];
      ud[2] = qdd[2], ud[3] = c * qdd[0] + sn * qdd[1] + w * vy, ud[4] = -sn * qdd[0] + c * qdd[1] - w * vx;
      ud[6] = qdd[n - 1];
      for (int j = 0; j < s; ++j) u[7 + j] = qd[3 + j], ud[7 + j] = qdd[3 + j];
      std::vector<double> Ms(ns * ns, 0.0), b(ns, 0.0), K(s * s), dK(s * s);
      k->integrals(p, l, Js.data(), dJs.data());
      k->mass(p, z.data(), Js.data(), Ms.data());
      k->bias(p, z.data(), Js.data(), dJs.data(), u.data(), b.data());
      if (stiff) {
        k->stiffening_mass(p, z.data(), Js.data(), Ms.data());
        k->stiffening_bias(p, z.data(), Js.data(), dJs.data(), u.data(), b.data());
      }
      k->stiffness(p, z.data(), Js.data(), dJs.data(), K.data(), dK.data());
      std::vector<double> Fs(ns, 0.0);
      for (int i = 0; i < ns; ++i) {
        Fs[i] = b[i];
        for (int j = 0; j < ns; ++j) Fs[i] += Ms[i + ns * j] * ud[j];
      }
      std::vector<double> mapped(n), Ve(n, 0.0);
      mapped[0] = c * Fs[3] - sn * Fs[4];
      mapped[1] = sn * Fs[3] + c * Fs[4];
      mapped[2] = Fs[2];
      for (int j = 0; j < s; ++j) mapped[3 + j] = Fs[7 + j];
      mapped[n - 1] = Fs[6];
      for (int i = 0; i < s; ++i)
        for (int j = 0; j < s; ++j) {
          Ve[3 + i] += K[i + s * j] * z[1 + j];
          Ve[n - 1] += z[1 + i] * dK[i + s * j] * z[1 + j] / 2;
        }
      double scale = 1, vscale = 1;
      for (int i = 0; i < n; ++i)
        scale = std::max(scale, std::fabs(Fp[i])), vscale = std::max(vscale, std::fabs(dVe[i]));
      const std::string at = "s = " + std::to_string(s) + " trial " + std::to_string(trial) + " row ";
      for (int i = 0; i < n; ++i) {
        worst = std::max(worst, std::fabs(mapped[i] - Fp[i]) / scale);
        EXPECT_NEAR(mapped[i], Fp[i], 1e-12 * scale) << at << i;
        EXPECT_NEAR(Ve[i], dVe[i], 1e-12 * vscale) << at << i << " (elastic)";
      }
      for (int i : {0, 1, 5}) EXPECT_NEAR(Fs[i], 0.0, 1e-12 * scale) << at << "out of plane " << i;
    }
  }
  std::printf("planar reduction: largest difference %.2g of the forces' scale (bound 1e-12)\n", worst);
}

INSTANTIATE_TEST_SUITE_P(Catalogue, SpatialTeleKernels, ::testing::ValuesIn(shapes(gen::spatial_telescopic_kernels())),
                         [](const ::testing::TestParamInfo<Shape>& i) {
                           return "v" + std::to_string(i.param.nv) + "_w" + std::to_string(i.param.nw) + "_t" +
                                  std::to_string(i.param.nt);
                         });

}   // namespace
