#pragma once

// How close a cycle comes to the surfaces and walls it does not meet (LimitCycle::clearances).

#include <vector>

#include "nsprc/model/hybrid_model.h"
#include "nsprc/orbit/limit_cycle.h"
#include "nsprc/sim/accuracy.h"
#include "nsprc/sim/trajectory.h"

namespace nsprc {

// Every surface the recorded period does not cross and every wall it neither lands on nor slides
// along, with the smallest distance the period keeps from it.
std::vector<Clearance> FindClearances(const HybridModel& model, const Accuracy& accuracy,
                                      const Trajectory& trajectory);

}  // namespace nsprc
