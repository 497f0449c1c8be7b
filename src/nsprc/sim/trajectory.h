#pragma once

#include <string>
#include <utility>
#include <vector>

#include "nsprc/model/discrete_state.h"
#include "nsprc/model/hybrid_model.h"
#include "nsprc/sim/dense_output.h"

namespace nsprc {

enum class EventKind {
  kCrossing,  // a switching surface g_k = 0
  kLanding,   // the state reaches a hard wall and starts sliding along it
  kLiftoff,   // the free field turns inward again and the state leaves the wall
  // Filippov sliding along a switching surface: it starts where both sides' fields point into the
  // surface (direction: the crossing attempted), and ends where a reaches 0 or 1 (direction: the
  // side the state leaves into).
  kSurfaceEntry,
  kSurfaceExit,
};
const char* ToString(EventKind kind);

struct Event {
  double t = 0.0;
  EventKind kind = EventKind::kCrossing;
  int index = -1;       // surface (crossing) or wall (landing, liftoff)
  int direction = 0;    // crossing: the new side (+1: into g > 0); landing -1; liftoff +1
  // State at the event, where the trajectory goes on from: after the projection onto the wall for
  // a landing, after the reset at a guard.
  Vector x;
  Vector field_before;  // active field just before, in the old discrete state
  // Active field just after, in the new discrete state (at x). For a jump that ends sliding at
  // once (see at_jump), the free field the trajectory goes on with.
  Vector field_after;
  Vector normal;        // gradient of the event function before: grad g, grad c, or grad(n . F_free)
  DiscreteState before, after;
  // A reset (a guard crossed in its direction): the state before it, on the guard, and the
  // reset map's Jacobian DR there. Empty for every other event.
  Vector x_before;
  Matrix reset_jacobian;
  // A liftoff or a sliding exit that a jump at this instant forced (the jump's event before it
  // carries the change of field), and every other event of that instant after its first: the
  // variation after it is not tangent to what was slid along, so the adjoint does not project
  // there (the instant's first event does, once, after every saltation of the instant).
  bool at_jump = false;

  bool IsReset() const { return reset_jacobian.size() > 0; }
  // Whether `index` is a switching surface's (else a wall's).
  bool AtSurface() const { return kind != EventKind::kLanding && kind != EventKind::kLiftoff; }
  // Where the event function was met: x, or before a reset x_before.
  const Vector& StateBefore() const { return IsReset() ? x_before : x; }
};

// One piece of the trajectory with the discrete state frozen; its dense output pieces are
// [first_piece, end_piece) of Trajectory::dense. The events that end it (several if they happen
// at one instant) are [first_event, next segment's first_event) of Trajectory::events.
struct Segment {
  double t_begin = 0.0;
  double t_end = 0.0;
  DiscreteState discrete;
  int first_piece = 0;
  int end_piece = 0;
  int first_event = 0;  // number of events before this segment began
};

// Everything recorded of one simulation: the integrator's step points, the events, the segments
// and the dense output.
struct Trajectory {
  std::vector<double> times;
  std::vector<Vector> states;
  std::vector<Event> events;
  std::vector<Segment> segments;
  DenseOutput dense;

  // The segment containing t (the later one where two meet; the first or last outside them).
  int SegmentAt(double t) const;
  // The state at t on segment s: its interpolant, extended past the segment's ends if need be.
  void StateAt(int segment, double t, double* x) const;

  // Segments [first, end) with the events that end them and their dense output, numbered from 0
  // (no step points): a view of this record's coefficients, which must outlive it. A recording
  // hands over its completed segments so, while it goes on.
  Trajectory Slice(size_t first, size_t end) const;

  // [first, end) indices into `events` of the events that end segment s.
  std::pair<size_t, size_t> EventsEnding(size_t s) const {
    const size_t end = s + 1 < segments.size() ? segments[s + 1].first_event : events.size();
    return {static_cast<size_t>(segments[s].first_event), end};
  }
};

}  // namespace nsprc

namespace nsprc {

// True if the event is the model's phase-reference event (phase zero).
bool IsPhaseReference(const ModelSpec& spec, const Event& event);
// True if the event is `reference`'s (a network instance's own phase zero, say).
bool IsPhaseReference(const PhaseReference& reference, const Event& event);
// The phase-reference event among the events of the trajectory's last instant (others may come
// after it then: another instance's reset at that instant, say); the last event if none is.
size_t PhaseReferenceIndex(const ModelSpec& spec, const Trajectory& trajectory);

}  // namespace nsprc
