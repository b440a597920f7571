// The spatial model's kinematics in long double, inertial components, from the description
// (flexsim/spatial/reference.hpp): frames composed joint by joint with their Jacobians,
//   revolute about a (parent frame) by theta:  omega = omega_p + C_p a theta',
//                                              omega' = omega'_p + C_p a theta'' + omega_p x C_p a theta'
//   point rho = C_p p (+ q C_p e_x):           D' = D'_p + omega_p x rho (+ C_p e_x q')
//                                              D'' = D''_p + omega'_p x rho + omega_p x (omega_p x rho)
//                                                    (+ C_p e_x q'' + 2 omega_p x C_p e_x q')
// and the free platform's z-y-x angles by their inertial axes e_z, R_z(p) e_y, R_z(p) R_y(r) e_x.
// Mass elements carry their own mass centre and inertia about it (line masses m L^2 / 12 across).
// A flexible unit's body (fixed length): point masses at the Gauss points and the tip, each at
//   P_0 = D_k + C_k p(q), p = (x, v, w):  P_0' = D_k' + omega x C_k p + C_k p',
//                                        P_0'' = D_k'' + omega' x C_k p + omega x (omega x C_k p) + 2 omega x C_k p' + C_k p''
// with, stiffened, their pairs (P_r, P_c = C_k c e_x the same way); the twist by rotary elements
// turned by tau(x) about x_k; its tip frame by three turns by angles linear in eta (v'(L), -w'(L), tau(L)).
// A flexible platform's beam (SPATIAL.md S2) the same way at x = L (xi - 1/2) of F_1, its
// foreshortening signed from the centre (MODEL.md §2a); the base at its deformed point s,
// D_1 + C_1 (s - sgn(s) c(s), v(s), w(s)) turned R_z(v'(s)) R_y(-w'(s)), whose rates carry s' too:
// each a function f(q) of s and eta_p with its gradient g and Hessian H, f'' = g.q'' + q'^T H q'.
#include "flexsim/spatial/reference.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <string>

