// The dense reference's own shapes in long double (SPATIAL.md S2, S3, MODEL.md §1), independent of
// the generated kernels: the clamped-free modes of the units on [0, 1],
//   phi(xi) = cosh(l xi) - cos(l xi) - sigma (sinh(l xi) - sin(l xi)),  sigma = (cosh l + cos l) / (sinh l + sin l),
//   cos l cosh l = -1,
// and the free-free elastic modes of the platform (xi = x / L + 1/2),
//   phi(xi) = cosh(l xi) + cos(l xi) - sigma (sinh(l xi) + sin(l xi)),  sigma = (cosh l - cos l) / (sinh l - sin l),
//   cos l cosh l = 1,
// normalised to phi(1) = 1, with cosh - sigma sinh written a e^{l (xi - 1)} + b e^{-l xi},
// a = (1 - sigma) e^l / 2, b = (1 + sigma) / 2, so that no term exceeds O(1) (cosh 11 is 3e4);
// and Gauss-Legendre nodes on [0, 1] by Newton's method on P_n.
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "flexsim/spatial/reference.hpp"

namespace flexsim::spatial::reference {

namespace {

constexpr Real kPi = 3.141592653589793238462643383279502884L;

/// phi = (a e^{l (xi - 1)} + b e^{-l xi} + kc cos(l xi) + ks sin(l xi)) / norm.
struct Mode {
  Real l, sigma, a, b, kc, ks, norm;
};

/// Mode j of the clamped-free (free_free false) or free-free beam: MODEL.md's roots of
/// cos l cosh l = -+1 to 10 digits, refined by Newton on cos l -+ 1 / cosh l (the same root,
/// without cosh's growth); (2j - 1) pi / 2 or (2j + 1) pi / 2 beyond them.
Mode make_mode(int j, bool free_free) {
  static const Real clamped[] = {1.875104069L, 4.694091133L, 7.854757438L, 10.995540735L};
  static const Real free_ends[] = {4.730040745L, 7.853204624L, 10.995607838L, 14.137165491L};
  const Real sign = free_free ? -1 : 1;   // cos l + sign / cosh l = 0
  Real l = j <= 4 ? (free_free ? free_ends : clamped)[j - 1] : (2 * j + (free_free ? 1 : -1)) * kPi / 2;
  for (int it = 0; it < 6; ++it) {
    const Real f = std::cos(l) + sign / std::cosh(l), df = -std::sin(l) - sign * std::tanh(l) / std::cosh(l);
    l -= f / df;
  }
  Mode m;
  m.l = l;
  // clamped-free: sigma = (cosh + cos) / (sinh + sin), kc = -1, ks = sigma;
  // free-free:    sigma = (cosh - cos) / (sinh - sin), kc = 1,  ks = -sigma
  const Real den = std::sinh(l) + sign * std::sin(l);
  m.sigma = (std::cosh(l) + sign * std::cos(l)) / den;
  const Real one_minus = (sign * (std::sin(l) - std::cos(l)) - std::exp(-l)) / den;   // 1 - sigma without cancellation
  m.a = one_minus * std::exp(l) / 2;
  m.b = (1 + m.sigma) / 2;
  m.kc = -sign;
  m.ks = sign * m.sigma;
  m.norm = m.a + m.b * std::exp(-l) + m.kc * std::cos(l) + m.ks * std::sin(l);   // phi(1) before normalising
  return m;
}

const Mode& mode(int j, bool free_free) {
  // built once (a static's initialisation is thread-safe), beyond any unit's or platform's modes
  static const std::vector<Mode> modes[2] = {[] {
                                               std::vector<Mode> r;
                                               for (int i = 1; i <= 16; ++i) r.push_back(make_mode(i, false));
                                               return r;
                                             }(),
                                             [] {
                                               std::vector<Mode> r;
                                               for (int i = 1; i <= 16; ++i) r.push_back(make_mode(i, true));
                                               return r;
                                             }()};
  const std::vector<Mode>& set = modes[free_free];
  if (j < 1 || j > static_cast<int>(set.size()))
    throw std::out_of_range(std::string("reference: ") + (free_free ? "free-free" : "clamped-free") + " mode " +
                            std::to_string(j));
  return set[j - 1];
}

Real shape(const Mode& m, Real xi, int order) {
  const Real ln = std::pow(m.l, order), shift = order * kPi / 2;   // d^n cos(l xi) = l^n cos(l xi + n pi / 2)
  const Real sign = order % 2 ? -1 : 1;
  const Real value = m.a * std::exp(m.l * (xi - 1)) + sign * m.b * std::exp(-m.l * xi) +
                     m.kc * std::cos(m.l * xi + shift) + m.ks * std::sin(m.l * xi + shift);
  return ln * value / m.norm;
}

}   // namespace

Real clamped_free(int j, Real xi, int order) { return shape(mode(j, false), xi, order); }

Real free_free(int j, Real xi, int order) { return shape(mode(j, true), xi, order); }

Real twist_shape(int j, Real xi, int order) {   // sin((2j - 1) pi xi / 2) and its derivatives in xi
  const Real k = (2 * j - 1) * kPi / 2;
  return std::pow(k, order) * std::sin(k * xi + order * kPi / 2);
}

const Quadrature& gauss_legendre() {
  static const Quadrature rule = [] {
    Quadrature r;
    const int n = kGaussPoints;
    r.x.resize(n);
    r.w.resize(n);
    for (int i = 0; i < n; ++i) {
      Real t = std::cos(kPi * (i + Real(0.75)) / (n + Real(0.5))), dp = 0;
      for (int it = 0; it < 100; ++it) {
        Real p0 = 1, p1 = t;   // P_n(t) by the three-term recurrence, P_n'(t) from P_n, P_{n-1}
        for (int k = 2; k <= n; ++k) {
          const Real p2 = ((2 * k - 1) * t * p1 - (k - 1) * p0) / k;
          p0 = p1;
          p1 = p2;
        }
        dp = n * (t * p1 - p0) / (t * t - 1);
        const Real step = p1 / dp;
        t -= step;
        if (std::fabs(step) < 1e-21L) break;
      }
      r.x[i] = (1 - t) / 2;   // on [0, 1]
      r.w[i] = 1 / ((1 - t * t) * dp * dp);   // 2 / ((1 - t^2) P_n'^2), halved
    }
    return r;
  }();
  return rule;
}

}   // namespace flexsim::spatial::reference
