// Dense kernels for the tiny blocks of the O(N) passes (n <= kMaxBodyDofs, k <= 4), written as
// plain loops over column-major storage: Eigen's general paths (blocking, packing, dispatch on
// runtime sizes) cost more than the arithmetic at these sizes.  A template size N > 0 fixes the
// size at compile time, so that the loops unroll; N = 0 takes the runtime size n.  The arrays
// of one call never overlap (__restrict), which lets the compiler keep them in registers.
#pragma once

#include <cmath>
#include <type_traits>

#include "flexsim/kernels.hpp"

// Instrumented builds define FLEXSIM_UNROLL empty (CMakeLists.txt).
#ifndef FLEXSIM_UNROLL
#define FLEXSIM_UNROLL _Pragma("GCC unroll 10")
#endif

namespace flexsim::small {

template <int N>
constexpr int size(int n) {
  return N > 0 ? N : n;
}

/// A = L D L^T for a symmetric positive definite n x n matrix A (column-major, leading dimension
/// n; its lower triangle is read): the strictly lower triangle of L becomes that of the unit lower
/// triangular factor, its diagonal D, inv_diag the reciprocals of D; L's upper triangle is not
/// written.  L may be A (in place): each entry of A is read before L's entry at its place is
/// written.  No square roots: with the divisions they are the longest latencies of these tiny
/// factorizations.  Returns false unless A is positive definite.
template <int N = 0>
inline bool ldlt(const double* A, double* L, int n_, double* __restrict inv_diag) {
  const int n = size<N>(n_);
  FLEXSIM_UNROLL
  for (int j = 0; j < n; ++j) {
    double d = A[j + n * j];
    FLEXSIM_UNROLL
    for (int k = 0; k < j; ++k) d -= L[j + n * k] * L[j + n * k] * L[k + n * k];   // D_k on the diagonal
    if (!(d > 0)) return false;
    L[j + n * j] = d;
    const double inv = 1 / d;
    inv_diag[j] = inv;
    FLEXSIM_UNROLL
    for (int i = j + 1; i < n; ++i) {
      double s = A[i + n * j];
      FLEXSIM_UNROLL
      for (int k = 0; k < j; ++k) s -= L[i + n * k] * L[j + n * k] * L[k + n * k];
      L[i + n * j] = s * inv;
    }
  }
  return true;
}

/// In place: A = L D L^T, A's lower triangle overwritten by the factors (ldlt above).
template <int N = 0>
inline bool ldlt(double* A, int n_, double* __restrict inv_diag) {
  return ldlt<N>(A, A, n_, inv_diag);
}

/// x <- (L D L^T)^{-1} x with the factors of ldlt().
template <int N = 0>
[[gnu::always_inline]] inline void ldlt_solve(const double* __restrict L, const double* __restrict inv_diag, int n_,
                                              double* __restrict x) {
  const int n = size<N>(n_);
  FLEXSIM_UNROLL
  for (int i = 0; i < n; ++i) {
    double s = x[i];
    FLEXSIM_UNROLL
    for (int k = 0; k < i; ++k) s -= L[i + n * k] * x[k];
    x[i] = s;
  }
  FLEXSIM_UNROLL
  for (int i = n - 1; i >= 0; --i) {
    double s = x[i] * inv_diag[i];
    FLEXSIM_UNROLL
    for (int k = i + 1; k < n; ++k) s -= L[k + n * i] * x[k];
    x[i] = s;
  }
}

/// x^T y for vectors of length n.
template <int N = 0>
[[gnu::always_inline]] inline double dot(int n_, const double* __restrict x, const double* __restrict y) {
  const int n = size<N>(n_);
  double s = 0;
  FLEXSIM_UNROLL
  for (int i = 0; i < n; ++i) s += x[i] * y[i];
  return s;
}

/// y <- y + alpha A x for an m x n column-major A.
template <int M = 0, int N = 0>
[[gnu::always_inline]] inline void gemv(int m_, int n_, double alpha, const double* __restrict A,
                                        const double* __restrict x, double* __restrict y) {
  const int m = size<M>(m_), n = size<N>(n_);
  FLEXSIM_UNROLL
  for (int j = 0; j < n; ++j) {
    const double xj = alpha * x[j];
    FLEXSIM_UNROLL
    for (int i = 0; i < m; ++i) y[i] += A[i + m * j] * xj;
  }
}

/// y <- y + alpha A^T x for an m x n column-major A.
template <int M = 0, int N = 0>
[[gnu::always_inline]] inline void gemv_t(int m_, int n_, double alpha, const double* __restrict A,
                                          const double* __restrict x, double* __restrict y) {
  const int m = size<M>(m_), n = size<N>(n_);
  FLEXSIM_UNROLL
  for (int j = 0; j < n; ++j) {
    double s = 0;
    FLEXSIM_UNROLL
    for (int i = 0; i < m; ++i) s += A[i + m * j] * x[i];
    y[j] += alpha * s;
  }
}

/// Calls f(std::integral_constant<int, n>) for the block sizes of the generated catalogue
/// (generated::kMinBodyDofs ... kMaxBodyDofs, every one of which occurs), or with 0 (runtime size)
/// for any other (a chain of comparisons; whether GCC turns it into a jump table was not checked).
template <int Lo = generated::kMinBodyDofs, int Hi = generated::kMaxBodyDofs, class F>
inline void with_size(int n, F&& f) {
  if constexpr (Lo > Hi) {
    f(std::integral_constant<int, 0>{});
  } else if (n == Lo) {
    f(std::integral_constant<int, Lo>{});
  } else {
    with_size<Lo + 1, Hi>(n, f);
  }
}

/// Calls f(std::integral_constant<int, k>) for a count k = 1 ... 4 (the specified coordinates of
/// one body), or with 0 (runtime size) for any other.
template <class F>
inline void with_count(int k, F&& f) {
  switch (k) {
    case 1:
      f(std::integral_constant<int, 1>{});
      break;
    case 2:
      f(std::integral_constant<int, 2>{});
      break;
    case 3:
      f(std::integral_constant<int, 3>{});
      break;
    case 4:
      f(std::integral_constant<int, 4>{});
      break;
    default:
      f(std::integral_constant<int, 0>{});
      break;
  }
}

}   // namespace flexsim::small
