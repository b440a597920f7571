// Preallocated buffers of one model evaluation.  Nothing is allocated after construction:
// every block has a fixed maximum size (kMaxBodyDofs, kMaxSpecPerBody).
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <limits>
#include <vector>

#include "flexsim/kernels.hpp"
#include "flexsim/model.hpp"

namespace flexsim {

inline constexpr int kMaxN = generated::kMaxBodyDofs;
inline constexpr int kMaxS = kMaxSpecPerBody;

using BodyVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxN, 1>;
using BodyMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxN, kMaxN>;
using RCMat = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxN>;

/// Per-body buffers.  Notation of the paper: q~_i decoupled coordinates, R_i (here B, its only
/// non-identity 3x3 part), R^C_{i-1} (RC: d(D_i, angle_i)/d q~_{i-1}), M~_i.
struct BodyWork {
  // outward pass (kinematics.cpp)
  BodyVec qt, qtd;   ///< q~_i (D absolute) and q~'_i
  Eigen::Vector2d D_rel;   ///< D_i - D_root: small, free of the orbit radius
  Eigen::Vector2d Dd_rel;   ///< D'_i - D'_root
  double cs[2] = {1, 0};   ///< cos and sin of the body's angle psi_i (the kernels' cs)
  Eigen::Matrix3d B;   ///< R_i restricted to (q_i[0:3] -> q~_i[0:3])
  RCMat RC;   ///< R^C_{i-1}: 3 x n_{i-1} (zero-width for the root)
  BodyVec c;   ///< (R^V' q')_i: velocity-product part of q~''_i
  double ploc[2] = {0, 0};   ///< the attachment point in the parent's frame (Attachment::ploc, for outputs)
  std::vector<double> J, dJ;   ///< length-dependent shape integrals, of the length J_l
  double J_l = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> Js, dJs;   ///< the foreshortening kernels' own shape integrals, of the length Js_l
  double Js_l = std::numeric_limits<double>::quiet_NaN();
  // per-body terms (body_terms.cpp)
  BodyMat M;   ///< M~_i
  BodyMat L;   ///< its LDL^T factors: L below the diagonal, D on it
  BodyVec L_inv_diag;   ///< reciprocals of D
  BodyVec w;   ///< w~_i = M~_i c_i + h_i + dV_i/dq~_i - Q~_nc,i (dampers)
  // O(N) solve with multipliers (multipliers.cpp).  The constraint blocks are plain column-major arrays
  // with the actual sizes as leading dimensions (k = n_spec, n, and the parent's kp, np).
  Eigen::Matrix3d Binv;   ///< B^{-1} (multipliers::factor)
  double zt[3] = {0, 0, 0};   ///< (R_i^{-T} Q_i)[0:3]
  BodyVec x;   ///< M~^{-1} (A^T (Q + P^c Lambda) - w~) = q~'' - c
  double Gt[kMaxN * kMaxS] =
      {};   ///< n x k: rows of A = R^{-1}(I - R^C) of the specified coordinates, block i, transposed
  double Ht[kMaxN * kMaxS] = {};   ///< np x kh: the same rows, block i-1, transposed (the other k - kh are zero)
  double Y[kMaxN * kMaxS] = {};   ///< n x k: M~_i^{-1} G_i^T
  double Z[kMaxN * kMaxS] = {};   ///< np x k: M~_{i-1}^{-1} H_i^T
  double S[kMaxS * kMaxS] = {};   ///< k x k: diagonal block, then the LDL^T factors of its Schur complement S'
  double S_inv_diag[kMaxS] = {};
  double S_low[kMaxS * kMaxS] = {};   ///< k x kp: block (i, i-1)
  double E[kMaxS * kMaxS] = {};   ///< kp x k: S'_{i-1}^{-1} S_{i,i-1}^T, the elimination factor of block i
  double b[kMaxS] = {}, lambda[kMaxS] = {};
  // articulated-body recursion (articulated.cpp): its blocks at their actual sizes, packed body
  // after body in Workspace::arena from this offset (ArticulatedBlocks, articulated.cpp)
  int arena = 0;

  /// J and dJ of a telescopic body at its length l = q~_i[n - 1]: the kernel runs only when l
  /// has changed since the last call, so a locked length computes them once.
  void shape_integrals(const Body& body) {
    const double l = qt[body.n - 1];
    if (body.kernel->integrals && !(l == J_l)) {
      body.kernel->integrals(body.params, l, J.data(), dJ.data());
      J_l = l;
    }
    if (body.stiffening && body.stiffening->integrals && !(l == Js_l)) {
      body.stiffening->integrals(body.params, l, Js.data(), dJs.data());
      Js_l = l;
    }
  }
};

/// Doubles of body b's articulated blocks in Workspace::arena: I^A (n x n), U (n x nf),
/// D (nf x nf) and its inverse pivots (nf), G (nf x 3), p (n), nu (nf), (R_s q''_s)[0:3].
inline int articulated_size(const Body& b) {
  const int n = b.n, nf = b.n_free;
  return n * n + n * nf + nf * nf + nf + 3 * nf + n + nf + 3;
}

struct Workspace {
  explicit Workspace(const Model& m);
  std::vector<BodyWork> bodies;
  std::vector<double> arena;   ///< the articulated recursion's blocks (BodyWork::arena)
  /// every body's angle psi_i and its cos and sin, contiguous for the kinematics' batch (cos_sin.hpp)
  std::vector<double> psi, cos_psi, sin_psi;
};

}   // namespace flexsim
