// The solver's view of a system: bodies bound to generated kernels, and the coupled
// coordinates q with their modes (free, specified, actuated).  A Model is built once from a
// SystemDesc and is const afterwards; all per-evaluation buffers live in a Workspace.
//
// Coordinates (the paper's coupled set q, MODEL.md §4), body by body:
//   platform:  (r, theta, psi_1, delta_1..s, eps_1..r)      orbit scenes; r, theta always free
//   unit k:    (d_x, d_y, alpha_k, [psi_k], delta, eps, [l_k])
// d = (d_x, d_y) is the offset of the unit's root from its attachment point: specified to 0,
// except d_x of unit 1 on a platform, which is the mobile base position s.  psi_k is present
// for a flexible joint only (beta_k = psi_k - eta_k); l_k for a telescopic unit only.
#pragma once

#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "flexsim/kernels.hpp"
#include "flexsim/system.hpp"

namespace flexsim {

/// A system that cannot be built; the message starts with the scene key it concerns.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The profile of a specified coordinate: q(t) = q0 + v0 t + sum of sine ramps (Eq. 38) + the
/// integrals of the sine ramps of its rate (rate_ramps, MODEL.md §4: the spin-up maneuver).
struct Profile {
  double q0 = 0, v0 = 0;
  std::vector<Ramp> ramps;
  std::vector<Ramp> rate_ramps;
  void eval(double t, double* q, double* qd, double* qdd) const;
};

/// A closed interval of coordinate values.
struct Range {
  double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
};

/// The range of a unit's length l: [max(L_s, L_d), L_s + L_d] (the deployable link stays inside
/// the slewing one and overlaps it); L_s for a unit of fixed length.
Range length_range(const UnitDesc& u);
/// The range of the base position s on the platform: [-L_p/2, L_p/2].
Range base_range(const PlatformDesc& p);

/// The one check of a coordinate's values over time, for the specified coordinates
/// (Model::build) and the controller's desired profiles: a finite initial value in [lo, hi],
/// sine ramps with t0 >= 0, duration > 0, in time order and not overlapping, and every value
/// reached in [lo, hi] (a sine ramp is monotonic: its end points are its extremes).  Rate ramps
/// (not together with ramps) follow the same rules of time; on a bounded coordinate they must
/// end at rest and every value reached stay in [lo, hi] (the rate is monotonic in a phase: the
/// extremes of q are at the phases' ends and where the rate crosses zero).  Throws ModelError
/// naming `initial_key`, `ramps_key`[i] or `rate_ramps_key`[i]; an angle's values (`degrees`)
/// are given in degrees, as a scene writes them.
void check_profile(double initial, const std::vector<Ramp>& ramps, const std::string& initial_key,
                   const std::string& ramps_key, double lo, double hi, const std::vector<Ramp>& rate_ramps = {},
                   const std::string& rate_ramps_key = "", bool degrees = false);

/// "multipliers", "articulated" (or "auto"): the scene's names of Solver.
const char* solver_name(Solver s);

/// The coordinates a controller may drive, by the model's names: pitch and s (orbit scenes),
/// alpha_k, and length_k of telescopic units.
std::vector<std::string> controllable_coordinates(const SystemDesc& d);
/// Whether a controllable coordinate is an angle (pitch, alpha_k): degrees in scene files and
/// in the error columns.
bool is_angle_coordinate(const std::string& name);

enum class CoordKind { R, Theta, PlatformPsi, Delta, Eps, Dx, Dy, Alpha, UnitPsi, Length };

struct Coordinate {
  std::string name;   ///< r, theta, pitch, platform_delta_1, s, d_x_2, alpha_1, psi_1, delta_1_1, length_1, ...
  CoordKind kind;
  int body = 0;       ///< body index
  int local = 0;      ///< index within the body's block of q
  int unit = -1;      ///< unit number (0-based) for unit coordinates
  CoordMode mode = CoordMode::Free;
  Profile profile;    ///< specified coordinates
  double initial = 0, rate = 0;   ///< q(0) and q'(0)
  double force = 0;   ///< Actuated: constant generalized force
  Range range;        ///< the values it may take: l and s bounded, d_x and d_y 0 off the platform,
                      ///< alpha and pitch (psi_1 - theta, not q) within their limits (CoordSpec::lo, hi)
  bool specified() const { return mode == CoordMode::Locked || mode == CoordMode::Ramps; }
};

/// Largest number of specified coordinates of one body (d_x, d_y, alpha, l).
inline constexpr int kMaxSpecPerBody = 4;

struct Body {
  const generated::BodyKernel* kernel = nullptr;
  const generated::AttachKernel* attach = nullptr;   ///< blocks of the next body's attachment (or of the tip)
  const generated::PayloadKernel* payload = nullptr;   ///< a unit's payload kernels, if it carries one
  /// The foreshortening's additive kernels (MODEL.md §2a) when a member of the body has
  /// `stiffening: true`, otherwise nullptr: bodies without it do no work for it.
  const generated::StiffeningKernel* stiffening = nullptr;
  generated::BodyParams params;
  int offset = 0;        ///< first index in q (and q~)
  int n = 0;             ///< block size
  int psi_local = 2;     ///< index of psi within q~ (3 with a flexible joint)
  int unit = -1;         ///< unit number, -1 for the platform
  bool platform = false;
  double joint_damping = 0;
  std::vector<double> modal_damping;   ///< per transverse mode
  int n_spec = 0;
  int spec[kMaxSpecPerBody] = {0, 0, 0, 0};   ///< local indices of specified coordinates, ascending
  int n_spec_joint = 0;  ///< how many of them are joint coordinates (local index < 3: d_x, d_y, alpha)
  int n_free = 0;        ///< the others (free and actuated: integrated)
  int free[generated::kMaxBodyDofs] = {};   ///< their local indices, ascending
};

class Model {
 public:
  /// Checks the description and binds it to the generated kernels; throws ModelError.
  static Model build(const SystemDesc& desc);

  SystemDesc desc;
  EnvType env = EnvType::Orbit;
  GravityModel gravity = GravityModel::Gradient;
  double mu = 0, g = 0;
  double r0 = 0, n0 = 0;   ///< reference circular orbit: radius and mean motion (orbit scenes)
  std::vector<Body> bodies;
  std::vector<Coordinate> coords;   ///< q in order, size n
  std::vector<int> specified;       ///< indices of specified coordinates (the paper's q_s)
  std::vector<int> integrated;      ///< free and actuated coordinates, the integrator's state
  int n = 0;
  /// The forward dynamics' solver, never Auto: desc.solver, or for Auto the articulated
  /// recursion (cheaper on every chain measured, docs/performance.md, and it needs only the
  /// free coordinates' block of the mass matrix positive definite, which the foreshortening's
  /// terms keep where they make M~_i indefinite: docs/accuracy.md).
  Solver solver = Solver::Articulated;
  /// The bodies as runs [first, end) of like bodies, outward: each body after a run's first has
  /// its parent's block size and specified count (the solvers' sweeps, sweep.hpp).
  std::vector<std::pair<int, int>> runs;

  int n_units() const { return static_cast<int>(desc.units.size()); }
  /// Body index of unit k (0-based).
  int unit_body(int k) const { return k + (env == EnvType::Orbit ? 1 : 0); }
  /// Index in q of a body's local coordinate.
  int index(int body, int local) const { return bodies[body].offset + local; }
  /// Index in q of a coordinate by name, or -1.
  int find(const std::string& name) const;
};

}  // namespace flexsim