namespace flexsim::spatial::reference {

namespace {

M3 cross_matrix(const V3& r) {
  M3 R;
  R << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
  return R;
}

M3 rotation(const V3& a, Real t) {   // Rodrigues
  return Eigen::AngleAxis<Real>(t, a.normalized()).toRotationMatrix();
}

struct Frame {
  M3 C = M3::Identity();
  V3 D = V3::Zero(), v = V3::Zero(), a = V3::Zero(), w = V3::Zero(), dw = V3::Zero();
  MatX JD, Jw;
};

struct Kin {
  const double *q, *qd;
  const long double* qdd;
  bool jac;
  int n;
  Real acc(int i) const { return qdd ? qdd[i] : 0; }
};

using Terms = std::vector<std::pair<int, Real>>;   // an angle sum_i w_i q_i: (i, w_i)

/// The frame turned by the angle sum_i w_i q_i about a (in F's axes).
Frame turn(const Frame& F, const V3& a_local, const Terms& terms, const Kin& k) {
  Frame G = F;
  const V3 a = F.C * a_local.normalized();
  Real t = 0, td = 0, tdd = 0;
  for (const auto& [i, w] : terms) {
    t += w * k.q[i];
    td += w * k.qd[i];
    tdd += w * k.acc(i);
    if (k.jac) G.Jw.col(i) += w * a;
  }
  G.C = F.C * rotation(a_local, t);
  G.w = F.w + a * td;
  G.dw = F.dw + a * tdd + F.w.cross(a) * td;
  return G;
}

/// The frame moved to the point p (+ q_slide e_x) of F's axes.
Frame move(const Frame& F, const V3& p, int slide, const Kin& k) {
  Frame G = F;
  const V3 ex = F.C.col(0);
  const V3 rho = F.C * p + ex * (slide >= 0 ? Real(k.q[slide]) : Real(0));
  G.D = F.D + rho;
  G.v = F.v + F.w.cross(rho);
  G.a = F.a + F.dw.cross(rho) + F.w.cross(F.w.cross(rho));
  if (k.jac) G.JD = F.JD - cross_matrix(rho) * F.Jw;
  if (slide >= 0) {
    G.v += ex * Real(k.qd[slide]);
    G.a += ex * k.acc(slide) + 2 * F.w.cross(ex) * Real(k.qd[slide]);
    if (k.jac) G.JD.col(slide) += ex;
  }
  return G;
}

/// An element of mass m with mass centre c and inertia I about it, both in F's axes, in the
/// field about `anchor` (a line mass of length L along x: half = L/2 e_x; rigid: its inertia's own).
void add(std::vector<Mass>& out, const Frame& F, Real m, const V3& c, const M3& I, const Kin& k, int anchor, bool rigid,
         Real L = 0) {
  Mass e;
  e.anchor = anchor;
  e.rigid = rigid;
  e.half = F.C.col(0) * (L / 2);
  const V3 rho = F.C * c;
  e.m = m;
  e.x = F.D + rho;
  e.v = F.v + F.w.cross(rho);
  e.a = F.a + F.dw.cross(rho) + F.w.cross(F.w.cross(rho));
  e.w = F.w;
  e.dw = F.dw;
  e.I = F.C * I * F.C.transpose();
  if (k.jac) {
    e.Jx = F.JD - cross_matrix(rho) * F.Jw;
    e.Jw = F.Jw;
  }
  out.push_back(std::move(e));
}

/// A point (D + C p) or a vector (C p) of F's body whose local coordinates p(q) move with rates
/// pd, pdd (F's axes), dp/dq_i the local columns `cols`: its value, rates and Jacobian.
struct Moving {
  V3 x, v, a;
  MatX J;
};
using Columns = std::vector<std::pair<int, V3>>;

Moving follow(const Frame& F, const V3& p, const V3& pd, const V3& pdd, const Columns& cols, bool point, const Kin& k) {
  const V3 rho = F.C * p, rhod = F.C * pd;
  Moving r{rho, F.w.cross(rho) + rhod, F.dw.cross(rho) + F.w.cross(F.w.cross(rho)) + 2 * F.w.cross(rhod) + F.C * pdd,
           MatX()};
  if (point) {
    r.x += F.D;
    r.v += F.v;
    r.a += F.a;
  }
  if (k.jac) {
    r.J = -cross_matrix(rho) * F.Jw;
    if (point) r.J += F.JD;
    for (const auto& [i, dp] : cols) r.J.col(i) += F.C * dp;
  }
  return r;
}

/// A flexible unit's axis at x = xi L in its frame: p = (x, v, w) with its rates and columns, and
/// the foreshortening c = 1/2 int_0^x (v'^2 + w'^2) dx' (Gauss points on [0, x]: c is a quadratic
/// form in eta, so c' and c'' follow exactly) with its columns along e_x.
struct Axis {
  V3 p = V3::Zero(), pd = V3::Zero(), pdd = V3::Zero();
  Columns cols, ccols;
  Real c = 0, cd = 0, cdd = 0;
};

/// The clamped-free modes at the axis points xi_r (the rule's nodes, r < kGaussPoints; the tip,
/// r = kGaussPoints), built once (a static's initialisation is thread-safe): phi_j(xi_r) and the
/// slopes' Gram matrix G_r[i][j] = int_0^{xi_r} phi_i' phi_j' dxi by the rule on [0, xi_r], so that
/// a row's foreshortening costs O(modes^2) products, not kGaussPoints^2 mode evaluations.
constexpr int kTabulatedModes = 16;
struct AxisPoints {
  Real phi[kGaussPoints + 1][kTabulatedModes];
  Real gram[kGaussPoints + 1][kTabulatedModes][kTabulatedModes];
};

const AxisPoints& axis_points() {
  static const AxisPoints* t = [] {
    auto* r = new AxisPoints();
    const Quadrature& g = gauss_legendre();
    for (int n = 0; n <= kGaussPoints; ++n) {
      const Real xi = n < kGaussPoints ? g.x[n] : 1;
      Real slope[kGaussPoints][kTabulatedModes];
      for (int j = 0; j < kTabulatedModes; ++j) {
        r->phi[n][j] = clamped_free(j + 1, xi, 0);
        for (int s = 0; s < kGaussPoints; ++s) slope[s][j] = clamped_free(j + 1, g.x[s] * xi, 1);
      }
      for (int i = 0; i < kTabulatedModes; ++i)
        for (int j = 0; j < kTabulatedModes; ++j) {
          Real G = 0;
          for (int s = 0; s < kGaussPoints; ++s) G += g.w[s] * xi * slope[s][i] * slope[s][j];
          r->gram[n][i][j] = G;
        }
    }
    return r;
  }();
  return *t;
}

/// The axis at the point xi_r (axis_points()): with s_d = eta_d^T G eta_d / L per plane,
/// c = sum_d s_d / 2, c' = sum_d eta_d^T G eta_d' / L, c'' = sum_d (eta_d'^T G eta_d' + eta_d^T G eta_d'') / L,
/// dc/deta_d = G eta_d / L.
Axis axis_at(const Flex& f, Real L, int r, const Kin& k) {
  const AxisPoints& t = axis_points();
  Axis s;
  s.p.x() = (r < kGaussPoints ? gauss_legendre().x[r] : 1) * L;
  const int n_modes[2] = {f.nv, f.nw}, first[2] = {f.eta0, f.eta0 + f.nv};   // v along y_k, w along z_k
  if (f.nv > kTabulatedModes || f.nw > kTabulatedModes)
    throw std::out_of_range("reference: more than " + std::to_string(kTabulatedModes) + " bending modes");
  for (int d = 0; d < 2; ++d) {
    for (int j = 0; j < n_modes[d]; ++j) {
      const int i = first[d] + j;
      const Real phi = t.phi[r][j];
      s.p[d + 1] += phi * k.q[i];
      s.pd[d + 1] += phi * k.qd[i];
      s.pdd[d + 1] += phi * k.acc(i);
      s.cols.emplace_back(i, V3::Unit(d + 1) * phi);
    }
  }
  if (!f.stiffening) return s;
  for (int d = 0; d < 2; ++d) {
    for (int a = 0; a < n_modes[d]; ++a) {
      const int ia = first[d] + a;
      Real Gq = 0, Gqd = 0, Gqdd = 0;   // (G eta)_a, (G eta')_a, (G eta'')_a
      for (int b = 0; b < n_modes[d]; ++b) {
        const int ib = first[d] + b;
        Gq += t.gram[r][a][b] * k.q[ib];
        Gqd += t.gram[r][a][b] * k.qd[ib];
        Gqdd += t.gram[r][a][b] * k.acc(ib);
      }
      s.c += k.q[ia] * Gq / (2 * L);
      s.cd += k.q[ia] * Gqd / L;
      s.cdd += (k.qd[ia] * Gqd + k.q[ia] * Gqdd) / L;
      s.ccols.emplace_back(ia, V3::UnitX() * (Gq / L));
    }
  }
  return s;
}

/// The mass dm at the axis point s of the unit frame F: its element P_0 = D_k + C_k p and, stiffened,
/// its pair (P_r = D_k + C_k x e_x, P_c = C_k c e_x); returns the exact point P_0 - P_c.
Moving point_mass(std::vector<Mass>& out, std::vector<Pair>* pairs, const Frame& F, const Axis& s, Real dm, bool stiff,
                  const Kin& k, int anchor) {
  Moving P0 = follow(F, s.p, s.pd, s.pdd, s.cols, true, k);
  Mass e;
  e.m = dm;
  e.x = P0.x;
  e.v = P0.v;
  e.a = P0.a;
  e.w = F.w;
  e.dw = F.dw;
  e.I = M3::Zero();
  e.Jx = P0.J;
  e.Jw = F.Jw;
  e.anchor = anchor;
  e.rigid = true;
  out.push_back(std::move(e));
  if (!stiff) return P0;
  if (!pairs) throw std::logic_error("reference::masses: a stiffened unit needs its pairs");
  const V3 ex = V3::UnitX();
  const Moving Pr = follow(F, ex * s.p.x(), V3::Zero(), V3::Zero(), {}, true, k);
  const Moving Pc = follow(F, ex * s.c, ex * s.cd, ex * s.cdd, s.ccols, false, k);
  pairs->push_back(Pair{dm, Pr.x, Pr.v, Pr.a, Pc.x, Pc.v, Pc.a, Pr.J, Pc.J, anchor});
  P0.x -= Pc.x;
  P0.v -= Pc.v;
  P0.a -= Pc.a;
  if (k.jac) P0.J -= Pc.J;
  return P0;
}

/// Unit U's flexible body in its frame F (SPATIAL.md S3): the line mass m / L and the twist's
/// rotary elements iota dx e_x e_x^T (angular velocity omega_k + x_k tau') at the Gauss points, the
/// tip mass at x = L; returns the tip frame, at P_0(L) - P_c(L) (exact), turned
/// C_k R_z(v'(L)) R_y(-w'(L)) R_x(tau(L)).
Frame flexible_unit(std::vector<Mass>& out, std::vector<Pair>* pairs, const Frame& F, const UnitDesc& U, const Flex& f,
                    const Kin& k, int anchor) {
  const Real L = U.slewing.L, iota = U.slewing_w.torsional_inertia;
  const Quadrature& g = gauss_legendre();
  const int t0 = f.eta0 + f.nv + f.nw;
  for (std::size_t r = 0; r < g.x.size(); ++r) {
    point_mass(out, pairs, F, axis_at(f, L, static_cast<int>(r), k), U.slewing.m * g.w[r], f.stiffening, k, anchor);
    if (f.nt == 0) continue;
    Terms tau;
    for (int j = 0; j < f.nt; ++j) tau.emplace_back(t0 + j, twist_shape(j + 1, g.x[r], 0));
    add(out, turn(F, V3::UnitX(), tau, k), 0, V3::Zero(), V3(iota * L * g.w[r], 0, 0).asDiagonal(), k, -1, true);
  }
  const Moving tip =
      point_mass(out, pairs, F, axis_at(f, L, kGaussPoints, k), U.payload ? U.payload->mass : 0, f.stiffening, k, anchor);
  Frame T = F;
  T.D = tip.x;
  T.v = tip.v;
  T.a = tip.a;
  if (k.jac) T.JD = tip.J;
  Terms slope_v, slope_w, tau;
  for (int j = 0; j < f.nv; ++j) slope_v.emplace_back(f.eta0 + j, clamped_free(j + 1, 1, 1) / L);
  for (int j = 0; j < f.nw; ++j) slope_w.emplace_back(f.eta0 + f.nv + j, -clamped_free(j + 1, 1, 1) / L);
  for (int j = 0; j < f.nt; ++j) tau.emplace_back(t0 + j, twist_shape(j + 1, 1, 0));
  return turn(turn(turn(T, V3::UnitZ(), slope_v, k), V3::UnitY(), slope_w, k), V3::UnitX(), tau, k);
}

M3 across(Real m, Real L) { return V3(0, m * L * L / 12, m * L * L / 12).asDiagonal(); }

/// The platform: D_1 = (q0, q1, q2) (free), (q0 cos q1, q0 sin q1, q2) (orbit), C_1 = R_z(p) R_y(r) R_x(y).
Frame platform(Frame F, const Kin& k, bool orbit) {
  const Real p = k.q[3], r = k.q[4];
  const V3 u1 = V3::UnitZ(), u2 = rotation(V3::UnitZ(), p) * V3::UnitY(),
           u3 = rotation(V3::UnitZ(), p) * rotation(V3::UnitY(), r) * V3::UnitX();
  F.C = rotation(V3::UnitZ(), p) * rotation(V3::UnitY(), r) * rotation(V3::UnitX(), k.q[5]);
  const Real pd = k.qd[3], rd = k.qd[4], yd = k.qd[5];
  F.w = u1 * pd + u2 * rd + u3 * yd;
  F.dw = u1 * k.acc(3) + u2 * k.acc(4) + u3 * k.acc(5) + (u1 * pd).cross(u2) * rd + (u1 * pd + u2 * rd).cross(u3) * yd;
  M3 JD = M3::Identity();
  V3 cD = V3::Zero();   // D'' = JD q''_0 + cD
  if (orbit) {
    const Real r = k.q[0], t = k.q[1], ct = std::cos(t), st = std::sin(t);
    const V3 er(ct, st, 0), et(-st, ct, 0);
    JD.col(0) = er;
    JD.col(1) = r * et;
    cD = 2 * Real(k.qd[0]) * Real(k.qd[1]) * et - r * Real(k.qd[1]) * Real(k.qd[1]) * er;
    F.D = r * er + V3::UnitZ() * Real(k.q[2]);
  } else {
    for (int j = 0; j < 3; ++j) F.D[j] = k.q[j];
  }
  const V3 qd0(k.qd[0], k.qd[1], k.qd[2]), qdd0(k.acc(0), k.acc(1), k.acc(2));
  F.v = JD * qd0;
  F.a = JD * qdd0 + cD;
  if (k.jac) F.JD.leftCols(3) = JD;
  if (k.jac) {
    F.Jw.col(3) = u1;
    F.Jw.col(4) = u2;
    F.Jw.col(5) = u3;
  }
  return F;
}

// ---- the flexible platform (SPATIAL.md S2, S3; MODEL.md §2a)

/// A scalar f(q) of the coordinates `idx` with its gradient g and Hessian H there:
/// f' = g.q', f'' = g.q'' + q'^T H q' (the platform's axis at a point that moves with s).
struct Quantity {
  Real f = 0;
  std::vector<int> idx;
  Eigen::Matrix<Real, Eigen::Dynamic, 1> g;
  MatX H;
  explicit Quantity(const std::vector<int>& i)
      : idx(i), g(Eigen::Matrix<Real, Eigen::Dynamic, 1>::Zero(i.size())), H(MatX::Zero(i.size(), i.size())) {}
  Real rate(const Kin& k) const {
    Real r = 0;
    for (std::size_t a = 0; a < idx.size(); ++a) r += g[a] * k.qd[idx[a]];
    return r;
  }
  Real acc(const Kin& k) const {
    Real r = 0;
    for (std::size_t a = 0; a < idx.size(); ++a) {
      r += g[a] * k.acc(idx[a]);
      for (std::size_t b = 0; b < idx.size(); ++b) r += H(a, b) * k.qd[idx[a]] * k.qd[idx[b]];
    }
    return r;
  }
  void columns(Columns& cols, const V3& e) const {   // dp/dq_i += e df/dq_i
    for (std::size_t a = 0; a < idx.size(); ++a) cols.emplace_back(idx[a], e * g[a]);
  }
};

/// The free-free shapes at xi: d^o phi_j / dxi^o (o < 4) and the signed Gram matrix
/// G_ij = int_{1/2}^{xi} phi_i' phi_j' dxi' (the rule on [1/2, xi]: the foreshortening from the centre).
constexpr int kPlatformModes = 8;
struct BeamShapes {
  Real phi[4][kPlatformModes] = {};
  Real gram[kPlatformModes][kPlatformModes] = {};
};

BeamShapes beam_shapes(Real xi, int n) {
  if (n > kPlatformModes)
    throw std::out_of_range("reference: more than " + std::to_string(kPlatformModes) + " platform modes in a plane");
  BeamShapes b;
  const Quadrature& g = gauss_legendre();
  const Real h = xi - Real(0.5);
  for (int j = 0; j < n; ++j)
    for (int o = 0; o < 4; ++o) b.phi[o][j] = free_free(j + 1, xi, o);
  for (std::size_t r = 0; r < g.x.size(); ++r) {
    Real slope[kPlatformModes];
    for (int j = 0; j < n; ++j) slope[j] = free_free(j + 1, Real(0.5) + h * g.x[r], 1);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) b.gram[i][j] += g.w[r] * h * slope[i] * slope[j];
  }
  return b;
}

/// The beam's shapes at the rule's nodes, built once (a static's initialisation is thread-safe).
const std::vector<BeamShapes>& beam_nodes() {
  static const std::vector<BeamShapes> t = [] {
    std::vector<BeamShapes> r;
    for (Real xi : gauss_legendre().x) r.push_back(beam_shapes(xi, kPlatformModes));
    return r;
  }();
  return t;
}

/// The platform's axis at x = L (xi - 1/2), per plane d (v along y_1, w along z_1, eta_d their
/// modal coordinates): the deflection V_0,d = sum_j phi_j eta_dj, the slope V_1,d = sum_j phi_j' eta_dj / L,
/// the signed foreshortening C = sgn(x) c(x) = sum_d eta_d^T G eta_d / 2L; with s (index `s` >= 0:
/// x = s) along s too, d/ds = d/dxi / L, dC/ds = (V_1,v^2 + V_1,w^2) / 2.
struct BeamAxis {
  std::vector<Quantity> defl, slope;
  Quantity C;
};

BeamAxis beam_axis(const PlatformFlex& f, Real L, const BeamShapes& b, int s, const Kin& k) {
  std::vector<int> idx;
  for (int i = 0; i < f.size(); ++i) idx.push_back(f.eta0 + i);
  const int is = static_cast<int>(idx.size());   // s's place in idx
  if (s >= 0) idx.push_back(s);
  BeamAxis a{{Quantity(idx), Quantity(idx)}, {Quantity(idx), Quantity(idx)}, Quantity(idx)};
  const int n[2] = {f.nv, f.nw}, first[2] = {0, f.nv};
  auto sum = [&](int d, int o) {   // V_o,d = sum_j phi_j^(o) eta_dj / L^o
    Real v = 0;
    for (int j = 0; j < n[d]; ++j) v += b.phi[o][j] * k.q[f.eta0 + first[d] + j];
    return v / std::pow(L, o);
  };
  for (int d = 0; d < 2; ++d) {
    for (int o = 0; o < 2; ++o) {
      Quantity& V = o == 0 ? a.defl[d] : a.slope[d];
      V.f = sum(d, o);
      for (int j = 0; j < n[d]; ++j) V.g[first[d] + j] = b.phi[o][j] / std::pow(L, o);
      if (s < 0) continue;
      V.g[is] = sum(d, o + 1);
      for (int j = 0; j < n[d]; ++j)
        V.H(first[d] + j, is) = V.H(is, first[d] + j) = b.phi[o + 1][j] / std::pow(L, o + 1);
      V.H(is, is) = sum(d, o + 2);
    }
    if (!f.stiffening) continue;
    for (int i = 0; i < n[d]; ++i) {
      Real Gq = 0;
      for (int j = 0; j < n[d]; ++j) {
        Gq += b.gram[i][j] * k.q[f.eta0 + first[d] + j];
        a.C.H(first[d] + i, first[d] + j) = b.gram[i][j] / L;
      }
      a.C.f += k.q[f.eta0 + first[d] + i] * Gq / (2 * L);
      a.C.g[first[d] + i] = Gq / L;
      if (s < 0) continue;
      a.C.H(first[d] + i, is) = a.C.H(is, first[d] + i) = b.phi[1][i] / L * a.slope[d].f;
    }
    if (s < 0) continue;
    a.C.g[is] += a.slope[d].f * a.slope[d].f / 2;
    a.C.H(is, is) += a.slope[d].f * a.slope[d].g[is];
  }
  return a;
}

/// The frame turned about a (F's axes) by the angle t(q) (turn's with a Quantity).
Frame turn_by(const Frame& F, const V3& a_local, const Quantity& t, const Kin& k) {
  Frame G = F;
  const V3 a = F.C * a_local;
  const Real td = t.rate(k), tdd = t.acc(k);
  if (k.jac)
    for (std::size_t i = 0; i < t.idx.size(); ++i) G.Jw.col(t.idx[i]) += t.g[i] * a;
  G.C = F.C * rotation(a_local, t.f);
  G.w = F.w + a * td;
  G.dw = F.dw + a * tdd + F.w.cross(a) * td;
  return G;
}

/// The flexible platform's beam in F_1 (SPATIAL.md S2): the line mass m / L by the rule's points at
/// x = L (xi - 1/2), P_0 = D_1 + C_1 (x, v, w) with, stiffened, their pairs (P_c = C_1 sgn(x) c(x) e_x).
void flexible_platform(std::vector<Mass>& out, std::vector<Pair>* pairs, const Frame& F, const PlatformDesc& p,
                       const PlatformFlex& f, const Kin& k, int anchor) {
  const Real L = p.beam.L;
  const Quadrature& g = gauss_legendre();
  for (std::size_t r = 0; r < g.x.size(); ++r) {
    const BeamAxis b = beam_axis(f, L, beam_nodes()[r], -1, k);
    Axis s;
    s.p = V3(L * (g.x[r] - Real(0.5)), b.defl[0].f, b.defl[1].f);
    for (int d = 0; d < 2; ++d) {
      s.pd[d + 1] = b.defl[d].rate(k);
      s.pdd[d + 1] = b.defl[d].acc(k);
      b.defl[d].columns(s.cols, V3::Unit(d + 1));
    }
    s.c = b.C.f;
    s.cd = b.C.rate(k);
    s.cdd = b.C.acc(k);
    b.C.columns(s.ccols, V3::UnitX());
    point_mass(out, pairs, F, s, p.beam.m * g.w[r], f.stiffening, k, anchor);
  }
}

/// The attachment of the base at the platform's deformed point s (SPATIAL.md S3):
/// D = D_1 + C_1 (s - sgn(s) c(s), v(s), w(s)) (exact), C_a = C_1 R_z(v'(s)) R_y(-w'(s)).
Frame platform_attachment(const Frame& F, const PlatformDesc& p, const PlatformFlex& f, int s, const Kin& k) {
  const Real L = p.beam.L, x = k.q[s];
  const BeamAxis b = beam_axis(f, L, beam_shapes(x / L + Real(0.5), std::max(f.nv, f.nw)), s, k);
  Quantity X = b.C;   // s - C
  X.f = x - X.f;
  X.g = -X.g;
  X.g[X.idx.size() - 1] += 1;
  X.H = -X.H;
  const V3 pos(X.f, b.defl[0].f, b.defl[1].f), vel(X.rate(k), b.defl[0].rate(k), b.defl[1].rate(k)),
      acc(X.acc(k), b.defl[0].acc(k), b.defl[1].acc(k));
  Columns cols;
  X.columns(cols, V3::UnitX());
  b.defl[0].columns(cols, V3::UnitY());
  b.defl[1].columns(cols, V3::UnitZ());
  const Moving D = follow(F, pos, vel, acc, cols, true, k);
  Frame T = F;
  T.D = D.x;
  T.v = D.v;
  T.a = D.a;
  if (k.jac) T.JD = D.J;
  Quantity w = b.slope[1];   // -w'(s)
  w.f = -w.f;
  w.g = -w.g;
  w.H = -w.H;
  return turn_by(turn_by(T, V3::UnitZ(), b.slope[0], k), V3::UnitY(), w, k);
}

}   // namespace

