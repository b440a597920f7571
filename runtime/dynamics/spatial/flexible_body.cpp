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
// M += Psi^T P Psi, b += Psi^T (p + P c) (the X X block by the rigid congruence); then with
// Yhat = M_{r,eta}, Mhat = M_{eta,eta}, u_eta = Q_eta - b_eta:
//   I^A = M_rr - Yhat Mhat^-1 Yhat^T,  p^A = b_r + Yhat Mhat^-1 u_eta,  eta'' = Mhat^-1 (u_eta - Yhat^T a).
// Each step has the body's size m at compile time (one instance per m of the catalogue).
#include "flexible_body.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>

namespace flexsim::spatial {

using FW = Workspace::FlexWork;
using Art = Workspace::Articulated;

Workspace::FlexWork::FlexWork(int m)
    : u(6 + m),
      J(3, m),
      dtheta(3, m),
      Phi(6, m),
      Y(6, m),
      Mhat(m, m),
      b(m),
      Z(m, 6),
      x(m),
      field(VecE::Zero(m)),
      lrow(6 + m) {}

namespace {

template <int R, int C>
using Map = Eigen::Map<Eigen::Matrix<double, R, C>>;

/// X = A^-1 B for a symmetric positive definite A (n x n, fixed: Eigen's LLT solves are generic
/// calls at these sizes) by its Cholesky factor, in place; false if A is not definite.
template <int NE, int C>
bool cholesky_solve(Eigen::Matrix<double, NE, NE>& A, Eigen::Matrix<double, NE, C>& B) {
  for (int j = 0; j < NE; ++j) {   // A = L L^T, L in the lower triangle
    double d = A(j, j);
    for (int k = 0; k < j; ++k) d -= A(j, k) * A(j, k);
    if (!(d > 0)) return false;   // also NaN
    A(j, j) = std::sqrt(d);
    for (int i = j + 1; i < NE; ++i) {
      double x = A(i, j);
      for (int k = 0; k < j; ++k) x -= A(i, k) * A(j, k);
      A(i, j) = x / A(j, j);
    }
  }
  for (int c = 0; c < C; ++c) {
    for (int i = 0; i < NE; ++i) {   // L y = b
      double x = B(i, c);
      for (int k = 0; k < i; ++k) x -= A(i, k) * B(k, c);
      B(i, c) = x / A(i, i);
    }
    for (int i = NE - 1; i >= 0; --i) {   // L^T x = y
      double x = B(i, c);
      for (int k = i + 1; k < NE; ++k) x -= A(k, i) * B(k, c);
      B(i, c) = x / A(i, i);
    }
  }
  return true;
}

/// The tip frame's axes E = R_z(theta_0) R_y(-theta_1) R_x(theta_2) in the body's, and G, whose
/// columns give its rate relative to the body: omega_rel = G theta' (body axes).
void tip_axes(const Vec3& theta, Mat3& G, Mat3& E) {
  const double c0 = std::cos(theta[0]), s0 = std::sin(theta[0]), c1 = std::cos(theta[1]), s1 = std::sin(theta[1]),
               c2 = std::cos(theta[2]), s2 = std::sin(theta[2]);
  G << 0, s0, c0 * c1, 0, -c0, s0 * c1, 1, 0, s1;
  E << c0 * c1, -s0 * c2 - c0 * s1 * s2, s0 * s2 - c0 * s1 * c2,   //
      s0 * c1, c0 * c2 - s0 * s1 * s2, -c0 * s2 - s0 * s1 * c2,   //
      s1, c1 * s2, c1 * c2;
}

/// The blocks of a body with NE modal coordinates.
template <int NE>
struct Blocks {
  static constexpr int N = 6 + NE;

  /// The tip's r, J = dr/dz, r'' (z', z'), theta, dtheta (and a telescopic body's theta'' (z', z'),
  /// its J(l) for pass 2: theta is not linear in l).
  static void tip(const Flex& f, FW& fw, const double* z, const double* zd, Vec3& r, Vec3& thetadd) {
    if (!f.tele) {
      f.kernel->tip(f.params, f.stiffening ? 1 : 0, z, zd, r.data(), fw.J.data(), fw.rdd.data(), fw.theta.data(),
                    fw.dtheta.data());
      thetadd.setZero();
      return;
    }
    const generated::SpatialTelescopicParams& p = f.tele_params;
    if (!(z[0] == fw.Jl_at)) {   // J(l) a function of l alone: kept while l is
      f.tele->integrals(p, z[0], fw.Jl.data(), fw.dJl.data());
      fw.Jl_at = z[0];
    }
    f.tele->tip(p, p.k_d, z, zd, r.data(), fw.J.data(), fw.rdd.data(), fw.theta.data(), fw.dtheta.data(),
                thetadd.data());   // x = l is the deployable's material (the payload's flag)
  }

