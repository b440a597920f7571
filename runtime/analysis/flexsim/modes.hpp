// Natural modes about the initial state: the eigenvalues of the linear model's A (linearize.hpp,
// orbit held), and for each frequency the coordinates that dominate its eigenvector.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "flexsim/plant.hpp"

namespace flexsim {

struct NaturalMode {
  double omega = 0;   ///< rad/s
  /// Coordinates whose share of the eigenvector is >= 0.1 of the largest, largest first.  A
  /// share is |v_i| / (nominal size of coordinate i, Plant::state_scale), normalized to 1.
  std::vector<std::pair<std::string, double>> dominant;
};

/// The modes of the linearized system about the initial state, by ascending frequency: one per
/// conjugate pair of eigenvalues of A (real eigenvalues, drift or divergence, have none).
std::vector<NaturalMode> natural_modes(Plant& plant);

/// Their frequencies (rad/s, ascending).
std::vector<double> natural_frequencies(Plant& plant);

/// What a coordinate is, to read a mode by: "orbit radius", "orbit angle", "libration" (pitch),
/// "platform bending", "base position", "joint offset", "slew angle", "joint" (a unit's
/// absolute angle psi_k, whose difference to the slew angle is the joint's deflection),
/// "link bending", "deployment"; the spatial model's "platform position" (x_1, y_1, z_1),
/// "libration" (roll, yaw) and "joint" (a flexible joint's beta_k, elastic); "" for a name that is not a coordinate of m.
const char* coordinate_role(const Coordinates& m, const std::string& name);

/// Whether the coordinate `name` of m is elastic: a platform's or unit's bending or axial mode,
/// or a flexible joint's angle psi_k (false for rigid-body coordinates and unknown names).
bool elastic_coordinate(const Coordinates& m, const std::string& name);

}   // namespace flexsim
