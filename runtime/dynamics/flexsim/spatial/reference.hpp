// The spatial model's independent kinematics in long double (reference.cpp): every mass element
// of the system (SPATIAL.md S3 with no deflection) in inertial components, built from the
// description, not from the recursion's bodies, with its mass centre's and rotation's Jacobians.
// The dense solve, the energies and the tests' rates (dE/dt, dH/dt from the accelerations) use it.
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

/// An expansion point of the gradient potential (a body frame's origin) and its Jacobian.
struct Anchor {
  V3 x;
  MatX Jx;
};

/// The elements at (q, q', q'') (qdd nullptr: zero, which gives the velocity-product accelerations);
/// `anchors` (may be nullptr) receives the expansion points.
std::vector<Mass> masses(const Model& m, const double* q, const double* qd, const long double* qdd, bool jacobians,
                         std::vector<Anchor>* anchors = nullptr);

/// The Earth's potential V (orbit scenes, Model::field) and its generalized forces Q = -dV/dq
/// (size n), exact derivatives of the expansion or of the quadrature through the Jacobians.
void earth_field(const Model& m, const double* q, Real& V, Eigen::Matrix<Real, Eigen::Dynamic, 1>& Q);

/// d/dt (T + V) from the accelerations q'' (energies as kinetic_energy + potential_energy).
Real energy_rate(const Model& m, const double* q, const double* qd, const long double* qdd);

/// dH/dt about the mass centre and dP/dt, inertial, from the accelerations q''.
void momentum_rates(const Model& m, const double* q, const double* qd, const long double* qdd, V3& dH, V3& dP);

}   // namespace flexsim::spatial::reference
