// The exponential Adams-Bashforth method (Nørsett 1969; Hochbruck & Ostermann, "Exponential
// multistep methods of Adams-type", BIT 51, 2011) at a fixed step h, for y' = f(t, y) written as
// y' = J y + N(t, y) with a constant matrix J (the Jacobian at the start) and N = f - J y:
//
//   y_{n+1} = e^{hJ} y_n + h int_0^1 e^{(1-s)hJ} P(s) ds,
//
// P the polynomial through N's last k values N_n, ..., N_{n-k+1} at s = 0, -1, ..., -(k-1).  In
// backward differences, P(s) = sum_{j<k} p_j(s) nabla^j N_n with p_j(s) = s (s+1) ... (s+j-1) / j!,
// and since e^{hJ} - I = hJ phi_1(hJ), the step is an increment on y_n:
//
//   y_{n+1} = y_n + h phi_1(hJ) f_n + h sum_{1<=j<k} g_j(hJ) nabla^j N_n,
//   g_j(Z) = int_0^1 e^{(1-s)Z} p_j(s) ds = sum_m d_jm m! phi_{m+1}(Z),  p_j(s) = sum_m d_jm s^m,
//
// phi_j(Z) = sum_{r>=0} Z^r / (r+j)!.  Order k, one right-hand side a step.  This form, not the
// one with e^{hJ} y_n and the Lagrange weights of N_{n-i} (the same method), because of
// round-off: those weights alternate and sum in size to about 1150 at k = 12, and over one
// orbit of case 1 the pitch then drifted 5.8e-10 in 556 s; differences of a smooth history
// are exact, the g_j are small, and the increment adds to y_n with a compensated sum.
//
// The local error of a step (docs/numerics.md, "Its local error"): P interpolates N at k points;
// the polynomial through the k + 1 points n+1, ..., n-k+1 differs from it by p_k(s) nabla^k N_{n+1},
// so the step's local error is, to O(h^{k+2}),
//
//   le_{n+1} = h g_k(hJ) nabla^k N_{n+1}      (Milne's device: corrector of order k+1 - predictor),
//
// with g_k(hJ) taken as (gamma_k / gamma_{k-1}) g_{k-1}(hJ), gamma_j = g_j(0) = int_0^1 p_j: the
// weight already formed for nabla^{k-1} (no matrix function more at the start; within 2 % of
// g_k(z) for every scalar z, since p_k = p_{k-1} (s + k - 1) / k and (s + k - 1) / k lies in
// [1 - 1/k, 1]).  It costs one subtraction a component in push() and an n x n product.
//
// Why (docs/numerics.md): the linear part is integrated exactly, so a fast oscillation of J
// (case 1's 19.6 rad/s bending mode) has no phase error of its own; the error is that of
// Adams-Bashforth on N, which is smaller than f by about how far the solution's Jacobian moves
// from J.  At J = 0 it is the classical Adams-Bashforth method of order k.
#pragma once

#include <Eigen/Dense>
#include <vector>

namespace flexsim {

class ExponentialAdams {
 public:
  /// J: n x n; h > 0; order k >= 1.
  ExponentialAdams(const Eigen::MatrixXd& J, double h, int k);

  int order() const { return k_; }
  double h() const { return h_; }
  /// Appends the newest point (y_n, f_n = f(t_n, y_n)) to the history: the differences of
  /// N = f - J y.  For the y advance() left the compensated sum's carry is kept; any other y (a
  /// starting step) starts it at zero.
  void push(const double* y, const double* f);
  /// Whether the history holds k values (advance() may be called).
  bool ready() const { return count_ >= k_; }
  /// Whether the history holds k + 1 values: local_error() of the newest step may be called.
  bool has_local_error() const { return count_ > k_; }
  /// The estimated local error le_{n+1} (above) of the step to the newest y pushed, as if it had
  /// been taken from the history before it (whatever took it: advance() or a starting step).
  const Eigen::VectorXd& local_error();
  /// y <- y_{n+1} from the newest point pushed and the history.
  void advance(double* y);
  /// [h phi_1(hJ), h g_1(hJ), ..., h g_{k-1}(hJ)]: for the tests (at J = 0, h times the
  /// Adams-Bashforth coefficients of the backward differences, 1, 1/2, 5/12, 3/8, ...).
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const RowMajor& weights() const { return G_; }

 private:
  int n_, k_;
  double h_;
  // row-major: y += G z is n dot products of length nk (Eigen's column-major product of a
  // 13 x 156 matrix was 27 % of a case 1 run's samples, this one 18 %)
  RowMajor J_;
  RowMajor G_;   // n x nk: [h phi_1, h g_1, ..., h g_{k-1}]
  Eigen::VectorXd z_;   // [f_n; nabla N_n; ...; nabla^{k-1} N_n]
  Eigen::VectorXd d_;   // nabla^0 .. nabla^{k-1} N_n, n each
  Eigen::VectorXd dk_;   // nabla^k N of the newest point (once k + 1 are pushed)
  RowMajor L_;   // n x n: (gamma_k / gamma_{k-1}) h g_{k-1}(hJ)
  Eigen::VectorXd le_;   // local_error()
  Eigen::VectorXd y_, c_;   // y_n and its compensated-sum carry
  Eigen::VectorXd tmp_;   // n: J y, G z
  int count_ = 0;
};

}   // namespace flexsim
