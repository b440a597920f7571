#include "serial_ops.hpp"

#include <cmath>
#include <utility>

namespace flexsim {
namespace {

inline sunindextype len(N_Vector v) { return NV_LENGTH_S(v); }
inline double* data(N_Vector v) { return NV_DATA_S(v); }

// y <- a x + y (SUNDIALS' Vaxpy_Serial)
void axpy(double a, N_Vector x, N_Vector y) {
  const sunindextype n = len(x);
  const double* xd = data(x);
  double* yd = data(y);
  if (a == 1.0) {
    for (sunindextype i = 0; i < n; ++i) yd[i] += xd[i];
  } else if (a == -1.0) {
    for (sunindextype i = 0; i < n; ++i) yd[i] -= xd[i];
  } else {
    for (sunindextype i = 0; i < n; ++i) yd[i] += a * xd[i];
  }
}

// z <- a x + b y, case by case as N_VLinearSum_Serial
void linear_sum(double a, N_Vector x, double b, N_Vector y, N_Vector z) {
  if (b == 1.0 && z == y) return axpy(a, x, y);
  if (a == 1.0 && z == x) return axpy(b, y, x);
  const sunindextype n = len(x);
  const double *xd = data(x), *yd = data(y);
  double* zd = data(z);
  if (a == 1.0 && b == 1.0) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] + yd[i];
    return;
  }
  bool test;
  if ((test = (a == 1.0 && b == -1.0)) || (a == -1.0 && b == 1.0)) {   // v2 - v1
    const double *v1 = test ? yd : xd, *v2 = test ? xd : yd;
    for (sunindextype i = 0; i < n; ++i) zd[i] = v2[i] - v1[i];
    return;
  }
  if ((test = (a == 1.0)) || b == 1.0) {   // c v1 + v2
    const double c = test ? b : a;
    const double *v1 = test ? yd : xd, *v2 = test ? xd : yd;
    for (sunindextype i = 0; i < n; ++i) zd[i] = (c * v1[i]) + v2[i];
    return;
  }
  if ((test = (a == -1.0)) || b == -1.0) {   // c v1 - v2
    const double c = test ? b : a;
    const double *v1 = test ? yd : xd, *v2 = test ? xd : yd;
    for (sunindextype i = 0; i < n; ++i) zd[i] = (c * v1[i]) - v2[i];
    return;
  }
  if (a == b) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * (xd[i] + yd[i]);
    return;
  }
  if (a == -b) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * (xd[i] - yd[i]);
    return;
  }
  for (sunindextype i = 0; i < n; ++i) zd[i] = (a * xd[i]) + (b * yd[i]);
}

// z <- c x, as N_VScale_Serial
void scale(double c, N_Vector x, N_Vector z) {
  const sunindextype n = len(x);
  const double* xd = data(x);
  double* zd = data(z);
  if (z == x) {
    for (sunindextype i = 0; i < n; ++i) zd[i] *= c;
  } else if (c == 1.0) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i];
  } else if (c == -1.0) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = -xd[i];
  } else {
    for (sunindextype i = 0; i < n; ++i) zd[i] = c * xd[i];
  }
}

// sum_i (x_i w_i)^2, in order
double wsqr_sum(N_Vector x, N_Vector w) {
  const sunindextype n = len(x);
  const double *xd = data(x), *wd = data(w);
  double sum = 0.0;
  for (sunindextype i = 0; i < n; ++i) {
    const double p = xd[i] * wd[i];
    sum += p * p;
  }
  return sum;
}

double wrms_norm(N_Vector x, N_Vector w) {
  const double s = wsqr_sum(x, w) / static_cast<double>(len(x));
  return s <= 0.0 ? 0.0 : std::sqrt(s);
}

void abs_value(N_Vector x, N_Vector z) {
  const sunindextype n = len(x);
  const double* xd = data(x);
  double* zd = data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = std::fabs(xd[i]);
}

void inverse(N_Vector x, N_Vector z) {
  const sunindextype n = len(x);
  const double* xd = data(x);
  double* zd = data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = 1.0 / xd[i];
}

// ---- the dense matrix and its LU (SUNMatrix_Dense, SUNLinSol_Dense), column-major -------------

