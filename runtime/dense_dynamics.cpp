#include "flexsim/dense_dynamics.hpp"

#include <Eigen/Cholesky>
#include <stdexcept>

#include "flexsim/kinematics.hpp"

namespace flexsim {

void dense_system(const Model& m, Workspace& ws, const double* q, const double* qd, DenseSystem& out) {
  kinematics(m, ws, q, qd);
  body_terms(m, ws);
  const int n = m.n, N = static_cast<int>(m.bodies.size());
  out.R.setIdentity(n, n);
  out.RC.setZero(n, n);
  out.Mt.setZero(n, n);
  out.w.setZero(n);
  for (int i = 0; i < N; ++i) {
    const Body& b = m.bodies[i];
    const BodyWork& w = ws.bodies[i];
    out.R.block<3, 3>(b.offset, b.offset) = w.B;
    if (i > 0) out.RC.block(b.offset, m.bodies[i - 1].offset, 3, m.bodies[i - 1].n) = w.RC;
    out.Mt.block(b.offset, b.offset, b.n, b.n) = w.M;
    out.w.segment(b.offset, b.n) = w.w;
  }
  const Eigen::MatrixXd I_RC = Eigen::MatrixXd::Identity(n, n) - out.RC;
  out.RV = I_RC.triangularView<Eigen::UnitLower>().solve(out.R);
  out.M = out.RV.transpose() * out.Mt * out.RV;
  out.F = out.RV.transpose() * out.w;
}

void dense_forward_dynamics(const Model& m, Workspace& ws, const double* q, const double* qd, const double* Q,
                            const double* qdd_spec, double* qdd, double* lambda) {
  DenseSystem sys;
  dense_system(m, ws, q, qd, sys);
  const int n = m.n, ns = static_cast<int>(m.specified.size());
  Eigen::VectorXd rhs = -sys.F;
  if (Q) rhs += Eigen::Map<const Eigen::VectorXd>(Q, n);
  // equilibrate: M_s = E M E with E = diag(M_ii^{-1/2}) (the orbit makes M_theta,theta ~ m r^2)
  const Eigen::VectorXd e = sys.M.diagonal().cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd Ms = e.asDiagonal() * sys.M * e.asDiagonal();
  Eigen::LLT<Eigen::MatrixXd> llt(Ms);
  if (llt.info() != Eigen::Success) throw std::runtime_error("dense mass matrix is not positive definite");
  auto Minv = [&](const Eigen::MatrixXd& v) -> Eigen::MatrixXd {
    return e.asDiagonal() * llt.solve(e.asDiagonal() * v);
  };
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(n, ns);
  for (int r = 0; r < ns; ++r) P(m.specified[r], r) = 1;
  const Eigen::MatrixXd MinvP = Minv(P);
  const Eigen::VectorXd a0 = Minv(rhs);
  Eigen::VectorXd lam = Eigen::VectorXd::Zero(ns);
  if (ns > 0) {
    const Eigen::MatrixXd S = P.transpose() * MinvP;
    Eigen::VectorXd b = -P.transpose() * a0;
    for (int r = 0; r < ns; ++r) b[r] += qdd_spec[r];
    lam = S.ldlt().solve(b);
  }
  Eigen::Map<Eigen::VectorXd>(qdd, n) = a0 + MinvP * lam;
  for (int r = 0; r < ns; ++r) qdd[m.specified[r]] = qdd_spec[r];
  if (lambda) Eigen::Map<Eigen::VectorXd>(lambda, ns) = lam;
}

}  // namespace flexsim
