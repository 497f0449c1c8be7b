#pragma once

#include <string>

#include "nsprc/sim/accuracy.h"
#include "nsprc/sim/linear_flow_status.h"
#include "nsprc/sim/trajectory.h"

namespace nsprc {

// The monodromy matrix, or why the variational flow could not be carried over the period.
struct MonodromyResult {
  Matrix matrix;  // complete only when ok()
  LinearFlowStatus status = LinearFlowStatus::kOk;
  std::string message;  // empty when ok: where the sweep stopped and why

  bool ok() const { return status == LinearFlowStatus::kOk; }
};

// The variational flow over a stored trajectory: dU/dt = DF_active U on every segment (P DF_free
// while sliding), U+ = S U- at every event, from U = I at the start to just after the last event.
// Sixth-order Magnus steps over the trajectory's own steps, two at a time, from its dense output:
// three Jacobians and one matrix exponential each, several times cheaper than CVODES forward
// sensitivities and more accurate (about 1e-9 of |M| for sns-hip, where those err by 1e-8).
// kNonFinite when the flow leaves double range on the way (a transient growth beyond 1e308).
MonodromyResult Monodromy(const HybridModel& model, const Trajectory& trajectory);

// The same, by CVODES integrating the linear flow (LinearFlow) to `accuracy` with its own steps:
// much slower, an independent check.
MonodromyResult MonodromyByLinearFlow(const HybridModel& model, const Trajectory& trajectory,
                                      const Accuracy& accuracy);

}  // namespace nsprc
