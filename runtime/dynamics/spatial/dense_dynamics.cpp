// The spatial model's dense reference, O(n^3), in long double: the Lagrangian equations
//   M(q) q'' + h(q, q') = Q,   M = sum_e m_e Jx_e^T Jx_e + Jw_e^T I_e Jw_e - sum_p m_p (Jr_p^T Jc_p + Jc_p^T Jr_p),
//   h = sum_e m_e Jx_e^T (a_e - g) + Jw_e^T (I_e w'_e + w_e x I_e w_e) - sum_p m_p (Jr_p^T ac_p + Jc_p^T (ar_p - g))
//       + dV_springs/dq + c q' - Q_earth
// (a_e, w'_e the elements' accelerations at q'' = 0: the velocity terms exact; p the stiffened
// elements' pairs, T_p = -m P_r'.P_c' and V_p = m g.P_c by Kane's identity
// d/dt dT/dq' - dT/dq = J_a^T P_b'' + J_b^T P_a'' for T = P_a'.P_b'), from the independent
// kinematics of reference.cpp; the specified coordinates eliminated:
//   M_ff q''_f = (Q - h)_f - M_fs q''_s,   Lambda = (M q'' + h - Q)_s.
#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <stdexcept>

#include "flexsim/spatial/reference.hpp"

namespace flexsim::spatial {

using reference::MatX;
using reference::Real;

void dense_forward_dynamics(const Model& m, const double* q, const double* qd, const double* Q, const double* qdd_spec,
                            long double* qdd, long double* lambda, long double* M_out) {
  const int n = m.n;
  MatX M = MatX::Zero(n, n);
  Eigen::Matrix<Real, Eigen::Dynamic, 1> h = Eigen::Matrix<Real, Eigen::Dynamic, 1>::Zero(n);
  const reference::V3 g = m.gravity.cast<Real>();
  std::vector<reference::Pair> pairs;
  for (const reference::Mass& e : reference::masses(m, q, qd, nullptr, true, nullptr, &pairs)) {
    M += e.m * e.Jx.transpose() * e.Jx + e.Jw.transpose() * e.I * e.Jw;
    h += e.Jx.transpose() * (e.m * (e.a - g)) + e.Jw.transpose() * (e.I * e.dw + e.w.cross(e.I * e.w));
  }
  for (const reference::Pair& p : pairs) {
    M -= p.m * (p.Jr.transpose() * p.Jc + p.Jc.transpose() * p.Jr);
    h -= p.m * (p.Jr.transpose() * p.ac + p.Jc.transpose() * (p.ar - g));
  }
  Real V;
  Eigen::Matrix<Real, Eigen::Dynamic, 1> Qg, dVs;
  reference::earth_field(m, q, V, Qg);   // orbit scenes: the Earth's generalized forces
  reference::springs(m, q, &dVs);
  h += dVs - Qg + reference::dampers(m, qd);
  Eigen::Matrix<Real, Eigen::Dynamic, 1> x(n), rhs(n);
  for (int i = 0; i < n; ++i) {
    rhs[i] = (Q ? Real(Q[i]) : 0) - h[i];
    x[i] = m.slot[i] >= 0 && qdd_spec ? Real(qdd_spec[m.slot[i]]) : 0;
  }
  const int nf = static_cast<int>(m.integrated.size());
  MatX Mff(nf, nf);
  Eigen::Matrix<Real, Eigen::Dynamic, 1> b(nf);
  for (int r = 0; r < nf; ++r) {
    b[r] = rhs[m.integrated[r]];
    for (int s : m.specified) b[r] -= M(m.integrated[r], s) * x[s];
    for (int c = 0; c < nf; ++c) Mff(r, c) = M(m.integrated[r], m.integrated[c]);
  }
  if (M_out) Eigen::Map<MatX>(M_out, n, n) = M;
  const Eigen::LLT<MatX> llt(Mff);
  // the truncated foreshortening's M (MODEL.md §2a) is positive only for small deflections
  if (llt.info() != Eigen::Success)
    throw std::domain_error("spatial::dense_forward_dynamics: M_ff is not positive definite at this q");
  const Eigen::Matrix<Real, Eigen::Dynamic, 1> xf = llt.solve(b);
  for (int r = 0; r < nf; ++r) x[m.integrated[r]] = xf[r];
  const Eigen::Matrix<Real, Eigen::Dynamic, 1> res = M * x - rhs;
  for (int i = 0; i < n; ++i) qdd[i] = x[i];
  if (lambda)
    for (std::size_t r = 0; r < m.specified.size(); ++r) lambda[r] = res[m.specified[r]];
}

}   // namespace flexsim::spatial
