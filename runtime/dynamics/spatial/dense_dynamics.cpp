// The spatial model's dense reference, O(n^3), in long double: the Lagrangian equations
//   M(q) q'' + h(q, q') = Q,   M = sum_e m_e Jx_e^T Jx_e + Jw_e^T I_e Jw_e,
//   h = sum_e m_e Jx_e^T (a_e - g) + Jw_e^T (I_e w'_e + w_e x I_e w_e) + K beta + c beta' - Q_earth
// (a_e, w'_e the elements' accelerations at q'' = 0: the velocity terms exact), from the
// independent kinematics of reference.cpp; the specified coordinates eliminated:
//   M_ff q''_f = (Q - h)_f - M_fs q''_s,   Lambda = (M q'' + h - Q)_s.
#include <Eigen/Cholesky>
#include <Eigen/Geometry>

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
  for (const reference::Mass& e : reference::masses(m, q, qd, nullptr, true)) {
    M += e.m * e.Jx.transpose() * e.Jx + e.Jw.transpose() * e.I * e.Jw;
    h += e.Jx.transpose() * (e.m * (e.a - g)) + e.Jw.transpose() * (e.I * e.dw + e.w.cross(e.I * e.w));
  }
  Real V;
  Eigen::Matrix<Real, Eigen::Dynamic, 1> Qg;
  reference::earth_field(m, q, V, Qg);   // orbit scenes: the Earth's generalized forces
  h -= Qg;
  for (std::size_t u = 0; u < m.desc.units.size(); ++u) {
    const int b = m.beta(u);
    if (b >= 0) h[b] += Real(m.desc.units[u].joint.stiffness) * q[b] + Real(m.desc.units[u].joint.damping) * qd[b];
  }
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
  const Eigen::Matrix<Real, Eigen::Dynamic, 1> xf = Mff.llt().solve(b);
  for (int r = 0; r < nf; ++r) x[m.integrated[r]] = xf[r];
  const Eigen::Matrix<Real, Eigen::Dynamic, 1> res = M * x - rhs;
  for (int i = 0; i < n; ++i) qdd[i] = x[i];
  if (lambda)
    for (std::size_t r = 0; r < m.specified.size(); ++r) lambda[r] = res[m.specified[r]];
  if (M_out) Eigen::Map<MatX>(M_out, n, n) = M;
}

}   // namespace flexsim::spatial
