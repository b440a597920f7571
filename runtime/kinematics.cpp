#include "flexsim/kinematics.hpp"

#include "flexsim/small.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace flexsim {

Workspace::Workspace(const Model& m) {
  bodies.resize(m.bodies.size());
  for (std::size_t i = 0; i < m.bodies.size(); ++i) {
    const Body& b = m.bodies[i];
    BodyWork& w = bodies[i];
    const int n = b.n, np = i > 0 ? m.bodies[i - 1].n : 0;
    w.qt.setZero(n);
    w.qtd.setZero(n);
    w.c.setZero(n);
    w.RC.setZero(3, np);
    w.J.assign(b.kernel->n_integrals, 0.0);
    w.dJ.assign(b.kernel->n_integrals, 0.0);
    w.M.setZero(n, n);
    w.L.setZero(n, n);
    w.L_inv_diag.setZero(n);
    w.w.setZero(n);
    w.h.setZero(n);
    w.dVe.setZero(n);
    w.dVg.setZero(n);
    w.x.setZero(n);
  }
}

namespace {

// B = d(D, angle)/d(d_x, d_y, alpha) = [P 0; b 0 1]: alpha turns the body about its root and
// d_y does not change the joint angle (asserted by codegen/attach.py), so
// B^{-1} = [P^{-1} 0; -b e_1^T P^{-1} 1] with the 2 x 2 inverse of P.
Eigen::Matrix3d joint_block_inverse(const Eigen::Matrix3d& B) {
  const double inv_det = 1 / (B(0, 0) * B(1, 1) - B(0, 1) * B(1, 0));
  Eigen::Matrix3d Bi;
  Bi(0, 0) = B(1, 1) * inv_det;
  Bi(0, 1) = -B(0, 1) * inv_det;
  Bi(1, 0) = -B(1, 0) * inv_det;
  Bi(1, 1) = B(0, 0) * inv_det;
  Bi(2, 0) = -B(2, 0) * Bi(0, 0);
  Bi(2, 1) = -B(2, 0) * Bi(0, 1);
  Bi(0, 2) = Bi(1, 2) = 0;
  Bi(2, 2) = 1;
  return Bi;
}

}  // namespace

void kinematics(const Model& m, Workspace& ws, const double* q, const double* qd) {
  const int N = static_cast<int>(m.bodies.size());
  for (int i = 0; i < N; ++i) {
    const Body& b = m.bodies[i];
    BodyWork& w = ws.bodies[i];
    const double* qi = q + b.offset;
    const double* qdi = qd + b.offset;
    Eigen::Vector3d gamma;
    if (i == 0) {
      if (b.platform) {
        // D_1 = r (cos theta, sin theta): the polar map of the orbit (MODEL.md §2)
        const double r = qi[0], th = qi[1], rd = qdi[0], thd = qdi[1];
        const double c = std::cos(th), s = std::sin(th);
        w.qt[0] = r * c;
        w.qt[1] = r * s;
        w.qt[2] = qi[2];
        w.B << c, -r * s, 0, s, r * c, 0, 0, 0, 1;
        // D'' = B (r'', theta'') + 2 r' theta' (-s, c) - r theta'^2 (c, s)
        gamma << -2 * rd * thd * s - r * thd * thd * c, 2 * rd * thd * c - r * thd * thd * s, 0;
      } else {
        // ground: the first joint at the inertial point d (specified 0), alpha_1 inertial
        w.qt[0] = qi[0];
        w.qt[1] = qi[1];
        w.qt[2] = qi[2];
        w.B.setIdentity();
        gamma.setZero();
      }
      w.D_rel.setZero();
      w.qtd.head<3>() = w.B * Eigen::Map<const Eigen::Vector3d>(qdi);
      w.Dd_rel.setZero();
      w.c.head<3>() = gamma;
    } else {
      const Body& pb = m.bodies[i - 1];
      const BodyWork& pw = ws.bodies[i - 1];
      generated::Attachment& a = w.att;
      pb.attach->attach(pb.params, pw.qt.data() + 2, pw.cs, pw.qtd.data() + 2, qi, qdi, &a);
      // D_i = D_{i-1} + g;  angle_i = psi_{i-1} + xi_i + alpha_i
      w.qt[0] = pw.qt[0] + a.g[0];
      w.qt[1] = pw.qt[1] + a.g[1];
      w.D_rel = pw.D_rel + Eigen::Vector2d(a.g[0], a.g[1]);
      w.qt[2] = pw.qt[pb.psi_local] + a.theta_rel;
      w.B = Eigen::Map<const Eigen::Matrix3d>(a.B);
      w.RC = Eigen::Map<const RCMat>(a.RC, 3, pb.n);
      // velocity relative to the parent's frame origin first: D'_i - D'_{i-1} stays free of the
      // 7.7 km/s orbital velocity and of its round-off (it enters the energy at that velocity)
      Eigen::Vector3d inc = Eigen::Vector3d::Zero();
      small::gemv<3, 3>(3, 3, 1.0, w.B.data(), qdi, inc.data());
      w.c.head<3>() = Eigen::Map<const Eigen::Vector3d>(a.gamma);
      small::with_size(pb.n, [&](auto NP) {
        constexpr int S = decltype(NP)::value;
        small::gemv<3, S>(3, pb.n, 1.0, w.RC.data(), pw.qtd.data(), inc.data());
        w.RC(0, 0) += 1;   // dD_i/dD_{i-1} = I (g does not depend on D_{i-1})
        w.RC(1, 1) += 1;
        small::gemv<3, S>(3, pb.n, 1.0, w.RC.data(), pw.c.data(), w.c.data());   // c_i = gamma_i + RC c_{i-1}
      });
      w.qtd.head<3>() = inc;
      w.qtd.head<2>() += pw.qtd.head<2>();
      w.Dd_rel = pw.Dd_rel + inc.head<2>();
    }
    for (int j = 3; j < b.n; ++j) {
      w.qt[j] = qi[j];
      w.qtd[j] = qdi[j];
      w.c[j] = 0;
    }
    const double psi = w.qt[b.psi_local];   // one argument, so that sin and cos fuse into sincos
    w.cs[0] = std::cos(psi);
    w.cs[1] = std::sin(psi);
    w.Binv = joint_block_inverse(w.B);
  }
}

