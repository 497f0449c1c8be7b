#pragma once

#include "nsprc/sim/accuracy.h"
#include "nsprc/sim/trajectory.h"

namespace nsprc {

// The variational flow over a stored trajectory: dU/dt = DF_active U on every segment (P DF_free
// while sliding), U+ = S U- at every event, from U = I at the start to just after the last event.
// Sixth-order Magnus steps over the trajectory's own steps, two at a time, from its dense output:
// three Jacobians and one matrix exponential each, several times cheaper than CVODES forward
// sensitivities and more accurate (about 1e-9 of |M| for sns-hip, where those err by 1e-8).
Matrix Monodromy(const HybridModel& model, const Trajectory& trajectory);

// The same, by CVODES integrating the linear flow (LinearFlow) to `accuracy` with its own steps:
// much slower, an independent check.
Matrix MonodromyByLinearFlow(const HybridModel& model, const Trajectory& trajectory,
                             const Accuracy& accuracy);

}  // namespace nsprc
