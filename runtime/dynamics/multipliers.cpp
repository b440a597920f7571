// The paper's O(N) solve with Lagrange multipliers for the specified coordinates
// (forward_dynamics.hpp: Eqs. 28, 33-37): namespace multipliers.
#include "flexsim/forward_dynamics.hpp"

#include <stdexcept>
#include <string>

#include "flexsim/body_terms.hpp"
#include "flexsim/kinematics.hpp"
#include "flexsim/small.hpp"
#include "flexsim/sweep.hpp"

namespace flexsim {

namespace {

using sweeps::Runtime;
using sweeps::sweep;

// f(KH, kh) for kh coupled rows (n_spec_joint), KH = K at compile time when they are all K
// rows of a run's bodies (revolute joints with only their offsets specified), else 0.
template <int K, class F>
inline void with_rows(int kh, F&& f) {
  if (K > 0 && kh == K) {
    f(std::integral_constant<int, K>{}, kh);
  } else {
    f(Runtime{}, kh);
  }
}

// B = d(D, angle)/d(d_x, d_y, alpha) = [P 0; b 0 1]: alpha turns the body about its root and
// d_y does not change the joint angle (asserted by codegen/attach.py), so
// B^{-1} = [P^{-1} 0; -b e_1^T P^{-1} 1] with the 2 x 2 inverse of P.  Column-major 3 x 3.
void joint_block_inverse(const double* __restrict B, double* __restrict Bi) {
  const double inv_det = 1 / (B[0] * B[4] - B[3] * B[1]);
  Bi[0] = B[4] * inv_det;
  Bi[3] = -B[3] * inv_det;
  Bi[1] = -B[1] * inv_det;
  Bi[4] = B[0] * inv_det;
  Bi[2] = -B[2] * Bi[0];
  Bi[5] = -B[2] * Bi[3];
  Bi[6] = Bi[7] = 0;
  Bi[8] = 1;
}

// Row of A for specified coordinate j of body i, stored as columns g, h of G^T, H^T:
//   j < 3:  G = e_j^T B_i^{-1} (on q~_i[0:3]),  H = -e_j^T B_i^{-1} RC_i (on q~_{i-1});
//   j >= 3: G = e_j^T, H = 0.
// The rows with j < 3 come first (kh = n_spec_joint of them): only they couple body i to body
// i - 1, so H, Z, S_{i,i-1}, E and every product with them stop at row kh (the zero rows of H
// are not stored).
// Y = M~_i^{-1} G_i^T, Z = M~_{i-1}^{-1} H_i^T,  S_ii = G_i Y + H_i Z,  S_{i,i-1} = H_i Y_{i-1},
// then the forward elimination of the block Thomas sweep: S'_ii = S_ii - S_{i,i-1} E_i with
// E_i = S'_{i-1}^{-1} S_{i,i-1}^T (the elimination factor; E, not the paper's T, which is the
// kinetic energy), and the LDL^T factors of S'_ii.
template <int N, int NP, int K, int KP>
void factor_body(const Model& m, Workspace& ws, int i) {
  const Body& b = m.bodies[i];
  BodyWork& w = ws.bodies[i];
  const int k = small::size<K>(b.n_spec), n = small::size<N>(b.n);
  const int np = i > 0 ? small::size<NP>(m.bodies[i - 1].n) : 0;
  const int kh = b.n_spec_joint;
  if (k > kMaxS || kh > k) __builtin_unreachable();   // the unrolled runtime-size loops stay in bounds
  FLEXSIM_UNROLL
  for (int r = 0; r < k; ++r) {
    const int j = b.spec[r];
    double* g = w.Gt + n * r;
    double* h = w.Ht + np * r;
    FLEXSIM_UNROLL
    for (int c = 0; c < n; ++c) g[c] = 0;
    if (j < 3) {
      g[0] = w.Binv(j, 0);
      g[1] = w.Binv(j, 1);
      g[2] = w.Binv(j, 2);
      FLEXSIM_UNROLL
      for (int c = 0; c < np; ++c) h[c] = 0;
      if (i > 0) rc_gemv_t<NP>(np, -1.0, w.RC.data(), g, h);
    } else {
      g[j] = 1;
    }
  }
  // Y = M~_i^{-1} G^T and S = G Y (symmetric: only its lower triangle is formed and factored)
  FLEXSIM_UNROLL
  for (int r = 0; r < k; ++r) {
    double* y = w.Y + n * r;
    FLEXSIM_UNROLL
    for (int c = 0; c < n; ++c) y[c] = w.Gt[n * r + c];
    small::ldlt_solve<N>(w.L.data(), w.L_inv_diag.data(), n, y);
    FLEXSIM_UNROLL
    for (int s = r; s < k; ++s) w.S[s + k * r] = small::dot<N>(n, w.Gt + n * s, y);
  }
  if (i > 0) {
    const BodyWork& pw = ws.bodies[i - 1];
    const int kp = small::size<KP>(m.bodies[i - 1].n_spec);
    if (kp > kMaxS) __builtin_unreachable();
    // Z = M~_{i-1}^{-1} H^T and S += H Z
    FLEXSIM_UNROLL
    for (int r = 0; r < kh; ++r) {
      double* z = w.Z + np * r;
      FLEXSIM_UNROLL
      for (int c = 0; c < np; ++c) z[c] = w.Ht[np * r + c];
      small::ldlt_solve<NP>(pw.L.data(), pw.L_inv_diag.data(), np, z);
      FLEXSIM_UNROLL
      for (int s = r; s < kh; ++s) w.S[s + k * r] += small::dot<NP>(np, w.Ht + np * s, z);
    }
    if (kp > 0) {
      // S_{i,i-1} = H Y_{i-1};  T = S'_{i-1}^{-1} S_{i,i-1}^T;  S -= S_{i,i-1} T
      FLEXSIM_UNROLL
      for (int c = 0; c < kp; ++c) {
        FLEXSIM_UNROLL
        for (int r = 0; r < kh; ++r) w.S_low[r + k * c] = small::dot<NP>(np, w.Ht + np * r, pw.Y + np * c);
      }
      FLEXSIM_UNROLL
      for (int r = 0; r < kh; ++r) {
        double* t = w.E + kp * r;
        FLEXSIM_UNROLL
        for (int c = 0; c < kp; ++c) t[c] = w.S_low[r + k * c];
        small::ldlt_solve<KP>(pw.S, pw.S_inv_diag, kp, t);
      }
      FLEXSIM_UNROLL
      for (int r = 0; r < kh; ++r) {
        FLEXSIM_UNROLL
        for (int s = r; s < kh; ++s) {
          double acc = 0;
          FLEXSIM_UNROLL
          for (int c = 0; c < kp; ++c) acc += w.S_low[s + k * c] * w.E[c + kp * r];
          w.S[s + k * r] -= acc;
        }
      }
    }
  }
  if (!small::ldlt<K>(w.S, k, w.S_inv_diag)) {
    throw std::runtime_error("constraint matrix P^T M^-1 P is singular at body " + std::to_string(i) +
                             ": the specified coordinates are not independent");
  }
}

// Step 1: f = A^T Q - w~ with (A^T z)_i = R_i^{-T} z_i - RC_{i+1}^T (R_{i+1}^{-T} z_{i+1})[0:3];
// x0 = M~^{-1} f.  It needs body i + 1's B^{-1} and RC only, so it runs in the outward sweep;
// zt_{i+1} = (R_{i+1}^{-T} Q_{i+1})[0:3], formed here, is kept for body i + 1's own step.
template <int N>
void step1_body(const Model& m, Workspace& ws, int i, const double* Q, bool with_bias) {
  const Body& b = m.bodies[i];
  BodyWork& w = ws.bodies[i];
  const int n = small::size<N>(b.n);
  double* x = w.x.data();
  if (Q) {
    if (i == 0) {
      w.zt[0] = w.zt[1] = w.zt[2] = 0;
      small::gemv_t<3, 3>(3, 3, 1.0, w.Binv.data(), Q + b.offset, w.zt);
    }
    FLEXSIM_UNROLL
    for (int j = 0; j < n; ++j) x[j] = j < 3 ? w.zt[j] : Q[b.offset + j];
    if (i + 1 < static_cast<int>(m.bodies.size())) {
      BodyWork& nw = ws.bodies[i + 1];
      nw.zt[0] = nw.zt[1] = nw.zt[2] = 0;
      small::gemv_t<3, 3>(3, 3, 1.0, nw.Binv.data(), Q + m.bodies[i + 1].offset, nw.zt);
      rc_gemv_t<N>(n, -1.0, nw.RC.data(), nw.zt, x);
    }
  } else {
    FLEXSIM_UNROLL
    for (int j = 0; j < n; ++j) x[j] = 0;
  }
  if (with_bias) {
    FLEXSIM_UNROLL
    for (int j = 0; j < n; ++j) x[j] -= w.w[j];
  }
  small::ldlt_solve<N>(w.L.data(), w.L_inv_diag.data(), n, x);
}

// Step 2 (outward, after step 1 of bodies i - 1 and i): b_i = q''_s,i - (A x0)_spec,i = q''_s,i - G x0_i - H x0_{i-1},
// eliminated: b'_i = b_i - E_i^T b'_{i-1}.
template <int N, int NP, int K, int KP>
void step2_body(const Model& m, Workspace& ws, int i, const double* qdd_spec) {
  BodyWork& w = ws.bodies[i];
  const int k = small::size<K>(m.bodies[i].n_spec), n = small::size<N>(m.bodies[i].n);
  FLEXSIM_UNROLL
  for (int r = 0; r < k; ++r) w.b[r] = (qdd_spec ? qdd_spec[r] : 0.0) - small::dot<N>(n, w.Gt + n * r, w.x.data());
  if (i > 0) {
    const BodyWork& pw = ws.bodies[i - 1];
    const int np = small::size<NP>(m.bodies[i - 1].n), kp = small::size<KP>(m.bodies[i - 1].n_spec);
    with_rows<K>(m.bodies[i].n_spec_joint, [&](auto KH, int kh) {   // the rows coupled to body i - 1
      small::gemv_t<NP, decltype(KH)::value>(np, kh, -1.0, w.Ht, pw.x.data(), w.b);
      if (kp > 0) small::gemv_t<KP, decltype(KH)::value>(kp, kh, -1.0, w.E, pw.b, w.b);
    });
  }
}

// Step 3 (inward, back substitution): Lambda_i = S'_i^{-1} b'_i - T_{i+1} Lambda_{i+1},
// then x += M~^{-1} A^T P^c Lambda = Y_i Lambda_i + Z_{i+1} Lambda_{i+1}; E_{i+1} and Z_{i+1}
// have the next body's kh columns.
template <int N, int NP, int K, int KP>
void step3_body(const Model& m, Workspace& ws, int i) {
  BodyWork& w = ws.bodies[i];
  const int k = small::size<K>(m.bodies[i].n_spec), n = small::size<N>(m.bodies[i].n);
  const bool last = i + 1 == static_cast<int>(m.bodies.size());
  const int khn = last ? 0 : m.bodies[i + 1].n_spec_joint;
  const BodyWork& nw = ws.bodies[last ? i : i + 1];   // not read when khn = 0
  with_rows<K>(khn, [&](auto KHN, int kh) {
    if (k > 0) {
      FLEXSIM_UNROLL
      for (int r = 0; r < k; ++r) w.lambda[r] = w.b[r];
      small::ldlt_solve<K>(w.S, w.S_inv_diag, k, w.lambda);
      small::gemv<K, decltype(KHN)::value>(k, kh, -1.0, nw.E, nw.lambda, w.lambda);
      small::gemv<N, K>(n, k, 1.0, w.Y, w.lambda, w.x.data());
    }
    small::gemv<N, decltype(KHN)::value>(n, kh, 1.0, nw.Z, nw.lambda, w.x.data());
  });
}

// Step 4 (inward, after step 3 of bodies i and i - 1): q'' = A x, i.e. u_i = x_i - [RC_i x_{i-1}; 0], q''_i = R_i^{-1} u_i.
template <int N, int NP>
void step4_body(const Model& m, Workspace& ws, int i, double* qdd) {
  const Body& b = m.bodies[i];
  const BodyWork& w = ws.bodies[i];
  const int n = small::size<N>(b.n);
  double u[3] = {w.x[0], w.x[1], w.x[2]};
  if (i > 0) {
    rc_gemv<NP>(small::size<NP>(m.bodies[i - 1].n), -1.0, w.RC.data(), ws.bodies[i - 1].x.data(), u);
  }
  double* qdd_i = qdd + b.offset;
  qdd_i[0] = qdd_i[1] = qdd_i[2] = 0;
  small::gemv<3, 3>(3, 3, 1.0, w.Binv.data(), u, qdd_i);
  FLEXSIM_UNROLL
  for (int j = 3; j < n; ++j) qdd[b.offset + j] = w.x[j];
}

}   // namespace

namespace multipliers {

void factor(const Model& m, Workspace& ws) {
  sweep(m, true, [&](int i, auto n, auto p, auto k, auto kp) {
    joint_block_inverse(ws.bodies[i].B.data(), ws.bodies[i].Binv.data());
    factor_mass_block<decltype(n)::value>(m, ws, i);
    if (m.bodies[i].n_spec > 0) factor_body<FLEXSIM_SIZES(n, p, k, kp)>(m, ws, i);
  });
}

void solve_accelerations(const Model& m, Workspace& ws, const double* Q, bool with_bias, const double* qdd_spec,
                         double* qdd, double* lambda) {
  const int N = static_cast<int>(m.bodies.size());
  // outward: steps 1 and 2 (forward elimination of the multipliers' right-hand side)
  int s_index = 0;
  sweep(m, true, [&](int i, auto n, auto p, auto k, auto kp) {
    step1_body<decltype(n)::value>(m, ws, i, Q, with_bias);
    if (m.bodies[i].n_spec > 0) {
      step2_body<FLEXSIM_SIZES(n, p, k, kp)>(m, ws, i, qdd_spec ? qdd_spec + s_index : nullptr);
      s_index += m.bodies[i].n_spec;
    }
  });
  // inward: step 3 (the multipliers and x), step 4 one body behind (q'')
  auto step4 = [&](int i) {
    small::with_size(m.bodies[i].n, [&](auto n) { step4_body<decltype(n)::value, 0>(m, ws, i, qdd); });
  };
  sweep(m, false, [&](int i, auto n, auto p, auto k, auto kp) {
    step3_body<FLEXSIM_SIZES(n, p, k, kp)>(m, ws, i);
    if (i + 1 < N) {
      if (m.bodies[i + 1].n == m.bodies[i].n) {
        step4_body<decltype(n)::value, decltype(n)::value>(m, ws, i + 1, qdd);
      } else {
        step4(i + 1);
      }
    }
  });
  step4(0);
  // specified coordinates follow their profiles exactly
  for (std::size_t r = 0; r < m.specified.size(); ++r) qdd[m.specified[r]] = qdd_spec ? qdd_spec[r] : 0.0;
  if (lambda) {
    int idx = 0;
    for (int i = 0; i < N; ++i) {
      for (int r = 0; r < m.bodies[i].n_spec; ++r) lambda[idx++] = ws.bodies[i].lambda[r];
    }
  }
}

}   // namespace multipliers

}   // namespace flexsim
