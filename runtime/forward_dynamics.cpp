#include "flexsim/forward_dynamics.hpp"

#include <stdexcept>
#include <string>

#include "flexsim/kinematics.hpp"

namespace flexsim {
void forward_dynamics(const Model& m, Workspace& ws, const double* q, const double* qd, const double* Q,
                      const double* qdd_spec, double* qdd, double* lambda) {
  kinematics(m, ws, q, qd);
  body_terms(m, ws);
  const int N = static_cast<int>(m.bodies.size());

  // Pass 1 (inward): f = A^T Q - w~ with (A^T z)_i = R_i^{-T} z_i - RC_{i+1}^T (R_{i+1}^{-T} z_{i+1})[0:3];
  // x0 = M~^{-1} f.
  Eigen::Vector3d zt_next = Eigen::Vector3d::Zero();   // (R_{i+1}^{-T} Q_{i+1})[0:3]
  for (int i = N - 1; i >= 0; --i) {
    const Body& b = m.bodies[i];
    BodyWork& w = ws.bodies[i];
    if (Q) {
      w.f = Eigen::Map<const BodyVec>(Q + b.offset, b.n);
      const Eigen::Vector3d zt = w.Binv.transpose() * w.f.head<3>();
      w.f.head<3>() = zt;
      if (i + 1 < N) w.f.noalias() -= ws.bodies[i + 1].RC.transpose() * zt_next;
      zt_next = zt;
    } else {
      w.f.setZero(b.n);
    }
    w.f -= w.w;
    w.x = w.llt.solve(w.f);
  }

  // Pass 2: constraint blocks.  Row of A for specified coordinate j of body i:
  //   j < 3:  G = e_j^T B_i^{-1} (on q~_i[0:3]),  H = -e_j^T B_i^{-1} RC_i (on q~_{i-1});
  //   j >= 3: G = e_j^T, H = 0.
  // S_ii = G_i M~_i^{-1} G_i^T + H_i M~_{i-1}^{-1} H_i^T,  S_{i,i-1} = H_i M~_{i-1}^{-1} G_{i-1}^T.
  // Right-hand side b_i = q''_s,i - (A x0)_spec,i.  Forward elimination of the block Thomas sweep.
  int s_index = 0;
  for (int i = 0; i < N; ++i) {
    const Body& b = m.bodies[i];
    BodyWork& w = ws.bodies[i];
    const int k = b.n_spec;
    if (k == 0) continue;
    w.G.setZero(k, b.n);
    if (i > 0) w.H.setZero(k, m.bodies[i - 1].n);
    for (int r = 0; r < k; ++r) {
      const int j = b.spec[r];
      if (j < 3) {
        w.G.row(r).head<3>() = w.Binv.row(j);
        if (i > 0) w.H.row(r).noalias() = -w.Binv.row(j) * w.RC;
      } else {
        w.G(r, j) = 1;
      }
    }
    w.Y = w.llt.solve(w.G.transpose());
    w.S.noalias() = w.G * w.Y;
    // (A x0) at the specified coordinates
    for (int r = 0; r < k; ++r) w.b[r] = qdd_spec[s_index + r] - w.G.row(r).dot(w.x);
    if (i > 0) {
      BodyWork& pw = ws.bodies[i - 1];
      w.Z = pw.llt.solve(w.H.transpose());
      w.S.noalias() += w.H * w.Z;
      for (int r = 0; r < k; ++r) w.b[r] -= w.H.row(r).dot(pw.x);
      const int kp = m.bodies[i - 1].n_spec;
      if (kp > 0) {
        w.S_low.noalias() = w.H * pw.Y;    // S_{i,i-1}
        // Schur complement: S_ii -= S_{i,i-1} S'_{i-1}^{-1} S_{i-1,i},  b_i -= S_{i,i-1} S'^{-1} b'_{i-1}
        const SpecMat T = pw.S_llt.solve(w.S_low.transpose());
        w.S.noalias() -= w.S_low * T;
        w.b.noalias() -= T.transpose() * pw.b;
      }
    }
    w.S_llt.compute(w.S);
    if (w.S_llt.info() != Eigen::Success) {
      throw std::runtime_error("constraint matrix P^T M^-1 P is singular at body " + std::to_string(i) +
                               ": the specified coordinates are not independent");
    }
    s_index += k;
  }

  // Pass 3 (backward substitution): Lambda_i = S'_i^{-1} (b'_i - S_{i+1,i}^T Lambda_{i+1}),
  // then x += M~^{-1} A^T P^c Lambda = Y_i Lambda_i + Z_{i+1} Lambda_{i+1}.
  for (int i = N - 1; i >= 0; --i) {
    BodyWork& w = ws.bodies[i];
    const int k = m.bodies[i].n_spec;
    if (k > 0) {
      SpecVec rhs = w.b;
      if (i + 1 < N && m.bodies[i + 1].n_spec > 0) rhs.noalias() -= ws.bodies[i + 1].S_low.transpose() * ws.bodies[i + 1].lambda;
      w.lambda = w.S_llt.solve(rhs);
      w.x.noalias() += w.Y * w.lambda;
    }
    if (i + 1 < N && m.bodies[i + 1].n_spec > 0) w.x.noalias() += ws.bodies[i + 1].Z * ws.bodies[i + 1].lambda;
  }

  // Pass 4 (outward): q'' = A x, i.e. u_i = x_i - [RC_i x_{i-1}; 0], q''_i = R_i^{-1} u_i
  for (int i = 0; i < N; ++i) {
    const Body& b = m.bodies[i];
    const BodyWork& w = ws.bodies[i];
    Eigen::Vector3d u = w.x.head<3>();
    if (i > 0) u.noalias() -= w.RC * ws.bodies[i - 1].x;
    Eigen::Map<Eigen::Vector3d>(qdd + b.offset) = w.Binv * u;
    for (int j = 3; j < b.n; ++j) qdd[b.offset + j] = w.x[j];
  }
  // specified coordinates follow their profiles exactly
  for (std::size_t r = 0; r < m.specified.size(); ++r) qdd[m.specified[r]] = qdd_spec[r];
  if (lambda) {
    int idx = 0;
    for (int i = 0; i < N; ++i) {
      for (int r = 0; r < m.bodies[i].n_spec; ++r) lambda[idx++] = ws.bodies[i].lambda[r];
    }
  }
}

}  // namespace flexsim