  static void velocity(const Flex& f, FW& fw, const Workspace::NodeWork& body, const double* q, const double* qd) {
    const double* zd = qd + f.z0;
    Vec3 r, thetadd;
    tip(f, fw, q + f.z0, zd, r, thetadd);
    const Eigen::Map<const Eigen::Matrix<double, NE, 1>> rate(zd);
    fw.u.head<3>() = body.w;
    fw.u.segment<3>(3) = body.v;
    Map<NE, 1>(fw.u.data() + 6) = rate;
    Mat3 G, E;
    tip_axes(fw.theta, G, E);
    const Mat3 Et = E.transpose();
    fw.tip.E = Et;
    fw.tip.r = r;
    const Map<3, NE> J(fw.J.data()), dtheta(fw.dtheta.data());
    Map<6, NE> Phi(fw.Phi.data());
    Phi.template topRows<3>() = Et * G * dtheta;
    Phi.template bottomRows<3>() = Et * J;
    const Vec3 th = dtheta * rate, rd = J * rate;   // theta', r'
    const Vec3 g1 = G.col(1) * th[1];
    const Vec3 rel = Et * (G * th);   // omega_rel in tip axes
    const Vec3 wt = Et * body.w;
    fw.tip.w = wt + rel;
    fw.tip.v = Et * (body.v + body.w.cross(r) + rd);
    // (G theta')' at z'' = 0: G' theta' + G theta''(z', z')
    const Vec3 Gd = Vec3(-g1.y(), g1.x(), 0) * th[0] + (Vec3::UnitZ() * th[0] + g1).cross(G.col(2) * th[2]);
    fw.tip.cw = Et * (f.tele ? Vec3(Gd + G * thetadd) : Gd) - rel.cross(wt);
    fw.tip.cv = Et * (body.w.cross(rd) + fw.rdd) - rel.cross(fw.tip.v);
  }

  static void coupling(FW& fw, Art& tip) {
    const Vec3 &cw = fw.tip.cw, &cv = fw.tip.cv;
    tip.pw += tip.A * cw + tip.B * cv;   // p + P c
    tip.pv += tip.B.transpose() * cw + tip.M * cv;
    const Map<6, NE> Phi(fw.Phi.data());
    Eigen::Matrix<double, 6, NE> PPhi;
    PPhi.template topRows<3>() = tip.A * Phi.template topRows<3>() + tip.B * Phi.template bottomRows<3>();
    PPhi.template bottomRows<3>() =
        tip.B.transpose() * Phi.template topRows<3>() + tip.M * Phi.template bottomRows<3>();
    Map<6, NE> Y(fw.Y.data());
    const Mat3 E = fw.tip.E.transpose();
    for (int j = 0; j < NE; ++j) {   // X^T (n, f) = (E n + r x E f, E f)
      const Vec3 fv = E * PPhi.col(j).template tail<3>();
      Y.col(j) << E * PPhi.col(j).template head<3>() + fw.tip.r.cross(fv), fv;
    }
    Map<NE, NE>(fw.Mhat.data()) = Phi.transpose() * PPhi;
    Eigen::Matrix<double, 6, 1> p;
    p << tip.pw, tip.pv;
    Map<NE, 1>(fw.b.data()) = Phi.transpose() * p;
  }

