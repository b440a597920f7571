// The articulated-body recursion of the spatial chain (Featherstone's hybrid dynamics), O(N):
// spatial vectors in each body's own coordinates, motion (omega, v) with v the velocity of the
// body point at the origin, force (n, f) with n the moment about the origin.
//
//   pass 1 (out):  v_i = X_i v_p + S_i q'_i,   c_i = v_i x S_i q'_i,   p_i = v_i x* I_i v_i
//   pass 2 (in):   U = I^A S,  D = S^T U,  u = Q_i - S^T p^A
//                  free:      I^a = I^A - U U^T / D,   p^a = p^A + I^a c + U u / D
//                  specified: I^a = I^A,               p^a = p^A + I^A (c + S q''_i)
//                  I^A_p += X^T I^a X,   p^A_p += X^T p^a
//   orbit:         the Earth's pull (n, f) on every body (field.cpp) as p_i -= (n, f), a deployable's Q_l with Q_i
//   root:          ground: a_0 = (0, -g);  free, orbit: S_0^T (I^A_0 (S_0 q''_0 + c_0) + p^A_0) = Q_0 + Lambda_0
//   pass 3 (out):  a' = X a_p + c;  free: q''_i = (u - U^T a') / D;  a = a' + S q''_i
//                  specified: Lambda_i = S^T (I^A a + p^A) - Q_i
// X = [[E, 0], [-E [r]x, E]] is applied by its 3 x 3 blocks; S is the axis (revolute) or e_x
// (prismatic); the articulated inertia [[A, B], [B^T, M]] is carried as three 3 x 3 blocks.
// A flexible body (flexible_body.cpp) works on (6 + m) blocks: its modal coordinates are
// eliminated before its joint, and its children hang from its tip frame, which moves with eta.
// A fixed body (a payload's rotary inertia at a flexible tip) has no coordinate: X a_p, no joint.
// A flexible platform (platform_body.cpp) is a root of 6 + m_p speeds: the base hangs at its point
// s, and the chain's articulated inertia at the base joins the platform's equations with s.
#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <string>

#include "flexsim/cos_sin.hpp"
#include "flexible_body.hpp"
#include "flexsim/spatial/dynamics.hpp"
#include "platform_body.hpp"

