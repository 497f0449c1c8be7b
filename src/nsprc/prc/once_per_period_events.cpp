#include "nsprc/prc/once_per_period_events.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace nsprc {
namespace {

bool SameKind(const Event& a, const Event& b) {
  return a.kind == b.kind && a.index == b.index && a.direction == b.direction;
}

}  // namespace

OncePerPeriodEvents::OncePerPeriodEvents(const std::vector<Event>& one_period) {
  for (const Event& e : one_period) {
    const auto count = std::count_if(one_period.begin(), one_period.end(),
                                     [&](const Event& other) { return SameKind(e, other); });
    if (count == 1) kinds_.push_back({e.kind, e.index, e.direction});
  }
}

int OncePerPeriodEvents::Find(const Event& event) const {
  for (int k = 0; k < size(); ++k) {
    const Kind& kind = kinds_[k];
    if (kind.kind == event.kind && kind.index == event.index && kind.direction == event.direction) {
      return k;
    }
  }
  return -1;
}

}  // namespace nsprc
