// A flexible platform as the recursion's root (docs/spatial.md, "The recursion"): its generated
// kernel's M(eta_p) and bias over u = (omega_1, v_1, eta_p'), the hub's rigid inertia, and the base
// body hanging at the platform's point s of the deformed axis (SPATIAL.md S3), whose frame
// C_1 E(theta), E = R_z(theta_0) R_y(-theta_1), D_1 + C_1 r(s, eta) moves with eta and with s:
//
//   z = (omega_1, v_1, eta', s'),   v_b = Psi z,   a_b = Psi z' + c_b,
//   Psi = [[E^T, 0, E^T G dtheta, E^T G theta_s], [-E^T [r]x, E^T, E^T J, E^T r_s]]
//   theta' = dtheta eta' + theta_s s',  r' = J eta' + r_s s',  G = [e_z, -R_z(theta_0) e_y]
//   c_w = E^T (G' theta' + G (2 dtheta_s eta' s' + theta_ss s'^2)) - omega_rel x E^T omega_1
//   c_v = E^T (omega_1 x r' + rdd + 2 J_s eta' s' + r_ss s'^2) - omega_rel x v_b
//
// (omega_rel = E^T G theta').  The chain's articulated inertia P and bias p at the base (its s
// not eliminated) join the platform's (6 + m + 1) equations
//   T^T (M_z (T q'' + c_z) + b_z) = Q_r + Lambda,   M_z = M_k + M_hub + Psi^T P Psi,
//   b_z = b_k + p_hub - (n, f)_field + Psi^T (p + P c_b),   z' = T q'' + c_z,
// T = [[0, E_b], [G_1, 0]] on the platform's six (articulated.cpp's root_velocity), 1 on eta_p and s,
// Q_r = Q + Q_field - K eta - c eta' on eta_p: the specified ones eliminated, the rest by Cholesky
// (root_solve, the rigid root's too).
#include "platform_body.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>

