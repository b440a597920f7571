// Natural modes about the initial state: the eigenvalues lambda of the linear model's A
// (linearize.hpp, orbit held), and for each the coordinates that dominate its eigenvector.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "flexsim/control.hpp"
#include "flexsim/linearize.hpp"
#include "flexsim/plant.hpp"
#include "flexsim/system.hpp"

namespace flexsim {

/// One root of A: a conjugate pair (once, Im lambda > 0) or a real root.
struct NaturalMode {
  double omega = 0;   ///< Im lambda (rad/s): the damped frequency, 0 for a real root
  double sigma = 0;   ///< Re lambda (1/s): > 0 grows
  double omega_n = 0;   ///< |lambda| (rad/s)
  /// -Re lambda / |lambda|: 0 undamped, 1 a decaying real root, -1 a growing one, < 0 growth;
  /// NaN for a zero root (|lambda| <= ModeReport::zero)
  double zeta = 0;
  bool oscillatory = true;   ///< Im lambda > ModeReport::zero
  bool unstable = false;   ///< Re lambda > ModeReport::zero
  /// Coordinates whose share of the eigenvector is >= 0.1 of the largest, largest first.  A
  /// share is |v_i| / (nominal size of coordinate i, Plant::state_scale), normalized to 1.
  std::vector<std::pair<std::string, double>> dominant;
};

/// Every root of the linearized system about the initial state, and whether that state is an
/// equilibrium.  In units of the nominal sizes (x~ = S^-1 x, S = Plant::state_scale), the residual
/// rho = max_i |f~0_i| / max_i sum_j |A~_ij| over the rate rows i (the accelerations): the state's
/// accelerations as the fraction of a nominal deviation that would cause them.  The position
/// rows are left out: a steady rate (a flexible joint's absolute psi_k turning with the orbit)
/// is no acceleration.
struct ModeReport {
  std::vector<NaturalMode> modes;   ///< by ascending |lambda|, pairs and real roots alike
  double residual = 0;   ///< rho
  std::string residual_coordinate;   ///< the coordinate of the largest |f~0_i|, "" if none
  bool equilibrium = true;   ///< rho <= kEquilibrium; otherwise the modes are of a moving state
  /// The size of lambda (rad/s) at or below which a root's part is zero: A's differences are good
  /// to ~1e-12 of |A~|_inf (linearize.cpp's step), and a double zero root (a coordinate without
  /// stiffness: drift) splits by the square root of A's error, so zero = sqrt(1e-12 |A~|_inf).
  double zero = 0;
};
/// rho's bound of an equilibrium: accelerations a deviation of 1e-6 nominal size would cause, far
/// above round-off (0 on modes_test's orbiting platforms at their equilibria, planar and spatial)
/// and far below a state that moves (3.5 at pitch -88 deg, 0.82 for case 1's initial pitch and deflection).
constexpr double kEquilibrium = 1e-6;

ModeReport mode_report(Plant& plant);
/// The same about the state y at t (Plant::state_of; specified coordinates on their profiles at t).
ModeReport mode_report(Plant& plant, double t, const std::vector<double>& y);
/// The same of a given linear model (its A), nominal sizes by the plant's state components.
ModeReport mode_report(const LinearModel& lm, const std::vector<double>& scale);

/// The oscillatory modes (conjugate pairs) by ascending frequency omega, stable or not; real
/// roots, drift or divergence, are in mode_report's list only.
std::vector<NaturalMode> natural_modes(Plant& plant);

/// The first flexible mode: the oscillatory mode of lowest frequency whose eigenvector's largest
/// share is an elastic coordinate (elastic_coordinate); none if no mode is.
std::optional<NaturalMode> first_flexible_mode(Plant& plant);

/// control.shaping's `auto` (no frequency): the first flexible mode of the open-loop plant at
/// t = 0 (`flexsim modes`), f_n = |lambda| / 2 pi, and its damping ratio unless one is given.
/// Throws ControlError (key control.shaping.mode) when the plant has no flexible mode.
ControlDesc resolve_shaping(Plant& plant, ControlDesc control);

/// Their frequencies (rad/s, ascending).
std::vector<double> natural_frequencies(Plant& plant);

/// What a coordinate is, to read a mode by: "orbit radius", "orbit angle", "libration" (pitch),
/// "platform bending", "base position", "joint offset", "slew angle", "joint" (a unit's
/// absolute angle psi_k, whose difference to the slew angle is the joint's deflection),
/// "link bending", "deployment"; the spatial model's "platform position" (x_1, y_1, z_1),
/// "libration" (roll, yaw), "joint" (a flexible joint's beta_k, elastic), "link bending"
/// (delta_w_k_j too) and "link twist" (tau_k_j); "" for a name that is not a coordinate of m.
const char* coordinate_role(const Coordinates& m, const std::string& name);

/// What a mode is, read off its largest coordinate (`dominant`'s first): "pitch", "roll-yaw",
/// "orbit", "platform translation", "platform bending y" / "platform bending z" (v_p, w_p),
/// "platform axial", "base", "joint offset", "slew k", "joint k" (a flexible joint), "deployment k",
/// "twist k", "axial k", and for a unit's bending "flap k" or "lag k": bending along y_k or z_k is
/// lag when it lies in the plane the joint axis a_k turns the link in (y_k: |a_z| > |a_y|; z_k:
/// |a_y| > |a_z|), flap when it lies along the axis, "bending y k" / "bending z k" when neither
/// dominates (an axis along the link, or at 45 degrees); k is the unit's number, from 1.  The
/// planar model's joints turn about z: its unit bending is lag.  "" for a mode without coordinates.
std::string mode_label(const NaturalMode& mode, const Coordinates& m, const SystemDesc& system);

/// Whether the coordinate `name` of m is elastic: a platform's or unit's bending or axial mode,
/// or a flexible joint's angle psi_k (false for rigid-body coordinates and unknown names).
bool elastic_coordinate(const Coordinates& m, const std::string& name);

}   // namespace flexsim