std::vector<Mass> masses(const Model& m, const double* q, const double* qd, const long double* qdd, bool jacobians,
                         std::vector<Anchor>* anchors, std::vector<Pair>* pairs) {
  const Kin k{q, qd, qdd, jacobians, m.n};
  if (pairs) pairs->clear();
  const SystemDesc& d = m.desc;
  std::vector<Mass> out;
  std::vector<Anchor> points;
  auto anchor = [&](const Frame& F) {
    points.push_back(Anchor{F.D, F.JD});
    return static_cast<int>(points.size()) - 1;
  };
  Frame F;
  if (jacobians) F.JD = F.Jw = MatX::Zero(3, m.n);
  int base_s = -1;
  if (m.free_root) {
    F = platform(F, k, m.orbit);
    const PlatformDesc& p = *d.platform;
    const int a1 = anchor(F);
    const bool flexible = m.platform.kernel != nullptr;
    if (flexible)
      flexible_platform(out, pairs, F, p, m.platform, k, a1);
    else
      add(out, F, p.beam.m, V3::Zero(), across(p.beam.m, p.beam.L), k, a1, false, p.beam.L);
    add(out, F, p.hub.mass, V3::Zero(), V3(p.hub.inertia[0], p.hub.inertia[1], p.hub.inertia[2]).asDiagonal(), k, a1,
        true);
    for (int i = 6; i < m.n; ++i)
      if (m.coords[i].name == "s") base_s = i;
    // no s (no units): the base mass at D_1, as Model::build has it
    F = flexible && base_s >= 0 ? platform_attachment(F, p, m.platform, base_s, k) : move(F, V3::Zero(), base_s, k);
    add(out, F, d.base.mass, V3::Zero(), M3::Zero(), k, anchor(F), true);
  }
  for (std::size_t u = 0; u < d.units.size(); ++u) {
    const UnitDesc& U = d.units[u];
    const V3 a(U.joint.axis[0], U.joint.axis[1], U.joint.axis[2]);
    const int ia = m.alpha(u), ib = m.beta(u), il = m.length(u);
    const int ak = anchor(F);   // D_k: the unit's material is expanded about it
    add(out, F, U.joint.mass, V3::Zero(), M3::Zero(), k, ak, true);
    const Frame rotor = turn(F, a, {{ia, 1}}, k);
    add(out, rotor, 0, V3::Zero(), U.joint.rotor_inertia * a.normalized() * a.normalized().transpose(), k, -1, true);
    const Frame unit = ib >= 0 ? turn(F, a, {{ia, 1}, {ib, 1}}, k) : rotor;
    if (m.unit_flex[u] >= 0) {
      F = flexible_unit(out, pairs, unit, U, m.flex[m.unit_flex[u]], k, ak);
      if (U.payload) {   // its mass is the tip's point; its rotary inertia turns with the tip frame
        const Payload& P = *U.payload;
        add(out, F, 0, V3::Zero(), V3(P.inertia_x, P.inertia_y, P.inertia).asDiagonal(), k, ak, true);
      }
      continue;
    }
    const Real Ls = U.slewing.L;
    add(out, unit, U.slewing.m, V3(Ls / 2, 0, 0), across(U.slewing.m, Ls), k, ak, false, Ls);
    const Frame tip = move(unit, V3::Zero(), il, k);   // x = l along x_k (or L_s below)
    const Frame end = il >= 0 ? tip : move(unit, V3(Ls, 0, 0), -1, k);
    if (il >= 0) {
      const Real Ld = U.deployable->L;
      add(out, end, U.deployable->m, V3(-Ld / 2, 0, 0), across(U.deployable->m, Ld), k, ak, false, Ld);
    }
    if (U.payload) {
      const Payload& P = *U.payload;
      add(out, end, P.mass, V3::Zero(), V3(P.inertia_x, P.inertia_y, P.inertia).asDiagonal(), k, ak, true);
    }
    F = end;
  }
  if (anchors) *anchors = std::move(points);
  return out;
}

