// The joints' points and the end effector of the spatial chain (SPATIAL.md S6's joint_*_k and
// x_e, y_e, z_e): the bodies' frames composed outward from F_1, C = C_p Rot(a, q) and
// D = D_p + C_p o for a revolute joint, D = D_p + C_p (o + q e_x) for a prismatic one; after a
// flexible body its deflected tip (SPATIAL.md S3, the kernel's tip kinematics), D_p + C_p r(eta)
// with the attachment frame C_p R_z(theta_0) R_y(-theta_1) R_x(theta_2), is the children's parent.
#include <Eigen/Geometry>

#include "flexible_body.hpp"
#include "flexsim/spatial/dynamics.hpp"

namespace flexsim::spatial {

void joint_points(const Model& m, const double* q, std::vector<Vec3>& joints, Vec3& tip) {
  const std::size_t units = m.desc.units.size();
  joints.assign(units, Vec3::Zero());
  Mat3 C = Mat3::Identity();   // relative to F_1: the root's own position and attitude left out
  Vec3 D = Vec3::Zero();
  std::size_t k = 0;
  bool at_tip = false;   // D, C the last flexible body's tip frame
  for (const Node& b : m.nodes) {
    const Vec3 o = b.type == Node::Prismatic ? Vec3(b.offset + q[b.coord] * Vec3::UnitX()) : b.offset;
    D += C * o;
    if (b.type == Node::Revolute) C = C * Eigen::AngleAxisd(q[b.coord], b.axis).toRotationMatrix();
    if (k < units && b.coord == m.alpha(static_cast<int>(k))) joints[k++] = D;
    at_tip = b.flex >= 0 || (at_tip && b.type == Node::Fixed);
    if (b.flex >= 0) {
      Vec3 r;
      Mat3 E;
      flex_tip_frame(m.flex[b.flex], q, r, E);
      D += C * r;
      C = C * E;
    }
  }
  // the last unit's tip: its deployable body's origin, a flexible body's tip, or x = L_s on its slewing body
  const int last = static_cast<int>(units) - 1;
  tip = last < 0 || m.length(last) >= 0 || at_tip ? D : Vec3(D + C * Vec3(m.desc.units[last].slewing.L, 0, 0));
}

}   // namespace flexsim::spatial
