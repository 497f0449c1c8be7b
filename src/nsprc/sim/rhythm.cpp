#include "nsprc/sim/rhythm.h"

namespace nsprc {

RhythmSummary SummarizeRhythm(const ModelSpec& spec, const Trajectory& trajectory) {
  RhythmSummary r;
  for (const Event& e : trajectory.events) {
    if (IsPhaseReference(spec, e)) r.phase_times.push_back(e.t);
  }
  const size_t count = r.phase_times.size();
  if (count < 2) return r;
  const double t0 = r.phase_times[count - 2];
  const double t1 = r.phase_times[count - 1];
  r.last_period = t1 - t0;
  for (size_t i = 0; i < trajectory.times.size(); ++i) {
    const double t = trajectory.times[i];
    if (t < t0 || t > t1) continue;
    const Vector& x = trajectory.states[i];
    if (r.minimum.size() == 0) {
      r.minimum = r.maximum = x;
    } else {
      r.minimum = r.minimum.cwiseMin(x);
      r.maximum = r.maximum.cwiseMax(x);
    }
  }
  return r;
}

}  // namespace nsprc
