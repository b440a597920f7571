// An independent, deliberately plain implementation of MODEL.md §1-3 for the tests: the
// "hand-derived" side of the generated-versus-hand-derived comparison.  It shares nothing with
// codegen/ but the definitions in MODEL.md:
//   * mode shapes from their textbook cosh/cos definition, eigenvalues by Newton's method, all
//     in long double;
//   * integrals over the bodies by Gauss-Legendre quadrature per segment;
//   * derivatives by second-order Taylor jets along one direction (exact, no step size):
//     J_a = dR/dq_a, R'' along q' = the velocity-product acceleration.
#pragma once

#include <array>
#include <cmath>
#include <vector>

namespace flexsim::reference {

using Real = long double;

/// Truncated Taylor series v + d1 t + d2 t^2/2 in one direction.
struct Jet {
  Real v = 0, d1 = 0, d2 = 0;
  Jet() = default;
  Jet(Real x) : v(x) {}   // NOLINT: constants promote implicitly
  Jet(Real x, Real a, Real b) : v(x), d1(a), d2(b) {}
};
inline Jet operator+(Jet a, Jet b) { return {a.v + b.v, a.d1 + b.d1, a.d2 + b.d2}; }
inline Jet operator-(Jet a, Jet b) { return {a.v - b.v, a.d1 - b.d1, a.d2 - b.d2}; }
inline Jet operator-(Jet a) { return {-a.v, -a.d1, -a.d2}; }
inline Jet operator*(Jet a, Jet b) {
  return {a.v * b.v, a.d1 * b.v + a.v * b.d1, a.d2 * b.v + 2 * a.d1 * b.d1 + a.v * b.d2};
}
inline Jet operator/(Jet a, Jet b) {
  const Real inv = 1 / b.v;
  const Jet q{a.v * inv, 0, 0};
  const Real d1 = (a.d1 - q.v * b.d1) * inv;
  const Real d2 = (a.d2 - 2 * d1 * b.d1 - q.v * b.d2) * inv;
  return {q.v, d1, d2};
}
inline Jet& operator+=(Jet& a, Jet b) { return a = a + b; }
inline Jet& operator-=(Jet& a, Jet b) { return a = a - b; }
inline Jet& operator*=(Jet& a, Jet b) { return a = a * b; }
// f(a) with f', f'' known
inline Jet chain(Jet a, Real f, Real f1, Real f2) { return {f, f1 * a.d1, f2 * a.d1 * a.d1 + f1 * a.d2}; }
inline Jet sin(Jet a) { return chain(a, std::sin(a.v), std::cos(a.v), -std::sin(a.v)); }
inline Jet cos(Jet a) { return chain(a, std::cos(a.v), -std::sin(a.v), -std::cos(a.v)); }
inline Jet sinh(Jet a) { return chain(a, std::sinh(a.v), std::cosh(a.v), std::sinh(a.v)); }
inline Jet cosh(Jet a) { return chain(a, std::cosh(a.v), std::sinh(a.v), std::cosh(a.v)); }
inline Jet exp(Jet a) {
  const Real e = std::exp(a.v);
  return chain(a, e, e, e);
}
inline Jet sqrt(Jet a) {
  const Real s = std::sqrt(a.v);
  return chain(a, s, 0.5L / s, -0.25L / (s * a.v));
}

// ---- mode shapes (MODEL.md §1) -----------------------------------------------------------------

/// k-th root (1-based) of cos(x) cosh(x) = -1 (clamped-free) or +1 (free-free).
inline Real beam_root(bool clamped_free, int k) {
  const Real pi = 3.14159265358979323846264338327950288L;
  Real x = clamped_free ? (2 * k - 1) * pi / 2 : (2 * k + 1) * pi / 2;
  const Real target = clamped_free ? -1 : 1;
  for (int it = 0; it < 100; ++it) {
    const Real f = std::cos(x) * std::cosh(x) - target;
    const Real df = -std::sin(x) * std::cosh(x) + std::cos(x) * std::sinh(x);
    const Real dx = f / df;
    x -= dx;
    if (std::fabs(dx) < 1e-18L * x) break;
  }
  return x;
}

/// Transverse beam mode normalised to 1 at xi = 1, and its xi-derivatives up to the second.
/// cosh z - sigma sinh z = A e^{lam (xi - 1)} + B e^{-z} with A = (1 - sigma) e^lam / 2 taken
/// from an expression free of cancellation, so that the fourth mode keeps all 20 digits.
struct BeamMode {
  bool cf;
  Real lam, sigma, A, B, norm;
  BeamMode(bool clamped_free, int k) : cf(clamped_free), lam(beam_root(clamped_free, k)) {
    const Real ch = std::cosh(lam), sh = std::sinh(lam), c = std::cos(lam), s = std::sin(lam);
    Real one_minus_sigma_e;   // (1 - sigma) e^lam
    if (cf) {
      sigma = (ch + c) / (sh + s);
      one_minus_sigma_e = (std::exp(lam) * (s - c) - 1) / (sh + s);
    } else {
      sigma = (ch - c) / (sh - s);
      one_minus_sigma_e = (std::exp(lam) * (c - s) - 1) / (sh - s);
    }
    A = one_minus_sigma_e / 2;
    B = (1 + sigma) / 2;
    norm = 1;
    norm = raw(Jet(1), 0).v;
  }
  // clamped-free: cosh - cos - sigma (sinh - sin);  free-free: cosh + cos - sigma (sinh + sin)
  Jet raw(Jet xi, int order) const {
    const Jet z = xi * Jet(lam);
    const Real c = cf ? -1 : 1;
    const Jet ep = exp((xi - Jet(1)) * Jet(lam)), em = exp(-z), co = cos(z), si = sin(z);
    const Real sign = (order % 2 == 0) ? 1 : -1;
    Jet f = Jet(A) * ep + Jet(sign * B) * em;
    switch (order) {   // derivatives of c (cos z - sigma sin z)
      case 0:
        f += Jet(c) * (co - Jet(sigma) * si);
        break;
      case 1:
        f += Jet(c) * (-si - Jet(sigma) * co);
        break;
      default:
        f += Jet(c) * (-co + Jet(sigma) * si);
        break;
    }
    Real scale = 1;
    for (int i = 0; i < order; ++i) scale *= lam;
    return f * Jet(scale / norm);
  }
  Jet operator()(Jet xi, int order = 0) const { return raw(xi, order); }
};

/// Longitudinal modes: units sin((2j-1) pi xi / 2) (MODEL.md §1); platform (-1)^j cos(j pi xi).
struct AxialMode {
  bool cf;
  int j;
  Jet operator()(Jet xi, int order = 0) const {
    const Real pi = 3.14159265358979323846264338327950288L;
    const Real mu = cf ? (2 * j - 1) * pi / 2 : j * pi;
    const Jet z = xi * Jet(mu);
    Real scale = 1;
    for (int i = 0; i < order; ++i) scale *= mu;
    if (cf) return (order == 0 ? sin(z) : cos(z)) * Jet(scale);
    const Real sign = (j % 2 == 0) ? 1 : -1;
    return (order == 0 ? cos(z) : -sin(z)) * Jet(sign * scale);
  }
};

// ---- Gauss-Legendre quadrature on [0, 1] ------------------------------------------------------

struct Gauss {
  std::vector<Real> x, w;
  explicit Gauss(int n) {
    const Real pi = 3.14159265358979323846264338327950288L;
    for (int i = 1; i <= n; ++i) {
      Real z = std::cos(pi * (i - 0.25L) / (n + 0.5L)), dp = 0;
      for (int it = 0; it < 100; ++it) {
        Real p0 = 1, p1 = z;
        for (int k = 2; k <= n; ++k) {
          const Real p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
          p0 = p1;
          p1 = p2;
        }
        dp = n * (z * p1 - p0) / (z * z - 1);
        const Real dz = p1 / dp;
        z -= dz;
        if (std::fabs(dz) < 1e-19L) break;
      }
      x.push_back((1 - z) / 2);
      w.push_back(1 / ((1 - z * z) * dp * dp));
    }
  }
};

// ---- bodies ---------------------------------------------------------------------------------

struct Seg {
  Real m = 0, L = 0, EI = 0, EA = 0;
};

/// A body in the layout of the generated kernels: q~ = (Dx, Dy, a, [psi], delta, eps, [l]).
struct RefBody {
  bool platform = false, telescopic = false, flex = false, payload = false;
  int s = 0, r = 0;
  Seg sl, dp;
  Real m_J = 0, J_R = 0, K = 0, m_tip = 0, J_tip = 0;
  Real k_s = 0, k_d = 0;   ///< foreshortening on the slewing (platform) and deployable material: 0 or 1