void body_terms(const Model& m, Workspace& ws) {
  const int N = static_cast<int>(m.bodies.size());
  for (int i = 0; i < N; ++i) {
    const Body& b = m.bodies[i];
    const generated::BodyKernel& k = *b.kernel;
    BodyWork& w = ws.bodies[i];
    const double* z = w.qt.data() + 2;
    const double* zd = w.qtd.data() + 2;
    if (k.integrals) k.integrals(b.params, w.qt[b.n - 1], w.J.data(), w.dJ.data());
    k.dynamics(b.params, w.J.data(), w.dJ.data(), z, w.cs, zd, w.M.data(), w.h.data(), w.dVe.data());
    double V = 0;
    switch (m.gravity) {
      case GravityModel::Gradient:
        k.gravity_gradient(b.params, m.mu, w.J.data(), w.dJ.data(), w.qt.data(), z, w.cs, &V, w.dVg.data());
        break;
      case GravityModel::Uniform:
        k.gravity_uniform(b.params, m.g, w.J.data(), w.dJ.data(), w.qt.data(), z, w.cs, &V, w.dVg.data());
        break;
      default:
        w.dVg.setZero();
    }
    const int n = b.n;
    bool pd = true;
    small::with_size(n, [&](auto N) {
      constexpr int S = decltype(N)::value;
      for (int j = 0; j < small::size<S>(n); ++j) w.w[j] = w.h[j] + w.dVe[j] + w.dVg[j];
      small::gemv<S, S>(n, n, 1.0, w.M.data(), w.c.data(), w.w.data());   // w~ = M~ c + h + dV
      for (int j = 0; j < small::size<S>(n) * small::size<S>(n); ++j) w.L.data()[j] = w.M.data()[j];
      pd = small::ldlt<S>(w.L.data(), n, w.L_inv_diag.data());
    });
    // dampers: joint (on beta = psi - eta) and modal
    if (b.joint_damping != 0) {
      const double f = b.joint_damping * (w.qtd[3] - w.qtd[2]);
      w.w[3] += f;
      w.w[2] -= f;
    }
    const int d0 = b.psi_local + 1;
    for (std::size_t j = 0; j < b.modal_damping.size(); ++j) w.w[d0 + j] += b.modal_damping[j] * w.qtd[d0 + j];
    if (!pd) {
      throw std::runtime_error("mass block of body " + std::to_string(i) + " (" + k.name +
                               ") is not positive definite");
    }
  }
}

}  // namespace flexsim
