#pragma once

// Internal to the sim layer: compiled replacements for the SUNDIALS kernels CVODES calls on every
// step. Debian's SUNDIALS is built without optimisation: at a handful of states its vector kernels
// and dense LU were over half of the instructions of an integration. The replacements do the same
// arithmetic in the same order (results are unchanged to the last bit): through the operation
// tables SUNDIALS provides for user vectors and matrices, and as a linear solver of our own.
// Clones inherit them: N_VClone copies the operation table, and the matrix's clone hook patches
// the copy CVODES keeps.

#include <nvector/nvector_serial.h>
#include <sundials/sundials_linearsolver.h>
#include <sunmatrix/sunmatrix_dense.h>

namespace nsprc::sundials_kernels {

// Each installs the replacements into one object's operation table.
void UseForVector(N_Vector v);
void UseForMatrix(SUNMatrix a);
// The dense LU solver for n x n dense matrices (SUNLinSolFree frees it).
SUNLinearSolver NewDenseSolver(sunindextype n, SUNContext context);

}  // namespace nsprc::sundials_kernels
