// The bodies' frames of the spatial chain relative to F_1, and from them the joints' points and
// the end effector (SPATIAL.md S6's joint_*_k and x_e, y_e, z_e): composed outward from F_1,
// C = C_p Rot(a, q) and D = D_p + C_p o for a revolute joint, D = D_p + C_p (o + q e_x) for a
// prismatic one, C = C_p and D = D_p + C_p o for a fixed one; after a flexible body its deflected
// tip (SPATIAL.md S3, the kernel's tip kinematics), D + C r(eta) with the attachment frame
// C R_z(theta_0) R_y(-theta_1) R_x(theta_2), is the next body's parent frame.  On a flexible
// platform the base body sliding by s hangs at the deflected axis instead of at s e_x:
// D = r(s, eta_p) = (s - c(s), v(s), w(s)), C = R_z(v'(s)) R_y(-w'(s)) (the platform kernel's point).
#include <Eigen/Geometry>

#include "flexible_body.hpp"
#include "flexsim/spatial/dynamics.hpp"

namespace flexsim::spatial {

Mat3 platform_attitude(const double* q) {
  return Eigen::AngleAxisd(q[3], Vec3::UnitZ()).toRotationMatrix() *
         Eigen::AngleAxisd(q[4], Vec3::UnitY()).toRotationMatrix() *
         Eigen::AngleAxisd(q[5], Vec3::UnitX()).toRotationMatrix();
}

void platform_frame(const Model& m, const double* q, double s, Vec3& r, Mat3& E) {
  const PlatformFlex& f = m.platform;
  constexpr int kMax = generated::kMaxSpatialPlatformModes + generated::kMaxSpatialPlatformModesW;
  double J[3 * kMax], dtheta[3 * kMax], J_s[3 * kMax], dtheta_s[3 * kMax], rate[kMax] = {};
  Vec3 rdd, theta, r_s, r_ss, theta_s, theta_ss;
  f.kernel->point(f.params, f.stiffening ? 1 : 0, s, q + f.eta0, rate, r.data(), J, rdd.data(), theta.data(), dtheta,
                  r_s.data(), r_ss.data(), J_s, theta_s.data(), theta_ss.data(), dtheta_s);
  E = Eigen::AngleAxisd(theta[0], Vec3::UnitZ()).toRotationMatrix() *
      Eigen::AngleAxisd(-theta[1], Vec3::UnitY()).toRotationMatrix();
}

void node_frames(const Model& m, const double* q, std::vector<Mat3>& C, std::vector<Vec3>& D, Vec3* end) {
  C.resize(m.nodes.size());
  D.resize(m.nodes.size());
  Mat3 Cp = Mat3::Identity();   // relative to F_1: the root's own position and attitude left out
  Vec3 Dp = Vec3::Zero();
  for (std::size_t i = 0; i < m.nodes.size(); ++i) {
    const Node& b = m.nodes[i];
    const Vec3 o = b.type == Node::Prismatic ? Vec3(b.offset + q[b.coord] * Vec3::UnitX()) : b.offset;
    if (i == 0 && m.free_root && m.platform.kernel) {   // the base on the deflected platform, at s
      platform_frame(m, q, q[b.coord], Dp, Cp);
    } else {
      Dp += Cp * o;
    }
    if (b.type == Node::Revolute) Cp = Cp * Eigen::AngleAxisd(q[b.coord], b.axis).toRotationMatrix();
    C[i] = Cp;
    D[i] = Dp;
    if (b.flex >= 0) {   // the children hang at the deflected tip
      Vec3 r;
      Mat3 E;
      flex_tip_frame(m.flex[b.flex], q, r, E);
      Dp += Cp * r;
      Cp = Cp * E;
    }
  }
  if (end) *end = Dp;
}

void joint_points(const Model& m, const double* q, std::vector<Vec3>& joints, Vec3& tip) {
  const std::size_t units = m.desc.units.size();
  joints.assign(units, Vec3::Zero());
  std::vector<Mat3> C;
  std::vector<Vec3> D;
  Vec3 end;
  node_frames(m, q, C, D, &end);
  std::size_t k = 0;
  for (std::size_t i = 0; i < m.nodes.size() && k < units; ++i) {
    if (m.nodes[i].coord == m.alpha(static_cast<int>(k))) joints[k++] = D[i];
  }
  // the last unit's tip: its deployable body's origin, a flexible body's deflected tip (the chain's
  // end frame, a payload's Fixed node there too), or x = L_s on its slewing body
  const int last = static_cast<int>(units) - 1;
  if (last < 0) {
    tip = Vec3::Zero();
    return;
  }
  if (m.unit_flex[last] >= 0) {
    tip = end;
  } else if (m.length(last) >= 0) {
    tip = D.back();
  } else {
    tip = D.back() + C.back() * Vec3(m.desc.units[last].slewing.L, 0, 0);
  }
}

}   // namespace flexsim::spatial
