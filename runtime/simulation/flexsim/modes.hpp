// Linearization about the initial state: the Jacobian of the first-order system y' = f(t, y) by
// central differences, and the natural frequencies from its eigenvalues.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "flexsim/plant.hpp"

namespace flexsim {

/// Jacobian df/dy at (t, y) of the coordinate part of the state (the work W is left out).
/// In orbit, `hold_orbit` also leaves out r and theta: the orbit stays the reference circle.
Eigen::MatrixXd state_jacobian(Plant& plant, double t, const std::vector<double>& y, bool hold_orbit,
                               std::vector<int>* kept = nullptr);

/// Natural frequencies (rad/s, ascending) of the linearized system about the initial state:
/// the positive imaginary parts of the eigenvalues of state_jacobian(), orbit held.
std::vector<double> natural_frequencies(Plant& plant);

}  // namespace flexsim
