// A fixed-length unit's flexible body in the recursion (docs/spatial.md, "The recursion"): its
// generated kernel's mass matrix M(eta) and bias b over u = (omega, v, eta'), its rigid part
// (joint mass, a rigid joint's rotor) added to the frame's block, and the tip frame the children
// hang from, which moves with eta:
//
//   omega_T = E^T (omega + G theta'),   v_T = E^T (v + omega x r + J eta'),   theta' = dtheta eta'
//   (E = R_z(theta_0) R_y(-theta_1) R_x(theta_2), G = [e_z, -R_z e_y, R_z R_y(-theta_1) e_x])
//   a_T = X a + Phi eta'' + c,  Phi = [E^T G dtheta; E^T J]
//   c_w = E^T (G theta')'|_{eta''=0} - omega_rel x E^T omega,  c_v = E^T (omega x J eta' + r'') - omega_rel x v_T
//
// (omega_rel = E^T G theta', the tip frame's rate relative to the body in its own axes).  Pass 2
// adds the children's articulated inertia P and bias p at the tip through Psi = [X, Phi]:
// M += Psi^T P Psi, b += Psi^T (p + P c); then with Yhat = M_{r,eta}, Mhat = M_{eta,eta},
// u_eta = Q_eta - b_eta:  I^A = M_rr - Yhat Mhat^-1 Yhat^T,  p^A = b_r + Yhat Mhat^-1 u_eta.
#include "flexible_body.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <stdexcept>

