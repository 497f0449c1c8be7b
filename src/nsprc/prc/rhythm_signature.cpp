#include "nsprc/prc/rhythm_signature.h"

#include <cmath>
#include <sstream>

#include "nsprc/model/format.h"

namespace nsprc {
namespace {

bool SameEvent(const Event& a, const Event& b) {
  return a.kind == b.kind && a.index == b.index && a.direction == b.direction;
}

// The rotation of `tokens` that is lexicographically smallest: a start that does not depend on
// where the simulation happened to be.
size_t SmallestRotation(const std::vector<std::string>& tokens) {
  const size_t p = tokens.size();
  size_t best = 0;
  for (size_t r = 1; r < p; ++r) {
    for (size_t i = 0; i < p; ++i) {
      const std::string& a = tokens[(r + i) % p];
      const std::string& b = tokens[(best + i) % p];
      if (a == b) continue;
      if (a < b) best = r;
      break;
    }
  }
  return best;
}

std::string Duration(double t, const std::string& unit) {
  std::ostringstream s;
  s << t << UnitSuffix(unit);
  return s.str();
}

}  // namespace

std::string EventToken(const ModelSpec& spec, const Event& event) {
  switch (event.kind) {
    case EventKind::kCrossing:
      return spec.surfaces[event.index].name + (event.direction > 0 ? "+" : "-");
    case EventKind::kLanding:
      return "landing " + spec.walls[event.index].name;
    case EventKind::kLiftoff:
      return "liftoff " + spec.walls[event.index].name;
    case EventKind::kSurfaceEntry:
      return "sliding on " + spec.surfaces[event.index].name;
    case EventKind::kSurfaceExit:
      return "leaving " + spec.surfaces[event.index].name + (event.direction > 0 ? "+" : "-");
  }
  return "?";
}

std::string EventSequence(const ModelSpec& spec, const std::vector<Event>& events) {
  std::string out;
  for (const Event& e : events) out += (out.empty() ? "" : "; ") + EventToken(spec, e);
  return out;
}

bool ShapesRhythm(const ModelSpec& spec, const Event& event) {
  if (event.kind != EventKind::kCrossing) return true;
  return spec.surfaces[event.index].kind == SurfaceKind::kJump || event.IsReset() ||
         IsPhaseReference(spec, event);
}

std::string RhythmSignature(const ModelSpec& spec, const std::vector<Event>& events) {
  std::string out;
  for (const Event& e : events) {
    if (ShapesRhythm(spec, e)) out += (out.empty() ? "" : "; ") + EventToken(spec, e);
  }
  return out;
}

ObservedRhythm ObserveRhythm(const HybridModel& model, const Vector& x0, double duration,
                             const SimulationOptions& options, double repeat_tolerance) {
  SimulationOptions events_only = options;
  events_only.recording = Recording::kEvents;
  events_only.variational = false;
  const SimulationResult run = Simulate(model, x0, 0.0, duration, events_only);
  ObservedRhythm rhythm;
  rhythm.counters = run.counters;
  const std::string& unit = model.spec().time_unit;
  if (!run.ok()) {
    rhythm.message = "a simulation of " + Duration(duration, unit) + " stopped: " + run.message;
    return rhythm;
  }
  // The second half only: the first may still be the transient.
  std::vector<const Event*> late;
  for (const Event& e : run.trajectory.events) {
    if (e.t >= 0.5 * duration) late.push_back(&e);
  }
  const size_t n = late.size();
  if (n == 0) {
    rhythm.message = "no events in the second half of a simulation of " + Duration(duration, unit) +
                     ": the state settles without switching";
    return rhythm;
  }
  auto repeats_every = [&](size_t p) {
    for (size_t i = p; i < n; ++i) {
      if (!SameEvent(*late[i], *late[i - p])) return false;
    }
    return true;
  };
  // The shortest repeat of the event sequence whose last two repeats also take equally long; a
  // multiple of it if the timing alternates (a period-doubled rhythm with the same events).
  for (size_t p = 1; 2 * p < n; ++p) {
    if (!repeats_every(p)) continue;
    for (size_t q = p; 2 * q < n; q += p) {
      const double last = late[n - 1]->t - late[n - 1 - q]->t;
      const double before = late[n - 1 - q]->t - late[n - 1 - 2 * q]->t;
      if (std::abs(last - before) > repeat_tolerance * last) continue;
      std::vector<const Event*> repeat(late.end() - q, late.end());
      std::vector<std::string> tokens;
      for (const Event* e : repeat) tokens.push_back(EventToken(model.spec(), *e));
      const size_t first = SmallestRotation(tokens);
      for (size_t i = 0; i < q; ++i) {
        const Event& e = *repeat[(first + i) % q];
        const std::string& token = tokens[(first + i) % q];
        rhythm.events += (rhythm.events.empty() ? "" : "; ") + token;
        if (ShapesRhythm(model.spec(), e)) {
          rhythm.signature += (rhythm.signature.empty() ? "" : "; ") + token;
        }
      }
      rhythm.found = true;
      rhythm.period = last;
      return rhythm;
    }
    break;
  }
  rhythm.message = "the events of the second half of a simulation of " + Duration(duration, unit) +
                   " do not settle into a repeating sequence";
  return rhythm;
}

}  // namespace nsprc