  int n() const { return 2 + (flex ? 2 : 1) + s + r + (telescopic ? 1 : 0); }
  int psi() const { return flex ? 3 : 2; }
  int delta(int j) const { return psi() + 1 + j; }
  int eps(int j) const { return psi() + 1 + s + j; }
  int lidx() const { return n() - 1; }

  /// One material point: a segment and a node in it.
  struct Point {
    int seg;   // 0 slewing/platform, 1 deployable
    Real node;   // in [0, 1] along the segment's material
  };

  /// Length of the body at q (l, or the fixed length).
  template <class Q>
  Jet length(const Q& q) const {
    return telescopic ? q[lidx()] : Jet(sl.L);
  }

  /// Axial coordinate x and xi of a material point.
  template <class Q>
  void place(const Q& q, const Point& p, Jet& x, Jet& xi) const {
    const Jet l = length(q);
    if (platform) {
      x = Jet(sl.L * (p.node - 0.5L));
      xi = Jet(p.node);
      return;
    }
    if (p.seg == 0) {
      x = Jet(sl.L * p.node);   // slewing material: fixed x
    } else {
      x = l - Jet(dp.L) + Jet(dp.L * p.node);   // deployable material slides with l
    }
    xi = x / l;
  }

  template <class Q>
  Jet v_at(const Q& q, Jet xi, int order) const {
    Jet v;
    for (int j = 0; j < s; ++j) v += BeamMode(!platform, j + 1)(xi, order) * q[delta(j)];
    return v;
  }
  template <class Q>
  Jet u_at(const Q& q, Jet xi, int order) const {
    Jet u;
    for (int j = 0; j < r; ++j) u += AxialMode{!platform, j + 1}(xi, order) * q[eps(j)];
    return u;
  }

