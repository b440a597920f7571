// The spatial model's kinematics in long double, inertial components, from the description
// (flexsim/spatial/reference.hpp): frames composed joint by joint with their Jacobians,
//   revolute about a (parent frame) by theta:  omega = omega_p + C_p a theta',
//                                              omega' = omega'_p + C_p a theta'' + omega_p x C_p a theta'
//   point rho = C_p p (+ q C_p e_x):           D' = D'_p + omega_p x rho (+ C_p e_x q')
//                                              D'' = D''_p + omega'_p x rho + omega_p x (omega_p x rho)
//                                                    (+ C_p e_x q'' + 2 omega_p x C_p e_x q')
// and the free platform's z-y-x angles by their inertial axes e_z, R_z(p) e_y, R_z(p) R_y(r) e_x.
// Mass elements carry their own mass centre and inertia about it (line masses m L^2 / 12 across).
#include "flexsim/spatial/reference.hpp"

#include <Eigen/Geometry>
#include <cmath>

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

/// The frame turned by the sum of coordinates `idx` about a (in F's axes).
Frame turn(const Frame& F, const V3& a_local, std::initializer_list<int> idx, const Kin& k) {
  Frame G = F;
  const V3 a = F.C * a_local.normalized();
  Real t = 0, td = 0, tdd = 0;
  for (int i : idx) {
    t += k.q[i];
    td += k.qd[i];
    tdd += k.acc(i);
    if (k.jac) G.Jw.col(i) += a;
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
                         std::vector<Anchor>* anchors) {
  const Kin k{q, qd, qdd, jacobians, m.n};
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
    const Frame rotor = turn(F, a, {ia}, k);
    add(out, rotor, 0, V3::Zero(), U.joint.rotor_inertia * a.normalized() * a.normalized().transpose(), k, -1, true);
    const Frame unit = ib >= 0 ? turn(F, a, {ia, ib}, k) : rotor;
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

Real energy_rate(const Model& m, const double* q, const double* qd, const long double* qdd) {
  Real rate = 0;
  const V3 g = m.gravity.cast<Real>();
  for (const Mass& e : masses(m, q, qd, qdd, false)) rate += e.m * e.v.dot(e.a - g) + e.w.dot(e.I * e.dw);
  Real Vg;
  Eigen::Matrix<Real, Eigen::Dynamic, 1> Qg;
  earth_field(m, q, Vg, Qg);   // dV/dt = -Q . q'
  for (int j = 0; j < m.n; ++j) rate -= Qg[j] * qd[j];
  for (std::size_t u = 0; u < m.desc.units.size(); ++u) {
    const int b = m.beta(u);
    if (b >= 0) rate += Real(m.desc.units[u].joint.stiffness) * q[b] * qd[b];
  }
  return rate;
}

void momentum_rates(const Model& m, const double* q, const double* qd, const long double* qdd, V3& dH, V3& dP) {
  const std::vector<Mass> es = masses(m, q, qd, qdd, false);
  Real M = 0;
  V3 xc = V3::Zero(), ac = V3::Zero();
  for (const Mass& e : es) {
    M += e.m;
    xc += e.m * e.x;
    ac += e.m * e.a;
  }
  dP = ac;
  xc /= M;
  ac /= M;
  dH.setZero();   // d/dt sum I w + m (x - x_c) x (v - v_c): the (v - v_c) x (v - v_c) terms vanish
  for (const Mass& e : es) dH += e.I * e.dw + e.w.cross(e.I * e.w) + e.m * (e.x - xc).cross(e.a - ac);
}

}   // namespace flexsim::spatial::reference
