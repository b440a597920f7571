// The spatial model's independent kinematics in long double (reference.cpp): every mass element
// of the system (SPATIAL.md S3) in inertial components, built from the description, not from the
// recursion's bodies or the generated kernels, with its mass centre's and rotation's Jacobians; a
// flexible unit's line mass by Gauss points with their foreshortening pairs (MODEL.md §2a) and
// its twist by rotary elements, a flexible platform's beam the same way on [-L/2, L/2] with the
// base hanging at its deformed point s (reference_shapes.cpp: its own shapes).  The dense solve, the
// energies and the tests' rates (dE/dt, dH/dt from the accelerations) use it.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "flexsim/spatial/dynamics.hpp"

namespace flexsim::spatial::reference {

using Real = long double;
using V3 = Eigen::Matrix<Real, 3, 1>;
using M3 = Eigen::Matrix<Real, 3, 3>;
using MatX = Eigen::Matrix<Real, Eigen::Dynamic, Eigen::Dynamic>;

/// One rigid mass element, inertial components: mass, mass centre x, its velocity and
/// acceleration, inertia about x, angular velocity and acceleration; with `jacobians`,
/// x' = Jx q' and omega = Jw q' (3 x n).
struct Mass {
  Real m = 0;
  V3 x, v, a, w, dw;
  M3 I;
  MatX Jx, Jw;
  // the Earth's field (SPATIAL.md S4): the anchor the element's mass is expanded about (an index
  // into `anchors`; -1: no field, a rotor); its inertia a rigid body's (MacCullagh about x) or a
  // line mass's (expanded with its mass about the anchor), half its length along its axis
  int anchor = -1;
  bool rigid = false;
  V3 half = V3::Zero();
};

/// The truncated foreshortening of one stiffened mass element m (MODEL.md §2a): the point P_r =
/// D_k + C_k x e_x of the undeflected axis and the vector P_c = C_k c(x) e_x, each with its
/// velocity, acceleration and Jacobian; the element's energies gain T = -m P_r'.P_c' and
/// V = m g.P_c (its position P_0 - P_c with P_c's products with the deflection dropped).
struct Pair {
  Real m = 0;
  V3 xr, vr, ar, xc, vc, ac;
  MatX Jr, Jc;
  int anchor = -1;   ///< the unit's expansion point (Mass::anchor) for the Earth's field
};

/// An expansion point of the gradient potential (a body frame's origin) and its Jacobian.
struct Anchor {
  V3 x;
  MatX Jx;
};

/// The elements at (q, q', q'') (qdd nullptr: zero, which gives the velocity-product accelerations);
/// `anchors` (may be nullptr) receives the expansion points, `pairs` the stiffened elements'
/// foreshortening (nullptr only for a model without stiffening: logic_error otherwise).
std::vector<Mass> masses(const Model& m, const double* q, const double* qd, const long double* qdd, bool jacobians,
                         std::vector<Anchor>* anchors = nullptr, std::vector<Pair>* pairs = nullptr);

/// The springs' potential (joints' K beta^2 / 2; flexible units' 1/2 int EI v''^2 + EI_w w''^2 +
/// GJ tau'^2 dx by the Gauss points, a flexible platform's 1/2 int EI v''^2 + EI_w w''^2 dx) and, if `grad` is given, its gradient along q (size n).
Real springs(const Model& m, const double* q, Eigen::Matrix<Real, Eigen::Dynamic, 1>* grad);

/// The dampers' generalized forces c q' (joints' on beta, Flex::damping and PlatformFlex::damping
/// on the modal coordinates).
Eigen::Matrix<Real, Eigen::Dynamic, 1> dampers(const Model& m, const double* qd);

/// The first moment sum m x of the elements and pairs (P_0 - P_c the stiffened element's point),
/// the same of their velocities and accelerations, and their mass.
struct Moments {
  Real m = 0;
  V3 x = V3::Zero(), v = V3::Zero(), a = V3::Zero();
};
Moments moments(const std::vector<Mass>& es, const std::vector<Pair>& pairs);

// ---- reference_shapes.cpp: the flexible units' shapes, on xi = x / L in [0, 1]
/// d^order phi_j / dxi^order of the clamped-free mode j (1-based), phi_j(1) = 1.
Real clamped_free(int j, Real xi, int order);
/// The same of the free-free elastic mode j (the platform's, xi = x / L + 1/2), phi_j(1) = 1.
Real free_free(int j, Real xi, int order);
/// d^order / dxi^order of sin((2j - 1) pi xi / 2), the twist's mode j.
Real twist_shape(int j, Real xi, int order);
/// Gauss-Legendre points on [0, 1]: kGaussPoints of them, exact to long-double round-off on the
/// shapes' products (docs/spatial.md, "The dense reference").
constexpr int kGaussPoints = 24;
struct Quadrature {
  std::vector<Real> x, w;
};
const Quadrature& gauss_legendre();

/// The Earth's potential V (orbit scenes, Model::field) and its generalized forces Q = -dV/dq
/// (size n), exact derivatives of the expansion or of the quadrature through the Jacobians.
void earth_field(const Model& m, const double* q, Real& V, Eigen::Matrix<Real, Eigen::Dynamic, 1>& Q);

/// d/dt (T + V) from the accelerations q'' (energies as kinetic_energy + potential_energy).
Real energy_rate(const Model& m, const double* q, const double* qd, const long double* qdd);

/// dH/dt about the mass centre and dP/dt, inertial, from the accelerations q''.
void momentum_rates(const Model& m, const double* q, const double* qd, const long double* qdd, V3& dH, V3& dP);

}   // namespace flexsim::spatial::reference
