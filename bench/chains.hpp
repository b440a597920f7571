// Systems for the benchmarks: the paper's platform carrying a chain of n identical units, and
// the rigid chains of the comparison with MuJoCo, Simbody and DART (planar and spatial).
#pragma once

#include "flexsim/system.hpp"

namespace flexsim::bench {

/// The rods of the peers' chains, planar and spatial: uniform line masses.
constexpr double kRodMass = 200.0;   // kg
constexpr double kRodLength = 7.5;   // m
constexpr double kRodIcm = kRodMass * kRodLength * kRodLength / 12;   // 937.5 kg m^2 about the centre, across the rod
/// The inertia about a rod's own axis where a peer needs > 0 (MuJoCo refuses 0, DART warns).
constexpr double kRodAxialFiller = 1e-9;

/// Orbit, flexible platform (1 mode) and n telescopic units with 1 mode and a flexible joint:
/// alpha actuated, length locked (the paper's data, MODEL.md §7).
SystemDesc paper_chain(int n_units, int modes = 1);

/// The rigid chain of the peer comparison: ground, no gravity, n uniform rods of mass m and
/// length L on rigid revolute joints without joint mass or rotor, alpha actuated.
SystemDesc rigid_chain(int n, double m = kRodMass, double L = kRodLength);

/// The spatial rigid chain of issue 25 (model: spatial): rigid_chain with the joints about z, y,
/// z, ... of the parent's tip frame.  The peers' builders (spatial_chain.hpp) spell the same
/// alternation on their own, so that the comparison checks this one.
SystemDesc spatial_rigid_chain(int n, double m = kRodMass, double L = kRodLength);

}   // namespace flexsim::bench
