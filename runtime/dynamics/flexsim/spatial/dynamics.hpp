// The spatial model (SPATIAL.md): the system as a chain of rigid bodies and flexible fixed-length
// units (Flex, flexible_body.cpp), its
// O(N) forward dynamics (the articulated-body recursion with the specified coordinates
// eliminated, articulated.cpp), a dense long-double reference with its own kinematics
// (dense_dynamics.cpp) and the energies and angular momentum (energy.cpp); a flexible platform as the
// root (PlatformFlex, platform_body.cpp).  docs/spatial.md.
//
// Coordinates q (Model::names): free scenes x_1, y_1, z_1 (the platform origin D_1, inertial),
// pitch, roll, yaw (R_z(p) R_y(r) R_x(y) = C_1), s (the base on the platform axis); orbit scenes
// r, theta, z_1 (D_1 = (r cos theta, r sin theta, z_1): Encke's reference r0, theta0 + n0 t, 0
// is linear in t), pitch (psi_1 = theta + pitch, inertial, as the planar model's), roll, yaw, s;
// then per unit
// alpha_k, [beta_k] (flexible joints), [length_k] (telescopic units), [delta_k_j, delta_w_k_j, tau_k_1]
// (a flexible unit's modal coordinates).  Ground scenes: the units'
// coordinates only, unit 1 hanging at the inertial origin, alpha_1 measured from F_I.
#pragma once

#include <Eigen/Core>
#include <array>
#include <limits>
#include <string>
#include <vector>

#include "flexsim/coordinates.hpp"
#include "flexsim/spatial_kernels.hpp"
#include "flexsim/system.hpp"

