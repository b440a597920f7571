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

#include "flexsim/coordinates.hpp"
#include "flexsim/kernels.hpp"
#include "flexsim/system.hpp"

namespace flexsim {

/// "multipliers", "articulated" (or "auto"): the scene's names of Solver.
const char* solver_name(Solver s);

/// The coordinates a controller may drive, by the model's names: pitch and s (planar orbit
/// scenes; spatial free and orbit scenes: pitch, roll, yaw and s), alpha_k, and length_k of
/// telescopic units.
std::vector<std::string> controllable_coordinates(const SystemDesc& d);
/// Whether a controllable coordinate is an angle (pitch, roll, yaw, alpha_k): degrees in scene
/// files and in the error columns.
bool is_angle_coordinate(const std::string& name);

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
  int offset = 0;   ///< first index in q (and q~)
  int n = 0;   ///< block size
  int psi_local = 2;   ///< index of psi within q~ (3 with a flexible joint)
  int unit = -1;   ///< unit number, -1 for the platform
  bool platform = false;
  double joint_damping = 0;
  std::vector<double> modal_damping;   ///< per transverse mode
  int n_spec = 0;
  int spec[kMaxSpecPerBody] = {0, 0, 0, 0};   ///< local indices of specified coordinates, ascending
  int n_spec_joint = 0;   ///< how many of them are joint coordinates (local index < 3: d_x, d_y, alpha)
  int n_free = 0;   ///< the others (free and actuated: integrated)
  int free[generated::kMaxBodyDofs] = {};   ///< their local indices, ascending
};

class Model : public Coordinates {
 public:
  /// Checks the description and binds it to the generated kernels; throws ModelError.
  static Model build(const SystemDesc& desc);

  SystemDesc desc;
  EnvType env = EnvType::Orbit;
  GravityModel gravity = GravityModel::Gradient;
  double mu = 0, g = 0;
  double r0 = 0, n0 = 0;   ///< reference circular orbit: radius and mean motion (orbit scenes)
  std::vector<Body> bodies;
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
};

}   // namespace flexsim
