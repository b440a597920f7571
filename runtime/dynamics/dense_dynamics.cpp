#include "flexsim/dense_dynamics.hpp"

#include <Eigen/Cholesky>
#include <stdexcept>
#include <type_traits>

#include "flexsim/body_terms.hpp"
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

namespace {

// M and Q - F in the given scalar type: double, the system's own; long double, assembled again
// from the blocks R, R^C, M~, w~ (why: solve_kkt).
template <class Mat, class Vec>
void assemble(const DenseSystem& sys, const double* Q, Mat& M, Vec& rhs) {
  using Scalar = typename Mat::Scalar;
  const int n = static_cast<int>(sys.M.rows());
  if constexpr (std::is_same_v<Scalar, double>) {
    M = sys.M;
    rhs = -sys.F;
  } else {
    const Mat I_RC = Mat::Identity(n, n) - sys.RC.cast<Scalar>();
    const Mat RV = I_RC.template triangularView<Eigen::UnitLower>().solve(sys.R.cast<Scalar>());
    M = RV.transpose() * sys.Mt.cast<Scalar>() * RV;
    rhs = -RV.transpose() * sys.w.cast<Scalar>();
  }
  if (Q) rhs += Eigen::Map<const Eigen::VectorXd>(Q, n).cast<Scalar>();
}

// The KKT solve in the given scalar type (double for the benchmark baseline; long double for
// the tests' reference, where the 20-unit chains reach condition numbers of 1e8).  In long
// double, M and F are assembled again from the blocks R, R^C, M~, w~: M rounded to double
// would perturb the reference by cond(M) eps_double (1e-10 at cond 1e8), more than the O(N)
// solve's own error (docs/accuracy.md).
template <class Scalar>
void solve_kkt(const Model& m, const DenseSystem& sys, const double* Q, const double* qdd_spec, double* qdd,
               double* lambda) {
  using Mat = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Vec = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  const int n = m.n, ns = static_cast<int>(m.specified.size());
  Mat M;
  Vec rhs;
  assemble(sys, Q, M, rhs);
  // equilibrate: M_s = E M E with E = diag(M_ii^{-1/2}) (the orbit makes M_theta,theta ~ m r^2)
  const Vec e = M.diagonal().cwiseSqrt().cwiseInverse();
  const Mat Ms = e.asDiagonal() * M * e.asDiagonal();
  Eigen::LLT<Mat> llt(Ms);
  if (llt.info() != Eigen::Success) throw std::runtime_error("dense mass matrix is not positive definite");
  auto Minv = [&](const Mat& v) -> Mat { return e.asDiagonal() * llt.solve(e.asDiagonal() * v); };
  Mat P = Mat::Zero(n, ns);
  for (int r = 0; r < ns; ++r) P(m.specified[r], r) = 1;
  const Mat MinvP = Minv(P);
  const Vec a0 = Minv(rhs);
  Vec lam = Vec::Zero(ns);
  if (ns > 0) {
    const Mat S = P.transpose() * MinvP;
    Vec b = -P.transpose() * a0;
    for (int r = 0; r < ns; ++r) b[r] += qdd_spec[r];
    lam = S.ldlt().solve(b);
  }
  const Vec a = a0 + MinvP * lam;
  for (int i = 0; i < n; ++i) qdd[i] = static_cast<double>(a[i]);
  for (int r = 0; r < ns; ++r) qdd[m.specified[r]] = qdd_spec[r];
  if (lambda) {
    for (int r = 0; r < ns; ++r) lambda[r] = static_cast<double>(lam[r]);
  }
}

// The specified coordinates eliminated instead (long double, assembled like solve_kkt's
// reference): M_ff q''_f = (Q - F)_f - M_fs q''_s, Lambda = (M q'' + F - Q)_s.  It needs only
// M_ff positive definite, as the articulated recursion does.
void solve_eliminated(const Model& m, const DenseSystem& sys, const double* Q, const double* qdd_spec, double* qdd,
                      double* lambda) {
  using Mat = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
  using Vec = Eigen::Matrix<long double, Eigen::Dynamic, 1>;
  const int n = m.n, ns = static_cast<int>(m.specified.size()), nf = static_cast<int>(m.integrated.size());
  Mat M;
  Vec rhs;
  assemble(sys, Q, M, rhs);
  Vec a = Vec::Zero(n);
  for (int r = 0; r < ns; ++r) a[m.specified[r]] = qdd_spec ? qdd_spec[r] : 0.0;
  Mat Mff(nf, nf);
  Vec bf(nf);
  for (int c = 0; c < nf; ++c) {
    for (int r = 0; r < nf; ++r) Mff(r, c) = M(m.integrated[r], m.integrated[c]);
  }
  const Vec Ma_s = M * a;   // M_fs q''_s in the free rows
  for (int r = 0; r < nf; ++r) bf[r] = rhs[m.integrated[r]] - Ma_s[m.integrated[r]];
  // equilibrated like solve_kkt: E M_ff E, E = diag(M_jj^{-1/2})
  const Vec e = Mff.diagonal().cwiseSqrt().cwiseInverse();
  Eigen::LLT<Mat> llt(e.asDiagonal() * Mff * e.asDiagonal());
  if (llt.info() != Eigen::Success) throw std::runtime_error("dense free block M_ff is not positive definite");
  const Vec af = e.asDiagonal() * llt.solve(e.asDiagonal() * bf);
  for (int r = 0; r < nf; ++r) a[m.integrated[r]] = af[r];
  const Vec res = M * a - rhs;
  for (int i = 0; i < n; ++i) qdd[i] = static_cast<double>(a[i]);
  if (lambda) {
    for (int r = 0; r < ns; ++r) lambda[r] = static_cast<double>(res[m.specified[r]]);
  }
}

}   // namespace

void dense_forward_dynamics(const Model& m, Workspace& ws, const double* q, const double* qd, const double* Q,
                            const double* qdd_spec, double* qdd, double* lambda, DensePrecision precision) {
  DenseSystem sys;
  dense_system(m, ws, q, qd, sys);
  if (precision == DensePrecision::Eliminated) {
    solve_eliminated(m, sys, Q, qdd_spec, qdd, lambda);
  } else if (precision == DensePrecision::Extended) {
    solve_kkt<long double>(m, sys, Q, qdd_spec, qdd, lambda);
  } else {
    solve_kkt<double>(m, sys, Q, qdd_spec, qdd, lambda);
  }
}

}   // namespace flexsim
