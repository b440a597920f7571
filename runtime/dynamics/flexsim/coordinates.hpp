// The coordinates q of a model, the same machinery for the planar and the spatial model
// (docs/architecture.md, "Where the spatial model goes"): each coordinate's mode (free, locked,
// ramps, actuated), the profile of a specified one, its range and limits, and the lists of the
// specified (the paper's q_s) and integrated coordinates.
#pragma once

#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "flexsim/system.hpp"

namespace flexsim {

/// A system that cannot be built; the message starts with the scene key it concerns.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The rules of a description's numbers, each with its one message (ModelError "KEY: why"):
/// every model's build checks its keys with these.
[[noreturn]] void model_error(const std::string& key, const std::string& why);
void require_finite(double v, const std::string& key);
void require_positive(double v, const std::string& key);
void require_nonnegative(double v, const std::string& key);
/// A per-mode list: empty (all zero) or `size` finite entries.
void check_vector(const std::vector<double>& v, int size, const std::string& key);
/// Modal damping coefficients: a per-mode list of entries >= 0.
void check_damping(const std::vector<double>& c, int modes, const std::string& key);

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

/// What a coordinate is.  Planar: R, Theta, PlatformPsi (psi_1, named pitch), Delta, Eps (modal),
/// Dx, Dy (a unit's root offset; d_x of unit 1 named s), Alpha, UnitPsi (a flexible joint's
/// rotor side, absolute), Length.  Spatial adds the free platform's position X, Y, Z and its
/// Roll and Yaw beside PlatformPsi (its pitch), and Beta (a flexible joint's angle, relative).
enum class CoordKind {
  R,
  Theta,
  PlatformPsi,
  Delta,
  Eps,
  Dx,
  Dy,
  Alpha,
  UnitPsi,
  Length,
  X,
  Y,
  Z,
  Roll,
  Yaw,
  Beta,
  Twist
};

struct Coordinate {
  std::string name;   ///< r, theta, pitch, platform_delta_1, s, d_x_2, alpha_1, psi_1, delta_1_1, length_1, ...
  CoordKind kind;
  int body = 0;   ///< body index
  int local = 0;   ///< index within the body's block of q
  int unit = -1;   ///< unit number (0-based) for unit coordinates
  CoordMode mode = CoordMode::Free;
  Profile profile;   ///< specified coordinates
  double initial = 0, rate = 0;   ///< q(0) and q'(0)
  double force = 0;   ///< Actuated: constant generalized force
  Range range;   ///< the values it may take: l and s bounded, d_x and d_y 0 off the platform,
      ///< alpha and pitch (psi_1 - theta, not q) within their limits (CoordSpec::lo, hi)
  bool specified() const { return mode == CoordMode::Locked || mode == CoordMode::Ramps; }
};

/// The coordinates of a model, q's order, and the two lists the plant and the solvers use.
struct Coordinates {
  std::vector<Coordinate> coords;   ///< q in order, size n
  std::vector<int> specified;   ///< indices of specified coordinates (the paper's q_s)
  std::vector<int> integrated;   ///< free and actuated coordinates, the integrator's state
  int n = 0;
  /// Index in q of a coordinate by name, or -1.
  int find(const std::string& name) const;
};

/// Checks a coordinate's scene specification (finite values, a specified one at rest, ramps only
/// with mode: ramps, limits only on an angle, and check_profile within [lo, hi] and the limits;
/// `angle`: values in degrees); throws ModelError naming key.FIELD.
void check_coord(const CoordSpec& c, const std::string& key, double lo, double hi, bool angle = false);
/// A coordinate of no scene specification (modal, psi): free, at rest at 0.
Coordinate coord(std::string name, CoordKind kind);
/// Modal coordinates prefix1 ... prefix`count` of unit `unit` (-1: the platform), free, from their
/// initial values and rates (empty: zero).
std::vector<Coordinate> modal_coordinates(const std::string& prefix, CoordKind kind, int count, int unit,
                                          const std::vector<double>& initial, const std::vector<double>& rate);
/// A coordinate that follows a scene CoordSpec: its mode, initial value q0 and rate, force, and
/// (when specified) the profile q0 + v0 t + ramps.
Coordinate from_spec(std::string name, CoordKind kind, int unit, const CoordSpec& spec, double q0, double rate,
                     double v0);

}   // namespace flexsim
