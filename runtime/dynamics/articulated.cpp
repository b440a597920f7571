#include "flexsim/articulated.hpp"

#include <string>

#include "flexsim/body_terms.hpp"
#include "flexsim/kinematics.hpp"
#include "flexsim/small.hpp"
#include "flexsim/sweep.hpp"

namespace flexsim::articulated {

namespace {

using sweeps::sweep;

// Column j of R_i restricted to rows 0:3 is B_i's column j for j = 0, 1 (the offsets d, or r and
// theta of the orbit's polar map); B_i's column 2 is e_2 (alpha turns the body about its root:
// multipliers.cpp's joint_block_inverse relies on it too), so for j >= 2 the column is e_j.

// Body i's blocks in the arena (workspace.hpp, articulated_size), sizes N, NF at compile time
// or n, nf.
struct Blocks {
  double *IA, *U, *D, *D_inv, *G, *p, *nu, *v3;
};

template <int N, int NF>
inline Blocks blocks(const Body& b, Workspace& ws, int i) {
  const int n = small::size<N>(b.n), nf = small::size<NF>(b.n_free);
  double* a = ws.arena.data() + ws.bodies[i].arena;
  Blocks k;
  k.IA = a;
  k.U = k.IA + n * n;
  k.D = k.U + n * nf;
  k.D_inv = k.D + nf * nf;
  k.G = k.D_inv + nf;
  k.p = k.G + 3 * nf;
  k.nu = k.p + n;
  k.v3 = k.nu + nf;
  return k;
}

// (R_i^T v)_j for a column j of R_i (the comment above): B's column j against v[0:3] for j < 2,
// else v[j].
inline double rt_row(const double* B, int j, const double* v) {
  return j < 2 ? B[3 * j] * v[0] + B[3 * j + 1] * v[1] + B[3 * j + 2] * v[2] : v[j];
}

// The free coordinates' count at compile time when the body's size and specified count are.
template <int N, int K>
inline constexpr int kFree = (N > 0 && K > 0) ? N - K : 0;

// Inward, body i with I^A_i in place: U, D (factored), G, and the parent's I^A_{i-1}.
template <int N, int NP, int K, int KP>
void factor_body(const Model& m, Workspace& ws, int i) {
  constexpr int NF = kFree<N, K>;
  const Body& b = m.bodies[i];
  const BodyWork& w = ws.bodies[i];
  const int n = small::size<N>(b.n), nf = small::size<NF>(b.n_free);
  if (n > kMaxN || nf > n) __builtin_unreachable();   // the unrolled runtime-size loops stay in bounds
  const Blocks k = blocks<N, NF>(b, ws, i);
  const double* __restrict IA = k.IA;
  const double* __restrict B = w.B.data();
  double* __restrict U = k.U;
  double* __restrict D = k.D;
  double* __restrict G = k.G;
  // U = I^A R_f
  FLEXSIM_UNROLL
  for (int c = 0; c < nf; ++c) {
    const int j = b.free[c];
    double* u = U + n * c;
    if (j < 2) {
      const double b0 = B[3 * j], b1 = B[3 * j + 1], b2 = B[3 * j + 2];
      FLEXSIM_UNROLL
      for (int r = 0; r < n; ++r) u[r] = IA[r] * b0 + IA[r + n] * b1 + IA[r + 2 * n] * b2;
    } else {
      FLEXSIM_UNROLL
      for (int r = 0; r < n; ++r) u[r] = IA[r + n * j];
    }
  }
  // D = R_f^T U (its lower triangle: what ldlt reads)
  FLEXSIM_UNROLL
  for (int c = 0; c < nf; ++c) {
    const double* u = U + n * c;
    FLEXSIM_UNROLL
    for (int a = c; a < nf; ++a) D[a + nf * c] = rt_row(B, b.free[a], u);
  }
  if (!small::ldlt<NF>(D, nf, k.D_inv)) throw_mass_block_error(m, i, true);
  if (i == 0) return;
  // G = D^{-1} U_3^T
  FLEXSIM_UNROLL
  for (int r = 0; r < 3; ++r) {
    double* g = G + nf * r;
    FLEXSIM_UNROLL
    for (int c = 0; c < nf; ++c) g[c] = U[r + n * c];
    small::ldlt_solve<NF>(D, k.D_inv, nf, g);
  }
  // I^a_3 = I^A_3 - U_3 G
  double Ia[9];
  FLEXSIM_UNROLL
  for (int s = 0; s < 3; ++s) {
    FLEXSIM_UNROLL
    for (int r = 0; r < 3; ++r) {
      double acc = IA[r + n * s];
      FLEXSIM_UNROLL
      for (int c = 0; c < nf; ++c) acc -= U[r + n * c] * G[c + nf * s];
      Ia[r + 3 * s] = acc;
    }
  }
  // I^A_{i-1} = M~_{i-1} + R^C^T I^a_3 R^C, R^C = [e_0 e_1 R^C_2..].  (Every entry is formed:
  // mirroring the lower triangle instead, of I^a_3 or of this, doubled the round-off of the
  // random chains of forward_dynamics_test in q'' and Lambda; not looked into further.)
  const Body& pb = m.bodies[i - 1];
  const int np = small::size<NP>(pb.n);
  if (np > kMaxN) __builtin_unreachable();
  constexpr int NFP = kFree<NP, KP>;
  double* __restrict IAp = blocks<NP, NFP>(pb, ws, i - 1).IA;
  const double* __restrict Mp = ws.bodies[i - 1].M.data();
  const double* __restrict RC = w.RC.data();
  FLEXSIM_UNROLL
  for (int c = 0; c < np; ++c) {
    double t[3];   // column c of I^a_3 R^C
    if (c < 2) {
      t[0] = Ia[3 * c], t[1] = Ia[3 * c + 1], t[2] = Ia[3 * c + 2];
    } else {
      FLEXSIM_UNROLL
      for (int r = 0; r < 3; ++r) t[r] = Ia[r] * RC[3 * c] + Ia[r + 3] * RC[3 * c + 1] + Ia[r + 6] * RC[3 * c + 2];
    }
    IAp[np * c] = Mp[np * c] + t[0];
    IAp[1 + np * c] = Mp[1 + np * c] + t[1];
    FLEXSIM_UNROLL
    for (int a = 2; a < np; ++a) {
      IAp[a + np * c] = Mp[a + np * c] + RC[3 * a] * t[0] + RC[3 * a + 1] * t[1] + RC[3 * a + 2] * t[2];
    }
  }
}

// Inward, body i with p_i in place: p' (in place of p), nu, and the parent's p_{i-1}.
template <int N, int NP, int K, int KP>
void backward_body(const Model& m, Workspace& ws, int i, const double* Q, bool with_bias, const double* qs) {
  constexpr int NF = kFree<N, K>;
  const Body& b = m.bodies[i];
  const BodyWork& w = ws.bodies[i];
  const int n = small::size<N>(b.n), nf = small::size<NF>(b.n_free), ks = small::size<K>(b.n_spec);
  if (n > kMaxN || nf > n || ks > kMaxS) __builtin_unreachable();
  const Blocks k = blocks<N, NF>(b, ws, i);
  const double* __restrict IA = k.IA;
  const double* __restrict B = w.B.data();
  const double* __restrict U = k.U;
  double* __restrict p = k.p;
  double* __restrict nu = k.nu;
  double* __restrict v3 = k.v3;
  v3[0] = v3[1] = v3[2] = 0;
  if (qs) {
    // p' = p + I^A R_s q''_s: rows 0:3 of R_s q''_s (v3), then the columns e_j, j >= 3
    FLEXSIM_UNROLL
    for (int r = 0; r < ks; ++r) {
      const int j = b.spec[r];
      if (j < 2) {
        v3[0] += B[3 * j] * qs[r];
        v3[1] += B[3 * j + 1] * qs[r];
        v3[2] += B[3 * j + 2] * qs[r];
      } else if (j == 2) {
        v3[2] += qs[r];
      } else {
        FLEXSIM_UNROLL
        for (int a = 0; a < n; ++a) p[a] += IA[a + n * j] * qs[r];
      }
    }
    if (v3[0] != 0 || v3[1] != 0 || v3[2] != 0) small::gemv<N, 3>(n, 3, 1.0, IA, v3, p);   // d locked: 0
  }
  // nu = D^{-1} (Q_f - R_f^T p')
  FLEXSIM_UNROLL
  for (int c = 0; c < nf; ++c) {
    const int j = b.free[c];
    nu[c] = (Q ? Q[b.offset + j] : 0.0) - rt_row(B, j, p);
  }
  small::ldlt_solve<NF>(k.D, k.D_inv, nf, nu);
  if (i == 0) return;
  // p^a_3 = p'_3 + U_3 nu;  p_{i-1} = w~_{i-1} + R^C^T p^a_3
  double pa[3] = {p[0], p[1], p[2]};
  FLEXSIM_UNROLL
  for (int c = 0; c < nf; ++c) {
    pa[0] += U[n * c] * nu[c];
    pa[1] += U[n * c + 1] * nu[c];
    pa[2] += U[n * c + 2] * nu[c];
  }
  const Body& pb = m.bodies[i - 1];
  const int np = small::size<NP>(pb.n);
  constexpr int NFP = kFree<NP, KP>;
  double* __restrict pp = blocks<NP, NFP>(pb, ws, i - 1).p;
  const double* __restrict wp = ws.bodies[i - 1].w.data();
  FLEXSIM_UNROLL
  for (int a = 0; a < np; ++a) pp[a] = with_bias ? wp[a] : 0.0;
  rc_gemv_t<NP>(np, 1.0, w.RC.data(), pa, pp);
}

// Outward, body i after body i - 1: q''_f, x_i and the multipliers of the specified rows.
template <int N, int NP, int K, int KP>
void forward_body(const Model& m, Workspace& ws, int i, const double* Q, const double* qs, double* qdd,
                  double* lambda) {
  constexpr int NF = kFree<N, K>;
  const Body& b = m.bodies[i];
  BodyWork& w = ws.bodies[i];
  const int n = small::size<N>(b.n), nf = small::size<NF>(b.n_free), ks = small::size<K>(b.n_spec);
  if (n > kMaxN || nf > n || ks > kMaxS) __builtin_unreachable();
  const Blocks k = blocks<N, NF>(b, ws, i);
  const double* __restrict B = w.B.data();
  double y[3] = {0, 0, 0};
  if (i > 0) rc_gemv<NP>(small::size<NP>(m.bodies[i - 1].n), 1.0, w.RC.data(), ws.bodies[i - 1].x.data(), y);
  // q''_f = nu - G y
  double qf[kMaxN];
  FLEXSIM_UNROLL
  for (int c = 0; c < nf; ++c) qf[c] = k.nu[c];
  if (i > 0) small::gemv<NF, 3>(nf, 3, -1.0, k.G, y, qf);
  // x_i = y + R_s q''_s + R_f q''_f
  double* __restrict x = w.x.data();
  x[0] = y[0] + k.v3[0];
  x[1] = y[1] + k.v3[1];
  x[2] = y[2] + k.v3[2];
  FLEXSIM_UNROLL
  for (int a = 3; a < n; ++a) x[a] = 0;
  FLEXSIM_UNROLL
  for (int r = 0; r < ks; ++r) {   // specified coordinates follow their profiles exactly
    const double a = qs ? qs[r] : 0.0;
    qdd[b.offset + b.spec[r]] = a;
    if (b.spec[r] >= 3) x[b.spec[r]] = a;
  }
  FLEXSIM_UNROLL
  for (int c = 0; c < nf; ++c) {
    const int j = b.free[c];
    qdd[b.offset + j] = qf[c];
    if (j < 2) {
      x[0] += B[3 * j] * qf[c];
      x[1] += B[3 * j + 1] * qf[c];
      x[2] += B[3 * j + 2] * qf[c];
    } else {
      x[j] += qf[c];
    }
  }
  if (!lambda) return;
  // Lambda = R_s^T (I^A y + p' + U q''_f) - Q_s, row by row
  auto g_row = [&](int a) {
    double g = k.p[a] + k.IA[a] * y[0] + k.IA[a + n] * y[1] + k.IA[a + 2 * n] * y[2];
    FLEXSIM_UNROLL
    for (int c = 0; c < nf; ++c) g += k.U[a + n * c] * qf[c];
    return g;
  };
  double g3[3] = {0, 0, 0};
  if (b.n_spec_joint > 0) {
    FLEXSIM_UNROLL
    for (int a = 0; a < 3; ++a) g3[a] = g_row(a);
  }
  FLEXSIM_UNROLL
  for (int r = 0; r < ks; ++r) {
    const int j = b.spec[r];
    const double g = j < 3 ? rt_row(B, j, g3) : g_row(j);   // j = 2: g3[2]
    lambda[r] = g - (Q ? Q[b.offset + j] : 0.0);
  }
}

// The outermost body's articulated inertia, I^A_N = M~_N (nothing is outboard of it)
void init_tip_inertia(const Model& m, Workspace& ws) {
  const int N = static_cast<int>(m.bodies.size());
  const Blocks k = blocks<0, 0>(m.bodies[N - 1], ws, N - 1);
  const double* M = ws.bodies[N - 1].M.data();
  for (int j = 0; j < m.bodies[N - 1].n * m.bodies[N - 1].n; ++j) k.IA[j] = M[j];
}

// and its bias, p_N = w~_N (0 without the bias)
void init_tip_bias(const Model& m, Workspace& ws, bool with_bias) {
  const int N = static_cast<int>(m.bodies.size());
  const Blocks k = blocks<0, 0>(m.bodies[N - 1], ws, N - 1);
  const double* w = ws.bodies[N - 1].w.data();
  for (int j = 0; j < m.bodies[N - 1].n; ++j) k.p[j] = with_bias ? w[j] : 0.0;
}

// Outward: q''_f, x and Lambda (q''_s: qdd_spec).
void forward(const Model& m, Workspace& ws, const double* Q, const double* qdd_spec, double* qdd, double* lambda) {
  int s_index = 0;
  sweep(m, true, [&](int i, auto n, auto p, auto k, auto kp) {
    forward_body<FLEXSIM_SIZES(n, p, k, kp)>(m, ws, i, Q, qdd_spec ? qdd_spec + s_index : nullptr, qdd,
                                             lambda ? lambda + s_index : nullptr);
    s_index += m.bodies[i].n_spec;
  });
}

}   // namespace

void factor(const Model& m, Workspace& ws) {
  init_tip_inertia(m, ws);
  sweep(m, false, [&](int i, auto n, auto p, auto k, auto kp) { factor_body<FLEXSIM_SIZES(n, p, k, kp)>(m, ws, i); });
}

void solve_accelerations(const Model& m, Workspace& ws, const double* Q, bool with_bias, const double* qdd_spec,
                         double* qdd, double* lambda) {
  init_tip_bias(m, ws, with_bias);
  int s_index = static_cast<int>(m.specified.size());
  sweep(m, false, [&](int i, auto n, auto p, auto k, auto kp) {
    s_index -= m.bodies[i].n_spec;
    backward_body<FLEXSIM_SIZES(n, p, k, kp)>(m, ws, i, Q, with_bias, qdd_spec ? qdd_spec + s_index : nullptr);
  });
  forward(m, ws, Q, qdd_spec, qdd, lambda);
}

void factor_and_solve(const Model& m, Workspace& ws, const double* Q, const double* qdd_spec, double* qdd,
                      double* lambda) {
  init_tip_inertia(m, ws);
  init_tip_bias(m, ws, true);
  int s_index = static_cast<int>(m.specified.size());
  sweep(m, false, [&](int i, auto n, auto p, auto k, auto kp) {
    s_index -= m.bodies[i].n_spec;
    factor_body<FLEXSIM_SIZES(n, p, k, kp)>(m, ws, i);
    backward_body<FLEXSIM_SIZES(n, p, k, kp)>(m, ws, i, Q, true, qdd_spec ? qdd_spec + s_index : nullptr);
  });
  forward(m, ws, Q, qdd_spec, qdd, lambda);
}

}   // namespace flexsim::articulated