  /// The kernel's M(z), bias b (with the foreshortening's when stiffened) and the elastic forces
  /// -dV_e/dz: -K eta, and on a telescopic body's l -eta^T dK eta / 2 (K(l) full within a family).
  static void body_terms(const Flex& f, const FW& fw, const double* z, Eigen::Matrix<double, N, N>& M,
                         Eigen::Matrix<double, N, 1>& b, Eigen::Matrix<double, NE, 1>& elastic) {
    if (!f.tele) {
      f.kernel->mass(f.params, z, M.data());
      f.kernel->bias(f.params, z, fw.u.data(), b.data());
      if (f.stiffening) {
        f.kernel->stiffening_mass(f.params, z, M.data());
        f.kernel->stiffening_bias(f.params, z, fw.u.data(), b.data());
      }
      double K[NE];
      f.kernel->stiffness(f.params, K);
      for (int j = 0; j < NE; ++j) elastic[j] = -K[j] * z[j];
      return;
    }
    constexpr int ME = NE - 1;   // eta's
    const generated::SpatialTelescopicParams& p = f.tele_params;
    const double *J = fw.Jl.data(), *dJ = fw.dJl.data();
    f.tele->mass(p, z, J, M.data());
    f.tele->bias(p, z, J, dJ, fw.u.data(), b.data());
    if (f.stiffening) {
      f.tele->stiffening_mass(p, z, J, M.data());
      f.tele->stiffening_bias(p, z, J, dJ, fw.u.data(), b.data());
    }
    Eigen::Matrix<double, ME, ME> K, dK;
    f.tele->stiffness(p, z, J, dJ, K.data(), dK.data());
    const Eigen::Map<const Eigen::Matrix<double, ME, 1>> eta(z + 1);
    elastic[0] = -0.5 * eta.dot(dK * eta);
    elastic.template tail<ME>() = -K * eta;
  }

  static void articulated(const Model& m, const Flex& f, FW& fw, const double* q, const double* qd, const double* Q,
                          const double* qdd_spec, bool with_tip, Art& a) {
    const double* z = q + f.z0;
    Eigen::Matrix<double, N, N> M = Eigen::Matrix<double, N, N>::Zero();
    Eigen::Matrix<double, N, 1> b = Eigen::Matrix<double, N, 1>::Zero();
    Eigen::Matrix<double, NE, 1> u_eta;   // u_z: Q_z - dV_e/dz - c z' - b_z (- Phi^T p below)
    body_terms(f, fw, z, M, b, u_eta);
    a.A += M.template topLeftCorner<3, 3>();
    a.B += M.template block<3, 3>(0, 3);
    a.M += M.template block<3, 3>(3, 3);
    a.pw += b.template head<3>();
    a.pv += b.template segment<3>(3);
    Eigen::Matrix<double, 6, NE> Y = M.template topRightCorner<6, NE>();
    Eigen::Matrix<double, NE, NE> Mhat = M.template bottomRightCorner<NE, NE>();
    const int first = f.tele ? 1 : 0;   // l has no damper
    for (int j = 0; j < NE; ++j) {
      const int i = f.z0 + j;
      u_eta[j] += (Q ? Q[i] : 0) + (m.orbit ? fw.field[j] : 0) - b[6 + j];
      if (j >= first) u_eta[j] -= f.damping[j - first] * qd[i];
    }
    if (with_tip) {
      Y += Map<6, NE>(fw.Y.data());
      Mhat += Map<NE, NE>(fw.Mhat.data());
      u_eta -= Map<NE, 1>(fw.b.data());
    }
    Eigen::Matrix<double, NE, 7> ZX;   // Mhat^-1 [Yhat^T, u_eta]
    ZX << Y.transpose(), u_eta;
    const int spec = f.tele ? m.slot[f.z0] : -1;
    if (spec >= 0) {   // l specified: its column l'' to the right-hand side, its row kept for Lambda_l
      const double ldd = qdd_spec ? qdd_spec[spec] : 0;
      fw.lrow << Y.col(0), Mhat.col(0);
      fw.ul = u_eta[0];
      ZX.col(6) -= Mhat.col(0) * ldd;
      ZX.row(0).setZero();
      ZX(0, 6) = ldd;   // the row l'' = given: Mhat's l row and column e_0
      Mhat.row(0).setZero();
      Mhat.col(0).setZero();
      Mhat(0, 0) = 1;
    }
    if (!cholesky_solve(Mhat, ZX))
      not_definite(m, "the modal mass of " + m.coords[f.eta0].name + " and its unit's", f.node);
    Map<NE, 6> Z(fw.Z.data());
    Map<NE, 1> x(fw.x.data());
    Z = ZX.template leftCols<6>();
    x = ZX.col(6);
    const Eigen::Matrix<double, 6, 6> YZ = Y * Z;
    const Eigen::Matrix<double, 6, 1> Yx = Y * x;   // with l specified: Y_l l'' + Y_eta x_eta
    a.A -= YZ.template topLeftCorner<3, 3>();
    a.B -= YZ.template topRightCorner<3, 3>();
    a.M -= YZ.template bottomRightCorner<3, 3>();
    a.pw += Yx.template head<3>();
    a.pv += Yx.template tail<3>();
  }

