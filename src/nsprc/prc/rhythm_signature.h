#pragma once

#include <string>
#include <vector>

#include "nsprc/model/hybrid_model.h"
#include "nsprc/sim/simulate.h"

namespace nsprc {

// A rhythm told apart by its switching events in order: "name+" for a crossing into g > 0,
// "name-" for the opposite, "landing NAME" and "liftoff NAME" for a hard wall, joined by "; ".
// Two parameter values give the same rhythm when their cycles have the same signature.
std::string EventToken(const ModelSpec& spec, const Event& event);
std::string RhythmSignature(const ModelSpec& spec, const std::vector<Event>& events);

// The rhythm a simulation settles into, read off its events alone: for a model that oscillates
// without ever reaching its phase reference, where no limit cycle can be found.
struct ObservedRhythm {
  bool found = false;
  std::string signature;  // one repeat, rotated to its lexicographically smallest start
  double period = 0.0;    // time of one repeat of the event sequence
  std::string message;    // what was seen when no repeating rhythm was found
  SimulationCounters counters;
};

// Simulates from x0 over `duration` (events only) and looks in the second half for the shortest
// event sequence that repeats, with repeat times that agree. An observation, not a verified cycle:
// no Newton closure and no stability.
ObservedRhythm ObserveRhythm(const HybridModel& model, const Vector& x0, double duration,
                             const SimulationOptions& options);

}  // namespace nsprc
