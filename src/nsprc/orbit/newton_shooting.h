#pragma once

// Newton shooting on the phase section: step 2 of FindLimitCycle, from the transient's last
// return (or a network's predicted start) to the closed cycle and its monodromy.

#include <cmath>
#include <memory>
#include <string>

#include "nsprc/model/hybrid_model.h"
#include "nsprc/orbit/limit_cycle.h"
#include "nsprc/orbit/monodromy.h"
#include "nsprc/sim/counters.h"
#include "nsprc/sim/simulate.h"

namespace nsprc {

// What Newton shooting from (x, d) ends with.
struct Shooting {
  Vector x;
  DiscreteState d;
  SimulationResult one;
  Matrix monodromy;
  Matrix before_return;  // the monodromy before the return's own jumps
  std::shared_ptr<StepPropagators> propagators;  // the monodromy's steps, when kept
  double residual = INFINITY;
  int iterations = 0;
  bool shrunk = false;
  bool monodromy_coarse = false;  // out.monodromy only good for a Newton step
  CycleStatus failure = CycleStatus::kOk;  // kSimulationFailed or kLinearFlowFailed
  std::string message;
};

// Solves P(x) = x from (x, d) with the return map P to the phase section (see the definition for
// the derivative used and the first, loose iterate of a `rough_start`); `weights` measure the
// residuals (StateWeights) and `counters` gather the integrations' work.
Shooting Shoot(const HybridModel& model, Vector x, DiscreteState d, double period_guess,
               const CycleOptions& options, const Vector& weights, bool rough_start,
               SimulationCounters& counters);

}  // namespace nsprc
