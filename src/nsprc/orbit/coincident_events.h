#pragma once

// Two events that each change the flow, met at one instant by the flow itself (neither caused by
// the other's jump): two network instances that fire together, locked in phase. The cycle is a
// cycle, but the return map is not differentiable there (a perturbation that lets one fire first
// and one that lets the other fire first respond differently), so no iPRC, dT/dp or multiplier
// of it means anything.

#include <string>

#include "nsprc/model/hybrid_model.h"
#include "nsprc/sim/accuracy.h"
#include "nsprc/sim/trajectory.h"

namespace nsprc {

// "'a.spike' and 'b.spike' at t = 0.91", or "" if the trajectory has no such instant. Events on
// surfaces or walls that are one zero set (parallel gradients: always met together) do not count.
std::string CoincidentEvents(const HybridModel& model, const Accuracy& accuracy,
                             const Trajectory& trajectory);

}  // namespace nsprc
