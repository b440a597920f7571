// The spatial model's energies and angular momentum (SPATIAL.md S4, S6), from the elements of
// reference.cpp: T = sum 1/2 m |x'|^2 + 1/2 w.I w, V = sum -m g.x + 1/2 K beta^2 + V_earth (orbit),
// H = sum I w + m (x - x_c) x (x' - x_c') about the mass centre x_c, inertial components.
#include <Eigen/Geometry>

#include "flexsim/spatial/reference.hpp"

namespace flexsim::spatial {

using reference::Mass;
using reference::Real;
using reference::V3;

double kinetic_energy(const Model& m, const double* q, const double* qd) {
  Real T = 0;
  for (const Mass& e : reference::masses(m, q, qd, nullptr, false))
    T += e.m * e.v.squaredNorm() / 2 + e.w.dot(e.I * e.w) / 2;
  return static_cast<double>(T);
}

double potential_energy(const Model& m, const double* q) {
  const std::vector<double> rest(m.n, 0.0);
  const V3 g = m.gravity.cast<Real>();
  Real V = 0;
  for (const Mass& e : reference::masses(m, q, rest.data(), nullptr, false)) V -= e.m * g.dot(e.x);
  Real Vg;
  Eigen::Matrix<Real, Eigen::Dynamic, 1> Qg;
  reference::earth_field(m, q, Vg, Qg);
  V += Vg;
  for (std::size_t u = 0; u < m.desc.units.size(); ++u) {
    const int b = m.beta(u);
    if (b >= 0) V += Real(m.desc.units[u].joint.stiffness) * q[b] * q[b] / 2;
  }
  return static_cast<double>(V);
}

std::array<double, 3> angular_momentum(const Model& m, const double* q, const double* qd) {
  const std::vector<Mass> es = reference::masses(m, q, qd, nullptr, false);
  Real M = 0;
  V3 xc = V3::Zero(), vc = V3::Zero();
  for (const Mass& e : es) {
    M += e.m;
    xc += e.m * e.x;
    vc += e.m * e.v;
  }
  xc /= M;
  vc /= M;
  V3 H = V3::Zero();
  for (const Mass& e : es) H += e.I * e.w + e.m * (e.x - xc).cross(e.v - vc);
  return {static_cast<double>(H.x()), static_cast<double>(H.y()), static_cast<double>(H.z())};
}

}   // namespace flexsim::spatial
