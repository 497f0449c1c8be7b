#pragma once

#include <string>
#include <vector>

#include "nsprc/model/hybrid_model.h"
#include "nsprc/sim/simulate.h"

namespace nsprc {

// Events as text: "name+" for a crossing into g > 0, "name-" for the opposite, "landing NAME" and
// "liftoff NAME" for a hard wall.
std::string EventToken(const ModelSpec& spec, const Event& event);
// Every event in order, joined by "; ".
std::string EventSequence(const ModelSpec& spec, const std::vector<Event>& events);

// The events that make a rhythm what it is, and where its iPRC can jump: crossings of surfaces
// where the field jumps, landings and liftoffs, and the phase-reference event. Kinks (the field
// continuous, its Jacobian not) and other markers are left out: they can move past the others as
// a parameter changes while the rhythm, and the jumps of its iPRC, stay the same.
bool ShapesRhythm(const ModelSpec& spec, const Event& event);
// Those events in order, joined by "; ": two parameter values give the same rhythm when their
// cycles have the same signature.
std::string RhythmSignature(const ModelSpec& spec, const std::vector<Event>& events);

// The rhythm a simulation settles into, read off its events alone: for a model that oscillates
// without ever reaching its phase reference, where no limit cycle can be found.
struct ObservedRhythm {
  bool found = false;
  std::string events;     // one repeat, from its lexicographically smallest rotation
  std::string signature;  // RhythmSignature of that repeat
  double period = 0.0;    // time of one repeat of the event sequence
  std::string message;    // what was seen when no repeating rhythm was found
  SimulationCounters counters;
};

// Repeat times that agree to this, relative, count as settled: enough to name a rhythm and
// estimate its period, which is all an observation is used for (not an integration accuracy:
// the simulation need not have settled onto a cycle).
inline constexpr double kObservedRepeatTolerance = 1e-3;

// Simulates from x0 over `duration` (events only) and looks in the second half for the shortest
// event sequence that repeats, with repeat times that agree to `repeat_tolerance`. An
// observation, not a verified cycle: no Newton closure and no stability.
ObservedRhythm ObserveRhythm(const HybridModel& model, const Vector& x0, double duration,
                             const SimulationOptions& options,
                             double repeat_tolerance = kObservedRepeatTolerance);

}  // namespace nsprc
