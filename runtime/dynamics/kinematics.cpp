#include "flexsim/kinematics.hpp"

#include "flexsim/cos_sin.hpp"
#include "flexsim/small.hpp"

#include <cmath>

namespace flexsim {

namespace {

// The root body: the orbit's polar map or the ground's inertial point.
void root_kinematics(const Body& b, BodyWork& w, const double* qi, const double* qdi) {
  double* B = w.B.data();
  double gamma[3] = {0, 0, 0};
  if (b.platform) {
    // D_1 = r (cos theta, sin theta): the polar map of the orbit (MODEL.md §2)
    const double r = qi[0], th = qi[1], rd = qdi[0], thd = qdi[1];
    const double c = std::cos(th), s = std::sin(th);
    w.qt[0] = r * c;
    w.qt[1] = r * s;
    w.B << c, -r * s, 0, s, r * c, 0, 0, 0, 1;
    // D'' = B (r'', theta'') + 2 r' theta' (-s, c) - r theta'^2 (c, s)
    gamma[0] = -2 * rd * thd * s - r * thd * thd * c;
    gamma[1] = 2 * rd * thd * c - r * thd * thd * s;
  } else {
    // ground: the first joint at the inertial point d (specified 0), alpha_1 inertial
    w.qt[0] = qi[0];
    w.qt[1] = qi[1];
    w.B.setIdentity();
  }
  w.D_rel.setZero();
  w.Dd_rel.setZero();
  double* qtd = w.qtd.data();
  qtd[0] = qtd[1] = qtd[2] = 0;
  small::gemv<3, 3>(3, 3, 1.0, B, qdi, qtd);
  for (int j = 0; j < 3; ++j) w.c[j] = gamma[j];
}

// A child body i of parent p (NP: the parent's block size, 0 if known at run time only).
template <int NP>
void child_kinematics(const Body& pb, const BodyWork& pw, BodyWork& w, const double* qi, const double* qdi) {
  const int np = small::size<NP>(pb.n);
  generated::Attachment a;   // every field written by the kernel; only ploc is kept (outputs)
  // a telescopic parent at rest in l (locked, or held between ramps): gamma without the terms of l'
  const generated::AttachFn attach =
      pb.attach->locked_attach && pw.qtd[pb.n - 1] == 0 ? pb.attach->locked_attach : pb.attach->attach;
  attach(pb.params, pw.qt.data() + 2, pw.cs, pw.qtd.data() + 2, qi, qdi, &a);
  // a stiffened parent: the attachment point moves inward by its foreshortening (additive blocks)
  if (pb.stiffening) pb.stiffening->attach(pb.params, pw.qt.data() + 2, pw.cs, pw.qtd.data() + 2, qi, qdi, &a);
  // D_i = D_{i-1} + g (the angle: angles() below)
  w.qt[0] = pw.qt[0] + a.g[0];
  w.qt[1] = pw.qt[1] + a.g[1];
  w.D_rel[0] = pw.D_rel[0] + a.g[0];
  w.D_rel[1] = pw.D_rel[1] + a.g[1];
  w.ploc[0] = a.ploc[0];
  w.ploc[1] = a.ploc[1];
  double* __restrict B = w.B.data();
  double* __restrict RC = w.RC.data();
  FLEXSIM_UNROLL
  for (int j = 0; j < 9; ++j) B[j] = a.B[j];
  FLEXSIM_UNROLL   // RC's first two columns, [I; 0], are the workspace's from its construction
      for (int j = 6; j < 3 * np; ++j) RC[j] = a.RC[j];
  // velocity relative to the parent's frame origin first: D'_i - D'_{i-1} stays free of the
  // 7.7 km/s orbital velocity and of its round-off (it enters the energy at that velocity)
  double inc[3] = {0, 0, 0};
  small::gemv<3, 3>(3, 3, 1.0, B, qdi, inc);
  // RC's columns 2.. only: its [I; 0] part, the parent's own D', is added after the increment
  small::gemv<3, (NP > 0 ? NP - 2 : 0)>(3, np - 2, 1.0, RC + 6, pw.qtd.data() + 2, inc);
  double* __restrict c = w.c.data();
  FLEXSIM_UNROLL
  for (int j = 0; j < 3; ++j) c[j] = a.gamma[j];
  rc_gemv<NP>(np, 1.0, RC, pw.c.data(), c);   // c_i = gamma_i + RC c_{i-1}
  w.qtd[0] = inc[0] + pw.qtd[0];
  w.qtd[1] = inc[1] + pw.qtd[1];
  w.qtd[2] = inc[2];
  w.Dd_rel[0] = pw.Dd_rel[0] + inc[0];
  w.Dd_rel[1] = pw.Dd_rel[1] + inc[1];
}

// Body i after body i - 1, with its angles and their cos and sin in place.
void kinematics_body(const Model& m, Workspace& ws, const double* q, const double* qd, int i) {
  const Body& b = m.bodies[i];
  BodyWork& w = ws.bodies[i];
  const double* qi = q + b.offset;
  const double* qdi = qd + b.offset;
  w.cs[0] = ws.cos_psi[i];
  w.cs[1] = ws.sin_psi[i];
  if (i == 0) {
    root_kinematics(b, w, qi, qdi);
  } else {
    const Body& pb = m.bodies[i - 1];
    small::with_size(pb.n, [&](auto NP) { child_kinematics<decltype(NP)::value>(pb, ws.bodies[i - 1], w, qi, qdi); });
  }
}

// Outward, every body's q~_i and q~'_i past D: the joint angle (the root's own; a child's
// angle_i = psi_{i-1} + theta_rel_i, theta_rel = xi_i + alpha_i from the attachment's
// relative_angle kernel, which needs no cos or sin) and the body's own coordinates after it.
// The angle psi_i of each body goes to ws.psi.
void angles(const Model& m, Workspace& ws, const double* q, const double* qd) {
  for (int i = 0; i < static_cast<int>(m.bodies.size()); ++i) {
    const Body& b = m.bodies[i];
    BodyWork& w = ws.bodies[i];
    const double* qi = q + b.offset;
    const double* qdi = qd + b.offset;
    if (i == 0) {
      w.qt[2] = qi[2];
    } else {
      const Body& pb = m.bodies[i - 1];
      const BodyWork& pw = ws.bodies[i - 1];
      double theta_rel;
      pb.attach->relative_angle(pb.params, pw.qt.data() + 2, qi, &theta_rel);
      w.qt[2] = pw.qt[pb.psi_local] + theta_rel;
    }
    for (int j = 3; j < b.n; ++j) {   // (c_i past its joint rows is 0: the workspace's, never written)
      w.qt[j] = qi[j];
      w.qtd[j] = qdi[j];
    }
    ws.psi[i] = w.qt[b.psi_local];
  }
}

}   // namespace

void kinematics(const Model& m, Workspace& ws, const double* q, const double* qd) {
  angles(m, ws, q, qd);
  // the chain's cos psi_i and sin psi_i in one vectorized batch, ahead of the attachment kernels
  // that read them (about 10 ns a body less than a sincos call each in the pass below)
  const int N = static_cast<int>(m.bodies.size());
  cos_sin(N, ws.psi.data(), ws.cos_psi.data(), ws.sin_psi.data());
  for (int i = 0; i < N; ++i) kinematics_body(m, ws, q, qd, i);
}

}   // namespace flexsim
