#pragma once

// The cycle every analysis of a model starts from, sought from the best start there is.

#include "nsprc/orbit/limit_cycle.h"

namespace nsprc {

// The model's limit cycle from its initial state; for a network with coupling terms, first from
// the predicted locked configuration (PredictNetworkStart), and from the initial state only if
// there is no prediction or no cycle is found from it. LimitCycle::start says which.
LimitCycle FindModelCycle(const HybridModel& model, const CycleOptions& options);

}  // namespace nsprc