namespace {

/// A flexible platform's 1/2 int EI v''^2 + EI_w w''^2 dx by the rule's points, added to grad.
Real platform_springs(const Model& m, const double* q, Eigen::Matrix<Real, Eigen::Dynamic, 1>* grad) {
  const PlatformFlex& f = m.platform;
  if (!f.kernel) return 0;
  const PlatformDesc& p = *m.desc.platform;
  const Real L = p.beam.L, EI[2] = {p.beam.EI, p.EI_w};
  const int n[2] = {f.nv, f.nw}, first[2] = {f.eta0, f.eta0 + f.nv};
  const Quadrature& g = gauss_legendre();
  Real V = 0;
  for (std::size_t r = 0; r < g.x.size(); ++r) {
    for (int d = 0; d < 2; ++d) {   // K dx (v'')^2 / 2, v'' = sum_j phi_j'' eta_j / L^2
      const Real K = EI[d] * L * g.w[r];
      Real curv = 0;
      for (int j = 0; j < n[d]; ++j) curv += beam_nodes()[r].phi[2][j] / (L * L) * q[first[d] + j];
      V += K * curv * curv / 2;
      if (grad)
        for (int j = 0; j < n[d]; ++j) (*grad)[first[d] + j] += K * curv * beam_nodes()[r].phi[2][j] / (L * L);
    }
  }
  return V;
}

}   // namespace

