#include "nsprc/prc/phase_markers.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace nsprc {

PhaseMarkers::PhaseMarkers(const std::vector<Event>& one_period) {
  auto same = [](const Event& a, const Event& b) {
    return a.kind == b.kind && a.index == b.index && a.direction == b.direction;
  };
  for (const Event& e : one_period) {
    const auto count = std::count_if(one_period.begin(), one_period.end(),
                                     [&](const Event& other) { return same(e, other); });
    if (count == 1) markers_.push_back({e.kind, e.index, e.direction});
  }
}

int PhaseMarkers::Find(const Event& event) const {
  for (int m = 0; m < size(); ++m) {
    const Marker& k = markers_[m];
    if (k.kind == event.kind && k.index == event.index && k.direction == event.direction) return m;
  }
  return -1;
}

double LargestNontrivialMultiplier(const LimitCycle& cycle) {
  // Sorted by decreasing modulus: the first that is not the trivial one.
  const auto trivial =
      std::find(cycle.multipliers.begin(), cycle.multipliers.end(), cycle.trivial_multiplier);
  for (auto it = cycle.multipliers.begin(); it != cycle.multipliers.end(); ++it) {
    if (it != trivial) return std::abs(*it);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace nsprc