namespace flexsim::spatial {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

/// One body of the recursion's chain: a body hanging from the previous one (or the root)
/// by a one-coordinate joint.  Its frame: revolute C = C_parent Rot(axis, q), D = D_parent +
/// C_parent offset;
/// prismatic (along x of the parent frame) C = C_parent, D = D_parent + C_parent (offset + q e_x);
/// fixed (no coordinate, `coord` -1) C = C_parent, D = D_parent + C_parent offset.  A child of a
/// flexible body (Model::Flex) hangs at its parent's deflected tip: `offset` and the parent frame
/// are then the tip's (SPATIAL.md S3's attachment frame), which move with the parent's eta.
struct Node {
  enum Type { Revolute, Prismatic, Fixed } type = Revolute;
  int coord = 0;   ///< index of the joint's coordinate in q
  int flex = -1;   ///< index in Model::flex when this body is a flexible unit body (its rigid part here)
  Vec3 axis = Vec3::UnitZ();   ///< unit vector, parent (= own) frame; prismatic: e_x
  int axis_index = 2;   ///< revolute about e_0, e_1 or e_2 (its rotations by 2 x 2 blocks); -1: another axis
  Vec3 offset = Vec3::Zero();   ///< joint point in the parent's frame
  double mass = 0;   ///< the body's rigid inertia in its own frame, about its origin:
  Vec3 h = Vec3::Zero();   ///<   first moment m c
  Mat3 I = Mat3::Zero();   ///<   rotational inertia about the origin
  double K = 0, c = 0;   ///< spring and damper on the coordinate (a flexible joint's beta)
  // the Earth's field (orbit scenes): the body's material on its x axis, line masses and points
  // (a rotor has none), a rigid inertia (payload) about its own centre J_at e_x; a deployable
  // body's material is expanded about its unit's origin, its parent's (SPATIAL.md S4)
  struct LineMass {
    double m, x0, x1;
  };
  struct PointMass {
    double m, x;
  };
  std::vector<LineMass> lines;
  std::vector<PointMass> points;
  Vec3 J_own = Vec3::Zero();   ///< principal inertia, own axes
  double J_at = 0;
  bool expanded_by_parent = false;
};

/// A unit's flexible slewing body (SPATIAL.md S3): its line mass, twist and the tip's
/// point mass through the generated kernel of its shape set (flexsim/spatial_kernels.hpp); the
/// joint mass and a rigid joint's rotor stay the Node's rigid inertia, the payload's rotary
/// inertia a Fixed node at the tip.  Its modal coordinates eta are contiguous in q from eta0:
/// delta_k_1..nv (v along y_k), delta_w_k_1..nw (w along z_k), tau_k_1..nt (twist).  A telescopic
/// unit's body (`tele`, SPATIAL.md S4) carries both segments and the payload at x = l, l its
/// internal coordinate before eta: z = (l, eta) contiguous in q from z0 = eta0 - 1 (length_k).
struct Flex {
  int unit = 0;   ///< k
  int node = 0;   ///< its body in Model::nodes
  int eta0 = 0, nv = 0, nw = 0, nt = 0;
  int z0 = 0;   ///< the first internal coordinate: eta0, or a telescopic body's l
  int size() const { return nv + nw + nt; }   ///< the modal coordinates
  int nz() const { return size() + (tele ? 1 : 0); }   ///< the internal coordinates z
  bool stiffening = false;   ///< the foreshortening of MODEL.md §2a (the kernel's stiffening_*)
  generated::SpatialUnitParams params;
  const generated::SpatialUnitKernel* kernel = nullptr;   ///< the catalogue's (find_spatial_unit_kernel)
  generated::SpatialTelescopicParams tele_params;
  const generated::SpatialTelescopicKernel* tele = nullptr;   ///< a telescopic body's (kernel then nullptr)
  std::vector<double> damping;   ///< viscous coefficient per modal coordinate (v, w; twist 0)
};

/// A free or orbit scene's flexible platform (SPATIAL.md S3, the root body; platform.modes,
/// platform.modes_w): the beam's line mass on [-L/2, L/2] of F_1 through the generated kernel of its
/// shape set (flexsim/spatial_kernels.hpp), the hub's rigid inertia Model::root_mass / root_I.  Its
/// speeds u = (omega_1, v_1, eta_p') in F_1; its modal coordinates eta_p contiguous in q from eta0,
/// right after the platform's six: platform_delta_1..nv (v along y_1), platform_delta_w_1..nw (w
/// along z_1).  The base s (and with it unit 1) hangs at the platform's point s of the deformed axis
/// (the kernel's `point`).
struct PlatformFlex {
  int eta0 = -1, nv = 0, nw = 0;
  int size() const { return nv + nw; }
  bool stiffening = false;   ///< the foreshortening of MODEL.md §2a (the kernel's stiffening_*)
  generated::SpatialPlatformParams params;
  const generated::SpatialPlatformKernel* kernel = nullptr;   ///< nullptr: a rigid platform
  std::vector<double> damping;   ///< viscous coefficient per modal coordinate (v, then w)
};

/// Its coordinates (Coordinates: names, modes, profiles, ranges) as the planar model's.
struct Model : Coordinates {
  /// Checks the description and builds the chain; throws ModelError (coordinates.hpp) naming the key
  /// of what this slice does not support (a set of modes without a generated kernel, a flexible unit
  /// or platform in orbit under gravity: exact, longitudinal modes),
  /// of a zero axis, of a free yaw without hub J_x > 0, or of an orbit that is not one.
  static Model build(const SystemDesc& desc);

  int size() const { return n; }   ///< n, the length of q
  int alpha(int k) const { return unit_alpha[k]; }   ///< index of unit k's alpha in q
  int beta(int k) const { return unit_beta[k]; }   ///< index of unit k's beta (-1: rigid joint)
  int length(int k) const { return unit_length[k]; }   ///< index of unit k's l (-1: fixed length)

