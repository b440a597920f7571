// cos and sin of many angles at once, for the kinematics' batch of every body's angle psi_i.
#pragma once

namespace flexsim {

/// c[k] = cos x[k], s[k] = sin x[k] for k < n, vectorized across k (cos_sin.cpp).  Within 1.6 ulp
/// of each value for |x| < 1000, 2.3 ulp up to kCosSinReduced, and 2^-52 absolute (tests/cos_sin_test.cpp);
/// std::cos and std::sin beyond it and for infinities and NaN.  The same bits on every x86-64
/// processor (no fused multiply-adds).
void cos_sin(int n, const double* x, double* c, double* s);

/// The largest |x| that cos_sin reduces itself (k = round(x 2/pi) < 2^20: the first two parts of
/// its three-part pi/2 times k are exact).
inline constexpr double kCosSinReduced = 1.0e6;

}   // namespace flexsim
