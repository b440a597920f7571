#include "flexsim/energy.hpp"

#include <cmath>

#include "flexsim/kinematics.hpp"

namespace flexsim {

EnergyTerms energy(const Model& m, Workspace& ws, const double* q, const double* qd, const OrbitDeviation* dev) {
  kinematics(m, ws, q, qd);
  EnergyTerms out;
  const bool orbit = m.env == EnvType::Orbit;
  // Orbit deviation of the platform frame, with the reference taken at the current true
  // anomaly theta: dD_1 = dr (c, s),  dD'_1 = dr' (c, s) + (dr n0 + r0 dtheta' + dr dtheta') (-s, c).
  Eigen::Vector2d e_r(1, 0), e_t(0, 1), dD1(0, 0), dDd1(0, 0), Vref(0, 0);
  if (orbit) {
    OrbitDeviation d;
    if (dev) {
      d = *dev;
    } else {
      d.dr = q[0] - m.r0;
      d.dr_t = qd[0];
      d.dtheta_t = qd[1] - m.n0;
    }
    e_r = Eigen::Vector2d(std::cos(q[1]), std::sin(q[1]));
    e_t = Eigen::Vector2d(-e_r[1], e_r[0]);
    dD1 = d.dr * e_r;
    dDd1 = d.dr_t * e_r + (d.dr * m.n0 + m.r0 * d.dtheta_t + d.dr * d.dtheta_t) * e_t;
    Vref = m.r0 * m.n0 * e_t;
  }
  const int N = static_cast<int>(m.bodies.size());
  for (int i = 0; i < N; ++i) {
    const Body& b = m.bodies[i];
    const generated::BodyKernel& k = *b.kernel;
    BodyWork& w = ws.bodies[i];
    const double* z = w.qt.data() + 2;
    w.shape_integrals(b);
    generated::BodyEnergy e{};
    k.energy(b.params, w.J.data(), z, w.cs, w.qtd.data() + 2, &e);
    if (b.payload) b.payload->energy(b.params, z, w.cs, w.qtd.data() + 2, &e);
    const generated::StiffeningKernel* st = b.stiffening;
    if (st) st->energy(b.params, w.Js.data(), z, w.cs, w.qtd.data() + 2, &e);
    const Eigen::Vector2d D = w.qt.head<2>(), Dd = w.qtd.head<2>();
    const Eigen::Vector2d prel(e.p_rel[0], e.p_rel[1]);
    const double T_rel = Dd.dot(prel) + e.T_int;   // T - m |D'|^2 / 2
    double V_tidal = 0, Vg = 0;
    double dVg[kMaxN];   // the gravity kernels' gradient, not needed here
    switch (m.gravity) {
      case GravityModel::Gradient:
        (b.payload ? b.payload->gravity_gradient : k.gravity_gradient)(b.params, m.mu, w.J.data(), w.dJ.data(),
                                                                       D.data(), z, w.cs, &V_tidal, dVg);
        if (st) st->gravity_gradient(b.params, m.mu, w.Js.data(), w.dJs.data(), D.data(), z, w.cs, &V_tidal, dVg);
        Vg = -m.mu * e.m / D.norm() + V_tidal;
        break;
      case GravityModel::Uniform:
        (b.payload ? b.payload->gravity_uniform : k.gravity_uniform)(b.params, m.g, w.J.data(), w.dJ.data(), D.data(),
                                                                     z, w.cs, &Vg, dVg);
        if (st) st->gravity_uniform(b.params, m.g, w.Js.data(), w.dJs.data(), D.data(), z, w.cs, &Vg, dVg);
        V_tidal = Vg;
        break;
      default:
        break;
    }
    out.mass += e.m;
    out.T += 0.5 * e.m * Dd.squaredNorm() + T_rel;
    out.V_g += Vg;
    out.V_e += e.V_e;
    if (orbit) {
      const Eigen::Vector2d dD = dD1 + w.D_rel, dDd = dDd1 + w.Dd_rel;
      // |D|^2 - r0^2 = 2 D_ref.dD + |dD|^2 with D_ref = r0 e_r
      const double rr = D.norm();
      const double dr = (2 * m.r0 * e_r.dot(dD) + dD.squaredNorm()) / (rr + m.r0);
      out.E_rel +=
          e.m * Vref.dot(dDd) + 0.5 * e.m * dDd.squaredNorm() + T_rel + m.mu * e.m * dr / (rr * m.r0) + V_tidal + e.V_e;
    }
  }
  if (orbit) {
    out.E_ref = -m.mu * out.mass / (2 * m.r0);
  } else {
    out.E_rel = out.T + out.V_g + out.V_e;
  }
  return out;
}

}   // namespace flexsim