Real springs(const Model& m, const double* q, Eigen::Matrix<Real, Eigen::Dynamic, 1>* grad) {
  Real V = 0;
  if (grad) grad->setZero(m.n);
  // one quadratic term r^2 K / 2, r = sum_i dr_i q_i
  auto term = [&](Real K, const Terms& r) {
    Real value = 0;
    for (const auto& [i, w] : r) value += w * q[i];
    V += K * value * value / 2;
    if (grad)
      for (const auto& [i, w] : r) (*grad)[i] += K * value * w;
  };
  for (std::size_t u = 0; u < m.desc.units.size(); ++u) {
    const UnitDesc& U = m.desc.units[u];
    if (m.beta(u) >= 0) term(U.joint.stiffness, {{m.beta(u), 1}});
    if (m.unit_flex[u] < 0) continue;
    const Flex& f = m.flex[m.unit_flex[u]];
    const Real L = U.slewing.L;
    const Quadrature& g = gauss_legendre();
    for (std::size_t r = 0; r < g.x.size(); ++r) {   // v'', w'' and tau' at x = xi L
      Terms v, w, tau;
      for (int j = 0; j < f.nv; ++j) v.emplace_back(f.eta0 + j, clamped_free(j + 1, g.x[r], 2) / (L * L));
      for (int j = 0; j < f.nw; ++j) w.emplace_back(f.eta0 + f.nv + j, clamped_free(j + 1, g.x[r], 2) / (L * L));
      for (int j = 0; j < f.nt; ++j) tau.emplace_back(f.eta0 + f.nv + f.nw + j, twist_shape(j + 1, g.x[r], 1) / L);
      const Real dx = L * g.w[r];
      term(U.slewing.EI * dx, v);
      term(U.slewing_w.EI_w * dx, w);
      term(U.slewing_w.GJ * dx, tau);
    }
  }
  return V + platform_springs(m, q, grad);
}

