// The recursion against the dense long-double reference, as spatial_dynamics_test,
// spatial_platform_dynamics_test and spatial_tele_dynamics_test measure it: both solves at one
// state, the errors mass-normalised, max_j |a_j - b_j| w_j / max_j |b_j| w_j (w = sqrt(M_jj) of the
// reference's M; the multipliers' with w^-1), and held to forward_dynamics_test.cpp's bound of the
// articulated solve, 30 sqrt(kappa) eps + kappa eps_ld, kappa = cond(E M E), E = diag(M_jj^-1/2).
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "flexsim/dense_dynamics.hpp"
#include "flexsim/spatial/dynamics.hpp"
#include "spatial_chains.hpp"

namespace flexsim::spatial::chains {

/// The recursion's q'' and Lambda beside the reference's (rounded to double), the weights and kappa.
struct AgainstDense {
  Eigen::VectorXd qdd, lambda;   ///< the recursion's
  Eigen::VectorXd ref, ref_lambda;   ///< the dense reference's
  Eigen::VectorXd w, w_lambda;   ///< sqrt(M_jj); 1 / w of the specified coordinates
  double kappa;   ///< cond(E M E); infinite where E M E is not positive definite
};

inline AgainstDense against_dense(const Model& m, const State& s) {
  const std::size_t ns = m.specified.size();
  AgainstDense r{Eigen::VectorXd(m.n), Eigen::VectorXd(ns), Eigen::VectorXd(m.n), Eigen::VectorXd(ns), {}, {}, 0};
  Workspace ws(m);
  forward_dynamics(m, ws, s.q.data(), s.qd.data(), s.Q.data(), s.qdd_spec.data(), r.qdd.data(), r.lambda.data());
  std::vector<long double> qdd_l(m.n), lambda_l(ns), M_l(m.n * m.n);
  dense_forward_dynamics(m, s.q.data(), s.qd.data(), s.Q.data(), s.qdd_spec.data(), qdd_l.data(), lambda_l.data(),
                         M_l.data());
  Eigen::MatrixXd M(m.n, m.n);
  for (int i = 0; i < m.n * m.n; ++i) M.data()[i] = static_cast<double>(M_l[i]);
  r.w = M.diagonal().cwiseSqrt();
  const Eigen::MatrixXd Ms = r.w.cwiseInverse().asDiagonal() * M * r.w.cwiseInverse().asDiagonal();
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Ms, Eigen::EigenvaluesOnly).eigenvalues();
  r.kappa = ev.minCoeff() > 0 ? ev.maxCoeff() / ev.minCoeff() : INFINITY;
  for (int i = 0; i < m.n; ++i) r.ref[i] = static_cast<double>(qdd_l[i]);
  r.w_lambda.resize(ns);
  for (std::size_t k = 0; k < ns; ++k) {
    r.ref_lambda[k] = static_cast<double>(lambda_l[k]);
    r.w_lambda[k] = 1 / r.w[m.specified[k]];
  }
  return r;
}

/// max_j |a_j - b_j| w_j / max(max_j |b_j| w_j, floor), over 1 where that is 0; 0 without entries.
inline double weighted_error(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const Eigen::VectorXd& w,
                             double floor = 0) {
  if (a.size() == 0) return 0;
  const double norm = std::max(b.cwiseAbs().cwiseProduct(w).maxCoeff(), floor);
  return (a - b).cwiseAbs().cwiseProduct(w).maxCoeff() / (norm > 0 ? norm : 1);
}

/// The mass-normalised errors of q'' and Lambda, and kappa.
struct DenseErrors {
  double qdd = 0, lambda = 0, kappa = 0;
};

inline DenseErrors dense_errors(const Model& m, const State& s) {
  const AgainstDense a = against_dense(m, s);
  return DenseErrors{weighted_error(a.qdd, a.ref, a.w), weighted_error(a.lambda, a.ref_lambda, a.w_lambda), a.kappa};
}

/// sqrt(kappa) eps: the unit the errors are printed in.
inline double kappa_unit(double kappa) { return std::sqrt(kappa) * std::numeric_limits<double>::epsilon(); }

/// 30 sqrt(kappa) eps + kappa eps_ld; with `kappa_eps`, max(30 sqrt(kappa) eps, kappa eps) + kappa
/// eps_ld: a flexible body's stiff modes on a light body reach kappa eps (spatial_dynamics_test's
/// SpatialFlexibleBodyTest counts the chains beyond the first bound).
inline double dense_bound(double kappa, bool kappa_eps = false) {
  const double eps = std::numeric_limits<double>::epsilon(), eps_ld = std::numeric_limits<long double>::epsilon();
  const double unit = kappa_unit(kappa);
  return (kappa_eps ? std::max(30 * unit, kappa * eps) : 30 * unit) + kappa * eps_ld;
}

}   // namespace flexsim::spatial::chains
