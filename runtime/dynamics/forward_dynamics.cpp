// The forward dynamics of a model with the solver its scene chose (Model::solver): the
// multiplier recursion (multipliers.cpp) or the articulated-body one (articulated.cpp), after the
// passes both share (kinematics.cpp, body_terms.cpp).
#include "flexsim/forward_dynamics.hpp"

#include "flexsim/articulated.hpp"
#include "flexsim/body_terms.hpp"
#include "flexsim/kinematics.hpp"

namespace flexsim {

void factor(const Model& m, Workspace& ws) {
  if (m.solver == Solver::Articulated) {
    articulated::factor(m, ws);
  } else {
    multipliers::factor(m, ws);
  }
}

void solve_accelerations(const Model& m, Workspace& ws, const double* Q, bool with_bias, const double* qdd_spec,
                         double* qdd, double* lambda) {
  if (m.solver == Solver::Articulated) {
    articulated::solve_accelerations(m, ws, Q, with_bias, qdd_spec, qdd, lambda);
  } else {
    multipliers::solve_accelerations(m, ws, Q, with_bias, qdd_spec, qdd, lambda);
  }
}

void forward_dynamics(const Model& m, Workspace& ws, const double* q, const double* qd, const double* Q,
                      const double* qdd_spec, double* qdd, double* lambda) {
  kinematics(m, ws, q, qd);
  body_terms(m, ws);
  if (m.solver == Solver::Articulated) {
    articulated::factor_and_solve(m, ws, Q, qdd_spec, qdd, lambda);   // one pass less than factor + solve
  } else {
    multipliers::factor(m, ws);
    multipliers::solve_accelerations(m, ws, Q, true, qdd_spec, qdd, lambda);
  }
}

}   // namespace flexsim
