// The spatial model's energies and angular momentum (SPATIAL.md S4, S6), from the elements of
// reference.cpp: T = sum 1/2 m |x'|^2 + 1/2 w.I w - sum_p m P_r'.P_c', V = sum -m g.x + sum_p m g.P_c +
// springs + V_earth (orbit), H = sum I w + m x x x' - sum_p m (P_r x P_c' + P_c x P_r') - X x V / m
// about the mass centre (X, V the first moments of moments()), inertial components: the momentum
// of the truncated Lagrangian's rotations (Noether), P_0 - P_c a stiffened element's point.
#include <Eigen/Geometry>

#include "flexsim/spatial/reference.hpp"

namespace flexsim::spatial {

using reference::Mass;
using reference::Real;
using reference::V3;

namespace {

Real kinetic(const std::vector<Mass>& es, const std::vector<reference::Pair>& pairs) {
  Real T = 0;
  for (const Mass& e : es) T += e.m * e.v.squaredNorm() / 2 + e.w.dot(e.I * e.w) / 2;
  for (const reference::Pair& p : pairs) T -= p.m * p.vr.dot(p.vc);
  return T;
}

/// V of the elements' positions (whatever their rates), the springs' and the Earth's.
Real potential(const Model& m, const double* q, const std::vector<Mass>& es, const std::vector<reference::Pair>& pairs) {
  const V3 g = m.gravity.cast<Real>();
  Real V = 0;
  for (const Mass& e : es) V -= e.m * g.dot(e.x);
  for (const reference::Pair& p : pairs) V += p.m * g.dot(p.xc);
  Real Vg;
  Eigen::Matrix<Real, Eigen::Dynamic, 1> Qg;
  reference::earth_field(m, q, Vg, Qg);
  return V + Vg + reference::springs(m, q, nullptr);
}

}   // namespace

double kinetic_energy(const Model& m, const double* q, const double* qd) {
  std::vector<reference::Pair> pairs;
  const std::vector<Mass> es = reference::masses(m, q, qd, nullptr, false, nullptr, &pairs);
  return static_cast<double>(kinetic(es, pairs));
}

double potential_energy(const Model& m, const double* q) {
  const std::vector<double> rest(m.n, 0.0);
  std::vector<reference::Pair> pairs;
  const std::vector<Mass> es = reference::masses(m, q, rest.data(), nullptr, false, nullptr, &pairs);
  return static_cast<double>(potential(m, q, es, pairs));
}

std::array<double, 2> energies(const Model& m, const double* q, const double* qd) {
  std::vector<reference::Pair> pairs;
  const std::vector<Mass> es = reference::masses(m, q, qd, nullptr, false, nullptr, &pairs);
  return {static_cast<double>(kinetic(es, pairs)), static_cast<double>(potential(m, q, es, pairs))};
}

std::array<double, 3> angular_momentum(const Model& m, const double* q, const double* qd) {
  std::vector<reference::Pair> pairs;
  const std::vector<Mass> es = reference::masses(m, q, qd, nullptr, false, nullptr, &pairs);
  const reference::Moments c = reference::moments(es, pairs);
  V3 H = -c.x.cross(c.v) / c.m;
  for (const Mass& e : es) H += e.I * e.w + e.m * e.x.cross(e.v);
  for (const reference::Pair& p : pairs) H -= p.m * (p.xr.cross(p.vc) + p.xc.cross(p.vr));
  return {static_cast<double>(H.x()), static_cast<double>(H.y()), static_cast<double>(H.z())};
}

}   // namespace flexsim::spatial
