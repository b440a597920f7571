// Dense kernels for the tiny blocks of the O(N) passes (n <= kMaxBodyDofs, k <= 4), written as
// plain loops over column-major storage: Eigen's general paths (blocking, packing, dispatch on
// runtime sizes) cost more than the arithmetic at these sizes.
#pragma once

#include <cmath>

namespace flexsim::small {

/// In place: the lower Cholesky factor L of the symmetric positive definite n x n matrix A
/// (column-major, leading dimension n), with the reciprocals of its diagonal in inv_diag.
/// Returns false if A is not positive definite.
inline bool cholesky(double* A, int n, double* inv_diag) {
  for (int j = 0; j < n; ++j) {
    double d = A[j + n * j];
    for (int k = 0; k < j; ++k) d -= A[j + n * k] * A[j + n * k];
    if (!(d > 0)) return false;
    d = std::sqrt(d);
    A[j + n * j] = d;
    const double inv = 1 / d;
    inv_diag[j] = inv;
    for (int i = j + 1; i < n; ++i) {
      double s = A[i + n * j];
      for (int k = 0; k < j; ++k) s -= A[i + n * k] * A[j + n * k];
      A[i + n * j] = s * inv;
    }
  }
  return true;
}

/// x <- (L L^T)^{-1} x.
inline void cholesky_solve(const double* L, const double* inv_diag, int n, double* x) {
  for (int i = 0; i < n; ++i) {
    double s = x[i];
    for (int k = 0; k < i; ++k) s -= L[i + n * k] * x[k];
    x[i] = s * inv_diag[i];
  }
  for (int i = n - 1; i >= 0; --i) {
    double s = x[i];
    for (int k = i + 1; k < n; ++k) s -= L[k + n * i] * x[k];
    x[i] = s * inv_diag[i];
  }
}

/// y <- y + alpha A x for an m x n column-major A.
inline void gemv(int m, int n, double alpha, const double* A, const double* x, double* y) {
  for (int j = 0; j < n; ++j) {
    const double xj = alpha * x[j];
    for (int i = 0; i < m; ++i) y[i] += A[i + m * j] * xj;
  }
}

/// y <- y + alpha A^T x for an m x n column-major A.
inline void gemv_t(int m, int n, double alpha, const double* A, const double* x, double* y) {
  for (int j = 0; j < n; ++j) {
    double s = 0;
    for (int i = 0; i < m; ++i) s += A[i + m * j] * x[i];
    y[j] += alpha * s;
  }
}

/// C (m x p) <- C + alpha A B for A (m x n), B (n x p), all column-major.
inline void gemm(int m, int n, int p, double alpha, const double* A, const double* B, double* C) {
  for (int c = 0; c < p; ++c) gemv(m, n, alpha, A, B + n * c, C + m * c);
}

}  // namespace flexsim::small