namespace flexsim::spatial {

Workspace::PlatformWork::PlatformWork(int m) : u(6 + m), Psi(6, 7 + m), field(VecE::Zero(m)) {}

namespace {

constexpr int kMaxZ = kMaxRoot;
using MatZ = RootMatrix;
using VecZ = RootVector;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;

Mat3 skew(const Vec3& r) {
  Mat3 R;
  R << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
  return R;
}

/// The attachment frame's axes E = R_z(theta_0) R_y(-theta_1) in F_1 and G (omega_rel = G theta',
/// F_1 axes; theta_2 = 0 on the platform).
void attachment_axes(const Vec3& theta, Mat3& G, Mat3& E) {
  const double c0 = std::cos(theta[0]), s0 = std::sin(theta[0]), c1 = std::cos(theta[1]), s1 = std::sin(theta[1]);
  G << 0, s0, 0, 0, -c0, 0, 1, 0, 0;
  E << c0 * c1, -s0, -c0 * s1, s0 * c1, c0, -s0 * s1, s1, 0, c1;
}

/// The root's q indices: its six, eta_p, then s when there is a base.
int root_coordinates(const Model& m, int* idx) {
  int n = 0;
  for (int j = 0; j < 6; ++j) idx[n++] = j;
  for (int j = 0; j < m.platform.size(); ++j) idx[n++] = m.platform.eta0 + j;
  if (!m.nodes.empty()) idx[n++] = m.nodes[0].coord;
  return n;
}

Mat6 block_matrix(const Workspace::Articulated& a) {
  Mat6 P;
  P << a.A, a.B, a.B.transpose(), a.M;
  return P;
}

}   // namespace

void platform_base_velocity(const Model& m, Workspace& ws, const double* q, const double* qd) {
  const PlatformFlex& f = m.platform;
  Workspace::PlatformWork& pw = ws.platform;
  const int ne = f.size();
  const Workspace::NodeWork& root = ws.root;
  pw.u << root.w, root.v, Eigen::Map<const Eigen::VectorXd>(qd + f.eta0, ne);
  if (m.nodes.empty()) return;
  const double s = q[m.nodes[0].coord], sd = qd[m.nodes[0].coord];
  constexpr int E3 = 3 * Workspace::kMaxEta;
  double J[E3], dth[E3], J_s[E3], dth_s[E3];
  Vec3 r, rdd, theta, r_s, r_ss, theta_s, theta_ss;
  f.kernel->point(f.params, f.stiffening ? 1 : 0, s, q + f.eta0, qd + f.eta0, r.data(), J, rdd.data(), theta.data(),
                  dth, r_s.data(), r_ss.data(), J_s, theta_s.data(), theta_ss.data(), dth_s);
  using Map3 = Eigen::Map<const Eigen::Matrix<double, 3, Eigen::Dynamic>>;
  const Map3 Jm(J, 3, ne), dthm(dth, 3, ne), Jsm(J_s, 3, ne), dthsm(dth_s, 3, ne);
  const Eigen::Map<const Eigen::VectorXd> etad(qd + f.eta0, ne);
  Mat3 G, E;
  attachment_axes(theta, G, E);
  const Mat3 Et = E.transpose();
  const Vec3 thd = dthm * etad + theta_s * sd, rd = Jm * etad + r_s * sd;
  const Vec3 thdd = 2 * sd * (dthsm * etad) + theta_ss * (sd * sd);   // theta'' at eta'' = s'' = 0
  const Vec3 rddc = rdd + 2 * sd * (Jsm * etad) + r_ss * (sd * sd);
  Workspace::NodeWork& w = ws.nodes[0];
  w.E = Et;
  w.r = r;
  const Vec3 rel = Et * (G * thd), wt = Et * root.w;
  w.w = wt + rel;
  w.v = Et * (root.v + root.w.cross(r) + rd);
  const Vec3 g1 = G.col(1) * thd[1];   // G' theta': the second column turns with theta_0' about e_z
  w.cw = Et * (Vec3(-g1.y(), g1.x(), 0) * thd[0] + G * thdd) - rel.cross(wt);
  w.cv = Et * (root.w.cross(rd) + rddc) - rel.cross(w.v);
  auto& Psi = pw.Psi;
  Psi.setZero();
  Psi.block<3, 3>(0, 0) = Et;
  Psi.block<3, 3>(3, 0) = -Et * skew(r);
  Psi.block<3, 3>(3, 3) = Et;
  Psi.block(0, 6, 3, ne) = Et * G * dthm;
  Psi.block(3, 6, 3, ne) = Et * Jm;
  Psi.block<3, 1>(0, 6 + ne) = Et * (G * theta_s);
  Psi.block<3, 1>(3, 6 + ne) = Et * r_s;
}

bool platform_root_acceleration(const Model& m, Workspace& ws, const double* q, const double* qd, const double* Q,
                                const double* qdd_spec, double* qdd, double* lambda) {
  const PlatformFlex& f = m.platform;
  Workspace::PlatformWork& pw = ws.platform;
  const int ne = f.size(), nk = 6 + ne;
  int idx[kMaxZ];
  const int nz = root_coordinates(m, idx);
  // the platform's beam (the kernel's) and hub
  MatZ Mk = MatZ::Zero(nk, nk);
  VecZ bk = VecZ::Zero(nk);
  const double* eta = q + f.eta0;
  f.kernel->mass(f.params, eta, Mk.data());
  f.kernel->bias(f.params, eta, pw.u.data(), bk.data());
  if (f.stiffening) {
    f.kernel->stiffening_mass(f.params, eta, Mk.data());
    f.kernel->stiffening_bias(f.params, eta, pw.u.data(), bk.data());
  }
  MatZ Mz = MatZ::Zero(nz, nz);
  VecZ bz = VecZ::Zero(nz);
  Mz.topLeftCorner(nk, nk) = Mk;
  bz.head(nk) = bk;
  Workspace::Articulated hub;
  const Workspace::NodeWork& root = ws.root;
  {   // the hub's rigid inertia about D_1 (h = 0) and its bias, less the Earth's pull on hub and beam
    hub.A = m.root_I;
    hub.M = Mat3::Identity() * m.root_mass;
    const Vec3 n = m.root_I * root.w, fv = m.root_mass * root.v;
    Mz.block<3, 3>(0, 0) += hub.A;
    Mz.block<3, 3>(3, 3) += hub.M;
    bz.head<3>() += root.w.cross(n) + root.v.cross(fv);
    bz.segment<3>(3) += root.w.cross(fv);
    if (m.orbit) {
      bz.head<3>() -= ws.root_field.n;
      bz.segment<3>(3) -= ws.root_field.f;
    }
  }
  if (nz > nk) {   // the chain at the base: Psi^T P Psi, Psi^T (p + P c_b)
    const Mat6 P = block_matrix(pw.base);
    const Workspace::NodeWork& b = ws.nodes[0];
    Vec6 c, p;
    c << b.cw, b.cv;
    p << pw.base.pw, pw.base.pv;
    const auto& Psi = pw.Psi;
    Mz += Psi.transpose() * P * Psi;
    bz += Psi.transpose() * (p + P * c);
  }
  // q'' -> z' = T q'' + c_z: T is S_0 on the six, 1 on the rest, so only the first six rows and
  // columns turn
  Mat6 S0 = Mat6::Zero();
  S0.block<3, 3>(0, 3) = ws.root_Eb;
  S0.block<3, 3>(3, 0) = ws.root_G;
  Vec6 c0;
  c0 << root.cw, root.cv;
  MatZ K = Mz;
  K.leftCols<6>() = Mz.leftCols<6>() * S0;
  K.topRows<6>() = (S0.transpose() * K.topRows<6>()).eval();
  const VecZ g = Mz.leftCols<6>() * c0 + bz;   // M_z c_z + b_z
  VecZ rhs = -g;
  rhs.head<6>() = -(S0.transpose() * g.head<6>());
  double K_e[Workspace::kMaxEta];
  f.kernel->stiffness(f.params, K_e);
  for (int r = 0; r < nz; ++r) {
    const int i = idx[r];
    rhs[r] += Q ? Q[i] : 0;
    if (r >= 6 && r < nk)
      rhs[r] += (m.orbit ? pw.field[r - 6] : 0) - K_e[r - 6] * q[i] - f.damping[r - 6] * qd[i];
    if (r == nk) rhs[r] += -m.nodes[0].K * q[i] - m.nodes[0].c * qd[i] + (m.orbit ? ws.field[0].Q : 0);
  }
  VecZ x;
  if (!root_solve(m, K, rhs, idx, qdd_spec, qdd, lambda, x)) return false;
  VecZ zd = x;
  zd.head<6>() = S0 * x.head<6>() + c0;
  ws.root.aw = zd.head<3>();
  ws.root.av = zd.segment<3>(3);
  if (nz > nk) {
    const Vec6 ab = pw.Psi * zd;
    ws.nodes[0].aw = ab.head<3>() + ws.nodes[0].cw;
    ws.nodes[0].av = ab.tail<3>() + ws.nodes[0].cv;
  }
  return true;
}

bool root_solve(const Model& m, const RootMatrix& K, const RootVector& rhs, const int* idx, const double* qdd_spec,
                double* qdd, double* lambda, RootVector& x) {
  const int n = static_cast<int>(rhs.size());
  x = RootVector::Zero(n);
  int free[kMaxRoot], nf = 0;
  for (int r = 0; r < n; ++r) {
    const int s = m.slot[idx[r]];
    if (s >= 0)
      x[r] = qdd_spec ? qdd_spec[s] : 0;
    else
      free[nf++] = r;
  }
  if (nf > 0) {
    RootMatrix Kff(nf, nf);
    RootVector bf(nf);
    const RootVector Kx = K * x;   // the specified ones' share
    for (int a = 0; a < nf; ++a) {
      bf[a] = rhs[free[a]] - Kx[free[a]];
      for (int c = 0; c < nf; ++c) Kff(a, c) = K(free[a], free[c]);
    }
    const Eigen::LLT<RootMatrix> llt(Kff);
    if (llt.info() != Eigen::Success) return false;
    const RootVector xf = llt.solve(bf);
    for (int a = 0; a < nf; ++a) x[free[a]] = xf[a];
  }
  const RootVector res = K * x - rhs;
  for (int r = 0; r < n; ++r) {
    qdd[idx[r]] = x[r];
    const int s = m.slot[idx[r]];
    if (s >= 0 && lambda) lambda[s] = res[r];
  }
  return true;
}

}   // namespace flexsim::spatial