namespace flexsim::spatial {

namespace {

using W = Workspace::NodeWork;
using Art = Workspace::Articulated;

// The plane turns inlined into the passes: GCC at -O2 keeps them calls (a switch on the axis
// each), which cost some 10 % of a call on the z-y chain.
#define FLEXSIM_ALWAYS_INLINE [[gnu::always_inline]] inline

Mat3 skew(const Vec3& r) {
  Mat3 R;
  R << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
  return R;
}

/// Rot(a, q)^T (Rodrigues) from c = cos q, s = sin q: parent to own coordinates.
Mat3 rotation_transposed(const Vec3& a, double c, double s) {
  Mat3 E = (1 - c) * a * a.transpose();
  E.diagonal().array() += c;
  E += s * skew(-a);
  return E;
}

/// A rigid body's inertia as the articulated one's start, and its bias force v x* I v.
void start_body(Art& a, const W& w, double mass, const Vec3& h, const Mat3& I) {
  a.A = I;
  a.B = skew(h);
  a.M = Mat3::Identity() * mass;
  const Vec3 n = I * w.w + h.cross(w.v), f = mass * w.v - h.cross(w.w);
  a.pw = w.w.cross(n) + w.v.cross(f);
  a.pv = w.w.cross(f);
}

/// R X R^T for R = Rot(e_I, q) (= E^T), by the rows and columns of the (J, K) plane.
template <int I>
void rotate_plane(double c, double s, Mat3& X) {
  constexpr int J = (I + 1) % 3, K = (I + 2) % 3;
  for (int col = 0; col < 3; ++col) {
    const double xj = X(J, col), xk = X(K, col);
    X(J, col) = c * xj - s * xk;
    X(K, col) = s * xj + c * xk;
  }
  for (int row = 0; row < 3; ++row) {
    const double xj = X(row, J), xk = X(row, K);
    X(row, J) = c * xj - s * xk;
    X(row, K) = s * xj + c * xk;
  }
}

/// y = Rot(e_I, q)^T x (sign 1: parent to own coordinates, E x) or Rot(e_I, q) x (sign -1: E^T x).
template <int I>
Vec3 turn_plane(double c, double s, const Vec3& x) {
  constexpr int J = (I + 1) % 3, K = (I + 2) % 3;
  Vec3 y;
  y[I] = x[I];
  y[J] = c * x[J] + s * x[K];
  y[K] = c * x[K] - s * x[J];
  return y;
}

FLEXSIM_ALWAYS_INLINE Vec3 turn(const Node& b, double c, double s, const Mat3& E, const Vec3& x, bool inverse) {
  if (b.type != Node::Revolute) return x;
  switch (b.axis_index) {
    case 0:
      return turn_plane<0>(c, inverse ? -s : s, x);
    case 1:
      return turn_plane<1>(c, inverse ? -s : s, x);
    case 2:
      return turn_plane<2>(c, inverse ? -s : s, x);
    default:
      return inverse ? Vec3(E.transpose() * x) : Vec3(E * x);
  }
}

/// E x (parent to own coordinates) and E^T x: a joint about e_i turns the (j, k) plane only.
FLEXSIM_ALWAYS_INLINE Vec3 to_child(const Node& b, const W& w, const Vec3& x) {
  return turn(b, w.cs, w.sn, w.E, x, false);
}
FLEXSIM_ALWAYS_INLINE Vec3 to_parent(const Node& b, const W& w, const Vec3& x) {
  return turn(b, w.cs, w.sn, w.E, x, true);
}

FLEXSIM_ALWAYS_INLINE void rotate_about(int i, double c, double s, Mat3& X) {
  switch (i) {
    case 0:
      rotate_plane<0>(c, s, X);
      break;
    case 1:
      rotate_plane<1>(c, s, X);
      break;
    default:
      rotate_plane<2>(c, s, X);
      break;
  }
}

/// Parent += X^T child: the congruence of the articulated inertia and the bias force,
///   [[A, B], [B^T, M]] -> E^T (.) E by blocks, then with R = [r]x:
///   A + R B^T - B R - R M R,   B + R M,   M;   (n, f) -> (E^T n + r x E^T f, E^T f).
void add_to_parent(const Node& b, const W& c, Art& ca, Art& p) {   // ca: turned in place, then dead
  Mat3 &A = ca.A, &B = ca.B, &M = ca.M;
  if (b.type != Node::Revolute) {
  } else if (b.axis_index >= 0) {   // E^T = Rot(e_i, q)
    rotate_about(b.axis_index, c.cs, c.sn, A);
    rotate_about(b.axis_index, c.cs, c.sn, B);
    rotate_about(b.axis_index, c.cs, c.sn, M);
  } else {
    A = c.E.transpose() * A * c.E;
    B = c.E.transpose() * B * c.E;
    M = c.E.transpose() * M * c.E;
  }
  const Vec3& r = c.r;
  Mat3 BR, RM, RMR;   // B [r]x by rows (b^T [r]x = (b x r)^T), [r]x M by columns
  for (int i = 0; i < 3; ++i) {
    BR.row(i) = Vec3(B.row(i)).cross(r);
    RM.col(i) = r.cross(Vec3(M.col(i)));
  }
  for (int i = 0; i < 3; ++i) RMR.row(i) = Vec3(RM.row(i)).cross(r);
  p.A += A - BR - BR.transpose() - RMR;   // R B^T = -(B R)^T
  p.B += B + RM;
  p.M += M;
  const Vec3 fw = to_parent(b, c, ca.pw), fv = to_parent(b, c, ca.pv);
  p.pw += fw + r.cross(fv);
  p.pv += fv;
}

/// A flexible body's tip frame as a joint of another axis: its X by NodeWork's E and r.
const Node kTipJoint = [] {
  Node n;
  n.axis_index = -1;
  return n;
}();

/// The platform's body velocity from the coordinates' rates: omega_1 = E_b (p', r', y')
/// (C_1 = R_z(p) R_y(r) R_x(y), own coordinates), v = C_1^T D_1' = G (q'_0, q'_1, q'_2); and
/// c_0 = S_0' q'_0.  Orbit: D_1' = [e_r, r e_theta, e_z] (r', theta', z'), its rate's product
/// term 2 r' theta' e_theta - r theta'^2 e_r.
void root_velocity(const Model& m, Workspace& ws, const double* q, const double* qd) {
  const double cr = std::cos(q[4]), sr = std::sin(q[4]), cy = std::cos(q[5]), sy = std::sin(q[5]);
  const double pd = qd[3], rd = qd[4], yd = qd[5];
  Mat3& Eb = ws.root_Eb;   // columns R_x(y)^T R_y(r)^T e_z, R_x(y)^T e_y, e_x
  Eb << -sr, 0, 1, sy * cr, cy, 0, cy * cr, -sy, 0;
  ws.root_C = platform_attitude(q);
  W& w = ws.root;
  Vec3 cD = Vec3::Zero();
  if (m.orbit) {
    const double ct = std::cos(q[1]), st = std::sin(q[1]);
    Mat3 JD;
    JD << ct, -q[0] * st, 0, st, q[0] * ct, 0, 0, 0, 1;
    ws.root_G = ws.root_C.transpose() * JD;
    cD = Vec3(-st, ct, 0) * (2 * qd[0] * qd[1]) - Vec3(ct, st, 0) * (q[0] * qd[1] * qd[1]);
    ws.root_field.d = ws.root_C.transpose() * Vec3(q[0] * ct, q[0] * st, q[2]);
  } else {
    ws.root_G = ws.root_C.transpose();
  }
  w.w = Eb * Vec3(pd, rd, yd);
  // E_b' (p', r', y') and (C^T)' D' = -omega x v
  w.cw =
      Vec3(-cr * rd, cy * cr * yd - sy * sr * rd, -sy * cr * yd - cy * sr * rd) * pd + Vec3(0, -sy * yd, -cy * yd) * rd;
  if (m.orbit) {
    // in the inertial frame moving with D_1' at this instant (the same accelerations): v_1 = 0,
    // c_0 = C^T cD.  With the orbital 7.6 km/s in v, p = v x* I v keeps m v x v, which rounds
    // to eps m |v|^2 ~ 1e-8 m against the tidal forces' 1e-6 m.
    w.v.setZero();
    w.cv = ws.root_C.transpose() * cD;
  } else {
    w.v = ws.root_G * Vec3(qd[0], qd[1], qd[2]);
    w.cv = -w.w.cross(w.v);
  }
}

}   // namespace

/// A free coordinate with no inertia left to move it (D_i <= 0: a body turning about an axis it
/// has no inertia about, as a line mass about its own), or a non-finite state; with a stiffened
/// member at or outboard of `from_node` (-1: the root, the platform too) also the truncated
/// foreshortening's limit (docs/spatial.md, "A limit"): M(eta) indefinite at deflections beyond
/// the small-slope range, which no integrator or step passes.  Those members are named, as the
/// planar model names its stiffened bodies (throw_mass_block_error).
[[noreturn]] void not_definite(const Model& m, const std::string& what, int from_node) {
  std::string stiffened;
  if (from_node < 0 && m.platform.kernel && m.platform.stiffening) stiffened = "the platform";
  for (const Flex& f : m.flex)
    if (f.stiffening && f.node >= from_node)
      stiffened += (stiffened.empty() ? "" : ", ") + std::string("unit ") + std::to_string(f.unit + 1);
  throw std::runtime_error(
      "spatial forward dynamics: " + what + " is not positive definite (" +
      (stiffened.empty() ? std::string()
                         : "a stiffened member (" + stiffened +
                               ") deflected beyond the reach of its second-order foreshortening, whose mass "
                               "matrix is then indefinite: docs/spatial.md, \"A limit\"; no integrator passes it: run "
                               "that member with stiffening: false, or end the run before; ") +
      "no inertia about the axis, or a non-finite state)");
}

namespace {

/// The platform's six equations S_0^T (I^A (S_0 q''_0 + c_0) + p^A) = Q_0 + Lambda_0, with
/// S_0 = [[0, E_b], [G, 0]] (rows omega, v; columns D_1's coordinates, angles), the specified ones given.
void root_acceleration(const Model& m, Workspace& ws, const double* Q, const double* qdd_spec, double* qdd,
                       double* lambda) {
  const W& w = ws.root;
  const Art& ra = ws.root_body;
  const Mat3 &G = ws.root_G, &Eb = ws.root_Eb;
  Eigen::Matrix<double, 6, 6> K;
  K.topLeftCorner<3, 3>() = G.transpose() * ra.M * G;
  K.topRightCorner<3, 3>() = G.transpose() * ra.B.transpose() * Eb;
  K.bottomLeftCorner<3, 3>() = K.topRightCorner<3, 3>().transpose();
  K.bottomRightCorner<3, 3>() = Eb.transpose() * ra.A * Eb;
  const Vec3 fw = ra.A * w.cw + ra.B * w.cv + ra.pw, fv = ra.B.transpose() * w.cw + ra.M * w.cv + ra.pv;
  RootVector rhs(6), x;
  rhs << G.transpose() * fv, Eb.transpose() * fw;
  for (int j = 0; j < 6; ++j) rhs[j] = (Q ? Q[j] : 0) - rhs[j];
  static constexpr int idx[6] = {0, 1, 2, 3, 4, 5};
  if (!root_solve(m, RootMatrix(K), rhs, idx, qdd_spec, qdd, lambda, x))
    not_definite(m, "the articulated inertia of the platform's free coordinates", -1);
  ws.root.aw = Eb * x.segment<3>(3) + w.cw;
  ws.root.av = G * x.head<3>() + w.cv;
}

void pass_out(const Model& m, Workspace& ws, const double* q, const double* qd) {
  const int N = static_cast<int>(m.nodes.size());
  for (int i = 0; i < N; ++i) ws.angle[i] = m.nodes[i].coord >= 0 ? q[m.nodes[i].coord] : 0;   // l: unused
  cos_sin(N, ws.angle.data(), ws.cosine.data(), ws.sine.data());
  const W* parent = m.free_root ? &ws.root : nullptr;
  for (std::size_t i = 0; i < m.nodes.size(); ++i) {
    const Node& b = m.nodes[i];
    W& w = ws.nodes[i];
    const double qi = b.coord >= 0 ? q[b.coord] : 0, vi = b.coord >= 0 ? qd[b.coord] : 0;
    const Vec3 wp = parent ? parent->w : Vec3::Zero(), vp = parent ? parent->v : Vec3::Zero();
    const bool on_platform = i == 0 && m.platform.kernel;   // the base at the platform's point s
    if (on_platform) {
      platform_base_velocity(m, ws, q, qd);
    } else if (b.type == Node::Revolute) {
      w.cs = ws.cosine[i];
      w.sn = ws.sine[i];
      if (b.axis_index < 0) w.E = rotation_transposed(b.axis, w.cs, w.sn);
      w.r = b.offset;
      w.w = to_child(b, w, wp) + b.axis * vi;
      w.v = to_child(b, w, vp - w.r.cross(wp));
      w.cw = w.w.cross(b.axis) * vi;
      w.cv = w.v.cross(b.axis) * vi;
    } else {   // prismatic along e_x, or fixed (qi = vi = 0)
      w.r = b.offset + Vec3::UnitX() * qi;
      w.w = wp;
      w.v = vp - w.r.cross(wp) + Vec3::UnitX() * vi;
      w.cw.setZero();
      w.cv = w.w.cross(Vec3::UnitX()) * vi;
    }
    if (m.orbit) {   // a flexible parent's child hangs from its tip frame: d_T = E_T (d + r_T)
      Vec3 d = i ? ws.field[i - 1].d : ws.root_field.d;
      if (i && m.nodes[i - 1].flex >= 0) {
        const W& t = ws.flex[m.nodes[i - 1].flex].tip;
        d = t.E * (d + t.r);
      }
      ws.field[i].d = on_platform ? Vec3(w.E * (d + w.r)) : to_child(b, w, d + w.r);
    }
    parent = &w;
    if (b.flex >= 0) {   // the children hang from the tip frame
      flex_velocity(m.flex[b.flex], ws.flex[b.flex], w, q, qd);
      parent = &ws.flex[b.flex].tip;
    }
  }
}

/// The inward pass: each body's articulated inertia, its own plus the child's turned into its
/// frame (a chain: the child's is passed in two alternating buffers, never stored).
void pass_in(const Model& m, Workspace& ws, const double* q, const double* qd, const double* Q,
             const double* qdd_spec) {
  Art buf[2];
  Art* child = nullptr;
  for (int i = static_cast<int>(m.nodes.size()) - 1; i >= 0; --i) {
    const Node& b = m.nodes[i];
    W& w = ws.nodes[i];
    Art& a = buf[i & 1];
    start_body(a, w, b.mass, b.h, b.I);
    if (m.orbit) {   // the Earth's pull, an external force: p = v x* I v - f_ext
      a.pw -= ws.field[i].n;
      a.pv -= ws.field[i].f;
    }
    if (b.flex >= 0) {   // the children at the tip, by [X, Phi]; then the modal coordinates eliminated
      const Flex& f = m.flex[b.flex];
      Workspace::FlexWork& fw = ws.flex[b.flex];
      if (child) {
        Art tip{Mat3::Zero(), Mat3::Zero(), Mat3::Zero(), Vec3::Zero(), Vec3::Zero()};
        add_to_parent(m.nodes[i + 1], ws.nodes[i + 1], *child, tip);
        flex_coupling(f, fw, tip);
        add_to_parent(kTipJoint, fw.tip, tip, a);
      }
      flex_articulated(m, f, fw, q, qd, Q, qdd_spec, child != nullptr, a);
    } else if (child) {
      add_to_parent(m.nodes[i + 1], ws.nodes[i + 1], *child, a);
    }
    child = &a;
    if (b.type == Node::Fixed) continue;
    if (i == 0 && m.platform.kernel) {   // s is the platform's (platform_root_acceleration)
      ws.platform.base = a;
      return;
    }
    double force = (Q ? Q[b.coord] : 0) - b.K * q[b.coord] - b.c * qd[b.coord] + (m.orbit ? ws.field[i].Q : 0);
    if (b.type == Node::Revolute) {
      w.Uw = a.A * b.axis;
      w.Uv = a.B.transpose() * b.axis;
      w.D = b.axis.dot(w.Uw);
      w.u = force - b.axis.dot(a.pw);
    } else {
      w.Uw = a.B.col(0);
      w.Uv = a.M.col(0);
      w.D = w.Uv.x();
      w.u = force - a.pv.x();
    }
    const int s = m.slot[b.coord];
    Vec3 xw = w.cw, xv = w.cv;   // c, or c + S q''_s
    if (s >= 0) {
      const double acc = qdd_spec ? qdd_spec[s] : 0;
      if (b.type == Node::Revolute)
        xw += b.axis * acc;
      else
        xv.x() += acc;
    } else {
      if (!(w.D > 0)) not_definite(m, "the articulated inertia of " + m.coords[b.coord].name, i);   // also NaN
      const double iD = 1 / w.D;
      const Vec3 Yw = iD * w.Uw, Yv = iD * w.Uv;   // I^a = I^A - U U^T / D
      for (int c = 0; c < 3; ++c) {
        for (int r = 0; r < 3; ++r) {
          a.A(r, c) -= Yw[r] * w.Uw[c];
          a.B(r, c) -= Yw[r] * w.Uv[c];
          a.M(r, c) -= Yv[r] * w.Uv[c];
        }
      }
      a.pw += w.u * Yw;
      a.pv += w.u * Yv;
    }
    a.pw += a.A * xw + a.B * xv;
    a.pv += a.B.transpose() * xw + a.M * xv;
    if (s >= 0) w.sp = b.type == Node::Revolute ? b.axis.dot(a.pw) : a.pv.x();
  }
  if (m.free_root) {
    start_body(ws.root_body, ws.root, m.root_mass, Vec3::Zero(), m.root_I);
    if (m.orbit) {
      ws.root_body.pw -= ws.root_field.n;
      ws.root_body.pv -= ws.root_field.f;
    }
    if (child) add_to_parent(m.nodes[0], ws.nodes[0], *child, ws.root_body);
  }
}

}   // namespace

void forward_dynamics(const Model& m, Workspace& ws, const double* q, const double* qd, const double* Q,
                      const double* qdd_spec, double* qdd, double* lambda) {
  if (m.free_root) root_velocity(m, ws, q, qd);
  if (m.platform.kernel && m.nodes.empty()) platform_base_velocity(m, ws, q, qd);   // else in pass 1
  pass_out(m, ws, q, qd);
  if (m.orbit) earth_field(m, ws, q);
  pass_in(m, ws, q, qd, Q, qdd_spec);
  Vec3 aw = Vec3::Zero(), av = -m.gravity;   // ground: the field as the root's acceleration
  if (m.platform.kernel) {
    if (!platform_root_acceleration(m, ws, q, qd, Q, qdd_spec, qdd, lambda))
      not_definite(m, "the articulated inertia of the platform's free coordinates", -1);
  } else if (m.free_root) {
    root_acceleration(m, ws, Q, qdd_spec, qdd, lambda);
    aw = ws.root.aw;
    av = ws.root.av;
  }
  for (std::size_t i = 0; i < m.nodes.size(); ++i) {
    const Node& b = m.nodes[i];
    W& w = ws.nodes[i];
    if (i == 0 && m.platform.kernel) {   // the base's acceleration and s'' are the root's
      aw = w.aw;
      av = w.av;
      continue;
    }
    // a' = X a_p + c
    Vec3 xw = to_child(b, w, aw), xv = to_child(b, w, av - w.r.cross(aw));
    if (b.type == Node::Fixed) {
      w.aw = aw = xw;
      w.av = av = xv;
      continue;
    }
    const int s = m.slot[b.coord];
    const bool rev = b.type == Node::Revolute;
    double a;   // the coordinate's acceleration
    if (s < 0) {   // free: from a' (p^a already holds I^a c)
      a = (w.u - w.Uw.dot(xw + w.cw) - w.Uv.dot(xv + w.cv)) / w.D;
    } else {   // specified; Lambda = U^T X a_p + S^T p^a - Q_i   (p^a = p^A + I^A (c + S q''_s))
      a = qdd_spec ? qdd_spec[s] : 0;
      if (lambda) {
        const double force =
            (Q ? Q[b.coord] : 0) - b.K * q[b.coord] - b.c * qd[b.coord] + (m.orbit ? ws.field[i].Q : 0);
        lambda[s] = w.Uw.dot(xw) + w.Uv.dot(xv) + w.sp - force;
      }
    }
    qdd[b.coord] = a;
    xw += w.cw;
    xv += w.cv;
    if (rev)
      xw += b.axis * a;
    else
      xv.x() += a;
    w.aw = aw = xw;
    w.av = av = xv;
    if (b.flex >= 0) {   // eta'', and the tip's acceleration for the children
      Workspace::FlexWork& fw = ws.flex[b.flex];
      flex_acceleration(m, m.flex[b.flex], fw, aw, av, qdd, lambda);
      aw = fw.tip.aw;
      av = fw.tip.av;
    }
  }
}

}   // namespace flexsim::spatial

namespace flexsim::spatial {

Workspace::Workspace(const Model& m)
    : nodes(m.nodes.size()),
      angle(m.nodes.size()),
      cosine(m.nodes.size()),
      sine(m.nodes.size()),
      field(m.orbit ? m.nodes.size() : 0),
      platform(m.platform.size()) {
  flex.reserve(m.flex.size());
  for (const Flex& f : m.flex) flex.emplace_back(f.nz());   // Model::build found each one's kernel
}

}   // namespace flexsim::spatial
