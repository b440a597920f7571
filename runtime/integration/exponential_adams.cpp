#include "flexsim/exponential_adams.hpp"

#include <cmath>
#include <stdexcept>

namespace flexsim {

namespace {

/// phi_0(Z) = e^Z, ..., phi_kmax(Z): the series at Z / 2^s, ||Z / 2^s||_1 <= 1/2, then s times
/// phi_j(2Z) = 2^-j (phi_0(Z) phi_j(Z) + sum_{i=1..j} phi_i(Z) / (j-i)!)  (Skaflestad & Wright,
/// "The scaling and modified squaring method for matrix functions related to the exponential",
/// Appl. Numer. Math. 59, 2009).
using MatrixL = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;

std::vector<MatrixL> phi_functions(const MatrixL& Z, int kmax) {
  const int n = static_cast<int>(Z.rows());
  const long double norm = Z.cwiseAbs().colwise().sum().maxCoeff();
  const int s = norm > 0.5L ? static_cast<int>(std::ceil(std::log2(norm / 0.5L))) : 0;
  const MatrixL X = Z / std::ldexp(1.0L, s);
  const MatrixL I = MatrixL::Identity(n, n);
  std::vector<long double> inv_fact(kmax + 1, 1.0L);
  for (int i = 1; i <= kmax; ++i) inv_fact[i] = inv_fact[i - 1] / i;
  // phi_kmax(X) = sum_{r=0..R} X^r / (r+kmax)! by Horner: ((X/(R+kmax) + I) X/(R-1+kmax) + I) ...
  // / kmax!; 1/2^R / R! < 1e-30.  Then downwards phi_j = X phi_{j+1} + I / j!, whose error a
  // step is multiplied by ||X|| <= 1/2: one series, not one for each j (36 products, not 312)
  const int R = 24;
  MatrixL P = I;
  for (int r = R; r >= 1; --r) P = I + X * P / static_cast<long double>(r + kmax);
  std::vector<MatrixL> phi(kmax + 1);
  phi[kmax] = P * inv_fact[kmax];
  for (int j = kmax - 1; j >= 0; --j) phi[j] = X * phi[j + 1] + I * inv_fact[j];
  for (int d = 0; d < s; ++d) {
    std::vector<MatrixL> next(kmax + 1);
    for (int j = 0; j <= kmax; ++j) {
      MatrixL sum = phi[0] * phi[j];
      for (int i = 1; i <= j; ++i) sum += phi[i] * inv_fact[j - i];
      next[j] = sum / std::ldexp(1.0L, j);
    }
    phi.swap(next);
  }
  return phi;
}

}   // namespace

ExponentialAdams::ExponentialAdams(const Eigen::MatrixXd& J, double h, int k)
    : n_(static_cast<int>(J.rows())), k_(k), h_(h), J_(J) {
  if (J.rows() != J.cols() || !(h > 0) || k < 1)
    throw std::invalid_argument("ExponentialAdams: J square, h > 0, k >= 1");
  const std::vector<MatrixL> phi = phi_functions(static_cast<long double>(h) * J.cast<long double>(), k);
  G_.resize(n_, n_ * k);
  std::vector<long double> d(1, 1.0L);   // p_j(s) = s (s+1) ... (s+j-1) / j!, coefficients d_jm of s^m
  long double gamma[2] = {0, 0};   // gamma_{k-1}, gamma_k: int_0^1 p_j = sum_m d_jm / (m + 1)
  for (int j = 0; j <= k; ++j) {
    if (j > 0) {
      std::vector<long double> next(d.size() + 1, 0.0L);
      for (std::size_t m = 0; m < d.size(); ++m) {
        next[m] += d[m] * (j - 1) / j;   // p_j = p_{j-1} (s + j - 1) / j
        next[m + 1] += d[m] / j;
      }
      d.swap(next);
    }
    if (j >= k - 1) {
      for (std::size_t m = 0; m < d.size(); ++m) gamma[j - (k - 1)] += d[m] / static_cast<long double>(m + 1);
    }
    if (j == k) break;
    MatrixL g = MatrixL::Zero(n_, n_);   // g_j = sum_m d_jm m! phi_{m+1}
    long double mfact = 1;
    for (std::size_t m = 0; m < d.size(); ++m) {
      if (m > 0) mfact *= m;
      g += (d[m] * mfact) * phi[m + 1];
    }
    G_.middleCols(n_ * j, n_) = (static_cast<long double>(h) * g).cast<double>();
  }
  L_ = (static_cast<double>(gamma[1] / gamma[0]) * G_.middleCols(n_ * (k - 1), n_)).eval();
  z_.setZero(n_ * k);
  d_.setZero(n_ * k);
  dk_.setZero(n_);
  le_.setZero(n_);
  y_.setZero(n_);
  c_.setZero(n_);
  tmp_.setZero(n_);
}

void ExponentialAdams::push(const double* y, const double* f) {
  const Eigen::Map<const Eigen::VectorXd> yv(y, n_), fv(f, n_);
  if (yv != y_) c_.setZero();   // not the y advance() left: no carry
  y_ = yv;
  // nabla^0 = N_{n+1}, nabla^j (new) = nabla^{j-1} (new) - nabla^{j-1} (old), in place
  tmp_.noalias() = J_ * yv;
  for (int i = 0; i < n_; ++i) {
    double prev = d_[i];
    d_[i] = f[i] - tmp_[i];
    for (int j = 1; j < k_; ++j) {
      const double old = d_[n_ * j + i];
      d_[n_ * j + i] = d_[n_ * (j - 1) + i] - prev;
      prev = old;
    }
    dk_[i] = d_[n_ * (k_ - 1) + i] - prev;   // nabla^k (new) = nabla^{k-1} (new) - nabla^{k-1} (old)
  }
  z_.head(n_) = fv;
  z_.tail(n_ * (k_ - 1)) = d_.tail(n_ * (k_ - 1));
  ++count_;
}

const Eigen::VectorXd& ExponentialAdams::local_error() {
  if (!has_local_error()) throw std::logic_error("ExponentialAdams::local_error before k + 1 values are pushed");
  le_.noalias() = L_ * dk_;   // le = (gamma_k / gamma_{k-1}) h g_{k-1}(hJ) nabla^k N_{n+1}
  return le_;
}

void ExponentialAdams::advance(double* y) {
  if (!ready()) throw std::logic_error("ExponentialAdams::advance before k values are pushed");
  // y_{n+1} = y_n + G z in a compensated sum (Kahan): c_ carries what the last sum lost
  tmp_.noalias() = G_ * z_;
  for (int i = 0; i < n_; ++i) {
    const double v = tmp_[i] + c_[i], s = y_[i] + v;
    c_[i] = v - (s - y_[i]);
    y_[i] = s;
    y[i] = s;
  }
}

}   // namespace flexsim
