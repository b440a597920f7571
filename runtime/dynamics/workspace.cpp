#include "flexsim/workspace.hpp"

namespace flexsim {

Workspace::Workspace(const Model& m) {
  bodies.resize(m.bodies.size());
  int size = 0;
  for (std::size_t i = 0; i < m.bodies.size(); ++i) {
    bodies[i].arena = size;
    size += articulated_size(m.bodies[i]);
  }
  arena.assign(size, 0.0);
  psi.assign(m.bodies.size(), 0.0);
  cos_psi.assign(m.bodies.size(), 1.0);
  sin_psi.assign(m.bodies.size(), 0.0);
  for (std::size_t i = 0; i < m.bodies.size(); ++i) {
    const Body& b = m.bodies[i];
    BodyWork& w = bodies[i];
    const int n = b.n, np = i > 0 ? m.bodies[i - 1].n : 0;
    w.qt.setZero(n);
    w.qtd.setZero(n);
    w.c.setZero(n);   // its rows past the joint's three stay 0: the kinematics writes rows 0-2 only
    w.RC.setZero(3, np);
    // its first two columns, dD_i/dD_{i-1} = I and d angle_i/dD_{i-1} = 0 (g and the angle do not
    // depend on D_{i-1}), once: the kinematics writes only the others
    if (np > 0) w.RC(0, 0) = w.RC(1, 1) = 1;
    w.J.assign(b.kernel->n_integrals, 0.0);
    w.dJ.assign(b.kernel->n_integrals, 0.0);
    w.Js.assign(b.stiffening ? b.stiffening->n_integrals : 0, 0.0);
    w.dJs.assign(w.Js.size(), 0.0);
    w.M.setZero(n, n);
    w.L.setZero(n, n);
    w.L_inv_diag.setZero(n);
    w.w.setZero(n);
    w.x.setZero(n);
  }
}

}   // namespace flexsim
