// The continuous algebraic Riccati equation (CARE) of the linear-quadratic regulator
//
//   A^T P + P A - P B R^-1 B^T P + Q = 0,      K = R^-1 B^T P,      u = -K x,
//
// by the stable invariant subspace of the Hamiltonian H = [A, -B R^-1 B^T; -Q, -A^T]: its n
// eigenvectors [U1; U2] of eigenvalues in the open left half-plane span [I; P], P = U2 U1^-1
// (Laub's method; Eigen has no Riccati solver).  Q symmetric >= 0, R symmetric > 0.
#pragma once

#include <Eigen/Core>
#include <stdexcept>

namespace flexsim {

/// No stabilizing solution: (A, B) not stabilizable, or (A, Q) with an undetectable mode on
/// the imaginary axis (H has eigenvalues on it), or U1 singular.
class RiccatiError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The stabilizing solution P (symmetric) of the CARE; throws RiccatiError.
Eigen::MatrixXd solve_care(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                           const Eigen::MatrixXd& R);

}   // namespace flexsim
