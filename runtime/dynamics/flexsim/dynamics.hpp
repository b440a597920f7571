// What the plant asks of a model, once per evaluation and never per body (docs/architecture.md,
// "Where the spatial model goes"): its coordinates, q'' with the specified coordinates'
// multipliers, the dampers' power and the energy.  Two implementations: the planar Model
// (planar_dynamics, dynamics.cpp: the same calls the plant made before, so the same bits) and
// the spatial one (spatial_dynamics, spatial/dynamics.cpp).
#pragma once

#include <memory>

#include "flexsim/coordinates.hpp"
#include "flexsim/energy.hpp"

namespace flexsim {

namespace spatial {
struct Model;
}

class Dynamics {
 public:
  virtual ~Dynamics() = default;
  /// q's coordinates: modes, profiles, ranges, the specified and integrated lists.
  virtual const Coordinates& coordinates() const = 0;
  /// The reference circular orbit the plant's state deviates from (Encke's form): radius and
  /// mean motion, both 0 without an orbit.
  virtual double r0() const { return 0; }
  virtual double n0() const { return 0; }
  /// q'' of all coordinates and the multipliers lambda = (M q'' + F - Q)_s of the specified
  /// ones (Coordinates::specified order) at (q, q') with the generalized forces Q and the
  /// specified accelerations qdd_spec: flexsim::forward_dynamics's contract.
  virtual void accelerations(const double* q, const double* qd, const double* Q, const double* qdd_spec, double* qdd,
                             double* lambda) = 0;
  /// The dampers' power -sum c v^2 <= 0 at the state of the last accelerations() call (rates qd).
  virtual double damper_power(const double* qd) const = 0;
  /// E = T + V_g + V_e at (q, q'); `dev` the orbit's precise deviations (used where there is an orbit).
  virtual EnergyTerms energy(const double* q, const double* qd, const OrbitDeviation& dev) = 0;
  /// Completes q(0), q'(0) from the coordinates' initial values where a coordinate is derived
  /// (the planar flexible joint's psi_k = eta_k + beta_k(0)).
  virtual void initial_coordinates(double* q, double* qd) = 0;
  /// The planar model and its workspace (what still reads the planar bodies: output rows,
  /// validity, contact, linearize); nullptr for the spatial model.
  virtual const Model* planar() const { return nullptr; }
  virtual Workspace* planar_workspace() { return nullptr; }
  /// The spatial model; nullptr for the planar one.
  virtual const spatial::Model* spatial() const { return nullptr; }
};

std::unique_ptr<Dynamics> planar_dynamics(const Model& m);
std::unique_ptr<Dynamics> spatial_dynamics(const spatial::Model& m);

}   // namespace flexsim
