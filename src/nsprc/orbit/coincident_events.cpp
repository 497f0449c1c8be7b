#include "nsprc/orbit/coincident_events.h"

#include <cmath>
#include <sstream>
#include <vector>

namespace nsprc {
namespace {

// The event changes the flow: a reset, or a field that differs on its two sides (not a marker
// or a kink, whose saltation is the identity).
bool ChangesTheFlow(const Event& e) {
  if (e.IsReset()) return true;
  if (e.field_before.size() == 0 || e.field_after.size() == 0) return false;
  const double scale = std::max(e.field_before.norm(), e.field_after.norm());
  return (e.field_after - e.field_before).norm() > 1e-12 * scale;
}

// The event's own function and its gradient at (x, d): a surface's g or a wall's c. Liftoffs and
// sliding exits (functions of the field) are left out: met at a jump they are the jump's doing.
bool EventFunction(const HybridModel& model, const Event& e, const DiscreteState& d,
                   const Vector& x, double& value, Vector& gradient) {
  gradient.resize(x.size());
  if (e.kind == EventKind::kCrossing) {
    value = model.Surface(e.index, d, x.data());
    model.SurfaceGradient(e.index, d, x.data(), gradient.data());
    return true;
  }
  if (e.kind == EventKind::kLanding) {
    value = model.Wall(e.index, d, x.data());
    model.WallGradient(e.index, d, x.data(), gradient.data());
    return true;
  }
  return false;
}

const char* Name(const ModelSpec& spec, const Event& e) {
  return (e.AtSurface() ? spec.surfaces[e.index].name : spec.walls[e.index].name).c_str();
}

}  // namespace

std::string CoincidentEvents(const HybridModel& model, const Accuracy& accuracy,
                             const Trajectory& trajectory) {
  const auto& events = trajectory.events;
  for (size_t first = 0; first < events.size();) {
    size_t end = first + 1;
    while (end < events.size() && events[end].t == events[first].t) ++end;
    // Every event the flow met at this instant, before any of its jumps: its function is at zero
    // in the state the first event was met in.
    const Vector& x = events[first].StateBefore();
    const DiscreteState& d = events[first].before;
    std::vector<size_t> met;
    std::vector<Vector> normals;
    for (size_t i = first; i < end; ++i) {
      const Event& e = events[i];
      if (e.at_jump || !ChangesTheFlow(e)) continue;
      double value = 0.0;
      Vector gradient;
      if (!EventFunction(model, e, d, x, value, gradient)) continue;
      const double norm = gradient.norm();
      if (!(norm > 0) || std::abs(value) / norm > accuracy.InvariantTolerance() * std::max(1.0, x.norm())) {
        continue;  // the flow had not reached it: an earlier event's jump did
      }
      bool same_zero_set = false;
      for (const Vector& n : normals) {
        same_zero_set |= std::abs(std::abs(n.dot(gradient)) - norm) <= 1e-9 * norm;
      }
      if (same_zero_set) continue;
      met.push_back(i);
      normals.push_back(gradient / norm);
    }
    if (met.size() >= 2) {
      std::ostringstream s;
      s << "'" << Name(model.spec(), events[met[0]]) << "' and '"
        << Name(model.spec(), events[met[1]]) << "' at t = " << events[first].t;
      return s.str();
    }
    first = end;
  }
  return "";
}

}  // namespace nsprc
