#pragma once

namespace nsprc {

// How a sweep of a linear flow along a stored cycle ended: the monodromy, the adjoint (iPRC,
// period sensitivities) and the forced variational flow (iSRC). One enum for all of them, so that
// each result reports the failure the same way.
enum class LinearFlowStatus {
  kOk,
  kNonFinite,      // the solution or its coefficient became NaN or infinite (e.g. overflow)
  kSolverFailure,  // CVODES stopped (error or convergence test failures, too much accuracy, ...)
};
// snake_case codes: "ok", "non_finite", "solver_failure".
const char* ToString(LinearFlowStatus status);

}  // namespace nsprc
