#include "flexsim/forward_dynamics.hpp"

#include <stdexcept>
#include <string>

#include "flexsim/kinematics.hpp"
#include "flexsim/small.hpp"

namespace flexsim {

namespace {

// The per-body steps take the body's block size N and its parent's NP as template arguments
// (0: known at run time only), so that their small loops unroll; for_body_sizes() picks the
// instantiation for body i.
template <class F>
void for_body_sizes(const Model& m, int i, F&& f) {
  const int np = i > 0 ? m.bodies[i - 1].n : 0;
  small::with_size(m.bodies[i].n, [&](auto n) { small::with_size(np, [&](auto p) { f(n, p); }); });
}

// Row of A for specified coordinate j of body i:
//   j < 3:  G = e_j^T B_i^{-1} (on q~_i[0:3]),  H = -e_j^T B_i^{-1} RC_i (on q~_{i-1});
//   j >= 3: G = e_j^T, H = 0.
// Y = M~_i^{-1} G_i^T, Z = M~_{i-1}^{-1} H_i^T,  S_ii = G_i Y + H_i Z,  S_{i,i-1} = H_i Y_{i-1},
// then the forward elimination of the block Thomas sweep: S'_ii = S_ii - S_{i,i-1} T_i with
// T_i = S'_{i-1}^{-1} S_{i,i-1}^T, and the Cholesky factor of S'_ii.
template <int N, int NP>
void factor_body(const Model& m, Workspace& ws, int i) {
  const Body& b = m.bodies[i];
  BodyWork& w = ws.bodies[i];
  const int k = b.n_spec, n = small::size<N>(b.n);
  const int np = i > 0 ? small::size<NP>(m.bodies[i - 1].n) : 0, kp = i > 0 ? m.bodies[i - 1].n_spec : 0;
  w.G.setZero(k, n);
  w.H.setZero(k, np);
  for (int r = 0; r < k; ++r) {
    const int j = b.spec[r];
    if (j < 3) {
      w.G.row(r).template head<3>() = w.Binv.row(j);
      FLEXSIM_UNROLL
      for (int c = 0; c < np; ++c) {
        w.H(r, c) = -(w.Binv(j, 0) * w.RC(0, c) + w.Binv(j, 1) * w.RC(1, c) + w.Binv(j, 2) * w.RC(2, c));
      }
    } else {
      w.G(r, j) = 1;
    }
  }
  w.Y.resize(n, k);
  w.S.resize(k, k);
  for (int r = 0; r < k; ++r) {
    double* y = w.Y.data() + n * r;
    FLEXSIM_UNROLL
    for (int c = 0; c < n; ++c) y[c] = w.G(r, c);
    small::cholesky_solve<N>(w.L.data(), w.L_inv_diag.data(), n, y);
    // column r of S = G Y
    for (int s = 0; s < k; ++s) {
      double acc = 0;
      FLEXSIM_UNROLL
      for (int c = 0; c < n; ++c) acc += w.G(s, c) * y[c];
      w.S(s, r) = acc;
    }
  }
  if (i > 0) {
    const BodyWork& pw = ws.bodies[i - 1];
    w.Z.resize(np, k);
    for (int r = 0; r < k; ++r) {
      double* z = w.Z.data() + np * r;
      FLEXSIM_UNROLL
      for (int c = 0; c < np; ++c) z[c] = w.H(r, c);
      small::cholesky_solve<NP>(pw.L.data(), pw.L_inv_diag.data(), np, z);
      // S += H Z, column r
      for (int s = 0; s < k; ++s) {
        double acc = 0;
        FLEXSIM_UNROLL
        for (int c = 0; c < np; ++c) acc += w.H(s, c) * z[c];
        w.S(s, r) += acc;
      }
    }
    if (kp > 0) {
      // S_{i,i-1} = H Y_{i-1}
      w.S_low.resize(k, kp);
      for (int c = 0; c < kp; ++c) {
        const double* y = pw.Y.data() + np * c;
        for (int r = 0; r < k; ++r) {
          double acc = 0;
          FLEXSIM_UNROLL
          for (int j = 0; j < np; ++j) acc += w.H(r, j) * y[j];
          w.S_low(r, c) = acc;
        }
      }
      w.T.resize(kp, k);
      for (int r = 0; r < k; ++r) {
        double* t = w.T.data() + kp * r;
        for (int c = 0; c < kp; ++c) t[c] = w.S_low(r, c);
        small::cholesky_solve(pw.S.data(), pw.S_inv_diag.data(), kp, t);
      }
      small::gemm(k, kp, k, -1.0, w.S_low.data(), w.T.data(), w.S.data());
    }
  }
  if (!small::cholesky(w.S.data(), k, w.S_inv_diag.data())) {
    throw std::runtime_error("constraint matrix P^T M^-1 P is singular at body " + std::to_string(i) +
                             ": the specified coordinates are not independent");
  }
}

// Pass 1 (inward): f = A^T Q - w~ with (A^T z)_i = R_i^{-T} z_i - RC_{i+1}^T (R_{i+1}^{-T} z_{i+1})[0:3];
// x0 = M~^{-1} f.  zt is (R_i^{-T} Q_i)[0:3] on return; zt_next that of body i + 1.
template <int N>
void pass1_body(const Model& m, Workspace& ws, int i, const double* Q, bool with_bias, const Eigen::Vector3d& zt_next,
                Eigen::Vector3d* zt) {
  const Body& b = m.bodies[i];
  BodyWork& w = ws.bodies[i];
  const int n = small::size<N>(b.n);
  double* x = w.x.data();
  if (Q) {
    FLEXSIM_UNROLL
    for (int j = 0; j < n; ++j) x[j] = Q[b.offset + j];
    *zt = w.Binv.transpose() * Eigen::Map<const Eigen::Vector3d>(Q + b.offset);
    x[0] = (*zt)[0];
    x[1] = (*zt)[1];
    x[2] = (*zt)[2];
    if (i + 1 < static_cast<int>(m.bodies.size())) {
      small::gemv_t<3, N>(3, n, -1.0, ws.bodies[i + 1].RC.data(), zt_next.data(), x);
    }
  } else {
    FLEXSIM_UNROLL
    for (int j = 0; j < n; ++j) x[j] = 0;
  }
  if (with_bias) {
    FLEXSIM_UNROLL
    for (int j = 0; j < n; ++j) x[j] -= w.w[j];
  }
  small::cholesky_solve<N>(w.L.data(), w.L_inv_diag.data(), n, x);
}

// Pass 2 (outward): b_i = q''_s,i - (A x0)_spec,i = q''_s,i - G x0_i - H x0_{i-1},
// eliminated: b'_i = b_i - T_i^T b'_{i-1}.
template <int N, int NP>
void pass2_body(const Model& m, Workspace& ws, int i, const double* qdd_spec) {
  BodyWork& w = ws.bodies[i];
  const int k = m.bodies[i].n_spec, n = small::size<N>(m.bodies[i].n);
  for (int r = 0; r < k; ++r) w.b[r] = qdd_spec ? qdd_spec[r] : 0.0;
  small::gemv<0, N>(k, n, -1.0, w.G.data(), w.x.data(), w.b.data());
  if (i > 0) {
    const BodyWork& pw = ws.bodies[i - 1];
    small::gemv<0, NP>(k, small::size<NP>(m.bodies[i - 1].n), -1.0, w.H.data(), pw.x.data(), w.b.data());
    const int kp = m.bodies[i - 1].n_spec;
    if (kp > 0) small::gemv_t(kp, k, -1.0, w.T.data(), pw.b.data(), w.b.data());
  }
}

// Pass 3 (inward, back substitution): Lambda_i = S'_i^{-1} b'_i - T_{i+1} Lambda_{i+1},
// then x += M~^{-1} A^T P^c Lambda = Y_i Lambda_i + Z_{i+1} Lambda_{i+1}.
template <int N>
void pass3_body(const Model& m, Workspace& ws, int i) {
  BodyWork& w = ws.bodies[i];
  const int k = m.bodies[i].n_spec, n = small::size<N>(m.bodies[i].n);
  const bool next = i + 1 < static_cast<int>(m.bodies.size()) && m.bodies[i + 1].n_spec > 0;
  if (k > 0) {
    for (int r = 0; r < k; ++r) w.lambda[r] = w.b[r];
    small::cholesky_solve(w.S.data(), w.S_inv_diag.data(), k, w.lambda.data());
    if (next) {
      const BodyWork& nw = ws.bodies[i + 1];
      small::gemv(k, m.bodies[i + 1].n_spec, -1.0, nw.T.data(), nw.lambda.data(), w.lambda.data());
    }
    small::gemv<N>(n, k, 1.0, w.Y.data(), w.lambda.data(), w.x.data());
  }
  if (next) {
    const BodyWork& nw = ws.bodies[i + 1];
    small::gemv<N>(n, m.bodies[i + 1].n_spec, 1.0, nw.Z.data(), nw.lambda.data(), w.x.data());
  }
}

// Pass 4 (outward): q'' = A x, i.e. u_i = x_i - [RC_i x_{i-1}; 0], q''_i = R_i^{-1} u_i.
template <int N, int NP>
void pass4_body(const Model& m, Workspace& ws, int i, double* qdd) {
  const Body& b = m.bodies[i];
  const BodyWork& w = ws.bodies[i];
  const int n = small::size<N>(b.n);
  Eigen::Vector3d u = w.x.template head<3>();
  if (i > 0) {
    small::gemv<3, NP>(3, small::size<NP>(m.bodies[i - 1].n), -1.0, w.RC.data(), ws.bodies[i - 1].x.data(), u.data());
  }
  Eigen::Map<Eigen::Vector3d>(qdd + b.offset) = w.Binv * u;
  FLEXSIM_UNROLL
  for (int j = 3; j < n; ++j) qdd[b.offset + j] = w.x[j];
}

}  // namespace

void factor_constraints(const Model& m, Workspace& ws) {
  const int N = static_cast<int>(m.bodies.size());
  for (int i = 0; i < N; ++i) {
    if (m.bodies[i].n_spec == 0) continue;
    for_body_sizes(m, i, [&](auto n, auto p) { factor_body<decltype(n)::value, decltype(p)::value>(m, ws, i); });
  }
}

void solve_accelerations(const Model& m, Workspace& ws, const double* Q, bool with_bias, const double* qdd_spec,
                         double* qdd, double* lambda) {
  const int N = static_cast<int>(m.bodies.size());
  Eigen::Vector3d zt_next = Eigen::Vector3d::Zero(), zt;
  for (int i = N - 1; i >= 0; --i) {
    small::with_size(m.bodies[i].n, [&](auto n) { pass1_body<decltype(n)::value>(m, ws, i, Q, with_bias, zt_next, &zt); });
    zt_next = zt;
  }
  int s_index = 0;
  for (int i = 0; i < N; ++i) {
    if (m.bodies[i].n_spec == 0) continue;
    const double* spec = qdd_spec ? qdd_spec + s_index : nullptr;
    for_body_sizes(m, i, [&](auto n, auto p) { pass2_body<decltype(n)::value, decltype(p)::value>(m, ws, i, spec); });
    s_index += m.bodies[i].n_spec;
  }
  for (int i = N - 1; i >= 0; --i) {
    small::with_size(m.bodies[i].n, [&](auto n) { pass3_body<decltype(n)::value>(m, ws, i); });
  }
  for (int i = 0; i < N; ++i) {
    for_body_sizes(m, i, [&](auto n, auto p) { pass4_body<decltype(n)::value, decltype(p)::value>(m, ws, i, qdd); });
  }
  // specified coordinates follow their profiles exactly
  for (std::size_t r = 0; r < m.specified.size(); ++r) qdd[m.specified[r]] = qdd_spec ? qdd_spec[r] : 0.0;
  if (lambda) {
    int idx = 0;
    for (int i = 0; i < N; ++i) {
      for (int r = 0; r < m.bodies[i].n_spec; ++r) lambda[idx++] = ws.bodies[i].lambda[r];
    }
  }
}

void forward_dynamics(const Model& m, Workspace& ws, const double* q, const double* qd, const double* Q,
                      const double* qdd_spec, double* qdd, double* lambda) {
  kinematics(m, ws, q, qd);
  body_terms(m, ws);
  factor_constraints(m, ws);
  solve_accelerations(m, ws, Q, true, qdd_spec, qdd, lambda);
}

}  // namespace flexsim
