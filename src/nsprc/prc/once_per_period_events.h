#pragma once

#include <vector>

#include "nsprc/orbit/limit_cycle.h"
#include "nsprc/sim/trajectory.h"

namespace nsprc {

// The events of a cycle that happen exactly once per period, each named by its kind, surface or
// wall, and direction. A run near the cycle passes each of them once per period, so its phase can
// be read at every one of them, not only at the phase-reference event.
class OncePerPeriodEvents {
 public:
  // From the cycle's events over one period (LimitCycle::trajectory).
  explicit OncePerPeriodEvents(const std::vector<Event>& one_period);

  int size() const { return static_cast<int>(kinds_.size()); }
  // Which of them an event is (0 .. size() - 1), or -1.
  int Find(const Event& event) const;

 private:
  struct Kind {
    EventKind kind;
    int index;
    int direction;
  };
  std::vector<Kind> kinds_;
};

}  // namespace nsprc