Eigen::Matrix<Real, Eigen::Dynamic, 1> dampers(const Model& m, const double* qd) {
  Eigen::Matrix<Real, Eigen::Dynamic, 1> f = Eigen::Matrix<Real, Eigen::Dynamic, 1>::Zero(m.n);
  for (std::size_t u = 0; u < m.desc.units.size(); ++u)
    if (m.beta(u) >= 0) f[m.beta(u)] += Real(m.desc.units[u].joint.damping) * qd[m.beta(u)];
  for (const Flex& fl : m.flex)
    for (int j = 0; j < fl.size(); ++j) f[fl.eta0 + j] += Real(fl.damping[j]) * qd[fl.eta0 + j];
  const PlatformFlex& p = m.platform;
  for (int j = 0; j < p.size(); ++j) f[p.eta0 + j] += Real(p.damping[j]) * qd[p.eta0 + j];
  return f;
}

Moments moments(const std::vector<Mass>& es, const std::vector<Pair>& pairs) {
  Moments r;
  for (const Mass& e : es) {
    r.m += e.m;
    r.x += e.m * e.x;
    r.v += e.m * e.v;
    r.a += e.m * e.a;
  }
  for (const Pair& p : pairs) {
    r.x -= p.m * p.xc;
    r.v -= p.m * p.vc;
    r.a -= p.m * p.ac;
  }
  return r;
}