namespace flexsim::spatial {

using FW = Workspace::FlexWork;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;

Workspace::FlexWork::FlexWork(int m)
    : u(6 + m), b(6 + m), M(6 + m, 6 + m), J(3, m), dtheta(3, m), Phi(6, m), Y(6, m), llt(m), u_eta(m) {}

namespace {

/// The tip frame's rate relative to the body, omega_rel = G theta' (body axes): G's columns.
Mat3 rate_columns(const Vec3& theta) {
  const double c0 = std::cos(theta[0]), s0 = std::sin(theta[0]), c1 = std::cos(theta[1]), s1 = std::sin(theta[1]);
  Mat3 G;
  G << 0, s0, c0 * c1, 0, -c0, s0 * c1, 1, 0, s1;
  return G;
}

/// E^T = (R_z(theta_0) R_y(-theta_1) R_x(theta_2))^T: body to tip axes.
Mat3 tip_rotation_transposed(const Vec3& theta) {
  const Mat3 E = (Eigen::AngleAxisd(theta[0], Vec3::UnitZ()) * Eigen::AngleAxisd(-theta[1], Vec3::UnitY()) *
                  Eigen::AngleAxisd(theta[2], Vec3::UnitX()))
                     .toRotationMatrix();
  return E.transpose();
}

/// X = [[E^T, 0], [-E^T [r]x, E^T]]: body to tip frame.
Mat6 tip_transform(const FW& fw) {
  Mat3 R;
  R << 0, -fw.tip.r.z(), fw.tip.r.y(), fw.tip.r.z(), 0, -fw.tip.r.x(), -fw.tip.r.y(), fw.tip.r.x(), 0;
  Mat6 X = Mat6::Zero();
  X.topLeftCorner<3, 3>() = fw.tip.E;
  X.bottomRightCorner<3, 3>() = fw.tip.E;
  X.bottomLeftCorner<3, 3>() = -fw.tip.E * R;
  return X;
}

}   // namespace

void flex_velocity(const Flex& f, FW& fw, const Workspace::NodeWork& body, const double* q, const double* qd) {
  const int m = f.size();
  const double* eta = q + f.eta0;
  const double* etad = qd + f.eta0;
  Vec3 r;
  f.kernel->tip(f.params, f.stiffening ? 1 : 0, eta, etad, r.data(), fw.J.data(), fw.rdd.data(), fw.theta.data(),
                fw.dtheta.data());
  const Eigen::Map<const Eigen::VectorXd> rate(etad, m);
  fw.u << body.w, body.v, rate;
  const Mat3 G = rate_columns(fw.theta);
  const Mat3& Et = fw.tip.E = tip_rotation_transposed(fw.theta);
  fw.tip.r = r;
  fw.Phi.topRows<3>() = Et * G * fw.dtheta;
  fw.Phi.bottomRows<3>() = Et * fw.J;
  const Vec3 th = fw.dtheta * rate, rd = fw.J * rate;   // theta', r'
  const Vec3 g1 = G.col(1) * th[1];
  const Vec3 rel = Et * (G * th);   // omega_rel in tip axes
  fw.tip.w = Et * body.w + rel;
  fw.tip.v = Et * (body.v + body.w.cross(r) + rd);
  fw.tip.cw = Et * (Vec3::UnitZ().cross(g1) * th[0] + (Vec3::UnitZ() * th[0] + g1).cross(G.col(2) * th[2])) -
              rel.cross(Et * body.w);
  fw.tip.cv = Et * (body.w.cross(rd) + fw.rdd) - rel.cross(fw.tip.v);
}

void flex_articulated(const Model& m, const Flex& f, FW& fw, const double* q, const double* qd, const double* Q,
                      const Workspace::Articulated* tip, Workspace::Articulated& a) {
  const int ne = f.size(), n = 6 + ne;
  const double* eta = q + f.eta0;
  fw.M.setZero();
  fw.b.setZero();
  f.kernel->mass(f.params, eta, fw.M.data());
  f.kernel->bias(f.params, eta, fw.u.data(), fw.b.data());
  if (f.stiffening) {
    f.kernel->stiffening_mass(f.params, eta, fw.M.data());
    f.kernel->stiffening_bias(f.params, eta, fw.u.data(), fw.b.data());
  }
  // the rigid part [[A, B], [B^T, M]] and v x* I v
  fw.M.topLeftCorner<3, 3>() += a.A;
  fw.M.block<3, 3>(0, 3) += a.B;
  fw.M.block<3, 3>(3, 0) += a.B.transpose();
  fw.M.block<3, 3>(3, 3) += a.M;
  fw.b.head<3>() += a.pw;
  fw.b.segment<3>(3) += a.pv;
  if (tip) {   // the children at the tip: Psi^T P Psi, Psi^T (p + P c)
    Mat6 P;
    P << tip->A, tip->B, tip->B.transpose(), tip->M;
    Vec6 p, c;
    p << tip->pw, tip->pv;
    c << fw.tip.cw, fw.tip.cv;
    p += P * c;
    Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 6 + Workspace::kMaxEta> Psi(6, n);
    Psi << tip_transform(fw), fw.Phi;
    const auto PPsi = (P * Psi).eval();
    fw.M.noalias() += Psi.transpose() * PPsi;
    fw.b.noalias() += Psi.transpose() * p;
  }
  double K[Workspace::kMaxEta];
  f.kernel->stiffness(f.params, K);
  for (int j = 0; j < ne; ++j) {
    const int i = f.eta0 + j;
    fw.u_eta[j] = (Q ? Q[i] : 0) - K[j] * q[i] - f.damping[j] * qd[i] - fw.b[6 + j];
  }
  fw.Y = fw.M.topRightCorner(6, ne);
  fw.llt.compute(fw.M.bottomRightCorner(ne, ne));
  if (fw.llt.info() != Eigen::Success)
    throw std::runtime_error("spatial forward dynamics: the modal mass of " + m.coords[f.eta0].name +
                             " and its unit's is not positive definite (a non-finite state)");
  const Eigen::Matrix<double, Eigen::Dynamic, 6, 0, Workspace::kMaxEta, 6> Z = fw.llt.solve(fw.Y.transpose());
  const Vec6 pa = fw.b.head<6>() + fw.Y * fw.llt.solve(fw.u_eta);
  const Mat6 Ia = fw.M.topLeftCorner<6, 6>() - fw.Y * Z;
  a.A = Ia.topLeftCorner<3, 3>();
  a.B = Ia.topRightCorner<3, 3>();
  a.M = Ia.bottomRightCorner<3, 3>();
  a.pw = pa.head<3>();
  a.pv = pa.tail<3>();
}

void flex_acceleration(const Flex& f, FW& fw, const Vec3& aw, const Vec3& av, double* qdd) {
  Vec6 a;
  a << aw, av;
  const Workspace::VecE etadd = fw.llt.solve(fw.u_eta - fw.Y.transpose() * a);
  for (int j = 0; j < f.size(); ++j) qdd[f.eta0 + j] = etadd[j];
  const Vec6 aT = tip_transform(fw) * a + fw.Phi * etadd;
  fw.tip.aw = aT.head<3>() + fw.tip.cw;
  fw.tip.av = aT.tail<3>() + fw.tip.cv;
}

}   // namespace flexsim::spatial
