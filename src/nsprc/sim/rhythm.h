#pragma once

#include <vector>

#include "nsprc/sim/trajectory.h"

namespace nsprc {

// What a simulation says about the rhythm: times of the phase-reference events, the last interval
// between them, and each state's range over that last interval (from the recorded steps).
struct RhythmSummary {
  std::vector<double> phase_times;
  double last_period = 0.0;  // 0 if fewer than two phase-reference events
  Vector minimum, maximum;   // over the last period (empty if none)
};

RhythmSummary SummarizeRhythm(const ModelSpec& spec, const Trajectory& trajectory);

}  // namespace nsprc
