#pragma once

namespace nsprc {

// Integration work, reported in every result.
struct SimulationCounters {
  long steps = 0;
  long rhs_evaluations = 0;
  long jacobian_evaluations = 0;
  long root_evaluations = 0;
  long restarts = 0;
  long events = 0;
  SimulationCounters& operator+=(const SimulationCounters& other);
};

}  // namespace nsprc
