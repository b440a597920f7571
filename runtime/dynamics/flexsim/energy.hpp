// Total energy E = T + V_g + V_e (MODEL.md §3), from the generated energy kernels.
//
// In orbit, E ~ -3.5e12 J for the paper's platform while the energy exchanged between
// libration, vibration and the manipulator is of order 1e3 J, and one ulp of the orbit radius
// is worth 1e-3 J.  So E is evaluated relative to the reference circular orbit (radius r0,
// mean motion n0) of the whole mass, E_rel = E - E_ref, from the small deviations of the
// platform's orbit (dr, dr', dtheta') rather than from r and theta' themselves:
//
//   E_rel = sum_i  m_i V_ref.dD'_i + m_i |dD'_i|^2/2 + D'_i.p_rel,i + T_int,i
//                 - mu m_i (1/|D_i| - 1/r0) + V_tidal,i + V_e,i
//
// with V_ref the reference velocity and dD_i, dD'_i the deviations of body i's frame origin.
#pragma once

#include "flexsim/model.hpp"
#include "flexsim/workspace.hpp"

namespace flexsim {

/// Precise deviations of the platform's orbit from the reference: r - r0, r', theta' - n0.
struct OrbitDeviation {
  double dr = 0, dr_t = 0, dtheta_t = 0;
};

struct EnergyTerms {
  double T = 0, V_g = 0, V_e = 0;   ///< absolute parts (orbit: T and V_g are huge)
  double E_ref = 0;   ///< energy of the reference circular orbit of the total mass (0 on ground)
  double E_rel = 0;   ///< E - E_ref, accurate to round-off of the small terms
  double mass = 0;   ///< total mass
  double E() const { return E_ref + E_rel; }
};

/// Runs kinematics(); `dev` gives the orbit deviations precisely (else they come from q, q').
EnergyTerms energy(const Model& m, Workspace& ws, const double* q, const double* qd,
                   const OrbitDeviation* dev = nullptr);

}   // namespace flexsim