  static void acceleration(const Model& m, const Flex& f, FW& fw, const Vec3& aw, const Vec3& av, double* qdd,
                           double* lambda) {
    Eigen::Matrix<double, 6, 1> a;
    a << aw, av;
    const Eigen::Matrix<double, NE, 1> etadd = Map<NE, 1>(fw.x.data()) - Map<NE, 6>(fw.Z.data()) * a;
    Map<NE, 1>(qdd + f.z0) = etadd;
    const int spec = f.tele ? m.slot[f.z0] : -1;
    if (spec >= 0 && lambda) {   // Lambda_l: the l row's residual Yhat_l^T a + Mhat_l z'' - u_l
      const Map<6 + NE, 1> row(fw.lrow.data());
      lambda[spec] = row.template head<6>().dot(a) + row.template tail<NE>().dot(etadd) - fw.ul;
    }
    const Map<6, NE> Phi(fw.Phi.data());
    const Eigen::Matrix<double, 6, 1> pe = Phi * etadd;
    fw.tip.aw = fw.tip.E * aw + pe.template head<3>() + fw.tip.cw;
    fw.tip.av = fw.tip.E * (av - fw.tip.r.cross(aw)) + pe.template tail<3>() + fw.tip.cv;
  }
};

/// Calls F<NE>::run(args...) for the body's NE = f.size().
template <template <int> class F, class... Args>
void dispatch(int ne, Args&&... args) {
  static_assert(Workspace::kMaxEta == 9, "one case per size");
  switch (ne) {
    case 1:
      return F<1>::run(args...);
    case 2:
      return F<2>::run(args...);
    case 3:
      return F<3>::run(args...);
    case 4:
      return F<4>::run(args...);
    case 5:
      return F<5>::run(args...);
    case 6:
      return F<6>::run(args...);
    case 7:
      return F<7>::run(args...);
    case 8:
      return F<8>::run(args...);
    default:
      return F<9>::run(args...);
  }
}

template <int NE>
struct Velocity {
  template <class... A>
  static void run(A&&... a) {
    Blocks<NE>::velocity(a...);
  }
};
template <int NE>
struct Coupling {
  template <class... A>
  static void run(A&&... a) {
    Blocks<NE>::coupling(a...);
  }
};
template <int NE>
struct Articulated {
  template <class... A>
  static void run(A&&... a) {
    Blocks<NE>::articulated(a...);
  }
};
template <int NE>
struct Acceleration {
  template <class... A>
  static void run(A&&... a) {
    Blocks<NE>::acceleration(a...);
  }
};

}   // namespace

Vec3 flex_tip_frame(const Flex& f, const double* q, Vec3& r, Mat3& E) {
  double J[3 * Workspace::kMaxEta], dtheta[3 * Workspace::kMaxEta], rate[Workspace::kMaxEta] = {};
  Vec3 rdd, theta, thetadd;
  if (f.tele)
    f.tele->tip(f.tele_params, f.tele_params.k_d, q + f.z0, rate, r.data(), J, rdd.data(), theta.data(), dtheta,
                thetadd.data());
  else
    f.kernel->tip(f.params, f.stiffening ? 1 : 0, q + f.eta0, rate, r.data(), J, rdd.data(), theta.data(), dtheta);
  Mat3 G;
  tip_axes(theta, G, E);
  return theta;
}

void flex_velocity(const Flex& f, FW& fw, const Workspace::NodeWork& body, const double* q, const double* qd) {
  dispatch<Velocity>(f.nz(), f, fw, body, q, qd);
}

void flex_coupling(const Flex& f, FW& fw, Art& tip) { dispatch<Coupling>(f.nz(), fw, tip); }

void flex_articulated(const Model& m, const Flex& f, FW& fw, const double* q, const double* qd, const double* Q,
                      const double* qdd_spec, bool with_tip, Art& a) {
  dispatch<Articulated>(f.nz(), m, f, fw, q, qd, Q, qdd_spec, with_tip, a);
}

void flex_acceleration(const Model& m, const Flex& f, FW& fw, const Vec3& aw, const Vec3& av, double* qdd,
                       double* lambda) {
  dispatch<Acceleration>(f.nz(), m, f, fw, aw, av, qdd, lambda);
}

}   // namespace flexsim::spatial
