// Plain description of a flexsim system (MODEL.md §1, §4, §9): what a scene file says, in SI
// units and radians.  Model::build() checks it and turns it into the solver's data.
#pragma once

#include <array>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "flexsim/kernels.hpp"

namespace flexsim {

using generated::Segment;

/// How a coordinate moves (MODEL.md §4).  Locked and Ramps are *specified* coordinates: they
/// follow their profile exactly and are enforced by Lagrange multipliers; Free and Actuated
/// are integrated, Actuated with a generalized force.
enum class CoordMode { Free, Locked, Ramps, Actuated };

/// One sine-ramp phase (Eq. 38): q rises by `delta` over [t0, t0 + duration].
struct Ramp {
  double t0 = 0, duration = 0, delta = 0;
};

struct CoordSpec {
  CoordMode mode = CoordMode::Locked;
  double initial = 0;   ///< initial value (for the platform: pitch, psi_1 - theta)
  double rate = 0;   ///< initial rate (relative rates for alpha, l, s; pitch rate)
  std::vector<Ramp> ramps;   ///< Ramps only
  std::vector<Ramp> rate_ramps;   ///< Ramps only: sine ramps of the rate (delta = rate change), MODEL.md §4
  double force = 0;   ///< Actuated without a controller: constant generalized force
  /// Limits of an angle (a scene's limits_deg, radians; pitch and alpha_k): a specified or desired
  /// profile stays within them (Model::build, the controller), a free or actuated angle that
  /// leaves them is a validity warning (validity.hpp).  Infinite: none.
  double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
};

struct JointDesc {
  double mass = 0;   ///< joint point mass m_J
  double rotor_inertia = 0;   ///< J_R
  bool rigid = true;   ///< K = infinity: beta == 0, no rotor angle
  double stiffness = 0;   ///< K (flexible joints)
  double damping = 0;   ///< viscous joint damper c (flexible joints)
  std::array<double, 3> axis{0, 0, 1};   ///< spatial model: the unit joint axis a_k in the attachment frame
};

struct Payload {
  double mass = 0, inertia = 0;   ///< inertia: J_z (the planar model's, about the orbit normal)
  double inertia_x = 0, inertia_y = 0;   ///< spatial model: J_x, J_y, principal in the tip frame
};

/// Spatial model: a rigid hub at the platform origin, principal inertia in F_1 (SPATIAL.md S2).
struct Hub {
  double mass = 0;
  std::array<double, 3> inertia{0, 0, 0};   ///< J_x, J_y, J_z
};

/// Spatial model: a segment's bending along z_k and its twist (SPATIAL.md S3), beside Segment's
/// bending along y_k.  A spatial scene's EI_w is the segment's EI unless given.
struct SegmentW {
  double EI_w = 0;   ///< N m^2, bending in the x-z plane
  double GJ = 0;   ///< N m^2, torsional rigidity
  double torsional_inertia = 0;   ///< iota, kg m: the cross-section's polar inertia per length
};

/// Twist modes a unit may carry (SPATIAL.md S3's sum over j), the scene's torsion_modes 0..this.
constexpr int kMaxTorsionModes = 1;

struct UnitDesc {
  JointDesc joint;
  Segment slewing;
  std::optional<Segment> deployable;   ///< absent: fixed length l = L_s
  SegmentW slewing_w, deployable_w;   ///< spatial model (deployable_w only with a deployable)
  int modes = 0;   ///< transverse modes s (bending along y_k)
  int modes_w = 0;   ///< spatial model: modes of w_k (a spatial scene's default: modes)
  int torsion_modes = 0;   ///< spatial model: twist modes, 0..kMaxTorsionModes
  int longitudinal_modes = 0;   ///< r
  std::optional<Payload> payload;
  CoordSpec alpha;   ///< ground scenes: unit 1's alpha is inertial
  CoordSpec length;   ///< telescopic units only
  std::vector<double> deflection, deflection_rate;   ///< modal delta(0), delta'(0)
  std::vector<double> longitudinal, longitudinal_rate;   ///< eps(0), eps'(0)
  double beta0 = 0, beta_rate0 = 0;   ///< flexible joints: initial deflection (MODEL.md §9: 0)
  std::vector<double> modal_damping;   ///< viscous coefficient per transverse mode (N s/m)
  std::vector<double> deflection_w, deflection_w_rate;   ///< spatial model: w's modal coordinates at t = 0
  std::vector<double> twist, twist_rate;   ///< spatial model: tau's modal coordinates (rad)
  std::vector<double> modal_damping_w;   ///< spatial model: per mode of w (N s/m)
};

struct PlatformDesc {
  Segment beam;
  double EI_w = 0;   ///< spatial model: bending along z_1 (a spatial scene's default: beam.EI)
  int modes = 0, longitudinal_modes = 0;
  int modes_w = 0;   ///< spatial model: modes of w_p (a spatial scene's default: modes)
  CoordSpec pitch;   ///< Locked: psi_1 = psi_1(0) + theta'(0) t
  CoordSpec roll, yaw;   ///< spatial model: the z-y-x angles after pitch (SPATIAL.md S2)
  Hub hub;   ///< spatial model
  std::vector<double> deflection, deflection_rate;
  std::vector<double> longitudinal, longitudinal_rate;
  std::vector<double> modal_damping;
  std::vector<double> deflection_w, deflection_w_rate, modal_damping_w;   ///< spatial model: w_p's
};

/// Free: no gravity, nothing fixed (the spatial model so far; SPATIAL.md S1).
enum class EnvType { Orbit, Ground, Free };
enum class GravityModel { Gradient, Exact, None, Uniform };

struct Environment {
  EnvType type = EnvType::Orbit;
  double altitude = 400e3;
  GravityModel gravity = GravityModel::Gradient;
  double g = 9.81;   ///< uniform field (ground scenes), along -y
  double mu = 3.986004418e14;   ///< m^3/s^2
  double earth_radius = 6378.137e3;   ///< m
  double theta0 = 0;   ///< initial true anomaly
};

struct BaseDesc {
  CoordSpec s;   ///< position of the unit-1 root on the platform axis
  double mass = 0;   ///< base point mass, added to joint 1
};

/// The O(N) solver of the forward dynamics (forward_dynamics.hpp): the paper's multipliers, the
/// articulated-body recursion (articulated.hpp), or auto (Model::build's choice, model.hpp).
enum class Solver { Auto, Multipliers, Articulated };

/// Which physics: the planar model (MODEL.md) or the spatial one (SPATIAL.md, flexsim/spatial/).
enum class ModelKind { Planar, Spatial };

struct SystemDesc {
  std::string name;
  ModelKind model = ModelKind::Planar;
  Solver solver = Solver::Auto;
  Environment env;
  std::optional<PlatformDesc> platform;   ///< orbit scenes only
  BaseDesc base;
  std::vector<UnitDesc> units;
};

}   // namespace flexsim
