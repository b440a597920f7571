// The per-body terms of the equations of motion (MODEL.md §3), after kinematics(): from the
// generated kernels, the mass block M~_i, the velocity terms h_i, the
// elastic and gravity gradients dV_i, and
//
//   w~_i = M~_i c_i + h_i + dV_i/dq~_i - Q~_nc,i,   Q~_nc,i = -(damper forces).
//
// The damper law is written here once: a viscous damper of coefficient c on a rate v exerts
// the force -c v and takes the power -c v^2 (Plant::power() sums the latter).
#pragma once

#include <stdexcept>
#include <string>

#include "flexsim/model.hpp"
#include "flexsim/small.hpp"
#include "flexsim/workspace.hpp"

namespace flexsim {

/// One viscous damper of a body: coefficient c (>= 0) on the rate v of q~[on] - q~[against]
/// (against = -1: of q~[on] alone).  It adds c v to w~[on] and -c v to w~[against].
struct Damper {
  double c, v;
  int on, against;
  double force() const { return c * v; }   ///< c v, the term of w~[on] (= -Q~_nc[on])
  double power() const { return -(c * v * v); }   ///< -c v^2 <= 0
};

/// Calls damper(Damper) for the body's joint damper (on beta' = psi' - eta', a flexible joint)
/// and its modal dampers (on the transverse modal rates delta'_j), at the rates qtd = q~'_i; a
/// coefficient 0 is no damper (its force and power are zero).
template <class F>
inline void for_each_damper(const Body& b, const double* qtd, F&& damper) {
  if (b.joint_damping != 0) damper(Damper{b.joint_damping, qtd[3] - qtd[2], 3, 2});
  const int d0 = b.psi_local + 1;
  for (std::size_t j = 0; j < b.modal_damping.size(); ++j) {   // an undamped mode: no force, no power
    if (b.modal_damping[j] != 0) damper(Damper{b.modal_damping[j], qtd[d0 + j], d0 + static_cast<int>(j), -1});
  }
}

/// A mass block M~_i that is not positive definite.  `stiffened`: the body's kinetic energy holds
/// the foreshortening's second-order terms (MODEL.md §2a), which keep it positive only for
/// deflections of the order of the small-slope range (a fixed cantilever loses it at a tip
/// deflection of half its length): an integrator's trial state far outside that range meets it,
/// and a shorter step may avoid it.  Without stiffening M~_i is positive for every state.
class MassBlockError : public std::runtime_error {
 public:
  MassBlockError(const std::string& what, bool stiffened_) : std::runtime_error(what), stiffened(stiffened_) {}
  bool stiffened;
};

/// M~_i, h_i, dV_i and w~_i of every body.
void body_terms(const Model& m, Workspace& ws);

/// Throws MassBlockError for body i: of M~_i itself, or (articulated) of the block of its free
/// coordinates with the bodies outboard articulated onto it, which a stiffened outboard body can
/// also make indefinite.
[[noreturn]] void throw_mass_block_error(const Model& m, int i, bool articulated = false);

/// The LDL^T factors of M~_i (BodyWork::L, L_inv_diag), which the multiplier solver needs
/// (M^{-1} = A M~^{-1} A^T, forward_dynamics.hpp) and a solver in reduced coordinates does not: its
/// own step, after body_terms(), called body by body from the solver's outward sweep.  N: the
/// block size at compile time, or 0.  Throws MassBlockError if M~_i is not positive definite.
template <int N>
inline void factor_mass_block(const Model& m, Workspace& ws, int i) {
  BodyWork& w = ws.bodies[i];
  if (!small::ldlt<N>(w.M.data(), w.L.data(), m.bodies[i].n, w.L_inv_diag.data())) throw_mass_block_error(m, i);
}

}   // namespace flexsim
