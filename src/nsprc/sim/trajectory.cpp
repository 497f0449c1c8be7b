#include "nsprc/sim/trajectory.h"

#include <algorithm>
#include <stdexcept>

namespace nsprc {

int Trajectory::SegmentAt(double t) const {
  const auto it = std::upper_bound(segments.begin(), segments.end(), t,
                                   [](double value, const Segment& s) { return value < s.t_end; });
  if (it == segments.end()) return static_cast<int>(segments.size()) - 1;
  return static_cast<int>(it - segments.begin());
}

void Trajectory::StateAt(int segment, double t, double* x) const {
  const Segment& s = segments[segment];
  dense.Evaluate(dense.FindPiece(t, s.first_piece, s.end_piece), t, x);
}

Trajectory Trajectory::Slice(size_t first, size_t end) const {
  Trajectory slice;
  if (first >= end) return slice;
  const Segment& front = segments[first];
  const size_t events_end = end < segments.size() ? segments[end].first_event : events.size();
  slice.events.assign(events.begin() + front.first_event, events.begin() + events_end);
  slice.segments.assign(segments.begin() + first, segments.begin() + end);
  for (Segment& s : slice.segments) {
    s.first_piece -= front.first_piece;
    s.end_piece -= front.first_piece;
    s.first_event -= front.first_event;
  }
  slice.dense = dense.Slice(front.first_piece, segments[end - 1].end_piece);
  return slice;
}

size_t PhaseReferenceIndex(const ModelSpec& spec, const Trajectory& trajectory) {
  const std::vector<Event>& events = trajectory.events;
  if (events.empty()) throw std::logic_error("PhaseReferenceIndex: no events");
  for (size_t e = events.size(); e-- > 0 && events[e].t == events.back().t;) {
    if (IsPhaseReference(spec, events[e])) return e;
  }
  return events.size() - 1;
}

}  // namespace nsprc
