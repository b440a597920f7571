#include "flexsim/body_terms.hpp"

#include <stdexcept>
#include <string>

#include "flexsim/small.hpp"

namespace flexsim {

namespace {

template <int N>
void body_terms_body(const Model& m, const Body& b, BodyWork& w) {
  const generated::BodyKernel& k = *b.kernel;
  const int n = small::size<N>(b.n);
  const double* z = w.qt.data() + 2;
  const double* zd = w.qtd.data() + 2;
  // h_i, dV_e,i and dV_g,i only make w~: on the stack, not in the workspace
  double h[kMaxN], dVe[kMaxN], dVg[kMaxN];
  w.shape_integrals(b);
  // a telescopic unit at rest in l (a locked length, or held between ramps): the kernel without
  // the terms of l', which vanish exactly
  const generated::DynamicsFn dynamics = k.locked_dynamics && w.qtd[n - 1] == 0 ? k.locked_dynamics : k.dynamics;
  dynamics(b.params, w.J.data(), w.dJ.data(), z, w.cs, zd, w.M.data(), h, dVe);
  if (b.payload) b.payload->dynamics(b.params, z, w.cs, zd, w.M.data(), h);
  double V = 0;
  switch (m.gravity) {
    case GravityModel::Gradient:
      (b.payload ? b.payload->gravity_gradient : k.gravity_gradient)(b.params, m.mu, w.J.data(), w.dJ.data(),
                                                                     w.qt.data(), z, w.cs, &V, dVg);
      break;
    case GravityModel::Uniform:
      (b.payload ? b.payload->gravity_uniform : k.gravity_uniform)(b.params, m.g, w.J.data(), w.dJ.data(), w.qt.data(),
                                                                   z, w.cs, &V, dVg);
      break;
    default:
      FLEXSIM_UNROLL
      for (int j = 0; j < n; ++j) dVg[j] = 0;
  }
  if (const generated::StiffeningKernel* st = b.stiffening) {   // additive: M~, h, dV_g of the foreshortening
    st->dynamics(b.params, w.Js.data(), w.dJs.data(), z, w.cs, zd, w.M.data(), h);
    if (m.gravity == GravityModel::Gradient) {
      st->gravity_gradient(b.params, m.mu, w.Js.data(), w.dJs.data(), w.qt.data(), z, w.cs, &V, dVg);
    } else if (m.gravity == GravityModel::Uniform) {
      st->gravity_uniform(b.params, m.g, w.Js.data(), w.dJs.data(), w.qt.data(), z, w.cs, &V, dVg);
    }
  }
  const double* __restrict M = w.M.data();
  const double* __restrict qtd = w.qtd.data();
  double* __restrict wt = w.w.data();
  FLEXSIM_UNROLL
  for (int j = 0; j < n; ++j) wt[j] = h[j] + dVe[j] + dVg[j];
  // w~ = M~ c + h + dV: c_i = R^V' q' has its three joint rows only (kinematics.cpp), so only M~'s
  // first three columns take part
  small::gemv<N, 3>(n, 3, 1.0, M, w.c.data(), wt);
  for_each_damper(b, qtd, [wt](const Damper& d) {   // w~ -= Q~_nc
    const double f = d.force();
    wt[d.on] += f;
    if (d.against >= 0) wt[d.against] -= f;
  });
}

}   // namespace

void throw_mass_block_error(const Model& m, int i, bool articulated) {
  const Body& b = m.bodies[i];
  bool stiffened = b.stiffening != nullptr;
  for (std::size_t j = i + 1; articulated && j < m.bodies.size(); ++j) stiffened = stiffened || m.bodies[j].stiffening;
  throw MassBlockError(
      "mass block of body " + std::to_string(i) + " (" + b.kernel->name + ")" +
          (articulated ? ", of its free coordinates with the bodies outboard articulated," : "") +
          " is not positive definite" +
          (stiffened ? " (the foreshortening's second-order terms far outside the small-slope range)" : ""),
      stiffened);
}

void body_terms(const Model& m, Workspace& ws) {
  for (int i = 0; i < static_cast<int>(m.bodies.size()); ++i) {
    const Body& b = m.bodies[i];
    small::with_size(b.n, [&](auto N) { body_terms_body<decltype(N)::value>(m, b, ws.bodies[i]); });
  }
}

}   // namespace flexsim