  /// Position of a material point relative to the frame origin D, in the inertial frame.
  template <class Q>
  std::array<Jet, 2> offset(const Q& q, Jet x, Jet xi) const {
    const Jet ex = x + u_at(q, xi, 0), ey = v_at(q, xi, 0);
    const Jet c = cos(q[psi()]), sn = sin(q[psi()]);
    return {c * ex - sn * ey, sn * ex + c * ey};
  }
  /// Inertial position of a material point (MODEL.md §2): R = D + T(psi) [x + u, v].
  template <class Q>
  std::array<Jet, 2> position(const Q& q, Jet x, Jet xi) const {
    const auto o = offset(q, x, xi);
    return {q[0] + o[0], q[1] + o[1]};
  }

  Real density(int seg) const { return seg == 0 ? sl.m / sl.L : dp.m / dp.L; }
  Real seg_length(int seg) const { return seg == 0 ? sl.L : dp.L; }
  int n_segments() const { return telescopic ? 2 : 1; }

  /// The tip (payload) position and tangent angle psi + v'(l).
  template <class Q>
  std::array<Jet, 2> tip(const Q& q) const {
    const Jet l = length(q);
    return position(q, l, Jet(1));
  }
  template <class Q>
  Jet tip_angle(const Q& q) const {
    return q[psi()] + v_at(q, Jet(1), 1) / length(q);
  }
};

/// q~ + t * dir as jets, with d2 = 0 (a straight line in the coordinates).
inline std::vector<Jet> line(const std::vector<Real>& q, const std::vector<Real>& dir) {
  std::vector<Jet> out(q.size());
  for (std::size_t i = 0; i < q.size(); ++i) out[i] = Jet(q[i], dir[i], 0);
  return out;
}

inline std::vector<Real> unit(int n, int a) {
  std::vector<Real> e(n, 0);
  e[a] = 1;
  return e;
}

/// Visits every material point with its mass weight: f(point, x, xi, dm) for the segments
/// (Gauss nodes) then the payload (if any, with seg = -1).
template <class Q, class F>
void for_each_mass(const RefBody& b, const Q& q, const Gauss& g, F&& f) {
  for (int seg = 0; seg < b.n_segments(); ++seg) {
    const Real rho = b.density(seg), len = b.seg_length(seg);
    for (std::size_t k = 0; k < g.x.size(); ++k) {
      Jet x, xi;
      b.place(q, RefBody::Point{seg, g.x[k]}, x, xi);
      f(seg, x, xi, rho * len * g.w[k]);
    }
  }
  if (b.payload) f(-1, b.length(q), Jet(1), b.m_tip);
}

struct Kinetic {
  std::vector<std::vector<Real>> M;   // M~
  std::vector<Real> h;   // velocity terms
  Real T = 0, m = 0, p_rel[2] = {0, 0}, T_int = 0;
  Real p_abs = 0;   // stiffening_kinetic: sum of dm |dR'|, the natural size of p_rel where it cancels
};

/// Mass block, velocity terms and kinetic energy by quadrature.
inline Kinetic kinetic(const RefBody& b, const std::vector<Real>& q, const std::vector<Real>& qd, const Gauss& g) {
  const int n = b.n();
  Kinetic out;
  out.M.assign(n, std::vector<Real>(n, 0));
  out.h.assign(n, 0);
  // Jacobian columns of every material point, and its acceleration along q'
  std::vector<std::vector<std::array<Real, 2>>> Jcols(n);
  std::vector<std::array<Real, 2>> acc, vel;
  std::vector<Real> wts;
  for (int a = 0; a < n; ++a) {
    const auto qa = line(q, unit(n, a));
    for_each_mass(b, qa, g, [&](int, Jet x, Jet xi, Real dm) {
      const auto R = b.position(qa, x, xi);
      Jcols[a].push_back({R[0].d1, R[1].d1});
      if (a == 0) wts.push_back(dm);
    });
  }
  const auto qv = line(q, qd);
  for_each_mass(b, qv, g, [&](int, Jet x, Jet xi, Real) {
    const auto R = b.position(qv, x, xi);
    vel.push_back({R[0].d1, R[1].d1});
    acc.push_back({R[0].d2, R[1].d2});
  });
  for (std::size_t k = 0; k < wts.size(); ++k) {
    for (int a = 0; a < n; ++a) {
      for (int c = 0; c < n; ++c) {
        out.M[a][c] += wts[k] * (Jcols[a][k][0] * Jcols[c][k][0] + Jcols[a][k][1] * Jcols[c][k][1]);
      }
      out.h[a] += wts[k] * (Jcols[a][k][0] * acc[k][0] + Jcols[a][k][1] * acc[k][1]);
    }
    out.T += 0.5L * wts[k] * (vel[k][0] * vel[k][0] + vel[k][1] * vel[k][1]);
    out.m += wts[k];
    out.p_rel[0] += wts[k] * (vel[k][0] - qd[0]);
    out.p_rel[1] += wts[k] * (vel[k][1] - qd[1]);
  }
  // joint point mass at D, rotor about the joint angle (eta, or psi for a rigid joint)
  if (!b.platform) {
    out.M[0][0] += b.m_J;
    out.M[1][1] += b.m_J;
    out.M[2][2] += b.J_R;
    out.T += 0.5L * b.m_J * (qd[0] * qd[0] + qd[1] * qd[1]) + 0.5L * b.J_R * qd[2] * qd[2];
    out.m += b.m_J;
  }
  // payload rotation with the tip tangent
  if (b.payload && b.J_tip != 0) {
    std::vector<Real> dth(n);
    for (int a = 0; a < n; ++a) dth[a] = b.tip_angle(line(q, unit(n, a))).d1;
    const Jet th = b.tip_angle(qv);
    for (int a = 0; a < n; ++a) {
      for (int c = 0; c < n; ++c) out.M[a][c] += b.J_tip * dth[a] * dth[c];
      out.h[a] += b.J_tip * dth[a] * th.d2;
    }
    out.T += 0.5L * b.J_tip * th.d1 * th.d1;
  }
  out.T_int = out.T - 0.5L * out.m * (qd[0] * qd[0] + qd[1] * qd[1]) - qd[0] * out.p_rel[0] - qd[1] * out.p_rel[1];
  return out;
}

/// Elastic energy along a line in q~: bending, axial and joint spring.
template <class Q>
Jet elastic(const RefBody& b, const Q& q, const Gauss& g) {
  Jet V;
  const Jet l = b.length(q);
  for (int seg = 0; seg < b.n_segments(); ++seg) {
    const Seg& sp = seg == 0 ? b.sl : b.dp;
    for (std::size_t k = 0; k < g.x.size(); ++k) {
      Jet x, xi;
      b.place(q, RefBody::Point{seg, g.x[k]}, x, xi);
      const Jet vxx = b.v_at(q, xi, 2) / (l * l), ux = b.u_at(q, xi, 1) / l;
      V += Jet(0.5L * sp.L * g.w[k]) * (Jet(sp.EI) * vxx * vxx + Jet(sp.EA) * ux * ux);
    }
  }
  if (b.flex) V += Jet(0.5L * b.K) * (q[b.psi()] - q[2]) * (q[b.psi()] - q[2]);
  return V;
}

/// Gravity-gradient potential (second-order expansion about D) along a line in q~; `tidal` drops
/// the monopole -mu m/|D|.
template <class Q>
Jet gravity_gradient(const RefBody& b, const Q& q, const Gauss& g, Real mu, bool tidal) {
  Jet V;
  const Jet r2 = q[0] * q[0] + q[1] * q[1], r = sqrt(r2);
  const Jet r3 = r2 * r, r5 = r3 * r2;
  auto add = [&](Jet rx, Jet ry, Real dm) {
    const Jet Dr = q[0] * rx + q[1] * ry, rr = rx * rx + ry * ry;
    Jet term = -Dr / r3 + (Jet(3) * Dr * Dr - r2 * rr) / (Jet(2) * r5);
    if (!tidal) term += Jet(1) / r;
    V -= Jet(mu * dm) * term;
  };
  for_each_mass(b, q, g, [&](int, Jet x, Jet xi, Real dm) {
    const auto rho = b.offset(q, x, xi);   // not R - D: that would cost 7 digits at |D| = 7e6 m
    add(rho[0], rho[1], dm);
  });
  if (!b.platform && !tidal) V -= Jet(mu * b.m_J) / r;
  return V;
}

/// Uniform field g along -y: V = g sum m R_y.
template <class Q>
Jet gravity_uniform(const RefBody& b, const Q& q, const Gauss& gq, Real g) {
  Jet V;
  for_each_mass(b, q, gq, [&](int, Jet x, Jet xi, Real dm) { V += Jet(g * dm) * b.position(q, x, xi)[1]; });
  if (!b.platform) V += Jet(g * b.m_J) * q[1];
  return V;
}

/// Child attachment of MODEL.md §2 along a line in (parent q~, jq = (d_x, d_y, alpha)):
/// returns (g_x, g_y, theta - psi_parent... as theta) with theta = psi_p + v'(x_a) + alpha.
template <class Q>
std::array<Jet, 3> attachment(const RefBody& b, const Q& q, const Q& jq) {
  const Jet l = b.length(q);
  Jet xa, xi;
  if (b.platform) {
    xa = jq[0];
    xi = jq[0] / Jet(b.sl.L) + Jet(0.5L);
  } else {
    xa = l + jq[0];
    xi = xa / l;
  }
  const Jet ex = xa + b.u_at(q, xi, 0), ey = b.v_at(q, xi, 0) + jq[1];
  const Jet c = cos(q[b.psi()]), sn = sin(q[b.psi()]);
  const Jet slope = b.v_at(q, xi, 1) / (b.platform ? Jet(b.sl.L) : l);
  return {c * ex - sn * ey, sn * ex + c * ey, q[b.psi()] + slope + jq[2]};
}

// ---- foreshortening (MODEL.md §2a) ------------------------------------------------------------
// The second-order terms of the foreshortening C, checked against the generated additive kernels.
// A material point at axial x moves by dR = -T(psi) (C, 0) with C = 1/2 int_0^x v'^2 dx' (the
// platform: from its centre, signed), here by a Gauss quadrature of its own on [0, x] (no
// integration by parts, no closed form).  Kept to second order, T gains int R0' . dR' dm with R0
// the undeformed material point D + T(psi) (x, 0): dM_ab = int (J0_a . dJ_b + dJ_a . J0_b) dm
// and dh_a = int (J0_a . dR'' + dJ_a . R0'') dm (the Lagrange operator of a bilinear form).

/// C at a material point of axial coordinate x: 1/2 x int_0^1 v'(x t)^2 dt.
template <class Q>
Jet foreshortening(const RefBody& b, const Q& q, Jet x, const Gauss& g) {
  const Jet L = b.platform ? Jet(b.sl.L) : b.length(q);
  std::vector<BeamMode> modes;   // built once: each solves for its eigenvalue
  for (int j = 0; j < b.s; ++j) modes.emplace_back(!b.platform, j + 1);
  Jet sum;
  for (std::size_t k = 0; k < g.x.size(); ++k) {
    const Jet xp = x * Jet(g.x[k]);
    const Jet xi = b.platform ? xp / L + Jet(0.5L) : xp / L;
    Jet vp;
    for (int j = 0; j < b.s; ++j) vp += modes[j](xi, 1) * q[b.delta(j)];
    vp = vp / L;
    sum += Jet(g.w[k]) * vp * vp;
  }
  return Jet(0.5L) * x * sum;
}

/// The undeformed point's offset from D and the foreshortening's shift, both inertial.
template <class Q>
void stiffening_point(const RefBody& b, const Q& q, Jet x, const Gauss& g, std::array<Jet, 2>& o0,
                      std::array<Jet, 2>& dR) {
  const Jet c = cos(q[b.psi()]), sn = sin(q[b.psi()]);
  const Jet C = foreshortening(b, q, x, g);
  o0 = {c * x, sn * x};
  dR = {-(c * C), -(sn * C)};
}

/// The flag of a material point's member: seg 0 slewing or platform, 1 deployable, -1 the payload
/// (riding on the deployable material of a telescopic unit).
inline Real stiffening_flag(const RefBody& b, int seg) {
  if (seg < 0) return b.telescopic ? b.k_d : b.k_s;
  return seg == 0 ? b.k_s : b.k_d;
}

/// The foreshortening's additions to M~, h, p_rel and T_int (Kinetic's fields; m stays 0).
inline Kinetic stiffening_kinetic(const RefBody& b, const std::vector<Real>& q, const std::vector<Real>& qd,
                                  const Gauss& g) {
  const int n = b.n();
  Kinetic out;
  out.M.assign(n, std::vector<Real>(n, 0));
  out.h.assign(n, 0);
  std::vector<std::vector<std::array<Real, 2>>> J0(n), dJ(n);
  std::vector<Real> wts;
  for (int a = 0; a < n; ++a) {
    const auto qa = line(q, unit(n, a));
    for_each_mass(b, qa, g, [&](int seg, Jet x, Jet, Real dm) {
      std::array<Jet, 2> o0, dR;
      stiffening_point(b, qa, x, g, o0, dR);
      J0[a].push_back({qa[0].d1 + o0[0].d1, qa[1].d1 + o0[1].d1});
      dJ[a].push_back({dR[0].d1, dR[1].d1});
      if (a == 0) wts.push_back(dm * stiffening_flag(b, seg));
    });
  }
  const auto qv = line(q, qd);
  std::vector<std::array<Real, 2>> v0, a0, dv, da;
  for_each_mass(b, qv, g, [&](int, Jet x, Jet, Real) {
    std::array<Jet, 2> o0, dR;
    stiffening_point(b, qv, x, g, o0, dR);
    v0.push_back({qv[0].d1 + o0[0].d1, qv[1].d1 + o0[1].d1});
    a0.push_back({o0[0].d2, o0[1].d2});
    dv.push_back({dR[0].d1, dR[1].d1});
    da.push_back({dR[0].d2, dR[1].d2});
  });
  for (std::size_t k = 0; k < wts.size(); ++k) {
    const Real w = wts[k];
    if (w == 0) continue;
    for (int a = 0; a < n; ++a) {
      for (int c = 0; c < n; ++c) {
        out.M[a][c] += w * (J0[a][k][0] * dJ[c][k][0] + J0[a][k][1] * dJ[c][k][1] + dJ[a][k][0] * J0[c][k][0] +
                            dJ[a][k][1] * J0[c][k][1]);
      }
      out.h[a] +=
          w * (J0[a][k][0] * da[k][0] + J0[a][k][1] * da[k][1] + dJ[a][k][0] * a0[k][0] + dJ[a][k][1] * a0[k][1]);
    }
    out.T += w * (v0[k][0] * dv[k][0] + v0[k][1] * dv[k][1]);
    out.p_rel[0] += w * dv[k][0];
    out.p_rel[1] += w * dv[k][1];
    out.p_abs += w * std::hypot(dv[k][0], dv[k][1]);
  }
  out.T_int = out.T - qd[0] * out.p_rel[0] - qd[1] * out.p_rel[1];
  return out;
}

/// The foreshortening's gravity potentials along a line in q~: the gradient expansion's term
/// linear in dR about the undeformed point (tidal: the monopole does not change), and g dR_y.
template <class Q>
Jet stiffening_gravity_gradient(const RefBody& b, const Q& q, const Gauss& g, Real mu) {
  Jet V;
  const Jet r2 = q[0] * q[0] + q[1] * q[1], r = sqrt(r2);
  const Jet r3 = r2 * r, r5 = r3 * r2;
  for_each_mass(b, q, g, [&](int seg, Jet x, Jet, Real dm) {
    const Real w = dm * stiffening_flag(b, seg);
    if (w == 0) return;
    std::array<Jet, 2> o0, dR;
    stiffening_point(b, q, x, g, o0, dR);
    const Jet Do = q[0] * o0[0] + q[1] * o0[1], Dd = q[0] * dR[0] + q[1] * dR[1];
    const Jet od = o0[0] * dR[0] + o0[1] * dR[1];
    V -= Jet(mu * w) * (-Dd / r3 + (Jet(3) * Do * Dd - r2 * od) / r5);
  });
  return V;
}

/// `magnitude`: g sum dm |dR_y| instead, the natural size of V and of its gradient where the
/// shifts cancel (the symmetric modes of the free-free platform).
template <class Q>
Jet stiffening_gravity_uniform(const RefBody& b, const Q& q, const Gauss& gq, Real g, bool magnitude = false) {
  Jet V;
  for_each_mass(b, q, gq, [&](int seg, Jet x, Jet, Real dm) {
    const Real w = dm * stiffening_flag(b, seg);
    if (w == 0) return;
    std::array<Jet, 2> o0, dR;
    stiffening_point(b, q, x, gq, o0, dR);
    V += Jet(g * w) * (magnitude && dR[1].v < 0 ? -dR[1] : dR[1]);
  });
  return V;
}

/// The foreshortening's shift of a child's attachment point (x_a = s on the platform, l + d_x on
/// a unit): -T(psi) (k C(x_a), 0), with the flag k of the parent's material there.
template <class Q>
std::array<Jet, 2> stiffening_attachment(const RefBody& b, const Q& q, const Q& jq, const Gauss& g) {
  const Jet xa = b.platform ? jq[0] : b.length(q) + jq[0];
  const Jet C = foreshortening(b, q, xa, g) * Jet(stiffening_flag(b, b.platform ? 0 : -1));
  const Jet c = cos(q[b.psi()]), sn = sin(q[b.psi()]);
  return {-(c * C), -(sn * C)};
}

}   // namespace flexsim::reference
