// Compiled replacements for the hottest operations of SUNDIALS' serial N_Vector, dense
// SUNMatrix and dense linear solver (private to the simulation library: included by
// the integrator and its families only).
//
// Debian's libsundials 6.4.1 is built without optimization (its N_VLinearSum_Serial keeps
// every loop variable on the stack: about 20 instructions an element), and CVODE calls the
// vector operations some 60 times a step at order 12 (the predictor alone is q(q+1)/2 sums),
// so for a small system they, not the right-hand side, are most of a step (case 1: 30 % of
// all instructions in one helper of N_VLinearSum, then 15 % in the dense LU solve).  These do the same arithmetic in the same
// order, with the same special cases (a = +-1, a = +-b, z = x or y), so the results are bit for
// bit those of the library's own (tests/integrator_test.cpp compares whole runs).
#pragma once

#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

namespace flexsim {

/// Points v's operations (and so those of every clone SUNDIALS makes of it) at the compiled ones.
void use_compiled_serial_ops(N_Vector v);
/// The same for a dense matrix (A <- c A + I, copies: and so for CVODE's saved Jacobian, a clone)
/// and the dense linear solver's LU factorization and solve (SUNDlsMat_denseGETRF / GETRS).
void use_compiled_dense_ops(SUNMatrix A, SUNLinearSolver S);

}   // namespace flexsim
