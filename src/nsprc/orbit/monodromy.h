#pragma once

#include "nsprc/sim/accuracy.h"
#include "nsprc/sim/trajectory.h"

namespace nsprc {

// The variational flow over a stored trajectory: dU/dt = DF_active U on every segment (P DF_free
// while sliding), U+ = S U- at every event, from U = I at the start to just after the last event.
Matrix Monodromy(const HybridModel& model, const Trajectory& trajectory, const Accuracy& accuracy);

}  // namespace nsprc
