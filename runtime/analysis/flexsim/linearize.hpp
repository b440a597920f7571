// The linear model of a plant about a state (t*, y*): with x = y_q,v - y*_q,v the deviation of
// the free (integrated) coordinates and their rates, u the generalized forces added to the
// actuated coordinates, and z the physical outputs of the CSV (MODEL.md §6),
//
//   x' = f0 + A x + B u,      z = z0 + C x + D u,
//
// A = df/dy and C = dz/dy by central differences with one Richardson step (error O(h^4)),
// B = d q''/du exactly but for round-off: q'' is affine in u, so a unit force's change of q'' is
// the column, one O(N) solve per input; D = 0, since no CSV output depends on the forces.  The specified
// coordinates stay on their profiles at t*.  The model is the given plant's: `flexsim linearize`
// and the Python module give it the open-loop plant (a scene's controller left out, what one
// designs a controller on).  f0 = f(t*, y*) is zero at an equilibrium.  Either model: only the
// plant's coordinates, its forward dynamics and its output rows are read (a spatial plant's too).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "flexsim/plant.hpp"

namespace flexsim {

struct LinearModel {
  double t = 0;   ///< t*
  Eigen::MatrixXd A, B, C, D;
  Eigen::VectorXd x0, f0, z0;   ///< y* (kept components), f(t*, y*), z(t*, y*)
  std::vector<std::string> states;   ///< positions (coordinate names) then rates (NAME_rate)
  std::vector<std::string> inputs;   ///< actuated coordinates (generalized force of each)
  std::vector<std::string> outputs;   ///< CSV columns, without t, orbits, r, theta and the energy ones
  std::vector<int> state_index;   ///< kept components of the plant's state y
};

/// In orbit, hold_orbit leaves r and theta (and the spatial model's z_1) out of the state: the
/// orbit stays the reference circle (their coupling with the manipulator is of second order), as `flexsim modes` does.
LinearModel linearize(Plant& plant, double t, const std::vector<double>& y, bool hold_orbit = true);

}   // namespace flexsim

namespace flexsim {

/// Writes DIR/A.csv, B.csv, C.csv, D.csv (one matrix row a line, %.17g, comma-separated; a
/// matrix without columns gives an empty file) and DIR/names.json (t, states, inputs, outputs,
/// x0, f0, z0), each atomically.
void write_linear_model(const LinearModel& lm, const std::string& dir);

}   // namespace flexsim
