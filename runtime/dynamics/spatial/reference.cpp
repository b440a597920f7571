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
// A flexible telescopic unit's (telescopic_unit): the same at each segment's material x = x0 + chi l + L xi_r
// (the deployable's sliding with l), p, c, tau and the tip's angles v'(l) = sum phi_j'(1) delta_j / l, ...
// functions of (l, eta) through xi = x / l, their rates and columns exact as Jets along q(t).
#include "flexsim/spatial/reference.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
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

/// An angle t(q) with its rates and its gradient (i, dt/dq_i).
struct Angle {
  Real t = 0, td = 0, tdd = 0;
  Terms grad;
};

/// The frame turned by the angle A about a (in F's axes).
Frame turn(const Frame& F, const V3& a_local, const Angle& A, const Kin& k) {
  Frame G = F;
  const V3 a = F.C * a_local.normalized();
  if (k.jac)
    for (const auto& [i, w] : A.grad) G.Jw.col(i) += w * a;
  G.C = F.C * rotation(a_local, A.t);
  G.w = F.w + a * A.td;
  G.dw = F.dw + a * A.tdd + F.w.cross(a) * A.td;
  return G;
}

/// The frame turned by the angle sum_i w_i q_i about a (in F's axes).
Frame turn(const Frame& F, const V3& a_local, const Terms& terms, const Kin& k) {
  Angle A;
  for (const auto& [i, w] : terms) {
    A.t += w * k.q[i];
    A.td += w * k.qd[i];
    A.tdd += w * k.acc(i);
  }
  A.grad = terms;
  return turn(F, a_local, A, k);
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
/// its pair (P_r = D_k + C_k x e_x, P_c = C_k c e_x; x moving with l on a deployable segment);
/// returns the exact point P_0 - P_c.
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
  Columns xcols;   // a deployable point's x = x0 + l slides with l
  for (const auto& [i, dp] : s.cols)
    if (dp.x() != 0) xcols.emplace_back(i, ex * dp.x());
  const Moving Pr = follow(F, ex * s.p.x(), ex * s.pd.x(), ex * s.pdd.x(), xcols, true, k);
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

// ---- A flexible telescopic unit (MODEL.md §1, SPATIAL.md S3): its material at x = x0 + chi l
// (slewing chi = 0, deployable chi = 1, sliding with l), its shapes in xi = x / l, so that each
// quantity of a material point is a function of (l, eta) at fixed material, carried as a Jet along
// a path q(t): its rates along q + t q' + t^2/2 q'', its columns along q + t e_i, both exact.

/// A quantity along a path q(t) to second order: its value, d/dt and d^2/dt^2 at t = 0.
struct Jet {
  Real v = 0, d = 0, dd = 0;
};
Jet operator+(const Jet& a, const Jet& b) { return {a.v + b.v, a.d + b.d, a.dd + b.dd}; }
Jet operator*(const Jet& a, const Jet& b) {
  return {a.v * b.v, a.d * b.v + a.v * b.d, a.dd * b.v + 2 * a.d * b.d + a.v * b.dd};
}
Jet operator*(Real s, const Jet& a) { return {s * a.v, s * a.d, s * a.dd}; }
Jet inverse(const Jet& a) {   // (1/a)' = -a'/a^2, (1/a)'' = 2 a'^2/a^3 - a''/a^2
  const Real i = 1 / a.v;
  return {i, -a.d * i * i, (2 * a.d * a.d * i - a.dd) * i * i};
}
/// f(x(t)) from f, f', f'' at x(0).
Jet compose(Real f0, Real f1, Real f2, const Jet& x) { return {f0, f1 * x.d, f2 * x.d * x.d + f1 * x.dd}; }

/// The path q(t): the motion (seed -1) or the direction e_seed.
struct Path {
  const Kin& k;
  int seed;
  Jet operator()(int i) const { return seed < 0 ? Jet{k.q[i], k.qd[i], k.acc(i)} : Jet{k.q[i], Real(i == seed), 0}; }
};

/// The shapes at one xi: d^r phi_j / dxi^r (r <= 4), the twist's (r <= 3) and, stiffened, the
/// slopes' Gram matrix G_ij(xi) = int_0^xi phi_i' phi_j' by the rule on [0, xi].
struct Station {
  Real phi[kTabulatedModes][5];
  Real twist[kMaxTorsionModes][4];
  Real gram[kTabulatedModes][kTabulatedModes];
  bool stiff = false;
};

Station station(const Flex& f, Real xi, bool stiff) {
  Station s;
  const int modes = std::max(f.nv, f.nw);
  if (modes > kTabulatedModes)
    throw std::out_of_range("reference: more than " + std::to_string(kTabulatedModes) + " bending modes");
  for (int j = 0; j < modes; ++j)
    for (int r = 0; r < 5; ++r) s.phi[j][r] = clamped_free(j + 1, xi, r);
  for (int j = 0; j < f.nt; ++j)
    for (int r = 0; r < 4; ++r) s.twist[j][r] = twist_shape(j + 1, xi, r);
  s.stiff = stiff;
  if (!stiff) return s;
  const Quadrature& g = gauss_legendre();
  Real slope[kGaussPoints][kTabulatedModes];
  for (int n = 0; n < kGaussPoints; ++n)
    for (int j = 0; j < modes; ++j) slope[n][j] = clamped_free(j + 1, g.x[n] * xi, 1);
  for (int i = 0; i < modes; ++i)
    for (int j = 0; j < modes; ++j) {
      s.gram[i][j] = 0;
      for (int n = 0; n < kGaussPoints; ++n) s.gram[i][j] += g.w[n] * xi * slope[n][i] * slope[n][j];
    }
  return s;
}

/// A material point's axis point (x, v, w), foreshortening c = sum delta_i delta_j G_ij(xi) / (2l)
/// (v and w), twist tau, slopes v_x, w_x = sum phi_j'(xi) delta_j / l, and curvatures v_xx, w_xx,
/// tau_x along the path P (xi = x / l moving with l).
struct PointJets {
  Jet x, v, w, c, tau, vx, wx, vxx, wxx, taux;
};

PointJets point_jets(const Flex& f, int il, Real x0, Real chi, const Station& s, const Path& P) {
  PointJets r;
  const Jet inv = inverse(P(il));
  r.x = Jet{x0, 0, 0} + chi * P(il);
  const Jet xi = r.x * inv;
  Jet* value[2] = {&r.v, &r.w};
  Jet* slope[2] = {&r.vx, &r.wx};
  Jet* curvature[2] = {&r.vxx, &r.wxx};
  const int n_modes[2] = {f.nv, f.nw}, first[2] = {f.eta0, f.eta0 + f.nv};   // v along y_k, w along z_k
  Jet c;
  for (int d = 0; d < 2; ++d) {
    Jet sl, cu;
    for (int j = 0; j < n_modes[d]; ++j) {
      const Jet q = P(first[d] + j);
      const Real* p = s.phi[j];
      *value[d] = *value[d] + compose(p[0], p[1], p[2], xi) * q;
      sl = sl + compose(p[1], p[2], p[3], xi) * q;
      cu = cu + compose(p[2], p[3], p[4], xi) * q;
      for (int b = 0; s.stiff && b < n_modes[d]; ++b) {   // G_jb(xi(t)), dG_jb/dxi = phi_j' phi_b'
        const Real* pb = s.phi[b];
        const Jet G{s.gram[j][b], p[1] * pb[1] * xi.d,
                    (p[2] * pb[1] + p[1] * pb[2]) * xi.d * xi.d + p[1] * pb[1] * xi.dd};
        c = c + G * q * P(first[d] + b);
      }
    }
    *slope[d] = sl * inv;
    *curvature[d] = cu * inv * inv;
  }
  r.c = Real(0.5) * c * inv;
  Jet tx;
  for (int j = 0; j < f.nt; ++j) {
    const Jet q = P(f.eta0 + f.nv + f.nw + j);
    const Real* t = s.twist[j];
    r.tau = r.tau + compose(t[0], t[1], t[2], xi) * q;
    tx = tx + compose(t[1], t[2], t[3], xi) * q;
  }
  r.taux = tx * inv;
  return r;
}

/// One material point of a telescopic unit at x = x0 + chi l: its axis (p, c with their rates
/// and columns in l and eta), its twist and its slopes as angles.
struct TelePoint {
  Axis axis;
  Angle tau, vx, wx;
};

TelePoint tele_point(const Flex& f, int il, Real x0, Real chi, bool stiff, const Kin& k) {
  const Real l = k.q[il];
  const Station s = station(f, (x0 + chi * l) / l, stiff);
  const PointJets m = point_jets(f, il, x0, chi, s, Path{k, -1});
  TelePoint t;
  t.axis.p = V3(m.x.v, m.v.v, m.w.v);
  t.axis.pd = V3(m.x.d, m.v.d, m.w.d);
  t.axis.pdd = V3(m.x.dd, m.v.dd, m.w.dd);
  t.axis.c = m.c.v;
  t.axis.cd = m.c.d;
  t.axis.cdd = m.c.dd;
  t.tau = Angle{m.tau.v, m.tau.d, m.tau.dd, {}};
  t.vx = Angle{m.vx.v, m.vx.d, m.vx.dd, {}};
  t.wx = Angle{m.wx.v, m.wx.d, m.wx.dd, {}};
  if (!k.jac) return t;
  for (int i = -1; i < f.size(); ++i) {   // l, then eta
    const int c = i < 0 ? il : f.eta0 + i;
    const PointJets g = point_jets(f, il, x0, chi, s, Path{k, c});
    t.axis.cols.emplace_back(c, V3(g.x.d, g.v.d, g.w.d));
    if (stiff) t.axis.ccols.emplace_back(c, V3(g.c.d, 0, 0));
    t.tau.grad.emplace_back(c, g.tau.d);
    t.vx.grad.emplace_back(c, g.vx.d);
    t.wx.grad.emplace_back(c, g.wx.d);
  }
  return t;
}

/// A telescopic unit's two segments: material at x = x0 + chi l + L xi, xi in [0, 1].
struct Material {
  Real m, L, x0, chi, iota, EI, EI_w, GJ;
  bool stiff;
};

std::array<Material, 2> materials(const UnitDesc& U) {
  const Segment &s = U.slewing, &d = *U.deployable;
  const SegmentW &sw = U.slewing_w, &dw = U.deployable_w;
  return {Material{s.m, s.L, 0, 0, sw.torsional_inertia, s.EI, sw.EI_w, sw.GJ, s.stiffening != 0},
          Material{d.m, d.L, -d.L, 1, dw.torsional_inertia, d.EI, dw.EI_w, dw.GJ, d.stiffening != 0}};
}

/// Unit U's flexible telescopic body in its frame F: each segment's line mass and twist's rotary
/// elements at its own Gauss points (the deployable's on [l - L_d, l], moving with l; both where
/// they overlap), the payload's point at x = l moving with the deployable (its stiffening flag, as
/// the planar attachment's); returns the tip frame at P_0(l) - P_c(l), turned C_k R_z(v'(l))
/// R_y(-w'(l)) R_x(tau(l)) (v'(l) = sum phi_j'(1) delta_j / l: not linear in q).
Frame telescopic_unit(std::vector<Mass>& out, std::vector<Pair>* pairs, const Frame& F, const UnitDesc& U,
                      const Flex& f, int il, const Kin& k, int anchor) {
  const Quadrature& g = gauss_legendre();
  for (const Material& s : materials(U))
    for (std::size_t r = 0; r < g.x.size(); ++r) {
      const TelePoint t = tele_point(f, il, s.x0 + s.L * g.x[r], s.chi, s.stiff, k);
      point_mass(out, pairs, F, t.axis, s.m * g.w[r], s.stiff, k, anchor);
      if (f.nt > 0)
        add(out, turn(F, V3::UnitX(), t.tau, k), 0, V3::Zero(), V3(s.iota * s.L * g.w[r], 0, 0).asDiagonal(), k, -1,
            true);
    }
  const bool stiff = U.deployable->stiffening != 0;
  TelePoint t = tele_point(f, il, 0, 1, stiff, k);
  const Moving tip = point_mass(out, pairs, F, t.axis, U.payload ? U.payload->mass : 0, stiff, k, anchor);
  Frame T = F;
  T.D = tip.x;
  T.v = tip.v;
  T.a = tip.a;
  if (k.jac) T.JD = tip.J;
  Angle minus_wx{-t.wx.t, -t.wx.td, -t.wx.tdd, {}};
  for (const auto& [i, w] : t.wx.grad) minus_wx.grad.emplace_back(i, -w);
  return turn(turn(turn(T, V3::UnitZ(), t.vx, k), V3::UnitY(), minus_wx, k), V3::UnitX(), t.tau, k);
}

/// A telescopic unit's 1/2 int EI v_xx^2 + EI_w w_xx^2 + GJ tau_x^2 dx over each segment's
/// material (its Gauss points moving with l, dx = L w_r): V and its gradient in (l, eta).
void telescopic_springs(const Model& m, int u, const double* q, Real& V, Eigen::Matrix<Real, Eigen::Dynamic, 1>* grad) {
  const UnitDesc& U = m.desc.units[u];
  const Flex& f = m.flex[m.unit_flex[u]];
  const int il = m.length(u);
  const Kin k{q, nullptr, nullptr, true, m.n};
  const Quadrature& g = gauss_legendre();
  for (const Material& s : materials(U))
    for (std::size_t r = 0; r < g.x.size(); ++r) {
      const Real x0 = s.x0 + s.L * g.x[r], dx = s.L * g.w[r];
      const Station st = station(f, (x0 + s.chi * q[il]) / q[il], false);
      const PointJets e = point_jets(f, il, x0, s.chi, st, Path{k, il});
      V += dx * (s.EI * e.vxx.v * e.vxx.v + s.EI_w * e.wxx.v * e.wxx.v + s.GJ * e.taux.v * e.taux.v) / 2;
      if (!grad) continue;
      for (int i = -1; i < f.size(); ++i) {
        const int c = i < 0 ? il : f.eta0 + i;
        const PointJets d = c == il ? e : point_jets(f, il, x0, s.chi, st, Path{k, c});
        (*grad)[c] += dx * (s.EI * e.vxx.v * d.vxx.d + s.EI_w * e.wxx.v * d.wxx.d + s.GJ * e.taux.v * d.taux.d);
      }
    }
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
    add(out, F, p.beam.m, V3::Zero(), across(p.beam.m, p.beam.L), k, a1, false, p.beam.L);
    add(out, F, p.hub.mass, V3::Zero(), V3(p.hub.inertia[0], p.hub.inertia[1], p.hub.inertia[2]).asDiagonal(), k, a1,
        true);
    for (int i = 6; i < m.n; ++i)
      if (m.coords[i].name == "s") base_s = i;
    F = move(F, V3::Zero(), base_s, k);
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
      const Flex& fl = m.flex[m.unit_flex[u]];
      F = il >= 0 ? telescopic_unit(out, pairs, unit, U, fl, il, k, ak) : flexible_unit(out, pairs, unit, U, fl, k, ak);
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
    if (m.length(u) >= 0) {
      telescopic_springs(m, static_cast<int>(u), q, V, grad);
      continue;
    }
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
  return V;
}

Eigen::Matrix<Real, Eigen::Dynamic, 1> dampers(const Model& m, const double* qd) {
  Eigen::Matrix<Real, Eigen::Dynamic, 1> f = Eigen::Matrix<Real, Eigen::Dynamic, 1>::Zero(m.n);
  for (std::size_t u = 0; u < m.desc.units.size(); ++u)
    if (m.beta(u) >= 0) f[m.beta(u)] += Real(m.desc.units[u].joint.damping) * qd[m.beta(u)];
  for (const Flex& fl : m.flex)
    for (int j = 0; j < fl.size(); ++j) f[fl.eta0 + j] += Real(fl.damping[j]) * qd[fl.eta0 + j];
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
