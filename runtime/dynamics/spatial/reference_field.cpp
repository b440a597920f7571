// The Earth's potential and its generalized forces for the dense reference, in long double, from
// the elements and anchors of reference.cpp (inertial components, the Earth at the origin):
// gradient: per anchor P (a body frame's origin) the moments of its elements, rho = x_e - P,
//   m = sum m_e,  h = sum m_e rho,  S = sum m_e rho rho^T + S_e (line masses: S_e = tr(I_e)/2 - I_e),
//   V = -mu (m / R - P.h / R^3 + (3 P^T S P - R^2 tr S) / (2 R^5)),   R = |P|,
// a rigid inertia by the same with m = h = 0 about its own centre x_e (MacCullagh);
// Q_j = -(dV/dP . JP_j + dV/dh . dh_j + dV/dS : dS_j), with dh_j = sum m_e (Jx_e - JP)_j,
// dS_j = sum m_e (drho rho^T + rho drho^T) + [w_j]x S_e - S_e [w_j]x (w_j = Jw_e's column j):
// the expansion's derivatives exact, no differences.
// exact: -mu m / |x| of every point, a line mass by 4-point Gauss-Legendre along x_e + t half
// (the point's Jacobian Jx_e - t [half]x Jw_e), rigid inertias as above.
// A stiffened element's point P_0 - P_c (reference.hpp's Pair) to second order in the deflection
// (MODEL.md §2a: P_c only times the rigid P_r): gradient, its group's h - m P_c and
// S - m (rho_r P_c^T + P_c rho_r^T), rho_r = P_r - P; exact, -grad(-mu m / |x|) at P_r . P_c,
// V = -mu m P_r.P_c / |P_r|^3.
#include <Eigen/Geometry>
#include <cmath>

#include "flexsim/spatial/reference.hpp"

