#include "flexsim/riccati.hpp"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <string>

namespace flexsim {

Eigen::MatrixXd solve_care(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                           const Eigen::MatrixXd& R) {
  const int n = static_cast<int>(A.rows());
  const Eigen::MatrixXd G = B * R.llt().solve(B.transpose());   // B R^-1 B^T
  Eigen::MatrixXd H(2 * n, 2 * n);
  H << A, -G, -Q, -A.transpose();
  const Eigen::ComplexEigenSolver<Eigen::MatrixXd> es(H);
  if (es.info() != Eigen::Success) throw RiccatiError("the Hamiltonian's eigenvalues did not converge");
  // H's eigenvalues come in pairs (lambda, -lambda): n stable ones, or some on the axis
  const double size = es.eigenvalues().cwiseAbs().maxCoeff();
  Eigen::MatrixXcd U(2 * n, n);
  int k = 0;
  for (int i = 0; i < 2 * n; ++i) {
    const double re = es.eigenvalues()[i].real();
    if (std::fabs(re) <= 1e-12 * size) {
      throw RiccatiError(
          "the Hamiltonian has an eigenvalue on the imaginary axis (a mode neither stabilizable "
          "nor weighted)");
    }
    if (re < 0 && k < n) U.col(k++) = es.eigenvectors().col(i);
  }
  if (k != n)
    throw RiccatiError("the Hamiltonian has " + std::to_string(k) + " stable eigenvalues, not " + std::to_string(n));
  const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(U.topRows(n).transpose());
  // P = U2 U1^-1, i.e. P^T = U1^-T U2^T; real and symmetric up to round-off
  const Eigen::MatrixXcd Pc = lu.solve(U.bottomRows(n).transpose()).transpose();
  const double rcond = lu.rcond();
  if (!(rcond > 1e-14)) throw RiccatiError("the stable subspace has no graph form [I; P] (U1 singular)");
  Eigen::MatrixXd P = Pc.real();
  P = 0.5 * (P + P.transpose());
  // Newton's step on the residual (Kleinman): with A_c = A - G P, the correction D solves the
  // Lyapunov equation A_c^T D + D A_c = -Res, Res the CARE's residual at P.  The eigenvectors
  // lose digits when H's roots span many decades (a stiff plant); one step restores them.
  // The Lyapunov equation by its Kronecker form, (I (x) A_c^T + A_c^T (x) I) vec D = -vec Res.
  const Eigen::MatrixXd Ac = A - G * P;
  const Eigen::MatrixXd res = A.transpose() * P + P * A - P * G * P + Q;
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd L(n * n, n * n);
  for (int i = 0; i < n; ++i) {   // block (i, j): delta_ij A_c^T + (A_c^T)_ij I
    for (int j = 0; j < n; ++j) L.block(i * n, j * n, n, n) = Ac(j, i) * I;
    L.block(i * n, i * n, n, n) += Ac.transpose();
  }
  const Eigen::VectorXd d = L.partialPivLu().solve(-Eigen::Map<const Eigen::VectorXd>(res.data(), n * n));
  P += Eigen::Map<const Eigen::MatrixXd>(d.data(), n, n);
  return 0.5 * (P + P.transpose());
}

}   // namespace flexsim
