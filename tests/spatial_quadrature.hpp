// What the spatial kernel tests' long-double references share (spatial_kernels_test.cpp: the
// fixed-length unit and the platform; spatial_tele_kernels_test.cpp: the telescopic unit): the
// Gauss-Legendre rule on [0, 1] (reference_model.hpp's), the beam eigenvalues of MODEL.md §1
// refined by Newton, the cross and dot products, and the bound a kernel's output is held to.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "reference_model.hpp"

namespace flexsim::spatial_quadrature {

using reference::Real;

constexpr int kNodes = 32;   // Gauss-Legendre points on [0, 1] (a segment): exact to long-double round-off here
// Kernel (double) against the long-double reference: |kernel - ref| <= kTol (1 + the output's
// largest |ref|).  An output of the kernels sums at most 184 monomials ((4, 4, 1)'s foreshortening
// bias, expanded; 58 with nv, nw <= 2), each bounded by about that scale: independent round-offs
// add to about sqrt(184) x 1.1e-16 = 1.5e-15, the worst case (all of one sign) to 2e-14; kTol is
// between.  The reference's own error (long double, quadrature exact to its round-off) is a
// thousand times smaller.
constexpr double kTol = 1e-14;

/// The Gauss-Legendre rule on [0, 1] of kNodes points (the planar reference's).
inline const reference::Gauss& rule() {
  static const reference::Gauss r(kNodes);
  return r;
}

/// The eigenvalues the beam tables hold: four a family.
constexpr int kBeamModes = 4;

/// lambda_j (1-based) of cos l cosh l = -1 (clamped-free, a unit's) or +1 (free-free, the
/// platform's, SPATIAL.md S2): MODEL.md §1's value refined by Newton.
inline Real beam_lambda(int j, bool free_free) {
  const Real cf[kBeamModes] = {1.875104069L, 4.694091133L, 7.854757438L, 10.995540735L};   // MODEL.md §1
  const Real ff[kBeamModes] = {4.730040745L, 7.853204624L, 10.995607838L, 14.137165491L};
  const Real target = free_free ? 1 : -1;
  Real lam = (free_free ? ff : cf)[j - 1];
  for (int it = 0; it < 50; ++it)
    lam -= (std::cos(lam) * std::cosh(lam) - target) / (std::cos(lam) * std::sinh(lam) - std::sin(lam) * std::cosh(lam));
  return lam;
}

template <class T>
std::array<T, 3> cross(const std::array<T, 3>& a, const std::array<T, 3>& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
template <class T>
T dot(const std::array<T, 3>& a, const std::array<T, 3>& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/// The output's scale: its largest |ref|.
inline Real scale(const std::vector<Real>& ref) {
  Real s = 0;
  for (Real x : ref) s = std::max(s, std::fabs(x));
  return s;
}

inline double g_worst = 0;   // the largest |kernel - ref| / (1 + scale) seen, printed at the end

/// got - offset against ref within kTol (1 + scale); terms: the size of the terms an output sums
/// where it can exceed its value (the scale is then 1 + terms: the platform point's s-derivatives).
inline void expect_near(const std::string& what, const double* got, const std::vector<Real>& ref, double offset = 0,
                        Real terms = 0) {
  const Real s = 1 + std::max(scale(ref), terms);
  for (size_t i = 0; i < ref.size(); ++i) {
    const double err = double(std::fabs(Real(got[i]) - offset - ref[i]) / s);
    g_worst = std::max(g_worst, err);
    EXPECT_LE(err, kTol) << what << "[" << i << "]: kernel " << got[i] - offset << ", reference " << double(ref[i]);
  }
}

/// A kernel's shape set.
struct Shape {
  int nv, nw, nt;
};
/// The generated catalogue's shape sets, from its own list (spatial_unit_kernels(), ...).
template <class List>
std::vector<Shape> shapes(const List& kernels) {
  std::vector<Shape> out;
  for (const auto* k : kernels) out.push_back({k->nv, k->nw, k->nt});
  return out;
}

}  // namespace flexsim::spatial_quadrature
