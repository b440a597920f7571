// The kinematics' batch of cos and sin (cos_sin.cpp) against long double cosl and sinl.
//
// Where its error comes from: the reduction r = x - k pi/2 is rounded twice (up to an ulp of r,
// which grows with k: the second part of pi/2 times k has bits below r's last), and Horner's rule
// and the last addition of the Taylor polynomials round about once more (1.13 ulp measured on
// |x| < pi/4, where k = 0).  glibc's cos and sin are within 0.52 ulp on the same angles.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "flexsim/cos_sin.hpp"

namespace {

using flexsim::cos_sin;

struct Errors {
  double ulp = 0;   // largest |error| in ulps of the exact value
  double abs = 0;   // largest |error|
};

Errors errors(const std::vector<double>& x) {
  std::vector<double> c(x.size()), s(x.size());
  cos_sin(static_cast<int>(x.size()), x.data(), c.data(), s.data());
  Errors e;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const long double exact[2] = {cosl(x[i]), sinl(x[i])};
    const double got[2] = {c[i], s[i]};
    for (int j = 0; j < 2; ++j) {
      const double err = static_cast<double>(fabsl(got[j] - exact[j]));
      const double v = static_cast<double>(exact[j]);   // sin 0 = 0: no ilogb (INT_MIN)
      const double ulp =
          v == 0 ? std::numeric_limits<double>::denorm_min() : std::ldexp(1.0, std::max(std::ilogb(v), -1022) - 52);
      e.ulp = std::max(e.ulp, err / ulp);
      e.abs = std::max(e.abs, err);
    }
  }
  return e;
}

std::vector<double> uniform(double range, int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-range, range);
  std::vector<double> x(n);
  for (double& v : x) v = u(rng);
  return x;
}

// Measured over 2^20 angles each: 1.13, 1.45, 1.57 and 2.26 ulp, and at most 1.72 2^-53
// absolute (at |x| < 1e6).  Bounds: 1.5, 2, 2 and 3 ulp, 2^-52 absolute.
TEST(CosSin, WithinItsUlpBoundsOfLongDouble) {
  const struct {
    double range, ulps;
  } cases[] = {{0.7853981633974483, 1.5}, {10, 2}, {1000, 2}, {flexsim::kCosSinReduced, 3}};
  for (const auto& c : cases) {
    const Errors e = errors(uniform(c.range, 1 << 20, 11));
    EXPECT_LT(e.ulp, c.ulps) << "|x| < " << c.range;
    EXPECT_LT(e.abs, std::ldexp(1.0, -52)) << "|x| < " << c.range;
    std::printf("|x| < %g: %.3f ulp, %.3f 2^-53 absolute\n", c.range, e.ulp, e.abs / std::ldexp(1.0, -53));
  }
}

// Next to the multiples of pi/2, where r is small and a reduction with pi/2 in fewer parts would
// lose r's digits: the doubles nearest k pi/2 and their neighbours (measured 0.50 ulp).
TEST(CosSin, NearMultiplesOfHalfPiKeepsTheSmallValuesDigits) {
  std::vector<double> x;
  const long double half_pi = 1.5707963267948966192313216916397514L;
  for (long k = -3000; k <= 3000; ++k) {
    double v = static_cast<double>(k * half_pi);
    for (int d = 0; d < 3; ++d) v = std::nextafter(v, -1e300);
    for (int d = 0; d < 7; ++d, v = std::nextafter(v, 1e300)) x.push_back(v);
  }
  for (long k = 636600; k < 636620; ++k) x.push_back(static_cast<double>(k * half_pi));   // k near 2^20
  EXPECT_LT(errors(x).ulp, 1.0);
}

// Beyond the reduced range, and infinities and NaN: std::cos and std::sin themselves.
TEST(CosSin, BeyondTheReducedRangeIsTheLibrarys) {
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<double> x = {std::nextafter(flexsim::kCosSinReduced, 1e300), -2e6, 1e300, -7.5e15, inf, -inf,
                                 std::numeric_limits<double>::quiet_NaN()};
  std::vector<double> c(x.size()), s(x.size());
  cos_sin(static_cast<int>(x.size()), x.data(), c.data(), s.data());
  for (std::size_t i = 0; i + 3 < x.size(); ++i) {
    EXPECT_EQ(c[i], std::cos(x[i])) << x[i];
    EXPECT_EQ(s[i], std::sin(x[i])) << x[i];
  }
  for (std::size_t i = x.size() - 3; i < x.size(); ++i) EXPECT_TRUE(std::isnan(c[i]) && std::isnan(s[i])) << x[i];
  cos_sin(0, nullptr, nullptr, nullptr);   // nothing to do
}

// The same bits for an angle wherever it sits in the batch: in the vector loop's body or its
// scalar remainder (both without fused multiply-adds), alone or among others.
TEST(CosSin, TheSameBitsAtEveryPositionOfTheBatch) {
  const std::vector<double> x = uniform(50, 1003, 5);
  std::vector<double> c(x.size()), s(x.size());
  cos_sin(static_cast<int>(x.size()), x.data(), c.data(), s.data());
  for (std::size_t i = 0; i < x.size(); ++i) {
    double ci, si;
    cos_sin(1, &x[i], &ci, &si);
    ASSERT_EQ(ci, c[i]) << i;
    ASSERT_EQ(si, s[i]) << i;
  }
}

}   // namespace