namespace flexsim::spatial::reference {

namespace {

using VecX = Eigen::Matrix<Real, Eigen::Dynamic, 1>;

M3 cross_matrix(const V3& r) {
  M3 R;
  R << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
  return R;
}

/// Moments about an expansion point and their derivatives along q (3 x n, and n 3 x 3).
struct Group {
  Real m = 0;
  V3 h = V3::Zero();
  M3 S = M3::Zero();
  MatX dh;
  std::vector<M3> dS;
  Group(int n) : dh(MatX::Zero(3, n)), dS(n, M3::Zero()) {}
};

/// S_e of an inertia about its centre, and its rates [w]x S - S [w]x along q.
void add_second_moment(Group& g, const Mass& e) {
  const M3 Se = (e.I.trace() / 2) * M3::Identity() - e.I;
  g.S += Se;
  for (std::size_t j = 0; j < g.dS.size(); ++j) {
    const M3 W = cross_matrix(V3(e.Jw.col(j)));
    g.dS[j] += W * Se - Se * W;
  }
}

/// V of the group about P (Jacobian JP), and Q -= dV/dq.
Real expansion(Real mu, const V3& P, const MatX& JP, const Group& g, VecX& Q) {
  const Real R2 = P.squaredNorm(), R = std::sqrt(R2), iR3 = 1 / (R * R2), iR5 = iR3 / R2;
  const Real trS = g.S.trace(), PSP = P.dot(g.S * P);
  const V3 dVdh = mu * iR3 * P;
  const M3 dVdS = -mu * iR5 / 2 * (3 * P * P.transpose() - R2 * M3::Identity());
  const V3 dVdP = -mu * (-g.m * iR3 * P - iR3 * g.h + 3 * iR5 * P.dot(g.h) * P + iR5 * (3 * g.S * P - trS * P) -
                         Real(2.5) * iR5 / R2 * (3 * PSP - R2 * trS) * P);
  for (int j = 0; j < Q.size(); ++j) {
    Q[j] -= dVdP.dot(V3(JP.col(j))) + dVdh.dot(V3(g.dh.col(j))) + (dVdS.cwiseProduct(g.dS[j])).sum();
  }
  return -mu * (g.m / R - P.dot(g.h) * iR3 + (3 * PSP - R2 * trS) * iR5 / 2);
}

/// The stiffened elements' pairs in their anchors' groups.
void add_pairs(std::vector<Group>& groups, const std::vector<Pair>& pairs, const std::vector<Anchor>& anchors) {
  for (const Pair& p : pairs) {
    Group& g = groups[p.anchor];
    const V3 rho = p.xr - anchors[p.anchor].x;
    const MatX drho = p.Jr - anchors[p.anchor].Jx;
    g.h -= p.m * p.xc;
    g.dh -= p.m * p.Jc;
    g.S -= p.m * (rho * p.xc.transpose() + p.xc * rho.transpose());
    for (std::size_t j = 0; j < g.dS.size(); ++j) {
      const V3 d = drho.col(j), dc = p.Jc.col(j);
      g.dS[j] -= p.m * (d * p.xc.transpose() + rho * dc.transpose() + dc * rho.transpose() + p.xc * d.transpose());
    }
  }
}

Real gradient(const Model& m, const std::vector<Mass>& es, const std::vector<Pair>& pairs,
              const std::vector<Anchor>& anchors, VecX& Q) {
  const Real mu = m.mu;
  Real V = 0;
  std::vector<Group> groups(anchors.size(), Group(m.n));
  for (const Mass& e : es) {
    if (e.anchor < 0) continue;
    Group& g = groups[e.anchor];
    const Anchor& P = anchors[e.anchor];
    const V3 rho = e.x - P.x;
    const MatX drho = e.Jx - P.Jx;
    g.m += e.m;
    g.h += e.m * rho;
    g.dh += e.m * drho;
    g.S += e.m * rho * rho.transpose();
    for (int j = 0; j < m.n; ++j) {
      const V3 d = drho.col(j);
      g.dS[j] += e.m * (d * rho.transpose() + rho * d.transpose());
    }
    if (!e.rigid) {
      add_second_moment(g, e);
    } else if (!e.I.isZero()) {   // MacCullagh about its own centre
      Group own(m.n);
      add_second_moment(own, e);
      V += expansion(mu, e.x, e.Jx, own, Q);
    }
  }
  add_pairs(groups, pairs, anchors);
  for (std::size_t a = 0; a < anchors.size(); ++a) V += expansion(mu, anchors[a].x, anchors[a].Jx, groups[a], Q);
  return V;
}

Real exact(const Model& m, const std::vector<Mass>& es, const std::vector<Pair>& pairs, VecX& Q) {
  static constexpr Real t[4] = {-0.861136311594052575224L, -0.339981043584856264803L, 0.339981043584856264803L,
                                0.861136311594052575224L};
  static constexpr Real w[4] = {0.347854845137453857373L, 0.652145154862546142627L, 0.652145154862546142627L,
                                0.347854845137453857373L};
  const Real mu = m.mu;
  Real V = 0;
  auto point = [&](Real mass, const V3& x, const MatX& J) {
    const Real R = x.norm();
    V -= mu * mass / R;
    Q += J.transpose() * (-mu * mass / (R * R * R) * x);
  };
  for (const Mass& e : es) {
    if (e.anchor < 0) continue;
    if (e.rigid) {
      point(e.m, e.x, e.Jx);
      if (!e.I.isZero()) {
        Group own(m.n);
        add_second_moment(own, e);
        V += expansion(mu, e.x, e.Jx, own, Q);
      }
    } else {
      for (int i = 0; i < 4; ++i) point(e.m * w[i] / 2, e.x + t[i] * e.half, e.Jx - t[i] * cross_matrix(e.half) * e.Jw);
    }
  }
  for (const Pair& p : pairs) {
    const Real R2 = p.xr.squaredNorm(), iR3 = 1 / (R2 * std::sqrt(R2)), rc = p.xr.dot(p.xc);
    V -= mu * p.m * rc * iR3;
    const V3 dVdr = -mu * p.m * iR3 * (p.xc - 3 * rc / R2 * p.xr), dVdc = -mu * p.m * iR3 * p.xr;
    Q -= p.Jr.transpose() * dVdr + p.Jc.transpose() * dVdc;
  }
  return V;
}

}   // namespace

void earth_field(const Model& m, const double* q, Real& V, VecX& Q) {
  Q = VecX::Zero(m.n);
  V = 0;
  if (!m.orbit || m.field == GravityModel::None) return;
  const std::vector<double> rest(m.n, 0.0);
  std::vector<Anchor> anchors;
  std::vector<Pair> pairs;
  const std::vector<Mass> es = masses(m, q, rest.data(), nullptr, true, &anchors, &pairs);
  V = m.field == GravityModel::Exact ? exact(m, es, pairs, Q) : gradient(m, es, pairs, anchors, Q);
}

}   // namespace flexsim::spatial::reference