// A <- c A + I (SUNMatScaleAddI_Dense)
int scale_add_identity(double c, SUNMatrix A) {
  const sunindextype m = SM_ROWS_D(A), n = SM_COLUMNS_D(A);
  for (sunindextype j = 0; j < n; ++j) {
    double* a = SM_COLUMN_D(A, j);
    for (sunindextype i = 0; i < m; ++i) {
      a[i] *= c;
      if (i == j) a[i] += 1.0;
    }
  }
  return SUNMAT_SUCCESS;
}

// B <- A (SUNMatCopy_Dense)
int copy_matrix(SUNMatrix A, SUNMatrix B) {
  const sunindextype m = SM_ROWS_D(A), n = SM_COLUMNS_D(A);
  for (sunindextype j = 0; j < n; ++j) {
    const double* a = SM_COLUMN_D(A, j);
    double* b = SM_COLUMN_D(B, j);
    for (sunindextype i = 0; i < m; ++i) b[i] = a[i];
  }
  return SUNMAT_SUCCESS;
}

inline SUNLinearSolverContent_Dense dense_content(SUNLinearSolver S) {
  return static_cast<SUNLinearSolverContent_Dense>(S->content);
}

// LU with partial pivoting in place, column by column (SUNDlsMat_denseGETRF); 0 or k + 1 at a
// zero pivot in column k
sunindextype lu_factor(double** a, sunindextype m, sunindextype n, sunindextype* p) {
  for (sunindextype k = 0; k < n; ++k) {
    double* col_k = a[k];
    sunindextype l = k;
    for (sunindextype i = k + 1; i < m; ++i) {
      if (std::fabs(col_k[i]) > std::fabs(col_k[l])) l = i;
    }
    p[k] = l;
    if (col_k[l] == 0.0) return k + 1;
    if (l != k) {
      for (sunindextype i = 0; i < n; ++i) std::swap(a[i][l], a[i][k]);
    }
    const double mult = 1.0 / col_k[k];
    for (sunindextype i = k + 1; i < m; ++i) col_k[i] *= mult;
    for (sunindextype j = k + 1; j < n; ++j) {
      double* col_j = a[j];
      const double a_kj = col_j[k];
      if (a_kj != 0.0) {
        for (sunindextype i = k + 1; i < m; ++i) col_j[i] -= a_kj * col_k[i];
      }
    }
  }
  return 0;
}

// b <- A^-1 b from the factors (SUNDlsMat_denseGETRS)
void lu_solve(double** a, sunindextype n, const sunindextype* p, double* b) {
  for (sunindextype k = 0; k < n; ++k) {
    if (p[k] != k) std::swap(b[k], b[p[k]]);
  }
  for (sunindextype k = 0; k < n - 1; ++k) {
    const double* col_k = a[k];
    for (sunindextype i = k + 1; i < n; ++i) b[i] -= col_k[i] * b[k];
  }
  for (sunindextype k = n - 1; k > 0; --k) {
    const double* col_k = a[k];
    b[k] /= col_k[k];
    for (sunindextype i = 0; i < k; ++i) b[i] -= col_k[i] * b[k];
  }
  b[0] /= a[0][0];
}

int dense_setup(SUNLinearSolver S, SUNMatrix A) {
  SUNLinearSolverContent_Dense c = dense_content(S);
  c->last_flag = lu_factor(SM_COLS_D(A), SM_ROWS_D(A), SM_COLUMNS_D(A), c->pivots);
  return c->last_flag > 0 ? SUNLS_LUFACT_FAIL : SUNLS_SUCCESS;
}

int dense_solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, double /*tol*/) {
  N_VScale(1.0, b, x);
  lu_solve(SM_COLS_D(A), SM_ROWS_D(A), dense_content(S)->pivots, NV_DATA_S(x));
  dense_content(S)->last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}

}   // namespace

void use_compiled_dense_ops(SUNMatrix A, SUNLinearSolver S) {
  A->ops->scaleaddi = scale_add_identity;
  A->ops->copy = copy_matrix;
  S->ops->setup = dense_setup;
  S->ops->solve = dense_solve;
}

void use_compiled_serial_ops(N_Vector v) {
  v->ops->nvlinearsum = linear_sum;
  v->ops->nvscale = scale;
  v->ops->nvwrmsnorm = wrms_norm;
  v->ops->nvwsqrsumlocal = wsqr_sum;
  v->ops->nvabs = abs_value;
  v->ops->nvinv = inverse;
}

}   // namespace flexsim