  SystemDesc desc;
  std::vector<int> slot;   ///< per coordinate: its place in `specified` (-1: integrated)
  bool free_root = false;   ///< free and orbit scenes: q[0..5] the platform's (above)
  bool orbit = false;   ///< orbit scenes: D_1 = (r cos theta, r sin theta, z_1)
  GravityModel field = GravityModel::None;   ///< orbit scenes: gradient, exact or none
  double mu = 0;   ///< the Earth's
  double r0 = 0, n0 = 0;   ///< the reference circular orbit: radius, rate sqrt(mu / r0^3)
  Node root_gravity;   ///< orbit scenes: the platform's line mass and hub (J_own) for the field
  double root_mass = 0;   ///< free scenes: the platform and hub (h = 0 about D_1)
  Mat3 root_I = Mat3::Zero();   ///<   and their inertia about D_1, in F_1 (a flexible platform: the hub's only)
  PlatformFlex platform;   ///< a flexible platform's beam (kernel nullptr: rigid, its line mass in root_*)
  Vec3 gravity = Vec3::Zero();   ///< uniform field, inertial (ground scenes: (0, -g, 0) or 0)
  std::vector<Node> nodes;   ///< the chain, root outward
  std::vector<int> unit_alpha, unit_beta, unit_length;   ///< per unit, as alpha(), beta(), length()
  std::vector<Flex> flex;   ///< the flexible bodies, root outward
  std::vector<int> unit_flex;   ///< per unit: its index in `flex` (-1: a rigid unit)
};

/// Per-call scratch of the recursion, sized once by the model (no allocation per call).
struct Workspace {
  explicit Workspace(const Model& m);
  struct NodeWork {
    Mat3 E;   ///< parent -> own coordinates (a joint about another axis than e_i)
    double cs = 1, sn = 0;   ///< a joint about e_i: E = Rot(e_i, q)^T by its cosine and sine
    Vec3 r;   ///< own origin in the parent's coordinates
    Vec3 w, v;   ///< spatial velocity (omega, velocity of the origin), own coordinates
    Vec3 cw, cv;   ///< velocity-product acceleration v x (S q')
    Vec3 Uw, Uv;   ///< U = I^A S
    double D = 0, u = 0;   ///< S^T U, Q - S^T p^A
    double sp = 0;   ///< specified coordinates: S^T p^a
    Vec3 aw, av;   ///< spatial acceleration
  };
  /// An articulated inertia [[A, B], [B^T, M]] (A, M symmetric) and bias force (moment about
  /// the origin, force); the chain's are passed inward body to body, never stored.
  struct Articulated {
    Mat3 A, B, M;
    Vec3 pw, pv;
  };
  std::vector<NodeWork> nodes;
  std::vector<double> angle, cosine, sine;   ///< every body's joint coordinate, its cos and sin in one batch
  NodeWork root;   ///< free scenes: the platform's velocity and acceleration (E, r unused)
  Articulated root_body;   ///< and its articulated inertia, the whole chain's
  Mat3 root_C, root_Eb;   ///< C_1 and E_b: omega_1 = E_b (p', r', y') in F_1
  Mat3 root_G;   ///< v_1 = G (q'_0, q'_1, q'_2): C_1^T (free), C_1^T [e_r, r e_theta, e_z] (orbit)
  struct Field {   ///< orbit scenes, per body (own coordinates): the Earth's pull
    Vec3 d;   ///<   the origin's position from the Earth's centre
    Vec3 n, f;   ///<   moment about the origin and force
    double Q = 0;   ///<   generalized force on the body's coordinate (a deployable's l)
  };
  std::vector<Field> field;
  Field root_field;
  /// A flexible body's (flexible_body.cpp): its speeds u = (omega, v, eta'), its tip frame (a
  /// NodeWork: E, r, velocity, its velocity-product term c, acceleration), Phi (the tip's velocity
  /// from eta'), the children's coupling through Phi and the elimination: eta'' = x - Z a.
  static constexpr int kMaxEta = 2 * generated::kMaxModes + kMaxTorsionModes;
  using MatE = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxEta, kMaxEta>;
  using Mat6E = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxEta>;
  using MatE6 = Eigen::Matrix<double, Eigen::Dynamic, 6, 0, kMaxEta, 6>;
  using Mat3E = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxEta>;
  using VecE = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxEta, 1>;
  using VecN = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6 + kMaxEta, 1>;
  struct FlexWork {
    explicit FlexWork(int m);
    VecN u;   ///< the body's speeds
    NodeWork tip;
    Vec3 theta, rdd;
    Mat3E J, dtheta;   ///< dr/deta, dtheta/deta (the kernel's tip)
    Mat6E Phi, Y;   ///< Phi; the children's X^T P Phi
    MatE Mhat;   ///<   Phi^T P Phi
    VecE b;   ///<   Phi^T (p + P c)
    MatE6 Z;   ///< Mhat^-1 Yhat^T
    VecE x;   ///< Mhat^-1 u_eta
    VecE field;   ///< orbit scenes: the Earth's generalized force on eta (field.cpp)
    // a telescopic body's: the shape integrals J(l), dJ/dl (pass 1, when l changed), and with l
    // specified its row of the body's equations before the elimination (its multiplier's)
    std::array<double, generated::kMaxSpatialTeleIntegrals> Jl{}, dJl{};
    double Jl_at = std::numeric_limits<double>::quiet_NaN();   ///< their l (NaN: none yet), as the planar unit's J_l
    VecN lrow;
    double ul = 0;
  };
  std::vector<FlexWork> flex;
  /// A flexible platform's (platform_body.cpp): its speeds u = (omega_1, v_1, eta_p'); the base
  /// (nodes[0], E and r its frame at the point s) moves with z = (u, s') as v_b = Psi z + c_b
  /// (c_b in nodes[0].cw, cv); the chain's articulated inertia at the base, s not eliminated.
  static_assert(generated::kMaxSpatialPlatformModes + generated::kMaxSpatialPlatformModesW <= kMaxEta);
  struct PlatformWork {
    explicit PlatformWork(int m);
    VecN u;
    Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 7 + kMaxEta> Psi;
    Articulated base;
    VecE field;   ///< orbit scenes: the Earth's generalized force on eta_p (field.cpp)
  };
  PlatformWork platform;
};

/// The Earth's field on the chain's bodies (orbit scenes; Workspace::field) at the positions
/// pass 1 left in the workspace (a flexible body's moments at q), O(N): the gradient expansion or
/// the exact potential (Model::field).  forward_dynamics calls it.
void earth_field(const Model& m, Workspace& ws, const double* q);

/// Accelerations of all coordinates and the multipliers of the specified ones (the contract of
/// flexsim::forward_dynamics): Q applied generalized forces (nullptr: none), qdd_spec the
/// specified coordinates' accelerations in Model::specified order (nullptr: zero), lambda
/// (nullptr: not wanted) = (M q'' + F - Q)_s, F the velocity, gravity, spring and damper terms.
/// O(N): the articulated-body recursion in 6 x 6 blocks.
void forward_dynamics(const Model& m, Workspace& ws, const double* q, const double* qd, const double* Q,
                      const double* qdd_spec, double* qdd, double* lambda);

/// The same accelerations and multipliers from the dense Lagrangian equations M q'' = Q - h(q, q'),
/// assembled and solved in long double from kinematics of their own (Jacobians of every body's
/// mass centre and rotation, the velocity terms exact), the specified coordinates eliminated.
/// O(n^3): the tests' reference.  `M_out` (may be nullptr) receives M(q), n x n, column-major.
void dense_forward_dynamics(const Model& m, const double* q, const double* qd, const double* Q, const double* qdd_spec,
                            long double* qdd, long double* lambda, long double* M_out = nullptr);

/// A flexible body's tip frame at q: its origin r(z) and axes E in the body's (the kernel's tip
/// kinematics, flexible_body.cpp); returns its angles theta = (v'(l), w'(l), tau(l)).
Vec3 flex_tip_frame(const Flex& f, const double* q, Vec3& r, Mat3& E);

/// C_1 = R_z(pitch) R_y(roll) R_x(yaw) of a free or orbit scene's platform, q[3..5] (points.cpp).
Mat3 platform_attitude(const double* q);
/// A flexible platform's attachment frame at x = s (SPATIAL.md S3), in F_1: its origin r(s, eta_p)
/// and axes E = R_z(v'(s)) R_y(-w'(s)), from the platform kernel's point (points.cpp).
void platform_frame(const Model& m, const double* q, double s, Vec3& r, Mat3& E);
/// Every node's frame relative to F_1 (ground scenes: F_I): its axes C[i] in F_1's and its
/// origin D[i] - D_1, composed outward as the Node's comment says (points.cpp); `end` (may be
/// nullptr) the origin of the frame the last body hands on (after a flexible body: its deflected tip).
void node_frames(const Model& m, const double* q, std::vector<Mat3>& C, std::vector<Vec3>& D, Vec3* end = nullptr);

/// Unit k's joint point D_k (joints[k]) and the last unit's tip, relative to D_1 in F_1's axes
/// (ground scenes: the inertial origin and axes): the outputs' joint_x/y/z_k and x_e, y_e, z_e.
void joint_points(const Model& m, const double* q, std::vector<Vec3>& joints, Vec3& tip);

/// T, from the same independent kinematics.
double kinetic_energy(const Model& m, const double* q, const double* qd);
/// Springs, the uniform field and the Earth's (orbit scenes: gradient or exact, as the dynamics).
double potential_energy(const Model& m, const double* q);
/// {T, V} as kinetic_energy and potential_energy, from one set of elements (an output row's).
std::array<double, 2> energies(const Model& m, const double* q, const double* qd);
/// The angular momentum about the system's mass centre, inertial components (SPATIAL.md S6).
std::array<double, 3> angular_momentum(const Model& m, const double* q, const double* qd);

}   // namespace flexsim::spatial