Real energy_rate(const Model& m, const double* q, const double* qd, const long double* qdd) {
  Real rate = 0;
  const V3 g = m.gravity.cast<Real>();
  std::vector<Pair> pairs;
  for (const Mass& e : masses(m, q, qd, qdd, false, nullptr, &pairs))
    rate += e.m * e.v.dot(e.a - g) + e.w.dot(e.I * e.dw);
  for (const Pair& p : pairs) rate -= p.m * (p.vr.dot(p.ac) + p.vc.dot(p.ar - g));   // d/dt (-m P_r'.P_c' + m g.P_c)
  Real Vg;
  Eigen::Matrix<Real, Eigen::Dynamic, 1> Qg, dVs;
  earth_field(m, q, Vg, Qg);   // dV/dt = -Q . q'
  springs(m, q, &dVs);
  for (int j = 0; j < m.n; ++j) rate += (dVs[j] - Qg[j]) * qd[j];
  return rate;
}

void momentum_rates(const Model& m, const double* q, const double* qd, const long double* qdd, V3& dH, V3& dP) {
  std::vector<Pair> pairs;
  const std::vector<Mass> es = masses(m, q, qd, qdd, false, nullptr, &pairs);
  const Moments c = moments(es, pairs);
  dP = c.a;
  // about the origin d/dt (sum I w + m x x x' - m (P_r x P_c' + P_c x P_r')), the velocities' own
  // products vanishing; about the mass centre less d/dt (X x V) / m = X x A / m
  dH = -c.x.cross(c.a) / c.m;
  for (const Mass& e : es) dH += e.I * e.dw + e.w.cross(e.I * e.w) + e.m * e.x.cross(e.a);
  for (const Pair& p : pairs) dH -= p.m * (p.xr.cross(p.ac) + p.xc.cross(p.ar));
}

}   // namespace flexsim::spatial::reference
